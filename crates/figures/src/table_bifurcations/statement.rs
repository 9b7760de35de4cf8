//! The sentences the Markdown and the JSON share: a panel's symbol, a list
//! of multipliers, the printed variant's statement (how its period-1 orbit
//! ends as F grows, against where Figure 8's fresh sweep first escapes),
//! and the located point of a ladder.

use analysis::Complex;
use model::Variant;

use super::TableData;
use crate::compute::branches::{course_text, PanelBranches, SeedSource};
use crate::compute::convergence::agreement_with_integrator;
use crate::compute::point_ladders::PointLadder;
use crate::text::{complex, sig};

pub(super) fn sym(p: &PanelBranches) -> &'static str {
    p.symbol_unit().0
}

pub(super) fn mus(m: &[Complex]) -> String {
    m.iter()
        .map(|z| complex(z, 4))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The printed variant's statement: how its period-1 orbit ends as F
/// grows, and whether that is where the fresh sweep first escapes.
pub fn printed_statement(data: &TableData, grid_step: f64) -> String {
    let Some(pb) = data
        .variants
        .iter()
        .find(|v| v.variant == Variant::Printed)
        .and_then(|v| v.panel("f"))
    else {
        return "printed: no F branches".into();
    };
    let course = pb
        .period1_course(Some(SeedSource::Initial))
        .or_else(|| pb.period1_course(None));
    let Some(c) = course else {
        return "printed: no period-1 orbit was found at the seed value, so nothing to follow"
            .into();
    };
    let mut text = format!("As F grows, {}.", course_text(&c, "F"));
    let end = c.lost.as_ref().map(|l| l.p);
    match data.printed_first_escape {
        None => text += " The Figure 8 fresh sweep from the stated initial condition does not escape on F ∈ [0, 1].",
        Some(fe) => {
            let stable_there = pb.stable_orbit_near(fe, 1);
            text += &format!(
                " The trajectory from the stated initial condition first escapes at F = {} in the Figure 8 fresh sweep (grid step {}). ",
                sig(fe, 4),
                sig(grid_step, 3)
            );
            text += &match end {
                Some(e) if (fe - e).abs() <= grid_step => format!(
                    "That is where the period-1 orbit ends (|ΔF| = {} ≤ one grid step): the escape follows its loss of stability.",
                    sig((fe - e).abs(), 2)
                ),
                Some(e) => format!(
                    "That is not where the period-1 orbit ends ({} from F = {}){}.",
                    sig((fe - e).abs(), 2),
                    sig(e, 5),
                    if stable_there {
                        ": at the first escape a stable period-1 orbit still exists, so the escape is the initial condition lying outside its basin of attraction, not the end of the orbit"
                    } else {
                        ""
                    }
                ),
                None if stable_there => "The period-1 orbit is still stable there: the escape is the initial condition lying outside its basin of attraction.".into(),
                None => "No loss of stability of the period-1 orbit was located to compare with.".into(),
            };
        }
    }
    text
}

/// The agreement of a ladder, as text.
pub(super) fn agreement_text(l: &PointLadder) -> String {
    agreement_with_integrator(&l.study, 0)
}

/// The grid step of the printed variant's F panel (NaN without one).
pub(super) fn printed_grid_step(data: &TableData) -> f64 {
    data.variants
        .iter()
        .find(|v| v.variant == Variant::Printed)
        .and_then(|v| v.panel("f"))
        .map_or(f64::NAN, |p| p.grid_step)
}
