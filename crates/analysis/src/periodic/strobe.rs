//! The stroboscopic (period) map of a periodically forced system, its
//! derivative (the monodromy matrix) and the integral of the divergence
//! along it: the building block of periodic orbits
//! ([`crate::periodic::periodic_orbit`](mod@crate::periodic::periodic_orbit)) and their continuation
//! ([`crate::periodic::continuation`](mod@crate::periodic::continuation)).
//!
//! # Method
//! For `ẋ = f(t, x)` with `f(t + T, x) = f(t, x)` the stroboscopic map is
//! `P(x) = φ(t0 + T; t0, x)`, the state one forcing period after phase
//! `t0`; `P^k` composes `k` periods. It is computed by classical RK4 on the
//! step grid of the orbit diagrams ([`orbit_grid`](crate::orbit_grid)): a
//! period of `M = ⌈T / dt⌉` steps of `h = T / M`, so that a section point of
//! an orbit diagram is a point of the very same discrete map.
//!
//! The monodromy matrix `DP^k(x)` comes from the variational equations
//! `V̇ = J(t, x(t)) V`, `V(t0) = I`, integrated by RK4 along the four stage
//! states of each state step (as in [`TangentStepper`](crate::TangentStepper)):
//! this tangent propagator is the exact derivative of the RK4 map, so Newton's
//! method on `P^k(x) = x` converges quadratically (Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, §I.14 and §II.6 for the variational equations of a
//! Runge–Kutta method). The Jacobian is evaluated once per stage and used
//! both for `J V` and for its trace.
//!
//! `∫ div f dt = ∫ tr J dt` over the `k` periods is accumulated with the RK4
//! weights `h/6 (1, 2, 2, 1)` on the same stage states. By Liouville's
//! formula `det DP^k = exp(∫ div f dt)` for the exact flow; for the RK4 map
//! the two differ by the method's truncation error (`O(h⁴)` relative), which
//! is what the Liouville check of [`crate::periodic::periodic_orbit`](mod@crate::periodic::periodic_orbit) reports.
//!
//! An escape of the state (checked after every step by
//! [`EscapeBound::step`]) is returned as a typed [`Escape`], never as NaN.
//!
//! # A second integrator
//! With [`StrobeIntegrator::Dopri5`] the same map is computed by adaptive
//! Dormand–Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
//! §II.4), each period ending exactly at `t0 + jT`: the state with
//! [`Dopri5Stepper`], the monodromy matrix with the variational equations
//! in the same error norm ([`Dopri5TangentStepper`](crate::Dopri5TangentStepper)), and `∫ div f dt` by
//! the method's own weights on its stage states. That map is the flow's to
//! within the tolerance, not one discrete map, so its derivative is exact
//! only to that tolerance; it is there so that a periodic orbit or a
//! bifurcation value computed on the RK4 grid can be checked against an
//! integrator of another order ([`crate::evidence::convergence`]).

use crate::base::error::{AnalysisError, require_finite, require_positive};
use crate::integrate::dopri5::{Dopri5Stepper, Dopri5Tolerances};
use crate::integrate::escape::EscapeBound;
use crate::integrate::outcome::Escape;
use crate::integrate::rk4::Rk4Stepper;
use crate::integrate::stepper::Stepper;
use crate::system::traits::OdeSystem;

/// The integrator of a stroboscopic map.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StrobeIntegrator {
    /// Classical RK4 on the grid of `⌈T / dt⌉` equal steps per period (the
    /// orbit diagrams' grid): the map and its exact derivative.
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with these tolerances, each period
    /// ending exactly at `t0 + jT` (see the module docs).
    Dopri5(Dopri5Tolerances),
}

