//! The predictor-corrector loop of a two-parameter curve:
//! [`continue_curve`] from a located one-parameter point to a stop, with
//! what it returns.

use crate::base::control::Control;
use crate::base::error::AnalysisError;
use crate::base::linsolve::solve_dyn;
use crate::base::sweep::Direction;
use crate::integrate::outcome::Escape;
use crate::local::eigen::Complex;
use crate::periodic::bifurcation_points::{BifurcationKind, BifurcationPoint};
use crate::periodic::continuation::corrector::Fail;
use crate::periodic::periodic_orbit::{PeriodicOrbit, PeriodicOrbitError};
use crate::periodic::shooting::{displaced, norm};
use crate::periodic::strobe::StrobeGrid;
use crate::periodic::two_parameter::codim2::{
    Codim2Kind, Codim2Point, between, critical_indices, is_neutral_saddle,
};
use crate::periodic::two_parameter::defining::{
    Border, initial_border, test_matrix, updated_border,
};
use crate::periodic::two_parameter::evaluate::{Eval, Family};
use crate::periodic::two_parameter::options::CurveOptions;
use crate::system::traits::Jacobian;

/// One point of a curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePoint<const N: usize> {
    /// The first parameter.
    pub a: f64,
    /// The second parameter.
    pub b: f64,
    /// The orbit there, with its multipliers.
    pub orbit: PeriodicOrbit<N>,
    /// The critical multiplier: the one nearest `+1` (fold) or `−1`
    /// (doubling), or of the critical pair the one with `im ≥ 0`.
    pub critical: Complex,
    /// On a Neimark–Sacker curve: the critical pair is real (`μ, 1/μ`), a
    /// neutral saddle, not a bifurcation. False on the other curves.
    pub neutral_saddle: bool,
    /// Every multiplier but the critical ones is inside the unit circle:
    /// here a stable orbit bifurcates (a change the orbit diagrams see).
    pub others_stable: bool,
}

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
    /// The curve came back to its start (a closed curve).
    Closed,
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

/// A converged point with what the next step needs.
struct Point<const N: usize> {
    xs: Vec<[f64; N]>,
    a: f64,
    b: f64,
    e: Eval<N>,
    rows: Vec<Vec<f64>>,
    iterations: usize,
}

/// `(X, a, b)` flattened.
fn flat<const N: usize>(xs: &[[f64; N]], a: f64, b: f64) -> Vec<f64> {
    let mut z: Vec<f64> = xs.iter().flatten().copied().collect();
    z.push(a);
    z.push(b);
    z
}

/// The arclength's weights: each section point `1 / n_pts`, each
/// parameter `1` (as the one-parameter continuation's).
fn weighted_row(tau: &[f64], n_pts: usize) -> Vec<f64> {
    let n = tau.len() - 2;
    let w = 1.0 / n_pts as f64;
    tau.iter()
        .enumerate()
        .map(|(i, v)| if i < n { w * v } else { *v })
        .collect()
}

fn dot_w(a: &[f64], b: &[f64], n_pts: usize) -> f64 {
    weighted_row(a, n_pts)
        .iter()
        .zip(b)
        .map(|(x, y)| x * y)
        .sum()
}

