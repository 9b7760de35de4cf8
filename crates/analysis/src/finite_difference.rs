//! Central finite differences: the reference every hand-written Jacobian is
//! checked against.

use crate::system::{Jacobian, OdeSystem};

/// The Jacobian of `sys` at `(t, x)` by central differences,
/// `J[i][j] ≈ (f_i(x + h_j e_j) - f_i(x - h_j e_j)) / 2h_j` with
/// `h_j = rel_step · max(1, |x_j|)`. Truncation error O(h²); `rel_step`
/// around `1e-5` balances it against rounding (error ~1e-10 relative).
pub fn jacobian_fd<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t: f64,
    x: &[f64; N],
    rel_step: f64,
) -> [[f64; N]; N] {
    let mut jac = [[0.0; N]; N];
    for j in 0..N {
        let h = rel_step * x[j].abs().max(1.0);
        let mut xp = *x;
        let mut xm = *x;
        xp[j] += h;
        xm[j] -= h;
        let fp = sys.rhs(t, &xp);
        let fm = sys.rhs(t, &xm);
        for i in 0..N {
            jac[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    jac
}

/// Largest entry-wise difference between the analytic Jacobian and
/// [`jacobian_fd`], scaled by `max(1, |J_ij|)`.
pub fn jacobian_error<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t: f64,
    x: &[f64; N],
) -> f64 {
    let a = sys.jacobian(t, x);
    let n = jacobian_fd(sys, t, x, 1e-5);
    let mut worst: f64 = 0.0;
    for i in 0..N {
        for j in 0..N {
            worst = worst.max((a[i][j] - n[i][j]).abs() / a[i][j].abs().max(1.0));
        }
    }
    worst
}
