//! The Lyapunov table's data: the spectrum at the parameters of every
//! variant, of the forced system (Eq. 1, four exponents) and of its
//! autonomous extension (the forcing phase as a fifth state).

use analysis::LyapunovOutcome;
use analysis::{lyapunov_spectrum, lyapunov_spectrum_extended, sweep, Control, LyapunovOptions};
use model::{FuelSlosh, Params, Variant};

use crate::error::FigureError;

/// The two spectra of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantSpectra {
    /// The variant.
    pub variant: Variant,
    /// The 4 exponents of the forced system, Eq. (1).
    pub forced: LyapunovOutcome<4>,
    /// The 5 exponents of its autonomous extension.
    pub extended: LyapunovOutcome<4>,
}

/// Compute both spectra of every variant from `params` (its initial
/// condition included), in parallel on the current rayon pool; results in
/// [`Variant::ALL`] order, identical for any thread count.
///
/// # Errors
/// [`FigureError::Cancelled`] if `ctl` was cancelled, analysis errors for
/// invalid options.
pub fn compute(
    params: &Params,
    x0: [f64; 4],
    opts: &LyapunovOptions,
    ctl: &Control<'_>,
) -> Result<Vec<VariantSpectra>, FigureError> {
    compute_for(params, x0, &Variant::ALL, opts, ctl)
}

/// [`compute`] for the given variants only, results in their order.
///
/// # Errors
/// As [`compute`].
pub fn compute_for(
    params: &Params,
    x0: [f64; 4],
    variants: &[Variant],
    opts: &LyapunovOptions,
    ctl: &Control<'_>,
) -> Result<Vec<VariantSpectra>, FigureError> {
    // (variant, extended?): the forced and the extended spectrum of each
    let jobs: Vec<(Variant, bool)> = variants
        .iter()
        .flat_map(|&v| [(v, false), (v, true)])
        .collect();
    let runs = sweep(
        &jobs,
        |_, (variant, extended)| {
            let sys = FuelSlosh::new(params, variant);
            if extended {
                lyapunov_spectrum_extended::<_, 4, 5>(&sys, 0.0, x0, opts)
            } else {
                lyapunov_spectrum(&sys, 0.0, x0, opts)
            }
        },
        ctl,
    )
    .map_err(|_| FigureError::Cancelled)?;
    let mut runs = runs.into_iter();
    variants
        .iter()
        .map(|&variant| {
            let forced = runs.next().expect("two runs per variant")?;
            let extended = runs.next().expect("two runs per variant")?;
            Ok(VariantSpectra {
                variant,
                forced,
                extended,
            })
        })
        .collect()
}

/// A made-up completed spectrum for tests: `exponents` with σ 0.01 from two
/// equal batches, the averaged divergence `divergence` and the sum check
/// `sum_minus_divergence`, averaged over 10 s after a 1 s transient.
#[cfg(test)]
pub(crate) fn made_up(
    exponents: [f64; 4],
    divergence: f64,
    sum_minus_divergence: f64,
) -> analysis::LyapunovSpectrum<4> {
    analysis::LyapunovSpectrum {
        exponents: exponents.to_vec(),
        uncertainty: vec![0.01; 4],
        batch_means: vec![exponents.to_vec(); 2],
        divergence,
        sum_minus_divergence: Some(sum_minus_divergence),
        history: Vec::new(),
        transient_time: 1.0,
        averaging_time: 10.0,
        interval: 0.1,
        end_time: 11.0,
        end_state: [0.0; 4],
        stop: analysis::WindowStop::Fixed,
    }
}
