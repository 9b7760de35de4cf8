//! The predictor-corrector loop: [`continue_orbit`] from a guess to a stop.

use crate::base::control::Control;
use crate::base::error::{AnalysisError, require_finite_state};
use crate::base::sweep::Direction;
use crate::base::vector::norm_sq;
use crate::periodic::bifurcation_points::BifurcationPoint;
use crate::periodic::bifurcation_points::{BifurcationKind, TestFunctions, flip_vector};
use crate::periodic::continuation::branch::{Branch, BranchPoint, StopReason};
use crate::periodic::continuation::corrector::{Fail, Point, Problem, bordered, solve_at};
use crate::periodic::continuation::locate::locate_between;
use crate::periodic::continuation::options::ContinuationOptions;
use crate::periodic::periodic_orbit::{PeriodicOrbitError, sub};
use crate::periodic::shooting::{displaced, newton_points, unknowns_from};
use crate::periodic::symmetry::is_symmetric;
use crate::system::traits::Jacobian;

/// Continue the period-`k` orbit (`k = opts.orbit.period`) of the family
/// `make(p)` from the guess `guess` at `p0` (see the module docs for the
/// method): Newton at `p0` first, then pseudo-arclength steps until a stop
/// ([`StopReason`]), locating bifurcations on the way
/// ([`crate::periodic::bifurcation_points`]).
///
/// # Errors
/// [`PeriodicOrbitError::Analysis`] for bad options, a `p0` outside the
/// range, a guess that is not finite (`guess`), or a system without a forcing period; any failure of the Newton
/// iteration at `p0` ([`PeriodicOrbitError`]), including a singular
/// `[M − I | G_p]` at the start (a start on a fold).
///
/// ```
/// use analysis::{continue_orbit, BifurcationKind, ContinuationOptions, Direction};
/// use analysis::{Jacobian, OdeSystem, StopReason};
///
/// /// x' = p − x² + 0.1 cos t: stable orbits near √p, unstable ones near
/// /// −√p, joined at a fold near p = 0.
/// struct Saddle { p: f64 }
/// impl OdeSystem<1> for Saddle {
///     fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] { [self.p - x[0] * x[0] + 0.1 * t.cos()] }
///     fn forcing_period(&self) -> Option<f64> { Some(std::f64::consts::TAU) }
/// }
/// impl Jacobian<1> for Saddle {
///     fn jacobian(&self, _t: f64, x: &[f64; 1]) -> [[f64; 1]; 1] { [[-2.0 * x[0]]] }
/// }
///
/// let opts = ContinuationOptions {
///     direction: Direction::Backward,
///     ..ContinuationOptions::in_range(-1.0, 1.0)
/// };
/// let branch = continue_orbit(|p| Saddle { p }, 1.0, [1.0], &opts).unwrap();
/// let fold = &branch.bifurcations[0];
/// assert_eq!(fold.kind, BifurcationKind::Fold);
/// assert!(fold.p.abs() < 0.01);
/// // back to p = 1 on the unstable branch
/// assert_eq!(branch.stop, StopReason::RangeEnd { p: 1.0 });
/// assert!(!branch.points.last().unwrap().orbit.stable);
/// ```
pub fn continue_orbit<F, S, const N: usize>(
    make: F,
    p0: f64,
    guess: [f64; N],
    opts: &ContinuationOptions,
) -> Result<Branch<N>, PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    continue_orbit_with(make, p0, guess, opts, &Control::default())
}

/// [`continue_orbit`] under a [`Control`]: the cancel flag is polled before
/// every continuation step, and progress ticks once per step.
///
/// # Errors
/// As [`continue_orbit`], and [`PeriodicOrbitError::Analysis`] with
/// [`AnalysisError::Cancelled`] once the flag is set (nothing of the branch
/// is returned).
pub fn continue_orbit_with<F, S, const N: usize>(
    make: F,
    p0: f64,
    guess: [f64; N],
    opts: &ContinuationOptions,
    ctl: &Control<'_>,
) -> Result<Branch<N>, PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    opts.validate()?;
    require_finite_state(&guess).map_err(|e| e.renamed("guess"))?;
    continue_from(make, p0, Start::Guess(guess), opts, ctl)
}

/// Where a continuation starts: one guess of the first section point, or
/// the section points of an orbit already known (for multiple shooting
/// the unknowns then need no chained integration).
pub(crate) enum Start<const N: usize> {
    Guess([f64; N]),
    Points(Vec<[f64; N]>),
}

