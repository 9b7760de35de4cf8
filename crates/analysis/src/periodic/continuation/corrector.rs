//! The bordered Newton corrector of pseudo-arclength continuation: the
//! problem (the family and the options), its evaluation `G`, `M`, `G_p`
//! (with the checked difference quotient in `p`), and a converged point.

use crate::base::error::AnalysisError;
use crate::base::linsolve::solve_dyn;
use crate::base::vector::norm_sq;
use crate::integrate::outcome::Escape;
use crate::periodic::continuation::branch::BranchPoint;
use crate::periodic::continuation::options::{ContinuationOptions, FD_REFINEMENTS};
use crate::periodic::monodromy::{Monodromy, monodromy};
use crate::periodic::periodic_orbit::{PeriodicOrbit, newton, sub};
use crate::periodic::strobe::{StrobeGrid, StrobeIntegrator, strobe_map};
use crate::system::traits::Jacobian;

/// A failure of one corrector or evaluation.
#[derive(Debug, Clone)]
pub(crate) enum Fail<const N: usize> {
    Escaped(Escape<N>),
    Singular,
    NoConvergence(f64),
    Invalid(AnalysisError),
}

/// The problem being continued: the family of systems, `k`, the options.
pub(crate) struct Problem<'a, F, const N: usize> {
    pub(crate) make: &'a F,
    pub(crate) opts: &'a ContinuationOptions,
}

/// `G`, `M`, `G_p` at one `(x, p)`.
pub(crate) struct Eval<const N: usize> {
    pub(crate) mono: Monodromy<N>,
    pub(crate) g: [f64; N],
    pub(crate) gp: [f64; N],
    pub(crate) grid: StrobeGrid,
}

/// A converged point of the branch with what the next step needs.
#[derive(Clone)]
pub(crate) struct Point<const N: usize> {
    pub(crate) x: [f64; N],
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
    fn k(&self) -> usize {
        self.opts.orbit.period
    }

    /// The grid of the system at `p` (`M = ⌈T / dt⌉`).
    pub(crate) fn grid_at(&self, p: f64) -> Result<StrobeGrid, Fail<N>> {
        StrobeGrid::new(&(self.make)(p), &self.opts.orbit.strobe).map_err(Fail::Invalid)
    }

    /// `G`, `M` and `G_p` at `(x, p)` with the steps per period of `base`.
    pub(crate) fn eval(&self, base: &StrobeGrid, x: [f64; N], p: f64) -> Result<Eval<N>, Fail<N>> {
        let k = self.k();
        let sys = (self.make)(p);
        let grid = base.for_system(&sys).map_err(Fail::Invalid)?;
        let mono = monodromy(&sys, &grid, x, k).map_err(Fail::Escaped)?;
        let m_norm = mono
            .matrix
            .iter()
            .flatten()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt();
        let gp = self.g_p(base, x, p, 1.0 + m_norm)?;
        Ok(Eval {
            g: sub(&mono.x, &x),
            mono,
            gp,
            grid,
        })
    }

