//! Orbit diagrams: for each value of a parameter, integrate past a
//! transient and record the local maxima of one state component and a
//! stroboscopic section; label each value escaped, periodic (period n) or
//! aperiodic; sweep the parameter with an explicit start policy.
//!
//! # Method
//! * **Integration.** Fixed-step classical RK4 ([`Rk4Stepper`], with the
//!   harmonic-forcing fast path), from `t = 0`. For a forced system the step
//!   is shrunk so that a whole number `M` of steps spans the section period
//!   `T`: `M = ⌈T / dt⌉`, `h = T / M`, and the transient and recording
//!   windows are rounded *up* to whole periods. The section is then sampled
//!   exactly on the step grid, at forcing phase `ωt ≡ 0 (mod 2π)`, and every
//!   run ends at a whole period (so a continuation can restart the next
//!   value at `t = 0` without a jump in forcing phase). For an autonomous
//!   system `h = dt` and the windows are rounded to whole steps.
//! * **Maxima.** In the recording window a sample `x_k(t_j)` with
//!   `x_k(t_{j−1}) < x_k(t_j) ≥ x_k(t_{j+1})` brackets a maximum of the
//!   component `x_k`. Its derivative `ẋ_k = f_k(t, x)` (one call of
//!   [`OdeSystem::rhs`]) picks the half-step interval where `ẋ_k` changes
//!   from `≥ 0` to `≤ 0`, and the maximum of the cubic Hermite interpolant
//!   through the values and derivatives at the two ends of that interval is
//!   taken (de Boor, *A Practical Guide to Splines*, ch. IV). The
//!   interpolant's error is `O(h⁴)` in value; see [`locate_maximum`]. If the
//!   derivative signs do not bracket (a maximum and a minimum inside one
//!   step), the vertex of the parabola through the three samples is used.
//! * **Section.** The state at the start of the recording window and after
//!   each further period `T`: `P_0, …, P_m`.
//! * **Label.** [`detect_period`]: the smallest `n ≤ max_period` (with at
//!   least `n` comparisons available) such that every section point returns
//!   within `period_tol · max(1, max_j |P_j|)` after `n` periods, over the
//!   whole recording window: [`OrbitLabel::Periodic`]`{ period: n }`;
//!   otherwise [`OrbitLabel::Aperiodic`] (chaotic, quasi-periodic, of a
//!   longer period, or not yet converged). An autonomous system has no
//!   section; its label comes from the sequence of maxima instead (period
//!   in maxima per cycle), and fewer than two maxima give
//!   [`OrbitLabel::Stationary`]. A run that leaves the escape bound is
//!   [`OrbitLabel::Escaped`] with its time; its maxima and section are
//!   empty, so an escaped value is never plotted as points.
//! * **Sweeps.** [`bifurcation`] runs one parameter's values with a
//!   [`StartPolicy`]: `Fresh` (every value from the same initial state, in
//!   parallel on rayon via [`sweep`]) or `Continuation` forward or backward
//!   (each value from the previous value's end state, sequentially via
//!   [`continuation`]), so hysteresis and coexisting attractors show up as
//!   differences between the policies instead of depending on an accident
//!   of ordering. Results are bitwise identical for any thread count.

use crate::error::{require_finite, require_positive, AnalysisError};
use crate::escape::{Escape, EscapeBound, EscapeReason, Outcome};
use crate::rk4::Rk4Stepper;
use crate::sweep::{continuation, sweep, Cancelled, Direction, SweepControl};
use crate::system::OdeSystem;

