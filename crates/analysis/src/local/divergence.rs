//! Divergence of the vector field: the local rate of phase-space volume
//! change.

use crate::system::traits::Jacobian;

/// `∇·f(t, x) = tr J(t, x) = Σ ∂f_i/∂x_i`. Negative everywhere means the
/// flow contracts volumes (dissipative); the sum of the Lyapunov exponents
/// equals the time average of this along a trajectory.
pub fn divergence<S: Jacobian<N> + ?Sized, const N: usize>(sys: &S, t: f64, x: &[f64; N]) -> f64 {
    let j = sys.jacobian(t, x);
    (0..N).map(|i| j[i][i]).sum()
}
