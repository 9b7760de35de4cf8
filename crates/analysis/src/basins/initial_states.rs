//! The initial states a basin computation follows: a grid on a slice
//! ([`Slice`]) or a random sample of a box ([`StateBox`](crate::StateBox)),
//! behind one small trait, so discovery, capture and the late merge are
//! written once.

use crate::base::error::AnalysisError;
use crate::basins::slice::{Slice, SliceAxis};

/// A numbered set of initial states, all started at [`t0`](Self::t0):
/// what the passes of a basin computation (discovery, capture, the late
/// merge) follow. Every state is a pure function of its index, so any
/// range of indices (a shard) can be computed alone.
pub trait InitialStates<const N: usize>: Sync {
    /// Number of states.
    fn len(&self) -> usize;

    /// Whether there are none.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Initial state `index` (`index < len()`).
    fn state(&self, index: usize) -> [f64; N];

    /// The start time of every state (a forcing phase).
    fn t0(&self) -> f64;

    /// Check the set before any work.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the field.
    fn validate(&self) -> Result<(), AnalysisError>;

    /// The discovery seeds of refinement round `round` (indices, in
    /// order; round 0 has about `per_axis²`), and whether the round holds
    /// every state (no finer round exists).
    fn seeds(&self, per_axis: usize, round: u32) -> (Vec<usize>, bool);
}

/// `s` values of the axis spread evenly, both ends included.
fn pick(a: &SliceAxis, s: usize) -> Vec<usize> {
    let s = s.min(a.n);
    let mut v: Vec<usize> = (0..s)
        .map(|k| {
            if s == 1 {
                0
            } else {
                (k * (a.n - 1) + (s - 1) / 2) / (s - 1)
            }
        })
        .collect();
    v.dedup();
    v
}

/// Round `r` of a count of `per_axis` seeds per axis, refined:
/// `(per_axis − 1)·2^r + 1`.
pub(crate) fn per_axis_of_round(per_axis: usize, round: u32) -> usize {
    match round {
        0 => per_axis,
        r => (per_axis.max(2) - 1)
            .saturating_mul(1usize << r.min(32))
            .saturating_add(1),
    }
}

impl<const N: usize> InitialStates<N> for Slice<N> {
    fn len(&self) -> usize {
        Slice::len(self)
    }

    fn state(&self, index: usize) -> [f64; N] {
        self.point(index)
    }

    fn t0(&self) -> f64 {
        self.t0
    }

    fn validate(&self) -> Result<(), AnalysisError> {
        Slice::validate(self)
    }

    /// A sub-grid of `per_axis_of_round(per_axis, round)` values per axis,
    /// evenly spaced, corners included.
    fn seeds(&self, per_axis: usize, round: u32) -> (Vec<usize>, bool) {
        let k = per_axis_of_round(per_axis, round);
        let (sx, sy) = (pick(&self.x, k), pick(&self.y, k));
        let all = sx.len() == self.x.n && sy.len() == self.y.n;
        let nx = self.x.n;
        (
            sy.iter()
                .flat_map(|&j| sx.iter().map(move |&i| j * nx + i))
                .collect(),
            all,
        )
    }
}
