//! One stepping core: the [`Stepper`] abstraction that every integration of
//! this crate runs on, whatever the method.
//!
//! A stepper stands at `(t, x)` and advances by one step: a fixed step for
//! [`Rk4Stepper`](crate::Rk4Stepper) and
//! [`TangentStepper`](crate::TangentStepper), one accepted adaptive step for
//! [`Dopri5Stepper`](crate::Dopri5Stepper). Steppers know nothing of escape
//! bounds: the check is written once, in
//! [`EscapeBound::step`](crate::EscapeBound::step), which takes a step of any
//! stepper and turns a state out of bounds into a typed
//! [`Escape`](crate::Escape). An adaptive stepper also offers
//! [`DenseOutput`], so that maxima, sections and escape times can be read
//! between its steps.

use crate::base::error::AnalysisError;
use crate::integrate::outcome::EscapeReason;

/// An integrator positioned at `(t, x)`.
pub trait Stepper<const N: usize> {
    /// Current time.
    fn t(&self) -> f64;

    /// Current state.
    fn state(&self) -> &[f64; N];

    /// Steps taken since the start (or the last [`reset`](Stepper::reset)).
    fn steps(&self) -> u64;

    /// Time before the last step (equal to [`t`](Stepper::t) before the
    /// first). Read only when a step went wrong, so a fixed-step method
    /// computes it instead of storing it.
    fn t_prev(&self) -> f64;

    /// Advance by one step.
    ///
    /// # Errors
    /// Only an adaptive method fails, with
    /// [`EscapeReason::StepUnderflow`] when it needs a step below its
    /// minimum (the usual sign of a finite-time singularity); the stepper
    /// then stays where it was.
    fn step(&mut self) -> Result<(), EscapeReason>;

    /// Stand at `(t0, x0)` again, with the same system and settings.
    fn reset(&mut self, t0: f64, x0: [f64; N]);

    /// Where the last step crossed the sphere `|x| = bound`, if the method
    /// can say better than "at the end of the step": `(time, state)`.
    /// Default `None`. Used by [`EscapeBound::step`](crate::EscapeBound::step)
    /// to time a norm escape.
    fn crossing(&self, bound: f64) -> Option<(f64, [f64; N])> {
        let _ = bound;
        None
    }
}

/// A stepper that can evaluate its solution anywhere in its last step.
pub trait DenseOutput<const N: usize>: Stepper<N> {
    /// The state at `s ∈ [t_prev, t]` from the continuous extension.
    fn interpolate(&self, s: f64) -> [f64; N];

    /// `f(t, x)` at the current point (free for methods with the
    /// first-same-as-last property).
    fn derivative(&self) -> &[f64; N];

    /// `f` at the start of the last step.
    fn derivative_prev(&self) -> &[f64; N];

    /// State at the start of the last step.
    fn state_prev(&self) -> &[f64; N];
}

/// Whole steps of size `h` in a window of length `time`, rounded to the
/// nearest: the window option (named `option`) must be finite, `>= 0` and
/// hold fewer than 2^53 steps.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] naming `option`.
pub fn steps_for(option: &'static str, time: f64, h: f64) -> Result<u64, AnalysisError> {
    crate::base::error::require_non_negative(option, time)?;
    let n = (time / h).round();
    if n < 9_007_199_254_740_992.0 {
        Ok(n as u64)
    } else {
        Err(AnalysisError::invalid(option, time, "at most 2^53 steps"))
    }
}
