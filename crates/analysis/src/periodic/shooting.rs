//! Single and multiple shooting for period-`k` orbits of a forced system:
//! the unknowns, the residual and its Jacobian, and the damped Newton
//! iteration on them, shared by [`periodic_orbit`](crate::periodic_orbit()),
//! the continuation and the branch switching.
//!
//! # Method
//! **Single shooting** has one unknown, the section point `x`, and the
//! residual `P^k(x) − x` with Jacobian `DP^k − I`: the product of `k`
//! one-period matrices, whose growth `|μ_max|` (10⁶ on a strongly unstable
//! period-8 orbit) makes the Newton step ill-conditioned and the basin of
//! convergence tiny.
//!
//! **Multiple shooting** (Seydel, *Practical Bifurcation and Stability
//! Analysis*, 3rd ed., Springer 2010, §7.3; Deuflhard & Bornemann,
//! *Scientific Computing with ODEs*, §8.3) has all `k` section points
//! `X = (x_0, …, x_{k−1})` as unknowns and the `kN` residuals
//! `r_i = P(x_i) − x_{i+1}` (`x_k ≡ x_0`), each over one forcing period,
//! so no derivative of more than one period is ever formed. Its Jacobian is
//! block cyclic bidiagonal,
//!
//! ```text
//!     ⎡ A_0  −I            ⎤
//! J = ⎢      A_1  −I       ⎥ ,   A_i = DP(x_i) (exact derivative of the RK4 map),
//!     ⎢           ⋱    ⋱   ⎥
//!     ⎣ −I           A_{k−1}⎦
//! ```
//!
//! solved densely by Gaussian elimination with partial pivoting (`kN ≤
//! 256` for `k ≤ 64`, `N = 4`: well under a millisecond). The damped Newton
//! iteration on `|r|₂` is that of single shooting (module docs of
//! [`periodic_orbit`](mod@crate::periodic::periodic_orbit)). Each segment
//! starts at the section phase `t0` (the map is the same from every
//! `t0 + iT`), so segments are independent, and `k = 1` is single
//! shooting bit for bit.
//!
//! The Floquet multipliers are those of `A_{k−1} ⋯ A_0`, by the periodic
//! Schur iteration on the segment matrices
//! ([`crate::periodic::periodic_schur`]), never from the explicit product.
//!
//! A running orbit on a cylinder (`opts.winding`,
//! [`crate::periodic::winding`]) closes after whole turns of its angles:
//! the constant shift `s` is subtracted from the wrap-around residual,
//! `r_{k−1} = P(x_{k−1}) − x_0 − s` (from `P^k(x_0) − x_0 − s` in single
//! shooting), and the Jacobian is unchanged.

use crate::base::error::require_finite_state;
use crate::base::linsolve::{solve, solve_dyn};
use crate::base::vector::norm_sq;
use crate::integrate::outcome::Escape;
use crate::periodic::monodromy::{Monodromy, identity, mat_mul, monodromy};
use crate::periodic::periodic_orbit::{
    PeriodicOrbit, PeriodicOrbitError, PeriodicOrbitOptions, sub,
};
use crate::periodic::strobe::{StrobeGrid, strobe_map};
use crate::periodic::winding::shift_for;
use crate::system::traits::Jacobian;

/// The segments of the unknowns `xs` (one point: single shooting, the `k`
/// periods chained; `k` points: one period each), as one [`Monodromy`]:
/// `points` the `k` segment starts, `ends` their one-period images,
/// `segments` the one-period matrices, `matrix` their product.
///
/// # Errors
/// The first segment's [`Escape`].
pub(crate) fn shoot<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    xs: &[[f64; N]],
    k: usize,
) -> Result<Monodromy<N>, Escape<N>> {
    if xs.len() == 1 {
        return monodromy(sys, grid, xs[0], k);
    }
    let mut out = Monodromy {
        x: xs[0],
        matrix: identity(),
        div_integral: 0.0,
        det: 1.0,
        points: Vec::with_capacity(xs.len()),
        ends: Vec::with_capacity(xs.len()),
        segments: Vec::with_capacity(xs.len()),
    };
    for &x in xs {
        let m = monodromy(sys, grid, x, 1)?;
        out.matrix = mat_mul(&m.matrix, &out.matrix);
        out.div_integral += m.div_integral;
        out.det *= m.det;
        out.points.push(x);
        out.ends.push(m.x);
        out.segments.push(m.matrix);
        out.x = m.x;
    }
    Ok(out)
}

