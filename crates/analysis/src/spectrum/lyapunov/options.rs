//! The options of a spectrum: the tangent basis it starts from, the
//! integrator, the window or a target precision ([`LyapunovOptions`]).

use crate::integrate::dopri5::Dopri5Tolerances;
use crate::integrate::escape::EscapeBound;
/// The tangent basis the computation starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InitialBasis {
    /// The first `k` unit vectors `e_1 … e_k`.
    Identity,
    /// The first `k` columns of a random orthonormal matrix: Gaussian
    /// entries from a SplitMix64 generator seeded with `seed`, then QR.
    /// Deterministic for a given seed on every platform.
    Random {
        /// Generator seed.
        seed: u64,
    },
}

impl Default for InitialBasis {
    fn default() -> Self {
        InitialBasis::Random { seed: 1 }
    }
}

/// Options of [`lyapunov_spectrum`](crate::lyapunov_spectrum) and [`lyapunov_spectrum_extended`](crate::lyapunov_spectrum_extended).
///
/// # Options
/// * `dt` — RK4 step. Default `0.01`.
/// * `reorth_interval` — `Δt`, time between re-orthonormalisations, rounded
///   to a whole number (≥ 1) of steps. Default `0.1` (10 steps). It must be
///   short enough that `exp((λ1 − λk) Δt)` stays moderate (the vectors'
///   condition number), and `exp(|λ| Δt)` far from overflow.
/// * `transient` — time integrated (and re-orthonormalised) before
///   averaging starts; rounded to whole intervals. Default `100`.
/// * `averaging` — length of the averaging window, rounded up so that each
///   batch holds the same whole number of intervals. Default `1000`.
/// * `k` — number of exponents (the `k` largest), `None` for all. Default
///   `None`.
/// * `basis` — initial tangent basis. Default
///   `InitialBasis::Random { seed: 1 }`.
/// * `batches` — number of batches for the batch-means uncertainty (≥ 2).
///   Default `10`.
/// * `history_points` — how many running estimates to keep, evenly spaced
///   over the averaging window (0 for none). Default `100`.
/// * `escape` — when the trajectory counts as escaped. Default
///   [`EscapeBound::default`].
/// * `integrator` — [`TangentIntegrator::Rk4`] (step `dt`, the default) or
///   [`TangentIntegrator::Dopri5`] (adaptive, `dt` unused; the interval is
///   then `reorth_interval` exactly).
/// * `target` — `None` (default) averages over `averaging`; a
///   [`PrecisionTarget`] goes on in batches until the exponents' half-width
///   reaches the target or the window its limit (see
///   [`LyapunovSpectrum::stop`](crate::LyapunovSpectrum::stop)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovOptions {
    /// RK4 step.
    pub dt: f64,
    /// Time between re-orthonormalisations (`Δt`).
    pub reorth_interval: f64,
    /// Transient before averaging.
    pub transient: f64,
    /// Averaging window.
    pub averaging: f64,
    /// Number of exponents, `None` for all.
    pub k: Option<usize>,
    /// Initial tangent basis.
    pub basis: InitialBasis,
    /// Batches for the uncertainty.
    pub batches: usize,
    /// Running estimates kept.
    pub history_points: usize,
    /// Escape bound.
    pub escape: EscapeBound,
    /// The integrator of the state and tangent vectors.
    pub integrator: TangentIntegrator,
    /// Average to a target precision instead of over a fixed window.
    pub target: Option<PrecisionTarget>,
}

/// The integrator of the state and tangent vectors of a spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum TangentIntegrator {
    /// Classical RK4 with step [`LyapunovOptions::dt`] ([`TangentStepper`](crate::TangentStepper)):
    /// the exponents of the discrete RK4 map.
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4) on state and tangent vectors
    /// ([`Dopri5TangentStepper`](crate::Dopri5TangentStepper)): the exponents of the flow to within the
    /// tolerances.
    Dopri5(Dopri5Tolerances),
}

impl TangentIntegrator {
    /// A short description: `rk4 h=0.01`, `dopri5 rtol=1e-10`.
    pub fn describe(&self, dt: f64) -> String {
        match self {
            TangentIntegrator::Rk4 => format!("rk4 h={dt}"),
            TangentIntegrator::Dopri5(t) => format!("dopri5 rtol={:e} atol={:e}", t.rtol, t.atol),
        }
    }
}

/// Averaging to a target precision: the window grows batch by batch (each
/// of the length a batch of the fixed window would have, `averaging /
/// batches`) until `z σ_j ≤ half_width` for every computed exponent `j`
/// (`σ_j` the batch-means standard error), or until the window would
/// exceed `max_averaging`.
///
/// # Options
/// * `half_width` — the target half-width of the interval `λ ± z σ`.
/// * `z` — the normal quantile of the confidence level. Default `1.96`
///   (95 %); the batch-means σ from ≥ 10 batches is close enough to normal
///   that a Student-t quantile would widen it by at most 15 %.
/// * `max_averaging` — the longest window allowed. Default `1e6`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrecisionTarget {
    /// Target half-width of `λ ± z σ`.
    pub half_width: f64,
    /// Quantile of the confidence level.
    pub z: f64,
    /// Longest window allowed.
    pub max_averaging: f64,
}

impl PrecisionTarget {
    /// A 95 % target of `half_width`, window up to `1e6`.
    pub fn new(half_width: f64) -> Self {
        Self {
            half_width,
            z: 1.96,
            max_averaging: 1e6,
        }
    }
}

/// How the averaging window of a spectrum was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WindowStop {
    /// The fixed window [`LyapunovOptions::averaging`].
    Fixed,
    /// A [`PrecisionTarget`] was reached: the largest `z σ_j` at the end.
    TargetReached {
        /// Largest half-width `z σ_j` over the exponents.
        half_width: f64,
    },
    /// The window hit [`PrecisionTarget::max_averaging`] first.
    LimitReached {
        /// Largest half-width `z σ_j` over the exponents at the limit.
        half_width: f64,
    },
}

impl Default for LyapunovOptions {
    fn default() -> Self {
        Self {
            dt: 0.01,
            reorth_interval: 0.1,
            transient: 100.0,
            averaging: 1000.0,
            k: None,
            basis: InitialBasis::default(),
            batches: 10,
            history_points: 100,
            escape: EscapeBound::default(),
            integrator: TangentIntegrator::Rk4,
            target: None,
        }
    }
}
