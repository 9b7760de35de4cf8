//! Classical fixed-step fourth-order Runge–Kutta on stack arrays: the
//! workhorse for Lyapunov spectra and parameter sweeps.
//!
//! # Method
//! The classical RK4 scheme (Kutta 1901; Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, §II.1):
//!
//! ```text
//! k1 = f(t, x)
//! k2 = f(t + h/2, x + h/2 k1)
//! k3 = f(t + h/2, x + h/2 k2)
//! k4 = f(t + h, x + h k3)
//! x(t + h) = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! Global error O(h⁴). Times are computed as `t0 + n h` (no accumulated
//! rounding in `t`). For systems that declare
//! [`sin_cos_omega`](crate::OdeSystem::sin_cos_omega) the pair
//! `(sin ωt, cos ωt)` at the stage times is advanced by a rotation through
//! `ωh/2` and re-synchronised with `f64::sin_cos` every
//! [`PHASE_RESYNC_STEPS`] steps, which removes three `sin` calls per step.

use crate::base::error::{AnalysisError, require_finite, require_positive};
use crate::base::vector::{axpy, mul_add};
use crate::integrate::escape::EscapeBound;
use crate::integrate::outcome::{EscapeReason, Outcome};
use crate::integrate::stepper::{Stepper, steps_for};
use crate::integrate::trajectory::Trajectory;
use crate::system::traits::OdeSystem;

/// How often the rotation recurrence for `(sin ωt, cos ωt)` is replaced by
/// an exact `sin_cos` evaluation. Between re-synchronisations the relative
/// error grows by about one ulp per step, so it stays below ~1e-13.
pub const PHASE_RESYNC_STEPS: u64 = 256;

/// One classical RK4 step from `(t, x)` with step `h`, calling only
/// [`OdeSystem::rhs`]. For long runs prefer [`Rk4Stepper`], which also uses
/// the `sin`/`cos` fast path.
#[inline]
pub fn rk4_step<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t: f64,
    x: &[f64; N],
    h: f64,
) -> [f64; N] {
    let k1 = sys.rhs(t, x);
    let k2 = sys.rhs(t + 0.5 * h, &axpy(x, 0.5 * h, &k1));
    let k3 = sys.rhs(t + 0.5 * h, &axpy(x, 0.5 * h, &k2));
    let k4 = sys.rhs(t + h, &axpy(x, h, &k3));
    combine(x, h / 6.0, &k1, &k2, &k3, &k4)
}

/// `x + h6 (k1 + 2 k2 + 2 k3 + k4)` with `h6 = h / 6`.
#[inline(always)]
pub(crate) fn combine<const N: usize>(
    x: &[f64; N],
    h6: f64,
    k1: &[f64; N],
    k2: &[f64; N],
    k3: &[f64; N],
    k4: &[f64; N],
) -> [f64; N] {
    // k4 arrives last: keep it to a single fused operation at the end of the
    // dependency chain.
    std::array::from_fn(|i| {
        let early = mul_add(2.0, k2[i] + k3[i], k1[i]);
        mul_add(h6, k4[i], mul_add(h6, early, x[i]))
    })
}

/// `(sin ωt, cos ωt)` at `t_n`, `t_n + h/2` and `t_n + h` for the step
/// starting at `t_n = t0 + n h`, advanced by exact rotations.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PhaseClock {
    omega: f64,
    /// `(cos ωh/2, sin ωh/2)`.
    half: (f64, f64),
    /// `(sin ωt_n, cos ωt_n)`.
    now: (f64, f64),
}

impl PhaseClock {
    pub(crate) fn new(omega: f64, t: f64, h: f64) -> Self {
        let (s, c) = (0.5 * omega * h).sin_cos();
        Self {
            omega,
            half: (c, s),
            now: (omega * t).sin_cos(),
        }
    }

    #[inline(always)]
    fn rotate(sc: (f64, f64), half: (f64, f64)) -> (f64, f64) {
        let (s, c) = sc;
        let (ch, sh) = half;
        (s * ch + c * sh, c * ch - s * sh)
    }

    /// Phases at the start, middle and end of the current step.
    #[inline(always)]
    pub(crate) fn stages(&self) -> [(f64, f64); 3] {
        let mid = Self::rotate(self.now, self.half);
        [self.now, mid, Self::rotate(mid, self.half)]
    }

    /// Move to the next step, whose start is `t_next = t0 + n_next h`.
    #[inline(always)]
    pub(crate) fn advance(&mut self, end: (f64, f64), n_next: u64, t_next: f64) {
        self.now = if n_next % PHASE_RESYNC_STEPS == 0 {
            (self.omega * t_next).sin_cos()
        } else {
            end
        };
    }
}

