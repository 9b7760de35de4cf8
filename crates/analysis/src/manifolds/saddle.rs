//! A period-1 saddle of the stroboscopic map, found by multiple shooting
//! within the period and continued in a parameter.
//!
//! # Method
//! A saddle of a forced oscillator near a hilltop is strongly unstable: at
//! the fuel-slosh model's hilltop, `μ ≈ e^{√2 T} ≈ 3 · 10³`, so a guess `ε`
//! off the orbit is `3 · 10³ ε` off after one period and single shooting
//! over the period ([`periodic_orbit`](crate::periodic_orbit())) leaves the
//! linear range from any guess but the orbit. The period is therefore cut
//! into `m` segments of (nearly) equal step counts on the map's own RK4
//! grid (Keller 1968; Ascher, Mattheij & Russell 1995, §4.3): the unknowns
//! are the segment starts `x_0 … x_{m−1}`, the residuals
//! `φ_j(x_j) − x_{j+1}` (cyclically, `x_m = x_0`), and Newton's matrix has
//! the blocks `Dφ_j` on the diagonal and `−I` beside it. Each segment
//! amplifies an error only `μ^{1/m}`-fold. The monodromy matrix is
//! `Dφ_{m−1} ⋯ Dφ_0`, its eigenvalues the multipliers.

use crate::base::error::{AnalysisError, require_positive};
use crate::base::linsolve::solve_dyn;
use crate::local::eigen::Complex;
use crate::periodic::bifurcation_points::flip_vector;
use crate::periodic::monodromy::{MonodromyStepper, identity, mat_mul};
use crate::periodic::periodic_orbit::floquet_multipliers;
use crate::periodic::strobe::{StrobeGrid, StrobeOptions};
use crate::system::traits::Jacobian;

/// Options of [`saddle_orbit`].
///
/// # Options
/// * `strobe` — the stroboscopic map (phase, step, escape). Default
///   [`StrobeOptions::default`].
/// * `segments` — `m`, the shooting segments per period (1 to the steps
///   per period). Default `8`.
/// * `tol` — Newton stops when the residual's Euclidean norm is below.
///   Default `1e-10`.
/// * `max_iter` — Newton iterations. Default `30`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaddleOptions {
    /// The map.
    pub strobe: StrobeOptions,
    /// Segments per period.
    pub segments: usize,
    /// Residual tolerance.
    pub tol: f64,
    /// Newton iterations.
    pub max_iter: usize,
}

impl Default for SaddleOptions {
    fn default() -> Self {
        Self {
            strobe: StrobeOptions::default(),
            segments: 8,
            tol: 1e-10,
            max_iter: 30,
        }
    }
}

/// A period-1 orbit with exactly one multiplier outside the unit circle,
/// real and above 1: its unstable manifold is one curve through the
/// section point, each half (branch) invariant.
#[derive(Debug, Clone, PartialEq)]
pub struct Saddle<const N: usize> {
    /// The parameter value.
    pub p: f64,
    /// The section point (at the strobe's phase).
    pub x: [f64; N],
    /// The segment starts (`points[0] = x`).
    pub points: Vec<[f64; N]>,
    /// The monodromy matrix.
    pub monodromy: [[f64; N]; N],
    /// Its eigenvalues, by decreasing modulus.
    pub multipliers: Vec<Complex>,
    /// Newton's final residual.
    pub residual: f64,
    /// The unstable multiplier `μ > 1`.
    pub mu: f64,
    /// Its unit eigenvector (largest component positive).
    pub direction: [f64; N],
}

/// A segment's end and its matrix.
type Segment<const N: usize> = ([f64; N], [[f64; N]; N]);

/// The segment ends and matrices of the shot from `points`.
fn shoot<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    points: &[[f64; N]],
) -> Result<Vec<Segment<N>>, String> {
    let m = points.len() as u64;
    let total = grid.steps_per_period;
    let mut out = Vec::with_capacity(points.len());
    for (j, x) in points.iter().enumerate() {
        let (a, b) = (j as u64 * total / m, (j as u64 + 1) * total / m);
        let g = StrobeGrid {
            t0: grid.t0 + a as f64 * grid.h,
            ..*grid
        };
        let mut st = MonodromyStepper::new(sys, &g, *x);
        for _ in a..b {
            grid.escape
                .step(&mut st)
                .map_err(|e| format!("segment {j} escaped at t = {}", e.t))?;
        }
        out.push((st.x, st.v));
    }
    Ok(out)
}

