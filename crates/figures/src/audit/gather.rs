//! The audit's evidence, computed before it judges: every data set of the
//! run's [`EvidenceStore`](crate::evidence::EvidenceStore) the claims
//! read, kept where a figure of the run kept it and computed here (with
//! the figure's function and settings) where none did: Figure 7's sweeps,
//! Figure 8's diagrams and the planes of the variants without figures,
//! the planes at half the step of every variant, the tables' data, and the
//! same for the second reading of a variant whose stated run escapes (from
//! a point of its bounded Table 1 attractor, into
//! [`EvidenceStore::on_attractor_of`](crate::evidence::EvidenceStore::on_attractor_of)).
//! What is left for [`run`](super::run) is judging: the claims' own short
//! runs and the comparisons.

use super::context::Context;
use crate::error::FigureError;

/// Compute (or find kept) the evidence every judged variant's claims read.
/// An error other than cancellation keeps nothing and is not returned: the
/// claim that reads that data meets it again and reports it in its finding,
/// as without this step.
///
/// # Errors
/// [`FigureError::Cancelled`] after Ctrl-C.
pub fn gather(ctx: &Context<'_>) -> Result<(), FigureError> {
    for &v in ctx.variants() {
        kept(ctx, ctx.lyapunov_sweeps(v))?;
        kept(ctx, ctx.bifurcation(v))?;
        kept(ctx, ctx.branches(v))?;
        kept(ctx, ctx.planes(v))?;
        kept(ctx, ctx.planes_half_step(v))?;
    }
    kept(ctx, ctx.fig7_ladder())?;
    kept(ctx, ctx.bifurcation_ladders())?;
    kept(ctx, ctx.spectra())?;
    kept(ctx, ctx.convergence())?;
    if ctx.start_description().is_some() {
        // a reading on an attractor reads no basin map
        return Ok(());
    }
    kept(ctx, ctx.basins())?;
    match super::attractor_readings(ctx) {
        Ok(readings) => readings.iter().try_for_each(gather),
        // as any other error here: the judging meets it and says so
        Err(e) => kept::<()>(ctx, Err(e)),
    }
}

/// `Ok` unless cancelled (an error that says so, or the flag set).
fn kept<T>(ctx: &Context<'_>, r: Result<T, FigureError>) -> Result<(), FigureError> {
    match r {
        Err(FigureError::Cancelled) => Err(FigureError::Cancelled),
        _ => ctx.check_cancelled(),
    }
}
