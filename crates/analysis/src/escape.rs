//! Escape detection: every integration in this crate ends early, with a typed
//! outcome, when the state stops being finite or leaves a ball.

use crate::stepper::Stepper;
use crate::vector::{all_finite, norm_sq};

/// When a trajectory counts as escaped: a non-finite component, or a
/// Euclidean norm `|x|` above `max_norm`.
///
/// # Options
/// * `max_norm` — radius of the ball the state must stay in. Default `1e6`,
///   far beyond any attractor a well-scaled system has, yet small enough
///   that a finite-time blow-up is caught before the arithmetic overflows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EscapeBound {
    /// Radius of the ball, in the units of the state.
    pub max_norm: f64,
}

impl Default for EscapeBound {
    fn default() -> Self {
        Self { max_norm: 1e6 }
    }
}

impl EscapeBound {
    /// A bound with the given radius.
    pub fn new(max_norm: f64) -> Self {
        Self { max_norm }
    }

    /// `None` while `x` is inside the ball and finite, else why not.
    #[inline(always)]
    pub fn check<const N: usize>(&self, x: &[f64; N]) -> Option<EscapeReason> {
        let n2 = norm_sq(x);
        // `!(a <= b)` is true for NaN as well as for large values.
        if n2 <= self.max_norm * self.max_norm {
            None
        } else if all_finite(x) && n2.is_finite() {
            Some(EscapeReason::NormExceeded {
                norm: n2.sqrt(),
                bound: self.max_norm,
            })
        } else {
            Some(EscapeReason::NonFinite)
        }
    }
}

impl EscapeBound {
    /// `Some(escape)` if the initial state is already out of bounds.
    pub fn check_initial<const N: usize>(&self, t0: f64, x0: &[f64; N]) -> Option<Escape<N>> {
        self.check(x0).map(|reason| Escape {
            t: t0,
            last_t: t0,
            last_state: *x0,
            reason,
        })
    }

    /// One step of any [`Stepper`], then the bound checked: the one place
    /// where an escape is detected and described.
    ///
    /// # Errors
    /// The escape, if the new state is out of bounds or not finite, or the
    /// stepper could not step (an adaptive step underflow). For a norm
    /// escape `last_state` is the first state seen beyond the bound (at the
    /// located crossing, for a stepper that can locate it); for a
    /// non-finite state it is the last finite one, before the step.
    #[inline(always)]
    pub fn step<St: Stepper<N> + ?Sized, const N: usize>(
        &self,
        st: &mut St,
    ) -> Result<(), Escape<N>> {
        let x_prev = *st.state();
        if let Err(reason) = st.step() {
            // a failed step leaves the stepper where it was
            return Err(escape_from(reason, st.t(), x_prev));
        }
        match self.check(st.state()) {
            None => Ok(()),
            // everything the description needs is read here, so the cold
            // function gets values, not the stepper (a reference to it kept
            // alive in the loop would keep its fields out of registers)
            Some(reason) => Err(describe(
                reason,
                (st.t(), *st.state()),
                (st.t_prev(), x_prev),
                st.crossing(self.max_norm),
            )),
        }
    }
}

/// The escape after a step from `prev` to `now`, crossing the bound at
/// `crossing` if the stepper located it.
#[cold]
#[inline(never)]
pub(crate) fn describe<const N: usize>(
    reason: EscapeReason,
    now: (f64, [f64; N]),
    prev: (f64, [f64; N]),
    crossing: Option<(f64, [f64; N])>,
) -> Escape<N> {
    let (t_cross, x_cross) = crossing.unwrap_or(now);
    let (last_t, last_state) = match reason {
        EscapeReason::NonFinite => prev,
        _ if all_finite(&x_cross) => (t_cross, x_cross),
        _ => prev,
    };
    Escape {
        t: t_cross,
        last_t,
        last_state,
        reason,
    }
}

#[cold]
fn escape_from<const N: usize>(reason: EscapeReason, t: f64, x: [f64; N]) -> Escape<N> {
    Escape {
        t,
        last_t: t,
        last_state: x,
        reason,
    }
}

/// Why an integration stopped early.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EscapeReason {
    /// `|x|` exceeded the bound; `norm` is the first value seen beyond it.
    NormExceeded {
        /// The first norm beyond the bound.
        norm: f64,
        /// The bound.
        bound: f64,
    },
    /// A component became NaN or infinite.
    NonFinite,
    /// An adaptive integrator needed a step below its minimum: the usual sign
    /// of a finite-time singularity.
    StepUnderflow,
}

impl std::fmt::Display for EscapeReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EscapeReason::NormExceeded { bound, .. } => write!(f, "|x| exceeded {bound}"),
            EscapeReason::NonFinite => write!(f, "state became non-finite"),
            EscapeReason::StepUnderflow => {
                write!(f, "step size underflow (finite-time singularity)")
            }
        }
    }
}

/// A trajectory that left the bounded region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Escape<const N: usize> {
    /// Time at which the escape was detected: the first step (or, for the
    /// adaptive integrator, the located crossing time of the bound) whose
    /// state is out of bounds or non-finite.
    pub t: f64,
    /// Time of `last_state`.
    pub last_t: f64,
    /// The last finite state seen (at `last_t`); for a norm escape this is
    /// the state just beyond the bound.
    pub last_state: [f64; N],
    /// Why.
    pub reason: EscapeReason,
}

/// How an integration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome<const N: usize> {
    /// The requested end time was reached.
    Completed,
    /// The trajectory escaped before the end time.
    Escaped(Escape<N>),
}

impl<const N: usize> Outcome<N> {
    /// True if the end time was reached.
    pub fn is_completed(&self) -> bool {
        matches!(self, Outcome::Completed)
    }

    /// The escape, if any.
    pub fn escape(&self) -> Option<&Escape<N>> {
        match self {
            Outcome::Completed => None,
            Outcome::Escaped(e) => Some(e),
        }
    }
}