/// Options of [`orbit`].
///
/// # Options
/// * `component` — index of the state component whose maxima are recorded.
///   Default `0`.
/// * `dt` — largest RK4 step; the step used is `T / ⌈T / dt⌉` for a forced
///   system (see the module docs). Default `0.01`.
/// * `transient` — time integrated and discarded before recording, rounded
///   up to whole periods. Default `1000`.
/// * `record` — time recorded, rounded up to whole periods. Default `300`.
/// * `period` — the section period `T`. `None` (default): `2π/ω` from
///   [`OdeSystem::harmonic_forcing`], or no section for a system without
///   one. A given period should be a whole multiple of the forcing period
///   for continuation sweeps to be phase-continuous.
/// * `period_tol` — relative return distance below which the section counts
///   as periodic. Default `1e-4`: far below the spread of a chaotic or
///   quasi-periodic section (order 0.1–1 for a unit-sized attractor), above
///   what a slowly contracting periodic orbit leaves after the transient.
/// * `max_period` — the longest period looked for. Default `16`.
/// * `escape` — the escape bound. Default [`EscapeBound::default`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitOptions {
    /// Component whose maxima are recorded.
    pub component: usize,
    /// Largest step.
    pub dt: f64,
    /// Discarded time before recording.
    pub transient: f64,
    /// Recorded time.
    pub record: f64,
    /// Section period, or from the forcing.
    pub period: Option<f64>,
    /// Relative tolerance of the period detection.
    pub period_tol: f64,
    /// Longest period looked for.
    pub max_period: usize,
    /// When a run counts as escaped.
    pub escape: EscapeBound,
}

impl Default for OrbitOptions {
    fn default() -> Self {
        Self {
            component: 0,
            dt: 0.01,
            transient: 1000.0,
            record: 300.0,
            period: None,
            period_tol: 1e-3,
            max_period: 16,
            escape: EscapeBound::default(),
        }
    }
}

impl OrbitOptions {
    /// Check every option against a state dimension `n`.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option.
    pub fn validate(&self, n: usize) -> Result<(), AnalysisError> {
        require_positive("dt", self.dt)?;
        require_finite("transient", self.transient)?;
        if self.transient < 0.0 {
            return Err(AnalysisError::InvalidOption {
                option: "transient",
                value: self.transient,
                requirement: ">= 0",
            });
        }
        require_positive("record", self.record)?;
        if let Some(t) = self.period {
            require_positive("period", t)?;
        }
        require_positive("period_tol", self.period_tol)?;
        require_positive("escape.max_norm", self.escape.max_norm)?;
        if self.max_period == 0 {
            return Err(AnalysisError::InvalidOption {
                option: "max_period",
                value: 0.0,
                requirement: ">= 1",
            });
        }
        if self.component >= n {
            return Err(AnalysisError::InvalidOption {
                option: "component",
                value: self.component as f64,
                requirement: "< the state dimension",
            });
        }
        Ok(())
    }
}

/// The time grid of one [`orbit`] run, after rounding to whole periods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitGrid {
    /// The step used.
    pub h: f64,
    /// The section period `T`, if any.
    pub period: Option<f64>,
    /// Steps per period `M` (`T = M h`), if there is a section.
    pub steps_per_period: Option<u64>,
    /// Steps of the discarded transient.
    pub transient_steps: u64,
    /// Steps of the recording window.
    pub record_steps: u64,
}

impl OrbitGrid {
    /// Duration of the transient, `transient_steps · h`.
    pub fn transient_time(&self) -> f64 {
        self.transient_steps as f64 * self.h
    }

    /// Duration of the recording window, `record_steps · h`.
    pub fn record_time(&self) -> f64 {
        self.record_steps as f64 * self.h
    }
}

/// The grid [`orbit`] would use for `sys` and `opts`.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options, or if the system's
/// forcing frequency (used when `opts.period` is `None`) is not finite and
/// non-zero.
pub fn orbit_grid<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    opts: &OrbitOptions,
) -> Result<OrbitGrid, AnalysisError> {
    opts.validate(N)?;
    let period = match opts.period {
        Some(t) => Some(t),
        None => match sys.harmonic_forcing() {
            Some(w) => {
                let t = std::f64::consts::TAU / w.abs();
                require_positive("harmonic_forcing (2π/|ω|)", t)?;
                Some(t)
            }
            None => None,
        },
    };
    // whole periods: a relative slack keeps 1000.0000000001 periods from
    // becoming 1001 through rounding in the division
    let whole = |time: f64, unit: f64| -> u64 { (time / unit * (1.0 - 1e-12)).ceil() as u64 };
    // a window too long to count in steps is a bad option, not an overflow
    let steps = |option: &'static str, value: f64, periods: u64, m: u64| {
        periods
            .checked_mul(m)
            .filter(|&n| n < 1 << 53)
            .ok_or(AnalysisError::InvalidOption {
                option,
                value,
                requirement: "at most 2^53 steps",
            })
    };
    Ok(match period {
        Some(t) => {
            let m = whole(t, opts.dt).max(1);
            let h = t / m as f64;
            OrbitGrid {
                h,
                period: Some(t),
                steps_per_period: Some(m),
                transient_steps: steps("transient", opts.transient, whole(opts.transient, t), m)?,
                record_steps: steps("record", opts.record, whole(opts.record, t).max(1), m)?,
            }
        }
        None => OrbitGrid {
            h: opts.dt,
            period: None,
            steps_per_period: None,
            transient_steps: steps(
                "transient",
                opts.transient,
                (opts.transient / opts.dt).round() as u64,
                1,
            )?,
            record_steps: steps(
                "record",
                opts.record,
                ((opts.record / opts.dt).round() as u64).max(1),
                1,
            )?,
        },
    })
}

