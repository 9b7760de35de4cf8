//! The stroboscopic (period) map of a periodically forced system, its
//! derivative (the monodromy matrix) and the integral of the divergence
//! along it: the building block of periodic orbits
//! ([`crate::periodic::periodic_orbit`](mod@crate::periodic::periodic_orbit)) and their continuation
//! ([`crate::periodic::continuation`](mod@crate::periodic::continuation)).
//!
//! # Method
//! For `ẋ = f(t, x)` with `f(t + T, x) = f(t, x)` the stroboscopic map is
//! `P(x) = φ(t0 + T; t0, x)`, the state one forcing period after phase
//! `t0`; `P^k` composes `k` periods. It is computed by classical RK4 on the
//! step grid of the orbit diagrams ([`orbit_grid`](crate::orbit_grid)): a
//! period of `M = ⌈T / dt⌉` steps of `h = T / M`, so that a section point of
//! an orbit diagram is a point of the very same discrete map.
//!
//! The monodromy matrix `DP^k(x)` comes from the variational equations
//! `V̇ = J(t, x(t)) V`, `V(t0) = I`, integrated by RK4 along the four stage
//! states of each state step (as in [`TangentStepper`](crate::TangentStepper)):
//! this tangent propagator is the exact derivative of the RK4 map, so Newton's
//! method on `P^k(x) = x` converges quadratically (Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, §I.14 and §II.6 for the variational equations of a
//! Runge–Kutta method). The Jacobian is evaluated once per stage and used
//! both for `J V` and for its trace.
//!
//! `∫ div f dt = ∫ tr J dt` over the `k` periods is accumulated with the RK4
//! weights `h/6 (1, 2, 2, 1)` on the same stage states. By Liouville's
//! formula `det DP^k = exp(∫ div f dt)` for the exact flow; for the RK4 map
//! the two differ by the method's truncation error (`O(h⁴)` relative), which
//! is what the Liouville check of [`crate::periodic::periodic_orbit`](mod@crate::periodic::periodic_orbit) reports.
//!
//! An escape of the state (checked after every step by
//! [`EscapeBound::step`]) is returned as a typed [`Escape`], never as NaN.
//!
//! # A second integrator
//! With [`StrobeIntegrator::Dopri5`] the same map is computed by adaptive
//! Dormand–Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
//! §II.4), each period ending exactly at `t0 + jT`: the state with
//! [`Dopri5Stepper`], the monodromy matrix with the variational equations
//! in the same error norm ([`Dopri5TangentStepper`]), and `∫ div f dt` by
//! the method's own weights on its stage states. That map is the flow's to
//! within the tolerance, not one discrete map, so its derivative is exact
//! only to that tolerance; it is there so that a periodic orbit or a
//! bifurcation value computed on the RK4 grid can be checked against an
//! integrator of another order ([`crate::evidence::convergence`]).

use crate::base::error::{require_finite, require_positive, AnalysisError};
use crate::base::vector::mul_add;
use crate::integrate::dopri5::{Dopri5Stepper, Dopri5Tolerances};
use crate::integrate::escape::EscapeBound;
use crate::integrate::outcome::{Escape, EscapeReason};
use crate::integrate::rk4::{Grid, Rk4Stepper};
use crate::integrate::stepper::Stepper;
use crate::integrate::tangent::Variational;
use crate::integrate::tangent_dopri5::Dopri5TangentStepper;
use crate::system::traits::{Jacobian, OdeSystem};

/// The integrator of a stroboscopic map.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StrobeIntegrator {
    /// Classical RK4 on the grid of `⌈T / dt⌉` equal steps per period (the
    /// orbit diagrams' grid): the map and its exact derivative.
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with these tolerances, each period
    /// ending exactly at `t0 + jT` (see the module docs).
    Dopri5(Dopri5Tolerances),
}

/// Options of the stroboscopic map ([`StrobeGrid::new`]).
///
/// # Options
/// * `t0` — the phase (time) at which the section is taken. Default `0`.
/// * `dt` — the largest step: a period is divided into `⌈T / dt⌉` equal
///   steps (the grid of [`orbit_grid`](crate::orbit_grid)). Default `0.01`.
/// * `escape` — the escape bound checked after every step. Default
///   [`EscapeBound::default`].
/// * `integrator` — RK4 on the `dt` grid, or DOPRI5 at given tolerances
///   (`dt` then only fixes the grid's steps per period, which the
///   continuation keeps across parameter values). Default
///   [`StrobeIntegrator::Rk4`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrobeOptions {
    /// Phase of the section.
    pub t0: f64,
    /// Largest step.
    pub dt: f64,
    /// When a trajectory counts as escaped.
    pub escape: EscapeBound,
    /// The integrator.
    pub integrator: StrobeIntegrator,
}

