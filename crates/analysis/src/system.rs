//! The capability every algorithm in this crate is generic over: an
//! `N`-dimensional, possibly time-dependent ODE `dx/dt = f(t, x)`.

/// An `N`-dimensional ordinary differential equation `dx/dt = f(t, x)` with
/// its Jacobian `J(t, x) = ∂f/∂x`.
///
/// Two methods are required (`rhs`, `jacobian`); the rest have correct
/// defaults and exist so that a structured or forced system can be made fast
/// without changing any algorithm:
///
/// * [`tangent`](OdeSystem::tangent): the tangent map `v ↦ J(t, x) v`. The
///   default multiplies by the dense Jacobian; a system whose Jacobian has
///   unit rows (second-order systems written in first-order form) can do
///   far less work.
/// * [`time_derivative`](OdeSystem::time_derivative): `∂f/∂t`, used by the
///   autonomous extension of forced systems. The default is a central
///   difference in `t`.
/// * [`harmonic_forcing`](OdeSystem::harmonic_forcing) and
///   [`rhs_at_phase`](OdeSystem::rhs_at_phase): a system whose time
///   dependence is only through `sin(ωt)` and `cos(ωt)` may declare `ω`.
///   Fixed-step integrators then advance `(sin ωt, cos ωt)` by an exact
///   rotation instead of calling `sin` at every stage (re-synchronised with
///   `sin_cos` every few hundred steps, so no drift accumulates).
///
/// # Example: the Lorenz system
///
/// ```
/// use analysis::OdeSystem;
///
/// struct Lorenz { sigma: f64, rho: f64, beta: f64 }
///
/// impl OdeSystem<3> for Lorenz {
///     fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
///         let [x, y, z] = *x;
///         [self.sigma * (y - x), x * (self.rho - z) - y, x * y - self.beta * z]
///     }
///     fn jacobian(&self, _t: f64, x: &[f64; 3]) -> [[f64; 3]; 3] {
///         let [x, y, z] = *x;
///         [[-self.sigma, self.sigma, 0.0], [self.rho - z, -1.0, -x], [y, x, -self.beta]]
///     }
/// }
///
/// let lorenz = Lorenz { sigma: 10.0, rho: 28.0, beta: 8.0 / 3.0 };
/// let run = analysis::rk4(&lorenz, 0.0, [1.0, 1.0, 1.0], 10.0, &analysis::Rk4Options::default()).unwrap();
/// assert!(run.outcome.is_completed());
/// ```
pub trait OdeSystem<const N: usize> {
    /// The right-hand side `f(t, x)`.
    fn rhs(&self, t: f64, x: &[f64; N]) -> [f64; N];

    /// The Jacobian `J[i][j] = ∂f_i/∂x_j` at `(t, x)`, row-major.
    fn jacobian(&self, t: f64, x: &[f64; N]) -> [[f64; N]; N];

    /// The tangent map `J(t, x) v`. Default: dense product with
    /// [`jacobian`](OdeSystem::jacobian).
    #[inline]
    fn tangent(&self, t: f64, x: &[f64; N], v: &[f64; N]) -> [f64; N] {
        crate::vector::mat_vec(&self.jacobian(t, x), v)
    }

    /// `∂f/∂t` at `(t, x)`. Default: central difference with step
    /// `1e-6 (1 + |t|)`; zero for autonomous systems up to rounding.
    fn time_derivative(&self, t: f64, x: &[f64; N]) -> [f64; N] {
        let h = 1e-6 * (1.0 + t.abs());
        let fp = self.rhs(t + h, x);
        let fm = self.rhs(t - h, x);
        std::array::from_fn(|i| (fp[i] - fm[i]) / (2.0 * h))
    }

    /// `Some(ω)` if `f` depends on `t` only through `sin(ωt)` and `cos(ωt)`,
    /// in which case [`rhs_at_phase`](OdeSystem::rhs_at_phase) must agree
    /// with [`rhs`](OdeSystem::rhs). Default: `None`.
    #[inline]
    fn harmonic_forcing(&self) -> Option<f64> {
        None
    }

    /// `f(t, x)` given `sin_cos = (sin ωt, cos ωt)` for the `ω` of
    /// [`harmonic_forcing`](OdeSystem::harmonic_forcing). Default: ignores
    /// `sin_cos` and calls [`rhs`](OdeSystem::rhs).
    #[inline]
    fn rhs_at_phase(&self, t: f64, sin_cos: (f64, f64), x: &[f64; N]) -> [f64; N] {
        let _ = sin_cos;
        self.rhs(t, x)
    }
}

impl<S: OdeSystem<N> + ?Sized, const N: usize> OdeSystem<N> for &S {
    #[inline]
    fn rhs(&self, t: f64, x: &[f64; N]) -> [f64; N] {
        (**self).rhs(t, x)
    }
    #[inline]
    fn jacobian(&self, t: f64, x: &[f64; N]) -> [[f64; N]; N] {
        (**self).jacobian(t, x)
    }
    #[inline]
    fn tangent(&self, t: f64, x: &[f64; N], v: &[f64; N]) -> [f64; N] {
        (**self).tangent(t, x, v)
    }
    fn time_derivative(&self, t: f64, x: &[f64; N]) -> [f64; N] {
        (**self).time_derivative(t, x)
    }
    #[inline]
    fn harmonic_forcing(&self) -> Option<f64> {
        (**self).harmonic_forcing()
    }
    #[inline]
    fn rhs_at_phase(&self, t: f64, sin_cos: (f64, f64), x: &[f64; N]) -> [f64; N] {
        (**self).rhs_at_phase(t, sin_cos, x)
    }
}
