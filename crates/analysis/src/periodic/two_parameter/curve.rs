//! The predictor-corrector loop of a two-parameter curve:
//! [`continue_curve`] from a located one-parameter point to a stop, with
//! what it returns.

use crate::base::control::Control;
use crate::base::error::AnalysisError;
use crate::base::sweep::Direction;
use crate::integrate::outcome::Escape;
use crate::periodic::arclength::{dot_w, flat};
use crate::periodic::bifurcation_points::{BifurcationKind, BifurcationPoint};
use crate::periodic::continuation::corrector::Fail;
use crate::periodic::periodic_orbit::PeriodicOrbitError;
use crate::periodic::shooting::displaced;
use crate::periodic::strobe::StrobeGrid;
use crate::periodic::two_parameter::codim2::{Codim2Kind, Codim2Point, between, secondary};
use crate::periodic::two_parameter::corrector::Point;
pub use crate::periodic::two_parameter::curve_point::CurvePoint;
use crate::periodic::two_parameter::defining::{
    Border, initial_border, test_matrix, updated_border,
};
use crate::periodic::two_parameter::evaluate::Family;
use crate::periodic::two_parameter::locate::refine;
use crate::periodic::two_parameter::options::CurveOptions;
use crate::system::traits::Jacobian;

/// Why a curve stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveStop<const N: usize> {
    /// The curve left the box; the last point is on its edge at `(a, b)`.
    RangeEnd {
        /// First parameter of the last point.
        a: f64,
        /// Second parameter of the last point.
        b: f64,
    },
    /// The corrector's trajectory escaped at the smallest step.
    Escaped(Escape<N>),
    /// The corrector failed at the smallest step.
    NewtonFailed {
        /// First parameter of the last point.
        a: f64,
        /// Second parameter of the last point.
        b: f64,
        /// The corrector's last residual (NaN if none).
        residual: f64,
    },
    /// `max_steps` were taken.
    StepLimit,
    /// The curve came back to its start: `shift = 0` a closed curve;
    /// `shift = j > 0` to the same orbit started from its `j`-th section
    /// point (a period-`k` curve that passed through an orbit of lower
    /// period, e.g. where a fold curve of doubled orbits is born on a flip
    /// curve, and retraced itself with the section points relabelled).
    Closed {
        /// Which phase shift of the start it came back to.
        shift: usize,
    },
}

/// A continued curve of codimension-one points of period-`k` orbits.
#[derive(Debug, Clone, PartialEq)]
pub struct BifurcationCurve<const N: usize> {
    /// Fold, period doubling or Neimark–Sacker.
    pub kind: BifurcationKind,
    /// `k`.
    pub period: usize,
    /// The points, in the order of the continuation.
    pub points: Vec<CurvePoint<N>>,
    /// The codimension-two points met, in order.
    pub codim2: Vec<Codim2Point>,
    /// Why it stopped.
    pub stop: CurveStop<N>,
}

fn stop_of<const N: usize>(f: Fail<N>, a: f64, b: f64) -> CurveStop<N> {
    match f {
        Fail::Escaped(e) => CurveStop::Escaped(e),
        Fail::NoConvergence(residual) => CurveStop::NewtonFailed { a, b, residual },
        Fail::Singular | Fail::Invalid(_) => CurveStop::NewtonFailed {
            a,
            b,
            residual: f64::NAN,
        },
    }
}