/// The period-1 saddle of `sys` at parameter value `p` (a label) by
/// multiple shooting from the segment starts `guess` (one point: every
/// segment starts there), as the [module docs](self) say.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] naming `saddle` when Newton fails
/// (an escape, a singular matrix, no convergence) or the orbit is no
/// saddle (no multiplier outside the unit circle, more than one, or one
/// not real and above 1, as a flip saddle's, whose branches swap every
/// period); bad options.
pub fn saddle_orbit<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    p: f64,
    guess: &[[f64; N]],
    opts: &SaddleOptions,
) -> Result<Saddle<N>, AnalysisError> {
    opts.strobe.validate()?;
    require_positive("tol", opts.tol)?;
    let grid = StrobeGrid::new(sys, &opts.strobe)?;
    if opts.segments == 0 || opts.segments as u64 > grid.steps_per_period {
        return Err(AnalysisError::invalid(
            "segments",
            opts.segments,
            "between 1 and the steps per period",
        ));
    }
    let m = opts.segments;
    if guess.len() != 1 && guess.len() != m {
        return Err(AnalysisError::invalid(
            "guess",
            guess.len(),
            "1 point or one per segment",
        ));
    }
    let mut xs: Vec<[f64; N]> = (0..m).map(|j| guess[j.min(guess.len() - 1)]).collect();
    let fail = |why: String| {
        AnalysisError::invalid("saddle", format!("at {p}: {why}"), "a converged saddle")
    };
    let mut residual = f64::INFINITY;
    let mut shot = shoot(sys, &grid, &xs).map_err(fail)?;
    for _ in 0..=opts.max_iter {
        let r: Vec<f64> = (0..m)
            .flat_map(|j| {
                let next = xs[(j + 1) % m];
                (0..N).map(move |i| (j, i, next[i]))
            })
            .map(|(j, i, next)| shot[j].0[i] - next)
            .collect();
        residual = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        if residual < opts.tol {
            break;
        }
        let n = m * N;
        let mut a = vec![vec![0.0; n]; n];
        for j in 0..m {
            let next = (j + 1) % m;
            for i in 0..N {
                for c in 0..N {
                    a[j * N + i][j * N + c] += shot[j].1[i][c];
                }
                a[j * N + i][next * N + i] -= 1.0;
            }
        }
        let d = solve_dyn(a, r.iter().map(|v| -v).collect())
            .ok_or_else(|| fail("a singular Newton matrix".into()))?;
        for j in 0..m {
            for i in 0..N {
                xs[j][i] += d[j * N + i];
            }
        }
        shot = shoot(sys, &grid, &xs).map_err(fail)?;
    }
    if residual.is_nan() || residual >= opts.tol {
        return Err(fail(format!(
            "no convergence in {} iterations (residual {residual:e})",
            opts.max_iter
        )));
    }
    let monodromy = shot.iter().fold(identity(), |acc, (_, v)| mat_mul(v, &acc));
    let multipliers = floquet_multipliers(&monodromy).map_err(|e| fail(e.to_string()))?;
    let outside: Vec<&Complex> = multipliers
        .iter()
        .filter(|m| m.re.hypot(m.im) > 1.0)
        .collect();
    let mu = match outside.as_slice() {
        [c] if c.im == 0.0 && c.re > 1.0 => c.re,
        [c] => {
            return Err(fail(format!(
                "its unstable multiplier {} + {}i is not real and above 1",
                c.re, c.im
            )));
        }
        other => {
            return Err(fail(format!(
                "{} multipliers outside the unit circle, not one",
                other.len()
            )));
        }
    };
    let direction =
        flip_vector(&monodromy, mu).ok_or_else(|| fail("no eigenvector of μ".into()))?;
    Ok(Saddle {
        p,
        x: xs[0],
        points: xs,
        monodromy,
        multipliers,
        residual,
        mu,
        direction,
    })
}

/// The period-1 saddle of `sys_of(p)` at each of `values` in order: from
/// `guess` at the first, from the previous saddle's segment starts after
/// (natural continuation). Stops at the first value where Newton fails or
/// the orbit is no saddle; returns the saddles reached and why it
/// stopped.
pub fn continue_saddle<S: Jacobian<N>, const N: usize>(
    sys_of: impl Fn(f64) -> S,
    values: &[f64],
    guess: [f64; N],
    opts: &SaddleOptions,
) -> (Vec<Saddle<N>>, Option<String>) {
    let mut out: Vec<Saddle<N>> = Vec::new();
    for &p in values {
        let start = out.last().map_or_else(|| vec![guess], |s| s.points.clone());
        match saddle_orbit(&sys_of(p), p, &start, opts) {
            Ok(s) => out.push(s),
            Err(e) => return (out, Some(e.to_string())),
        }
    }
    (out, None)
}
