//! Equilibria of any system: every zero of `x ↦ f(t0, x)` that Newton's
//! method finds from a grid of starts in a box.
//!
//! # Method
//! Damped Newton iteration (Dennis & Schnabel, *Numerical Methods for
//! Unconstrained Optimization and Nonlinear Equations*, 1983, §6.3): the
//! step `Δ = −J(x)⁻¹ f(x)` with the analytic Jacobian, shortened by
//! backtracking (halving) until the merit `|f|²` decreases by the Armijo
//! factor `1 − 10⁻⁴ α`. Starts are the points of a regular grid in the
//! box, its centre, and any user seeds; converged points (residual `|f|₂ ≤
//! residual_tol`) inside the box (enlarged by 1 % of its size) are merged
//! when closer than `merge_tol · (1 + |x|)`, keeping the smaller residual.
//! A finite grid can miss equilibria in narrow basins of the Newton map;
//! the model crate cross-checks this finder against its exact solution.
//!
//! For a forced system pass its unforced version, or choose `t`: the
//! finder looks for zeros at the fixed time `t`.

use crate::base::error::AnalysisError;
use crate::base::linsolve::solve;
use crate::base::vector::norm_sq;
use crate::system::traits::Jacobian;

/// Options of [`find_equilibria`]. Build with
/// [`EquilibriumOptions::in_box`].
///
/// # Options
/// * `lower`, `upper` — the search box (required).
/// * `grid` — starts per dimension, `grid^N` in all. Default 5.
/// * `seeds` — extra starting points. Default none.
/// * `t` — the time at which `f(t, ·)` is solved. Default 0.
/// * `residual_tol` — `|f(x*)|₂` needed to accept a point. Default 1e-10.
/// * `max_iter` — Newton iterations per start. Default 60.
/// * `merge_tol` — relative distance under which two points are one.
///   Default 1e-7.
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumOptions<const N: usize> {
    /// Lower corner of the box.
    pub lower: [f64; N],
    /// Upper corner of the box.
    pub upper: [f64; N],
    /// Starts per dimension.
    pub grid: usize,
    /// Extra starts.
    pub seeds: Vec<[f64; N]>,
    /// Time at which zeros of `f(t, ·)` are sought.
    pub t: f64,
    /// Residual needed to accept.
    pub residual_tol: f64,
    /// Iterations per start.
    pub max_iter: usize,
    /// Relative merge distance.
    pub merge_tol: f64,
}

impl<const N: usize> EquilibriumOptions<N> {
    /// Search the box `[lower, upper]` with the default settings.
    pub fn in_box(lower: [f64; N], upper: [f64; N]) -> Self {
        Self {
            lower,
            upper,
            grid: 5,
            seeds: vec![],
            t: 0.0,
            residual_tol: 1e-10,
            max_iter: 60,
            merge_tol: 1e-7,
        }
    }
}

/// A zero of the vector field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoundEquilibrium<const N: usize> {
    /// The point.
    pub x: [f64; N],
    /// `|f(t, x)|₂` there.
    pub residual: f64,
}

/// Newton from one start: the converged point, or `None`.
fn newton<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t: f64,
    mut x: [f64; N],
    opts: &EquilibriumOptions<N>,
) -> Option<FoundEquilibrium<N>> {
    let mut f = sys.rhs(t, &x);
    let mut merit = norm_sq(&f);
    for _ in 0..opts.max_iter {
        if !merit.is_finite() {
            return None;
        }
        if merit.sqrt() <= opts.residual_tol * 1e-3 {
            break;
        }
        let step = solve(sys.jacobian(t, &x), std::array::from_fn(|i| -f[i]))?;
        let mut alpha = 1.0;
        loop {
            let trial: [f64; N] = std::array::from_fn(|i| x[i] + alpha * step[i]);
            let ft = sys.rhs(t, &trial);
            let mt = norm_sq(&ft);
            if mt.is_finite() && mt <= (1.0 - 1e-4 * alpha) * merit {
                x = trial;
                f = ft;
                merit = mt;
                break;
            }
            alpha *= 0.5;
            if alpha < 1e-10 {
                // no descent: a local minimum of |f| that is not a zero
                return (merit.sqrt() <= opts.residual_tol).then_some(FoundEquilibrium {
                    x,
                    residual: merit.sqrt(),
                });
            }
        }
    }
    let residual = merit.sqrt();
    (residual <= opts.residual_tol).then_some(FoundEquilibrium { x, residual })
}

/// Every distinct equilibrium Newton's method finds from the grid and
/// seeds, sorted lexicographically by coordinates.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for a box with `lower > upper` or
/// non-finite corners, `grid == 0` with no seeds, or non-positive
/// tolerances.
pub fn find_equilibria<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    opts: &EquilibriumOptions<N>,
) -> Result<Vec<FoundEquilibrium<N>>, AnalysisError> {
    for i in 0..N {
        if !(opts.lower[i].is_finite()
            && opts.upper[i].is_finite()
            && opts.lower[i] <= opts.upper[i])
        {
            return Err(AnalysisError::invalid(
                "lower/upper",
                format!("[{}, {}] in coordinate {i}", opts.lower[i], opts.upper[i]),
                "finite with lower <= upper in every coordinate",
            ));
        }
    }
    crate::base::error::require_positive("residual_tol", opts.residual_tol)?;
    crate::base::error::require_positive("merge_tol", opts.merge_tol)?;
    if opts.grid == 0 && opts.seeds.is_empty() {
        return Err(AnalysisError::invalid(
            "grid",
            0,
            ">= 1 when there are no seeds",
        ));
    }
    let mut starts = opts.seeds.clone();
    // the centre of the box is always tried (an even grid would skip it)
    starts.push(std::array::from_fn(|i| {
        0.5 * (opts.lower[i] + opts.upper[i])
    }));
    if opts.grid > 0 {
        let total = opts
            .grid
            .checked_pow(N as u32)
            .unwrap_or(usize::MAX)
            .min(1_000_000);
        for k in 0..total {
            let mut idx = k;
            starts.push(std::array::from_fn(|i| {
                let j = idx % opts.grid;
                idx /= opts.grid;
                if opts.grid == 1 {
                    0.5 * (opts.lower[i] + opts.upper[i])
                } else {
                    opts.lower[i]
                        + (opts.upper[i] - opts.lower[i]) * j as f64 / (opts.grid - 1) as f64
                }
            }));
        }
    }
    let inside = |x: &[f64; N]| {
        (0..N).all(|i| {
            let pad = 0.01 * (opts.upper[i] - opts.lower[i]).max(1e-12);
            x[i] >= opts.lower[i] - pad && x[i] <= opts.upper[i] + pad
        })
    };
    let mut found: Vec<FoundEquilibrium<N>> = Vec::new();
    for s in starts {
        let Some(e) = newton(sys, opts.t, s, opts) else {
            continue;
        };
        if !inside(&e.x) {
            continue;
        }
        let near = |a: &[f64; N], b: &[f64; N]| {
            let d: f64 = (0..N).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
            d <= opts.merge_tol * (1.0 + norm_sq(a).sqrt())
        };
        match found.iter_mut().find(|f| near(&f.x, &e.x)) {
            Some(f) if e.residual < f.residual => *f = e,
            Some(_) => {}
            None => found.push(e),
        }
    }
    // exact zeros print as 0, not -0 or 1e-300
    for f in &mut found {
        for v in &mut f.x {
            if v.abs() < 1e-300 {
                *v = 0.0;
            }
        }
    }
    found.sort_by(|a, b| {
        a.x.iter()
            .zip(&b.x)
            .map(|(p, q)| p.total_cmp(q))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(found)
}