/// Continue the fold, period-doubling or Neimark–Sacker point `start`,
/// located by a one-parameter continuation in `a` at `b = b0`, in both
/// parameters of the family `make(a, b)` (see the module docs of
/// [`crate::periodic::two_parameter`] for the method): a correction onto
/// the augmented system at `b = b0`, then pseudo-arclength steps until a
/// stop ([`CurveStop`]), with the codimension-two points met on the way.
///
/// # Errors
/// [`PeriodicOrbitError::Analysis`] for bad options, a start of another
/// kind (`kind`: a branch point or pitchfork is not a generic
/// codimension-one point), a start outside the box, or cancellation; a
/// failure of the start's correction ([`PeriodicOrbitError`]).
pub fn continue_curve<F, S, const N: usize>(
    make: F,
    start: &BifurcationPoint<N>,
    b0: f64,
    opts: &CurveOptions,
    ctl: &Control<'_>,
) -> Result<BifurcationCurve<N>, PeriodicOrbitError<N>>
where
    F: Fn(f64, f64) -> S,
    S: Jacobian<N>,
{
    opts.validate()?;
    let kind = start.kind;
    if !matches!(
        kind,
        BifurcationKind::Fold | BifurcationKind::PeriodDoubling | BifurcationKind::NeimarkSacker
    ) {
        return Err(AnalysisError::invalid(
            "kind",
            kind.name(),
            "a fold, period doubling or Neimark-Sacker point",
        )
        .into());
    }
    let a0 = start.p;
    if !opts.contains(a0, b0) {
        return Err(AnalysisError::invalid("start", format!("({a0}, {b0})"), "in the box").into());
    }
    let k = start.orbit.period;
    let mut o = *opts;
    o.continuation.orbit.period = k;
    o.continuation.orbit.winding = start.orbit.winding;
    let n_pts = o.continuation.orbit.shooting.points(k);
    let fam = Family {
        make: &make,
        opts: &o,
        kind,
        k,
        n_pts,
    };
    let xs0: Vec<[f64; N]> = start.orbit.points[..n_pts.min(start.orbit.points.len())].to_vec();
    let x0 = xs0[0];
    let to_err = |f: Fail<N>| f.into_error(x0, 0);
    let base = fam.grid_at(a0, b0).map_err(to_err)?;
    // the border from the start's singular matrix
    let in_a = |q: f64| make(q, b0);
    let shot = crate::periodic::continuation::corrector::Problem {
        make: &in_a,
        opts: &o.continuation,
    }
    .eval(&base, &xs0, a0)
    .map_err(to_err)?;
    let mut border = initial_border(&test_matrix(kind, &fam.segments_of(&shot.mono)))
        .ok_or(Fail::Singular)
        .map_err(to_err)?;
    let dim = n_pts * N + 2;
    let sign = match o.continuation.direction {
        Direction::Forward => 1.0,
        Direction::Backward => -1.0,
    };
    let mut seed = vec![0.0; dim];
    seed[dim - 1] = sign;
    let first = fam
        .correct(&base, (xs0.clone(), a0, b0), &seed, &border)
        .map_err(to_err)?;
    let mut tau = fam
        .tangent(&first, &seed)
        .or_else(|| {
            // a curve tangent to b = b0: start along a
            let mut s = vec![0.0; dim];
            s[dim - 2] = sign;
            fam.tangent(&first, &s)
        })
        .ok_or(Fail::Singular)
        .map_err(to_err)?;
    // the start and its phase shifts (multiple shooting: the same orbit
    // from each of its section points), any of which closes the curve
    let z_starts: Vec<Vec<f64>> = (0..first.xs.len())
        .map(|j| {
            let mut xs = first.xs.clone();
            xs.rotate_left(j);
            flat(&xs, &[first.a, first.b])
        })
        .collect();
    let mut points = vec![fam.curve_point(&first).map_err(to_err)?];
    let mut codim2 = Vec::new();
    let mut cur = first;
    let mut ds = o.continuation.ds;
    let mut stop = CurveStop::StepLimit;
    let mut far = false;
    let c = &o.continuation;
    'steps: for _ in 0..c.max_steps {
        ctl.check().map_err(AnalysisError::from)?;
        if let Some(b) = updated_border(&cur.e.test) {
            border = b;
        }
        let (next, base, h) = loop {
            let n = tau.len();
            // the step, shortened to its largest move in the plane
            let plane = tau[n - 2].hypot(tau[n - 1]);
            let h = if ds * plane > o.max_plane_step {
                (o.max_plane_step / plane).max(c.ds_min)
            } else {
                ds
            };
            let pred = (
                displaced(&cur.xs, &tau, h),
                cur.a + h * tau[n - 2],
                cur.b + h * tau[n - 1],
            );
            let attempt = fam.grid_at(pred.1, pred.2).and_then(|base| {
                fam.correct(&base, pred, &tau, &border)
                    .map(|pt| (pt, base, h))
            });
            match attempt {
                Ok(ok) => break ok,
                Err(f) => {
                    if h <= c.ds_min {
                        stop = stop_of(f, cur.a, cur.b);
                        break 'steps;
                    }
                    ds = (0.5 * h).max(c.ds_min);
                }
            }
        };
        // leaving the box: the last point on its edge
        let outside = !o.contains(next.a, next.b);
        let next = if outside {
            match edge_point(&fam, &base, &cur, &next, &border) {
                Ok(p) => p,
                Err(f) => {
                    stop = stop_of(f, cur.a, cur.b);
                    break 'steps;
                }
            }
        } else {
            next
        };
        let Ok(cp) = fam.curve_point(&next) else {
            stop = stop_of(Fail::Singular, cur.a, cur.b);
            break 'steps;
        };
        let next_tau = fam.tangent(&next, &tau);
        if c.detect {
            let prev = points.last().expect("the start is a point");
            let found = codim2_in_step(
                &fam,
                &base,
                (&cur, prev),
                (&cp, next_tau.as_deref()),
                &tau,
                h,
                &border,
                outside,
            );
            for z in found {
                // a stretch traced again finds its points again
                let seen = codim2.iter().any(|y: &Codim2Point| {
                    y.kind == z.kind && (y.a - z.a).hypot(y.b - z.b) <= 1e-4 + y.error + z.error
                });
                if !seen {
                    codim2.push(z);
                }
            }
        }
        points.push(cp);
        if outside {
            stop = CurveStop::RangeEnd {
                a: next.a,
                b: next.b,
            };
            break;
        }
        let Some(t) = next_tau else {
            stop = stop_of(Fail::Singular, next.a, next.b);
            break;
        };
        // closed: back within a quarter step of the start after having
        // been more than three steps away from it
        let (shift, near) = z_starts
            .iter()
            .map(|z| passes_near(&cur, &next, z, n_pts))
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |m, (j, d)| if d < m.1 { (j, d) } else { m },
            );
        if far && near < 0.25 * h {
            stop = CurveStop::Closed { shift };
            break;
        }
        far |= near > 3.0 * h;
        ds = c.next_step(h, next.iterations);
        tau = t;
        cur = next;
        ctl.tick();
    }
    Ok(BifurcationCurve {
        kind,
        period: k,
        points,
        codim2,
        stop,
    })
}

