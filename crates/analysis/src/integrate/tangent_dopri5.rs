//! The state of a system and `k` tangent vectors advanced together by
//! adaptive Dormand–Prince 5(4): the second engine of the Lyapunov spectrum
//! ([`crate::spectrum::lyapunov`] with [`TangentIntegrator::Dopri5`](crate::TangentIntegrator)),
//! there so that an exponent computed with fixed-step RK4 can be checked
//! against an integrator of another order and another step
//! ([`crate::evidence::convergence`]).
//!
//! # Method
//! The augmented system `(ẋ, V̇) = (f(t, x), T(t, x) V)`, with `T` the
//! tangent map of the [`TangentSpace`] (`J`, or the autonomous extension's
//! `(v, w) ↦ (J v + w ∂f/∂t, 0)`), is integrated by the Dormand–Prince
//! 5(4) pair (Dormand & Prince 1980, J. Comp. Appl. Math. 6, 19–26) in
//! the form of Hairer's `DOPRI5` (Hairer, Nørsett & Wanner, *Solving ODEs
//! I*, §II.4): the coefficients, error norm and step-size control of
//! [`Dopri5Stepper`](crate::Dopri5Stepper), with the state and every active
//! tangent column in one RMS error norm, so that the step is chosen for
//! both. Steps are shortened to end exactly at each re-orthonormalisation
//! time ([`Dopri5TangentStepper::run_until`]), so the Benettin intervals are
//! those of the fixed-step computation. The state's slope is carried over
//! from the last stage (first-same-as-last); after a re-orthonormalisation
//! the tangent slopes are evaluated again for the new vectors.
//!
//! Unlike RK4, whose tangent propagator is exactly the derivative of the
//! RK4 map, this computes the exponents of the flow to within the
//! tolerance, not those of one discrete map: the two agree when both are
//! converged, which is what a convergence study checks.

use crate::integrate::dopri5::{
    A21, A31, A32, A41, A42, A43, A51, A52, A53, A54, A61, A62, A63, A64, A65, A71, A73, A74, A75,
    A76, C2, C3, C4, C5, Dopri5Tolerances, E1, E3, E4, E5, E6, E7, clip_step, comb_x, first_step,
    step_after_accept, step_after_reject,
};
use crate::integrate::escape::EscapeBound;
use crate::integrate::outcome::{Escape, EscapeReason};
use crate::integrate::stepper::Stepper;
use crate::integrate::tangent::{TangentSpace, reorthonormalise_basis};

/// The state and `k ≤ M` tangent vectors of a [`TangentSpace`], advanced by
/// adaptive Dormand–Prince 5(4), one accepted step per [`Stepper::step`].
///
/// The vectors are the columns of an `M × M` matrix, as in
/// [`TangentStepper`](crate::TangentStepper); only columns `0..k` are
/// active.
#[derive(Debug, Clone)]
pub struct Dopri5TangentStepper<S, const N: usize, const M: usize> {
    sys: S,
    tol: Dopri5Tolerances,
    t: f64,
    x: [f64; N],
    v: [[f64; M]; M],
    k: usize,
    fx: [f64; N],
    fv: [[f64; M]; M],
    t_prev: f64,
    h: f64,
    t_stop: f64,
    accepted: u64,
    attempts: u64,
    last_rejected: bool,
    /// `∫ div f dt` since the start, when tracked.
    div: Option<f64>,
}

/// `base + h Σ c_j K_j` for matrices, element by element (as
/// [`comb_x`](crate::integrate::dopri5::comb_x): in order from `-0.0`, plain loops).
#[inline(always)]
fn comb_v<const M: usize, const K: usize>(
    base: &[[f64; M]; M],
    h: f64,
    c: &[f64; K],
    ks: [&[[f64; M]; M]; K],
) -> [[f64; M]; M] {
    let mut out = *base;
    for i in 0..M {
        for j in 0..M {
            let mut acc = -0.0;
            for (c, k) in c.iter().zip(&ks) {
                acc += c * k[i][j];
            }
            out[i][j] += h * acc;
        }
    }
    out
}

