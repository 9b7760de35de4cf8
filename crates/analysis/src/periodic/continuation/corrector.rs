//! The bordered Newton corrector of pseudo-arclength continuation: the
//! problem (the family and the options), its evaluation `G`, `M`, `G_p`
//! (with the checked difference quotient in `p`), and a converged point.

use crate::base::error::AnalysisError;
use crate::base::linsolve::solve_dyn;
use crate::base::vector::norm_sq;
use crate::integrate::outcome::Escape;
use crate::periodic::arclength::{dot_w, flat, weighted_row};
use crate::periodic::continuation::branch::BranchPoint;
use crate::periodic::continuation::options::{ContinuationOptions, FD_REFINEMENTS};
use crate::periodic::monodromy::Monodromy;
use crate::periodic::periodic_orbit::{PeriodicOrbit, PeriodicOrbitError};
use crate::periodic::shooting::{displaced, jacobian_rows, newton_points, norm, residual, shoot};
use crate::periodic::strobe::{StrobeGrid, StrobeIntegrator, strobe_map};
use crate::periodic::winding::shift_for;
use crate::system::traits::Jacobian;

/// A failure of one corrector or evaluation.
#[derive(Debug, Clone)]
pub(crate) enum Fail<const N: usize> {
    Escaped(Escape<N>),
    Singular,
    NoConvergence(f64),
    Invalid(AnalysisError),
}

impl<const N: usize> Fail<N> {
    /// The failure as a [`PeriodicOrbitError`] at iteration `0`, `x` the
    /// point it concerns, `iterations` those a non-convergence used.
    pub(crate) fn into_error(self, x: [f64; N], iterations: usize) -> PeriodicOrbitError<N> {
        match self {
            Fail::Escaped(escape) => PeriodicOrbitError::Escaped {
                iteration: 0,
                escape,
            },
            Fail::Singular => PeriodicOrbitError::Singular { iteration: 0, x },
            Fail::NoConvergence(residual) => PeriodicOrbitError::NoConvergence {
                iterations,
                residual,
                x,
            },
            Fail::Invalid(e) => PeriodicOrbitError::Analysis(e),
        }
    }
}

/// The problem being continued: the family of systems, `k`, the options.
pub(crate) struct Problem<'a, F, const N: usize> {
    pub(crate) make: &'a F,
    pub(crate) opts: &'a ContinuationOptions,
}

/// `G`, its Jacobian's shot and `G_p` at one `(X, p)`.
pub(crate) struct Eval<const N: usize> {
    pub(crate) mono: Monodromy<N>,
    pub(crate) g: Vec<f64>,
    pub(crate) gp: Vec<f64>,
    pub(crate) grid: StrobeGrid,
}

/// A converged point of the branch with what the next step needs: the
/// unknowns `xs` (one section point for single shooting, `k` for multiple).
#[derive(Clone)]
pub(crate) struct Point<const N: usize> {
    pub(crate) xs: Vec<[f64; N]>,
    pub(crate) p: f64,
    pub(crate) eval_mono: Monodromy<N>,
    pub(crate) grid: StrobeGrid,
    pub(crate) a: Vec<Vec<f64>>,
    pub(crate) iterations: usize,
}

