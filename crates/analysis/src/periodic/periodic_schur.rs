//! Floquet multipliers from the `k` one-period matrices of an orbit
//! without forming their product: the eigenvalues of `A_k ⋯ A_2 A_1`
//! accurate to rounding relative to each multiplier's own size, even when
//! the multipliers span many decades (a long or strongly unstable orbit,
//! where the explicit product's small multipliers drown in `ε · max|μ|`).
//!
//! # Method
//! The periodic Schur decomposition (Bojanczyk, Golub & Van Dooren, "The
//! periodic Schur decomposition; algorithms and applications", Proc. SPIE
//! 1770, 1992; Kressner, *Numerical Methods for General and Structured
//! Eigenvalue Problems*, Springer 2005, ch. 3), computed by its simplest
//! algorithm, the unshifted periodic QR iteration, which is orthogonal
//! iteration on the product carried out in factored form (Golub & Van
//! Loan, *Matrix Computations*, 4th ed., §7.3.2 for orthogonal iteration):
//!
//! ```text
//! Q_0 = I;  one cycle:  A_i Q_{i−1} = Q_i R_i  (Householder QR, i = 1..k)
//! so  Q_0ᵀ (A_k ⋯ A_1) Q_0 = (Q_0ᵀ Q_k) R_k ⋯ R_1 = Z T,   Q_0 ← Q_k.
//! ```
//!
//! `T` is upper triangular and is never formed: its diagonal blocks are
//! the products of the diagonal blocks of the `R_i`, each accumulated with
//! a running scale (`log` of the moduli kept apart), and a diagonal entry
//! is `Π_i R_i[j][j]`. As the cycles go on, `Z` becomes block diagonal
//! (orthogonal iteration separates multipliers of different moduli at the
//! rate `|μ_{j+1} / μ_j|` per cycle; a complex pair stays a rotating
//! `2 × 2` block). A boundary between positions `j` and `j + 1` is
//! accepted when every entry of `Z` below and left of it is at most
//! [`COUPLING_TOL`]; the iteration stops when every block is `1 × 1` or a
//! `2 × 2` that cannot separate (a complex pair, or real multipliers of
//! equal modulus such as `±μ`), or after [`MAX_CYCLES`] cycles. The multipliers are then the
//! eigenvalues of each diagonal block `Z_bb T_bb`: a `1 × 1` block
//! directly (sign and log-modulus summed over the factors), a `2 × 2` one
//! by the quadratic formula, a larger one (multipliers whose moduli are
//! too close to separate within the cycles, so its explicit product is
//! well conditioned) by faer's dense eigenvalues of the scaled product.
//!
//! For `n = 4` this is all that is needed (Lust, "Improved numerical
//! Floquet multipliers", Int. J. Bifurcation and Chaos 11, 2001, uses the
//! shifted form for large `n`). The tests check it against exact products
//! spanning 20 decades and against the explicit product's eigenvalues where
//! that is well conditioned.

use faer::Mat;

use crate::local::eigen::{Complex, EigenError, sort_by_modulus};
use crate::periodic::monodromy::{identity, mat_mul};

/// Largest entry of `Z` allowed across a block boundary.
pub const COUPLING_TOL: f64 = 1e-14;

/// Most cycles of the periodic QR iteration.
pub const MAX_CYCLES: usize = 200;

