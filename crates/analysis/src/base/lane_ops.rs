//! Packed arithmetic on lane arrays `[f64; L]`: [`add`], [`sub`], [`mul`]
//! and [`mul_add`], lane by lane, for writing the hot loops of
//! [`LaneSystem`](crate::LaneSystem)s and of the [`ensemble`](mod@crate::integrate::ensemble)
//! engines.
//!
//! ```
//! use analysis::lane_ops;
//!
//! let (a, b, c) = ([1.0, 2.0, 3.0, 4.0], [0.5; 4], [1.0; 4]);
//! assert_eq!(lane_ops::mul_add(&a, &b, &c), [1.5, 2.0, 2.5, 3.0]);
//! assert_eq!(lane_ops::sub(&a, &c), [0.0, 1.0, 2.0, 3.0]);
//! ```
//!
//! # Method
//! Each function is the elementwise IEEE-754 operation: `add`, `sub` and
//! `mul` round once, `mul_add(a, b, c)` is `a·b + c` exactly as
//! [`crate::mul_add`] computes it (fused, one rounding, on an FMA target).
//! When `L` is a multiple of 4 and the target has AVX and FMA (the
//! workspace builds for `x86-64-v3`), they are 256-bit instructions four
//! lanes at a time (`vaddpd`, `vsubpd`, `vmulpd`, `vfmadd…pd`); otherwise a
//! plain loop of the scalar operation. The two give the same bits, since
//! every one of these operations is correctly rounded, so a lane computed
//! here is bit for bit the scalar expression written with the same
//! operations in the same order (tested, and what keeps every ensemble
//! lane equal to the scalar stepper).
//!
//! # Why explicit instructions
//! Written as plain loops over the lanes (`per_lane`), the same arithmetic
//! is left to LLVM's vectoriser, which packs some of it into 128-bit halves
//! and shuffles and spills the rest; at `L = 8` (two registers per
//! component) the result is no faster than `L = 4`. One call per operation
//! on whole lane arrays leaves nothing to guess: on the paper's model, at
//! `L = 8`, the state step went from 6.3 to 5.0 ns per trajectory-step and
//! the state-plus-tangent step from 13.1 to 10.3 ns (2026-12-17, this
//! project's 2-core machine; see
//! [`ensemble`](mod@crate::integrate::ensemble) for the measurements).

#[cfg(all(target_arch = "x86_64", target_feature = "avx", target_feature = "fma"))]
use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_fmadd_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_storeu_pd,
    _mm256_sub_pd,
};

/// `true` when the lanes of `[f64; L]` go four at a time in 256-bit
/// instructions.
pub const fn packed<const L: usize>() -> bool {
    cfg!(all(
        target_arch = "x86_64",
        target_feature = "avx",
        target_feature = "fma"
    )) && L % 4 == 0
}

/// Lanes `j..j + 4` of `a`.
///
/// # Safety
/// `j + 4 <= L`.
#[cfg(all(target_arch = "x86_64", target_feature = "avx", target_feature = "fma"))]
#[inline(always)]
unsafe fn load<const L: usize>(a: &[f64; L], j: usize) -> __m256d {
    // SAFETY: the caller keeps the four lanes inside `a`; AVX is enabled
    // for the whole build (cfg), and the load needs no alignment
    unsafe { _mm256_loadu_pd(a.as_ptr().add(j)) }
}

/// `out[j..j + 4] = f(j)` for `j = 0, 4, …` (`L` a multiple of 4): `f`
/// may [`load`] lanes `j..j + 4` of its operands.
#[cfg(all(target_arch = "x86_64", target_feature = "avx", target_feature = "fma"))]
#[inline(always)]
fn by_fours<const L: usize>(f: impl Fn(usize) -> __m256d) -> [f64; L] {
    debug_assert!(L % 4 == 0);
    let mut out = [0.0; L];
    let mut j = 0;
    while j + 4 <= L {
        let r = f(j);
        // SAFETY: `j + 4 <= L`, so the store stays inside `out`
        unsafe { _mm256_storeu_pd(out.as_mut_ptr().add(j), r) };
        j += 4;
    }
    out
}