    /// `G_p = ∂P^k_p(x)/∂p` by checked central differences (see the
    /// module docs): the first step `δ_j = δ_0 / 4^j` whose difference
    /// quotient agrees with that of `δ_j / 4` to `fd_rtol` relative to
    /// `max(|D(δ_j / 4)|, scale)` (`scale = 1 + ‖M‖_F`, the size of the
    /// other columns of the bordered Jacobian); if none does within [`FD_REFINEMENTS`] quarterings
    /// (rounding has taken over), the coarser quotient of the pair that
    /// agrees best.
    fn g_p(&self, base: &StrobeGrid, x: [f64; N], p: f64, scale: f64) -> Result<[f64; N], Fail<N>> {
        let k = self.k();
        let map = |q: f64| -> Result<[f64; N], Fail<N>> {
            let s = (self.make)(q);
            let g = base.for_system(&s).map_err(Fail::Invalid)?;
            strobe_map(&s, &g, x, k).map_err(Fail::Escaped)
        };
        let quotient = |d: f64| -> Result<[f64; N], Fail<N>> {
            let (xp, xm) = (map(p + d)?, map(p - d)?);
            Ok(std::array::from_fn(|i| (xp[i] - xm[i]) / (2.0 * d)))
        };
        let mut d = self.opts.fd_step * p.abs().max(1.0);
        let mut coarse = quotient(d)?;
        if base.integrator != StrobeIntegrator::Rk4 {
            // an adaptive map is smooth in p only to its tolerance: a
            // shorter step would amplify that noise, not cut truncation
            return Ok(coarse);
        }
        let mut best = (f64::INFINITY, coarse);
        for _ in 0..FD_REFINEMENTS {
            let fine = quotient(d / 4.0)?;
            let diff = norm_sq(&sub(&coarse, &fine)).sqrt();
            if diff <= self.opts.fd_rtol * norm_sq(&fine).sqrt().max(scale) {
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

    /// Newton on `G = 0`, `τ · (z − z_pred) = 0` from `z_pred`.
    pub(crate) fn correct(
        &self,
        base: &StrobeGrid,
        pred: ([f64; N], f64),
        tau: &[f64],
    ) -> Result<Point<N>, Fail<N>> {
        let o = &self.opts.orbit;
        let (mut x, mut p) = pred;
        let mut small = false;
        let mut r = f64::NAN;
        for it in 0..=self.opts.corrector_max_iter {
            let e = self.eval(base, x, p)?;
            r = norm_sq(&e.g).sqrt();
            if r <= o.residual_tol || (small && r <= 1e3 * o.residual_tol) {
                return Ok(Point {
                    x,
                    p,
                    a: bordered(&e, tau),
                    eval_mono: e.mono,
                    grid: e.grid,
                    iterations: it,
                });
            }
            if it == self.opts.corrector_max_iter || !r.is_finite() {
                break;
            }
            let c: f64 =
                (0..N).map(|i| tau[i] * (x[i] - pred.0[i])).sum::<f64>() + tau[N] * (p - pred.1);
            let mut rhs: Vec<f64> = e.g.iter().map(|v| -v).collect();
            rhs.push(-c);
            let d = solve_dyn(bordered(&e, tau), rhs).ok_or(Fail::Singular)?;
            for i in 0..N {
                x[i] += d[i];
            }
            p += d[N];
            let z = (norm_sq(&x) + p * p).sqrt();
            small = d.iter().map(|v| v * v).sum::<f64>().sqrt() <= o.step_tol * (1.0 + z);
        }
        Err(Fail::NoConvergence(r))
    }

    /// The unit tangent at a converged point, oriented along `prev`.
    pub(crate) fn tangent(&self, pt: &Point<N>, prev: &[f64]) -> Result<Vec<f64>, Fail<N>> {
        let mut a = pt.a.clone();
        a[N] = prev.to_vec();
        let mut rhs = vec![0.0; N + 1];
        rhs[N] = 1.0;
        let mut t = solve_dyn(a, rhs).ok_or(Fail::Singular)?;
        let n = t.iter().map(|v| v * v).sum::<f64>().sqrt();
        let dot: f64 = t.iter().zip(prev).map(|(a, b)| a * b).sum();
        let s = if dot < 0.0 { -1.0 / n } else { 1.0 / n };
        t.iter_mut().for_each(|v| *v *= s);
        Ok(t)
    }

    /// The branch point (orbit with multipliers) of a converged point.
    pub(crate) fn branch_point(&self, pt: &Point<N>) -> Result<BranchPoint<N>, Fail<N>> {
        let orbit = PeriodicOrbit::from_monodromy(
            pt.eval_mono.clone(),
            pt.x,
            self.k(),
            pt.iterations,
            pt.grid,
        )
        .map_err(|_| Fail::Singular)?;
        Ok(BranchPoint { p: pt.p, orbit })
    }
}

/// `[[M − I, G_p], [τᵀ]]`.
pub(crate) fn bordered<const N: usize>(e: &Eval<N>, tau: &[f64]) -> Vec<Vec<f64>> {
    let mut a: Vec<Vec<f64>> = (0..N)
        .map(|i| {
            let mut row: Vec<f64> = e.mono.matrix[i].to_vec();
            row[i] -= 1.0;
            row.push(e.gp[i]);
            row
        })
        .collect();
    a.push(tau.to_vec());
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
    let guess = std::array::from_fn(|i| a.x[i] + w * (b.x[i] - a.x[i]));
    let base = b.grid;
    let sys = (pb.make)(end);
    let grid = base.for_system(&sys).ok()?;
    let (x, _, it) = newton(&sys, &grid, guess, &pb.opts.orbit).ok()?;
    let e = pb.eval(&base, x, end).ok()?;
    let mut seed = vec![0.0; N + 1];
    seed[N] = 1.0;
    Some((
        Point {
            x,
            p: end,
            a: bordered(&e, &seed),
            eval_mono: e.mono,
            grid: e.grid,
            iterations: it,
        },
        base,
    ))
}
