//! Central finite differences: the reference every hand-written Jacobian is
//! checked against, and [`FiniteDifference`], the adapter that gives a
//! Jacobian and `∂f/∂t` to a system that writes only its right-hand side.

use crate::system::traits::{Jacobian, OdeSystem, TimeDerivative};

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

/// A system whose Jacobian and `∂f/∂t` are central differences of its
/// right-hand side: every algorithm of this crate for a user who writes
/// only `rhs`.
///
/// # Method
/// `J[i][j] ≈ (f_i(x + h_j e_j) − f_i(x − h_j e_j)) / 2h_j` with
/// `h_j = rel_step · max(1, |x_j|)` ([`jacobian_fd`]):
/// truncation error `O(h²)`, about `1e-10` relative at the default
/// `rel_step = 1e-5`. Each Jacobian costs `2N` calls of `rhs`, so a
/// spectrum is several times slower than with a hand-written Jacobian.
///
/// ```
/// use analysis::{FiniteDifference, Jacobian, OdeSystem};
///
/// struct Pendulum;
/// impl OdeSystem<2> for Pendulum {
///     fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] { [x[1], -x[0].sin()] }
/// }
/// let j = FiniteDifference::new(Pendulum).jacobian(0.0, &[0.0, 0.0]);
/// assert!((j[1][0] + 1.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiniteDifference<S> {
    /// The wrapped system.
    pub system: S,
    /// Relative step of the differences. Default `1e-5`.
    pub rel_step: f64,
}

impl<S> FiniteDifference<S> {
    /// Wrap `system` with the default relative step `1e-5`.
    pub fn new(system: S) -> Self {
        Self {
            system,
            rel_step: 1e-5,
        }
    }
}

impl<S: OdeSystem<N>, const N: usize> OdeSystem<N> for FiniteDifference<S> {
    #[inline]
    fn rhs(&self, t: f64, x: &[f64; N]) -> [f64; N] {
        self.system.rhs(t, x)
    }
    #[inline]
    fn forcing_period(&self) -> Option<f64> {
        self.system.forcing_period()
    }
    #[inline]
    fn half_period_symmetry(&self) -> Option<[f64; N]> {
        self.system.half_period_symmetry()
    }
    #[inline]
    fn angle_coordinates(&self) -> &[(usize, f64)] {
        self.system.angle_coordinates()
    }
    #[inline]
    fn sin_cos_omega(&self) -> Option<f64> {
        self.system.sin_cos_omega()
    }
    #[inline]
    fn rhs_at_phase(&self, t: f64, sin_cos: (f64, f64), x: &[f64; N]) -> [f64; N] {
        self.system.rhs_at_phase(t, sin_cos, x)
    }
}

impl<S: OdeSystem<N>, const N: usize> Jacobian<N> for FiniteDifference<S> {
    fn jacobian(&self, t: f64, x: &[f64; N]) -> [[f64; N]; N] {
        jacobian_fd(&self.system, t, x, self.rel_step)
    }
}

impl<S: OdeSystem<N>, const N: usize> TimeDerivative<N> for FiniteDifference<S> {}