macro_rules! binary {
    ($(#[$doc:meta])* $name:ident, $intrinsic:ident, $op:tt) => {
        $(#[$doc])*
        #[inline(always)]
        pub fn $name<const L: usize>(a: &[f64; L], b: &[f64; L]) -> [f64; L] {
            #[cfg(all(target_arch = "x86_64", target_feature = "avx", target_feature = "fma"))]
            if L % 4 == 0 {
                // SAFETY: `by_fours` passes `j` with `j + 4 <= L`
                return by_fours(|j| unsafe { $intrinsic(load(a, j), load(b, j)) });
            }
            std::array::from_fn(|l| a[l] $op b[l])
        }
    };
}

binary!(
    /// `a[l] + b[l]` for every lane.
    add, _mm256_add_pd, +
);
binary!(
    /// `a[l] − b[l]` for every lane.
    sub, _mm256_sub_pd, -
);
binary!(
    /// `a[l] · b[l]` for every lane.
    mul, _mm256_mul_pd, *
);

/// `a[l] · b[l] + c[l]` for every lane, as [`crate::mul_add`] computes it
/// (fused on an FMA target).
#[inline(always)]
pub fn mul_add<const L: usize>(a: &[f64; L], b: &[f64; L], c: &[f64; L]) -> [f64; L] {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx", target_feature = "fma"))]
    if L % 4 == 0 {
        // SAFETY: `by_fours` passes `j` with `j + 4 <= L`
        return by_fours(|j| unsafe { _mm256_fmadd_pd(load(a, j), load(b, j), load(c, j)) });
    }
    std::array::from_fn(|l| crate::base::vector::mul_add(a[l], b[l], c[l]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Awkward operands: signed zeros, subnormals, infinities, NaN, values
    /// whose products round, and a product that overflows.
    const VALUES: [f64; 12] = [
        0.0,
        -0.0,
        1.0,
        -2.5,
        0.1,
        1.0 / 3.0,
        f64::MIN_POSITIVE / 8.0,
        1e300,
        -1e-300,
        f64::INFINITY,
        f64::NAN,
        std::f64::consts::PI,
    ];

    fn lanes<const L: usize>(shift: usize) -> [f64; L] {
        std::array::from_fn(|l| VALUES[(l * 5 + shift) % VALUES.len()])
    }

    /// Every operation on `(a, b, c)` equals its scalar expression bit for
    /// bit.
    fn check_scalar_bits<const L: usize>(a: &[f64; L], b: &[f64; L], c: &[f64; L]) {
        let bits = |x: &[f64; L]| x.map(f64::to_bits);
        let scalar = |f: &dyn Fn(usize) -> f64| bits(&std::array::from_fn(f));
        assert_eq!(bits(&add(a, b)), scalar(&|l| a[l] + b[l]));
        assert_eq!(bits(&sub(a, b)), scalar(&|l| a[l] - b[l]));
        assert_eq!(bits(&mul(a, b)), scalar(&|l| a[l] * b[l]));
        assert_eq!(
            bits(&mul_add(a, b, c)),
            scalar(&|l| crate::base::vector::mul_add(a[l], b[l], c[l]))
        );
    }

    /// The awkward operands in every lane position, for `L` lanes (`L = 4,
    /// 8`: packed; `L = 3`: the plain loops).
    fn check<const L: usize>() {
        for shift in 0..VALUES.len() {
            let (a, b, c) = (lanes(shift), lanes(shift + 1), lanes::<L>(shift + 7));
            check_scalar_bits(&a, &b, &c);
        }
    }

    #[test]
    fn lane_operations_are_the_scalar_operations_bit_for_bit() {
        check::<3>();
        check::<4>();
        check::<8>();
        assert!(!packed::<3>());
        #[cfg(all(target_arch = "x86_64", target_feature = "avx", target_feature = "fma"))]
        assert!(packed::<4>() && packed::<8>());
    }

    #[test]
    fn random_operands_give_the_scalar_bits() {
        // random bit patterns: every exponent, sign and mantissa, NaNs
        // with payloads and infinities included
        fn random<const L: usize>(seed: u64) {
            let mut r = crate::base::random::SplitMix64::new(seed);
            let mut draw = || -> [f64; L] { std::array::from_fn(|_| f64::from_bits(r.next_u64())) };
            for _ in 0..2000 {
                let (a, b, c) = (draw(), draw(), draw());
                check_scalar_bits(&a, &b, &c);
            }
        }
        random::<4>(1);
        random::<8>(2);
        random::<5>(3);
    }

    #[test]
    fn a_fused_multiply_add_rounds_once() {
        // (1 + 2⁻³⁰)² − 1 = 2⁻²⁹ + 2⁻⁶⁰: the unfused product loses 2⁻⁶⁰
        let a = [1.0 + 2f64.powi(-30); 4];
        let r = mul_add(&a, &a, &[-1.0; 4]);
        #[cfg(any(target_feature = "fma", target_arch = "aarch64"))]
        assert_eq!(r, [2f64.powi(-29) + 2f64.powi(-60); 4]);
        #[cfg(not(any(target_feature = "fma", target_arch = "aarch64")))]
        assert_eq!(r, [2f64.powi(-29); 4]);
    }
}
