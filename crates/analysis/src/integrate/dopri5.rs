//! Adaptive Dormand–Prince 5(4) with error control and dense output: the
//! accuracy cross-check for the fixed-step integrator.
//!
//! # Method
//! The embedded Runge–Kutta pair of Dormand & Prince (1980), "A family of
//! embedded Runge–Kutta formulae", J. Comp. Appl. Math. 6, 19–26, in the
//! form of Hairer's `DOPRI5` (Hairer, Nørsett & Wanner, *Solving ODEs I*,
//! §II.4–II.6): 7 stages with first-same-as-last, local extrapolation (the
//! 5th-order solution is propagated), the error estimate
//! `err = sqrt(mean_i (e_i / (atol + rtol max(|x_i|, |x_new_i|)))²)`, step
//! factor `0.9 err^(-1/5)` clamped to `[0.2, 10]`, and the 4th-order
//! continuous extension of Shampine (1986) for output at fixed sample times.
//!
//! The method is a [`Stepper`] ([`Dopri5Stepper`], one accepted step per
//! call) with [`DenseOutput`]; [`dopri5`] drives it to a sampled
//! trajectory. Escapes are located inside the step by bisection on the
//! dense output, so the reported escape time is not quantised to the step
//! size.

use crate::base::error::{AnalysisError, require_finite, require_non_negative, require_positive};
use crate::base::vector::norm_sq;
use crate::integrate::escape::{EscapeBound, bisect};
use crate::integrate::outcome::{EscapeReason, Outcome};
use crate::integrate::stepper::{DenseOutput, Stepper};
use crate::integrate::trajectory::Trajectory;
use crate::system::traits::OdeSystem;

pub(crate) const C2: f64 = 1.0 / 5.0;
pub(crate) const C3: f64 = 3.0 / 10.0;
pub(crate) const C4: f64 = 4.0 / 5.0;
pub(crate) const C5: f64 = 8.0 / 9.0;
pub(crate) const A21: f64 = 1.0 / 5.0;
pub(crate) const A31: f64 = 3.0 / 40.0;
pub(crate) const A32: f64 = 9.0 / 40.0;
pub(crate) const A41: f64 = 44.0 / 45.0;
pub(crate) const A42: f64 = -56.0 / 15.0;
pub(crate) const A43: f64 = 32.0 / 9.0;
pub(crate) const A51: f64 = 19372.0 / 6561.0;
pub(crate) const A52: f64 = -25360.0 / 2187.0;
pub(crate) const A53: f64 = 64448.0 / 6561.0;
pub(crate) const A54: f64 = -212.0 / 729.0;
pub(crate) const A61: f64 = 9017.0 / 3168.0;
pub(crate) const A62: f64 = -355.0 / 33.0;
pub(crate) const A63: f64 = 46732.0 / 5247.0;
pub(crate) const A64: f64 = 49.0 / 176.0;
pub(crate) const A65: f64 = -5103.0 / 18656.0;
pub(crate) const A71: f64 = 35.0 / 384.0;
pub(crate) const A73: f64 = 500.0 / 1113.0;
pub(crate) const A74: f64 = 125.0 / 192.0;
pub(crate) const A75: f64 = -2187.0 / 6784.0;
pub(crate) const A76: f64 = 11.0 / 84.0;
// e = b(5th) - b(4th)
pub(crate) const E1: f64 = 71.0 / 57600.0;
pub(crate) const E3: f64 = -71.0 / 16695.0;
pub(crate) const E4: f64 = 71.0 / 1920.0;
pub(crate) const E5: f64 = -17253.0 / 339200.0;
pub(crate) const E6: f64 = 22.0 / 525.0;
pub(crate) const E7: f64 = -1.0 / 40.0;
// dense output (Shampine)
pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
pub(crate) const D7: f64 = 69997945.0 / 29380423.0;

