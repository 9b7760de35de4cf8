//! Periodic orbits of a periodically forced system: fixed points of the
//! `k`-fold stroboscopic map `P^k` ([`crate::periodic::strobe`]) found by Newton's
//! method from a guess, with their Floquet multipliers, stability and the
//! Liouville check.
//!
//! # Method
//! Damped Newton iteration on `G(x) = P^k(x) − x` (Dennis & Schnabel,
//! *Numerical Methods for Unconstrained Optimization and Nonlinear
//! Equations*, 1983, §6.3): the step `Δ` solves `(M − I) Δ = −G(x)` with
//! `M = DP^k(x)` the monodromy matrix of the RK4 map (exact derivative, so
//! the convergence is quadratic), shortened by halving until `|G|` decreases
//! by the Armijo factor `1 − 10⁻⁴ α` (a trial that escapes counts as no
//! decrease). That is single shooting, one trajectory of `k` periods;
//! by default the same iteration runs on the `k` section points at once
//! (multiple shooting, [`crate::periodic::shooting`]), whose Jacobian is
//! made of one-period matrices only.
//!
//! The Floquet multipliers are the eigenvalues of `M` at the orbit,
//! computed from the `k` one-period matrices by the periodic Schur
//! iteration ([`crate::periodic::periodic_schur`]) so that multipliers
//! spanning many decades stay accurate, ordered by decreasing modulus,
//! ties by increasing argument in `(−π, π]`; [`floquet_multipliers`] gives
//! the explicit product's eigenvalues (faer, through [`eigenvalues`]), the
//! reference where the product is well conditioned. The orbit is
//! stable when every `|μ| < 1` (Kuznetsov, *Elements of Applied Bifurcation
//! Theory*, §1.5). By Liouville's formula `Π μ = det M = exp(∫₀^{kT} div f
//! dt)`; the relative difference of the two, both computed, is reported as
//! a check of the whole computation (it is the RK4 truncation error of the
//! determinant, `O(h⁴)`).

use crate::base::error::{AnalysisError, require_positive};
use crate::integrate::outcome::Escape;
use crate::local::eigen::{Complex, EigenError, eigenvalues, sort_by_modulus};
use crate::periodic::monodromy::Monodromy;
use crate::periodic::periodic_schur::product_multipliers;
use crate::periodic::strobe::{StrobeGrid, StrobeOptions};
use crate::periodic::winding::Winding;

/// How a period-`k` orbit is shot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shooting {
    /// One unknown `x`, residual `P^k(x) − x`.
    Single,
    /// `k` unknowns, one per section point, residuals `P(x_i) − x_{i+1}`
    /// (see the module docs).
    #[default]
    Multiple,
}

impl Shooting {
    /// The number of section points that are unknowns for period `k`.
    pub fn points(self, k: usize) -> usize {
        match self {
            Shooting::Single => 1,
            Shooting::Multiple => k,
        }
    }

    /// Lower-case name, e.g. `"multiple shooting"`.
    pub fn name(self) -> &'static str {
        match self {
            Shooting::Single => "single shooting",
            Shooting::Multiple => "multiple shooting",
        }
    }
}

/// Options of [`periodic_orbit`](crate::periodic_orbit()).
///
/// # Options
/// * `period` — `k`, the number of forcing periods of the orbit. Default `1`.
/// * `strobe` — the phase, step and escape bound of the map. Default
///   [`StrobeOptions::default`].
/// * `residual_tol` — converged when `|P^k(x) − x|₂ ≤ residual_tol`.
///   Default `1e-10`.
/// * `step_tol` — or when the full Newton step is at most
///   `step_tol · (1 + |x|₂)` (the step is then taken). Default `1e-10`.
/// * `max_iter` — Newton iterations. Default `50`.
/// * `min_damping` — the line search halves the Newton step while the
///   residual does not decrease, down to this fraction of it, then gives
///   up. Default `1e-6` (20 halvings); a caller that only wants the orbit a
///   trajectory is already near (certification) stops much sooner.
/// * `shooting` — single shooting on `P^k(x) = x`, or multiple shooting on
///   the `k` section points ([`crate::periodic::shooting`]; the same for
///   `k = 1`). Default [`Shooting::Multiple`].
/// * `winding` — the whole turns of angle coordinates over the `k` periods
///   of a running orbit: the residual is `P^k(x) − x − Σ m_i L_i e_i`
///   ([`crate::periodic::winding`]); every coordinate that winds must be
///   declared an angle ([`OdeSystem::angle_coordinates`](crate::OdeSystem::angle_coordinates)),
///   or the search is an [`AnalysisError::InvalidOption`] (`winding`).
///   Default [`Winding::NONE`] (librating orbits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicOrbitOptions {
    /// Periods `k` of the orbit.
    pub period: usize,
    /// The stroboscopic map.
    pub strobe: StrobeOptions,
    /// Residual tolerance.
    pub residual_tol: f64,
    /// Relative step tolerance.
    pub step_tol: f64,
    /// Newton iterations.
    pub max_iter: usize,
    /// Smallest damping of the line search.
    pub min_damping: f64,
    /// Single or multiple shooting.
    pub shooting: Shooting,
    /// Turns of the angle coordinates over `k` periods.
    pub winding: Winding,
}

