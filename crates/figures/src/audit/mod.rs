//! The audit: every claim of the paper (`paper/claims.json`) evaluated
//! under every model variant by calling the analysis code, with a verdict
//! and a one-line reason built from the computed numbers.
//!
//! Each claim id has exactly one [`Evaluator`] in [`EVALUATORS`]; a test
//! checks the two lists match. An evaluator returns [`Finding`]s: one per
//! variant, or one variant-independent finding for statements of the paper
//! about itself (an internal inconsistency). Nothing here compares with a
//! typed-in answer: the only numbers from the paper are those read from the
//! ledger.
//!
//! Verdicts:
//! * `reproduced` — the computation agrees within the printed tolerance (or
//!   the qualitative test passes);
//! * `not reproduced` — it does not;
//! * `inconsistent` — the paper's own statements disagree with each other;
//! * `not applicable` — the claim presupposes something the variant lacks
//!   (e.g. an attractor, when the variant escapes);
//! * `not checkable` — nothing to compute (a schematic, an uncited benchmark).
//!
//! A finding that rests on the escaping run from the stated initial
//! condition is read again on the variant's bounded attractor
//! ([`Finding::on_attractor`]) and counted by that reading ([`Tally`]):
//! *fails only from the stated initial condition* where it holds there,
//! *not reproduced* where it fails there too. Rows of ledger kind
//! `finding` (this reproduction's own results) are shown, never counted or
//! ranked.
//!
//! The rooms: `verdict.rs` (the verdicts and findings), `criteria.rs`
//! (the criteria written once, and the [`Knobs`] that name every
//! cut-off), `context.rs` (the inputs, the run's evidence store and the
//! audit's own runs), `rungs.rs` (its data as the knobs ask: reported or
//! a rung's), `gather.rs` (the evidence computed before judging), one
//! module per group of claims
//! (`equilibrium_claims.rs`, `linearisation_claims.rs`, `dynamics_claims.rs`, `spectrum_claims.rs`,
//! `sweep_claims.rs` and `fig7_vs_fig8.rs` for Figure 7,
//! `bifurcation_claims.rs` with `diagram_runs.rs` (Figure 8's panels read
//! as class runs), `plane_claims.rs`, `paper_claims.rs` for the
//! paper against itself, `finding_claims.rs` for the rows the first
//! ledger lacked and this reproduction's own findings), `on_attractor.rs`
//! (the second reading of a variant whose stated run escapes: from a point
//! of its bounded Table 1 attractor), `evaluators.rs` (the evaluator list, one per
//! claim id, and the coverage of the ledger), `sensitivity.rs` (each
//! claim at the nominal cut-offs and with every one moved), `results.rs`
//! (what an audit found), `headline.rs` (the bottom line and the executive
//! summary), `render.rs` (Markdown and JSON: `AUDIT.md`, a
//! page per claim, `audit.json`) and `picture.rs` (the verdicts in one
//! picture).
//!
//! The audit reads the figures' data through [`crate::compute`] and the
//! run's [`crate::evidence::EvidenceStore`], and the equilibrium table and
//! Figure 6's twin runs from their modules; no figure module imports it.

mod bifurcation_claims;
mod context;
pub mod criteria;
mod diagram_runs;
mod dynamics_claims;
mod equilibrium_claims;
mod evaluators;
mod fig7_vs_fig8;
mod finding_claims;
mod gather;
mod glossary;
mod hair;
mod headline;
mod linearisation_claims;
mod markdown;
mod on_attractor;
mod paper_claims;
mod picture;
mod plane_claims;
mod render;
mod results;
mod rungs;
mod sensitivity;
mod spectrum_claims;
mod sweep_claims;
#[cfg(test)]
mod tests;
mod verdict;

pub use context::Context;
pub use criteria::Knobs;
pub use evaluators::{coverage, evaluator, Coverage, Evaluator, EVALUATORS};
pub use fig7_vs_fig8::{disagreements_csv, fig7_vs_fig8, Comparison, Disagreement};
pub use gather::gather;
pub use markdown::claim_page_name;
pub use picture::{write_picture, VerdictGrid};
pub use render::{claim_page, to_json, to_markdown};
pub use results::{Audit, ClaimResult};
pub use rungs::PLANE_RUNG;
pub use verdict::{verdict_if, Finding, Findings, Tally, Verdict};

use model::Variant;

use crate::error::FigureError;
use crate::ledger::Claim;
use sensitivity::{evaluate_one, reread};

/// Evaluate every claim of the ledger.
///
/// # Errors
/// [`FigureError::Coverage`] if a claim has no evaluator or an evaluator no
/// claim; otherwise the first evaluator's error.
pub fn run(ctx: &Context<'_>) -> Result<Audit, FigureError> {
    let cov = coverage(ctx.ledger);
    if !cov.is_complete() {
        return Err(FigureError::Coverage {
            claims_without_evaluator: cov.claims_without_evaluator,
            evaluators_without_claim: cov.evaluators_without_claim,
        });
    }
    evaluate(ctx, &ctx.ledger.claims)
}

