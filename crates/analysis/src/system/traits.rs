//! The capabilities algorithms are generic over, one trait each: an
//! `N`-dimensional, possibly time-dependent ODE `dx/dt = f(t, x)`
//! ([`OdeSystem`], only the right-hand side is required), its Jacobian and
//! tangent map ([`Jacobian`]), its explicit time derivative
//! ([`TimeDerivative`]). The finite-difference adapter
//! [`FiniteDifference`](crate::FiniteDifference) gives the last two to a
//! system that writes neither.
//!
//! An algorithm asks, by its trait bounds, for exactly what it uses:
//! integrating ([`rk4`](crate::rk4()), [`dopri5`](crate::dopri5())) and orbit
//! diagrams need only [`OdeSystem`]; equilibria, eigenvalues and Lyapunov
//! spectra need [`Jacobian`]; the spectrum of the autonomous extension of a
//! forced system also needs [`TimeDerivative`].

/// An `N`-dimensional ordinary differential equation `dx/dt = f(t, x)`.
///
/// Only [`rhs`](OdeSystem::rhs) is required. Two groups of optional
/// methods have correct defaults:
///
/// * **Semantics.** [`forcing_period`](OdeSystem::forcing_period): `Some(T)`
///   if the system is periodically forced with period `T` (it decides
///   stroboscopic sections, period labels and phase-continuous restarts).
///   Default `None` (autonomous, or no period to speak of).
///   [`half_period_symmetry`](OdeSystem::half_period_symmetry) and
///   [`angle_coordinates`](OdeSystem::angle_coordinates) declare a
///   symmetry and the angles of a cylinder. Default none.
/// * **Speed only.** [`sin_cos_omega`](OdeSystem::sin_cos_omega) and
///   [`rhs_at_phase`](OdeSystem::rhs_at_phase): a system whose time
///   dependence is only through `sin(ωt)` and `cos(ωt)` may declare `ω`.
///   Fixed-step integrators then advance `(sin ωt, cos ωt)` by an exact
///   rotation instead of calling `sin` at every stage (re-synchronised with
///   `sin_cos` every few hundred steps, so no drift accumulates). Leaving
///   it out changes results only at the level of rounding, never a period,
///   a section or a label.
///
/// # Example: the Lorenz system
///
/// ```
/// use analysis::{rk4, OdeSystem, Rk4Options};
///
/// struct Lorenz { sigma: f64, rho: f64, beta: f64 }
///
/// impl OdeSystem<3> for Lorenz {
///     fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
///         let [x, y, z] = *x;
///         [self.sigma * (y - x), x * (self.rho - z) - y, x * y - self.beta * z]
///     }
/// }
///
/// let lorenz = Lorenz { sigma: 10.0, rho: 28.0, beta: 8.0 / 3.0 };
/// let opts = Rk4Options { duration: 10.0, ..Default::default() };
/// let run = rk4(&lorenz, 0.0, [1.0, 1.0, 1.0], &opts).unwrap();
/// assert!(run.outcome.is_completed());
/// ```
pub trait OdeSystem<const N: usize> {
    /// The right-hand side `f(t, x)`.
    fn rhs(&self, t: f64, x: &[f64; N]) -> [f64; N];

    /// `Some(T)` if `f(t + T, x) = f(t, x)` for all `t, x` and the system is
    /// meant to be studied through its stroboscopic map at period `T`.
    /// Default `None`.
    #[inline]
    fn forcing_period(&self) -> Option<f64> {
        None
    }

    /// `Some(s)` if the forced system has the spatio-temporal symmetry
    /// `f(S x, t + T/2) = S f(x, t)` with `S = diag(s)` (each `s_i = ±1`)
    /// and `T` the [`forcing_period`](OdeSystem::forcing_period): e.g. an
    /// odd restoring force under `cos ωt` forcing, `S = −I`. A periodic
    /// orbit is then symmetric if `S x(t + T/2) = x(t)` along it, and a
    /// branch point of a symmetric orbit is a symmetry-breaking pitchfork
    /// ([`crate::periodic::symmetry`]). A declaration, not checked. Default
    /// `None`.
    #[inline]
    fn half_period_symmetry(&self) -> Option<[f64; N]> {
        None
    }

    /// The coordinates that are angles, with their periods: `(i, L)` if
    /// `f(t, x + L e_i) = f(t, x)` for all `t, x` and `x_i` is meant modulo
    /// `L` (a pendulum's angle, `L = 2π`). The state space is then a
    /// cylinder: a periodic orbit may close only after whole turns
    /// ([`Winding`](crate::Winding), [`crate::periodic::winding`]), and the
    /// symmetry test compares these coordinates modulo `L`. A declaration,
    /// not checked. Default none.
    #[inline]
    fn angle_coordinates(&self) -> &[(usize, f64)] {
        &[]
    }