/// The point where the step from `cur` (inside) to `next` (outside)
/// crosses the box's edge: corrected with the crossed parameter fixed at
/// its bound, from the linear interpolation.
fn edge_point<F, S, const N: usize>(
    fam: &Family<'_, F, N>,
    base: &StrobeGrid,
    cur: &Point<N>,
    next: &Point<N>,
    border: &Border,
) -> Result<Point<N>, Fail<N>>
where
    F: Fn(f64, f64) -> S,
    S: Jacobian<N>,
{
    let c = &fam.opts.continuation;
    let o = fam.opts;
    // the fraction of the step to each bound crossed; the first one wins
    let frac = |from: f64, to: f64, lo: f64, hi: f64| -> Option<(f64, f64)> {
        let bound = if to > hi {
            hi
        } else if to < lo {
            lo
        } else {
            return None;
        };
        Some(((bound - from) / (to - from), bound))
    };
    let fa = frac(cur.a, next.a, c.p_min, c.p_max).map(|(w, v)| (w, v, 0));
    let fb = frac(cur.b, next.b, o.b_min, o.b_max).map(|(w, v)| (w, v, 1));
    let (w, bound, which) = match (fa, fb) {
        (Some(x), Some(y)) => {
            if x.0 <= y.0 {
                x
            } else {
                y
            }
        }
        (Some(x), None) | (None, Some(x)) => x,
        (None, None) => return Err(Fail::Singular),
    };
    let xs: Vec<[f64; N]> = cur
        .xs
        .iter()
        .zip(&next.xs)
        .map(|(p, q)| std::array::from_fn(|i| p[i] + w * (q[i] - p[i])))
        .collect();
    let mut a = cur.a + w * (next.a - cur.a);
    let mut b = cur.b + w * (next.b - cur.b);
    if which == 0 {
        a = bound;
    } else {
        b = bound;
    }
    let dim = xs.len() * N + 2;
    let mut row = vec![0.0; dim];
    row[dim - 2 + which] = 1.0;
    fam.correct(base, (xs, a, b), &row, border)
}

