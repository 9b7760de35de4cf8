//! The sensitivity pass: one claim at the nominal [`Knobs`], then with each
//! cut-off it asked for moved by −25 % and +25 %, with the windows halved
//! if it read averages, and on every other rung of the convergence ladder
//! if it read integrated numbers; a finding whose verdict changes is
//! fragile, with the first move that changes it.

use super::context::Context;
use super::criteria::{self, Knobs};
use super::evaluators::Evaluator;
use super::on_attractor::reworded;
use super::results::ClaimResult;
use super::verdict::Finding;
use crate::error::FigureError;
use crate::ledger::Claim;

/// One claim at the nominal knobs, then with each cut-off it used moved by
/// [`criteria::MOVES`], if it read statistics with the windows halved, and
/// if it read the Table 1 spectra with each other rung's of the
/// convergence ladder ([`crate::compute::convergence`]);
/// a finding whose verdict changes under a move is marked fragile with the
/// first such move.
///
/// # Errors
/// The evaluator's.
pub(super) fn evaluate_one(
    ctx: &Context<'_>,
    claim: &Claim,
    ev: &Evaluator,
) -> Result<ClaimResult, FigureError> {
    let nominal = Knobs::nominal();
    let mut findings = (ev.evaluate)(ctx, claim, &nominal)?;
    let cutoffs = nominal.used();
    let statistical = nominal.is_statistical();
    let mut moves: Vec<Knobs> = cutoffs
        .iter()
        .flat_map(|&(name, _)| criteria::MOVES.map(|f| Knobs::moved(name, f)))
        .collect();
    if statistical {
        moves.push(Knobs::halved_windows());
    }
    let discretised = nominal.is_discretised();
    if discretised {
        let ladder = crate::settings::convergence(ctx.quality).ladder.ladder();
        moves.extend(
            ladder
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, r)| Knobs::on_rung(i, r.describe())),
        );
    }
    for k in moves {
        let again = (ev.evaluate)(ctx, claim, &k)?;
        for (f, g) in findings.iter_mut().zip(&again) {
            if f.fragile.is_none() && f.variant == g.variant && f.verdict != g.verdict {
                f.fragile = Some((k.describe_move(), g.verdict));
            }
        }
    }
    Ok(ClaimResult {
        claim: claim.clone(),
        rule: ev.rule,
        cutoffs,
        statistical,
        discretised,
        findings,
    })
}

/// Read the findings of `r` that rest on an escaping stated run again in
/// `reading` (a context on a variant's attractor), the same way
/// ([`evaluate_one`]), and attach each as [`Finding::on_attractor`].
///
/// # Errors
/// The evaluator's.
pub(super) fn reread(
    reading: &Context<'_>,
    ev: &Evaluator,
    r: &mut ClaimResult,
) -> Result<(), FigureError> {
    let escaped =
        |f: &Finding| f.start_escaped && f.variant.is_some_and(|v| reading.variants().contains(&v));
    if !r.findings.iter().any(escaped) {
        return Ok(());
    }
    let again = evaluate_one(reading, &r.claim, ev)?;
    for f in r.findings.iter_mut().filter(|f| escaped(f)) {
        f.on_attractor = again
            .findings
            .iter()
            .find(|g| g.variant == f.variant)
            .map(|g| Box::new(reworded(reading, g.clone())));
    }
    Ok(())
}
