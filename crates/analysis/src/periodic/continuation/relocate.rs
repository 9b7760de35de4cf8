//! A located bifurcation found again under other options
//! ([`relocate_bifurcation`]), for convergence ladders.

use crate::base::control::Control;
use crate::base::sweep::Direction;
use crate::base::vector::norm_sq;
use crate::periodic::bifurcation_points::BifurcationPoint;
use crate::periodic::continuation::branch::{Branch, BranchPoint, StopReason};
use crate::periodic::continuation::continue_orbit::{Start, continue_from};
use crate::periodic::continuation::options::ContinuationOptions;
use crate::periodic::periodic_orbit::{PeriodicOrbitError, sub};
use crate::system::traits::Jacobian;

/// Why [`relocate_bifurcation`] found no point.
#[derive(Debug, Clone, PartialEq)]
pub enum RelocateError<const N: usize> {
    /// The branch has no point far enough from the bifurcation (at least
    /// `1e-3 max(|p*|, 1e-3)` away in `p`) to start from.
    NoStart,
    /// The local continuation failed.
    Continuation(PeriodicOrbitError<N>),
    /// The local branch ended (why: the stop) without a bifurcation of the
    /// kind.
    NotFound(StopReason<N>),
}

impl<const N: usize> std::fmt::Display for RelocateError<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoStart => f.write_str("no branch point to start the local continuation from"),
            Self::Continuation(e) => write!(f, "the local continuation failed: {e}"),
            Self::NotFound(stop) => {
                write!(f, "not found on the local branch (it {stop})")
            }
        }
    }
}

/// Locate a bifurcation point found on `branch` again under other options
/// (another integrator or step of the map, another tolerance): the
/// evidence that its value does not move with the discretisation
/// ([`crate::evidence::convergence`]).
///
/// # Method
/// The start is the branch point before the pair of consecutive points
/// the bifurcation was located between (the pair nearest to it in
/// `(x, p)`), or an earlier one, the first at least
/// `w₀ = 1e-3 max(|p*|, 1e-3)` away from `p*` in the parameter. It is
/// corrected onto the branch under `opts` (Newton at its `p`), and the
/// branch is continued from there towards `p*` (the direction of
/// `p* − p_start`, which leads to a fold from the side the branch came
/// from) on the range `p_start … p*` widened by `w = |p* − p_start|` on
/// each side, with `ds` at most a quarter of the start's distance to the
/// point in `(x, p)`, until the first bifurcation of `point.kind` is located
/// ([`ContinuationOptions::stop_at`]) to `opts.locate_tol`. `opts.orbit.period`
/// and `opts.orbit.winding` are taken from the branch.
///
/// # Errors
/// [`RelocateError`]: no start point, a failed continuation (including a
/// cancelled one), or no bifurcation of the kind before the local branch
/// ended.
pub fn relocate_bifurcation<F, S, const N: usize>(
    make: F,
    branch: &Branch<N>,
    point: &BifurcationPoint<N>,
    opts: &ContinuationOptions,
    ctl: &Control<'_>,
) -> Result<BifurcationPoint<N>, RelocateError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    let p_star = point.p;
    let gap = 1e-3 * p_star.abs().max(1e-3);
    let x_star = point.orbit.x();
    let dist =
        |b: &BranchPoint<N>| ((b.p - p_star).powi(2) + norm_sq(&sub(&b.orbit.x(), &x_star))).sqrt();
    let pts = &branch.points;
    // the pair of consecutive branch points the point was located between
    // (the smallest sum of distances to it), then back along the branch to
    // the first point at least `gap` away in the parameter
    let pair = (1..pts.len()).min_by(|&a, &b| {
        (dist(&pts[a - 1]) + dist(&pts[a])).total_cmp(&(dist(&pts[b - 1]) + dist(&pts[b])))
    });
    let start = pair
        .and_then(|i| pts[..i].iter().rev().find(|b| (b.p - p_star).abs() >= gap))
        .or_else(|| {
            pts.iter()
                .filter(|b| (b.p - p_star).abs() >= gap)
                .min_by(|a, b| dist(a).total_cmp(&dist(b)))
        })
        .ok_or(RelocateError::NoStart)?;
    let w = (p_star - start.p).abs();
    let mut o = *opts;
    o.orbit.period = branch.period;
    o.orbit.winding = start.orbit.winding;
    o.p_min = start.p.min(p_star) - w;
    o.p_max = start.p.max(p_star) + w;
    o.direction = if p_star > start.p {
        Direction::Forward
    } else {
        Direction::Backward
    };
    // steps of a quarter of the distance to the point in (x, p): a fold
    // lies further along the branch than its distance in p alone
    o.ds_max = (dist(start) / 4.0).clamp(o.ds_min, opts.ds_max.max(o.ds_min));
    o.ds = o.ds.clamp(o.ds_min, o.ds_max);
    o.detect = true;
    o.stop_at = Some(point.kind);
    let local = continue_from(
        make,
        start.p,
        Start::Points(start.orbit.points.clone()),
        &o,
        ctl,
    )
    .map_err(RelocateError::Continuation)?;
    let stop = local.stop.clone();
    local
        .bifurcations
        .into_iter()
        .find(|b| b.kind == point.kind)
        .ok_or(RelocateError::NotFound(stop))
}