/// The step grid `t_n = t0 + n h` of a fixed-step RK4 stepper and the
/// phase clock of the `sin`/`cos` fast path: the part [`Rk4Stepper`] and
/// [`TangentStepper`](crate::TangentStepper) share, so both advance the
/// state with the same arithmetic, bit for bit.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    t0: f64,
    h: f64,
    /// `h / 2`
    h2: f64,
    /// `h / 6`
    h6: f64,
    n: u64,
    clock: Option<PhaseClock>,
}

impl Grid {
    pub(crate) fn new(omega: Option<f64>, t0: f64, h: f64) -> Self {
        Self {
            t0,
            h,
            h2: 0.5 * h,
            h6: h / 6.0,
            n: 0,
            clock: omega.map(|w| PhaseClock::new(w, t0, h)),
        }
    }

    /// Back to step 0 at `t0`.
    pub(crate) fn restart(&mut self, omega: Option<f64>, t0: f64) {
        *self = Self::new(omega, t0, self.h);
    }

    /// `t0 + n h`.
    #[inline(always)]
    pub(crate) fn t(&self) -> f64 {
        self.t0 + self.n as f64 * self.h
    }

    #[inline(always)]
    pub(crate) fn steps(&self) -> u64 {
        self.n
    }

    #[inline(always)]
    pub(crate) fn h(&self) -> f64 {
        self.h
    }

    /// `t0 + (n − 1) h`, or `t0` before the first step.
    pub(crate) fn t_prev(&self) -> f64 {
        self.t0 + self.n.saturating_sub(1) as f64 * self.h
    }

    /// `(h, h/2, h/6)`.
    #[inline(always)]
    pub(crate) fn steps_sizes(&self) -> (f64, f64, f64) {
        (self.h, self.h2, self.h6)
    }

    /// One RK4 step of the state from `x` at `t_n`: the new state, and the
    /// stage times and states (for the tangent step along them).
    #[inline(always)]
    pub(crate) fn step<S: OdeSystem<N> + ?Sized, const N: usize>(
        &mut self,
        s: &S,
        x: &[f64; N],
    ) -> ([f64; N], [f64; 4], [[f64; N]; 4]) {
        let t = self.t();
        let (h, h2, h6) = (self.h, self.h2, self.h6);
        let x = *x;
        let (f1, f2, f3, f4, x2, x3, x4);
        match self.clock {
            Some(ref mut c) => {
                let [p0, p1, p2] = c.stages();
                f1 = s.rhs_at_phase(t, p0, &x);
                x2 = axpy(&x, h2, &f1);
                f2 = s.rhs_at_phase(t + h2, p1, &x2);
                x3 = axpy(&x, h2, &f2);
                f3 = s.rhs_at_phase(t + h2, p1, &x3);
                x4 = axpy(&x, h, &f3);
                f4 = s.rhs_at_phase(t + h, p2, &x4);
                c.advance(p2, self.n + 1, self.t0 + (self.n + 1) as f64 * h);
            }
            None => {
                f1 = s.rhs(t, &x);
                x2 = axpy(&x, h2, &f1);
                f2 = s.rhs(t + h2, &x2);
                x3 = axpy(&x, h2, &f2);
                f3 = s.rhs(t + h2, &x3);
                x4 = axpy(&x, h, &f3);
                f4 = s.rhs(t + h, &x4);
            }
        }
        self.n += 1;
        (
            combine(&x, h6, &f1, &f2, &f3, &f4),
            [t, t + h2, t + h2, t + h],
            [x, x2, x3, x4],
        )
    }
}

/// A fixed-step RK4 integrator positioned at `(t0 + n h, x)`: the
/// [`Stepper`] behind [`rk4`] and orbit diagrams.
///
/// Owns its system by value; pass `&system` to borrow (the trait is
/// implemented for references).
#[derive(Debug, Clone)]
pub struct Rk4Stepper<S, const N: usize> {
    sys: S,
    grid: Grid,
    x: [f64; N],
}

impl<S: OdeSystem<N>, const N: usize> Rk4Stepper<S, N> {
    /// Start at `(t0, x0)` with step `h` (not validated here: see [`rk4`]).
    pub fn new(sys: S, t0: f64, x0: [f64; N], h: f64) -> Self {
        let grid = Grid::new(sys.sin_cos_omega(), t0, h);
        Self { sys, grid, x: x0 }
    }

    /// Step size.
    pub fn h(&self) -> f64 {
        self.grid.h()
    }

    /// The system, the step grid (with its phase clock) and the state: to
    /// go on from here with a [`TangentStepper`](crate::TangentStepper) on
    /// the same grid, bit for bit as if this stepper had gone on.
    pub(crate) fn into_parts(self) -> (S, Grid, [f64; N]) {
        (self.sys, self.grid, self.x)
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.sys
    }