/// The claims judged on sweeps from the initial condition (Figure 7's,
/// Figure 8's, the planes, the branches continued from Figure 8's
/// diagrams): each sweep's range holds Table 1's value, so where a
/// variant's stated run escapes at Table 1 the sweep rests on that
/// escaping start too, and its findings are read again from the attractor
/// point like the claims on the Table 1 run itself.
pub const SWEPT: &[&str] = &[
    "fig4.low_damping",
    "fig7a.F_onset",
    "fig7b.zeta_collapse",
    "fig7c.Kc_rise_fall",
    "fig7c.excessive_coupling",
    "fig7d.omega_s_competition",
    "fig7.robust",
    "fig8.small_periodic",
    "fig8a.period_doubling",
    "fig8a.dense_cloud",
    "fig8c.low_Kc_cycle",
    "fig8c.high_Kc_chaos",
    "fig8b.windows",
    "fig8d.cs_onset",
    "fig8.matches_lyapunov",
    "concl.period_doubling",
];

/// Read again, on the variant's bounded attractor, every finding that
/// rests on an escaping stated run ([`Finding::start_escaped`], and every
/// finding of a [`SWEPT`] claim for a variant whose stated run escapes at
/// Table 1), if any does. Where no attractor point can be computed (e.g.
/// the basin map fails for the parameters), the finding keeps its verdict
/// and its reason says why it was not read again.
///
/// # Errors
/// Cancellation; an evaluator's error in a reading.
fn read_on_attractors(ctx: &Context<'_>, results: &mut [ClaimResult]) -> Result<(), FigureError> {
    for r in results
        .iter_mut()
        .filter(|r| SWEPT.contains(&r.claim.id.as_str()))
    {
        for f in &mut r.findings {
            if f.variant.is_some_and(|v| ctx.escapes_at_table1(v)) {
                f.start_escaped = true;
            }
        }
    }
    let escaped = |r: &ClaimResult| r.findings.iter().any(|f| f.start_escaped);
    if !results.iter().any(escaped) {
        return Ok(());
    }
    let readings = match attractor_readings(ctx) {
        Ok(r) => r,
        Err(FigureError::Cancelled) => return Err(FigureError::Cancelled),
        Err(e) => {
            for f in results.iter_mut().flat_map(|r| &mut r.findings) {
                if f.start_escaped {
                    f.reason += &format!("; not read on an attractor: {e}");
                }
            }
            return Ok(());
        }
    };
    for r in results.iter_mut().filter(|r| escaped(r)) {
        ctx.check_cancelled()?;
        let ev = evaluator(&r.claim.id).expect("evaluated above");
        for reading in &readings {
            reread(reading, ev, r)?;
        }
    }
    Ok(())
}

/// The reading on the attractor of every variant that has one
/// ([`Context::on_attractor`]), each with its own evidence store
/// ([`crate::evidence::EvidenceStore::on_attractor_of`]: filled by [`gather`] where the
/// audit's evidence step ran).
pub(super) fn attractor_readings<'b>(
    ctx: &'b Context<'_>,
) -> Result<Vec<Context<'b>>, FigureError> {
    let mut out = Vec::new();
    for &v in ctx.variants() {
        out.extend(ctx.on_attractor(v, ctx.evidence.on_attractor_of(v))?);
    }
    Ok(out)
}

/// Evaluate the given claims (no coverage check: for partial audits).
///
/// # Errors
/// [`FigureError::Coverage`] naming a claim without evaluator; otherwise
/// the first evaluator's error.
pub fn evaluate(ctx: &Context<'_>, claims: &[Claim]) -> Result<Audit, FigureError> {
    let bar = ctx.progress.bar(claims.len() as u64, "audit");
    let mut results = Vec::new();
    for claim in claims {
        ctx.check_cancelled()?;
        bar.set_message(claim.id.clone());
        let ev = evaluator(&claim.id).ok_or_else(|| FigureError::Coverage {
            claims_without_evaluator: vec![claim.id.clone()],
            evaluators_without_claim: vec![],
        })?;
        results.push(evaluate_one(ctx, claim, ev)?);
        bar.inc(1);
    }
    read_on_attractors(ctx, &mut results)?;
    bar.finish_and_clear();
    Ok(Audit {
        quality: ctx.quality,
        inputs: model::Inputs {
            params: ctx.params,
            initial: ctx.initial,
        },
        results,
        bounded: Variant::ALL
            .iter()
            .copied()
            .filter(|&v| !ctx.escapes_at_table1(v))
            .collect(),
    })
}
