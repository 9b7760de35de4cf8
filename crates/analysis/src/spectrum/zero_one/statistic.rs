//! The statistic `K` of the 0-1 test: options, result, the checks of the
//! input, and the two entry points (the lag-window form and the direct
//! form of the definition).

use crate::base::error::AnalysisError;
use crate::base::random::SplitMix64;
use crate::spectrum::statistics::median;
use crate::spectrum::zero_one::direct::k_of_c;
use crate::spectrum::zero_one::lag_windows::LagWindows;

/// The shortest series accepted.
const MIN_LEN: usize = 20;

/// Options of [`zero_one_test`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroOneOptions {
    /// Number of random frequencies `c`. Default 100.
    pub frequencies: usize,
    /// The open interval `c` is drawn from, uniformly. Default `(π/5, 4π/5)`
    /// (avoids the resonances at 0 and π).
    pub c_range: (f64, f64),
    /// The mean-square displacement `M_c(n)` is computed for
    /// `n = 1..=n_cut` with `n_cut = floor(N · n_cut_fraction)`. Default
    /// 0.1 (GM 2009 recommend `N/10`).
    pub n_cut_fraction: f64,
    /// Seed of the [`SplitMix64`] stream that draws the `c` values.
    /// Default 1.
    pub seed: u64,
}

impl Default for ZeroOneOptions {
    fn default() -> Self {
        Self {
            frequencies: 100,
            c_range: (std::f64::consts::PI / 5.0, 4.0 * std::f64::consts::PI / 5.0),
            n_cut_fraction: 0.1,
            seed: 1,
        }
    }
}

/// Result of [`zero_one_test`].
#[derive(Debug, Clone, PartialEq)]
pub struct ZeroOne {
    /// Median of `K_c` over the frequencies: near 0 for regular (periodic,
    /// quasi-periodic) dynamics, near 1 for chaos.
    pub k: f64,
    /// `K_c` for each frequency, in the order drawn.
    pub k_values: Vec<f64>,
    /// The `c` values drawn.
    pub c_values: Vec<f64>,
    /// Series length `N` used.
    pub n: usize,
    /// `n_cut` used.
    pub n_cut: usize,
}

/// The 0-1 test for chaos on the scalar series `series` (see the [module
/// documentation](self) for the method). Deterministic for a seed: the
/// `c` values are `lo + (hi − lo) u` with `u` the successive
/// [`SplitMix64::next_open01`] draws.
///
/// # Options
/// [`ZeroOneOptions`]: number of frequencies, their interval, `n_cut` as a
/// fraction of the series length, seed.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] naming
/// - `series length` if the series has fewer than 20 points;
/// - `series` if a value is NaN or infinite (the value and its index);
/// - `frequencies` if it is 0;
/// - `c_range` unless both ends are finite with `0 < lo < hi < π`;
/// - `n_cut_fraction` unless it is in `(0, 0.5]` and gives `n_cut ≥ 2`.
pub fn zero_one_test(series: &[f64], opts: &ZeroOneOptions) -> Result<ZeroOne, AnalysisError> {
    let (n_cut, mean, c_values) = checked(series, opts)?;
    let windows = LagWindows::new(series, mean, n_cut);
    let k_values = windows.k_values(mean, &c_values);
    Ok(ZeroOne {
        k: median(&k_values),
        k_values,
        c_values,
        n: series.len(),
        n_cut,
    })
}

/// [`zero_one_test`] in the direct form of the definition: per frequency
/// the translation variables `p_c`, `q_c` and the sums of their squared
/// displacements, `O(N · n_cut)` per frequency. The same statistic up to
/// rounding (its result is not bit for bit that of [`zero_one_test`]);
/// kept as the reference of the tests and the benchmark.
///
/// # Errors
/// As [`zero_one_test`].
pub fn zero_one_test_direct(
    series: &[f64],
    opts: &ZeroOneOptions,
) -> Result<ZeroOne, AnalysisError> {
    let (n_cut, mean, c_values) = checked(series, opts)?;
    let n = series.len();
    let mut p = vec![0.0; n];
    let mut q = vec![0.0; n];
    let mut d = vec![0.0; n_cut];
    let k_values: Vec<f64> = c_values
        .iter()
        .map(|&c| k_of_c(series, mean, c, &mut p, &mut q, &mut d))
        .collect();
    Ok(ZeroOne {
        k: median(&k_values),
        k_values,
        c_values,
        n,
        n_cut,
    })
}

/// The checks of [`zero_one_test`]; `(n_cut, Eφ, the c values)`.
pub(crate) fn checked(
    series: &[f64],
    opts: &ZeroOneOptions,
) -> Result<(usize, f64, Vec<f64>), AnalysisError> {
    let n = series.len();
    if n < MIN_LEN {
        return Err(AnalysisError::invalid("series length", n, ">= 20"));
    }
    if let Some((i, v)) = series.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(AnalysisError::invalid(
            "series",
            format!("{v} at index {i}"),
            "finite",
        ));
    }
    if opts.frequencies == 0 {
        return Err(AnalysisError::invalid("frequencies", 0, ">= 1"));
    }
    let (lo, hi) = opts.c_range;
    if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi && hi < std::f64::consts::PI) {
        return Err(AnalysisError::invalid(
            "c_range",
            format!("({lo}, {hi})"),
            "finite with 0 < lo < hi < π",
        ));
    }
    let frac = opts.n_cut_fraction;
    if !(frac > 0.0 && frac <= 0.5) {
        return Err(AnalysisError::invalid(
            "n_cut_fraction",
            frac,
            "in (0, 0.5]",
        ));
    }
    // frac ≤ 0.5, so the product is at most N/2 and the cast is exact
    let n_cut = (n as f64 * frac).floor() as usize;
    if n_cut < 2 {
        return Err(AnalysisError::invalid(
            "n_cut_fraction",
            frac,
            "large enough that n_cut = floor(N · n_cut_fraction) >= 2",
        ));
    }

    let mean = series.iter().sum::<f64>() / n as f64;
    let mut rng = SplitMix64::new(opts.seed);
    let c_values: Vec<f64> = (0..opts.frequencies)
        .map(|_| lo + (hi - lo) * rng.next_open01())
        .collect();
    Ok((n_cut, mean, c_values))
}
