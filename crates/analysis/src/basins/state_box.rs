//! A box of initial states sampled at random: the state space of *basin
//! stability* (Menck, Heitzig, Marwan & Kurths 2013, *How basin stability
//! complements the linear-stability paradigm*, Nature Physics 9, 89).

use crate::base::error::{AnalysisError, require_finite};
use crate::base::random::SplitMix64;
use crate::basins::initial_states::{InitialStates, per_axis_of_round};

/// The largest sample a [`StateBox`] accepts: 2²⁴ ≈ 1.7 · 10⁷ states (a
/// capture pass keeps one outcome per state, up to `record_periods` section
/// points for a state left uncaptured: at 200 points of 4 components,
/// 6.4 kB; the cap keeps the outcomes of a sample of mostly captured
/// states within a few GB).
pub const MAX_SAMPLES: usize = 1 << 24;

/// The 95 % normal quantile of the Wilson intervals.
const Z95: f64 = 1.959_963_984_540_054;

/// `samples` initial states drawn uniformly and independently from the box
/// `[min₀, max₀] × … × [min_{N−1}, max_{N−1}]` (a component with
/// `min = max` is fixed: a box on a slice), all started at `t0`.
///
/// # Method
/// State `i` is draws `i·N … i·N + N − 1` of the [`SplitMix64`] stream
/// seeded with `seed`, one per component (`min + (max − min)·u`,
/// `u ∈ [0, 1)` with 53 random bits). SplitMix64's state after `k` draws is
/// `seed + k·γ`, so state `i` is computed alone, from its index: a shard of
/// indices needs no other shard, and the sample is the same on every
/// platform and for every thread count.
///
/// Each state is an independent uniform draw, so the share `k/n` of the
/// states that reach an attractor estimates the share of the box's volume
/// in its basin, a binomial proportion with a Wilson interval
/// ([`fraction`](crate::fraction)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateBox<const N: usize> {
    /// Lower bounds.
    pub min: [f64; N],
    /// Upper bounds (`>= min`).
    pub max: [f64; N],
    /// Number of states (1 to [`MAX_SAMPLES`]).
    pub samples: usize,
    /// The random seed.
    pub seed: u64,
    /// The start time of every state (a forcing phase).
    pub t0: f64,
}

impl<const N: usize> StateBox<N> {
    /// The number of samples whose 95 % Wilson interval is at most `h` wide
    /// on either side for any proportion: the half-width is largest at
    /// `p = ½`, where it is `z / (2√(n + z²))`, so `n = ⌈z²/(4h²) − z²⌉`
    /// (at least 1). `h = 0.01` gives 9 600.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming `half_width` when it is not
    /// in `(0, ½)` or needs more than [`MAX_SAMPLES`].
    pub fn samples_for_half_width(h: f64) -> Result<usize, AnalysisError> {
        if !(h > 0.0 && h < 0.5) {
            return Err(AnalysisError::invalid("half_width", h, "in (0, 0.5)"));
        }
        let n = (Z95 * Z95 / (4.0 * h * h) - Z95 * Z95).ceil().max(1.0);
        if n > MAX_SAMPLES as f64 {
            return Err(AnalysisError::invalid(
                "half_width",
                h,
                "at most 2^24 samples (a wider half-width)",
            ));
        }
        Ok(n as usize)
    }
}

/// The SplitMix64 step.
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

impl<const N: usize> InitialStates<N> for StateBox<N> {
    fn len(&self) -> usize {
        self.samples
    }

    fn state(&self, index: usize) -> [f64; N] {
        let mut rng = SplitMix64::new(
            self.seed
                .wrapping_add(GAMMA.wrapping_mul((index as u64).wrapping_mul(N as u64))),
        );
        std::array::from_fn(|c| rng.uniform(self.min[c], self.max[c]))
    }

    fn t0(&self) -> f64 {
        self.t0
    }

    fn validate(&self) -> Result<(), AnalysisError> {
        if self.samples == 0 || self.samples > MAX_SAMPLES {
            return Err(AnalysisError::invalid(
                "samples",
                self.samples,
                "between 1 and 2^24",
            ));
        }
        for c in 0..N {
            for (name, v) in [("min", self.min[c]), ("max", self.max[c])] {
                if !v.is_finite() {
                    return Err(AnalysisError::invalid(
                        name,
                        format!("{v} (component {c})"),
                        "finite",
                    ));
                }
            }
            if self.min[c] > self.max[c] {
                return Err(AnalysisError::invalid(
                    "max",
                    format!("{} < min {} (component {c})", self.max[c], self.min[c]),
                    "max >= min in every component (an empty box)",
                ));
            }
        }
        require_finite("t0", self.t0)
    }

    /// The first `per_axis_of_round(per_axis, round)²` states (a uniform
    /// sample themselves), at most all of them.
    fn seeds(&self, per_axis: usize, round: u32) -> (Vec<usize>, bool) {
        let k = per_axis_of_round(per_axis, round);
        let count = k.saturating_mul(k).min(self.samples);
        ((0..count).collect(), count == self.samples)
    }
}
