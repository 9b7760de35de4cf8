//! The state of a system and `k` tangent vectors advanced together by
//! fixed-step RK4: the variational equations `v̇ = J(t, x(t)) v` integrated
//! on the same step grid as the state, the engine of the Lyapunov spectrum
//! ([`crate::spectrum::lyapunov`]).
//!
//! # Method
//! One classical RK4 step of the state (the arithmetic of
//! [`Rk4Stepper`](crate::Rk4Stepper), the same fast path for `sin`/`cos`
//! forcing), and one RK4 step of the tangent vectors along the four stage
//! states, through the system's tangent map
//! [`crate::Jacobian::tangent`]. Because the tangent
//! propagator is exactly the derivative of the RK4 map, the computed
//! growth rates are those of the discrete RK4 flow. Vectors are
//! re-orthonormalised on request by modified Gram–Schmidt
//! ([`crate::base::qr`]).
//!
//! The tangent space is a [`TangentSpace`]: [`Variational`] (`M = N`, the
//! system itself) or [`Extended`] (`M = N + 1`, the autonomous extension of
//! a forced system, the forcing phase as an extra state, with tangent map
//! `(v, w) ↦ (J v + w ∂f/∂t, 0)`).

use crate::base::qr::orthonormalise_columns;
use crate::base::vector::{axpy, mul_add};
use crate::integrate::escape::EscapeBound;
use crate::integrate::outcome::{Escape, EscapeReason};
use crate::integrate::rk4::Grid;
use crate::integrate::stepper::Stepper;
use crate::system::traits::{Jacobian, OdeSystem, TimeDerivative};

/// The tangent map of an `N`-dimensional system on an `M`-dimensional
/// tangent space, applied to the `M` columns of a matrix at once.
pub trait TangentSpace<const N: usize, const M: usize>: OdeSystem<N> {
    /// `A[.][j] = T(t, x) V[.][j]` for every column `j` (row `i` of `V` holds
    /// component `i` of every vector).
    fn tangent_columns(&self, t: f64, x: &[f64; N], v: &[[f64; M]; M]) -> [[f64; M]; M];

    /// `div f = tr J` at `(t, x)` (the rate of change of the log of a
    /// volume of states; Liouville's formula).
    fn divergence(&self, t: f64, x: &[f64; N]) -> f64;
}

/// `tr J(t, x)`.
#[inline(always)]
fn trace<S: Jacobian<N>, const N: usize>(s: &S, t: f64, x: &[f64; N]) -> f64 {
    let j = s.jacobian(t, x);
    (0..N).map(|i| j[i][i]).sum()
}

/// The tangent space of the system itself (`M = N`): `v ↦ J v`.
#[derive(Debug, Clone, Copy)]
pub struct Variational<S>(pub S);

/// The tangent space of the autonomous extension `(ẋ, ṡ) = (f(s, x), 1)`
/// (`M = N + 1`): `(v, w) ↦ (J v + w ∂f/∂t, 0)`.
#[derive(Debug, Clone, Copy)]
pub struct Extended<S>(pub S);

macro_rules! delegate_ode {
    ($wrapper:ident, $bound:path) => {
        impl<S: $bound, const N: usize> OdeSystem<N> for $wrapper<S> {
            #[inline(always)]
            fn rhs(&self, t: f64, x: &[f64; N]) -> [f64; N] {
                self.0.rhs(t, x)
            }
            #[inline(always)]
            fn forcing_period(&self) -> Option<f64> {
                self.0.forcing_period()
            }
            #[inline(always)]
            fn sin_cos_omega(&self) -> Option<f64> {
                self.0.sin_cos_omega()
            }
            #[inline(always)]
            fn rhs_at_phase(&self, t: f64, sc: (f64, f64), x: &[f64; N]) -> [f64; N] {
                self.0.rhs_at_phase(t, sc, x)
            }
        }
    };
}
delegate_ode!(Variational, Jacobian<N>);
delegate_ode!(Extended, Jacobian<N>);

/// `J v` for every column, plus `w ∂f/∂t` when `dfdt` is given (`w` the
/// last component of each column).
#[inline(always)]
fn columns<S: Jacobian<N>, const N: usize, const M: usize>(
    s: &S,
    t: f64,
    x: &[f64; N],
    v: &[[f64; M]; M],
    dfdt: Option<&[f64; N]>,
) -> [[f64; M]; M] {
    let mut a = [[0.0; M]; M];
    for j in 0..M {
        let vj: [f64; N] = std::array::from_fn(|i| v[i][j]);
        let tj = s.tangent(t, x, &vj);
        match dfdt {
            Some(d) => {
                let w = v[M - 1][j];
                for i in 0..N {
                    a[i][j] = mul_add(w, d[i], tj[i]);
                }
            }
            None => {
                for i in 0..N {
                    a[i][j] = tj[i];
                }
            }
        }
    }
    a
}

