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
    std::array::from_fn(|i| mul_add(a, k[i], x[i]))
}

/// `a * b + c`, fused (one rounding) when the target has FMA instructions,
/// else an ordinary multiply and add. Unlike `f64::mul_add` it never falls
/// back to a slow software FMA, so hot loops can use it unconditionally.
/// The workspace builds for `x86-64-v3` (see `.cargo/config.toml`), which
/// has FMA.
#[inline(always)]
pub fn mul_add(a: f64, b: f64, c: f64) -> f64 {
    #[cfg(any(target_feature = "fma", target_arch = "aarch64"))]
    {
        a.mul_add(b, c)
    }
    #[cfg(not(any(target_feature = "fma", target_arch = "aarch64")))]
    {
        a * b + c
    }
}

#[inline(always)]
pub(crate) fn norm_sq<const N: usize>(x: &[f64; N]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

#[inline(always)]
pub(crate) fn all_finite<const N: usize>(x: &[f64; N]) -> bool {
    x.iter().all(|v| v.is_finite())
}
