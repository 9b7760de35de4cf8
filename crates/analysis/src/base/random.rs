//! A tiny deterministic random generator: the same numbers on every
//! platform, so seeded computations (random tangent bases, property tests)
//! reproduce exactly.
//!
//! # Method
//! SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom
//! number generators", OOPSLA): a Weyl sequence with step
//! `0x9E3779B97F4A7C15` through a 64-bit finaliser. Not for cryptography.

/// The SplitMix64 generator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    #[allow(clippy::should_implement_trait)] // not an Iterator: it never ends
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in the open interval `(0, 1)` (53 random bits,
    /// centred in its cell, so never exactly 0 or 1).
    pub fn next_open01(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A uniform number in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// The `M × M` identity.
pub fn identity<const M: usize>() -> [[f64; M]; M] {
    std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))))
}

/// A seeded random orthonormal `M × M` matrix (its columns): Gaussian
/// entries by Box–Muller from [`SplitMix64`], orthonormalised by modified
/// Gram–Schmidt ([`qr_mgs`](crate::qr_mgs)); the identity in the
/// (probability-zero) case of a singular draw. Deterministic for a seed.
pub fn random_orthonormal<const M: usize>(seed: u64) -> [[f64; M]; M] {
    let mut rng = SplitMix64::new(seed);
    let mut a = [[0.0; M]; M];
    for row in a.iter_mut() {
        for v in row.iter_mut() {
            let (u1, u2) = (rng.next_open01(), rng.next_open01());
            // cos of an angle in [0, 2π): only + − × / and sqrt/ln/cos, whose
            // results are correctly rounded or near enough that the basis is
            // orthonormal to rounding on every platform; exact bitwise
            // equality across platforms is not needed.
            *v = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        }
    }
    crate::base::qr::qr_mgs(&a).map_or_else(identity, |(q, _)| q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_basis_is_orthonormal_and_seeded() {
        let b: [[f64; 5]; 5] = random_orthonormal(7);
        for i in 0..5 {
            for j in 0..5 {
                let d: f64 = (0..5).map(|r| b[r][i] * b[r][j]).sum();
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((d - e).abs() < 1e-14, "({i},{j}): {d}");
            }
        }
        let c: [[f64; 5]; 5] = random_orthonormal(7);
        assert_eq!(b, c);
        let d: [[f64; 5]; 5] = random_orthonormal(8);
        assert_ne!(b, d);
        let id: [[f64; 3]; 3] = identity();
        assert_eq!(id, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    }

    #[test]
    fn reference_values() {
        // first outputs for seed 0 of the reference implementation
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        let x = SplitMix64::new(7).next_open01();
        assert!(x > 0.0 && x < 1.0);
    }
}
