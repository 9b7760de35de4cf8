//! The step grid of one orbit run: its options ([`OrbitOptions`]: step,
//! windows and their unit, section period, tolerance, integrator) and the
//! whole-period grid they give ([`orbit_grid`]: `M = ⌈T / dt⌉` steps a
//! period, `h = T / M`, windows rounded up to whole periods), the one place
//! a window becomes steps.

use crate::base::error::{AnalysisError, require_non_negative, require_positive};
use crate::integrate::dopri5::Dopri5Tolerances;
use crate::integrate::escape::EscapeBound;
use crate::system::traits::OdeSystem;

/// Options of [`orbit`](crate::orbit()).
///
/// # Options
/// * `component` — index of the state component whose maxima are recorded.
///   Default `0`.
/// * `dt` — largest RK4 step; the step used is `T / ⌈T / dt⌉` for a forced
///   system (see the module docs). Default `0.01`.
/// * `transient` — time integrated and discarded before recording, rounded
///   up to whole periods. Default `1000`.
/// * `record` — time recorded, rounded up to whole periods. Default `300`.
/// * `windows` — the unit of `transient` and `record`:
///   [`WindowUnit::Time`] (default, as above) or [`WindowUnit::Periods`]
///   (whole section periods, so that one setting means the same number of
///   periods at every forcing frequency of a sweep or a plane in ω).
/// * `period` — the section period `T`. `None` (default): the system's
///   [`OdeSystem::forcing_period`], or no section for a system without
///   one. A given period should be a whole multiple of the forcing period
///   for continuation sweeps to be phase-continuous.
/// * `period_tol` — relative return distance below which the section counts
///   as periodic. Default `1e-3`: far below the spread of a chaotic or
///   quasi-periodic section (order 0.1–1 for a unit-sized attractor), above
///   what a slowly contracting periodic orbit leaves after the transient.
/// * `max_period` — the longest period looked for. Default `16`.
/// * `escape` — the escape bound. Default [`EscapeBound::default`].
/// * `integrator` — [`OrbitIntegrator::Rk4`] (default: fixed step on the
///   grid above) or [`OrbitIntegrator::Dopri5`] (adaptive, with `dt` as its
///   largest step; maxima and section points read from its dense output).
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
    /// The integrator.
    pub integrator: OrbitIntegrator,
    /// The unit of `transient` and `record`.
    pub windows: WindowUnit,
}

/// The unit of [`OrbitOptions::transient`] and [`OrbitOptions::record`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WindowUnit {
    /// Time units; on a forced grid each window is rounded up to whole
    /// section periods.
    #[default]
    Time,
    /// Whole section periods: `transient = 200.0` is `200 T` for whatever
    /// period `T` the system has. Needs a section (`period`, or a forced
    /// system), and whole numbers (`record ≥ 1`).
    Periods,
}

impl WindowUnit {
    /// `"time"` or `"periods"`.
    pub fn name(self) -> &'static str {
        match self {
            WindowUnit::Time => "time",
            WindowUnit::Periods => "periods",
        }
    }
}

/// The integrator of an [`orbit`](crate::orbit()) run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum OrbitIntegrator {
    /// Fixed-step RK4 on the step grid of [`OrbitGrid`] (sections exactly
    /// on the grid).
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with these tolerances (its `h_max` is
    /// lowered to the grid step `h`); sections and maxima from the dense
    /// output.
    Dopri5(Dopri5Tolerances),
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
            integrator: OrbitIntegrator::Rk4,
            windows: WindowUnit::Time,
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
        require_non_negative("transient", self.transient)?;
        require_positive("record", self.record)?;
        if let Some(t) = self.period {
            require_positive("period", t)?;
        }
        require_positive("period_tol", self.period_tol)?;
        require_positive("escape.max_norm", self.escape.max_norm)?;
        if self.max_period == 0 {
            return Err(AnalysisError::invalid("max_period", 0, ">= 1"));
        }
        if self.component >= n {
            return Err(AnalysisError::invalid(
                "component",
                self.component,
                "< the state dimension",
            ));
        }
        if let OrbitIntegrator::Dopri5(tol) = &self.integrator {
            tol.validate()?;
        }
        if self.windows == WindowUnit::Periods {
            for (name, v, min) in [
                ("transient", self.transient, 0.0),
                ("record", self.record, 1.0),
            ] {
                if v.fract() != 0.0 || v < min {
                    return Err(AnalysisError::invalid(
                        name,
                        v,
                        if min > 0.0 {
                            "a whole number of periods >= 1 (windows = periods)"
                        } else {
                            "a whole number of periods (windows = periods)"
                        },
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The time grid of one [`orbit`](crate::orbit()) run, after rounding to whole periods.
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

    /// Duration of the whole run, `(transient_steps + record_steps) · h`:
    /// the time from its start to its end state.
    pub fn run_time(&self) -> f64 {
        (self.transient_steps + self.record_steps) as f64 * self.h
    }
}

/// The grid [`orbit`](crate::orbit()) would use for `sys` and `opts`.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options, or if the system's
/// forcing period (used when `opts.period` is `None`) is not finite and
/// positive.
pub fn orbit_grid<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    opts: &OrbitOptions,
) -> Result<OrbitGrid, AnalysisError> {
    opts.validate(N)?;
    let period = match opts.period {
        Some(t) => Some(t),
        None => match sys.forcing_period() {
            Some(t) => {
                require_positive("forcing_period", t)?;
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
            .ok_or_else(|| AnalysisError::invalid(option, value, "at most 2^53 steps"))
    };
    let periods = |time: f64, t: f64| match opts.windows {
        WindowUnit::Time => whole(time, t),
        // validated: a whole number below 2^53 or `steps` refuses it
        WindowUnit::Periods => time as u64,
    };
    Ok(match period {
        Some(t) => {
            let m = whole(t, opts.dt).max(1);
            let h = t / m as f64;
            OrbitGrid {
                h,
                period: Some(t),
                steps_per_period: Some(m),
                transient_steps: steps("transient", opts.transient, periods(opts.transient, t), m)?,
                record_steps: steps("record", opts.record, periods(opts.record, t).max(1), m)?,
            }
        }
        None if opts.windows == WindowUnit::Periods => {
            return Err(AnalysisError::invalid(
                "windows",
                "periods",
                "a section period (`period`, or a forced system)",
            ));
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