/// The residual `r_i = P(x_i) − x_{i+1}` (`x_k ≡ x_0 + s`, `s` the
/// `shift` of a winding, [`crate::periodic::winding`]) of a shot from
/// `xs`, flattened; for single shooting `P^k(x_0) − x_0 − s`.
pub(crate) fn residual<const N: usize>(
    m: &Monodromy<N>,
    xs: &[[f64; N]],
    shift: &[f64; N],
) -> Vec<f64> {
    let n = xs.len();
    if n == 1 {
        return sub(&sub(&m.x, &xs[0]), shift).to_vec();
    }
    (0..n)
        .flat_map(|i| {
            let r = sub(&m.ends[i], &xs[(i + 1) % n]);
            if i + 1 == n { sub(&r, shift) } else { r }
        })
        .collect()
}

/// The rows of the shooting Jacobian `∂r/∂X` (module docs).
pub(crate) fn jacobian_rows<const N: usize>(m: &Monodromy<N>, n_points: usize) -> Vec<Vec<f64>> {
    let n = n_points * N;
    let mut rows = vec![vec![0.0; n]; n];
    if n_points == 1 {
        for (i, row) in rows.iter_mut().enumerate() {
            row[..N].copy_from_slice(&m.matrix[i]);
            row[i] -= 1.0;
        }
        return rows;
    }
    for (s, a) in m.segments.iter().enumerate() {
        let next = (s + 1) % n_points;
        for i in 0..N {
            let row = &mut rows[s * N + i];
            row[s * N..s * N + N].copy_from_slice(&a[i]);
            row[next * N + i] -= 1.0;
        }
    }
    rows
}

/// The Newton step `J Δ = −r`, flattened; `None` if `J` is singular.
fn newton_step<const N: usize>(m: &Monodromy<N>, xs: &[[f64; N]], r: &[f64]) -> Option<Vec<f64>> {
    if xs.len() == 1 {
        let mut a = m.matrix;
        for (i, row) in a.iter_mut().enumerate() {
            row[i] -= 1.0;
        }
        return solve(a, std::array::from_fn(|i| -r[i])).map(|s| s.to_vec());
    }
    solve_dyn(jacobian_rows(m, xs.len()), r.iter().map(|v| -v).collect())
}

/// `xs + α Δ`.
pub(crate) fn displaced<const N: usize>(xs: &[[f64; N]], d: &[f64], alpha: f64) -> Vec<[f64; N]> {
    xs.iter()
        .enumerate()
        .map(|(j, x)| std::array::from_fn(|i| x[i] + alpha * d[j * N + i]))
        .collect()
}

/// The unknowns of `opts.shooting` from one guess `x`: `[x]`, or the `k`
/// iterates `x, P(x), …, P^{k−1}(x)`.
///
/// # Errors
/// The escape of the chained iterates.
pub(crate) fn unknowns_from<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    x: [f64; N],
    n_points: usize,
) -> Result<Vec<[f64; N]>, Escape<N>> {
    let mut xs = vec![x];
    while xs.len() < n_points {
        let next = strobe_map(sys, grid, xs[xs.len() - 1], 1)?;
        xs.push(next);
    }
    Ok(xs)
}