impl<S: Jacobian<N>, const N: usize, const M: usize> TangentSpace<N, M> for Variational<S> {
    #[inline(always)]
    fn tangent_columns(&self, t: f64, x: &[f64; N], v: &[[f64; M]; M]) -> [[f64; M]; M] {
        const { assert!(M == N, "Variational: M must be N") };
        columns(&self.0, t, x, v, None)
    }

    fn divergence(&self, t: f64, x: &[f64; N]) -> f64 {
        trace(&self.0, t, x)
    }
}

impl<S: Jacobian<N> + TimeDerivative<N>, const N: usize, const M: usize> TangentSpace<N, M>
    for Extended<S>
{
    #[inline(always)]
    fn tangent_columns(&self, t: f64, x: &[f64; N], v: &[[f64; M]; M]) -> [[f64; M]; M] {
        const { assert!(M == N + 1, "Extended: M must be N + 1") };
        let dfdt = self.0.time_derivative(t, x);
        columns(&self.0, t, x, v, Some(&dfdt))
    }

    /// The extension's `ṡ = 1` adds nothing to the trace.
    fn divergence(&self, t: f64, x: &[f64; N]) -> f64 {
        trace(&self.0, t, x)
    }
}

/// Modified Gram–Schmidt on the first `k` columns of `v`, then components
/// below `1e-150` set to zero (see [`TangentStepper::reorthonormalise`]);
/// returns the diagonal of `R`. Shared by every tangent stepper.
#[inline(always)]
pub(crate) fn reorthonormalise_basis<const M: usize>(v: &mut [[f64; M]; M], k: usize) -> [f64; M] {
    let r = if k == M {
        orthonormalise_columns(v, M)
    } else {
        orthonormalise_columns(v, k)
    };
    for row in v.iter_mut() {
        for c in row.iter_mut() {
            if c.abs() < 1e-150 {
                *c = 0.0;
            }
        }
    }
    r
}

/// The state of a system and `k ≤ M` tangent vectors, advanced together by
/// fixed-step RK4: the engine of [`lyapunov_spectrum`](crate::lyapunov_spectrum), public for
/// benchmarks and for users who want their own averaging.
///
/// `M` is the tangent-space dimension of the [`TangentSpace`] `S`:
/// [`Variational`] (`M = N`) or [`Extended`] (`M = N + 1`, the last tangent
/// component is the forcing phase; see [`crate::spectrum::lyapunov`]). Any other `M`
/// is a compile-time error. [`TangentStepper::variational`] and
/// [`TangentStepper::extended`] wrap a system for you.
///
/// The vectors are stored as the columns of an `M × M` row-major matrix
/// (`vectors()[i][j]` = component `i` of vector `j`), so each RK4 stage is
/// lane-wise arithmetic on rows; only columns `0..k` are active.
#[derive(Debug, Clone)]
pub struct TangentStepper<S, const N: usize, const M: usize> {
    sys: S,
    grid: Grid,
    x: [f64; N],
    v: [[f64; M]; M],
    k: usize,
}

impl<S: Jacobian<N>, const N: usize, const M: usize> TangentStepper<Variational<S>, N, M> {
    /// A stepper on the system's own tangent space (`M = N`).
    pub fn variational(
        sys: S,
        t0: f64,
        x0: [f64; N],
        h: f64,
        basis: [[f64; M]; M],
        k: usize,
    ) -> Self {
        Self::new(Variational(sys), t0, x0, h, basis, k)
    }
}

impl<S: Jacobian<N> + TimeDerivative<N>, const N: usize, const M: usize>
    TangentStepper<Extended<S>, N, M>
{
    /// A stepper on the autonomous extension's tangent space (`M = N + 1`).
    pub fn extended(sys: S, t0: f64, x0: [f64; N], h: f64, basis: [[f64; M]; M], k: usize) -> Self {
        Self::new(Extended(sys), t0, x0, h, basis, k)
    }
}

