//! A located bifurcation found again under other options
//! ([`relocate_bifurcation`]), for convergence ladders.

use crate::base::control::Control;
use crate::periodic::bifurcation_points::BifurcationPoint;
use crate::periodic::continuation::branch::Branch;
pub use crate::periodic::continuation::continue_orbit::RelocateError;
use crate::periodic::continuation::continue_orbit::relocate_on;
use crate::periodic::continuation::options::ContinuationOptions;
use crate::system::traits::Jacobian;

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
    relocate_on(&make, &branch.points, branch.period, point, opts, ctl)
}