impl<S: TangentSpace<N, M>, const N: usize, const M: usize> Dopri5TangentStepper<S, N, M> {
    /// Start at `(t0, x0)` with the first `k` columns of `basis` (`k`
    /// clamped to `1..=M`). Tolerances are not validated here: see
    /// [`Dopri5Tolerances::validate`].
    pub fn new(
        sys: S,
        t0: f64,
        x0: [f64; N],
        basis: [[f64; M]; M],
        k: usize,
        tol: Dopri5Tolerances,
    ) -> Self {
        let k = k.clamp(1, M);
        let mut v = [[0.0; M]; M];
        for (vi, bi) in v.iter_mut().zip(&basis) {
            vi[..k].copy_from_slice(&bi[..k]);
        }
        let mut st = Self {
            fx: [0.0; N],
            fv: [[0.0; M]; M],
            sys,
            tol,
            t: t0,
            x: x0,
            v,
            k,
            t_prev: t0,
            h: 0.0,
            t_stop: f64::INFINITY,
            accepted: 0,
            attempts: 0,
            last_rejected: false,
            div: None,
        };
        st.reset(t0, x0);
        st
    }

    /// From now on also integrate `∫ div f dt` (from 0), by the 5th-order
    /// weights of the method on its stage states (the quadrature the
    /// method itself would apply to `ḋ = tr J(t, x)`): one more Jacobian
    /// per stage. The state and vectors are computed exactly as without.
    pub fn track_divergence(&mut self) {
        self.div = Some(0.0);
    }

    /// `∫ div f dt` since [`track_divergence`](Self::track_divergence) (0
    /// if it was never called).
    pub fn divergence_integral(&self) -> f64 {
        self.div.unwrap_or(0.0)
    }

    /// Replace the tangent vectors by the first `k` columns of `basis`
    /// (their slopes evaluated again), e.g. the identity at the start of
    /// each period of a monodromy matrix.
    pub fn set_vectors(&mut self, basis: [[f64; M]; M]) {
        let k = self.k;
        self.v = [[0.0; M]; M];
        for (vi, bi) in self.v.iter_mut().zip(&basis) {
            vi[..k].copy_from_slice(&bi[..k]);
        }
        self.fv = self.sys.tangent_columns(self.t, &self.x, &self.v);
    }

    /// Never step past `t_stop`: the step that would is shortened to end
    /// there exactly.
    pub fn stop_at(&mut self, t_stop: f64) {
        self.t_stop = t_stop;
    }

    /// Current tangent vectors (columns `0..k`).
    pub fn vectors(&self) -> &[[f64; M]; M] {
        &self.v
    }

    /// Attempts so far, accepted and rejected.
    pub fn attempts(&self) -> u64 {
        self.attempts
    }

    /// Re-orthonormalise the tangent vectors (as
    /// [`TangentStepper::reorthonormalise`](crate::TangentStepper::reorthonormalise))
    /// and evaluate their slopes again; returns the diagonal of `R`.
    pub fn reorthonormalise(&mut self) -> [f64; M] {
        let r = reorthonormalise_basis(&mut self.v, self.k);
        self.fv = self.sys.tangent_columns(self.t, &self.x, &self.v);
        r
    }

    /// Integrate to exactly `t_end`, checking the escape bound after every
    /// step ([`EscapeBound::step`]), then re-orthonormalise: one interval of
    /// the Benettin algorithm. Returns the diagonal of `R`.
    ///
    /// # Errors
    /// The escape, if the state left the bound or the step size underflowed.
    pub fn run_until(&mut self, t_end: f64, escape: &EscapeBound) -> Result<[f64; M], Escape<N>> {
        self.t_stop = t_end;
        while self.t < t_end {
            escape.step(self)?;
        }
        Ok(self.reorthonormalise())
    }
}