/// Tolerances and step limits of the Dormand–Prince method.
///
/// # Options
/// * `rtol`, `atol` — relative and absolute local error tolerances.
///   Defaults `1e-10`, `1e-12`.
/// * `h_initial` — first step; `None` (default) chooses it by Hairer's
///   `hinit` heuristic.
/// * `h_max` — largest step. Default `f64::INFINITY`.
/// * `max_attempts` — attempts (accepted and rejected) a Lyapunov run on
///   DOPRI5 ([`TangentIntegrator::Dopri5`](crate::TangentIntegrator)) may
///   take in all, transient included; past it the run stops with
///   [`AnalysisError::TooManySteps`] instead of going on (a stiff system
///   can ask for millions of steps per time unit). Default `u64::MAX`
///   (no limit). [`dopri5`] has its own budget,
///   [`Dopri5Options::max_steps`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// First step, or automatic.
    pub h_initial: Option<f64>,
    /// Largest step.
    pub h_max: f64,
    /// Attempts allowed to a Lyapunov run in all.
    pub max_attempts: u64,
}

impl Default for Dopri5Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-12,
            h_initial: None,
            h_max: f64::INFINITY,
            max_attempts: u64::MAX,
        }
    }
}

impl Dopri5Tolerances {
    /// Check every field.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad field.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        require_positive("rtol", self.rtol)?;
        require_positive("atol", self.atol)?;
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // also rejects NaN
        if !(self.h_max > 0.0) {
            return Err(AnalysisError::invalid("h_max", self.h_max, "> 0"));
        }
        if let Some(h) = self.h_initial {
            require_positive("h_initial", h)?;
        }
        Ok(())
    }
}

/// Options of [`dopri5`].
///
/// # Options
/// * `tolerances` — see [`Dopri5Tolerances`] (defaults `rtol = 1e-10`,
///   `atol = 1e-12`, automatic first step, no step limit).
/// * `duration` — time integrated from `t0`. Default `100`.
/// * `max_steps` — step budget (accepted + rejected). Default `10⁸`.
/// * `sample_dt` — output spacing: samples at `t0 + k sample_dt` and at the
///   end time, from the dense output. Default `0.01`.
/// * `escape` — the escape bound. Default [`EscapeBound::default`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Options {
    /// Tolerances and step limits.
    pub tolerances: Dopri5Tolerances,
    /// Time integrated.
    pub duration: f64,
    /// Step budget.
    pub max_steps: u64,
    /// Output spacing.
    pub sample_dt: f64,
    /// When the run counts as escaped.
    pub escape: EscapeBound,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Self {
            tolerances: Dopri5Tolerances::default(),
            duration: 100.0,
            max_steps: 100_000_000,
            sample_dt: 0.01,
            escape: EscapeBound::default(),
        }
    }
}

/// The first step from `(t0, x0)` with slope `f0`: `h_initial`, or Hairer's
/// `hinit`, at most `h_max`.
pub(crate) fn first_step<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    tol: &Dopri5Tolerances,
    t0: f64,
    x0: &[f64; N],
    f0: &[f64; N],
) -> f64 {
    match tol.h_initial {
        Some(h) => h,
        None => initial_step(sys, t0, x0, f0, tol.rtol, tol.atol),
    }
    .min(tol.h_max)
}

/// `base + h Σ c_j k_j`, element by element: the terms summed in order
/// from `-0.0`, as `Iterator::sum` does. `K` is fixed at each call and the
/// loops are plain (not `array::from_fn`, whose closures were not
/// inlined: half the time of a tangent step), so the sums unroll.
#[inline(always)]
pub(crate) fn comb_x<const N: usize, const K: usize>(
    base: &[f64; N],
    h: f64,
    c: &[f64; K],
    ks: [&[f64; N]; K],
) -> [f64; N] {
    let mut out = *base;
    for i in 0..N {
        let mut acc = -0.0;
        for (c, k) in c.iter().zip(&ks) {
            acc += c * k[i];
        }
        out[i] += h * acc;
    }
    out
}

