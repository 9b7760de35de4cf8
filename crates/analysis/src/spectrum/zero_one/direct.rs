//! `K_c` in the direct form of the definition: the translation variables
//! and the sums of their squared displacements.

use crate::spectrum::statistics::correlation_with_index;
use crate::spectrum::zero_one::lag_windows::LAG_BLOCK;

/// `K_c` for one frequency in the direct form; `p`, `q` (length `N`) and
/// `d` (length `n_cut`) are scratch.
pub(crate) fn k_of_c(
    phi: &[f64],
    mean: f64,
    c: f64,
    p: &mut [f64],
    q: &mut [f64],
    d: &mut [f64],
) -> f64 {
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
pub(crate) fn translation(phi: &[f64], c: f64, p: &mut [f64], q: &mut [f64]) {
    // p[j − 1] = p_c(j); (sin jc, cos jc) advanced by a rotation through c
    // and evaluated afresh every RESYNC steps, so the rounding of the
    // recurrence never accumulates beyond ~RESYNC ulps
    pub(crate) const RESYNC: usize = 32;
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
pub(crate) fn displacement_sums(p: &[f64], q: &[f64], out: &mut [f64]) {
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
pub(crate) fn sum_from(mut acc: f64, from: usize, lag: usize, p: &[f64], q: &[f64]) -> f64 {
    let n = p.len();
    for j in from..n - lag {
        let (dp, dq) = (p[j + lag] - p[j], q[j + lag] - q[j]);
        acc += dp * dp + dq * dq;
    }
    acc
}
