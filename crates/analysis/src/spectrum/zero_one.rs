//! The 0-1 test for chaos: from a scalar series alone, a number `K` near 0
//! for regular (periodic, quasi-periodic) dynamics and near 1 for chaos; no
//! phase-space reconstruction, no Jacobian.
//!
//! # Method
//! Gottwald & Melbourne (2004), *A new test for chaos in deterministic
//! systems*, Proc. R. Soc. A 460, 603–611;
//! the correlation method of Gottwald & Melbourne (2009), *On the
//! implementation of the 0-1 test for chaos*, SIAM J. Appl. Dyn. Syst. 8,
//! 129–145. For the series `φ(1), …, φ(N)` and each of several frequencies
//! `c` drawn uniformly from `c_range`:
//!
//! ```text
//! p_c(n) = Σ_{j=1}^{n} φ(j) cos(jc),   q_c(n) = Σ_{j=1}^{n} φ(j) sin(jc)
//! M_c(n) = 1/(N−n) Σ_{j=1}^{N−n} [p_c(j+n) − p_c(j)]² + [q_c(j+n) − q_c(j)]²
//! D_c(n) = M_c(n) − (Eφ)² (1 − cos nc) / (1 − cos c),   Eφ = 1/N Σ φ(j)
//! K_c    = corr(ξ, Δ),   ξ = (1, …, n_cut),   Δ = (D_c(1), …, D_c(n_cut))
//! K      = median of K_c over the frequencies
//! ```
//!
//! with `n = 1, …, n_cut` and `n_cut = floor(N · n_cut_fraction)` (GM 2009
//! recommend `N/10`). The translation `(p_c, q_c)` is bounded for regular
//! dynamics, so its mean-square displacement `M_c` is bounded and
//! uncorrelated with `n`; for chaos it behaves like a Brownian motion and
//! `M_c` grows linearly, so `K_c ≈ 1`. As in GM 2009, `p_c` and `q_c` are
//! sums of the raw series (its mean is not subtracted) and the oscillatory
//! term the mean contributes is removed from `M_c` by the closed form
//! `V_osc = (Eφ)² (1 − cos nc)/(1 − cos c)`. `M_c(n)` is the mean over the
//! `N − n` displacements available in the series, the finite-`N` estimate
//! of GM's `lim_{N→∞} 1/N Σ_{j=1}^{N}`: with this normalisation a constant
//! series has `D_c ≡ 0` in exact arithmetic. (Dividing the `N − n` terms
//! by `N` instead scales `M_c` by `1 − n/N`, a drift that pulls `K` of
//! regular series negative: about −0.2 for the logistic map in its period-8
//! window at `N = 2000`, −0.5 for a constant series.)
//!
//! `K_c` is the sample correlation coefficient, reported as is (it lies in
//! `[−1, 1]` up to rounding). When `Δ` is numerically constant (standard
//! deviation at most `1e-10` times the largest `|M_c(n)|`, e.g. a constant
//! series) the correlation is undefined and `K_c = 0`. The median over
//! many `c` (mean of the two middle values for an even count) discards the
//! isolated resonant frequencies at which `K_c` is spuriously near 1 for a
//! regular series.
//!
//! The test needs a series that is neither undersampled nor heavily
//! oversampled: for a flow, sample at a spacing comparable to the time
//! scale of its oscillations; a densely sampled chaotic flow
//! looks regular at the scale of `n_cut` samples and gives a low `K`.
//!
//! # Cost: lag windows
//! The displacements need not be formed frequency by frequency. With
//! `ψ(k) = φ(k) − Eφ` and the increment
//! `p_c(j+n) − p_c(j) + i (q_c(j+n) − q_c(j)) = Σ_{k=j+1}^{j+n} φ(k) e^{ikc}`,
//! expanding its squared modulus and summing over `j` gives, exactly,
//!
//! ```text
//! (N−n) D_c(n) = W_n(0) + 2 Σ_{d=1}^{n−1} cos(dc) W_n(d)
//! W_n(d) = Σ_{j=1}^{N−n} Σ_{k=j+d+1}^{j+n} a_d(k),
//! a_d(k) = φ(k) φ(k−d) − (Eφ)² = ψ(k) ψ(k−d) + Eφ (ψ(k) + ψ(k−d))
//! ```
//!
//! (the `(Eφ)²` part of the products sums to `(N−n) V_osc`, the Fejér
//! kernel `Σ_{|d|<n} (n−|d|) cos(dc) = (1 − cos nc)/(1 − cos c)`, so it is
//! left out and `D_c` comes without the cancellation `M_c − V_osc`). The
//! windows `W_n(d)` do not depend on `c`: they are computed once per series
//! (`O(N · n_cut)`: one lagged sum per `d`, 16 lags side by side in SIMD
//! lanes, then a recurrence in the window length, four lags side by side),
//! and each frequency costs `O(n_cut²)`, the cosine sums, instead of the
//! `O(N · n_cut)` of the translation variables and their displacements;
//! the cosine sums of four frequencies go side by side, eight window
//! lengths at a time held in registers. Every lane does its own sum's
//! operations in its own order, so the blocks give the bits of one lag and
//! one frequency at a time (tested). One test of 100 frequencies on
//! `N = 2000` samples (a plane point's 500 forcing periods) takes 0.39 ms
//! on this project's machine (`cargo bench -p chaos-analysis --bench
//! zero_one`; 0.62 ms one frequency at a time). [`zero_one_test_direct`]
//! is that direct form, kept as the reference: the two agree to rounding
//! (tested: `M_c(n)` to 1e-9 of its largest value over `n`, measured at
//! most 4e-12; `K_c` and `K` to 1e-9).
//!
//! # Example
//! ```
//! use analysis::{zero_one_test, ZeroOneOptions};
//!
//! // the logistic map at r = 4 (chaos) and r = 3.2 (period 2)
//! let logistic = |r: f64| {
//!     let mut x = 0.3;
//!     (0..1500).map(|_| { x = r * x * (1.0 - x); x }).skip(500).collect::<Vec<_>>()
//! };
//! let opts = ZeroOneOptions::default();
//! assert!(zero_one_test(&logistic(4.0), &opts).unwrap().k > 0.9);
//! assert!(zero_one_test(&logistic(3.2), &opts).unwrap().k < 0.1);
//! ```