/// The attempt `h` from `t` shortened to end at `t_stop` when it would pass
/// it or leave a sliver of a last step: `(h, clipped)`; `None` when the
/// step underflows (`h ≤ 1e-14 max(|t|, 1)`, with `h` as attempted).
pub(crate) fn clip_step(h: f64, t: f64, t_stop: f64) -> Result<(f64, bool), f64> {
    let remaining = t_stop - t;
    let clipped = h >= remaining || remaining - h < 1e-12 * remaining.max(1.0);
    let h = if clipped { remaining } else { h };
    if h <= 1e-14 * t.abs().max(1.0) {
        return Err(h);
    }
    Ok((h, clipped))
}

/// The step after an accepted one of error `err`: `0.9 err^(-1/5)`
/// clamped to `[0.2, 10]`, not growing right after a rejection, at most
/// `h_max`.
pub(crate) fn step_after_accept(h: f64, err: f64, last_rejected: bool, h_max: f64) -> f64 {
    let mut fac = (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 10.0);
    if last_rejected {
        fac = fac.min(1.0);
    }
    (h * fac).min(h_max)
}

/// The attempt after a rejected one of error `err` (0.2 for a non-finite
/// error).
pub(crate) fn step_after_reject(h: f64, err: f64) -> f64 {
    let fac = if err.is_finite() {
        (0.9 * err.powf(-0.2)).max(0.2)
    } else {
        0.2
    };
    h * fac
}

/// Dense-output polynomial of one accepted step on `[t, t + h]`.
#[derive(Debug, Clone, Copy)]
struct Dense<const N: usize> {
    t: f64,
    h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> Dense<N> {
    fn at(&self, s: f64) -> [f64; N] {
        if self.h == 0.0 {
            return self.r[0];
        }
        let th = (s - self.t) / self.h;
        let th1 = 1.0 - th;
        let r = &self.r;
        std::array::from_fn(|i| {
            r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])))
        })
    }
}

pub(crate) fn rms_scaled<const N: usize>(v: &[f64; N], sc: &[f64; N]) -> f64 {
    let s: f64 = (0..N).map(|i| (v[i] / sc[i]).powi(2)).sum();
    (s / N as f64).sqrt()
}

/// Adaptive Dormand–Prince 5(4) positioned at `(t, x)`: each
/// [`Stepper::step`] takes one accepted step (rejected attempts included),
/// with [`DenseOutput`] over it.
#[derive(Debug, Clone)]
pub struct Dopri5Stepper<S, const N: usize> {
    sys: S,
    tol: Dopri5Tolerances,
    t: f64,
    x: [f64; N],
    k1: [f64; N],
    t_prev: f64,
    x_prev: [f64; N],
    k_prev: [f64; N],
    h: f64,
    t_stop: f64,
    dense: Dense<N>,
    accepted: u64,
    attempts: u64,
    last_rejected: bool,
}

impl<S: OdeSystem<N>, const N: usize> Dopri5Stepper<S, N> {
    /// Start at `(t0, x0)` (tolerances not validated here: see
    /// [`Dopri5Tolerances::validate`]).
    pub fn new(sys: S, t0: f64, x0: [f64; N], tol: Dopri5Tolerances) -> Self {
        let k1 = sys.rhs(t0, &x0);
        let mut st = Self {
            sys,
            tol,
            t: t0,
            x: x0,
            k1,
            t_prev: t0,
            x_prev: x0,
            k_prev: k1,
            h: 0.0,
            t_stop: f64::INFINITY,
            dense: Dense {
                t: t0,
                h: 0.0,
                r: [x0; 5],
            },
            accepted: 0,
            attempts: 0,
            last_rejected: false,
        };
        st.reset(t0, x0);
        st
    }

    /// Never step past `t_stop`: the step that would is shortened to end
    /// there exactly.
    pub fn stop_at(&mut self, t_stop: f64) {
        self.t_stop = t_stop;
    }

    /// Attempts so far, accepted and rejected (the budget of [`dopri5`]).
    pub fn attempts(&self) -> u64 {
        self.attempts
    }

