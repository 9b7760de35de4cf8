//! Table: every bifurcation point located on the continued periodic-orbit
//! branches of Figure 8's four panels ([`crate::branches`]), for
//! **every** model variant — parameter, value, type, period, critical
//! multiplier, all Floquet multipliers and the Liouville check — with the
//! cascades followed, the course of each variant's period-1 orbit, and,
//! for `printed`, how its period-1 orbit ends as F grows compared with
//! the first value at which Figure 8's fresh sweep escapes (registry id
//! `bifurcations`).
//!
//! Files: `tables/bifurcations.md` and `tables/bifurcations.json` (the same
//! at full precision).
//!
//! The branches are [`crate::compute::branches`], their points on the
//! ladder [`crate::compute::point_ladders`]; `markdown.rs` and `json.rs`
//! write the two files, `statement.rs` the sentences both share.

mod json;
mod markdown;
mod ratios;
mod statement;

pub use json::render_json;
pub use markdown::render_markdown;
pub use statement::printed_statement;

use analysis::Control;
use model::Variant;

use crate::artifact::{table_files, Artifact};
use crate::compute::branches::VariantBranches;
use crate::compute::diagrams::Panel;
use crate::compute::point_ladders::{ladders, PointLadder};
use crate::error::FigureError;
use crate::job::Job;
use crate::settings::branches::{settings, Settings};
use crate::settings::Quality;

/// The method, as the table states it.
pub const METHOD: &str = "Periodic orbits are fixed points of the k-fold stroboscopic map P^k (RK4 on Figure 8's step grid, h = T/⌈T/0.01⌉), found by damped Newton with multiple shooting (the k section points are the unknowns, each residual one forcing period long, with the exact one-period derivatives from the RK4 variational equations); Floquet multipliers are the eigenvalues of the product of the k one-period matrices, computed by the periodic Schur (periodic QR) iteration without forming the product, by decreasing modulus. Branches are followed by pseudo-arclength continuation (Keller 1977) in the panel's parameter; folds (a multiplier through +1 where the branch turns back), branch points (through +1 where it does not: in the symmetric variants the symmetry-breaking pitchfork), period doublings (through −1) and Neimark–Sacker points (a complex pair through |μ| = 1) are detected by the sign changes of the test functions det(M − I), det(M + I) and det(M ⊙ M − I) and located by Illinois regula falsi to 1e-8 relative in the parameter (Kuznetsov, Elements of Applied Bifurcation Theory, §10.3). At a period doubling or a branch point the new branch is found from the parent orbit displaced along the critical eigenvector with the parameter free, and accepted only if it collapses onto the parent with the square-root law (the amplitude exponent in the parameter distance within 0.1 of 1/2); cascades chain only such daughters. The Liouville check is |det M − exp(∫ div f dt)| / exp(∫ div f dt) over kT.";

/// The citations of the method.
pub const CITATIONS: [&str; 3] = [
    "H. B. Keller, Numerical solution of bifurcation and nonlinear eigenvalue problems, in P. H. Rabinowitz (ed.), Applications of Bifurcation Theory, Academic Press, 1977, pp. 359–384 (pseudo-arclength continuation)",
    "Yu. A. Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed., Springer, 2004, §10.3 (test functions of fold, flip and Neimark–Sacker bifurcations of periodic orbits)",
    "M. J. Feigenbaum, Quantitative universality for a class of nonlinear transformations, J. Stat. Phys. 19 (1978) 25–52 (ratios of successive doubling intervals)",
];

/// The discretisation study of every located point, as the table states
/// it.
pub const LADDER_METHOD: &str = "Each located point is located again (to 1e-11 relative) on the convergence ladder of `tables/convergence.md`: the period map with RK4 at h, h/2, h/4 (h the table's grid step T/⌈T/0.01⌉, halved exactly) and with DOPRI5 at rtol 1e-8, 1e-10, 1e-12 (atol = rtol/100; Newton residual ≤ max(1e-9, 100 rtol), difference step in the parameter max(1e-6, √rtol)), each by continuing its own branch from a nearby branch point to the first bifurcation of the same type (`analysis::relocate_bifurcation`). Every rung carries the table's stated error, 1e-8 × |value|; a rung agrees with the RK4-h rung when they differ by at most 3 √(σ_ref² + σ_i²), and a point that does not agree is given the widened error √(σ² + δ²), δ the largest difference (the rule of `tables/convergence.md`). The observed order and the Richardson error of the RK4 rungs are shown where the differences stand above rounding.";

/// What the table computes beside the branches: the printed variant's
/// Figure 8 fresh F sweep, and every point on the discretisation ladder.
#[derive(Debug, Clone)]
pub struct TableData {
    /// The branches of every variant, in [`Variant::ALL`] order.
    pub variants: Vec<VariantBranches>,
    /// Every located point on the discretisation ladder, in table order.
    pub ladders: Vec<PointLadder>,
    /// The first escaped value of the printed variant's fresh F sweep, with
    /// the grid step.
    pub printed_first_escape: Option<f64>,
}

