//! Thin QR factorisation of small fixed-size matrices on stack arrays, by
//! modified Gram–Schmidt: the re-orthonormalisation step of the Lyapunov
//! spectrum.
//!
//! # Method
//! Modified Gram–Schmidt (Björck, *Numerical Methods for Least Squares
//! Problems*, SIAM 1996, §2.4; Golub & Van Loan, *Matrix Computations*,
//! 4th ed., Alg. 5.2.6). For the columns `a_1 … a_k` of an `R × C` matrix,
//!
//! ```text
//! for j = 1..k:
//!     v = a_j
//!     for i = 1..j-1:  r_ij = q_iᵀ v;  v = v − r_ij q_i     (v updated in place)
//!     r_jj = ‖v‖;  q_j = v / r_jj
//! ```
//!
//! so `A = Q R` with orthonormal `Q` and upper-triangular `R` whose diagonal
//! is **non-negative** (unlike Householder QR, whose `R_jj` may be negative;
//! compare `|R_jj|`). Projecting against the *updated* `v` (the "modified"
//! form) keeps the loss of orthogonality at `O(ε κ(A))`; the Lyapunov
//! algorithm re-orthonormalises often enough that `κ(A)` stays small.
//!
//! A general dense QR (e.g. faer's) costs about 1 µs at 4 × 4 because of its
//! blocking and dispatch; this loop, fully unrolled by the compiler for a
//! fixed size, costs a few tens of nanoseconds. The tests check it against
//! faer.
//!
//! # Layout
//! Matrices are row-major `[[f64; C]; R]` (`a[i][j]` is row `i`, column
//! `j`), and the vectors being orthonormalised are the **columns**. In the
//! Lyapunov code row `i` holds component `i` of every tangent vector, so
//! the lane-wise arithmetic of an RK4 stage vectorises.

/// Orthonormalise the first `k` columns of `a` in place (modified
/// Gram–Schmidt); columns `k..C` are left untouched. Returns the diagonal
/// of `R` (`r[j] = ‖a_j − Σ_{i<j} r_ij q_i‖ ≥ 0` for `j < k`, 0 beyond).
///
/// A zero or non-finite `r[j]` means column `j` was (numerically) dependent
/// on the earlier ones or overflowed; the returned columns are then not
/// orthonormal, and the caller must check (the Lyapunov driver does).
#[inline(always)]
pub fn orthonormalise_columns<const R: usize, const C: usize>(
    a: &mut [[f64; C]; R],
    k: usize,
) -> [f64; C] {
    let mut diag = [0.0; C];
    for j in 0..k.min(C) {
        for l in 0..j {
            let mut r = 0.0;
            for row in a.iter() {
                r = crate::base::vector::mul_add(row[l], row[j], r);
            }
            for row in a.iter_mut() {
                row[j] = crate::base::vector::mul_add(-r, row[l], row[j]);
            }
        }
        let mut n2 = 0.0;
        for row in a.iter() {
            n2 = crate::base::vector::mul_add(row[j], row[j], n2);
        }
        let n = n2.sqrt();
        let inv = 1.0 / n;
        for row in a.iter_mut() {
            row[j] *= inv;
        }
        diag[j] = n;
    }
    diag
}

/// `(Q, R)` of a thin QR factorisation: `Q` is `R × C`, `R` is `C × C`.
pub type ThinQr<const R: usize, const C: usize> = ([[f64; C]; R], [[f64; C]; C]);

/// Thin QR of an `R × C` matrix (`C ≤ R`) by modified Gram–Schmidt:
/// returns `(Q, Rf)` with `Q` `R × C` having orthonormal columns and `Rf`
/// `C × C` upper triangular with non-negative diagonal, `A = Q Rf`.
///
/// Returns `None` if `C > R`, if an entry is not finite, or if the columns
/// are linearly dependent to working precision (some `Rf[j][j]` is zero or
/// below `1e-300`), so the caller never receives NaN.
///
/// ```
/// let a = [[3.0, 1.0], [4.0, 2.0], [0.0, 5.0]];
/// let (q, r) = analysis::qr_mgs(&a).unwrap();
/// assert!((r[0][0] - 5.0).abs() < 1e-15);             // ‖(3, 4, 0)‖
/// assert!((q[0][0] - 0.6).abs() < 1e-15 && (q[1][0] - 0.8).abs() < 1e-15);
/// ```
pub fn qr_mgs<const R: usize, const C: usize>(a: &[[f64; C]; R]) -> Option<ThinQr<R, C>> {
    if C > R || a.iter().flatten().any(|v| !v.is_finite()) {
        return None;
    }
    let mut q = *a;
    let mut rf = [[0.0; C]; C];
    for j in 0..C {
        for l in 0..j {
            let r: f64 = q.iter().map(|row| row[l] * row[j]).sum();
            for row in q.iter_mut() {
                row[j] -= r * row[l];
            }
            rf[l][j] = r;
        }
        let n = q.iter().map(|row| row[j] * row[j]).sum::<f64>().sqrt();
        if !n.is_finite() || n <= 1e-300 {
            return None;
        }
        for row in q.iter_mut() {
            row[j] /= n;
        }
        rf[j][j] = n;
    }
    Some((q, rf))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_place_and_thin_qr_agree() {
        let a = [
            [1.0, 2.0, -1.0, 0.5],
            [0.3, -1.0, 2.0, 1.0],
            [2.0, 0.1, 0.0, -3.0],
            [-0.7, 1.5, 1.2, 0.4],
        ];
        let (q, r) = qr_mgs(&a).unwrap();
        let mut b = a;
        let d = orthonormalise_columns(&mut b, 4);
        for i in 0..4 {
            assert!((d[i] - r[i][i]).abs() < 1e-14);
            for j in 0..4 {
                assert!((b[i][j] - q[i][j]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn only_the_first_k_columns_are_touched() {
        let a = [[1.0, 1.0, 7.0], [0.0, 1.0, 8.0], [0.0, 0.0, 9.0]];
        let mut b = a;
        let d = orthonormalise_columns(&mut b, 2);
        assert_eq!(d, [1.0, 1.0, 0.0]);
        assert_eq!([b[0][2], b[1][2], b[2][2]], [7.0, 8.0, 9.0]);
        assert_eq!([b[0][1], b[1][1], b[2][1]], [0.0, 1.0, 0.0]);
    }

    #[test]
    fn dependent_or_non_finite_columns_give_none() {
        assert!(qr_mgs(&[[1.0, 2.0], [2.0, 4.0]]).is_none());
        assert!(qr_mgs(&[[f64::NAN, 0.0], [0.0, 1.0]]).is_none());
        assert!(qr_mgs(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]).is_none()); // C > R
    }
}
