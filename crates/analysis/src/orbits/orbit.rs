//! One orbit run: integrate past a transient, record the local maxima of
//! one state component and a stroboscopic section, and label the run
//! escaped, periodic (period n), aperiodic or stationary.
//!
//! # Method
//! * **Integration.** Fixed-step classical RK4 ([`Rk4Stepper`], with the
//!   `sin`/`cos` fast path) or adaptive DOPRI5 ([`Dopri5Stepper`], dense
//!   output), from `(t0, x0)`. For a forced system (one with a
//!   [`forcing_period`](OdeSystem::forcing_period), or a given `period`)
//!   the step is shrunk so that a whole number `M` of steps spans the
//!   section period `T`: `M = ⌈T / dt⌉`, `h = T / M`, and the transient and
//!   recording windows are rounded *up* to whole periods. The section is
//!   then sampled exactly on the step grid, at forcing phase `ωt ≡ 0
//!   (mod 2π)` when `t0` is a whole number of periods, and every run ends
//!   at a whole period (so a continuation can restart the next value at
//!   `t0` without a jump in forcing phase). For an autonomous system
//!   `h = dt` and the windows are rounded to whole steps.
//! * **Maxima.** [`crate::orbits::extrema`]: located between samples by cubic
//!   Hermite interpolation.
//! * **Section.** The state at the start of the recording window and after
//!   each further period `T`: `P_0, …, P_m`.
//! * **Label.** [`detect_period`] on the section: the smallest
//!   `n ≤ max_period` with every point returning within `period_tol` after
//!   `n` periods gives [`OrbitLabel::Periodic`]`{ period: n }`; otherwise
//!   [`OrbitLabel::Aperiodic`] (chaotic, quasi-periodic, of a longer period,
//!   or not yet converged: the label alone does not say which). An
//!   autonomous system has no section; its label comes from the sequence
//!   of maxima instead (period in maxima per cycle), and fewer than two
//!   maxima give [`OrbitLabel::Stationary`]. A run that leaves the escape
//!   bound is [`OrbitLabel::Escaped`] (its time in [`Orbit::escape`]); its maxima and section
//!   are empty, so an escaped value is never plotted as points.

use crate::base::error::{AnalysisError, require_finite, require_finite_state};
use crate::integrate::dopri5::{Dopri5Stepper, Dopri5Tolerances};
use crate::integrate::escape::EscapeBound;
use crate::integrate::outcome::{Escape, Outcome};
use crate::integrate::rk4::Rk4Stepper;
use crate::integrate::stepper::{DenseOutput, Stepper};
use crate::orbits::extrema::{Maximum, locate_maximum, refine};
use crate::orbits::grid::{OrbitGrid, OrbitIntegrator, OrbitOptions, orbit_grid};
use crate::orbits::period::{OrbitLabel, detect_period};
use crate::system::traits::OdeSystem;

/// What [`orbit`] found for one parameter value.
#[derive(Debug, Clone, PartialEq)]
pub struct Orbit<const N: usize> {
    /// Local maxima of the component in the recording window, in time
    /// order (empty if the run escaped).
    pub maxima: Vec<Maximum>,
    /// Stroboscopic section `P_0, …, P_m` (empty if the run escaped or the
    /// system has no period).
    pub section: Vec<[f64; N]>,
    /// Escaped / periodic / aperiodic / stationary.
    pub label: OrbitLabel,
    /// The relative return distance behind the label (see
    /// [`detect_period`]): at the detected period for a periodic label, the
    /// smallest over the periods tried otherwise; `None` if nothing could be
    /// compared.
    pub return_distance: Option<f64>,
    /// The escape, for an escaped run (time, reason, last finite state).
    pub escape: Option<Escape<N>>,
    /// The final state (on escape: the last finite state).
    pub end: [f64; N],
    /// The grid used (step, period, window lengths).
    pub grid: OrbitGrid,
    /// True if this run started from the previous value's end state (a
    /// continuation), false if from the initial state.
    pub continued: bool,
}

impl<const N: usize> Orbit<N> {
    /// Completed or escaped, as an integration [`Outcome`].
    pub fn outcome(&self) -> Outcome<N> {
        self.escape.map_or(Outcome::Completed, Outcome::Escaped)
    }

    /// When the run escaped, if it did.
    pub fn escape_time(&self) -> Option<f64> {
        self.escape.map(|e| e.t)
    }