impl<S: TangentSpace<N, M>, const N: usize, const M: usize> Stepper<N>
    for Dopri5TangentStepper<S, N, M>
{
    fn t(&self) -> f64 {
        self.t
    }

    fn state(&self) -> &[f64; N] {
        &self.x
    }

    fn steps(&self) -> u64 {
        self.accepted
    }

    fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// Back to `(t0, x0)`; the tangent vectors are kept.
    fn reset(&mut self, t0: f64, x0: [f64; N]) {
        let fx = self.sys.rhs(t0, &x0);
        self.h = first_step(&self.sys, &self.tol, t0, &x0, &fx);
        self.t = t0;
        self.x = x0;
        self.fx = fx;
        self.fv = self.sys.tangent_columns(t0, &x0, &self.v);
        self.t_prev = t0;
        self.accepted = 0;
        self.attempts = 0;
        self.last_rejected = false;
    }

    fn step(&mut self) -> Result<(), EscapeReason> {
        let (rtol, atol) = (self.tol.rtol, self.tol.atol);
        let sys = &self.sys;
        let (t, x, v) = (self.t, self.x, self.v);
        let (kx1, kv1) = (self.fx, self.fv);
        let cols = self.k;
        let mut h = self.h;
        loop {
            self.attempts += 1;
            let clipped = match clip_step(h, t, self.t_stop) {
                Ok((hc, clipped)) => {
                    h = hc;
                    clipped
                }
                Err(hu) => {
                    self.h = hu;
                    return Err(EscapeReason::StepUnderflow);
                }
            };
            let track = self.div.is_some();
            let mut divs = [0.0; 6];
            // one stage: the state and vectors at `t + c h`, their slopes and
            // (when tracked) the divergence there; a macro, not a closure,
            // so that each stage's sum has its fixed length
            macro_rules! stage {
                ($i:expr, $tc:expr, $c:expr, [$($kx:expr),+], [$($kv:expr),+]) => {{
                    let xs = comb_x(&x, h, &$c, [$($kx),+]);
                    let vs = comb_v(&v, h, &$c, [$($kv),+]);
                    if track {
                        divs[$i] = sys.divergence($tc, &xs);
                    }
                    (sys.rhs($tc, &xs), sys.tangent_columns($tc, &xs, &vs))
                }};
            }
            let (kx2, kv2) = stage!(1, t + C2 * h, [A21], [&kx1], [&kv1]);
            let (kx3, kv3) = stage!(2, t + C3 * h, [A31, A32], [&kx1, &kx2], [&kv1, &kv2]);
            let (kx4, kv4) = stage!(
                3,
                t + C4 * h,
                [A41, A42, A43],
                [&kx1, &kx2, &kx3],
                [&kv1, &kv2, &kv3]
            );
            let (kx5, kv5) = stage!(
                4,
                t + C5 * h,
                [A51, A52, A53, A54],
                [&kx1, &kx2, &kx3, &kx4],
                [&kv1, &kv2, &kv3, &kv4]
            );
            let (kx6, kv6) = stage!(
                5,
                t + h,
                [A61, A62, A63, A64, A65],
                [&kx1, &kx2, &kx3, &kx4, &kx5],
                [&kv1, &kv2, &kv3, &kv4, &kv5]
            );
            let b = [A71, 0.0, A73, A74, A75, A76];
            let xn = comb_x(&x, h, &b, [&kx1, &kx2, &kx3, &kx4, &kx5, &kx6]);
            let vn = comb_v(&v, h, &b, [&kv1, &kv2, &kv3, &kv4, &kv5, &kv6]);
            let t_new = if clipped { self.t_stop } else { t + h };
            let kx7 = sys.rhs(t_new, &xn);
            let kv7 = sys.tangent_columns(t_new, &xn, &vn);
            let e = [E1, 0.0, E3, E4, E5, E6, E7];
            let err_of = |y: f64, yn: f64, ks: [f64; 7]| {
                let est = h * e.iter().zip(&ks).map(|(e, k)| e * k).sum::<f64>();
                let sc = atol + rtol * y.abs().max(yn.abs());
                (est / sc).powi(2)
            };
            let mut sum = 0.0;
            for i in 0..N {
                sum += err_of(
                    x[i],
                    xn[i],
                    [kx1[i], kx2[i], kx3[i], kx4[i], kx5[i], kx6[i], kx7[i]],
                );
            }
            for i in 0..M {
                for j in 0..cols {
                    sum += err_of(
                        v[i][j],
                        vn[i][j],
                        [
                            kv1[i][j], kv2[i][j], kv3[i][j], kv4[i][j], kv5[i][j], kv6[i][j],
                            kv7[i][j],
                        ],
                    );
                }
            }
            let err = (sum / (N + M * cols) as f64).sqrt();
            if err.is_finite() && err <= 1.0 {
                self.t_prev = t;
                self.t = t_new;
                self.x = xn;
                self.v = vn;
                self.fx = kx7;
                self.fv = kv7;
                self.accepted += 1;
                if let Some(d) = &mut self.div {
                    divs[0] = sys.divergence(t, &x);
                    *d += h * b.iter().zip(&divs).map(|(b, d)| b * d).sum::<f64>();
                }
                self.h = step_after_accept(h, err, self.last_rejected, self.tol.h_max);
                self.last_rejected = false;
                return Ok(());
            }
            h = step_after_reject(h, err);
            self.last_rejected = true;
        }
    }
}
