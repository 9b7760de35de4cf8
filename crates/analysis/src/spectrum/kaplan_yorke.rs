//! The Kaplan–Yorke (Lyapunov) dimension of an attractor from its Lyapunov
//! spectrum.
//!
//! # Method
//! Kaplan & Yorke (1979), *Chaotic behavior of multidimensional difference
//! equations*, LNM 730; Frederickson, Kaplan, Yorke & Yorke (1983), *J.
//! Differential Equations* 49. With the exponents sorted in decreasing
//! order `λ1 ≥ λ2 ≥ … ≥ λn` and partial sums `S_j = λ1 + … + λj`,
//!
//! ```text
//! D_KY = j + S_j / |λ_{j+1}|,   j = the largest index with S_j ≥ 0
//! ```
//!
//! Edge cases: if `λ1 < 0` no partial sum is non-negative and `D_KY = 0`
//! (a stable fixed point); if every partial sum is non-negative (`S_n ≥ 0`:
//! a volume-preserving or expanding flow) there is no `λ_{j+1}` and
//! `D_KY = n`.
//!
//! The condition is `S_j ≥ 0`, as in Kaplan & Yorke, not `S_j > 0`: a limit
//! cycle, spectrum `(0, −a, …)`, then has dimension 1. (The paper states
//! "remains positive"; the two readings differ only when a partial sum is
//! exactly zero, which a numerically computed spectrum never is.)

use crate::base::error::AnalysisError;

/// The Kaplan–Yorke dimension of a Lyapunov spectrum (in any order; a
/// sorted copy is used).
///
/// ```
/// use analysis::kaplan_yorke_dimension as dky;
/// assert_eq!(dky(&[0.9056, 0.0, -14.5723]).unwrap(), 2.0 + 0.9056 / 14.5723); // Lorenz
/// assert_eq!(dky(&[-0.1, -0.5]).unwrap(), 0.0);     // stable fixed point
/// assert_eq!(dky(&[0.0, -1.0]).unwrap(), 1.0);      // limit cycle
/// assert_eq!(dky(&[0.3, 0.0, -0.1]).unwrap(), 3.0); // all partial sums ≥ 0
/// ```
///
/// # Errors
/// [`AnalysisError::InvalidOption`] (option `exponents`) if an exponent is
/// NaN or infinite. An empty spectrum has dimension 0.
pub fn kaplan_yorke_dimension(exponents: &[f64]) -> Result<f64, AnalysisError> {
    if let Some(&bad) = exponents.iter().find(|v| !v.is_finite()) {
        return Err(AnalysisError::invalid("exponents", bad, "finite"));
    }
    let mut l = exponents.to_vec();
    l.sort_by(|a, b| b.total_cmp(a));
    let mut sum = 0.0;
    for (j, &lam) in l.iter().enumerate() {
        if sum + lam < 0.0 {
            // S_j ≥ 0 but S_{j+1} < 0, so λ_{j+1} < −S_j ≤ 0
            return Ok(j as f64 + sum / lam.abs());
        }
        sum += lam;
    }
    Ok(l.len() as f64)
}

/// The Kaplan–Yorke dimension of a spectrum's mean exponents, and its
/// standard error from the batch spectra: `(D, s_D / √B)` with `s_D` the
/// sample standard deviation of the dimensions of the `B` batch means
/// (each batch's spectrum gives its own dimension, so the error carries the
/// nonlinearity of `D` in the exponents). An exponent list that is not
/// finite counts as dimension 0.
pub fn kaplan_yorke_with_uncertainty<const N: usize>(
    s: &crate::spectrum::lyapunov::spectrum::LyapunovSpectrum<N>,
) -> (f64, f64) {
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

/// The Kaplan–Yorke dimension as the exponents' *signs* fix it, with no
/// statistics: `Some((lo, hi))` when no exponent is positive and the ones
/// that are zero (within resolution) lead, the rest negative. Then D_KY is
/// the number of exactly-zero exponents; `lo` counts the first
/// `exact_zeros` (zero by construction, e.g. the phase exponent of an
/// autonomous extension) and `hi` every zero one, so `lo == hi` means the
/// dimension is exact (0 for a periodic orbit of a forced flow, 1 for a
/// torus or, in the extension, for the orbit) and `lo < hi` that it lies
/// between the two (an exponent not resolved from 0). `None` when an
/// exponent is positive, or a negative one precedes a zero one: D_KY is
/// then not an integer, and [`kaplan_yorke_dimension`] gives it.
///
/// `signs` are in decreasing order of the exponents, e.g. from
/// [`exponent_sign`](crate::exponent_sign).
///
/// ```
/// use std::cmp::Ordering::{Equal, Less, Greater};
/// use analysis::kaplan_yorke_by_signs as by_signs;
/// assert_eq!(by_signs(&[Less, Less], 0), Some((0, 0)));          // periodic, forced
/// assert_eq!(by_signs(&[Equal, Less, Less], 1), Some((1, 1)));   // periodic, extension
/// assert_eq!(by_signs(&[Equal, Less, Less], 0), Some((0, 1)));   // undecided
/// assert_eq!(by_signs(&[Greater, Equal, Less], 1), None);        // chaos
/// ```
pub fn kaplan_yorke_by_signs(
    signs: &[std::cmp::Ordering],
    exact_zeros: usize,
) -> Option<(usize, usize)> {
    use std::cmp::Ordering;
    let zeros = signs.iter().take_while(|&&o| o == Ordering::Equal).count();
    signs[zeros..]
        .iter()
        .all(|&o| o == Ordering::Less)
        .then_some((zeros.min(exact_zeros), zeros))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dky(l: &[f64]) -> f64 {
        kaplan_yorke_dimension(l).unwrap()
    }

    #[test]
    fn no_non_negative_partial_sum_gives_zero() {
        assert_eq!(dky(&[-0.01, -1.0, -2.0]), 0.0);
        assert_eq!(dky(&[]), 0.0);
    }

    #[test]
    fn all_partial_sums_non_negative_gives_n() {
        assert_eq!(dky(&[0.5, 0.2, -0.3, -0.4]), 4.0);
        assert_eq!(dky(&[0.0, 0.0]), 2.0); // a conservative 2-D flow
    }

    #[test]
    fn fractional_part_is_the_partial_sum_over_the_next_exponent() {
        // j = 3: S_3 = 0.073 ≥ 0, S_4 < 0
        let d = dky(&[0.115, 0.0, -0.042, -0.163]);
        assert!((d - (3.0 + 0.073 / 0.163)).abs() < 1e-12, "{d}");
        // j = 1 (Hénon-like): 1 + 0.42 / 1.62
        assert!((dky(&[0.42, -1.62]) - (1.0 + 0.42 / 1.62)).abs() < 1e-15);
        // order of the input does not matter
        assert_eq!(
            dky(&[-0.163, 0.0, 0.115, -0.042]),
            dky(&[0.115, 0.0, -0.042, -0.163])
        );
    }

    #[test]
    fn limit_cycle_has_dimension_one() {
        assert_eq!(dky(&[0.0, -0.3, -2.0]), 1.0);
    }

    #[test]
    fn non_finite_exponents_are_rejected_by_name() {
        let e = kaplan_yorke_dimension(&[0.1, f64::NAN]).unwrap_err();
        assert!(e.to_string().contains("exponents"), "{e}");
        assert!(kaplan_yorke_dimension(&[f64::NEG_INFINITY]).is_err());
    }
}
