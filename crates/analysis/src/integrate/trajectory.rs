//! A sampled trajectory and how it ended.

use crate::integrate::outcome::Outcome;

/// Samples `(t[i], x[i])` of one integration, and its [`Outcome`].
///
/// On escape the samples run up to the last finite state (which is also in
/// [`Escape::last_state`](crate::Escape::last_state)), so a plot of them
/// ends where the trajectory left, never with NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory<const N: usize> {
    /// Sample times, increasing.
    pub t: Vec<f64>,
    /// States at the sample times.
    pub x: Vec<[f64; N]>,
    /// Completed, or escaped (when, why, last finite state).
    pub outcome: Outcome<N>,
}

impl<const N: usize> Trajectory<N> {
    pub(crate) fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            x: Vec::with_capacity(n),
            outcome: Outcome::Completed,
        }
    }

    pub(crate) fn push(&mut self, t: f64, x: [f64; N]) {
        self.t.push(t);
        self.x.push(x);
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True if there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The last sample, if any.
    pub fn last(&self) -> Option<(f64, [f64; N])> {
        Some((*self.t.last()?, *self.x.last()?))
    }
}