/// [`continue_orbit_with`] from a [`Start`] (options already checked for
/// a guess).
pub(crate) fn continue_from<F, S, const N: usize>(
    make: F,
    p0: f64,
    start: Start<N>,
    opts: &ContinuationOptions,
    ctl: &Control<'_>,
) -> Result<Branch<N>, PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    opts.validate()?;
    if !(p0 >= opts.p_min && p0 <= opts.p_max) {
        return Err(AnalysisError::invalid("p0", p0, "in [p_min, p_max]").into());
    }
    let pb = Problem { make: &make, opts };
    let guess = match &start {
        Start::Guess(g) => *g,
        Start::Points(xs) => xs[0],
    };
    let to_err = |f: Fail<N>, x: [f64; N]| f.into_error(x, 0);
    // the start: Newton at p0, then the tangent from (M − I) τx = −G_p
    let base = pb.grid_at(p0).map_err(|f| to_err(f, guess))?;
    let sys0 = make(p0);
    let xs = match start {
        Start::Guess(g) => unknowns_from(&sys0, &base, g, pb.n_pts()).map_err(|escape| {
            PeriodicOrbitError::Escaped {
                iteration: 0,
                escape,
            }
        })?,
        Start::Points(xs) => pb.unknowns_of(&xs),
    };
    let (xs, _, iterations) = newton_points(&sys0, &base, xs, &opts.orbit)?;
    let x0 = xs[0];
    let sign = match opts.direction {
        Direction::Forward => 1.0,
        Direction::Backward => -1.0,
    };
    let dim = pb.dim();
    let mut seed = vec![0.0; dim + 1];
    seed[dim] = sign;
    let e = pb.eval(&base, &xs, p0).map_err(|f| to_err(f, x0))?;
    let n_pts = xs.len();
    let start = Point {
        a: bordered(&e, &seed, n_pts),
        xs,
        p: p0,
        eval_mono: e.mono,
        grid: e.grid,
        iterations,
    };
    let mut tau = pb.tangent(&start, &seed).map_err(|f| to_err(f, x0))?;
    let first = pb.branch_point(&start).map_err(|f| to_err(f, x0))?;
    let mut tests = TestFunctions::of(&first.orbit.multipliers);
    let mut points = vec![first];
    let mut bifurcations = Vec::new();
    let mut cur = start;
    let mut ds = opts.ds;
    let mut stop = StopReason::StepLimit;
    'steps: for _ in 0..opts.max_steps {
        ctl.check().map_err(AnalysisError::from)?;
        // one step: shrink ds until the corrector converges
        let (next, base) = loop {
            let pred = (displaced(&cur.xs, &tau, ds), cur.p + ds * tau[dim]);
            let attempt = pb
                .grid_at(pred.1)
                .and_then(|base| pb.correct(&base, pred, &tau).map(|pt| (pt, base)));
            match attempt {
                Ok(ok) => break ok,
                Err(f) => {
                    if ds <= opts.ds_min {
                        stop = match f {
                            Fail::Escaped(e) => StopReason::Escaped(e),
                            Fail::NoConvergence(residual) => {
                                StopReason::NewtonFailed { p: cur.p, residual }
                            }
                            Fail::Singular | Fail::Invalid(_) => StopReason::NewtonFailed {
                                p: cur.p,
                                residual: f64::NAN,
                            },
                        };
                        break 'steps;
                    }
                    ds = (0.5 * ds).max(opts.ds_min);
                }
            }
        };
        let outside = next.p < opts.p_min || next.p > opts.p_max;
        let (next, base) = if outside {
            let end = if next.p > opts.p_max {
                opts.p_max
            } else {
                opts.p_min
            };
            match solve_at(&pb, &cur, &next, end) {
                Some(r) => r,
                None => {
                    stop = StopReason::NewtonFailed {
                        p: cur.p,
                        residual: f64::NAN,
                    };
                    break 'steps;
                }
            }
        } else {
            (next, base)
        };
        let Ok(bp) = pb.branch_point(&next) else {
            stop = StopReason::NewtonFailed {
                p: cur.p,
                residual: f64::NAN,
            };
            break 'steps;
        };
        let new_tests = TestFunctions::of(&bp.orbit.multipliers);
        // the tangent at the new point: a fold turns the parameter back, a
        // branch point does not
        let next_tau = pb.tangent(&next, &tau).ok();
        if opts.detect {
            for kind in tests.changes(&new_tests) {
                if let Some(mut b) = locate_between(&pb, &base, &cur, &tau, ds, &next, kind) {
                    let turns = next_tau.as_ref().is_none_or(|t| t[dim] * tau[dim] <= 0.0);
                    if kind == BifurcationKind::Fold && !turns {
                        // the located orbit is known only to about
                        // residual_tol^(1/3) along the critical direction
                        // (the residual is cubic in it at a pitchfork), so
                        // the regular branch points either side also decide
                        let regular = |q: &BranchPoint<N>| is_symmetric(&make(q.p), &q.orbit);
                        let sides = points.last().is_some_and(regular) && regular(&bp);
                        b.kind = if sides || is_symmetric(&make(b.p), &b.orbit) {
                            BifurcationKind::Pitchfork
                        } else {
                            BifurcationKind::BranchPoint
                        };
                        b.eigenvector = flip_vector(&b.orbit.monodromy, b.critical.re);
                    }
                    if opts.refine_branch_points
                        && matches!(
                            b.kind,
                            BifurcationKind::Pitchfork | BifurcationKind::BranchPoint
                        )
                    {
                        b = refined(&make, opts, &points, &bp, b, ds, ctl)?;
                    }
                    let kind = b.kind;
                    if b.p >= opts.p_min && b.p <= opts.p_max {
                        bifurcations.push(b);
                        if opts.stop_at == Some(kind) {
                            points.push(bp);
                            stop = StopReason::Bifurcation(kind);
                            break 'steps;
                        }
                    }
                }
            }
        }
        tests = new_tests;
        points.push(bp);
        if outside {
            stop = StopReason::RangeEnd { p: next.p };
            break;
        }
        let Some(t) = next_tau else {
            stop = StopReason::NewtonFailed {
                p: next.p,
                residual: f64::NAN,
            };
            break;
        };
        ds = opts.next_step(ds, next.iterations);
        tau = t;
        cur = next;
        ctl.tick();
    }
    Ok(Branch {
        period: opts.orbit.period,
        points,
        bifurcations,
        stop,
    })
}