/// The multipliers of the product `A_k ⋯ A_1` of `segments` (`A_1` first),
/// by decreasing modulus, ties by increasing argument, conjugate pairs
/// exact (see the module docs). An empty list is the identity's.
///
/// # Errors
/// [`EigenError::NonFinite`] if an entry of a factor is not finite (the
/// row and column of the first, in the first such factor);
/// [`EigenError::NoConvergence`] if faer fails on a block.
pub fn product_multipliers<const N: usize>(
    segments: &[[[f64; N]; N]],
) -> Result<Vec<Complex>, EigenError> {
    for a in segments {
        for (row, r) in a.iter().enumerate() {
            if let Some(col) = r.iter().position(|v| !v.is_finite()) {
                return Err(EigenError::NonFinite { row, col });
            }
        }
    }
    let mut q = identity::<N>();
    let mut rs: Vec<[[f64; N]; N]> = Vec::with_capacity(segments.len());
    let mut z = identity::<N>();
    for _ in 0..MAX_CYCLES {
        let q0 = q;
        rs.clear();
        for a in segments {
            let (qi, ri) = householder_qr(&mat_mul(a, &q));
            q = qi;
            rs.push(ri);
        }
        z = mat_mul(&transpose(&q0), &q);
        if settled(&z, &rs)? {
            break;
        }
    }
    let mut mu = Vec::with_capacity(N);
    for (start, len) in blocks(&z) {
        block_eigenvalues(&z, &rs, start, len, &mut mu)?;
    }
    sort_by_modulus(&mut mu);
    Ok(mu)
}

/// Whether the iteration may stop: every block is `1 × 1`, or a `2 × 2`
/// whose multipliers orthogonal iteration cannot separate (a complex pair,
/// or real ones of moduli within `10⁻⁸` relative, as `±μ`).
fn settled<const N: usize>(z: &[[f64; N]; N], rs: &[[[f64; N]; N]]) -> Result<bool, EigenError> {
    for (start, len) in blocks(z) {
        match len {
            1 => {}
            2 => {
                let mut mu = Vec::with_capacity(2);
                block_eigenvalues(z, rs, start, len, &mut mu)?;
                let (a, b) = (mu[0], mu[1]);
                let complex = a.im != 0.0;
                let (ma, mb) = (a.abs(), b.abs());
                if !complex && (ma - mb).abs() > 1e-8 * ma.max(mb) {
                    return Ok(false);
                }
            }
            _ => return Ok(false),
        }
    }
    Ok(true)
}

/// The diagonal blocks of `z` as `(start, length)`: a boundary after
/// position `j` where every `|z[i][c]|`, `i > j ≥ c`, is at most
/// [`COUPLING_TOL`].
fn blocks<const N: usize>(z: &[[f64; N]; N]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for j in 0..N {
        let cut = j + 1 == N || (j + 1..N).all(|i| (0..=j).all(|c| z[i][c].abs() <= COUPLING_TOL));
        if cut {
            out.push((start, j + 1 - start));
            start = j + 1;
        }
    }
    out
}

/// The eigenvalues of the diagonal block `Z_bb · Π R_i,bb` at `start`,
/// `len` (the product scaled as it is accumulated), pushed onto `mu`.
fn block_eigenvalues<const N: usize>(
    z: &[[f64; N]; N],
    rs: &[[[f64; N]; N]],
    start: usize,
    len: usize,
    mu: &mut Vec<Complex>,
) -> Result<(), EigenError> {
    let sub = |a: &[[f64; N]; N]| -> Vec<Vec<f64>> {
        (0..len)
            .map(|i| (0..len).map(|j| a[start + i][start + j]).collect())
            .collect()
    };
    if len == 1 {
        // sign and log-modulus, so a product far beyond 1e±308 in its
        // partial products is still exact to rounding
        let (mut sign, mut log) = (z[start][start].signum(), z[start][start].abs().ln());
        for r in rs {
            let d = r[start][start];
            sign *= d.signum();
            log += d.abs().ln();
        }
        mu.push(Complex::new(sign * log.exp(), 0.0));
        return Ok(());
    }
    let mut p = identity_dyn(len);
    let mut log_scale = 0.0;
    for r in rs {
        p = mul_dyn(&sub(r), &p);
        let s = p.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        if s > 0.0 && s.is_finite() {
            p.iter_mut().flatten().for_each(|v| *v /= s);
            log_scale += s.ln();
        }
    }
    let b = mul_dyn(&sub(z), &p);
    let scale = log_scale.exp();
    if len == 2 {
        let (tr, det) = (b[0][0] + b[1][1], b[0][0] * b[1][1] - b[0][1] * b[1][0]);
        let disc = 0.25 * tr * tr - det;
        if disc >= 0.0 {
            // the larger root first, the smaller from the product (no
            // cancellation)
            let r1 = 0.5 * tr + disc.sqrt().copysign(tr);
            let r2 = if r1 != 0.0 { det / r1 } else { 0.0 };
            mu.push(Complex::new(r1 * scale, 0.0));
            mu.push(Complex::new(r2 * scale, 0.0));
        } else {
            let (re, im) = (0.5 * tr * scale, (-disc).sqrt() * scale);
            mu.push(Complex::new(re, im));
            mu.push(Complex::new(re, -im));
        }
        return Ok(());
    }
    let m = Mat::<f64>::from_fn(len, len, |i, j| b[i][j]);
    let ev = m.eigenvalues().map_err(|_| EigenError::NoConvergence)?;
    mu.extend(ev.iter().map(|e| Complex::new(e.re * scale, e.im * scale)));
    Ok(())
}

