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
//! `N = 2000` samples (a plane point's 500 forcing periods) took 0.39 ms
//! on this project's 2-core machine on 2026-12-18 (`cargo bench -p
//! chaos-analysis --bench zero_one`; 0.62 ms one frequency at a time). [`zero_one_test_direct`](crate::zero_one_test_direct)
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
//!
//! The family: [`statistic`] (options, result, the entry points),
//! `lag_windows` (the windows and `K_c` from them) and `direct` (the direct
//! form, the reference).

pub(crate) mod direct;
pub(crate) mod lag_windows;
pub mod statistic;
#[cfg(test)]
mod tests;
