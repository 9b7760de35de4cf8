//! The options of a two-parameter continuation ([`CurveOptions`]) and
//! their defaults.

use crate::base::error::AnalysisError;
use crate::periodic::continuation::options::ContinuationOptions;

/// Options of [`continue_curve`](crate::continue_curve()).
///
/// # Options
/// * `continuation` — everything a one-parameter continuation takes
///   ([`ContinuationOptions`]): the period and map (`orbit`), the step
///   control (`ds`, `ds_min`, `ds_max`, `max_steps`,
///   `corrector_max_iter`), the checked difference quotients of `G` in
///   either parameter (`fd_step`, `fd_rtol`); its `p_min`, `p_max` are the
///   range of the first parameter `a`, and its `direction` the initial
///   direction in the second parameter `b`. Its `detect` switches the
///   detection of codimension-2 points; `locate_tol` and `stop_at` are not
///   used. Default [`ContinuationOptions::default`] with `ds = 0.005`,
///   `ds_max = 0.01`, `max_steps = 1000`.
/// * `b_min`, `b_max` — the range of `b`. Default `(−∞, ∞)`.
/// * `max_plane_step` — the largest move of a step in the parameter plane,
///   `ds |τ_ab|` (the step is shortened to it): the resolution of the
///   curve as drawn, whatever the state's share of the arclength. Default
///   `∞`.
/// * `hessian_step` — the relative step `h · (1 + |x|)` of the central
///   differences of the segment matrices that give the second derivatives
///   of the map (the test function's gradient). Default `1e-5` (near
///   `ε^{1/3}`, the balance of truncation and rounding for a central
///   difference of a first derivative).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveOptions {
    /// The one-parameter options (range of `a`, direction in `b`).
    pub continuation: ContinuationOptions,
    /// Lower end of the range of `b`.
    pub b_min: f64,
    /// Upper end of the range of `b`.
    pub b_max: f64,
    /// Largest step in the parameter plane.
    pub max_plane_step: f64,
    /// Relative step of the second-derivative differences.
    pub hessian_step: f64,
}

impl Default for CurveOptions {
    fn default() -> Self {
        Self {
            continuation: ContinuationOptions {
                ds: 0.005,
                ds_max: 0.01,
                max_steps: 1000,
                ..ContinuationOptions::default()
            },
            b_min: f64::NEG_INFINITY,
            b_max: f64::INFINITY,
            max_plane_step: f64::INFINITY,
            hessian_step: 1e-5,
        }
    }
}

impl CurveOptions {
    /// The defaults on the box `[a_min, a_max] × [b_min, b_max]`.
    pub fn in_box(a: (f64, f64), b: (f64, f64)) -> Self {
        let d = Self::default();
        Self {
            continuation: ContinuationOptions {
                p_min: a.0,
                p_max: a.1,
                ..d.continuation
            },
            b_min: b.0,
            b_max: b.1,
            ..d
        }
    }

    /// Whether `(a, b)` lies in the box.
    pub fn contains(&self, a: f64, b: f64) -> bool {
        let c = &self.continuation;
        a >= c.p_min && a <= c.p_max && b >= self.b_min && b <= self.b_max
    }

    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.continuation.validate()?;
        if self.b_min.is_nan() || self.b_min == f64::INFINITY {
            return Err(AnalysisError::invalid("b_min", self.b_min, "a number < +∞"));
        }
        if self.b_max.is_nan() || self.b_max <= self.b_min {
            return Err(AnalysisError::invalid("b_max", self.b_max, "> b_min"));
        }
        if self.max_plane_step.is_nan() || self.max_plane_step <= 0.0 {
            return Err(AnalysisError::invalid(
                "max_plane_step",
                self.max_plane_step,
                "> 0",
            ));
        }
        if !(self.hessian_step > 0.0 && self.hessian_step < 0.1) {
            return Err(AnalysisError::invalid(
                "hessian_step",
                self.hessian_step,
                "in (0, 0.1)",
            ));
        }
        Ok(())
    }
}