/// `a = q r` by Householder reflections: `q` orthogonal, `r` upper
/// triangular (Golub & Van Loan, Alg. 5.2.1). Unlike Gram–Schmidt it keeps
/// `q` orthogonal to rounding however ill-conditioned `a` is.
pub(crate) fn householder_qr<const N: usize>(a: &[[f64; N]; N]) -> ([[f64; N]; N], [[f64; N]; N]) {
    let mut r = *a;
    let mut q = identity::<N>();
    for col in 0..N.saturating_sub(1) {
        let norm = (col..N).map(|i| r[i][col] * r[i][col]).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let alpha = -norm.copysign(r[col][col]);
        let mut v = [0.0; N];
        for i in col..N {
            v[i] = r[i][col];
        }
        v[col] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        // r ← (I − 2 v vᵀ / vᵀv) r,  q ← q (I − 2 v vᵀ / vᵀv)
        #[allow(clippy::needless_range_loop)] // column j of r, rows col..N
        for j in 0..N {
            let s: f64 = (col..N).map(|i| v[i] * r[i][j]).sum::<f64>() * 2.0 / vv;
            for i in col..N {
                r[i][j] -= s * v[i];
            }
        }
        for row in q.iter_mut() {
            let s: f64 = (col..N).map(|i| row[i] * v[i]).sum::<f64>() * 2.0 / vv;
            for i in col..N {
                row[i] -= s * v[i];
            }
        }
        for row in r.iter_mut().skip(col + 1) {
            row[col] = 0.0;
        }
    }
    (q, r)
}

fn identity_dyn(n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect()
}

fn transpose<const N: usize>(a: &[[f64; N]; N]) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