    /// `Ok` while fewer than `max_steps` attempts are spent, else
    /// [`AnalysisError::TooManySteps`] at the current time: the budget
    /// check of every loop that steps a `Dopri5Stepper` by hand.
    ///
    /// # Errors
    /// [`AnalysisError::TooManySteps`] once the budget is spent.
    pub fn within_budget(&self, max_steps: u64) -> Result<(), AnalysisError> {
        if self.attempts >= max_steps {
            return Err(AnalysisError::TooManySteps {
                max_steps,
                t: self.t,
            });
        }
        Ok(())
    }

    /// The step the next attempt will try.
    pub fn next_step_size(&self) -> f64 {
        self.h
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.sys
    }
}

impl<S: OdeSystem<N>, const N: usize> Stepper<N> for Dopri5Stepper<S, N> {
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

    fn reset(&mut self, t0: f64, x0: [f64; N]) {
        let k1 = self.sys.rhs(t0, &x0);
        self.h = first_step(&self.sys, &self.tol, t0, &x0, &k1);
        self.t = t0;
        self.x = x0;
        self.k1 = k1;
        self.t_prev = t0;
        self.x_prev = x0;
        self.k_prev = k1;
        self.dense = Dense {
            t: t0,
            h: 0.0,
            r: [x0; 5],
        };
        self.accepted = 0;
        self.attempts = 0;
        self.last_rejected = false;
    }

    fn step(&mut self) -> Result<(), EscapeReason> {
        let (rtol, atol) = (self.tol.rtol, self.tol.atol);
        let sys = &self.sys;
        let (t, x, k1) = (self.t, self.x, self.k1);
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
            let k2 = sys.rhs(t + C2 * h, &comb_x(&x, h, &[A21], [&k1]));
            let k3 = sys.rhs(t + C3 * h, &comb_x(&x, h, &[A31, A32], [&k1, &k2]));
            let k4 = sys.rhs(
                t + C4 * h,
                &comb_x(&x, h, &[A41, A42, A43], [&k1, &k2, &k3]),
            );
            let k5 = sys.rhs(
                t + C5 * h,
                &comb_x(&x, h, &[A51, A52, A53, A54], [&k1, &k2, &k3, &k4]),
            );
            let k6 = sys.rhs(
                t + h,
                &comb_x(&x, h, &[A61, A62, A63, A64, A65], [&k1, &k2, &k3, &k4, &k5]),
            );
            let xn = comb_x(
                &x,
                h,
                &[A71, 0.0, A73, A74, A75, A76],
                [&k1, &k2, &k3, &k4, &k5, &k6],
            );
            let k7 = sys.rhs(t + h, &xn);
            let e: [f64; N] = std::array::from_fn(|i| {
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
            });
            let sc: [f64; N] = std::array::from_fn(|i| atol + rtol * x[i].abs().max(xn[i].abs()));
            let err = rms_scaled(&e, &sc);
            if err.is_finite() && err <= 1.0 {
                let diff: [f64; N] = std::array::from_fn(|i| xn[i] - x[i]);
                let bspl: [f64; N] = std::array::from_fn(|i| h * k1[i] - diff[i]);
                self.dense = Dense {
                    t,
                    h,
                    r: [
                        x,
                        diff,
                        bspl,
                        std::array::from_fn(|i| diff[i] - h * k7[i] - bspl[i]),
                        std::array::from_fn(|i| {
                            h * (D1 * k1[i]
                                + D3 * k3[i]
                                + D4 * k4[i]
                                + D5 * k5[i]
                                + D6 * k6[i]
                                + D7 * k7[i])
                        }),
                    ],
                };
                self.t_prev = t;
                self.x_prev = x;
                self.k_prev = k1;
                self.t = if clipped { self.t_stop } else { t + h };
                self.x = xn;
                self.k1 = k7;
                self.accepted += 1;
                self.h = step_after_accept(h, err, self.last_rejected, self.tol.h_max);
                self.last_rejected = false;
                return Ok(());
            }
            h = step_after_reject(h, err);
            self.last_rejected = true;
        }
    }

    /// Bisection on the dense output for `|x(s)| = bound` in the last step.
    fn crossing(&self, bound: f64) -> Option<(f64, [f64; N])> {
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // a NaN state counts as outside
        let outside = |s: f64| !(norm_sq(&self.dense.at(s)) <= bound * bound);
        let hi = bisect(self.t_prev, self.t, outside);
        Some((hi, self.dense.at(hi)))
    }
}

