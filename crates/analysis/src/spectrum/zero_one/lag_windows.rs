//! The lag windows `W_n(d)` of a series, computed once and shared by every
//! frequency, and `K_c` from them (see the family docs).

use crate::base::lane_ops;
use crate::spectrum::statistics::correlation_with_index;

/// The lag windows of one series (see the [module docs](self)): for every
/// lag `d < n_cut` and window length `L = 1, …, n_cut − d`, the window sum
/// `W_{d+L}(d)` of the products `a_d`. They do not depend on the
/// frequency.
pub(crate) struct LagWindows {
    /// `N`.
    pub(crate) n: usize,
    /// `n_cut`.
    pub(crate) n_cut: usize,
    /// Column `d` (`n_cut − d` values):
    /// `W_{d+L}(d)` for `L = 1, …, n_cut − d`, stored from
    /// [`LagWindows::offset`]`(d)` with zeros before and after it (the
    /// layout that [`LagWindows::k_values`] reads a block of rows from).
    pub(crate) w: Vec<f64>,
}

impl LagWindows {
    /// The windows of `phi` with mean `mean`, for `n = 1, …, n_cut`
    /// (`2 ≤ n_cut ≤ N/2`).
    pub(crate) fn new(phi: &[f64], mean: f64, n_cut: usize) -> LagWindows {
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
    pub(crate) fn height(n_cut: usize) -> usize {
        n_cut + 3 * ROW_BLOCK
    }

    /// Where column `d` starts in `w`.
    pub(crate) fn offset(&self, d: usize) -> usize {
        d * Self::height(self.n_cut) + ROW_BLOCK - 1
    }

    /// Column `d`: `W_{d+L}(d)` for `L = 1, …, n_cut − d` (read by the
    /// tests' one-frequency references; [`k_values`](Self::k_values) reads
    /// the padded layout directly).
    #[cfg(test)]
    pub(crate) fn column(&self, d: usize) -> &[f64] {
        &self.w[self.offset(d)..][..self.n_cut - d]
    }

    /// `d[n − 1] = D_c(n)` for `n = 1, …, n_cut`, and `cos[d] = cos(dc)`
    /// for `d = 0, …, n_cut` (`cos` of length `n_cut + 1`, `d` of length
    /// `n_cut`): one frequency at a time, the reference of
    /// [`k_values`](Self::k_values) in the tests.
    #[cfg(test)]
    pub(crate) fn displacement(&self, c: f64, cos: &mut [f64], d: &mut [f64]) {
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
    pub(crate) fn k_of_c(&self, mean: f64, c: f64, cos: &mut [f64], d: &mut [f64]) -> f64 {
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
    pub(crate) fn k_values(&self, mean: f64, c_values: &[f64]) -> Vec<f64> {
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

/// Lags per block of `displacement_sums` and [`lagged_sums`]: four AVX2 registers of
/// accumulators, enough independent sums to hide the latency of the adds.
pub(crate) const LAG_BLOCK: usize = 16;
/// Frequencies per block of [`LagWindows::k_values`]: the lanes of a
/// 256-bit register.
pub(crate) const FREQ_BLOCK: usize = 4;
/// Window lengths per block of [`LagWindows::k_values`], their partial
/// sums held in registers.
pub(crate) const ROW_BLOCK: usize = 8;

/// `K_c` from the displacements `d[n − 1] = D_c(n)` and `cos[d] = cos(dc)`.
pub(crate) fn k_of_displacement(mean: f64, cos: &[f64], d: &[f64]) -> f64 {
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
pub(crate) fn lagged_sums(psi: &[f64], mean: f64, n_cut: usize) -> Vec<f64> {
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
pub(crate) fn cos_multiples(c: f64, out: &mut [f64]) {
    pub(crate) const RESYNC: usize = 32;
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