impl Default for StrobeOptions {
    fn default() -> Self {
        Self {
            t0: 0.0,
            dt: 0.01,
            escape: EscapeBound::default(),
            integrator: StrobeIntegrator::Rk4,
        }
    }
}

impl StrobeOptions {
    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        require_finite("t0", self.t0)?;
        require_positive("dt", self.dt)?;
        require_positive("escape.max_norm", self.escape.max_norm)?;
        match &self.integrator {
            StrobeIntegrator::Rk4 => Ok(()),
            StrobeIntegrator::Dopri5(tol) => tol.validate(),
        }
    }
}

/// The step grid of a stroboscopic map: `M` steps of `h = T / M` per
/// forcing period `T`, from phase `t0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrobeGrid {
    /// Phase of the section.
    pub t0: f64,
    /// The forcing period `T`.
    pub period: f64,
    /// Steps per period `M`.
    pub steps_per_period: u64,
    /// The step `h = T / M`.
    pub h: f64,
    /// The escape bound.
    pub escape: EscapeBound,
    /// The integrator (with [`StrobeIntegrator::Dopri5`] the grid's `M`
    /// and `h` are not used by the map).
    pub integrator: StrobeIntegrator,
}

impl StrobeGrid {
    /// The grid of `sys` (its [`forcing_period`](OdeSystem::forcing_period))
    /// under `opts`: `M = ⌈T / dt⌉` (with the relative slack `1e-12` of
    /// [`orbit_grid`](crate::orbit_grid), so the two grids are the same).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for bad options, if the system has
    /// no forcing period (`forcing_period`, `"none"`), or if the period is
    /// not finite and positive or needs 2^53 steps or more.
    pub fn new<S: OdeSystem<N> + ?Sized, const N: usize>(
        sys: &S,
        opts: &StrobeOptions,
    ) -> Result<Self, AnalysisError> {
        opts.validate()?;
        let period = forcing_period(sys)?;
        let m = (period / opts.dt * (1.0 - 1e-12)).ceil().max(1.0);
        if m >= 9_007_199_254_740_992.0 {
            return Err(AnalysisError::invalid(
                "dt",
                opts.dt,
                "at most 2^53 steps per period",
            ));
        }
        let m = m as u64;
        Ok(Self {
            t0: opts.t0,
            period,
            steps_per_period: m,
            h: period / m as f64,
            escape: opts.escape,
            integrator: opts.integrator,
        })
    }

    /// The same number of steps per period on another period `T'` (step
    /// `T' / M`): the grid of a nearby parameter value, so that the map is a
    /// smooth function of the parameter (the continuation's finite
    /// differences need that; `⌈T / dt⌉` jumps).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] if `period` is not finite and
    /// positive.
    pub fn with_period(&self, period: f64) -> Result<Self, AnalysisError> {
        require_positive("forcing_period", period)?;
        Ok(Self {
            period,
            h: period / self.steps_per_period as f64,
            ..*self
        })
    }

    /// The same number of steps per period on the forcing period of `sys`.
    ///
    /// # Errors
    /// As [`StrobeGrid::with_period`], and if `sys` has no forcing period.
    pub fn for_system<S: OdeSystem<N> + ?Sized, const N: usize>(
        &self,
        sys: &S,
    ) -> Result<Self, AnalysisError> {
        self.with_period(forcing_period(sys)?)
    }

    /// `t0 + jT`, the time of the `j`-th section point.
    pub fn section_time(&self, j: usize) -> f64 {
        self.t0 + j as f64 * self.period
    }
}

/// The forcing period of `sys`, which must be `Some`, finite and positive.
pub(crate) fn forcing_period<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
) -> Result<f64, AnalysisError> {
    match sys.forcing_period() {
        Some(t) => {
            require_positive("forcing_period", t)?;
            Ok(t)
        }
        None => Err(AnalysisError::invalid(
            "forcing_period",
            "none",
            "Some(T): a periodically forced system",
        )),
    }
}

/// `P^k(x0)` (the state after `k` periods) on `grid`, state only (the
/// arithmetic of [`Rk4Stepper`], bit for bit the state of [`monodromy`]).
/// `k = 0` returns `x0`.
///
/// # Errors
/// The [`Escape`] if the trajectory leaves the bound (or `x0` is already
/// out of it or not finite).
pub fn strobe_map<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    x0: [f64; N],
    k: usize,
) -> Result<[f64; N], Escape<N>> {
    if let Some(e) = grid.escape.check_initial(grid.t0, &x0) {
        return Err(e);
    }
    if let StrobeIntegrator::Dopri5(tol) = grid.integrator {
        let mut st = Dopri5Stepper::new(sys, grid.t0, x0, tol);
        for j in 1..=k {
            let t_end = grid.section_time(j);
            st.stop_at(t_end);
            while st.t() < t_end {
                grid.escape.step(&mut st)?;
            }
        }
        return Ok(*st.state());
    }
    let n = grid.steps_per_period * k as u64;
    let mut st = Rk4Stepper::new(sys, grid.t0, x0, grid.h);
    while st.steps() < n {
        grid.escape.step(&mut st)?;
    }
    Ok(*st.state())
}