/// The weighted distance from `z` to the segment from `p` to `q`.
fn passes_near<const N: usize>(p: &Point<N>, q: &Point<N>, z: &[f64], n_pts: usize) -> f64 {
    let (zp, zq) = (flat(&p.xs, &[p.a, p.b]), flat(&q.xs, &[q.a, q.b]));
    let d: Vec<f64> = zq.iter().zip(&zp).map(|(x, y)| x - y).collect();
    let r: Vec<f64> = z.iter().zip(&zp).map(|(x, y)| x - y).collect();
    let dd = dot_w(&d, &d, n_pts, 2);
    let t = if dd > 0.0 {
        (dot_w(&r, &d, n_pts, 2) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let e: Vec<f64> = r.iter().zip(&d).map(|(x, y)| x - t * y).collect();
    dot_w(&e, &e, n_pts, 2).sqrt()
}

/// The codimension-two points of the step from `cur` (curve point
/// `prev`) to `next` (tangent `t1`), `h` long along `tau`: every secondary
/// test that changes sign ([`between`]), and on a fold curve the cusp
/// (the tangent's plane part reverses), each refined inside the step
/// ([`refine`]; the interpolated point with the step as its error if the
/// refinement fails or the step was cut at the box's edge).
#[allow(clippy::too_many_arguments)]
fn codim2_in_step<F, S, const N: usize>(
    fam: &Family<'_, F, N>,
    base: &StrobeGrid,
    (cur, prev): (&Point<N>, &CurvePoint<N>),
    (next, t1): (&CurvePoint<N>, Option<&[f64]>),
    tau: &[f64],
    h: f64,
    border: &Border,
    cut: bool,
) -> Vec<Codim2Point>
where
    F: Fn(f64, f64) -> S,
    S: Jacobian<N>,
{
    let kind = fam.kind;
    let mut out = Vec::new();
    let as_point = |kind: Codim2Kind, (q, error): (CurvePoint<N>, f64)| Codim2Point {
        kind,
        a: q.a,
        b: q.b,
        error,
        multipliers: q.orbit.multipliers,
    };
    let at = |q: &CurvePoint<N>, k: Codim2Kind| {
        secondary(kind, &q.orbit.multipliers)
            .into_iter()
            .find(|t| t.0 == k && t.2)
            .map(|t| t.1)
    };
    for z in between(
        kind,
        (prev.a, prev.b, &prev.orbit.multipliers),
        (next.a, next.b, &next.orbit.multipliers),
        h,
    ) {
        let k = z.kind;
        let located = match (cut, at(prev, k), at(next, k)) {
            (false, Some(f0), Some(f1)) => {
                refine(fam, base, cur, tau, h, border, (f0, f1), &|_, q| at(q, k))
            }
            _ => None,
        };
        out.push(located.map_or(z, |l| as_point(k, l)));
    }
    let n = tau.len();
    let u = (tau[n - 2], tau[n - 1]);
    if kind == BifurcationKind::Fold
        && let Some(t1) = t1
    {
        let (f0, f1) = (u.0 * u.0 + u.1 * u.1, u.0 * t1[n - 2] + u.1 * t1[n - 1]);
        if f1 < 0.0 {
            let test = |pt: &Point<N>, _: &CurvePoint<N>| {
                fam.tangent(pt, tau)
                    .map(|t| u.0 * t[n - 2] + u.1 * t[n - 1])
            };
            let located = if cut {
                None
            } else {
                refine(fam, base, cur, tau, h, border, (f0, f1), &test)
            };
            let w = f0 / (f0 - f1);
            out.push(located.map_or_else(
                || Codim2Point {
                    kind: Codim2Kind::Cusp,
                    a: prev.a + w * (next.a - prev.a),
                    b: prev.b + w * (next.b - prev.b),
                    error: h,
                    multipliers: next.orbit.multipliers.clone(),
                },
                |l| as_point(Codim2Kind::Cusp, l),
            ));
        }
    }
    out
}