/// A local maximum of the recorded component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maximum {
    /// Its time (located between steps).
    pub t: f64,
    /// Its value.
    pub value: f64,
}

/// The cheap classification of one parameter value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OrbitLabel {
    /// The run left the escape bound at time `t` (counted from the start of
    /// this value's run).
    Escaped {
        /// Escape time.
        t: f64,
    },
    /// The section (or, for an autonomous system, the maxima sequence)
    /// repeats after `period` periods (maxima) within the tolerance.
    Periodic {
        /// The smallest period found.
        period: usize,
    },
    /// No period up to `max_period` within the tolerance: chaotic,
    /// quasi-periodic, of a longer period, or not yet converged.
    Aperiodic,
    /// Autonomous systems only: fewer than two maxima in the recording
    /// window (the component settled, e.g. at an equilibrium).
    Stationary,
}

impl OrbitLabel {
    /// The period, for a periodic label.
    pub fn period(&self) -> Option<usize> {
        match self {
            OrbitLabel::Periodic { period } => Some(*period),
            _ => None,
        }
    }

    /// True for [`OrbitLabel::Escaped`].
    pub fn is_escaped(&self) -> bool {
        matches!(self, OrbitLabel::Escaped { .. })
    }

    /// Short name: `escaped`, `periodic`, `aperiodic`, `stationary`.
    pub fn name(&self) -> &'static str {
        match self {
            OrbitLabel::Escaped { .. } => "escaped",
            OrbitLabel::Periodic { .. } => "periodic",
            OrbitLabel::Aperiodic => "aperiodic",
            OrbitLabel::Stationary => "stationary",
        }
    }
}

impl std::fmt::Display for OrbitLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OrbitLabel::Escaped { t } => write!(f, "escaped at t = {t}"),
            OrbitLabel::Periodic { period } => write!(f, "period {period}"),
            other => f.write_str(other.name()),
        }
    }
}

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
    /// Completed or escaped.
    pub outcome: Outcome<N>,
    /// The final state (on escape: the last finite state).
    pub end: [f64; N],
    /// The grid used (step, period, window lengths).
    pub grid: OrbitGrid,
    /// True if this run started from the previous value's end state (a
    /// continuation), false if from the initial state.
    pub continued: bool,
}

impl<const N: usize> Orbit<N> {
    /// Smallest and largest maximum, if any.
    pub fn maxima_range(&self) -> Option<(f64, f64)> {
        let mut it = self.maxima.iter().map(|m| m.value);
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), v| (lo.min(v), hi.max(v))))
    }
}