fn mul_dyn(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = a.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (0..n).map(|k| a[i][k] * b[k][j]).sum())
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::local::eigen::eigenvalues;

    /// The explicit product's eigenvalues by decreasing modulus.
    fn floquet_multipliers<const N: usize>(m: &[[f64; N]; N]) -> Result<Vec<Complex>, EigenError> {
        let mut ev = eigenvalues(m)?;
        sort_by_modulus(&mut ev);
        Ok(ev)
    }

    fn rot(a: f64) -> [[f64; 2]; 2] {
        [[a.cos(), -a.sin()], [a.sin(), a.cos()]]
    }

    #[test]
    fn householder_qr_reconstructs_and_is_orthogonal() {
        let a = [[1.0, 2.0, 0.5], [3.0, -1.0, 2.0], [0.0, 4.0, 1.0]];
        let (q, r) = householder_qr(&a);
        let qr = mat_mul(&q, &r);
        let qtq = mat_mul(&transpose(&q), &q);
        for i in 0..3 {
            for j in 0..3 {
                assert!((qr[i][j] - a[i][j]).abs() < 1e-14);
                let id = if i == j { 1.0 } else { 0.0 };
                assert!((qtq[i][j] - id).abs() < 1e-15);
                if i > j {
                    assert_eq!(r[i][j], 0.0);
                }
            }
        }
    }

    /// Factors `S D_i S⁻¹` with a fixed non-normal `S`: the product's
    /// multipliers are exactly the products of the diagonals, 10^±10 here,
    /// where the explicit product keeps the small one only to about
    /// `ε · 10¹⁰` absolutely.
    #[test]
    fn multipliers_spanning_twenty_decades_are_exact_to_rounding() {
        let s = [[1.0, 0.8], [0.3, 1.0]];
        let det = 1.0 - 0.24;
        let s_inv = [[1.0 / det, -0.8 / det], [-0.3 / det, 1.0 / det]];
        let k = 20;
        let seg: Vec<[[f64; 2]; 2]> = (0..k)
            .map(|_| mat_mul(&mat_mul(&s, &[[-10.0, 0.0], [0.0, 0.1]]), &s_inv))
            .collect();
        let mu = product_multipliers(&seg).unwrap();
        assert!((mu[0].re / 1e20 - 1.0).abs() < 1e-12, "{mu:?}");
        assert!((mu[1].re / 1e-20 - 1.0).abs() < 1e-10, "{mu:?}");
        // the explicit product has lost the small one entirely
        let mut prod = [[1.0, 0.0], [0.0, 1.0]];
        for a in &seg {
            prod = mat_mul(a, &prod);
        }
        let explicit = floquet_multipliers(&prod).unwrap();
        assert!((explicit[1].abs() / 1e-20 - 1.0).abs() > 1.0);
    }

    #[test]
    fn a_complex_pair_and_real_multipliers_match_the_explicit_product() {
        // a rotation-scaling block and a real one, conjugated by a fixed
        // orthogonal-free basis: well conditioned, so the explicit product
        // is a reference
        let mut seg = Vec::new();
        for i in 0..5 {
            let r = rot(0.3 + 0.1 * i as f64);
            let a: [[f64; 3]; 3] = [
                [0.9 * r[0][0], 0.9 * r[0][1], 0.2],
                [0.9 * r[1][0], 0.9 * r[1][1], -0.1],
                [0.05, 0.0, 0.5],
            ];
            seg.push(a);
        }
        let mu = product_multipliers(&seg).unwrap();
        let mut prod = identity::<3>();
        for a in &seg {
            prod = mat_mul(a, &prod);
        }
        let ex = floquet_multipliers(&prod).unwrap();
        assert_eq!(mu.len(), 3);
        for (a, b) in mu.iter().zip(&ex) {
            assert!(
                (a.re - b.re).abs() < 1e-13 && (a.im - b.im).abs() < 1e-13,
                "{mu:?} {ex:?}"
            );
        }
        assert!(mu[0].im != 0.0 && mu[0].im == -mu[1].im);
    }

    #[test]
    fn equal_moduli_that_never_separate_use_the_scaled_block() {
        // ±2 and ±i·2 moduli: diag(2, −2) rotated; orthogonal iteration cannot
        // separate equal moduli, the scaled 2 × 2 block does
        let seg = vec![[[0.0, 2.0], [2.0, 0.0]]; 3];
        let mu = product_multipliers(&seg).unwrap();
        // (swap·2)³ = 8 · swap: eigenvalues 8 and −8
        assert_eq!(mu.len(), 2);
        assert!((mu[0].re.abs() - 8.0).abs() < 1e-13 && (mu[1].re.abs() - 8.0).abs() < 1e-13);
        assert!(mu[0].re * mu[1].re < 0.0);
    }

    #[test]
    fn the_identity_and_a_bad_factor() {
        let mu = product_multipliers::<2>(&[]).unwrap();
        assert_eq!(mu, vec![Complex::new(1.0, 0.0); 2]);
        assert_eq!(
            product_multipliers(&[[[1.0, f64::NAN], [0.0, 1.0]]]),
            Err(EigenError::NonFinite { row: 0, col: 1 })
        );
    }
}
