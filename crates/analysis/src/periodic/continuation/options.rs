//! The options of a continuation ([`ContinuationOptions`]) and their
//! defaults.

use crate::base::error::{AnalysisError, require_positive};
use crate::base::sweep::Direction;
use crate::periodic::bifurcation_points::BifurcationKind;
use crate::periodic::periodic_orbit::PeriodicOrbitOptions;

/// The most quarterings of the finite-difference step in `p`
/// ([`ContinuationOptions::fd_rtol`]): `δ` down to `4⁻⁸ δ_0 ≈ 1.5·10⁻⁵ δ_0`.
pub const FD_REFINEMENTS: usize = 8;

/// Options of [`continue_orbit`](crate::continue_orbit()).
///
/// # Options
/// * `orbit` — the period `k`, the map (phase, step, escape bound) and the
///   Newton tolerances `residual_tol` (also the corrector's) and `step_tol`;
///   `orbit.max_iter` bounds the Newton iterations at the start and at the
///   range end. The corrector accepts a point when `|G| ≤ residual_tol`,
///   or when its last step was at most `step_tol · (1 + |z|)` and
///   `|G| ≤ 10³ residual_tol` (a converged iterate whose residual is
///   rounding of a long map). Default [`PeriodicOrbitOptions::default`].
/// * `p_min`, `p_max` — the parameter range. Default `(−∞, ∞)`.
/// * `direction` — [`Direction::Forward`] starts towards increasing `p`.
///   Default `Forward`.
/// * `ds` — the initial arclength step. Default `0.01`.
/// * `ds_min`, `ds_max` — the bounds of the step. Default `1e-6`, `0.1`.
/// * `max_steps` — the most continuation steps. Default `2000`.
/// * `corrector_max_iter` — corrector iterations per step. Default `8`.
/// * `fd_step` — relative step `δ_0 = fd_step · max(1, |p|)` of the first
///   central difference in `p`. Default `1e-6`.
/// * `fd_rtol` — the relative agreement required of two central
///   differences in `p` (steps `δ` and `δ / 4`; relative to the larger of
///   `|D(δ / 4)|` and `1 + ‖M‖_F`) before the one of step `δ` is used; otherwise `δ` is quartered (see the module docs). Default
///   `1e-3`.
/// * `locate_tol` — relative parameter error of a located bifurcation.
///   Default `1e-8`.
/// * `detect` — locate folds, period doublings and Neimark–Sacker points.
///   Default `true`.
/// * `stop_at` — stop at the first located bifurcation of this kind.
///   Default `None`.
/// * `refine_branch_points` — locate each branch point and pitchfork a
///   second time by a local continuation with short steps from a branch
///   point before it ([`relocate_bifurcation`](crate::relocate_bifurcation)),
///   and keep that value where its critical multiplier is nearer +1: at a branch point the corrector fixes the orbit
///   only to about `residual_tol^(1/3)` along the critical direction, so
///   the locator's trial points on a long step stray and its value can be
///   off by far more than `locate_tol` (the double-well pitchfork at
///   Kc ≈ 1.4619 by 6·10⁻⁶). Default `true`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationOptions {
    /// Period, map and Newton tolerances.
    pub orbit: PeriodicOrbitOptions,
    /// Lower end of the range.
    pub p_min: f64,
    /// Upper end of the range.
    pub p_max: f64,
    /// Initial direction in `p`.
    pub direction: Direction,
    /// Initial arclength step.
    pub ds: f64,
    /// Smallest step.
    pub ds_min: f64,
    /// Largest step.
    pub ds_max: f64,
    /// Step limit.
    pub max_steps: usize,
    /// Corrector iterations.
    pub corrector_max_iter: usize,
    /// Relative finite-difference step in `p`.
    pub fd_step: f64,
    /// Agreement of two finite differences in `p`.
    pub fd_rtol: f64,
    /// Relative parameter error of located bifurcations.
    pub locate_tol: f64,
    /// Whether to detect and locate bifurcations.
    pub detect: bool,
    /// Stop at the first bifurcation of this kind.
    pub stop_at: Option<BifurcationKind>,
    /// Locate branch points and pitchforks again with short steps.
    pub refine_branch_points: bool,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            orbit: PeriodicOrbitOptions::default(),
            p_min: f64::NEG_INFINITY,
            p_max: f64::INFINITY,
            direction: Direction::Forward,
            ds: 0.01,
            ds_min: 1e-6,
            ds_max: 0.1,
            max_steps: 2000,
            corrector_max_iter: 8,
            fd_step: 1e-6,
            fd_rtol: 1e-3,
            locate_tol: 1e-8,
            detect: true,
            stop_at: None,
            refine_branch_points: true,
        }
    }
}

impl ContinuationOptions {
    /// The defaults on the range `[p_min, p_max]`.
    pub fn in_range(p_min: f64, p_max: f64) -> Self {
        Self {
            p_min,
            p_max,
            ..Self::default()
        }
    }

    /// The step after a corrector that took `iterations` on a step of
    /// `ds` (module docs of
    /// [`continuation`](mod@crate::periodic::continuation)): ×1.5 after at
    /// most 3 iterations, ½ after 6 or more, within `[ds_min, ds_max]`.
    pub fn next_step(&self, ds: f64, iterations: usize) -> f64 {
        if iterations <= 3 {
            (1.5 * ds).min(self.ds_max)
        } else if iterations >= 6 {
            (0.5 * ds).max(self.ds_min)
        } else {
            ds
        }
    }

    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.orbit.validate()?;
        if self.p_min.is_nan() || self.p_min == f64::INFINITY {
            return Err(AnalysisError::invalid("p_min", self.p_min, "a number < +∞"));
        }
        if self.p_max.is_nan() || self.p_max <= self.p_min {
            return Err(AnalysisError::invalid("p_max", self.p_max, "> p_min"));
        }
        require_positive("ds_min", self.ds_min)?;
        require_positive("ds_max", self.ds_max)?;
        if self.ds_max < self.ds_min {
            return Err(AnalysisError::invalid("ds_max", self.ds_max, ">= ds_min"));
        }
        if !(self.ds >= self.ds_min && self.ds <= self.ds_max) {
            return Err(AnalysisError::invalid("ds", self.ds, "in [ds_min, ds_max]"));
        }
        if self.max_steps == 0 {
            return Err(AnalysisError::invalid("max_steps", 0, ">= 1"));
        }
        if self.corrector_max_iter == 0 {
            return Err(AnalysisError::invalid("corrector_max_iter", 0, ">= 1"));
        }
        require_positive("fd_step", self.fd_step)?;
        require_positive("fd_rtol", self.fd_rtol)?;
        require_positive("locate_tol", self.locate_tol)
    }
}
