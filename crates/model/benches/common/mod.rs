//! What the ensemble benchmarks share: the lanes they step and the
//! options they step them with.

use analysis::{EnsembleOptions, EscapeBound};
use model::{FuelSlosh, Params, Variant, ESCAPE_RADIUS};

/// RK4 at h = 0.01 with the model's escape bound, the tangent vector
/// renormalised every `renorm` time units (0.1 in `classified_orbit`).
pub fn opts(renorm: f64) -> EnsembleOptions {
    EnsembleOptions {
        dt: 0.01,
        escape: EscapeBound::new(ESCAPE_RADIUS),
        renorm_interval: renorm,
    }
}

/// `L` `double-well` models (bounded at Table 1, so no lane escapes), lane
/// `l` with its own forcing amplitude F·(1 + 0.01 l).
pub fn models<const L: usize>() -> [FuelSlosh; L] {
    let p = Params::default();
    std::array::from_fn(|l| {
        let q = Params {
            f: p.f * (1.0 + 0.01 * l as f64),
            ..p
        };
        FuelSlosh::new(&q, Variant::DoubleWell)
    })
}
