//! The options of [`Ensemble`](crate::Ensemble) and
//! [`EnsembleTangent`](crate::EnsembleTangent).

use crate::base::error::{AnalysisError, require_positive};
use crate::integrate::escape::EscapeBound;

/// Options of [`Ensemble`](crate::Ensemble) and [`EnsembleTangent`](crate::EnsembleTangent).
///
/// # Options
/// * `dt` — step size, the same for every lane. Default `0.01`.
/// * `escape` — the escape bound, checked on every lane after every step.
///   Default [`EscapeBound::default`].
/// * `renorm_interval` — time between renormalisations of the tangent
///   vector ([`EnsembleTangent`](crate::EnsembleTangent) only), rounded to a whole number (≥ 1) of
///   steps as [`classified_orbit`](crate::classified_orbit) rounds its
///   `reorth_interval`. Default `0.1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnsembleOptions {
    /// Step size.
    pub dt: f64,
    /// When a lane counts as escaped.
    pub escape: EscapeBound,
    /// Time between renormalisations of the tangent vector.
    pub renorm_interval: f64,
}

impl Default for EnsembleOptions {
    fn default() -> Self {
        Self {
            dt: 0.01,
            escape: EscapeBound::default(),
            renorm_interval: 0.1,
        }
    }
}

impl EnsembleOptions {
    /// Check the options.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first option that is not
    /// finite and positive (`dt`, `escape.max_norm`, `renorm_interval`).
    pub fn validate(&self) -> Result<(), AnalysisError> {
        require_positive("dt", self.dt)?;
        require_positive("escape.max_norm", self.escape.max_norm)?;
        require_positive("renorm_interval", self.renorm_interval)
    }

    /// Steps between renormalisations: `round(renorm_interval / dt)`, at
    /// least 1.
    pub fn renorm_steps(&self) -> u64 {
        ((self.renorm_interval / self.dt).round() as u64).max(1)
    }
}