impl<S: TangentSpace<N, M>, const N: usize, const M: usize> TangentStepper<S, N, M> {
    /// Start at `(t0, x0)` with step `h`, tangent vectors the first `k`
    /// columns of `basis` (`k` is clamped to `1..=M`). Nothing is validated
    /// here: see [`lyapunov_spectrum`](crate::lyapunov_spectrum).
    pub fn new(sys: S, t0: f64, x0: [f64; N], h: f64, basis: [[f64; M]; M], k: usize) -> Self {
        let grid = Grid::new(sys.sin_cos_omega(), t0, h);
        Self::on_grid(sys, grid, x0, basis, k)
    }

    /// Go on from a state standing on `grid` (e.g. an
    /// [`Rk4Stepper`](crate::Rk4Stepper)'s, through its `into_parts`), so
    /// that the state advances exactly as the state-only stepper would have.
    pub(crate) fn on_grid(
        sys: S,
        grid: Grid,
        x0: [f64; N],
        basis: [[f64; M]; M],
        k: usize,
    ) -> Self {
        let k = k.clamp(1, M);
        let mut v = [[0.0; M]; M];
        for (vi, bi) in v.iter_mut().zip(&basis) {
            vi[..k].copy_from_slice(&bi[..k]);
        }
        Self {
            sys,
            grid,
            x: x0,
            v,
            k,
        }
    }

    /// Current tangent vectors (columns `0..k`).
    #[inline]
    pub fn vectors(&self) -> &[[f64; M]; M] {
        &self.v
    }

    /// Number of active tangent vectors.
    pub fn k(&self) -> usize {
        self.k
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.sys
    }

    /// The tangent map applied to every column of `v` at `(t, x)`: lane-wise
    /// code (row `i` holds component `i` of every vector). Inactive columns
    /// are zero and stay zero.
    #[inline(always)]
    fn tangent_stage(&self, t: f64, x: &[f64; N], v: &[[f64; M]; M]) -> [[f64; M]; M] {
        self.sys.tangent_columns(t, x, v)
    }

    /// One RK4 step of the state; returns the stage times and states.
    #[inline(always)]
    fn state_step(&mut self) -> ([f64; 4], [[f64; N]; 4]) {
        let (x, ts, xs) = self.grid.step(&self.sys, &self.x);
        self.x = x;
        (ts, xs)
    }

    /// One RK4 step of the tangent vectors along the given stage states.
    /// The slopes are accumulated as they are computed (throughput, not
    /// latency, bounds this part), so only three `M × M` blocks are live.
    #[inline(always)]
    fn tangent_step(&mut self, ts: &[f64; 4], xs: &[[f64; N]; 4]) {
        let (h, h2, h6) = self.grid.steps_sizes();
        let v = self.v;
        let rows = |v: &[[f64; M]; M], c: f64, a: &[[f64; M]; M]| -> [[f64; M]; M] {
            std::array::from_fn(|i| axpy(&v[i], c, &a[i]))
        };
        let a1 = self.tangent_stage(ts[0], &xs[0], &v);
        let a2 = self.tangent_stage(ts[1], &xs[1], &rows(&v, h2, &a1));
        let mut acc = rows(&a1, 2.0, &a2);
        let a3 = self.tangent_stage(ts[2], &xs[2], &rows(&v, h2, &a2));
        acc = rows(&acc, 2.0, &a3);
        let a4 = self.tangent_stage(ts[3], &xs[3], &rows(&v, h, &a3));
        acc = rows(&acc, 1.0, &a4);
        self.v = rows(&v, h6, &acc);
    }

    /// Take one RK4 step of the state and the tangent vectors.
    #[inline(always)]
    pub fn advance(&mut self) {
        let (ts, xs) = self.state_step();
        self.tangent_step(&ts, &xs);
    }

    /// Re-orthonormalise the tangent vectors (modified Gram–Schmidt);
    /// returns the diagonal of `R` (growth factors; entries `k..M` are 0).
    ///
    /// Components below `1e-150` in magnitude are then set to zero. A unit
    /// vector carries no information at that level, but such components
    /// arise — and decay on into subnormal numbers, whose arithmetic is
    /// ~100× slower — whenever a Gram–Schmidt vector converges into an
    /// invariant subspace (e.g. the leading vectors of a chaotic autonomous
    /// extension, whose phase components decay like `exp(−λ2 t)`).
    #[inline(always)]
    pub fn reorthonormalise(&mut self) -> [f64; M] {
        reorthonormalise_basis(&mut self.v, self.k)
    }