/// `P^k` at a point with its derivative: what [`monodromy`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Monodromy<const N: usize> {
    /// `P^k(x0)`.
    pub x: [f64; N],
    /// The monodromy matrix `DP^k(x0)`, row-major: the product of the `k`
    /// one-period matrices along the orbit.
    pub matrix: [[f64; N]; N],
    /// `∫ div f dt` over the `k` periods (RK4 quadrature on the stage
    /// states).
    pub div_integral: f64,
    /// `det DP^k(x0)` as the product of the `k` one-period determinants
    /// (each by Gaussian elimination): accurate to rounding even when
    /// `det` is far below the rounding level of the entries of `matrix`.
    pub det: f64,
    /// The section points `x0, P(x0), …, P^{k−1}(x0)` (`k` of them).
    pub points: Vec<[f64; N]>,
}

/// `P^k(x0)`, the monodromy matrix `DP^k(x0)` and `∫ div f dt` over the `k`
/// periods on `grid` (see the module docs for the method). `k = 0` returns
/// `x0`, the identity, `0` and no points.
///
/// # Errors
/// The [`Escape`] if the trajectory leaves the bound (or `x0` is already
/// out of it or not finite).
pub fn monodromy<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    x0: [f64; N],
    k: usize,
) -> Result<Monodromy<N>, Escape<N>> {
    if let Some(e) = grid.escape.check_initial(grid.t0, &x0) {
        return Err(e);
    }
    if let StrobeIntegrator::Dopri5(tol) = grid.integrator {
        return monodromy_dopri5(sys, grid, x0, k, tol);
    }
    let m = grid.steps_per_period;
    let mut st = MonodromyStepper::new(sys, grid, x0);
    let mut points = Vec::with_capacity(k);
    let mut matrix = identity();
    let mut det = 1.0;
    for _ in 0..k {
        points.push(st.x);
        st.v = identity();
        for _ in 0..m {
            grid.escape.step(&mut st)?;
        }
        det *= determinant(st.v);
        matrix = mat_mul(&st.v, &matrix);
    }
    Ok(Monodromy {
        x: st.x,
        matrix,
        div_integral: st.div,
        det,
        points,
    })
}

/// [`monodromy`] by DOPRI5: the state and the `N` tangent columns in one
/// error norm, the tangent matrix restarted at the identity every period
/// (so `det` is the product of the one-period determinants, as on the RK4
/// grid), `∫ div f dt` by the method's weights.
fn monodromy_dopri5<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    x0: [f64; N],
    k: usize,
    tol: Dopri5Tolerances,
) -> Result<Monodromy<N>, Escape<N>> {
    let mut st =
        Dopri5TangentStepper::<_, N, N>::new(Variational(sys), grid.t0, x0, identity(), N, tol);
    st.track_divergence();
    let mut points = Vec::with_capacity(k);
    let mut matrix = identity();
    let mut det = 1.0;
    for j in 1..=k {
        points.push(*st.state());
        st.set_vectors(identity());
        let t_end = grid.section_time(j);
        st.stop_at(t_end);
        while st.t() < t_end {
            grid.escape.step(&mut st)?;
        }
        let v = *st.vectors();
        det *= determinant(v);
        matrix = mat_mul(&v, &matrix);
    }
    Ok(Monodromy {
        x: *st.state(),
        matrix,
        div_integral: st.divergence_integral(),
        det,
        points,
    })
}

/// The state, the `N × N` tangent matrix and the divergence integral
/// advanced together by RK4 on a [`Grid`]: a [`Stepper`], so that escapes
/// go through [`EscapeBound::step`].
struct MonodromyStepper<'a, S: ?Sized, const N: usize> {
    sys: &'a S,
    grid: Grid,
    x: [f64; N],
    v: [[f64; N]; N],
    div: f64,
}

impl<'a, S: Jacobian<N> + ?Sized, const N: usize> MonodromyStepper<'a, S, N> {
    fn new(sys: &'a S, g: &StrobeGrid, x0: [f64; N]) -> Self {
        Self {
            sys,
            grid: Grid::new(sys.sin_cos_omega(), g.t0, g.h),
            x: x0,
            v: identity(),
            div: 0.0,
        }
    }
}

fn identity<const N: usize>() -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
}