impl<F, S, const N: usize> Problem<'_, F, N>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    pub(crate) fn k(&self) -> usize {
        self.opts.orbit.period
    }

    /// The number of section points among the unknowns.
    pub(crate) fn n_pts(&self) -> usize {
        self.opts.orbit.shooting.points(self.k())
    }

    /// The number of unknowns besides the parameter.
    pub(crate) fn dim(&self) -> usize {
        self.n_pts() * N
    }

    /// The grid of the system at `p` (`M = ⌈T / dt⌉`).
    pub(crate) fn grid_at(&self, p: f64) -> Result<StrobeGrid, Fail<N>> {
        StrobeGrid::new(&(self.make)(p), &self.opts.orbit.strobe).map_err(Fail::Invalid)
    }

    /// `G`, the shot and `G_p` at `(xs, p)` with the steps per period of
    /// `base`.
    pub(crate) fn eval(
        &self,
        base: &StrobeGrid,
        xs: &[[f64; N]],
        p: f64,
    ) -> Result<Eval<N>, Fail<N>> {
        let k = self.k();
        let sys = (self.make)(p);
        let grid = base.for_system(&sys).map_err(Fail::Invalid)?;
        let shift = shift_for(&sys, &self.opts.orbit.winding).map_err(Fail::Invalid)?;
        let mono = shoot(&sys, &grid, xs, k).map_err(Fail::Escaped)?;
        let frob = |m: &[[f64; N]; N]| m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
        // the size of the other columns of the bordered Jacobian
        let m_norm = if xs.len() == 1 {
            frob(&mono.matrix)
        } else {
            mono.segments.iter().map(frob).fold(0.0, f64::max)
        };
        let gp = self.g_p(base, xs, p, 1.0 + m_norm)?;
        Ok(Eval {
            g: residual(&mono, xs, &shift),
            mono,
            gp,
            grid,
        })
    }

    /// `G_p = ∂G/∂p` by checked central differences (see the module docs):
    /// of `P^k_p(x_0)` for single shooting, of every segment's `P_p(x_i)`
    /// for multiple shooting; the first step `δ_j = δ_0 / 4^j` whose
    /// difference quotient agrees with that of `δ_j / 4` to `fd_rtol`
    /// relative to `max(|D(δ_j / 4)|, scale)`; if none does within
    /// [`FD_REFINEMENTS`] quarterings (rounding has taken over), the
    /// coarser quotient of the pair that agrees best.
    pub(crate) fn g_p(
        &self,
        base: &StrobeGrid,
        xs: &[[f64; N]],
        p: f64,
        scale: f64,
    ) -> Result<Vec<f64>, Fail<N>> {
        let k = self.k();
        let periods = if xs.len() == 1 { k } else { 1 };
        let map = |q: f64| -> Result<Vec<f64>, Fail<N>> {
            let s = (self.make)(q);
            let g = base.for_system(&s).map_err(Fail::Invalid)?;
            let mut out = Vec::with_capacity(xs.len() * N);
            for x in xs {
                out.extend(strobe_map(&s, &g, *x, periods).map_err(Fail::Escaped)?);
            }
            Ok(out)
        };
        let quotient = |d: f64| -> Result<Vec<f64>, Fail<N>> {
            let (xp, xm) = (map(p + d)?, map(p - d)?);
            Ok(xp
                .iter()
                .zip(&xm)
                .map(|(a, b)| (a - b) / (2.0 * d))
                .collect())
        };
        let mut d = self.opts.fd_step * p.abs().max(1.0);
        let mut coarse = quotient(d)?;
        if base.integrator != StrobeIntegrator::Rk4 {
            // an adaptive map is smooth in p only to its tolerance: a
            // shorter step would amplify that noise, not cut truncation
            return Ok(coarse);
        }
        let mut best = (f64::INFINITY, coarse.clone());
        for _ in 0..FD_REFINEMENTS {
            let fine = quotient(d / 4.0)?;
            let diff = coarse
                .iter()
                .zip(&fine)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            if diff <= self.opts.fd_rtol * norm(&fine).max(scale) {
                return Ok(coarse);
            }
            if diff < best.0 {
                best = (diff, coarse);
            }
            coarse = fine;
            d /= 4.0;
        }
        Ok(best.1)
    }

    /// Newton on `G = 0`, `⟨τ, z − z_pred⟩ = 0` from `z_pred`, at most
    /// `corrector_max_iter` iterations.
    pub(crate) fn correct(
        &self,
        base: &StrobeGrid,
        pred: (Vec<[f64; N]>, f64),
        tau: &[f64],
    ) -> Result<Point<N>, Fail<N>> {
        self.correct_within(base, pred, tau, self.opts.corrector_max_iter)
    }

    /// [`Self::correct`] with at most `max_iter` iterations.
    pub(crate) fn correct_within(
        &self,
        base: &StrobeGrid,
        pred: (Vec<[f64; N]>, f64),
        tau: &[f64],
        max_iter: usize,
    ) -> Result<Point<N>, Fail<N>> {
        let o = &self.opts.orbit;
        let n_pts = pred.0.len();
        let z_pred = flat(&pred.0, &[pred.1]);
        let (mut xs, mut p) = pred;
        let mut small = false;
        let mut r = f64::NAN;
        for it in 0..=max_iter {
            let e = self.eval(base, &xs, p)?;
            r = norm(&e.g);
            if r <= o.residual_tol || (small && r <= 1e3 * o.residual_tol) {
                return Ok(Point {
                    a: bordered(&e, tau, n_pts),
                    xs,
                    p,
                    eval_mono: e.mono,
                    grid: e.grid,
                    iterations: it,
                });
            }
            if it == max_iter || !r.is_finite() {
                break;
            }
            let z = flat(&xs, &[p]);
            let dz: Vec<f64> = z.iter().zip(&z_pred).map(|(a, b)| a - b).collect();
            let c = dot_w(tau, &dz, n_pts, 1);
            let mut rhs: Vec<f64> = e.g.iter().map(|v| -v).collect();
            rhs.push(-c);
            let d = solve_dyn(bordered(&e, tau, n_pts), rhs).ok_or(Fail::Singular)?;
            xs = displaced(&xs, &d, 1.0);
            p += d[d.len() - 1];
            let size = (xs.iter().map(norm_sq).sum::<f64>() + p * p).sqrt();
            small = norm(&d) <= o.step_tol * (1.0 + size);
        }
        Err(Fail::NoConvergence(r))
    }

    /// The unit tangent (weighted norm) at a converged point, oriented
    /// along `prev`.
    pub(crate) fn tangent(&self, pt: &Point<N>, prev: &[f64]) -> Result<Vec<f64>, Fail<N>> {
        let n_pts = pt.xs.len();
        let mut a = pt.a.clone();
        let last = a.len() - 1;
        a[last] = weighted_row(prev, n_pts, 1);
        let mut rhs = vec![0.0; last + 1];
        rhs[last] = 1.0;
        let mut t = solve_dyn(a, rhs).ok_or(Fail::Singular)?;
        let n = dot_w(&t, &t, n_pts, 1).sqrt();
        let s = if dot_w(&t, prev, n_pts, 1) < 0.0 {
            -1.0 / n
        } else {
            1.0 / n
        };
        t.iter_mut().for_each(|v| *v *= s);
        Ok(t)
    }

    /// The branch point (orbit with multipliers) of a converged point.
    pub(crate) fn branch_point(&self, pt: &Point<N>) -> Result<BranchPoint<N>, Fail<N>> {
        let o = &self.opts.orbit;
        let shift = shift_for(&(self.make)(pt.p), &o.winding).map_err(Fail::Invalid)?;
        let orbit =
            PeriodicOrbit::from_monodromy(pt.eval_mono.clone(), o, &shift, pt.iterations, pt.grid)
                .map_err(|_| Fail::Singular)?;
        Ok(BranchPoint { p: pt.p, orbit })
    }

    /// The unknowns of `opts.orbit.shooting` from the section points of an
    /// orbit (its first point for single shooting).
    pub(crate) fn unknowns_of(&self, points: &[[f64; N]]) -> Vec<[f64; N]> {
        points[..self.n_pts().min(points.len())].to_vec()
    }
}