impl<F, S, const N: usize> Family<'_, F, N>
where
    F: Fn(f64, f64) -> S,
    S: Jacobian<N>,
{
    fn grid_at(&self, a: f64, b: f64) -> Result<StrobeGrid, Fail<N>> {
        StrobeGrid::new(&(self.make)(a, b), &self.opts.continuation.orbit.strobe)
            .map_err(Fail::Invalid)
    }

    /// Newton on `F = 0`, `⟨τ, z − z_pred⟩ = 0` (weighted) from `z_pred`.
    fn correct(
        &self,
        base: &StrobeGrid,
        pred: (Vec<[f64; N]>, f64, f64),
        tau: &[f64],
        border: &Border,
    ) -> Result<Point<N>, Fail<N>> {
        let o = &self.opts.continuation;
        let z_pred = flat(&pred.0, pred.1, pred.2);
        let (mut xs, mut a, mut b) = pred;
        let mut small = false;
        let mut r = f64::NAN;
        for it in 0..=o.corrector_max_iter {
            let e = self.eval(base, &xs, a, b, border)?;
            let mut f = e.g.clone();
            f.push(e.test.g);
            r = norm(&f);
            let rows = self.rows(&e);
            if r <= o.orbit.residual_tol || (small && r <= 1e3 * o.orbit.residual_tol) {
                return Ok(Point {
                    xs,
                    a,
                    b,
                    e,
                    rows,
                    iterations: it,
                });
            }
            if it == o.corrector_max_iter || !r.is_finite() {
                break;
            }
            let z = flat(&xs, a, b);
            let dz: Vec<f64> = z.iter().zip(&z_pred).map(|(x, y)| x - y).collect();
            let mut m = rows;
            m.push(weighted_row(tau, self.n_pts));
            let mut rhs: Vec<f64> = f.iter().map(|v| -v).collect();
            rhs.push(-dot_w(tau, &dz, self.n_pts));
            let d = solve_dyn(m, rhs).ok_or(Fail::Singular)?;
            let n = d.len();
            xs = displaced(&xs, &d, 1.0);
            a += d[n - 2];
            b += d[n - 1];
            let size = norm(&flat(&xs, a, b));
            small = norm(&d) <= o.orbit.step_tol * (1.0 + size);
        }
        Err(Fail::NoConvergence(r))
    }

    /// The unit tangent (weighted norm) at a point, oriented along `prev`.
    fn tangent(&self, pt: &Point<N>, prev: &[f64]) -> Option<Vec<f64>> {
        let mut m = pt.rows.clone();
        m.push(weighted_row(prev, self.n_pts));
        let mut rhs = vec![0.0; m.len()];
        rhs[m.len() - 1] = 1.0;
        let mut t = solve_dyn(m, rhs)?;
        let n = dot_w(&t, &t, self.n_pts).sqrt();
        let s = if dot_w(&t, prev, self.n_pts) < 0.0 {
            -1.0 / n
        } else {
            1.0 / n
        };
        t.iter_mut().for_each(|v| *v *= s);
        Some(t)
    }

    /// The curve point of a converged point.
    fn curve_point(&self, pt: &Point<N>) -> Result<CurvePoint<N>, Fail<N>> {
        let orbit =
            PeriodicOrbit::from_monodromy(pt.e.mono.clone(), self.k, pt.iterations, pt.e.grid)
                .map_err(|_| Fail::Singular)?;
        let mu = &orbit.multipliers;
        let crit = critical_indices(self.kind, mu);
        let critical = crit
            .iter()
            .map(|&i| mu[i])
            .find(|z| z.im >= 0.0)
            .unwrap_or(mu[crit[0]]);
        let neutral_saddle =
            self.kind == BifurcationKind::NeimarkSacker && is_neutral_saddle(mu, &crit);
        let others_stable = (0..mu.len())
            .filter(|i| !crit.contains(i))
            .all(|i| mu[i].abs() < 1.0);
        Ok(CurvePoint {
            a: pt.a,
            b: pt.b,
            critical,
            neutral_saddle,
            others_stable,
            orbit,
        })
    }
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
    let z_start = flat(&first.xs, first.a, first.b);
    let mut points = vec![fam.curve_point(&first).map_err(to_err)?];
    let mut codim2 = Vec::new();
    let mut cur = first;
    let mut ds = o.continuation.ds;
    let mut stop = CurveStop::StepLimit;
    let c = &o.continuation;
    'steps: for step in 0..c.max_steps {
        ctl.check().map_err(AnalysisError::from)?;
        if let Some(b) = updated_border(&cur.e.test) {
            border = b;
        }
        let (next, base) = loop {
            let n = tau.len();
            let pred = (
                displaced(&cur.xs, &tau, ds),
                cur.a + ds * tau[n - 2],
                cur.b + ds * tau[n - 1],
            );
            let attempt = fam
                .grid_at(pred.1, pred.2)
                .and_then(|base| fam.correct(&base, pred, &tau, &border).map(|pt| (pt, base)));
            match attempt {
                Ok(ok) => break ok,
                Err(f) => {
                    if ds <= c.ds_min {
                        stop = stop_of(f, cur.a, cur.b);
                        break 'steps;
                    }
                    ds = (0.5 * ds).max(c.ds_min);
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
            let step: Vec<f64> = flat(&next.xs, next.a, next.b)
                .iter()
                .zip(&flat(&cur.xs, cur.a, cur.b))
                .map(|(x, y)| x - y)
                .collect();
            let span = dot_w(&step, &step, n_pts).sqrt();
            codim2.extend(between(
                kind,
                (prev.a, prev.b, &prev.orbit.multipliers),
                (cp.a, cp.b, &cp.orbit.multipliers),
                span,
            ));
            if kind == BifurcationKind::Fold
                && let Some(t) = &next_tau
                && let Some(cusp) = cusp_between(prev, &cp, &tau, t, span)
            {
                codim2.push(cusp);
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
        let z = flat(&next.xs, next.a, next.b);
        let back: Vec<f64> = z.iter().zip(&z_start).map(|(x, y)| x - y).collect();
        if step >= 4 && dot_w(&back, &back, n_pts).sqrt() < 0.75 * ds {
            stop = CurveStop::Closed;
            break;
        }
        ds = if next.iterations <= 3 {
            (1.5 * ds).min(c.ds_max)
        } else if next.iterations >= 6 {
            (0.5 * ds).max(c.ds_min)
        } else {
            ds
        };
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

/// A cusp between two fold-curve points: the tangent's `(a, b)` part
/// reverses (module docs of
/// [`codim2`](crate::periodic::two_parameter::codim2)), placed where its
/// component along the earlier direction vanishes (linearly), its error
/// the step's length `span`.
fn cusp_between<const N: usize>(
    from: &CurvePoint<N>,
    to: &CurvePoint<N>,
    t0: &[f64],
    t1: &[f64],
    span: f64,
) -> Option<Codim2Point> {
    let n = t0.len();
    let (u, v) = ((t0[n - 2], t0[n - 1]), (t1[n - 2], t1[n - 1]));
    let (p0, p1) = (u.0 * u.0 + u.1 * u.1, u.0 * v.0 + u.1 * v.1);
    if p1 >= 0.0 {
        return None;
    }
    let w = p0 / (p0 - p1);
    Some(Codim2Point {
        kind: Codim2Kind::Cusp,
        a: from.a + w * (to.a - from.a),
        b: from.b + w * (to.b - from.b),
        error: span,
        multipliers: if w <= 0.5 { &from.orbit } else { &to.orbit }
            .multipliers
            .clone(),
    })
}
