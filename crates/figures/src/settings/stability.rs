//! Global stability (id `stability`): the attractors of the printed and the
//! two-well readings continued in F with their basin shares, by Monte Carlo
//! in a 4-D box of initial states and on the basin maps' (θ0, q0) slice.

use super::Quality;

/// Resolution of the global continuation of one variant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The first F.
    pub f_min: f64,
    /// The last F.
    pub f_max: f64,
    /// Values of F, evenly from `f_min` to `f_max`.
    pub f_count: usize,
    /// Random initial states per value (the same draws at every value).
    pub samples: usize,
    /// The seed of the draws.
    pub seed: u64,
    /// The box: component `c` in `[−half_width[c], half_width[c]]` (θ, q,
    /// φ, ψ in rad and rad/s), around the origin, the printed model's
    /// stable equilibrium; θ and q as the basin maps' slice.
    pub half_width: [f64; 4],
}

/// The default box: ±1.5 in every component. θ and q span the basin
/// maps' slice, so the slice is a section of the box; φ and ψ the same
/// span, about the slosh mode's amplitude on the two-well attractor at
/// Table 1 (|φ| up to ≈ 1.7).
pub const HALF_WIDTH: [f64; 4] = [1.5; 4];

/// The settings of `variant` at a quality: F from 0 to 1. Quick: 6 values,
/// 200 draws. Publication: the printed equations on 41 values (ΔF = 0.025,
/// twice the erosion curve's density) with 1500 draws (a share's 95 %
/// half-width at most 0.025); the two-well reading on 21 values (the
/// erosion curve's ΔF = 0.05) with 300 draws (at most 0.056): its chaotic
/// states are never captured by cells and each runs its full 300 periods
/// (0.55 ms a state on 2 cores, against 0.05 ms for the printed
/// equations' captured ones), so its run is rationed to keep the
/// publication run within CI's budget (`cargo xtask figures --check`).
pub fn settings(quality: Quality, variant: model::Variant) -> Settings {
    let two_well = matches!(
        variant,
        model::Variant::DoubleWell | model::Variant::DoubleWellEq2
    );
    let (f_count, samples) = match (quality, two_well) {
        (Quality::Quick, _) => (6, 200),
        (Quality::Publication, false) => (41, 1500),
        (Quality::Publication, true) => (21, 300),
    };
    Settings {
        f_min: 0.0,
        f_max: 1.0,
        f_count,
        samples,
        seed: 2013,
        half_width: HALF_WIDTH,
    }
}