/// Locate the maximum of the cubic Hermite interpolant of a function on
/// `[t0, t0 + h]` with values `y0`, `y1` and derivatives `d0 ≥ 0 ≥ d1` at
/// the ends.
///
/// # Method
/// With `s = (t − t0)/h`, `m_i = h d_i`, `Δ = y1 − y0`, the interpolant is
/// `p(s) = y0 + m0 s + (3Δ − 2m0 − m1) s² + (m0 + m1 − 2Δ) s³`. Its critical
/// points solve the quadratic `p′(s) = 0` (numerically stable root
/// formula); the largest of `p` at the critical points in `[0, 1]` and at
/// the ends is returned. For a smooth function the value is accurate to
/// `h⁴ max|y⁗| / 384` and the location to `O(h³)`.
pub fn locate_maximum(t0: f64, h: f64, y0: f64, d0: f64, y1: f64, d1: f64) -> Maximum {
    let (m0, m1, dy) = (h * d0, h * d1, y1 - y0);
    let c2 = 3.0 * dy - 2.0 * m0 - m1;
    let c3 = m0 + m1 - 2.0 * dy;
    let p = |s: f64| y0 + s * (m0 + s * (c2 + s * c3));
    // p'(s) = a s² + b s + c
    let (a, b, c) = (3.0 * c3, 2.0 * c2, m0);
    let mut best = if y1 > y0 { (1.0, y1) } else { (0.0, y0) };
    let mut consider = |s: f64| {
        if (0.0..=1.0).contains(&s) {
            let v = p(s);
            if v > best.1 {
                best = (s, v);
            }
        }
    };
    if a == 0.0 {
        if b != 0.0 {
            consider(-c / b);
        }
    } else {
        let disc = (b * b - 4.0 * a * c).max(0.0);
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        consider(q / a);
        if q != 0.0 {
            consider(c / q);
        }
    }
    Maximum {
        t: t0 + best.0 * h,
        value: best.1,
    }
}

/// The vertex of the parabola through `(t_b − h, ya)`, `(t_b, yb)`,
/// `(t_b + h, yc)` with `ya < yb ≥ yc`.
fn parabola_maximum(tb: f64, h: f64, ya: f64, yb: f64, yc: f64) -> Maximum {
    let curv = ya - 2.0 * yb + yc;
    if curv >= 0.0 {
        return Maximum { t: tb, value: yb };
    }
    let s = ((ya - yc) / (2.0 * curv)).clamp(-1.0, 1.0);
    Maximum {
        t: tb + s * h,
        value: yb - (yc - ya) * (yc - ya) / (8.0 * curv),
    }
}

/// A sample bracketing a maximum was seen: `xa, xb, xc` at steps
/// `n − 2, n − 1, n`. Locate it between the samples.
#[cold]
#[inline(never)]
fn refine<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    k: usize,
    n: u64,
    h: f64,
    xs: (&[f64; N], &[f64; N], &[f64; N]),
) -> Maximum {
    let (xa, xb, xc) = xs;
    let t_of = |j: u64| j as f64 * h;
    let (ta, tb, tc) = (t_of(n - 2), t_of(n - 1), t_of(n));
    let db = sys.rhs(tb, xb)[k];
    if db >= 0.0 {
        let dc = sys.rhs(tc, xc)[k];
        if dc <= 0.0 && db.is_finite() && dc.is_finite() {
            return locate_maximum(tb, tc - tb, xb[k], db, xc[k], dc);
        }
    } else {
        let da = sys.rhs(ta, xa)[k];
        if da >= 0.0 && da.is_finite() && db.is_finite() {
            return locate_maximum(ta, tb - ta, xa[k], da, xb[k], db);
        }
    }
    parabola_maximum(tb, h, xa[k], xb[k], xc[k])
}

/// Smallest period of a sequence of points, and the return distance behind
/// the answer.
///
/// For `n = 1, 2, …, max_period` with `2n ≤ len` (at least `n`
/// comparisons), the relative return distance is
/// `d_n = max_j |P_{j+n} − P_j| / max(1, max_j |P_j|)` (Euclidean norm,
/// over the whole sequence). Returns `(Some(n), Some(d_n))` for the first
/// `n` with `d_n ≤ tol`, else `(None, Some(min_n d_n))`, or `(None, None)`
/// if the sequence is too short to compare anything.
pub fn detect_period<const M: usize>(
    points: &[[f64; M]],
    max_period: usize,
    tol: f64,
) -> (Option<usize>, Option<f64>) {
    let norm = |v: &[f64; M]| v.iter().map(|c| c * c).sum::<f64>().sqrt();
    let scale = points.iter().map(norm).fold(1.0, f64::max);
    let mut closest: Option<f64> = None;
    for n in 1..=max_period.min(points.len() / 2) {
        let d = (0..points.len() - n)
            .map(|j| {
                let (a, b) = (&points[j + n], &points[j]);
                (0..M)
                    .map(|i| (a[i] - b[i]) * (a[i] - b[i]))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0, f64::max)
            / scale;
        if d <= tol {
            return (Some(n), Some(d));
        }
        closest = Some(closest.map_or(d, |c: f64| c.min(d)));
    }
    (None, closest)
}

/// Integrate `sys` from `x0` at `t = 0` past the transient, record maxima
/// of `opts.component` and the stroboscopic section, and label the run.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options (see [`orbit_grid`]).
/// An escape is not an error: it is the label [`OrbitLabel::Escaped`] and
/// the [`Orbit::outcome`].
pub fn orbit<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    x0: [f64; N],
    opts: &OrbitOptions,
) -> Result<Orbit<N>, AnalysisError> {
    let grid = orbit_grid(sys, opts)?;
    Ok(run(sys, x0, opts, grid, false))
}