    /// Take one step (infallible: the [`Stepper::step`] of a fixed-step
    /// method never fails).
    ///
    /// The same arithmetic as the state part of a
    /// [`TangentStepper`](crate::TangentStepper) step (bit for bit, tested), written
    /// out because the state-only loop does not need the stage states:
    /// going through the shared stage code costs 12 more instructions per step
    /// (136 → 148 per step on the paper's model, counted with callgrind),
    /// about 1 ns of a 20 ns step (2026-12-13, this project's 2-core machine).
    #[inline(always)]
    pub fn advance(&mut self) {
        let g = &mut self.grid;
        let t = g.t0 + g.n as f64 * g.h;
        let (h, h2, h6) = (g.h, g.h2, g.h6);
        let x = &self.x;
        match g.clock {
            Some(ref mut clock) => {
                let [p0, p1, p2] = clock.stages();
                let s = &self.sys;
                let k1 = s.rhs_at_phase(t, p0, x);
                let k2 = s.rhs_at_phase(t + h2, p1, &axpy(x, h2, &k1));
                let k3 = s.rhs_at_phase(t + h2, p1, &axpy(x, h2, &k2));
                let k4 = s.rhs_at_phase(t + h, p2, &axpy(x, h, &k3));
                self.x = combine(x, h6, &k1, &k2, &k3, &k4);
                g.n += 1;
                clock.advance(p2, g.n, g.t0 + g.n as f64 * h);
            }
            None => {
                self.x = rk4_step(&self.sys, t, x, h);
                g.n += 1;
            }
        }
    }
}

impl<S: OdeSystem<N>, const N: usize> Stepper<N> for Rk4Stepper<S, N> {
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

    #[inline(always)]
    fn step(&mut self) -> Result<(), EscapeReason> {
        self.advance();
        Ok(())
    }

    fn reset(&mut self, t0: f64, x0: [f64; N]) {
        self.grid.restart(self.sys.sin_cos_omega(), t0);
        self.x = x0;
    }
}

/// Options of [`rk4`].
///
/// # Options
/// * `dt` — step size. Default `0.01`.
/// * `duration` — time integrated from `t0`, rounded to whole steps.
///   Default `100`.
/// * `sample_dt` — spacing of the returned samples, rounded to a whole
///   number (≥ 1) of steps; the initial and the final state are always
///   kept. Default `0.01` (every step at the default `dt`).
/// * `escape` — the escape bound. Default [`EscapeBound::default`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4Options {
    /// Step size.
    pub dt: f64,
    /// Time integrated.
    pub duration: f64,
    /// Sample spacing (whole steps).
    pub sample_dt: f64,
    /// When the run counts as escaped.
    pub escape: EscapeBound,
}

impl Default for Rk4Options {
    fn default() -> Self {
        Self {
            dt: 0.01,
            duration: 100.0,
            sample_dt: 0.01,
            escape: EscapeBound::default(),
        }
    }
}

/// Integrate from `(t0, x0)` for `opts.duration` with fixed-step RK4.
///
/// The number of steps is `round(duration / dt)`, so the run ends at the
/// multiple of `dt` nearest `t0 + duration`.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] if `dt` or `sample_dt` is not finite and
/// positive, `duration` is negative or not finite, the run needs more than
/// 2^53 steps, `t0` is not finite, or the escape bound is not positive.
///
/// An escape is not an error: it is reported in
/// [`Trajectory::outcome`], and the samples stop at the last finite state.
pub fn rk4<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &Rk4Options,
) -> Result<Trajectory<N>, AnalysisError> {
    require_positive("dt", opts.dt)?;
    require_positive("sample_dt", opts.sample_dt)?;
    require_positive("escape.max_norm", opts.escape.max_norm)?;
    require_finite("t0", t0)?;
    let n_steps = steps_for("duration", opts.duration, opts.dt)?;
    let every = steps_for("sample_dt", opts.sample_dt, opts.dt)?.max(1);
    let mut out = Trajectory::with_capacity((n_steps / every) as usize + 2);
    if let Some(escape) = opts.escape.check_initial(t0, &x0) {
        if escape.reason != EscapeReason::NonFinite {
            out.push(t0, x0);
        }
        out.outcome = Outcome::Escaped(escape);
        return Ok(out);
    }
    out.push(t0, x0);
    let mut st = Rk4Stepper::new(sys, t0, x0, opts.dt);
    while st.steps() < n_steps {
        if let Err(escape) = opts.escape.step(&mut st) {
            if out.t.last() != Some(&escape.last_t) {
                out.push(escape.last_t, escape.last_state);
            }
            out.outcome = Outcome::Escaped(escape);
            return Ok(out);
        }
        if st.steps() % every == 0 || st.steps() == n_steps {
            out.push(st.t(), *st.state());
        }
    }
    Ok(out)
}