/// Options of the stroboscopic map ([`StrobeGrid::new`]).
///
/// # Options
/// * `t0` — the phase (time) at which the section is taken. Default `0`.
/// * `dt` — the largest step: a period is divided into `⌈T / dt⌉` equal
///   steps (the grid of [`orbit_grid`](crate::orbit_grid)). Default `0.01`.
/// * `escape` — the escape bound checked after every step. Default
///   [`EscapeBound::default`].
/// * `integrator` — RK4 on the `dt` grid, or DOPRI5 at given tolerances
///   (`dt` then only fixes the grid's steps per period, which the
///   continuation keeps across parameter values). Default
///   [`StrobeIntegrator::Rk4`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrobeOptions {
    /// Phase of the section.
    pub t0: f64,
    /// Largest step.
    pub dt: f64,
    /// When a trajectory counts as escaped.
    pub escape: EscapeBound,
    /// The integrator.
    pub integrator: StrobeIntegrator,
}

impl Default for StrobeOptions {
    fn default() -> Self {
        Self {
            t0: 0.0,
            dt: 0.01,
            escape: EscapeBound::default(),
            integrator: StrobeIntegrator::Rk4,
        }
    }
}

impl StrobeOptions {
    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        require_finite("t0", self.t0)?;
        require_positive("dt", self.dt)?;
        require_positive("escape.max_norm", self.escape.max_norm)?;
        match &self.integrator {
            StrobeIntegrator::Rk4 => Ok(()),
            StrobeIntegrator::Dopri5(tol) => tol.validate(),
        }
    }
}

/// The step grid of a stroboscopic map: `M` steps of `h = T / M` per
/// forcing period `T`, from phase `t0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrobeGrid {
    /// Phase of the section.
    pub t0: f64,
    /// The forcing period `T`.
    pub period: f64,
    /// Steps per period `M`.
    pub steps_per_period: u64,
    /// The step `h = T / M`.
    pub h: f64,
    /// The escape bound.
    pub escape: EscapeBound,
    /// The integrator (with [`StrobeIntegrator::Dopri5`] the grid's `M`
    /// and `h` are not used by the map).
    pub integrator: StrobeIntegrator,
}

impl StrobeGrid {
    /// The grid of `sys` (its [`forcing_period`](OdeSystem::forcing_period))
    /// under `opts`: `M = ⌈T / dt⌉` (with the relative slack `1e-12` of
    /// [`orbit_grid`](crate::orbit_grid), so the two grids are the same).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for bad options, if the system has
    /// no forcing period (`forcing_period`, `"none"`), or if the period is
    /// not finite and positive or needs 2^53 steps or more.
    pub fn new<S: OdeSystem<N> + ?Sized, const N: usize>(
        sys: &S,
        opts: &StrobeOptions,
    ) -> Result<Self, AnalysisError> {
        opts.validate()?;
        let period = forcing_period(sys)?;
        let m = (period / opts.dt * (1.0 - 1e-12)).ceil().max(1.0);
        if m >= 9_007_199_254_740_992.0 {
            return Err(AnalysisError::invalid(
                "dt",
                opts.dt,
                "at most 2^53 steps per period",
            ));
        }
        let m = m as u64;
        Ok(Self {
            t0: opts.t0,
            period,
            steps_per_period: m,
            h: period / m as f64,
            escape: opts.escape,
            integrator: opts.integrator,
        })
    }

    /// The same number of steps per period on another period `T'` (step
    /// `T' / M`): the grid of a nearby parameter value, so that the map is a
    /// smooth function of the parameter (the continuation's finite
    /// differences need that; `⌈T / dt⌉` jumps).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] if `period` is not finite and
    /// positive.
    pub fn with_period(&self, period: f64) -> Result<Self, AnalysisError> {
        require_positive("forcing_period", period)?;
        Ok(Self {
            period,
            h: period / self.steps_per_period as f64,
            ..*self
        })
    }

    /// The same number of steps per period on the forcing period of `sys`.
    ///
    /// # Errors
    /// As [`StrobeGrid::with_period`], and if `sys` has no forcing period.
    pub fn for_system<S: OdeSystem<N> + ?Sized, const N: usize>(
        &self,
        sys: &S,
    ) -> Result<Self, AnalysisError> {
        self.with_period(forcing_period(sys)?)
    }