impl Default for PeriodicOrbitOptions {
    fn default() -> Self {
        Self {
            period: 1,
            strobe: StrobeOptions::default(),
            residual_tol: 1e-10,
            step_tol: 1e-10,
            max_iter: 50,
            min_damping: 1e-6,
            shooting: Shooting::Multiple,
            winding: Winding::NONE,
        }
    }
}

impl PeriodicOrbitOptions {
    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        if self.period == 0 {
            return Err(AnalysisError::invalid("period", 0, ">= 1"));
        }
        self.strobe.validate()?;
        require_positive("residual_tol", self.residual_tol)?;
        require_positive("step_tol", self.step_tol)?;
        if self.max_iter == 0 {
            return Err(AnalysisError::invalid("max_iter", 0, ">= 1"));
        }
        if !(self.min_damping > 0.0 && self.min_damping <= 1.0) {
            return Err(AnalysisError::invalid(
                "min_damping",
                self.min_damping,
                "in (0, 1]",
            ));
        }
        Ok(())
    }
}

/// Why no periodic orbit was returned.
#[derive(Debug, Clone, PartialEq)]
pub enum PeriodicOrbitError<const N: usize> {
    /// Bad options or a system without a forcing period
    /// ([`AnalysisError::InvalidOption`]), or a cancelled continuation
    /// ([`AnalysisError::Cancelled`]).
    Analysis(AnalysisError),
    /// The trajectory from the current iterate escaped (at the guess, or at
    /// every damped trial of a step).
    Escaped {
        /// Newton iteration (0: the guess).
        iteration: usize,
        /// The escape.
        escape: Escape<N>,
    },
    /// `I − M` is singular to working precision at the iterate `x`.
    Singular {
        /// Newton iteration.
        iteration: usize,
        /// The iterate.
        x: [f64; N],
    },
    /// No convergence within `max_iter` iterations, or no decrease along the
    /// Newton direction: the last iterate and its residual.
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// `|P^k(x) − x|₂` at the last iterate.
        residual: f64,
        /// The last iterate.
        x: [f64; N],
    },
    /// The multipliers could not be computed.
    Eigen(EigenError),
}

impl<const N: usize> std::fmt::Display for PeriodicOrbitError<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Analysis(e) => write!(f, "{e}"),
            Self::Escaped { iteration, escape } => write!(
                f,
                "Newton iteration {iteration}: the trajectory escaped at t = {} ({})",
                crate::base::error::shown(escape.t),
                escape.reason
            ),
            Self::Singular { iteration, .. } => {
                write!(f, "Newton iteration {iteration}: I − M is singular")
            }
            Self::NoConvergence {
                iterations,
                residual,
                ..
            } => write!(
                f,
                "Newton did not converge in {iterations} iterations (residual {residual:e})"
            ),
            Self::Eigen(e) => write!(f, "Floquet multipliers: {e}"),
        }
    }
}

impl<const N: usize> std::error::Error for PeriodicOrbitError<N> {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Analysis(e) => Some(e),
            Self::Eigen(e) => Some(e),
            _ => None,
        }
    }
}

impl<const N: usize> From<AnalysisError> for PeriodicOrbitError<N> {
    fn from(e: AnalysisError) -> Self {
        Self::Analysis(e)
    }
}