/// `τ` with the arclength weights applied to its section-point part: the
/// row whose product with `dz` is `⟨τ, dz⟩`.
/// `[[∂G/∂X, G_p], [⟨τ, ·⟩]]`.
pub(crate) fn bordered<const N: usize>(e: &Eval<N>, tau: &[f64], n_pts: usize) -> Vec<Vec<f64>> {
    let mut a = jacobian_rows(&e.mono, n_pts);
    for (row, gp) in a.iter_mut().zip(&e.gp) {
        row.push(*gp);
    }
    a.push(weighted_row(tau, n_pts, 1));
    a
}

/// The orbit at the range end `p = end`, by Newton at fixed `p` from the
/// linear interpolation between `a` (inside) and `b` (outside).
pub(crate) fn solve_at<F, S, const N: usize>(
    pb: &Problem<'_, F, N>,
    a: &Point<N>,
    b: &Point<N>,
    end: f64,
) -> Option<(Point<N>, StrobeGrid)>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    let w = if b.p != a.p {
        (end - a.p) / (b.p - a.p)
    } else {
        0.0
    };
    let guess: Vec<[f64; N]> =
        a.xs.iter()
            .zip(&b.xs)
            .map(|(xa, xb)| std::array::from_fn(|i| xa[i] + w * (xb[i] - xa[i])))
            .collect();
    let base = b.grid;
    let sys = (pb.make)(end);
    let grid = base.for_system(&sys).ok()?;
    let (xs, _, it) = newton_points(&sys, &grid, guess, &pb.opts.orbit).ok()?;
    let e = pb.eval(&base, &xs, end).ok()?;
    let n_pts = xs.len();
    let mut seed = vec![0.0; n_pts * N + 1];
    seed[n_pts * N] = 1.0;
    Some((
        Point {
            a: bordered(&e, &seed, n_pts),
            xs,
            p: end,
            eval_mono: e.mono,
            grid: e.grid,
            iterations: it,
        },
        base,
    ))
}
