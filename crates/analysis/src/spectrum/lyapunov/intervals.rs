//! One Benettin interval of a state-and-tangent stepper (RK4 or DOPRI5):
//! integrate, re-orthonormalise, return the diagonal of `R`.

use crate::integrate::escape::EscapeBound;
use crate::integrate::outcome::Escape;
use crate::integrate::stepper::Stepper;
use crate::integrate::tangent::{TangentSpace, TangentStepper};
use crate::integrate::tangent_dopri5::Dopri5TangentStepper;

/// Sum of `ln` of the accumulated products into `logs`, resetting them;
/// `false` if a product is zero or not finite (tangent breakdown).
#[inline]
pub(crate) fn fold<const M: usize>(prod: &mut [f64; M], logs: &mut [f64; M], k: usize) -> bool {
    for j in 0..k {
        let p = prod[j];
        if !(p > 0.0 && p.is_finite()) {
            return false;
        }
        logs[j] += p.ln();
        prod[j] = 1.0;
    }
    true
}

/// RK4 intervals between two looks at the cancel flag (cheap, but not
/// free): 1024 intervals of 10 steps are about 0.4 ms of work.
pub(crate) const CANCEL_POLL: u64 = 1024;

/// DOPRI5 intervals between two looks at the cancel flag: an interval may
/// take many adaptive steps, so the flag is read every 16 (at 100 attempts
/// per interval, well under a millisecond).
pub(crate) const CANCEL_POLL_ADAPTIVE: u64 = 16;

/// Why an interval did not complete.
pub(crate) enum Stop<const N: usize> {
    /// The trajectory escaped.
    Escape(Escape<N>),
    /// The adaptive integrator used up
    /// [`Dopri5Tolerances::max_attempts`](crate::Dopri5Tolerances).
    Budget { max_steps: u64, t: f64 },
}

impl<const N: usize> From<Escape<N>> for Stop<N> {
    fn from(e: Escape<N>) -> Self {
        Stop::Escape(e)
    }
}

/// One Benettin interval of a state-and-tangent stepper: integrate one
/// interval, re-orthonormalise, return the diagonal of `R`.
pub(crate) trait Intervals<const N: usize, const M: usize> {
    fn interval(&mut self, escape: &EscapeBound) -> Result<[f64; M], Stop<N>>;
    fn time(&self) -> f64;
    fn current(&self) -> &[f64; N];
    /// Intervals between two looks at the cancel flag.
    fn cancel_poll(&self) -> u64;
}

/// RK4: a whole number of fixed steps per interval.
pub(crate) struct Rk4Intervals<T, const N: usize, const M: usize> {
    pub(crate) st: TangentStepper<T, N, M>,
    pub(crate) steps: u64,
}

impl<T: TangentSpace<N, M>, const N: usize, const M: usize> Intervals<N, M>
    for Rk4Intervals<T, N, M>
{
    #[inline(always)]
    fn interval(&mut self, escape: &EscapeBound) -> Result<[f64; M], Stop<N>> {
        Ok(self.st.run_interval(self.steps, escape)?)
    }
    fn cancel_poll(&self) -> u64 {
        CANCEL_POLL
    }
    #[inline(always)]
    fn time(&self) -> f64 {
        self.st.t()
    }
    #[inline(always)]
    fn current(&self) -> &[f64; N] {
        self.st.state()
    }
}

/// DOPRI5: adaptive steps ending exactly at `t0 + m τ`.
pub(crate) struct Dopri5Intervals<T, const N: usize, const M: usize> {
    pub(crate) st: Dopri5TangentStepper<T, N, M>,
    pub(crate) t0: f64,
    pub(crate) tau: f64,
    pub(crate) done: u64,
    pub(crate) max_attempts: u64,
}

impl<T: TangentSpace<N, M>, const N: usize, const M: usize> Intervals<N, M>
    for Dopri5Intervals<T, N, M>
{
    fn interval(&mut self, escape: &EscapeBound) -> Result<[f64; M], Stop<N>> {
        self.done += 1;
        let t_end = self.t0 + self.done as f64 * self.tau;
        // `run_until` step by step, with the attempt budget
        self.st.stop_at(t_end);
        while self.st.t() < t_end {
            if self.st.attempts() >= self.max_attempts {
                return Err(Stop::Budget {
                    max_steps: self.max_attempts,
                    t: self.st.t(),
                });
            }
            escape.step(&mut self.st)?;
        }
        Ok(self.st.reorthonormalise())
    }
    fn cancel_poll(&self) -> u64 {
        CANCEL_POLL_ADAPTIVE
    }
    fn time(&self) -> f64 {
        self.st.t()
    }
    fn current(&self) -> &[f64; N] {
        self.st.state()
    }
}