/// `b` located again by a local continuation with short steps
/// ([`crate::relocate_bifurcation`]) on the branch so far (`points`, then `bp`),
/// if that finds a point of the same kind within the step `ds` of it whose
/// critical multiplier is nearer +1; else `b` as it is ([`ContinuationOptions::refine_branch_points`]).
///
/// # Errors
/// Cancellation only: a local continuation that fails otherwise keeps `b`.
fn refined<S, const N: usize>(
    make: &dyn Fn(f64) -> S,
    opts: &ContinuationOptions,
    points: &[BranchPoint<N>],
    bp: &BranchPoint<N>,
    b: BifurcationPoint<N>,
    ds: f64,
    ctl: &Control<'_>,
) -> Result<BifurcationPoint<N>, PeriodicOrbitError<N>>
where
    S: Jacobian<N>,
{
    let so_far: Vec<BranchPoint<N>> = points.iter().chain(std::iter::once(bp)).cloned().collect();
    match relocate_on(make, &so_far, opts.orbit.period, &b, opts, ctl) {
        // kept only where its critical multiplier is nearer +1 than the
        // first location's: the second location must be the better one
        Ok(r)
            if r.kind == b.kind
                && (r.p - b.p).abs() <= ds.abs()
                && (r.critical.re - 1.0).hypot(r.critical.im)
                    < (b.critical.re - 1.0).hypot(b.critical.im) =>
        {
            Ok(r)
        }
        Err(RelocateError::Continuation(PeriodicOrbitError::Analysis(e)))
            if ctl.check().is_err() =>
        {
            Err(PeriodicOrbitError::Analysis(e))
        }
        _ => Ok(b),
    }
}

/// Why [`relocate_bifurcation`](crate::relocate_bifurcation) found no point.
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

/// [`crate::relocate_bifurcation`] on the branch points `points` of a
/// period-`period` branch (see there for the method).
pub(crate) fn relocate_on<S, const N: usize>(
    make: &dyn Fn(f64) -> S,
    points: &[BranchPoint<N>],
    period: usize,
    point: &BifurcationPoint<N>,
    opts: &ContinuationOptions,
    ctl: &Control<'_>,
) -> Result<BifurcationPoint<N>, RelocateError<N>>
where
    S: Jacobian<N>,
{
    let p_star = point.p;
    let gap = 1e-3 * p_star.abs().max(1e-3);
    let x_star = point.orbit.x();
    let dist =
        |b: &BranchPoint<N>| ((b.p - p_star).powi(2) + norm_sq(&sub(&b.orbit.x(), &x_star))).sqrt();
    // the pair of consecutive branch points the point was located between
    // (the smallest sum of distances to it), then back along the branch to
    // the first point at least `gap` away in the parameter
    let pair = (1..points.len()).min_by(|&a, &b| {
        (dist(&points[a - 1]) + dist(&points[a]))
            .total_cmp(&(dist(&points[b - 1]) + dist(&points[b])))
    });
    let start = pair
        .and_then(|i| {
            points[..i]
                .iter()
                .rev()
                .find(|b| (b.p - p_star).abs() >= gap)
        })
        .or_else(|| {
            points
                .iter()
                .filter(|b| (b.p - p_star).abs() >= gap)
                .min_by(|a, b| dist(a).total_cmp(&dist(b)))
        })
        .ok_or(RelocateError::NoStart)?;
    let w = (p_star - start.p).abs();
    let mut o = *opts;
    o.orbit.period = period;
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
    // the local steps are short already: no second refinement
    o.refine_branch_points = false;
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