    /// Smallest and largest maximum, if any.
    pub fn maxima_range(&self) -> Option<(f64, f64)> {
        let mut it = self.maxima.iter().map(|m| m.value);
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), v| (lo.min(v), hi.max(v))))
    }
}

/// Integrate `sys` from `(t0, x0)` past the transient, record maxima of
/// `opts.component` and the stroboscopic section, and label the run. For a
/// forced system `t0` should be a whole multiple of the section period, so
/// that the section is at forcing phase 0.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options (see [`orbit_grid`]) or
/// a non-finite `t0`/`x0`; [`AnalysisError::TooManySteps`] if the adaptive
/// integrator exhausts its budget. An escape is not an error: it is the
/// label [`OrbitLabel::Escaped`] with its [`Orbit::escape`].
pub fn orbit<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &OrbitOptions,
) -> Result<Orbit<N>, AnalysisError> {
    require_finite("t0", t0)?;
    require_finite_state(&x0)?;
    let grid = orbit_grid(sys, opts)?;
    run(sys, t0, x0, opts, grid, false)
}

pub(crate) fn escaped<const N: usize>(
    grid: OrbitGrid,
    continued: bool,
    escape: Escape<N>,
) -> Orbit<N> {
    Orbit {
        maxima: Vec::new(),
        section: Vec::new(),
        label: OrbitLabel::Escaped,
        return_distance: None,
        escape: Some(escape),
        end: escape.last_state,
        grid,
        continued,
    }
}

/// One run on `grid` from `(t0, x0)`, with the integrator of `opts`.
pub(crate) fn run<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &OrbitOptions,
    grid: OrbitGrid,
    continued: bool,
) -> Result<Orbit<N>, AnalysisError> {
    if let Some(e) = opts.escape.check_initial(t0, &x0) {
        return Ok(escaped(grid, continued, e));
    }
    match opts.integrator {
        OrbitIntegrator::Rk4 => Ok(run_rk4(sys, t0, x0, opts, grid, continued)),
        OrbitIntegrator::Dopri5(tol) => run_dopri5(sys, t0, x0, opts, tol, grid, continued),
    }
}

fn run_rk4<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &OrbitOptions,
    grid: OrbitGrid,
    continued: bool,
) -> Orbit<N> {
    let bound = opts.escape;
    let mut st = Rk4Stepper::new(sys, t0, x0, grid.h);

    // transient
    for _ in 0..grid.transient_steps {
        if let Err(e) = bound.step(&mut st) {
            return escaped(grid, continued, e);
        }
    }

    record_rk4(&mut st, sys, t0, opts, grid, continued, |_| {})
}

/// The recording window of a fixed-step run on `grid`, from wherever `st`
/// stands (the end of the transient): maxima, section and label, calling
/// `each` after every step. `st` must step on the grid (`t0 + n h`), e.g. an
/// [`Rk4Stepper`] or a [`TangentStepper`](crate::TangentStepper) built on
/// the same grid, which advance the state bit for bit alike.
pub(crate) fn record_rk4<St, S, const N: usize>(
    st: &mut St,
    sys: &S,
    t0: f64,
    opts: &OrbitOptions,
    grid: OrbitGrid,
    continued: bool,
    mut each: impl FnMut(&mut St),
) -> Orbit<N>
where
    St: Stepper<N>,
    S: OdeSystem<N> + ?Sized,
{
    let bound = opts.escape;
    let k = opts.component;
    let h = grid.h;
    let strobe = grid.steps_per_period;
    let mut section =
        Vec::with_capacity(strobe.map_or(0, |m| (grid.record_steps / m) as usize + 1));
    let mut maxima = Vec::new();
    let start = *st.state();
    if strobe.is_some() {
        section.push(start);
    }
    let mut countdown = strobe.unwrap_or(u64::MAX);
    // xa, xb, xc = states at steps n-2, n-1, n. Starting with xa = xb makes
    // the strict `<` below reject the window's first sample as a maximum.
    let (mut xa, mut xb) = (start, start);
    for _ in 0..grid.record_steps {
        if let Err(e) = bound.step(st) {
            return escaped(grid, continued, e);
        }
        each(st);
        let xc = *st.state();
        if xa[k] < xb[k] && xb[k] >= xc[k] {
            maxima.push(refine(sys, k, (t0, st.steps(), h), (&xa, &xb, &xc)));
        }
        xa = xb;
        xb = xc;
        countdown -= 1;
        if countdown == 0 {
            section.push(xc);
            countdown = strobe.unwrap_or(u64::MAX);
        }
    }
    finish(maxima, section, opts, grid, *st.state(), continued)
}

