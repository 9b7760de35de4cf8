//! Escape detection: every integration in this crate ends early, with a typed
//! outcome, when the state stops being finite or leaves a ball.

use crate::base::control::interrupted;
use crate::base::vector::{all_finite, norm_sq};
use crate::integrate::outcome::{Escape, EscapeReason};
use crate::integrate::stepper::Stepper;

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

    /// `None` while `x` is inside the ball and finite and the process-wide
    /// [`interrupt_flag`](crate::interrupt_flag) is clear, else why not
    /// ([`EscapeReason::Interrupted`] once the flag is set, whatever `x`).
    #[inline(always)]
    pub fn check<const N: usize>(&self, x: &[f64; N]) -> Option<EscapeReason> {
        let n2 = norm_sq(x);
        // `!(a <= b)` is true for NaN as well as for large values.
        if interrupted() {
            Some(EscapeReason::Interrupted)
        } else if n2 <= self.max_norm * self.max_norm {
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

/// The first `s ∈ (lo, hi]` where `outside(s)`, given `outside(hi)`: 200
/// bisections or until the interval stops shrinking.
pub(crate) fn bisect(mut lo: f64, mut hi: f64, outside: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if outside(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}
