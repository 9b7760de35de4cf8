//! Every located bifurcation point of the continued branches located again
//! on the convergence ladder: the period map with RK4 at h, h/2, h/4 and
//! with DOPRI5 at three tolerances, each rung continuing its own branch
//! from a nearby branch point to the first bifurcation of the same type
//! ([`analysis::relocate_bifurcation`]), judged by the convergence table's
//! rule.

use analysis::{
    convergence_study, relocate_bifurcation, sweep, AnalysisError, Control, ConvergenceOptions,
    ConvergenceStudy, Direction, Dopri5Tolerances, Estimate, Integrator, PeriodicOrbitError,
    QuantityKind, RelocateError, StrobeIntegrator,
};
use model::{Params, Variant};

use crate::compute::branches::{continuation_options, Detected, PanelBranches, VariantBranches};
use crate::compute::family::family;
use crate::error::FigureError;
use crate::settings::branches::Settings;

/// The relative parameter tolerance a point is located to again on each
/// rung of the discretisation ladder: a thousandth of the table's own
/// (`1e-8`), so that the location does not blur what the integrator moves.
pub const RELOCATE_TOL: f64 = 1e-11;

/// One located point on the discretisation ladder.
#[derive(Debug, Clone)]
pub struct PointLadder {
    /// The variant.
    pub variant: Variant,
    /// The panel's parameter (JSON name).
    pub parameter: &'static str,
    /// Index of the point in its panel's [`PanelBranches::detected`].
    pub index: usize,
    /// The study (one quantity: the value).
    pub study: ConvergenceStudy,
}

/// The ladder of one point: `relocate_bifurcation` on every rung.
///
/// # Errors
/// Cancellation (a rung that cannot locate the point is a missing value
/// with its reason, not an error).
pub fn point_ladder(
    params: Params,
    variant: Variant,
    pb: &PanelBranches,
    d: &Detected,
    s: &Settings,
    ctl: &Control<'_>,
) -> Result<ConvergenceStudy, FigureError> {
    let make = family(params, variant, pb.name)?;
    let branch = &pb.curves[d.curve].branch;
    let base = continuation_options(s, pb.range, Direction::Forward);
    let stated = base.locate_tol * d.point.p.abs();
    let opts = ConvergenceOptions {
        h: d.point.orbit.grid.h,
        ..Default::default()
    };
    let study = convergence_study(
        &opts,
        &[QuantityKind::Deterministic],
        |rung| {
            let mut c = base;
            c.locate_tol = RELOCATE_TOL;
            match *rung {
                Integrator::Rk4 { h } => c.orbit.strobe.dt = h,
                Integrator::Dopri5 { rtol, atol } => {
                    c.orbit.strobe.integrator = StrobeIntegrator::Dopri5(Dopri5Tolerances {
                        rtol,
                        atol,
                        ..Default::default()
                    });
                    c.orbit.residual_tol = c.orbit.residual_tol.max(100.0 * rtol);
                    c.fd_step = c.fd_step.max(rtol.sqrt());
                }
            }
            match relocate_bifurcation(make, branch, &d.point, &c, ctl) {
                Ok(b) => Ok(Ok(vec![Estimate {
                    value: b.p,
                    error: stated,
                }])),
                Err(RelocateError::Continuation(PeriodicOrbitError::Analysis(
                    e @ AnalysisError::Cancelled(_),
                ))) => Err(e),
                Err(e) => Ok(Err(e.to_string())),
            }
        },
        ctl,
    )?;
    Ok(study)
}

/// The ladders of every located point of `variants`, in table order.
///
/// # Errors
/// Cancellation.
pub fn ladders(
    params: Params,
    variants: &[VariantBranches],
    s: &Settings,
    ctl: &Control<'_>,
) -> Result<Vec<PointLadder>, FigureError> {
    let jobs: Vec<(usize, usize, usize)> = variants
        .iter()
        .enumerate()
        .flat_map(|(v, vb)| {
            vb.panels
                .iter()
                .enumerate()
                .flat_map(move |(p, pb)| (0..pb.detected.len()).map(move |i| (v, p, i)))
        })
        .collect();
    let studies = sweep(
        &jobs,
        |_, (v, p, i)| {
            let vb = &variants[v];
            let pb = &vb.panels[p];
            point_ladder(params, vb.variant, pb, &pb.detected[i], s, ctl)
        },
        ctl,
    )?;
    jobs.iter()
        .zip(studies)
        .map(|(&(v, p, index), study)| {
            Ok(PointLadder {
                variant: variants[v].variant,
                parameter: variants[v].panels[p].name,
                index,
                study: study?,
            })
        })
        .collect()
}