fn escaped<const N: usize>(grid: OrbitGrid, continued: bool, escape: Escape<N>) -> Orbit<N> {
    Orbit {
        maxima: Vec::new(),
        section: Vec::new(),
        label: OrbitLabel::Escaped { t: escape.t },
        return_distance: None,
        outcome: Outcome::Escaped(escape),
        end: escape.last_state,
        grid,
        continued,
    }
}

/// The escape seen after a step from `(t_prev, x_prev)` to `(t, x)`.
#[cold]
fn escape_at<const N: usize>(
    reason: EscapeReason,
    t_prev: f64,
    x_prev: [f64; N],
    t: f64,
    x: [f64; N],
) -> Escape<N> {
    let (last_t, last_state) = match reason {
        EscapeReason::NonFinite => (t_prev, x_prev),
        _ => (t, x),
    };
    Escape {
        t,
        last_t,
        last_state,
        reason,
    }
}

fn run<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    x0: [f64; N],
    opts: &OrbitOptions,
    grid: OrbitGrid,
    continued: bool,
) -> Orbit<N> {
    let bound = opts.escape;
    let k = opts.component;
    let h = grid.h;
    if let Some(reason) = bound.check(&x0) {
        return escaped(grid, continued, escape_at(reason, 0.0, x0, 0.0, x0));
    }
    let mut st = Rk4Stepper::new(sys, 0.0, x0, h);
    let t_of = |n: u64| n as f64 * h;

    // transient
    let mut prev = x0;
    for _ in 0..grid.transient_steps {
        st.step();
        let x = *st.state();
        if let Some(reason) = bound.check(&x) {
            let n = st.steps();
            return escaped(
                grid,
                continued,
                escape_at(reason, t_of(n - 1), prev, t_of(n), x),
            );
        }
        prev = x;
    }

    // recording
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
        st.step();
        let xc = *st.state();
        let n = st.steps();
        if let Some(reason) = bound.check(&xc) {
            return escaped(
                grid,
                continued,
                escape_at(reason, t_of(n - 1), xb, t_of(n), xc),
            );
        }
        if xa[k] < xb[k] && xb[k] >= xc[k] {
            maxima.push(refine(sys, k, n, h, (&xa, &xb, &xc)));
        }
        xa = xb;
        xb = xc;
        countdown -= 1;
        if countdown == 0 {
            section.push(xc);
            countdown = strobe.unwrap_or(u64::MAX);
        }
    }

    let (label, return_distance) = if strobe.is_some() {
        let (p, d) = detect_period(&section, opts.max_period, opts.period_tol);
        (
            p.map_or(OrbitLabel::Aperiodic, |period| OrbitLabel::Periodic {
                period,
            }),
            d,
        )
    } else if maxima.len() < 2 {
        (OrbitLabel::Stationary, None)
    } else {
        let seq: Vec<[f64; 1]> = maxima.iter().map(|m| [m.value]).collect();
        let (p, d) = detect_period(&seq, opts.max_period, opts.period_tol);
        (
            p.map_or(OrbitLabel::Aperiodic, |period| OrbitLabel::Periodic {
                period,
            }),
            d,
        )
    };
    Orbit {
        maxima,
        section,
        label,
        return_distance,
        outcome: Outcome::Completed,
        end: *st.state(),
        grid,
        continued,
    }
}

/// Where each parameter value of a [`bifurcation`] sweep starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StartPolicy {
    /// Every value from the same initial state (independent; parallel).
    Fresh,
    /// Each value from the previous value's end state, walking the values
    /// in the given direction (sequential). The first value, and any value
    /// after an escape, starts from the initial state.
    Continuation(Direction),
}