use crate::base::error::AnalysisError;
use crate::base::lane_ops;
use crate::base::random::SplitMix64;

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
fn checked(series: &[f64], opts: &ZeroOneOptions) -> Result<(usize, f64, Vec<f64>), AnalysisError> {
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

/// The lag windows of one series (see the [module docs](self)): for every
/// lag `d < n_cut` and window length `L = 1, …, n_cut − d`, the window sum
/// `W_{d+L}(d)` of the products `a_d`. They do not depend on the
/// frequency.
struct LagWindows {
    /// `N`.
    n: usize,
    /// `n_cut`.
    n_cut: usize,
    /// Column `d` (`n_cut − d` values):
    /// `W_{d+L}(d)` for `L = 1, …, n_cut − d`, stored from
    /// [`LagWindows::offset`]`(d)` with zeros before and after it (the
    /// layout that [`LagWindows::k_values`] reads a block of rows from).
    w: Vec<f64>,
}

impl LagWindows {
    /// The windows of `phi` with mean `mean`, for `n = 1, …, n_cut`
    /// (`2 ≤ n_cut ≤ N/2`).
    fn new(phi: &[f64], mean: f64, n_cut: usize) -> LagWindows {
        let n = phi.len();
        let psi: Vec<f64> = phi.iter().map(|v| v - mean).collect();
        // a_d(k) in 0-based indices: the product of samples k and k − d
        // less the square of the mean
        let a = |d: usize, k: usize| {
            let (x, y) = (psi[k - d], psi[k]);
            x * y + mean * (x + y)
        };
        let total = lagged_sums(&psi, mean, n_cut);
        let mut windows = LagWindows {
            n,
            n_cut,
            w: vec![0.0; n_cut * Self::height(n_cut)],
        };
        // G(L) = Σ_{s=d+1}^{N−L} Σ_{k=s}^{s+L−1} a_d(k) (0-based k: the
        // window of the displacement from sample s − d − 1, of length
        // n = d + L, holds the pairs (k − d, k) with s ≤ k ≤ s + L − 1).
        // With the suffix sums Suf(i) = Σ_{k=i}^{N−1} a_d(k):
        // G(1) = Suf(d + 1) and G(L + 1) = G(L) − Suf(N − L) + Suf(d + 1 + L).
        // Each lag is its own recurrence (a chain of dependent additions);
        // four lags go side by side in the lanes of a register for the
        // lengths they share, each with its own operations in its own
        // order, then each finishes alone.
        const B: usize = 4;
        let mut d0 = 0;
        while d0 < n_cut {
            let lanes = B.min(n_cut - d0);
            let mut g: [f64; B] = std::array::from_fn(|b| total[(d0 + b).min(n_cut - 1)]);
            let (mut head, mut tail) = (g, [0.0; B]);
            for (b, gb) in g.iter().enumerate().take(lanes) {
                let off = windows.offset(d0 + b);
                windows.w[off] = *gb;
            }
            // every lag of the block has the lengths 1 ≤ len < n_cut − (d0 + B − 1)
            let common = if lanes == B { n_cut - (d0 + B - 1) } else { 1 };
            for len in 1..common {
                let at_tail: [f64; B] = std::array::from_fn(|b| a(d0 + b, n - len));
                let at_head: [f64; B] = std::array::from_fn(|b| a(d0 + b, d0 + b + len));
                tail = lane_ops::add(&tail, &at_tail);
                head = lane_ops::sub(&head, &at_head);
                g = lane_ops::add(&lane_ops::sub(&g, &tail), &head);
                for (b, gb) in g.iter().enumerate() {
                    let off = windows.offset(d0 + b);
                    windows.w[off + len] = *gb;
                }
            }
            for b in 0..lanes {
                let d = d0 + b;
                let off = windows.offset(d);
                let (mut g, mut head, mut tail) = (g[b], head[b], tail[b]);
                for len in common..n_cut - d {
                    tail += a(d, n - len);
                    head -= a(d, d + len);
                    g = g - tail + head;
                    windows.w[off + len] = g;
                }
            }
            d0 += B;
        }
        windows
    }

    /// The stride of the columns in `w`: each column `d` has
    /// [`ROW_BLOCK`]` − 1` zeros before it and zeros after it, so that a
    /// block of rows of [`k_values`](Self::k_values) reads `ROW_BLOCK`
    /// consecutive values at every lag (zeros for the rows `s < d`, whose
    /// terms are then `+ coef·0`, which leaves a sum started from +0.0 as
    /// it is). The last block reads up to `n_cut + 2 ROW_BLOCK − 2`.
    fn height(n_cut: usize) -> usize {
        n_cut + 3 * ROW_BLOCK
    }

    /// Where column `d` starts in `w`.
    fn offset(&self, d: usize) -> usize {
        d * Self::height(self.n_cut) + ROW_BLOCK - 1
    }

    /// Column `d`: `W_{d+L}(d)` for `L = 1, …, n_cut − d` (read by the
    /// tests' one-frequency references; [`k_values`](Self::k_values) reads
    /// the padded layout directly).
    #[cfg(test)]
    fn column(&self, d: usize) -> &[f64] {
        &self.w[self.offset(d)..][..self.n_cut - d]
    }

    /// `d[n − 1] = D_c(n)` for `n = 1, …, n_cut`, and `cos[d] = cos(dc)`
    /// for `d = 0, …, n_cut` (`cos` of length `n_cut + 1`, `d` of length
    /// `n_cut`): one frequency at a time, the reference of
    /// [`k_values`](Self::k_values) in the tests.
    #[cfg(test)]
    fn displacement(&self, c: f64, cos: &mut [f64], d: &mut [f64]) {
        let (n, n_cut) = (self.n, self.n_cut);
        cos_multiples(c, cos);
        // d[n − 1] = W_n(0) + 2 Σ_{l=1}^{n−1} cos(lc) W_n(l), the terms
        // added in order of increasing l (a column at a time: the SIMD
        // lanes run along n)
        d.fill(0.0);
        for l in 0..n_cut {
            let coef = if l == 0 { 1.0 } else { 2.0 * cos[l] };
            for (s, &g) in d[l..].iter_mut().zip(self.column(l)) {
                *s += coef * g;
            }
        }
        for (k, dk) in d.iter_mut().enumerate() {
            *dk /= (n - (k + 1)) as f64;
        }
    }

    /// `K_c` for one frequency, one frequency at a time (the reference of
    /// [`k_values`](Self::k_values) in the tests).
    #[cfg(test)]
    fn k_of_c(&self, mean: f64, c: f64, cos: &mut [f64], d: &mut [f64]) -> f64 {
        self.displacement(c, cos, d);
        k_of_displacement(mean, cos, d)
    }

    /// `K_c` of every frequency `c`: the displacements of [`FREQ_BLOCK`]
    /// frequencies at a time, side by side in the lanes of a register, a
    /// block of [`ROW_BLOCK`] window lengths at a time in registers, each
    /// sum `W_n(0) + 2 Σ_{l=1}^{n−1} cos(lc) W_n(l)` added from `0.0` in
    /// order of increasing `l` (products rounded, then added: the
    /// operations of the one-frequency form, so the same bits, tested).
    /// Each window column is read once per block of frequencies instead of
    /// once per frequency, and each partial sum stays in a register.
    fn k_values(&self, mean: f64, c_values: &[f64]) -> Vec<f64> {
        const F: usize = FREQ_BLOCK;
        const R: usize = ROW_BLOCK;
        let (n, n_cut) = (self.n, self.n_cut);
        let height = Self::height(n_cut);
        let mut cos: Vec<Vec<f64>> = vec![vec![0.0; n_cut + 1]; F];
        let mut coef = vec![[0.0; F]; n_cut];
        let mut d = vec![[0.0; F]; n_cut.div_ceil(R) * R];
        let mut one = vec![0.0; n_cut];
        let mut k_values = Vec::with_capacity(c_values.len());
        for block in c_values.chunks(F) {
            // lanes past the end of the last block repeat its first `c`
            for (f, cf) in cos.iter_mut().enumerate() {
                cos_multiples(block[f.min(block.len() - 1)], cf);
            }
            for (l, cl) in coef.iter_mut().enumerate() {
                *cl = std::array::from_fn(|f| if l == 0 { 1.0 } else { 2.0 * cos[f][l] });
            }
            for s0 in (0..n_cut).step_by(R) {
                let mut acc = [[0.0; F]; R];
                for (l, cl) in coef.iter().enumerate().take((s0 + R).min(n_cut)) {
                    // row s of column l is entry s − l + R − 1 (see `height`)
                    let col = &self.w[l * height + s0 + R - 1 - l..][..R];
                    for (a, &g) in acc.iter_mut().zip(col) {
                        *a = lane_ops::add(a, &lane_ops::mul(cl, &[g; F]));
                    }
                }
                d[s0..s0 + R].copy_from_slice(&acc);
            }
            for (f, cf) in cos.iter().enumerate().take(block.len()) {
                for (k, (o, dk)) in one.iter_mut().zip(&d).enumerate() {
                    *o = dk[f] / (n - (k + 1)) as f64;
                }
                k_values.push(k_of_displacement(mean, cf, &one));
            }
        }
        k_values
    }
}

/// Frequencies per block of [`LagWindows::k_values`]: the lanes of a
/// 256-bit register.
const FREQ_BLOCK: usize = 4;
/// Window lengths per block of [`LagWindows::k_values`], their partial
/// sums held in registers.
const ROW_BLOCK: usize = 8;

/// `K_c` from the displacements `d[n − 1] = D_c(n)` and `cos[d] = cos(dc)`.
fn k_of_displacement(mean: f64, cos: &[f64], d: &[f64]) -> f64 {
    // the scale of the constancy test: the largest |M_c(n)|, with
    // M_c = D_c + V_osc
    let one_minus_cos_c = 1.0 - cos[1];
    let m_max = d.iter().enumerate().fold(0.0_f64, |m, (k, &dk)| {
        let v_osc = mean * mean * (1.0 - cos[k + 1]) / one_minus_cos_c;
        m.max((dk + v_osc).abs())
    });
    correlation_with_index(d, m_max)
}

/// `out[d] = Σ_{i=1}^{N−1−d} ψ_i ψ_{i+d} + mean (ψ_i + ψ_{i+d})` for
/// `d < n_cut`, each sum added in order of increasing `i` from `0.0`, the
/// lags [`LAG_BLOCK`] at a time side by side (as [`displacement_sums`]).
fn lagged_sums(psi: &[f64], mean: f64, n_cut: usize) -> Vec<f64> {
    let n = psi.len();
    let term = |i: usize, d: usize| {
        let (x, y) = (psi[i], psi[i + d]);
        x * y + mean * (x + y)
    };
    let tail = |mut acc: f64, from: usize, d: usize| {
        for i in from..n - d {
            acc += term(i, d);
        }
        acc
    };
    let mut out = vec![0.0; n_cut];
    let mut d0 = 0;
    while d0 + LAG_BLOCK <= n_cut {
        let mut acc = [0.0_f64; LAG_BLOCK];
        // every lag of the block has the terms 1 ≤ i < N − (d0 + B − 1)
        let common = n - (d0 + LAG_BLOCK - 1);
        for i in 1..common {
            let x = psi[i];
            let yw: &[f64; LAG_BLOCK] =
                psi[i + d0..i + d0 + LAG_BLOCK].try_into().expect("a block");
            for b in 0..LAG_BLOCK {
                let y = yw[b];
                acc[b] += x * y + mean * (x + y);
            }
        }
        for (b, a) in acc.iter().enumerate() {
            out[d0 + b] = tail(*a, common.max(1), d0 + b);
        }
        d0 += LAG_BLOCK;
    }
    for (d, o) in out.iter_mut().enumerate().skip(d0) {
        *o = tail(0.0, 1, d);
    }
    out
}

/// `out[d] = cos(dc)`, by a rotation through `c` evaluated afresh every
/// 32 steps (as the translation variables of [`zero_one_test_direct`]).
fn cos_multiples(c: f64, out: &mut [f64]) {
    const RESYNC: usize = 32;
    let (sc, cc) = c.sin_cos();
    let (mut s, mut co) = (0.0, 1.0);
    for (d, o) in out.iter_mut().enumerate() {
        (s, co) = if d % RESYNC == 0 {
            (d as f64 * c).sin_cos()
        } else {
            (s * cc + co * sc, co * cc - s * sc)
        };
        *o = co;
    }
}

/// `K_c` for one frequency in the direct form; `p`, `q` (length `N`) and
/// `d` (length `n_cut`) are scratch.
fn k_of_c(phi: &[f64], mean: f64, c: f64, p: &mut [f64], q: &mut [f64], d: &mut [f64]) -> f64 {
    let n = phi.len();
    translation(phi, c, p, q);
    let one_minus_cos_c = 1.0 - c.cos();
    let mut m_max = 0.0_f64;
    displacement_sums(p, q, d);
    for (k, dk) in d.iter_mut().enumerate() {
        let lag = k + 1;
        let m = *dk / (n - lag) as f64;
        m_max = m_max.max(m.abs());
        let v_osc = mean * mean * (1.0 - (lag as f64 * c).cos()) / one_minus_cos_c;
        *dk = m - v_osc;
    }
    correlation_with_index(d, m_max)
}

/// The translation variables: `p[j] = p_c(j + 1)`, `q[j] = q_c(j + 1)`.
fn translation(phi: &[f64], c: f64, p: &mut [f64], q: &mut [f64]) {
    // p[j − 1] = p_c(j); (sin jc, cos jc) advanced by a rotation through c
    // and evaluated afresh every RESYNC steps, so the rounding of the
    // recurrence never accumulates beyond ~RESYNC ulps
    const RESYNC: usize = 32;
    let (sc, cc) = c.sin_cos();
    let (mut ps, mut qs) = (0.0, 0.0);
    let (mut s, mut co) = (0.0, 1.0);
    for (j, &v) in phi.iter().enumerate() {
        (s, co) = if j % RESYNC == 0 {
            ((j + 1) as f64 * c).sin_cos()
        } else {
            (s * cc + co * sc, co * cc - s * sc)
        };
        ps += v * co;
        qs += v * s;
        p[j] = ps;
        q[j] = qs;
    }
}

/// Lags per block of [`displacement_sums`]: four AVX2 registers of
/// accumulators, enough independent sums to hide the latency of the adds.
const LAG_BLOCK: usize = 16;

/// `out[k] = Σ_{j=0}^{N−lag−1} (p[j+lag] − p[j])² + (q[j+lag] − q[j])²`
/// with `lag = k + 1`, each sum added in order of increasing `j` from
/// `0.0`.
///
/// # Method
/// The sum of every lag is a chain of dependent adds, so one lag at a
/// time runs at the latency of an add. Here [`LAG_BLOCK`] lags go together:
/// over the `j` that all of them have, one lane per lag (the compiler packs
/// the lanes into SIMD registers), then each lag's remaining terms alone.
/// Every lag's terms are still added one by one in order of increasing `j`,
/// so each sum has the bits of the one-lag-at-a-time loop (tested against
/// it); only more sums are in flight at once.
fn displacement_sums(p: &[f64], q: &[f64], out: &mut [f64]) {
    let n = p.len();
    let mut k0 = 0;
    while k0 + LAG_BLOCK <= out.len() {
        let lag0 = k0 + 1;
        let mut acc = [0.0_f64; LAG_BLOCK];
        // every lag of the block has the terms j < n − (lag0 + B − 1)
        let common = n - (lag0 + LAG_BLOCK - 1);
        for j in 0..common {
            let (pj, qj) = (p[j], q[j]);
            let pw: &[f64; LAG_BLOCK] = p[j + lag0..j + lag0 + LAG_BLOCK]
                .try_into()
                .expect("a block");
            let qw: &[f64; LAG_BLOCK] = q[j + lag0..j + lag0 + LAG_BLOCK]
                .try_into()
                .expect("a block");
            for b in 0..LAG_BLOCK {
                let (dp, dq) = (pw[b] - pj, qw[b] - qj);
                acc[b] += dp * dp + dq * dq;
            }
        }
        for (b, a) in acc.iter().enumerate() {
            let lag = lag0 + b;
            out[k0 + b] = sum_from(*a, common, lag, p, q);
        }
        k0 += LAG_BLOCK;
    }
    for (k, o) in out.iter_mut().enumerate().skip(k0) {
        *o = sum_from(0.0, 0, k + 1, p, q);
    }
}

/// `acc` plus the terms `j = from, …, N − lag − 1` of the sum of lag `lag`
/// of [`displacement_sums`], in order.
#[inline]
fn sum_from(mut acc: f64, from: usize, lag: usize, p: &[f64], q: &[f64]) -> f64 {
    let n = p.len();
    for j in from..n - lag {
        let (dp, dq) = (p[j + lag] - p[j], q[j + lag] - q[j]);
        acc += dp * dp + dq * dq;
    }
    acc
}

/// The correlation coefficient of `(1, 2, …, len)` and `d`; 0 when `d` is
/// numerically constant (standard deviation at most `1e-10 · scale`).
fn correlation_with_index(d: &[f64], scale: f64) -> f64 {
    let len = d.len() as f64;
    let xi_mean = (len + 1.0) / 2.0;
    let d_mean = d.iter().sum::<f64>() / len;
    let (mut cov, mut var_xi, mut var_d) = (0.0, 0.0, 0.0);
    for (k, &v) in d.iter().enumerate() {
        let x = (k + 1) as f64 - xi_mean;
        let y = v - d_mean;
        cov += x * y;
        var_xi += x * x;
        var_d += y * y;
    }
    let sd_d = (var_d / len).sqrt();
    if sd_d <= 1e-10 * scale || var_d == 0.0 {
        return 0.0;
    }
    cov / (var_xi * var_d).sqrt()
}

/// The median (mean of the two middle values for an even count) of a
/// non-empty list of finite values.
fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sums one lag at a time, as the test computed them before the
    /// lag blocks: the reference for their bits.
    fn sums_one_lag_at_a_time(p: &[f64], q: &[f64], n_cut: usize) -> Vec<f64> {
        let n = p.len();
        (1..=n_cut)
            .map(|lag| {
                p[lag..]
                    .iter()
                    .zip(&p[..n - lag])
                    .zip(q[lag..].iter().zip(&q[..n - lag]))
                    .map(|((pa, pb), (qa, qb))| (pa - pb).powi(2) + (qa - qb).powi(2))
                    .sum::<f64>()
            })
            .collect()
    }

    #[test]
    fn lag_blocks_give_the_bits_of_one_lag_at_a_time() {
        let mut rng = SplitMix64::new(7);
        for (n, n_cut) in [
            (20, 2),
            (40, 15),
            (40, 16),
            (41, 17),
            (200, 20),
            (2000, 200),
            (1001, 500),
        ] {
            // a random walk (chaos-like) and a bounded oscillation
            let mut walk = 0.0;
            let p: Vec<f64> = (0..n)
                .map(|_| {
                    walk += rng.next_open01() - 0.5;
                    walk
                })
                .collect();
            let q: Vec<f64> = (0..n).map(|j| (j as f64 * 0.7).sin() * 3.0).collect();
            let mut out = vec![f64::NAN; n_cut];
            displacement_sums(&p, &q, &mut out);
            let reference = sums_one_lag_at_a_time(&p, &q, n_cut);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&out), bits(&reference), "n = {n}, n_cut = {n_cut}");
        }
    }

    /// Series of known character at lengths the planes and the tests use:
    /// chaos (logistic map r = 4, a random walk's steps), a period 8, a
    /// quasi-periodic signal far from zero mean (as θ in one well), and a
    /// constant.
    fn series_cases() -> Vec<(String, Vec<f64>)> {
        let logistic = |r: f64, len: usize| {
            let mut x = 0.3;
            (0..len + 1000)
                .map(|_| {
                    x = r * x * (1.0 - x);
                    x
                })
                .skip(1000)
                .collect::<Vec<_>>()
        };
        let mut rng = SplitMix64::new(3);
        let mut out = Vec::new();
        for len in [20, 41, 160, 333, 640, 1000, 2000] {
            out.push((format!("logistic r = 4, N = {len}"), logistic(4.0, len)));
            out.push((format!("logistic r = 3.55, N = {len}"), logistic(3.55, len)));
            out.push((
                format!("offset torus, N = {len}"),
                (0..len)
                    .map(|j| {
                        let j = j as f64;
                        1.3 + 0.1 * (j * 2f64.sqrt()).cos() + 0.05 * (j * 0.37).sin()
                    })
                    .collect(),
            ));
            out.push((
                format!("noise, N = {len}"),
                (0..len).map(|_| rng.next_open01() - 0.2).collect(),
            ));
            out.push((format!("constant, N = {len}"), vec![0.7; len]));
        }
        out
    }

    /// The window sums of [`LagWindows::new`] one lag at a time, each
    /// recurrence alone (its reference).
    fn windows_one_lag_at_a_time(phi: &[f64], mean: f64, n_cut: usize) -> Vec<f64> {
        let n = phi.len();
        let psi: Vec<f64> = phi.iter().map(|v| v - mean).collect();
        let a = |d: usize, k: usize| {
            let (x, y) = (psi[k - d], psi[k]);
            x * y + mean * (x + y)
        };
        let mut w = Vec::new();
        for (d, &t) in lagged_sums(&psi, mean, n_cut).iter().enumerate() {
            let (mut g, mut head, mut tail) = (t, t, 0.0);
            w.push(g);
            for len in 1..n_cut - d {
                tail += a(d, n - len);
                head -= a(d, d + len);
                g = g - tail + head;
                w.push(g);
            }
        }
        w
    }

    /// The columns of [`LagWindows::new`] one after another, and a check
    /// that its padding is zero.
    fn lag_windows_column_by_column(phi: &[f64], mean: f64, n_cut: usize) -> Vec<f64> {
        let windows = LagWindows::new(phi, mean, n_cut);
        let columns: Vec<f64> = (0..n_cut)
            .flat_map(|d| windows.column(d).to_vec())
            .collect();
        let nonzero = |v: &[f64]| v.iter().filter(|w| **w != 0.0).count();
        assert_eq!(nonzero(&windows.w), nonzero(&columns), "padding not zero");
        columns
    }

    #[test]
    fn window_sums_four_lags_at_a_time_are_one_lag_at_a_time_bit_for_bit() {
        // n_cut from 2 (a block of two lags alone) through 200, blocks of
        // four full or short
        let opts = ZeroOneOptions::default();
        for (label, phi) in series_cases() {
            for frac in [0.1, 0.25, 0.5] {
                let opts = ZeroOneOptions {
                    n_cut_fraction: frac,
                    ..opts
                };
                let (n_cut, mean, _) = checked(&phi, &opts).unwrap();
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&lag_windows_column_by_column(&phi, mean, n_cut)),
                    bits(&windows_one_lag_at_a_time(&phi, mean, n_cut)),
                    "{label}, n_cut = {n_cut}"
                );
            }
        }
    }

    #[test]
    fn blocks_of_frequencies_are_one_frequency_at_a_time_bit_for_bit() {
        // every series case, and frequency counts that fill the blocks of
        // four, leave one short, or are fewer than one block
        for frequencies in [1, 3, 4, 5, 7, 100] {
            let opts = ZeroOneOptions {
                frequencies,
                ..Default::default()
            };
            for (label, phi) in series_cases() {
                let (n_cut, mean, c_values) = checked(&phi, &opts).unwrap();
                let windows = LagWindows::new(&phi, mean, n_cut);
                let (mut cos, mut d) = (vec![0.0; n_cut + 1], vec![0.0; n_cut]);
                let one_at_a_time: Vec<u64> = c_values
                    .iter()
                    .map(|&c| windows.k_of_c(mean, c, &mut cos, &mut d).to_bits())
                    .collect();
                let blocked: Vec<u64> = windows
                    .k_values(mean, &c_values)
                    .iter()
                    .map(|k| k.to_bits())
                    .collect();
                assert_eq!(blocked, one_at_a_time, "{label}, {frequencies} frequencies");
            }
        }
    }

    #[test]
    fn lag_windows_give_the_mean_square_displacement_of_the_direct_form() {
        let opts = ZeroOneOptions::default();
        for (label, phi) in series_cases() {
            let (n_cut, mean, c_values) = checked(&phi, &opts).unwrap();
            let n = phi.len();
            let windows = LagWindows::new(&phi, mean, n_cut);
            let (mut p, mut q) = (vec![0.0; n], vec![0.0; n]);
            let mut sums = vec![0.0; n_cut];
            let mut cos = vec![0.0; n_cut + 1];
            let mut d = vec![0.0; n_cut];
            let mut worst = 0.0_f64;
            for &c in &c_values {
                translation(&phi, c, &mut p, &mut q);
                displacement_sums(&p, &q, &mut sums);
                windows.displacement(c, &mut cos, &mut d);
                // relative to the largest M_c(n) of this c: at a lag of
                // whole periods of a periodic series M_c(n) itself can be
                // ~1e-7 of it, and both forms then carry rounding of the
                // size of ε times the scale, not times that value
                let direct: Vec<f64> = (1..=n_cut)
                    .map(|lag| sums[lag - 1] / (n - lag) as f64)
                    .collect();
                let scale = direct.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                for lag in 1..=n_cut {
                    let v_osc = mean * mean * (1.0 - (lag as f64 * c).cos()) / (1.0 - c.cos());
                    let (m, md) = (d[lag - 1] + v_osc, direct[lag - 1]);
                    assert!(
                        (m - md).abs() <= 1e-9 * scale,
                        "{label}, c = {c}, n = {lag}: M {m} vs direct {md} (scale {scale})"
                    );
                    // and D_c = M_c − V_osc, to 1e-10 of that scale (the
                    // worst case measured: 5e-12, a period-8 series at
                    // N = 2000: the cosine sums of a periodic series cancel
                    // their terms by a factor ~n_cut)
                    assert!(
                        (d[lag - 1] - (md - v_osc)).abs() <= 1e-10 * scale,
                        "{label}, c = {c}, n = {lag}: D {} vs direct {}",
                        d[lag - 1],
                        md - v_osc
                    );
                }
                worst = worst.max(
                    (1..=n_cut)
                        .map(|lag| {
                            let v_osc =
                                mean * mean * (1.0 - (lag as f64 * c).cos()) / (1.0 - c.cos());
                            (d[lag - 1] + v_osc - direct[lag - 1]).abs() / scale.max(1e-300)
                        })
                        .fold(0.0, f64::max),
                );
            }
            eprintln!("{label}: largest |ΔM_c(n)| / max M_c = {worst:.1e}");
        }
    }

    #[test]
    fn lag_windows_give_the_k_of_the_direct_form() {
        let opts = ZeroOneOptions::default();
        for (label, phi) in series_cases() {
            let fast = zero_one_test(&phi, &opts).unwrap();
            let direct = zero_one_test_direct(&phi, &opts).unwrap();
            assert_eq!(fast.c_values, direct.c_values);
            assert_eq!((fast.n, fast.n_cut), (direct.n, direct.n_cut));
            for (i, (a, b)) in fast.k_values.iter().zip(&direct.k_values).enumerate() {
                assert!((a - b).abs() <= 1e-9, "{label}, K_c {i}: {a} vs {b}");
            }
            assert!(
                (fast.k - direct.k).abs() <= 1e-9,
                "{label}: K {} vs {}",
                fast.k,
                direct.k
            );
        }
    }

    #[test]
    fn cos_multiples_are_within_a_few_ulps() {
        let mut out = vec![0.0; 300];
        for c in [0.63, 1.0, 2.0, 2.51] {
            cos_multiples(c, &mut out);
            for (d, &v) in out.iter().enumerate() {
                // both carry the rounding of an argument `k c` (the
                // reference's at `k = d`, the rotation's at the last
                // re-synchronisation): up to d c ε/2 each, plus ~32
                // rotations of a few ulps
                let reference = (d as f64 * c).cos();
                let tol = d as f64 * c * f64::EPSILON + 64.0 * f64::EPSILON;
                assert!(
                    (v - reference).abs() <= tol,
                    "c = {c}, d = {d}: {v} vs {reference}"
                );
            }
        }
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(&[0.7]), 0.7);
    }

    #[test]
    fn correlation_of_a_line_is_one_and_of_a_constant_is_zero() {
        let up: Vec<f64> = (0..10).map(|k| 2.0 * k as f64 + 1.0).collect();
        assert!((correlation_with_index(&up, 20.0) - 1.0).abs() < 1e-14);
        let down: Vec<f64> = up.iter().map(|v| -v).collect();
        assert!((correlation_with_index(&down, 20.0) + 1.0).abs() < 1e-14);
        assert_eq!(correlation_with_index(&[5.0; 10], 5.0), 0.0);
    }
}