    /// `t0 + jT`, the time of the `j`-th section point.
    pub fn section_time(&self, j: usize) -> f64 {
        self.t0 + j as f64 * self.period
    }
}

/// The forcing period of `sys`, which must be `Some`, finite and positive.
pub(crate) fn forcing_period<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
) -> Result<f64, AnalysisError> {
    match sys.forcing_period() {
        Some(t) => {
            require_positive("forcing_period", t)?;
            Ok(t)
        }
        None => Err(AnalysisError::invalid(
            "forcing_period",
            "none",
            "Some(T): a periodically forced system",
        )),
    }
}

/// `P^k(x0)` (the state after `k` periods) on `grid`, state only (the
/// arithmetic of [`Rk4Stepper`], bit for bit the state of [`monodromy`](crate::monodromy)).
/// `k = 0` returns `x0`.
///
/// # Errors
/// The [`Escape`] if the trajectory leaves the bound (or `x0` is already
/// out of it or not finite).
pub fn strobe_map<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    x0: [f64; N],
    k: usize,
) -> Result<[f64; N], Escape<N>> {
    if let Some(e) = grid.escape.check_initial(grid.t0, &x0) {
        return Err(e);
    }
    if let StrobeIntegrator::Dopri5(tol) = grid.integrator {
        let mut st = Dopri5Stepper::new(sys, grid.t0, x0, tol);
        for j in 1..=k {
            let t_end = grid.section_time(j);
            st.stop_at(t_end);
            while st.t() < t_end {
                grid.escape.step(&mut st)?;
            }
        }
        return Ok(*st.state());
    }
    let n = grid.steps_per_period * k as u64;
    let mut st = Rk4Stepper::new(sys, grid.t0, x0, grid.h);
    while st.steps() < n {
        grid.escape.step(&mut st)?;
    }
    Ok(*st.state())
}

/// Where a run of whole forcing periods ended ([`advance_periods`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Advanced<const N: usize> {
    /// The state `x` after the last period, at time `t = t0 + n T`.
    Reached {
        /// The time, `t0 + n T`.
        t: f64,
        /// The state.
        x: [f64; N],
    },
    /// The run left the escape bound first (or `x0` was already out of it
    /// or not finite).
    Escaped(Escape<N>),
}

/// The state of `sys` after `periods` forcing periods from `(opts.t0,
/// x0)`: the stroboscopic map `P^periods` on the system's own grid
/// ([`StrobeGrid::new`]: `⌈T / dt⌉` equal RK4 steps a period, or DOPRI5),
/// escapes checked after every step. The same state as an orbit run's
/// section point after `periods` periods with the same `dt`.
///
/// ```
/// use analysis::{advance_periods, Advanced, OdeSystem, StrobeOptions};
///
/// /// x' = −x + cos t: the periodic solution (cos t + sin t) / 2.
/// struct Forced;
/// impl OdeSystem<1> for Forced {
///     fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] { [-x[0] + t.cos()] }
///     fn forcing_period(&self) -> Option<f64> { Some(std::f64::consts::TAU) }
/// }
/// // from the periodic orbit's point at t = 0, three periods later it is there again
/// let Advanced::Reached { t, x } = advance_periods(&Forced, [0.5], 3, &StrobeOptions::default())
///     .unwrap() else { panic!("escaped") };
/// assert!((t - 3.0 * std::f64::consts::TAU).abs() < 1e-12);
/// assert!((x[0] - 0.5).abs() < 1e-9);
/// ```
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options or a system without a
/// forcing period (as [`StrobeGrid::new`]); an escape is not an error but
/// [`Advanced::Escaped`].
pub fn advance_periods<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    x0: [f64; N],
    periods: usize,
    opts: &StrobeOptions,
) -> Result<Advanced<N>, AnalysisError> {
    let grid = StrobeGrid::new(sys, opts)?;
    Ok(match strobe_map(sys, &grid, x0, periods) {
        Ok(x) => Advanced::Reached {
            t: grid.section_time(periods),
            x,
        },
        Err(e) => Advanced::Escaped(e),
    })
}