/// The table (registry id `bifurcations`).
#[derive(Debug, Clone, Copy)]
pub struct BifurcationTable;

/// The first value of a fresh sweep whose run escapes.
pub fn first_escape(panel: &Panel) -> Option<f64> {
    panel
        .sweeps
        .first()?
        .iter()
        .zip(&panel.values)
        .find(|(o, _)| o.run.orbit.escape.is_some())
        .map(|(_, v)| *v)
}

/// The manifest facts: located points per variant.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Located bifurcation points per variant (all panels).
    pub points: std::collections::BTreeMap<&'static str, usize>,
    /// The printed variant's first escaped F in the fresh sweep.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub printed_first_escape: Option<f64>,
}

impl Artifact for BifurcationTable {
    const REPRODUCES: &'static str = "Beyond the paper: every fold, period doubling and Neimark–Sacker point of the continued branches of Figure 8 (F, Kc), every variant, with multipliers and the Liouville check";
    type Settings = Settings;
    type Data = TableData;
    type Summary = Summary;

    fn settings(quality: Quality) -> Settings {
        settings(quality)
    }

    /// The branches of every variant (from the run's store, or computed and
    /// kept) and the printed variant's Figure 8 panels (likewise).
    fn compute(job: &Job<'_>, s: &Settings) -> Result<TableData, FigureError> {
        let mut variants = Vec::new();
        for v in Variant::ALL {
            job.check_cancelled()?;
            variants.push(job.branches(v)?.clone());
        }
        let printed = job.diagrams(Variant::Printed)?;
        let printed_first_escape = printed
            .iter()
            .find(|p| p.name == "f")
            .and_then(first_escape);
        let ctl = Control {
            cancel: Some(job.cancel),
            on_progress: None,
        };
        let ladders = job
            .evidence
            .point_ladders
            .or(|| ladders(job.params, &variants, s, &ctl))?
            .clone();
        Ok(TableData {
            variants,
            ladders,
            printed_first_escape,
        })
    }

    fn render(
        job: &Job<'_>,
        s: &Settings,
        data: &TableData,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let inputs = job.inputs();
        let md = render_markdown(&inputs, job.quality, s, data);
        let js = render_json(&inputs, job.quality, s, data);
        let files = table_files(job, "bifurcations", &md, &js)?;
        let summary = Summary {
            points: data
                .variants
                .iter()
                .map(|vb| {
                    (
                        vb.variant.name(),
                        vb.panels.iter().map(|p| p.detected.len()).sum(),
                    )
                })
                .collect(),
            printed_first_escape: data.printed_first_escape,
        };
        Ok((files, summary))
    }
}

#[cfg(test)]
mod tests {
    use serde_json::Value;

    use super::*;
    use crate::artifact::Scratch;

    #[test]
    fn quick_table_lists_every_variant_and_the_printed_statement() {
        let scratch = Scratch::new("bifurcations");
        // the branches continued 20 steps where the quick settings take
        // 150: they still locate points to put on the ladder (a fold and
        // doublings), at a fraction of the points to locate again; the
        // table's layout does not depend on how far the branches reach
        let short = Settings {
            max_steps: 20,
            ..settings(Quality::Quick)
        };
        let x0 = model::InitialState::PAPER.to_array();
        for v in Variant::ALL {
            let b = crate::compute::branches::compute(
                model::Params::default(),
                x0,
                v,
                &short,
                &[],
                &scratch.cancel,
            );
            scratch.evidence.branches.of(v).keep(b.unwrap());
        }
        let made = scratch.run::<BifurcationTable>(Variant::Printed).unwrap();
        assert_eq!(
            made.files,
            ["tables/bifurcations.md", "tables/bifurcations.json"]
        );
        let md = scratch.read("tables/bifurcations.md");
        for v in Variant::ALL {
            assert!(md.contains(&format!("### `{}`", v.name())), "{md}");
        }
        assert!(md.contains("Keller") && md.contains("Kuznetsov"));
        assert!(md.contains("As F grows"), "{md}");
        let js: Value = serde_json::from_str(&scratch.read("tables/bifurcations.json")).unwrap();
        assert_eq!(js["variants"].as_array().unwrap().len(), 4);
        assert!(!scratch.read("tables/bifurcations.json").contains("null"));
        // every located point is on the ladder, in both files
        let located: usize = js["variants"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|v| v["panels"].as_array().unwrap())
            .map(|p| p["points"].as_array().unwrap().len())
            .sum();
        assert!(located > 0, "{md}");
        let studied = js["variants"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|v| v["panels"].as_array().unwrap())
            .flat_map(|p| p["points"].as_array().unwrap())
            .filter(|p| {
                p["discretisation"]["rungs"]
                    .as_array()
                    .is_some_and(|r| r.len() == 6)
            })
            .count();
        assert_eq!(studied, located, "{js}");
        assert!(md.contains("## Discretisation"), "{md}");
        assert!(md.contains("points agree on every rung"), "{md}");
    }
}