/// Damped Newton on the shooting residual (with the shift of
/// `opts.winding`) from the unknowns `xs` on a given grid: the converged
/// unknowns, their shot and the iterations used.
///
/// # Errors
/// As [`periodic_orbit`](crate::periodic_orbit()) (`x` in the errors is
/// the first section point).
pub(crate) fn newton_points<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    mut xs: Vec<[f64; N]>,
    opts: &PeriodicOrbitOptions,
) -> Result<(Vec<[f64; N]>, Monodromy<N>, usize), PeriodicOrbitError<N>> {
    let k = opts.period;
    let shift = shift_for(sys, &opts.winding)?;
    let mut m = shoot(sys, grid, &xs, k).map_err(|escape| PeriodicOrbitError::Escaped {
        iteration: 0,
        escape,
    })?;
    let mut g = residual(&m, &xs, &shift);
    let mut r = norm(&g);
    for it in 0..opts.max_iter {
        if r <= opts.residual_tol {
            return Ok((xs, m, it));
        }
        let step = newton_step(&m, &xs, &g).ok_or(PeriodicOrbitError::Singular {
            iteration: it + 1,
            x: xs[0],
        })?;
        let size: f64 = xs.iter().map(norm_sq).sum::<f64>().sqrt();
        let small = norm(&step) <= opts.step_tol * (1.0 + size);
        let mut alpha = 1.0;
        // the last escape, while every trial so far escaped
        let mut escaped: Option<Escape<N>> = None;
        let mut all_escaped = true;
        loop {
            let trial = displaced(&xs, &step, alpha);
            match shoot(sys, grid, &trial, k) {
                Ok(mt) => {
                    all_escaped = false;
                    let gt = residual(&mt, &trial, &shift);
                    let rt = norm(&gt);
                    if small || rt <= (1.0 - 1e-4 * alpha) * r {
                        xs = trial;
                        m = mt;
                        g = gt;
                        r = rt;
                        break;
                    }
                }
                Err(e) => escaped = Some(e),
            }
            alpha *= 0.5;
            if alpha < opts.min_damping {
                return Err(match escaped {
                    Some(escape) if all_escaped => PeriodicOrbitError::Escaped {
                        iteration: it + 1,
                        escape,
                    },
                    _ => PeriodicOrbitError::NoConvergence {
                        iterations: it + 1,
                        residual: r,
                        x: xs[0],
                    },
                });
            }
        }
        if small {
            return Ok((xs, m, it + 1));
        }
    }
    if r <= opts.residual_tol {
        return Ok((xs, m, opts.max_iter));
    }
    Err(PeriodicOrbitError::NoConvergence {
        iterations: opts.max_iter,
        residual: r,
        x: xs[0],
    })
}

pub(crate) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Find a period-`k` orbit of `sys` by damped Newton from `guess` (see the
/// module docs for the method).
///
/// # Errors
/// [`PeriodicOrbitError::Analysis`] for bad options (`winding` on a
/// coordinate `sys` does not declare an angle), a guess that is not
/// finite (`guess`) or a system without a forcing period; [`Escaped`](PeriodicOrbitError::Escaped) if the guess
/// escapes (or every damped trial of a step does);
/// [`Singular`](PeriodicOrbitError::Singular) if `I − M` is singular;
/// [`NoConvergence`](PeriodicOrbitError::NoConvergence) with the last
/// residual; [`Eigen`](PeriodicOrbitError::Eigen) if the multipliers fail.
///
/// ```
/// use analysis::{periodic_orbit, Jacobian, OdeSystem, PeriodicOrbitOptions};
///
/// /// x' = −x + cos t: the periodic solution is (cos t + sin t) / 2.
/// struct Relax;
/// impl OdeSystem<1> for Relax {
///     fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] { [-x[0] + t.cos()] }
///     fn forcing_period(&self) -> Option<f64> { Some(std::f64::consts::TAU) }
/// }
/// impl Jacobian<1> for Relax {
///     fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] { [[-1.0]] }
/// }
/// let orbit = periodic_orbit(&Relax, [0.0], &PeriodicOrbitOptions::default()).unwrap();
/// assert!((orbit.x()[0] - 0.5).abs() < 1e-9);
/// assert!(orbit.stable && orbit.liouville.rel_diff < 1e-8);
/// ```
pub fn periodic_orbit<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    guess: [f64; N],
    opts: &PeriodicOrbitOptions,
) -> Result<PeriodicOrbit<N>, PeriodicOrbitError<N>> {
    opts.validate()?;
    let shift = shift_for(sys, &opts.winding)?;
    require_finite_state(&guess).map_err(|e| e.renamed("guess"))?;
    let grid = StrobeGrid::new(sys, &opts.strobe)?;
    let (_, m, iterations) = newton(sys, &grid, guess, opts)?;
    PeriodicOrbit::from_monodromy(m, opts, &shift, iterations, grid)
        .map_err(PeriodicOrbitError::Eigen)
}

/// Damped Newton on the period-`k` orbit from the guess `x` on a given
/// grid, by `opts.shooting` ([`crate::periodic::shooting`]; multiple
/// shooting starts from the iterates `x, P(x), …, P^{k−1}(x)`): the first
/// section point, the shot and the iterations used.
pub(crate) fn newton<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    x: [f64; N],
    opts: &PeriodicOrbitOptions,
) -> Result<([f64; N], Monodromy<N>, usize), PeriodicOrbitError<N>> {
    let n = opts.shooting.points(opts.period);
    let xs = unknowns_from(sys, grid, x, n).map_err(|escape| PeriodicOrbitError::Escaped {
        iteration: 0,
        escape,
    })?;
    let (xs, m, it) = newton_points(sys, grid, xs, opts)?;
    Ok((xs[0], m, it))
}
