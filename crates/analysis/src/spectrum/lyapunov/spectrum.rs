//! What a spectrum computation returns: the exponents with their
//! uncertainties, history and checks ([`LyapunovSpectrum`]), or a typed
//! escape ([`LyapunovOutcome`]).

use crate::integrate::outcome::{Escape, Outcome};
use crate::spectrum::lyapunov::options::WindowStop;
use crate::spectrum::statistics::mean_and_error;

/// One running estimate: the exponents averaged from the start of the
/// averaging window to time `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryPoint {
    /// Absolute time (the averaging window starts at
    /// `t0 + transient_time`).
    pub t: f64,
    /// Running estimates, in the order of [`LyapunovSpectrum::exponents`].
    pub exponents: Vec<f64>,
}

/// A converged Lyapunov spectrum and what is needed to judge it.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovSpectrum<const N: usize> {
    /// The exponents, in Gram–Schmidt order (decreasing once converged).
    pub exponents: Vec<f64>,
    /// Standard error of each exponent from batch means.
    pub uncertainty: Vec<f64>,
    /// The estimate of each batch: `batch_means[b][j]`.
    pub batch_means: Vec<Vec<f64>>,
    /// Time average of `∇·f = tr J` over the averaging window (sampled at
    /// the start of every re-orthonormalisation interval).
    pub divergence: f64,
    /// `Σ λ − ⟨∇·f⟩`: should be near zero; `None` unless all exponents were
    /// computed.
    pub sum_minus_divergence: Option<f64>,
    /// Running estimates over the averaging window.
    pub history: Vec<HistoryPoint>,
    /// Length of the transient actually integrated.
    pub transient_time: f64,
    /// Length of the averaging window actually integrated.
    pub averaging_time: f64,
    /// The re-orthonormalisation interval actually used (whole steps).
    pub interval: f64,
    /// Time at the end of the run.
    pub end_time: f64,
    /// State at the end of the run (useful to continue along a branch).
    pub end_state: [f64; N],
    /// Whether the window was fixed or grown to a target precision.
    pub stop: WindowStop,
}

impl<const N: usize> LyapunovSpectrum<N> {
    /// Exponent `j` estimated from the first half of the batches (the
    /// averaging window halved): `(mean, standard error, window)`. The
    /// check that a statement about an exponent does not hang on the length
    /// of its window.
    pub fn first_half(&self, j: usize) -> (f64, f64, f64) {
        let b: Vec<f64> = self.batch_means[..(self.batch_means.len() / 2).max(1)]
            .iter()
            .map(|b| b[j])
            .collect();
        let (mean, sigma) = mean_and_error(&b);
        let window = self.averaging_time * b.len() as f64 / self.batch_means.len() as f64;
        (mean, sigma, window)
    }
}

/// How a spectrum computation ended.
#[derive(Debug, Clone, PartialEq)]
pub enum LyapunovOutcome<const N: usize> {
    /// The run finished: the spectrum.
    Completed(LyapunovSpectrum<N>),
    /// The trajectory left the escape bound (or became non-finite) at
    /// `escape.t`; no exponents exist for it.
    Escaped(Escape<N>),
    /// The state stayed bounded but the tangent vectors overflowed,
    /// underflowed or became linearly dependent between two
    /// re-orthonormalisations (first seen at `t`): shorten
    /// `reorth_interval`.
    TangentBreakdown {
        /// When it was detected.
        t: f64,
    },
}

impl<const N: usize> LyapunovOutcome<N> {
    /// The spectrum, if the run completed.
    pub fn spectrum(&self) -> Option<&LyapunovSpectrum<N>> {
        match self {
            LyapunovOutcome::Completed(s) => Some(s),
            _ => None,
        }
    }

    /// The escape, if the trajectory escaped.
    pub fn escape(&self) -> Option<&Escape<N>> {
        match self {
            LyapunovOutcome::Escaped(e) => Some(e),
            _ => None,
        }
    }

    /// As an integration [`Outcome`] (a tangent breakdown counts as
    /// completed: the trajectory itself did not escape).
    pub fn trajectory_outcome(&self) -> Outcome<N> {
        match self {
            LyapunovOutcome::Escaped(e) => Outcome::Escaped(*e),
            _ => Outcome::Completed,
        }
    }
}