/// The Liouville check of an orbit: `det M` (and `Π μ`) against
/// `exp(∫ div f dt)` over `kT`.
///
/// `det M` is the product of the one-period determinants
/// ([`Monodromy::det`](crate::Monodromy)); `Π μ` equals it only as well as
/// the smallest multiplier is known, to about `ε · max|μ|` absolutely, so
/// for a long or strongly contracting orbit (multipliers spanning more than
/// ~8 orders of magnitude) `multiplier_rel_diff` measures the eigenvalue
/// rounding, not the orbit. Both differences are the RK4 truncation error
/// of the determinant otherwise, `O(kT h⁴)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Liouville {
    /// `det M` (product of the one-period determinants).
    pub det: f64,
    /// `Π μ` (real part; the imaginary part is rounding).
    pub product: f64,
    /// `exp(∫ div f dt)`.
    pub exp_div_integral: f64,
    /// `|det M − exp(∫ div f dt)| / exp(∫ div f dt)`: the check.
    pub rel_diff: f64,
    /// `|Π μ − exp(∫ div f dt)| / exp(∫ div f dt)` (the complex modulus of
    /// the difference).
    pub multiplier_rel_diff: f64,
}

impl Liouville {
    /// The check from `det M`, the multipliers and `∫ div f dt`.
    pub fn new(det: f64, multipliers: &[Complex], div_integral: f64) -> Self {
        let prod = multipliers.iter().fold(Complex::new(1.0, 0.0), |a, z| {
            Complex::new(a.re * z.re - a.im * z.im, a.re * z.im + a.im * z.re)
        });
        let e = div_integral.exp();
        Self {
            det,
            product: prod.re,
            exp_div_integral: e,
            rel_diff: (det - e).abs() / e,
            multiplier_rel_diff: (prod.re - e).hypot(prod.im) / e,
        }
    }
}

/// A periodic orbit of period `k` (a fixed point of `P^k`).
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit<const N: usize> {
    /// `k`.
    pub period: usize,
    /// The `k` section points `x*, P(x*), …, P^{k−1}(x*)`.
    pub points: Vec<[f64; N]>,
    /// The monodromy matrix `DP^k(x*)`.
    pub monodromy: [[f64; N]; N],
    /// Floquet multipliers, by decreasing modulus: the periodic Schur
    /// iteration on the one-period matrices
    /// ([`product_multipliers`]); for a
    /// well-conditioned orbit the same as [`floquet_multipliers`] of
    /// `monodromy` to rounding.
    pub multipliers: Vec<Complex>,
    /// Every `|μ| < 1`.
    pub stable: bool,
    /// `∫ div f dt` over `kT`.
    pub div_integral: f64,
    /// The Liouville check.
    pub liouville: Liouville,
    /// The turns of its angle coordinates over the `k` periods
    /// ([`Winding::NONE`] for a librating orbit): `P^k(x*) = x* + s`.
    pub winding: Winding,
    /// `|P^k(x*) − x* − s|₂`, `s` the shift of the winding.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// The step grid of the map.
    pub grid: StrobeGrid,
}

impl<const N: usize> PeriodicOrbit<N> {
    /// The orbit of a converged shot under `opts` (its period and winding;
    /// `shift` the winding's shift): its segment starts are the section
    /// points; the multipliers by the periodic Schur iteration on its
    /// segment matrices.
    pub(crate) fn from_monodromy(
        m: Monodromy<N>,
        opts: &PeriodicOrbitOptions,
        shift: &[f64; N],
        iterations: usize,
        grid: StrobeGrid,
    ) -> Result<Self, EigenError> {
        let multipliers = product_multipliers(&m.segments)?;
        let k = m.points.len();
        let residual = (0..k)
            .map(|i| {
                let mut r = sub(&m.ends[i], &m.points[(i + 1) % k]);
                if i + 1 == k {
                    r = sub(&r, shift);
                }
                r.iter().map(|v| v * v).sum::<f64>()
            })
            .sum::<f64>()
            .sqrt();
        Ok(Self {
            period: opts.period,
            winding: opts.winding,
            points: m.points,
            monodromy: m.matrix,
            stable: multipliers.iter().all(|z| z.abs() < 1.0),
            liouville: Liouville::new(m.det, &multipliers, m.div_integral),
            multipliers,
            div_integral: m.div_integral,
            residual,
            iterations,
            grid,
        })
    }

    /// The section point `x*` Newton converged to.
    pub fn x(&self) -> [f64; N] {
        self.points[0]
    }
}

/// Eigenvalues of a monodromy matrix ordered by decreasing modulus, ties
/// (equal moduli, as in a conjugate pair) by increasing argument in
/// `(−π, π]`.
///
/// # Errors
/// As [`eigenvalues`].
pub fn floquet_multipliers<const N: usize>(m: &[[f64; N]; N]) -> Result<Vec<Complex>, EigenError> {
    let mut ev = eigenvalues(m)?;
    sort_by_modulus(&mut ev);
    Ok(ev)
}

pub(crate) fn sub<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| a[i] - b[i])
}
