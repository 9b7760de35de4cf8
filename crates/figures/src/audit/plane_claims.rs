//! Claims judged on the two-parameter planes ([`crate::planes`]): that
//! chaos persists over wide parameter ranges is a statement about the area
//! of the parameter space where the attractor is chaotic, not about four
//! slices through it.

use analysis::PlanePoint;

use super::context::Context;
use super::criteria::{class_rule, Knobs};
use super::hair::{all_at_least, Share};
use super::verdict::{Finding, Findings, Verdict};
use crate::compute::planes::{ClassCounts, PlaneData};
use crate::ledger::Claim;
use crate::text::sig;

/// The counts of `plane` with every point's certified class re-read under
/// the class rule of `k` (its cut-offs moved, or the halved window's
/// evidence) on the facts its certification established
/// ([`analysis::decide`]).
pub fn counts(plane: &PlaneData, k: &Knobs) -> ClassCounts {
    let rule = class_rule(k);
    let halved = k.halved();
    ClassCounts::of(
        plane.points.iter().map(|p: &PlanePoint| {
            let e = if halved { &p.halved } else { &p.evidence };
            analysis::decide(e, &p.facts, &rule).attractor_class()
        }),
        plane.area(),
    )
}

fn units(name: &str) -> &'static str {
    model::field(name).map_or("", |f| f.unit)
}

fn symbol(name: &str) -> &'static str {
    model::field(name).map_or("?", |f| f.symbol)
}

/// `fig7.robust`: chaotic (certified) on at least `chaotic_share` of
/// the points of each plane, (F, ω) and (Kc, ωs); a variant whose every
/// point escapes has no attractor to be robust (not applicable).
pub fn robust(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let share = k.cutoff("chaotic_share", 0.5);
    // the former evaluation on the four Fig. 7 slices, shown beside the
    // planes' verdict (it does not decide it)
    let slices = super::sweep_claims::robust(ctx, claim, k)?;
    ctx.variants()
        .iter()
        .map(|&v| {
            let planes = ctx.planes_as(v, k)?;
            let slice = slices
                .iter()
                .find(|f| f.variant == Some(v))
                .map_or(String::new(), |f| {
                    format!(
                        "; on the four Fig. 7 slices: {} ({})",
                        f.reproduced,
                        f.verdict.name()
                    )
                });
            let all: Vec<ClassCounts> = planes.iter().map(|p| counts(p, k)).collect();
            if all.iter().all(|c| c.escaped == c.points) {
                return Ok(Finding::of(
                    v,
                    Verdict::NotApplicable,
                    "every point of both planes escapes",
                    format!("no attractor anywhere on the planes{slice}"),
                ));
            }
            let shares: Vec<(String, Share)> = planes
                .iter()
                .zip(&all)
                .map(|(p, c)| {
                    (
                        format!("({}, {})", symbol(&p.grid.x.name), symbol(&p.grid.y.name)),
                        Share::new(c.chaotic, c.points),
                    )
                })
                .collect();
            let (verdict, hair) = all_at_least(&shares, share);
            let shown: Vec<String> = planes
                .iter()
                .zip(&all)
                .map(|(p, c)| {
                    let (x, y) = (&p.grid.x.name, &p.grid.y.name);
                    format!(
                        "({}, {}) {:.0} % (area {} {}·{})",
                        symbol(x),
                        symbol(y),
                        100.0 * c.chaotic_fraction,
                        sig(c.chaotic_area, 3),
                        units(x),
                        units(y)
                    )
                })
                .collect();
            let rest: Vec<String> = planes
                .iter()
                .zip(&all)
                .map(|(p, c)| {
                    format!(
                        "({}, {}) {}×{}: periodic {}, quasi-periodic {}, undecided {}, escaped {}",
                        symbol(&p.grid.x.name),
                        symbol(&p.grid.y.name),
                        p.grid.x.n,
                        p.grid.y.n,
                        c.periodic,
                        c.quasi_periodic,
                        c.undecided,
                        c.escaped
                    )
                })
                .collect();
            Ok(Finding::of(
                v,
                verdict,
                format!("chaotic on {}", shown.join(", ")),
                format!(
                    "needed ≥ {:.0} % of each plane; {}{slice}",
                    100.0 * share,
                    rest.join("; ")
                ),
            )
            .fragile_by(hair))
        })
        .collect()
}