impl StartPolicy {
    /// `fresh`, `forward` or `backward`.
    pub fn name(&self) -> &'static str {
        match self {
            StartPolicy::Fresh => "fresh",
            StartPolicy::Continuation(Direction::Forward) => "forward",
            StartPolicy::Continuation(Direction::Backward) => "backward",
        }
    }

    /// The three policies: fresh, forward, backward.
    pub const ALL: [StartPolicy; 3] = [
        StartPolicy::Fresh,
        StartPolicy::Continuation(Direction::Forward),
        StartPolicy::Continuation(Direction::Backward),
    ];
}

/// Options of [`bifurcation`].
///
/// # Options
/// * `orbit` — per-value options. Default [`OrbitOptions::default`].
/// * `start` — the start policy. Default [`StartPolicy::Fresh`].
/// * `continued_transient` — transient for a value that starts from the
///   previous value's end state (already on, or next to, an attractor).
///   `None` (default): `orbit.transient`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BifurcationOptions {
    /// Per-value options.
    pub orbit: OrbitOptions,
    /// Where each value starts.
    pub start: StartPolicy,
    /// Transient of continued values, or the full one.
    pub continued_transient: Option<f64>,
}

impl Default for BifurcationOptions {
    fn default() -> Self {
        Self {
            orbit: OrbitOptions::default(),
            start: StartPolicy::Fresh,
            continued_transient: None,
        }
    }
}

/// Why a [`bifurcation`] sweep returned no result.
#[derive(Debug, Clone, PartialEq)]
pub enum BifurcationError {
    /// An option is invalid for every value.
    Options(AnalysisError),
    /// The system made for one value rejected the options (e.g. its forcing
    /// frequency is zero).
    AtValue {
        /// Index of the value.
        index: usize,
        /// The value.
        value: f64,
        /// What was wrong.
        error: AnalysisError,
    },
    /// The sweep was cancelled through its [`SweepControl`].
    Cancelled,
}

impl std::fmt::Display for BifurcationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BifurcationError::Options(e) => write!(f, "{e}"),
            BifurcationError::AtValue {
                index,
                value,
                error,
            } => {
                write!(f, "at parameter value #{index} = {value}: {error}")
            }
            BifurcationError::Cancelled => f.write_str("bifurcation sweep cancelled"),
        }
    }
}

impl std::error::Error for BifurcationError {}

impl From<Cancelled> for BifurcationError {
    fn from(_: Cancelled) -> Self {
        BifurcationError::Cancelled
    }
}

/// An orbit diagram: [`orbit`] at each of `values`, with the system
/// `make(value)`, starting as `opts.start` says. Results are in the order of
/// `values` whatever the direction.
///
/// # Errors
/// [`BifurcationError::Options`] for bad options (before anything runs),
/// [`BifurcationError::AtValue`] for the first value whose system rejects
/// them, [`BifurcationError::Cancelled`] if `ctl` cancelled the sweep.
pub fn bifurcation<S, F, const N: usize>(
    values: &[f64],
    make: F,
    x0: [f64; N],
    opts: &BifurcationOptions,
    ctl: &SweepControl<'_>,
) -> Result<Vec<Orbit<N>>, BifurcationError>
where
    S: OdeSystem<N>,
    F: Fn(f64) -> S + Sync,
{
    let fresh_opts = opts.orbit;
    fresh_opts.validate(N).map_err(BifurcationError::Options)?;
    let continued_opts = OrbitOptions {
        transient: opts.continued_transient.unwrap_or(fresh_opts.transient),
        ..fresh_opts
    };
    continued_opts
        .validate(N)
        .map_err(|e| match e {
            AnalysisError::InvalidOption {
                value, requirement, ..
            } => AnalysisError::InvalidOption {
                option: "continued_transient",
                value,
                requirement,
            },
            other => other,
        })
        .map_err(BifurcationError::Options)?;
    let one = |v: f64, start: Option<[f64; N]>| -> Result<Orbit<N>, AnalysisError> {
        let sys = make(v);
        match start {
            Some(x) => Ok(run(
                &sys,
                x,
                &continued_opts,
                orbit_grid(&sys, &continued_opts)?,
                true,
            )),
            None => Ok(run(
                &sys,
                x0,
                &fresh_opts,
                orbit_grid(&sys, &fresh_opts)?,
                false,
            )),
        }
    };
    let results: Vec<Result<Orbit<N>, AnalysisError>> = match opts.start {
        StartPolicy::Fresh => sweep(values, |_, v| one(v, None), ctl)?,
        StartPolicy::Continuation(direction) => continuation(
            values,
            None,
            direction,
            |_, v, start| {
                let r = one(v, start);
                let next = match &r {
                    Ok(o) if o.outcome.is_completed() => Some(o.end),
                    _ => None,
                };
                (r, next)
            },
            ctl,
        )?,
    };
    results
        .into_iter()
        .enumerate()
        .map(|(index, r)| {
            r.map_err(|error| BifurcationError::AtValue {
                index,
                value: values[index],
                error,
            })
        })
        .collect()
}