/// The adaptive run: the same windows in time (whole periods), sections at
/// `t_rec + j T` and maxima wherever `ẋ_k` changes sign from `> 0` to
/// `≤ 0` across a step, both from the dense output.
fn run_dopri5<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &OrbitOptions,
    tol: Dopri5Tolerances,
    grid: OrbitGrid,
    continued: bool,
) -> Result<Orbit<N>, AnalysisError> {
    /// Attempts allowed per grid step (accepted and rejected).
    const BUDGET_PER_GRID_STEP: u64 = 100;
    let bound = opts.escape;
    let k = opts.component;
    let tol = Dopri5Tolerances {
        h_max: tol.h_max.min(grid.h),
        ..tol
    };
    let budget =
        (grid.transient_steps + grid.record_steps + 1).saturating_mul(BUDGET_PER_GRID_STEP);
    let t_rec = t0 + grid.transient_time();
    let t_end = t_rec + grid.record_time();
    let mut st = Dopri5Stepper::new(sys, t0, x0, tol);
    if let Some(e) = advance_to(&mut st, t_rec, budget, &bound, |_| {})? {
        return Ok(escaped(grid, continued, e));
    }
    let period = grid.period;
    let mut section = Vec::new();
    let mut maxima = Vec::new();
    if period.is_some() {
        section.push(*st.state());
    }
    let mut next_j: u64 = 1;
    let escape = advance_to(&mut st, t_end, budget, &bound, |st| {
        let (ta, tb) = (st.t_prev(), st.t());
        let (da, db) = (st.derivative_prev()[k], st.derivative()[k]);
        if da > 0.0 && db <= 0.0 {
            let (ya, yb) = (st.state_prev()[k], st.state()[k]);
            maxima.push(locate_maximum(ta, tb - ta, ya, da, yb, db));
        }
        if let Some(tp) = period {
            while next_j as f64 * tp + t_rec <= tb * (1.0 + 1e-15) {
                let ts = (next_j as f64 * tp + t_rec).min(tb);
                section.push(st.interpolate(ts));
                next_j += 1;
            }
        }
    })?;
    if let Some(e) = escape {
        return Ok(escaped(grid, continued, e));
    }
    Ok(finish(maxima, section, opts, grid, *st.state(), continued))
}

/// Step `st` to `t_stop` exactly, calling `each` after every accepted step.
/// `Ok(Some(escape))` if it escaped on the way.
fn advance_to<S: OdeSystem<N>, const N: usize>(
    st: &mut Dopri5Stepper<S, N>,
    t_stop: f64,
    budget: u64,
    bound: &EscapeBound,
    mut each: impl FnMut(&Dopri5Stepper<S, N>),
) -> Result<Option<Escape<N>>, AnalysisError> {
    st.stop_at(t_stop);
    while st.t() < t_stop {
        st.within_budget(budget)?;
        if let Err(e) = bound.step(st) {
            return Ok(Some(e));
        }
        each(st);
    }
    Ok(None)
}

/// Label a finished run from its section (forced) or maxima (autonomous).
fn finish<const N: usize>(
    maxima: Vec<Maximum>,
    section: Vec<[f64; N]>,
    opts: &OrbitOptions,
    grid: OrbitGrid,
    end: [f64; N],
    continued: bool,
) -> Orbit<N> {
    let periodic = |p: Option<usize>| {
        p.map_or(OrbitLabel::Aperiodic, |period| OrbitLabel::Periodic {
            period,
        })
    };
    let (label, return_distance) = if grid.period.is_some() {
        let (p, d) = detect_period(&section, opts.max_period, opts.period_tol);
        (periodic(p), d)
    } else if maxima.len() < 2 {
        (OrbitLabel::Stationary, None)
    } else {
        let seq: Vec<[f64; 1]> = maxima.iter().map(|m| [m.value]).collect();
        let (p, d) = detect_period(&seq, opts.max_period, opts.period_tol);
        (periodic(p), d)
    };
    Orbit {
        maxima,
        section,
        label,
        return_distance,
        escape: None,
        end,
        grid,
        continued,
    }
}