    /// `Some(ω)` if `f` depends on `t` only through `sin(ωt)` and `cos(ωt)`,
    /// in which case [`rhs_at_phase`](OdeSystem::rhs_at_phase) must agree
    /// with [`rhs`](OdeSystem::rhs). A speed hook only. Default `None`.
    #[inline]
    fn sin_cos_omega(&self) -> Option<f64> {
        None
    }

    /// `f(t, x)` given `sin_cos = (sin ωt, cos ωt)` for the `ω` of
    /// [`sin_cos_omega`](OdeSystem::sin_cos_omega). Default: ignores
    /// `sin_cos` and calls [`rhs`](OdeSystem::rhs).
    #[inline]
    fn rhs_at_phase(&self, t: f64, sin_cos: (f64, f64), x: &[f64; N]) -> [f64; N] {
        let _ = sin_cos;
        self.rhs(t, x)
    }
}

/// A system with its Jacobian `J(t, x) = ∂f/∂x` (and so its tangent map).
///
/// Write it by hand and check it with [`jacobian_error`](crate::jacobian_error),
/// or wrap the system in [`FiniteDifference`](crate::FiniteDifference).
pub trait Jacobian<const N: usize>: OdeSystem<N> {
    /// The Jacobian `J[i][j] = ∂f_i/∂x_j` at `(t, x)`, row-major.
    fn jacobian(&self, t: f64, x: &[f64; N]) -> [[f64; N]; N];

    /// The tangent map `J(t, x) v`. Default: dense product with
    /// [`jacobian`](Jacobian::jacobian); a system whose Jacobian has unit
    /// rows (second-order systems in first-order form) can do far less work.
    #[inline]
    fn tangent(&self, t: f64, x: &[f64; N], v: &[f64; N]) -> [f64; N] {
        crate::base::vector::mat_vec(&self.jacobian(t, x), v)
    }
}

/// A system with its explicit time derivative `∂f/∂t`, used by the
/// autonomous extension of a forced system
/// ([`lyapunov_spectrum_extended`](crate::lyapunov_spectrum_extended)).
///
/// The default is a central difference, so `impl TimeDerivative<N> for S {}`
/// is enough when no closed form is at hand.
pub trait TimeDerivative<const N: usize>: OdeSystem<N> {
    /// `∂f/∂t` at `(t, x)`. Default: central difference with step
    /// `1e-6 (1 + |t|)`; zero for autonomous systems up to rounding.
    fn time_derivative(&self, t: f64, x: &[f64; N]) -> [f64; N] {
        let h = 1e-6 * (1.0 + t.abs());
        let fp = self.rhs(t + h, x);
        let fm = self.rhs(t - h, x);
        std::array::from_fn(|i| (fp[i] - fm[i]) / (2.0 * h))
    }
}

impl<S: OdeSystem<N> + ?Sized, const N: usize> OdeSystem<N> for &S {
    #[inline]
    fn rhs(&self, t: f64, x: &[f64; N]) -> [f64; N] {
        (**self).rhs(t, x)
    }
    #[inline]
    fn forcing_period(&self) -> Option<f64> {
        (**self).forcing_period()
    }
    #[inline]
    fn half_period_symmetry(&self) -> Option<[f64; N]> {
        (**self).half_period_symmetry()
    }
    #[inline]
    fn angle_coordinates(&self) -> &[(usize, f64)] {
        (**self).angle_coordinates()
    }
    #[inline]
    fn sin_cos_omega(&self) -> Option<f64> {
        (**self).sin_cos_omega()
    }
    #[inline]
    fn rhs_at_phase(&self, t: f64, sin_cos: (f64, f64), x: &[f64; N]) -> [f64; N] {
        (**self).rhs_at_phase(t, sin_cos, x)
    }
}

impl<S: Jacobian<N> + ?Sized, const N: usize> Jacobian<N> for &S {
    #[inline]
    fn jacobian(&self, t: f64, x: &[f64; N]) -> [[f64; N]; N] {
        (**self).jacobian(t, x)
    }
    #[inline]
    fn tangent(&self, t: f64, x: &[f64; N], v: &[f64; N]) -> [f64; N] {
        (**self).tangent(t, x, v)
    }
}

impl<S: TimeDerivative<N> + ?Sized, const N: usize> TimeDerivative<N> for &S {
    #[inline]
    fn time_derivative(&self, t: f64, x: &[f64; N]) -> [f64; N] {
        (**self).time_derivative(t, x)
    }
}