impl<S: OdeSystem<N>, const N: usize> DenseOutput<N> for Dopri5Stepper<S, N> {
    fn interpolate(&self, s: f64) -> [f64; N] {
        if s == self.t {
            self.x
        } else {
            self.dense.at(s)
        }
    }

    fn derivative(&self) -> &[f64; N] {
        &self.k1
    }

    fn derivative_prev(&self) -> &[f64; N] {
        &self.k_prev
    }

    fn state_prev(&self) -> &[f64; N] {
        &self.x_prev
    }
}

/// Integrate from `(t0, x0)` for `opts.duration` with adaptive
/// Dormand–Prince 5(4), sampled from the dense output.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for non-positive tolerances,
/// `sample_dt`, `h_max` or escape bound, a negative `duration`, a
/// non-finite `t0`; [`AnalysisError::TooManySteps`] when the step budget
/// runs out. An escape is not an error (see [`Trajectory::outcome`]).
pub fn dopri5<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &Dopri5Options,
) -> Result<Trajectory<N>, AnalysisError> {
    opts.tolerances.validate()?;
    require_positive("sample_dt", opts.sample_dt)?;
    require_positive("escape.max_norm", opts.escape.max_norm)?;
    require_finite("t0", t0)?;
    require_non_negative("duration", opts.duration)?;
    let t_end = t0 + opts.duration;

    let n_samples = (opts.duration / opts.sample_dt).floor() as u64;
    let mut out = Trajectory::with_capacity(n_samples.min(1 << 24) as usize + 2);
    if let Some(escape) = opts.escape.check_initial(t0, &x0) {
        out.outcome = Outcome::Escaped(escape);
        return Ok(out);
    }
    out.push(t0, x0);
    let mut next_k: u64 = 1; // index of the next sample time t0 + k sample_dt
    let sample_time = |k: u64| t0 + k as f64 * opts.sample_dt;
    let mut st = Dopri5Stepper::new(sys, t0, x0, opts.tolerances);
    st.stop_at(t_end);
    while st.t() < t_end {
        st.within_budget(opts.max_steps)?;
        let step = opts.escape.step(&mut st);
        let until = step.as_ref().map_or_else(|e| e.t, |()| st.t());
        let inside = |s: f64| step.is_ok() && s <= until || s < until;
        while next_k <= n_samples && inside(sample_time(next_k)) {
            out.push(sample_time(next_k), st.interpolate(sample_time(next_k)));
            next_k += 1;
        }
        if let Err(escape) = step {
            out.push(escape.last_t, escape.last_state);
            out.outcome = Outcome::Escaped(escape);
            return Ok(out);
        }
    }
    if out.t.last() != Some(&t_end) {
        out.push(t_end, *st.state());
    }
    Ok(out)
}

/// Hairer's `hinit`: a first step for which an explicit Euler step changes
/// the solution by about 1 % of its scale.
pub(crate) fn initial_step<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t: f64,
    x: &[f64; N],
    f0: &[f64; N],
    rtol: f64,
    atol: f64,
) -> f64 {
    let sc: [f64; N] = std::array::from_fn(|i| atol + rtol * x[i].abs());
    let d0 = rms_scaled(x, &sc);
    let d1 = rms_scaled(f0, &sc);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let x1: [f64; N] = std::array::from_fn(|i| x[i] + h0 * f0[i]);
    let f1 = sys.rhs(t + h0, &x1);
    let df: [f64; N] = std::array::from_fn(|i| f1[i] - f0[i]);
    let d2 = rms_scaled(&df, &sc) / h0;
    let m = d1.max(d2);
    let h1 = if m <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / m).powf(0.2)
    };
    let h = (100.0 * h0).min(h1);
    if h.is_finite() && h > 0.0 { h } else { 1e-6 }
}