    /// `steps` RK4 steps, checking the escape bound after each
    /// ([`EscapeBound::step`]), then a re-orthonormalisation: one interval of
    /// the Benettin algorithm. Returns the diagonal of `R`.
    ///
    /// # Errors
    /// The escape, if the state left the bound; the stepper then stands at
    /// the offending step.
    #[inline]
    pub fn run_interval(
        &mut self,
        steps: u64,
        escape: &EscapeBound,
    ) -> Result<[f64; M], Escape<N>> {
        for _ in 0..steps {
            escape.step(self)?;
        }
        Ok(self.reorthonormalise())
    }
}

impl<S: TangentSpace<N, M>, const N: usize, const M: usize> Stepper<N> for TangentStepper<S, N, M> {
    #[inline]
    fn t(&self) -> f64 {
        self.grid.t()
    }

    #[inline]
    fn state(&self) -> &[f64; N] {
        &self.x
    }

    #[inline]
    fn steps(&self) -> u64 {
        self.grid.steps()
    }

    #[inline]
    fn t_prev(&self) -> f64 {
        self.grid.t_prev()
    }

    /// One RK4 step of the state and the tangent vectors (infallible).
    #[inline(always)]
    fn step(&mut self) -> Result<(), EscapeReason> {
        self.advance();
        Ok(())
    }

    /// Back to `(t0, x0)`; the tangent vectors are kept.
    fn reset(&mut self, t0: f64, x0: [f64; N]) {
        self.grid.restart(self.sys.sin_cos_omega(), t0);
        self.x = x0;
    }
}

/// The state and **one** tangent vector advanced together by RK4: the
/// engine of λ1 alone ([`crate::classify`](mod@crate::classify)). The same arithmetic as a
/// [`TangentStepper`] with `k = 1` (state bit for bit as
/// [`Rk4Stepper`](crate::Rk4Stepper)), without the `M × M` block a full
/// basis needs: four tangent-map evaluations of one vector per step.
#[derive(Debug, Clone)]
pub(crate) struct VectorStepper<S, const N: usize> {
    sys: S,
    grid: Grid,
    x: [f64; N],
    pub(crate) v: [f64; N],
}

impl<S: Jacobian<N>, const N: usize> VectorStepper<S, N> {
    /// Go on from a state standing on `grid` with tangent vector `v`.
    pub(crate) fn on_grid(sys: S, grid: Grid, x: [f64; N], v: [f64; N]) -> Self {
        Self { sys, grid, x, v }
    }

    /// Normalise the tangent vector; returns its length before.
    #[inline]
    pub(crate) fn renormalise(&mut self) -> f64 {
        let n = crate::base::vector::norm_sq(&self.v).sqrt();
        if n > 0.0 && n.is_finite() {
            let inv = 1.0 / n;
            for c in self.v.iter_mut() {
                *c *= inv;
            }
        }
        n
    }
}

impl<S: Jacobian<N>, const N: usize> Stepper<N> for VectorStepper<S, N> {
    #[inline]
    fn t(&self) -> f64 {
        self.grid.t()
    }

    #[inline]
    fn state(&self) -> &[f64; N] {
        &self.x
    }

    #[inline]
    fn steps(&self) -> u64 {
        self.grid.steps()
    }

    #[inline]
    fn t_prev(&self) -> f64 {
        self.grid.t_prev()
    }

    /// One RK4 step of the state and the vector (infallible).
    #[inline(always)]
    fn step(&mut self) -> Result<(), EscapeReason> {
        let (x, ts, xs) = self.grid.step(&self.sys, &self.x);
        self.x = x;
        let (h, h2, h6) = self.grid.steps_sizes();
        let s = &self.sys;
        let v = self.v;
        let a1 = s.tangent(ts[0], &xs[0], &v);
        let a2 = s.tangent(ts[1], &xs[1], &axpy(&v, h2, &a1));
        let a3 = s.tangent(ts[2], &xs[2], &axpy(&v, h2, &a2));
        let a4 = s.tangent(ts[3], &xs[3], &axpy(&v, h, &a3));
        let acc: [f64; N] = std::array::from_fn(|i| mul_add(2.0, a2[i] + a3[i], a1[i]) + a4[i]);
        self.v = axpy(&v, h6, &acc);
        Ok(())
    }

    /// Back to `(t0, x0)`; the vector is kept.
    fn reset(&mut self, t0: f64, x0: [f64; N]) {
        self.grid.restart(self.sys.sin_cos_omega(), t0);
        self.x = x0;
    }
}
