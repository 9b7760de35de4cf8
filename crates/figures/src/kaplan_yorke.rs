//! The Kaplan–Yorke dimension of a Lyapunov spectrum with its batch-means
//! uncertainty. Generic (no model types), so it can move to `analysis`.

use analysis::{kaplan_yorke_dimension, LyapunovSpectrum};

/// Kaplan–Yorke dimension of the mean spectrum, and the standard error of
/// the dimensions of the batch spectra.
pub fn kaplan_yorke_with_uncertainty<const N: usize>(s: &LyapunovSpectrum<N>) -> (f64, f64) {
    let d = kaplan_yorke_dimension(&s.exponents).unwrap_or(0.0);
    let per: Vec<f64> = s
        .batch_means
        .iter()
        .map(|b| kaplan_yorke_dimension(b).unwrap_or(0.0))
        .collect();
    let n = per.len() as f64;
    let mean = per.iter().sum::<f64>() / n;
    let var = per.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (d, (var / n).sqrt())
}
