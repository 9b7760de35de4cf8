//! Small fixed-size vector helpers on stack arrays (internal hot-loop code).

#[inline(always)]
pub(crate) fn mat_vec<const N: usize>(a: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| {
        let mut s = 0.0;
        for j in 0..N {
            s += a[i][j] * v[j];
        }
        s
    })
}

/// `x + a * k`.
#[inline(always)]
pub(crate) fn axpy<const N: usize>(x: &[f64; N], a: f64, k: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| x[i] + a * k[i])
}

#[inline(always)]
pub(crate) fn norm_sq<const N: usize>(x: &[f64; N]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

#[inline(always)]
pub(crate) fn all_finite<const N: usize>(x: &[f64; N]) -> bool {
    x.iter().all(|v| v.is_finite())
}