/// `a b`.
fn mat_mul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..N).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `det a` by Gaussian elimination with partial pivoting.
pub(crate) fn determinant<const N: usize>(mut a: [[f64; N]; N]) -> f64 {
    let mut det = 1.0;
    for col in 0..N {
        let piv = (col..N)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        if a[piv][col] == 0.0 {
            return 0.0;
        }
        if piv != col {
            a.swap(col, piv);
            det = -det;
        }
        det *= a[col][col];
        for row in col + 1..N {
            let m = a[row][col] / a[col][col];
            #[allow(clippy::needless_range_loop)] // two rows indexed in step
            for k in col..N {
                a[row][k] -= m * a[col][k];
            }
        }
    }
    det
}

/// `J V` and `tr J` at `(t, x)`.
#[inline(always)]
fn stage<S: Jacobian<N> + ?Sized, const N: usize>(
    s: &S,
    t: f64,
    x: &[f64; N],
    v: &[[f64; N]; N],
) -> ([[f64; N]; N], f64) {
    let j = s.jacobian(t, x);
    let mut a = [[0.0; N]; N];
    for i in 0..N {
        for k in 0..N {
            let jik = j[i][k];
            for c in 0..N {
                a[i][c] = mul_add(jik, v[k][c], a[i][c]);
            }
        }
    }
    (a, (0..N).map(|i| j[i][i]).sum())
}

impl<S: Jacobian<N> + ?Sized, const N: usize> Stepper<N> for MonodromyStepper<'_, S, N> {
    fn t(&self) -> f64 {
        self.grid.t()
    }

    fn state(&self) -> &[f64; N] {
        &self.x
    }

    fn steps(&self) -> u64 {
        self.grid.steps()
    }

    fn t_prev(&self) -> f64 {
        self.grid.t_prev()
    }

    fn step(&mut self) -> Result<(), EscapeReason> {
        let (x, ts, xs) = self.grid.step(self.sys, &self.x);
        let (h, h2, h6) = self.grid.steps_sizes();
        let v = self.v;
        let lin = |a: &[[f64; N]; N], c: f64, b: &[[f64; N]; N]| -> [[f64; N]; N] {
            std::array::from_fn(|i| std::array::from_fn(|j| mul_add(c, b[i][j], a[i][j])))
        };
        let (a1, d1) = stage(self.sys, ts[0], &xs[0], &v);
        let (a2, d2) = stage(self.sys, ts[1], &xs[1], &lin(&v, h2, &a1));
        let (a3, d3) = stage(self.sys, ts[2], &xs[2], &lin(&v, h2, &a2));
        let (a4, d4) = stage(self.sys, ts[3], &xs[3], &lin(&v, h, &a3));
        let acc = lin(&lin(&lin(&a1, 2.0, &a2), 2.0, &a3), 1.0, &a4);
        self.v = lin(&v, h6, &acc);
        self.div += h6 * (d1 + 2.0 * (d2 + d3) + d4);
        self.x = x;
        Ok(())
    }

    fn reset(&mut self, t0: f64, x0: [f64; N]) {
        self.grid.restart(self.sys.sin_cos_omega(), t0);
        self.x = x0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x'' + x = cos t`-free linear decay `x' = −x`, "forced" with period 1.
    struct Decay;
    impl OdeSystem<1> for Decay {
        fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
            [-x[0]]
        }
        fn forcing_period(&self) -> Option<f64> {
            Some(1.0)
        }
    }
    impl Jacobian<1> for Decay {
        fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] {
            [[-1.0]]
        }
    }

    #[test]
    fn state_matches_the_state_only_map_bit_for_bit() {
        let g = StrobeGrid::new(&Decay, &StrobeOptions::default()).unwrap();
        assert_eq!(g.steps_per_period, 100);
        let m = monodromy(&Decay, &g, [2.0], 3).unwrap();
        assert_eq!(m.x, strobe_map(&Decay, &g, [2.0], 3).unwrap());
        // RK4 stability function R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, z = −h
        let z: f64 = -0.01;
        let r = 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
        assert!((m.matrix[0][0] - r.powi(300)).abs() < 1e-14);
        assert!((m.div_integral + 3.0).abs() < 1e-12);
        assert!((m.det - r.powi(300)).abs() < 1e-14);
        assert_eq!(determinant([[0.0, 2.0], [3.0, 1.0]]), -6.0);
        assert_eq!(m.points.len(), 3);
    }

    #[test]
    fn an_unforced_system_is_an_invalid_option() {
        struct Free;
        impl OdeSystem<1> for Free {
            fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
                *x
            }
        }
        let e = StrobeGrid::new(&Free, &StrobeOptions::default()).unwrap_err();
        assert!(matches!(
            e,
            AnalysisError::InvalidOption {
                option: "forcing_period",
                ..
            }
        ));
    }
}