/// A maximal run of consecutive values with the same kind of label (and,
/// for periodic labels, the same period).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelRun {
    /// Index of the first value of the run.
    pub first: usize,
    /// Index of the last value of the run (inclusive).
    pub last: usize,
    /// The label (for escapes: the first value's).
    pub label: OrbitLabel,
}

/// Compress per-value labels into runs, e.g. to read off a period-doubling
/// sequence `period 1 → period 2 → period 4` along a sweep. Escape times
/// are ignored when comparing labels.
pub fn label_runs<'a>(labels: impl IntoIterator<Item = &'a OrbitLabel>) -> Vec<LabelRun> {
    let same = |a: &OrbitLabel, b: &OrbitLabel| match (a, b) {
        (OrbitLabel::Escaped { .. }, OrbitLabel::Escaped { .. }) => true,
        _ => a == b,
    };
    let mut runs: Vec<LabelRun> = Vec::new();
    for (i, l) in labels.into_iter().enumerate() {
        match runs.last_mut() {
            Some(r) if same(&r.label, l) => r.last = i,
            _ => runs.push(LabelRun {
                first: i,
                last: i,
                label: *l,
            }),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_periods_survive_rounding() {
        struct Forced;
        impl OdeSystem<1> for Forced {
            fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] {
                [-x[0] + t.sin()]
            }
            fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] {
                [[-1.0]]
            }
            fn harmonic_forcing(&self) -> Option<f64> {
                Some(1.0)
            }
        }
        let tau = std::f64::consts::TAU;
        let opts = OrbitOptions {
            transient: 3.0 * tau,
            record: 2.0 * tau,
            ..Default::default()
        };
        let g = orbit_grid(&Forced, &opts).unwrap();
        let m = g.steps_per_period.unwrap();
        assert_eq!(m, 629);
        assert_eq!(g.transient_steps, 3 * m);
        assert_eq!(g.record_steps, 2 * m);
        assert!(g.h <= 0.01);
    }

    #[test]
    fn label_runs_compress() {
        use OrbitLabel::*;
        let labels = [
            Periodic { period: 1 },
            Periodic { period: 1 },
            Periodic { period: 2 },
            Escaped { t: 1.0 },
            Escaped { t: 2.0 },
            Aperiodic,
        ];
        let runs = label_runs(&labels);
        let spans: Vec<(usize, usize, &str)> = runs
            .iter()
            .map(|r| (r.first, r.last, r.label.name()))
            .collect();
        assert_eq!(
            spans,
            vec![
                (0, 1, "periodic"),
                (2, 2, "periodic"),
                (3, 4, "escaped"),
                (5, 5, "aperiodic")
            ]
        );
    }

    #[test]
    fn bad_options_are_named() {
        let e = OrbitOptions {
            component: 3,
            ..Default::default()
        }
        .validate(2)
        .unwrap_err();
        assert!(e.to_string().contains("component"), "{e}");
        let e = OrbitOptions {
            transient: -1.0,
            ..Default::default()
        }
        .validate(2)
        .unwrap_err();
        assert!(e.to_string().contains("transient"), "{e}");
        let long = OrbitOptions {
            record: 1e300,
            ..Default::default()
        };
        let e = orbit_grid(&Oscillator, &long).unwrap_err();
        assert!(e.to_string().contains("record"), "{e}");
    }

    struct Oscillator;
    impl OdeSystem<2> for Oscillator {
        fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
            [x[1], -x[0]]
        }
        fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
            [[0.0, 1.0], [-1.0, 0.0]]
        }
    }
}
