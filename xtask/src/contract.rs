//! The contract of every command: for any input it accepts, an upper bound
//! on its work (RK4 steps integrated) and on its peak memory, computed from
//! the inputs alone and checked before any work ([`check`]); an input
//! beyond a bound is refused with the bound, the estimate and how to lower
//! the request (shards, a coarser grid, shorter windows).
//!
//! # Cost model
//! A step is one RK4 step of the 4-state system; a step that carries
//! tangent vectors (a Lyapunov exponent, a monodromy matrix) counts once
//! per vector more, so the bounds hold for the arithmetic, not just the
//! state. The bounds are worst cases: a point that escapes, is captured or
//! certified early costs less (most do), never more. They are:
//! * **a plane or classify point**: the transient and every recording
//!   window (`--max-record` doubles the window up to its value: at most
//!   twice it in all), each rounded up to whole forcing periods, at the
//!   smallest step `T/⌈T/dt⌉ ≤ dt`, times 2 (the λ1 tangent), plus the
//!   periodic certificate: [`certificate_periods`], plus the λ2
//!   window times 3. The 0-1 test of a point reads at most
//!   [`MAX_ZERO_ONE_SAMPLES`] samples (its cost grows as their square);
//!   a point holds [`BYTES_PER_SAMPLE`] per sample while it runs, and a
//!   plane runs `threads × 8` points at once.
//! * **a basin point or a stability draw**: its longest run,
//!   `max_periods` forcing periods, plus the discovery runs once per map;
//! * **curves, figures, audit**: fixed settings per resolution, bounded by
//!   the ω rules of [`figures::budget`] (measured: `docs/contracts.md`);
//! * **merge**: no integration; it holds its shards about three times
//!   over (their text, the parsed rows, the merged file), so their sizes
//!   may sum to at most a third of [`MAX_BYTES`].
//!
//! Memory is [`BASE_BYTES`] (the binary, the pool's stacks, the model) plus
//! what the run holds per point, stated per command and measured by the
//! test `bounds::every_command_stays_inside_its_memory_bound` (the largest
//! accepted sizes with `XTASK_BOUNDS_FULL=1`).

use crate::error::XtaskError;

/// The most RK4 steps one run (a whole map, or one shard) may integrate:
/// at the slowest rate measured on this 2-core machine
/// ([`SLOWEST_STEPS_PER_SECOND`]) about 28 hours of worst case; a run the
/// bound refuses is split with `--shard K/N`.
pub const MAX_STEPS: f64 = 1e12;

/// The most values a `plane` axis may have (the steps bound then decides).
pub const MAX_AXIS_VALUES: usize = 100_000;

/// The most peak memory a run may need: a third of this machine's 24 GiB.
pub const MAX_BYTES: f64 = 8.0 * GIB;

/// The most 0-1 samples of one point (5000 forcing periods of recording):
/// its test of 100 frequencies then costs about 40 ms (0.39 ms at 2000
/// samples, growing as the square) and holds about 35 MB
/// ([`BYTES_PER_SAMPLE`]); 64 points in flight (8 threads × 8 lanes) hold
/// 2.2 GB.
pub const MAX_ZERO_ONE_SAMPLES: f64 = 2e4;

/// Bytes a point holds per 0-1 sample while it runs: measured 1.7 kB
/// (classify, 10⁴ and 2·10⁴ samples: 11.6 and 29.0 MB peak) to 2.3 kB
/// (a plane's two points at 10⁵), with margin.
pub const BYTES_PER_SAMPLE: f64 = 3e3;

/// The memory every run holds whatever its size (binary, thread stacks,
/// model, buffers): the measured peak RSS of the smallest run of any
/// command is under 20 MB (`docs/contracts.md`).
pub const BASE_BYTES: f64 = 64.0 * MIB;

/// Step lengths a damped Newton step of the periodic certificate may try:
/// 1, ½ and ¼ (down to its `min_damping` of ¼) and one spare.
pub const DAMPING_TRIALS: f64 = 4.0;

/// The periodic certificate of a point with options `p`, in forcing
/// periods of the state and its 4 tangent columns: candidates × Newton
/// steps × [`DAMPING_TRIALS`] × the longest period × 5 columns, plus the
/// periods of the approach (15 616 for the planes' options).
pub fn certificate_periods(p: &analysis::PeriodicCertifyOptions) -> f64 {
    (p.candidates * p.max_iter * p.max_period * 5) as f64 * DAMPING_TRIALS
        + p.approach_periods as f64
}

/// RK4 steps per second, the slowest of this machine's measured runs (a
/// scalar tangent run on one core); the time bounds in messages use it.
pub const SLOWEST_STEPS_PER_SECOND: f64 = 1e7;

/// `x ≤ bound`, false for a NaN on either side (so a NaN is refused).
fn within(x: f64, bound: f64) -> bool {
    x <= bound
}

/// One GiB.
pub const GIB: f64 = 1024.0 * MIB;
/// One MiB.
pub const MIB: f64 = 1024.0 * 1024.0;

/// What a run would cost at most.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    /// RK4 steps (tangent vectors counted, see the module docs).
    pub steps: f64,
    /// Peak memory in bytes, [`BASE_BYTES`] included.
    pub bytes: f64,
}

impl Cost {
    /// A run holding `bytes` beyond [`BASE_BYTES`] and integrating `steps`.
    pub fn new(steps: f64, bytes: f64) -> Cost {
        Cost {
            steps,
            bytes: BASE_BYTES + bytes,
        }
    }

    /// The worst-case wall time at [`SLOWEST_STEPS_PER_SECOND`], in words.
    pub fn time_text(&self) -> String {
        duration(self.steps / SLOWEST_STEPS_PER_SECOND)
    }
}

/// `s` seconds as `12 s`, `3.4 min` or `5.6 h` (`5.6e9 h`).
fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{} h", g(s / 3600.0))
    }
}

use figures::budget::as_written;

/// The fewest RK4 steps a forcing period must hold for the forcing to be
/// resolved: a period shorter than 8 steps of `dt` is refused (at
/// ω = 10³⁰⁰ the step shrank to the period and 600 periods integrated
/// 10⁻²⁹⁷ s: every point of a basin map was its own attractor).
pub const MIN_STEPS_PER_PERIOD: f64 = 8.0;

/// Check that forcing period `t` holds [`MIN_STEPS_PER_PERIOD`] steps of
/// `dt`; `at` names the ω and where it came from.
///
/// # Errors
/// [`XtaskError::Contract`] with the period and the step.
pub fn check_resolved(command: &'static str, t: f64, dt: f64, at: &str) -> Result<(), XtaskError> {
    if !within(MIN_STEPS_PER_PERIOD * dt, t) || !t.is_finite() {
        return Err(XtaskError::Contract {
            command,
            message: format!(
                "{at}: the forcing period 2π/|ω| = {} s {}; RK4 with steps of {} s resolves \
                 periods of at least {} s (a smaller ω, or a smaller --dt where there is one)",
                as_written(t),
                if t.is_finite() {
                    "is too short"
                } else {
                    "is not finite"
                },
                as_written(dt),
                as_written(MIN_STEPS_PER_PERIOD * dt)
            ),
        });
    }
    Ok(())
}

/// `ω = value (source)`, how the messages name the forcing frequency.
pub fn at_omega(omega: f64, source: &str) -> String {
    format!("ω = {} ({source})", as_written(omega))
}

/// `x` in three significant digits, exponent form when large.
fn g(x: f64) -> String {
    if x.abs() < 1e5 {
        format!("{x:.0}")
    } else {
        format!("{x:.2e}")
    }
}

thread_local! {
    static CHECKED: std::cell::Cell<Option<Cost>> = const { std::cell::Cell::new(None) };
}

/// The cost [`check`] last accepted on this thread (a command plans on
/// the thread that runs it; what [`crate::resources::report`] writes
/// beside the measured peak).
pub fn checked() -> Option<Cost> {
    CHECKED.with(std::cell::Cell::get)
}

/// [`checked`], and forget it (so that the next plan is seen alone).
pub fn take_checked() -> Option<Cost> {
    CHECKED.with(std::cell::Cell::take)
}

/// Check `cost` against [`MAX_STEPS`] and [`MAX_BYTES`]; `what` names the
/// run (`plane 400 × 400`), `lower` says how to ask for less.
///
/// # Errors
/// [`XtaskError::Contract`] with the estimate, the bound and `lower`; also
/// for an estimate that is not finite (an input no bound covers).
pub fn check(command: &'static str, what: &str, cost: Cost, lower: &str) -> Result<(), XtaskError> {
    let refuse = |message: String| Err(XtaskError::Contract { command, message });
    if !cost.steps.is_finite() {
        return refuse(format!(
            "{what} has no finite bound on its work (a forcing period too long for its \
             windows?): {lower}"
        ));
    }
    if !within(cost.steps, MAX_STEPS) {
        return refuse(format!(
            "{what} would integrate up to {} RK4 steps (worst case {} on this machine); \
             at most {} per run: {lower}",
            g(cost.steps),
            cost.time_text(),
            g(MAX_STEPS)
        ));
    }
    if !within(cost.bytes, MAX_BYTES) {
        return refuse(format!(
            "{what} would need up to {:.1} GiB of memory; at most {:.0} GiB per run: {lower}",
            cost.bytes / GIB,
            MAX_BYTES / GIB
        ));
    }
    CHECKED.with(|c| c.set(Some(cost)));
    Ok(())
}

/// The windows of one classified point, as the planes' settings state them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointWindows {
    /// The transient (seconds, or periods with `periods`).
    pub transient: f64,
    /// The recording window, the same unit.
    pub record: f64,
    /// The longest window of the doubling, if any.
    pub max_record: Option<f64>,
    /// Windows in forcing periods.
    pub periods: bool,
    /// The largest step.
    pub dt: f64,
    /// The λ2 window (seconds).
    pub second_exponent: f64,
    /// 0-1 samples per recorded forcing period.
    pub samples_per_period: f64,
    /// The periodic certificate's periods ([`certificate_periods`]).
    pub certificate_periods: f64,
}

impl PointWindows {
    /// The windows of the planes' `settings` and certificate.
    pub fn of(s: &figures::settings::planes::Settings) -> PointWindows {
        let certify = figures::settings::planes::certify(s);
        PointWindows {
            transient: s.transient,
            record: s.record,
            max_record: s.max_record,
            periods: s.windows == analysis::WindowUnit::Periods,
            dt: s.dt,
            second_exponent: certify.second_exponent_window,
            samples_per_period: certify.classify.samples_per_period as f64,
            certificate_periods: certificate_periods(&certify.periodic),
        }
    }

    /// Forcing periods of the transient and every recording window at
    /// forcing period `t`, each rounded up.
    fn periods_at(&self, t: f64) -> f64 {
        let record = self
            .max_record
            .map_or(self.record, |m| 2.0 * m.max(self.record));
        if self.periods {
            self.transient + record
        } else {
            (self.transient / t).ceil() + (record / t).ceil() + 2.0
        }
    }

    /// The most RK4 steps of one point at forcing period `t` (see the
    /// module docs).
    pub fn steps_at(&self, t: f64) -> f64 {
        let per_period = (t / self.dt).ceil().max(1.0);
        let lambda2 = (self.second_exponent / t).ceil() * per_period * 3.0;
        (2.0 * self.periods_at(t) + self.certificate_periods) * per_period + lambda2
    }

    /// The 0-1 samples of one point at forcing period `t`:
    /// `samples_per_period` per period of the longest recording window.
    pub fn zero_one_samples_at(&self, t: f64) -> f64 {
        let record = self.max_record.map_or(self.record, |m| m.max(self.record));
        let periods = if self.periods {
            record
        } else {
            (record / t).ceil()
        };
        self.samples_per_period * periods
    }

    /// Bytes one point holds while it runs: [`BYTES_PER_SAMPLE`] per 0-1
    /// sample (the series, its sums and the section) and 4 kB.
    pub fn bytes_at(&self, t: f64) -> f64 {
        BYTES_PER_SAMPLE * self.zero_one_samples_at(t) + 4096.0
    }
}

/// Check one point's 0-1 samples at every forcing period in `[t_min,
/// t_max]` (the most at the shortest period in seconds windows).
///
/// # Errors
/// [`XtaskError::Contract`] naming `--record` (or `--max-record`).
pub fn check_zero_one(
    command: &'static str,
    w: &PointWindows,
    t_min: f64,
) -> Result<(), XtaskError> {
    let n = w.zero_one_samples_at(t_min);
    if !within(n, MAX_ZERO_ONE_SAMPLES) {
        return Err(XtaskError::Contract {
            command,
            message: format!(
                "a point's recording window would give its 0-1 test {} samples (its cost \
                 grows as their square); at most {}: a shorter --record or --max-record",
                g(n),
                g(MAX_ZERO_ONE_SAMPLES)
            ),
        });
    }
    Ok(())
}

/// Bytes a basin point or stability draw may hold: its outcome, and for a
/// draw no attractor captured its last 200 section points (6.4 kB).
pub const BYTES_PER_DRAW: f64 = 6.4e3 + 64.0;

/// The most RK4 steps of `runs` basin points or stability draws of the
/// basin options `o` at forcing period `t` (each its longest run), plus the
/// attractor discovery once per map or value (`discoveries`).
pub fn basin_steps(o: &analysis::BasinOptions, t: f64, runs: f64, discoveries: f64) -> f64 {
    let per_period = (t / o.dt).ceil().max(1.0);
    let seeds = (o.seeds_per_axis as f64).powi(2) * 4f64.powi(o.discovery_rounds as i32);
    let discovery = seeds * (o.discovery_periods + o.record_periods) as f64;
    (runs * o.max_periods as f64 + discoveries * discovery) * per_period
}

/// The forcing periods `2π/|ω|` of a run at every ω in `omegas`: the
/// shortest and the longest.
pub fn period_range(omegas: impl IntoIterator<Item = f64>) -> (f64, f64) {
    omegas
        .into_iter()
        .map(|w| std::f64::consts::TAU / w.abs())
        .fold((f64::INFINITY, 0.0), |(lo, hi), t| (lo.min(t), hi.max(t)))
}

/// [`period_range`] of a run over `axes` at forcing frequency `omega`:
/// every value of an axis named `omega`, else `omega` alone.
pub fn forcing_periods(axes: &[&analysis::Axis], omega: f64) -> (f64, f64) {
    match axes.iter().find(|a| a.name == "omega") {
        Some(a) => period_range(a.values()),
        None => period_range([omega]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_past_either_bound_is_refused_saying_the_bound_and_the_way_down() {
        let ok = Cost::new(1e9, 1e6);
        check("plane", "p", ok, "use shards").unwrap();
        let e = check(
            "plane",
            "plane 10 × 10",
            Cost::new(2e12, 0.0),
            "use --shard K/N",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("plane 10 × 10") && e.contains("2.00e12"), "{e}");
        assert!(e.contains("1.00e12") && e.contains("--shard"), "{e}");
        let e = check("basins", "b", Cost::new(1.0, 9.0 * GIB), "coarser --n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("GiB") && e.contains("coarser --n"), "{e}");
        // an estimate no bound covers is refused, not run
        assert!(check("plane", "p", Cost::new(f64::NAN, 0.0), "-").is_err());
        assert!(check("plane", "p", Cost::new(1.0, f64::INFINITY), "-").is_err());
    }

    #[test]
    fn a_point_costs_its_windows_in_whole_periods_twice_plus_its_certificate() {
        // 100 s + 100 s at T = 10 s, dt = 0.1: 10 + 10 + 2 periods of 100
        // steps, twice (λ1), then the certificate's periods and no λ2
        let w = PointWindows {
            transient: 100.0,
            record: 100.0,
            max_record: None,
            periods: false,
            dt: 0.1,
            second_exponent: 0.0,
            samples_per_period: 4.0,
            certificate_periods: 1000.0,
        };
        assert_eq!(w.steps_at(10.0), (2.0 * 22.0 + 1000.0) * 100.0);
        assert_eq!(w.zero_one_samples_at(10.0), 40.0);
        // doubling up to 400: at most 800 of recording in all
        let d = PointWindows {
            max_record: Some(400.0),
            ..w
        };
        assert_eq!(d.steps_at(10.0), (2.0 * 92.0 + 1000.0) * 100.0);
        assert!(check_zero_one("plane", &w, 10.0).is_ok());
        let long = PointWindows { record: 1e6, ..w };
        let e = check_zero_one("plane", &long, 1.0).unwrap_err().to_string();
        assert!(
            e.contains("--record") && e.contains("4.00e6") && e.contains("20000"),
            "{e}"
        );
    }

    #[test]
    fn the_help_states_the_bounds_the_code_checks() {
        use crate::cli::help;
        assert_eq!(format!("{MAX_STEPS:e}"), "1e12");
        assert!(help::HELP_COMMON.contains("1e12") && help::HELP_COMMON.contains("8 GiB"));
        assert_eq!(MAX_BYTES, 8.0 * GIB);
        assert!(help::HELP_PLANE.contains(&format!("{MAX_ZERO_ONE_SAMPLES}")));
        let planes = PointWindows::of(&figures::settings::planes::settings(
            figures::Quality::Publication,
        ));
        assert_eq!(planes.certificate_periods, 15_616.0);
        assert!(help::HELP_PLANE.contains(&format!("{}", planes.certificate_periods)));
        assert!(help::HELP_PLANE.contains(&format!(
            "({} per recorded period)",
            planes.samples_per_period
        )));
        assert!(help::HELP_PLANE.contains(&format!("{}", MAX_AXIS_VALUES)));
        assert!(help::HELP_BASINS.contains(&format!("{}", crate::basin_file::MAX_N)));
        assert!(help::HELP_COMMON.contains(&format!("{MIN_STEPS_PER_PERIOD}")));
    }

    #[test]
    fn period_range_spans_the_axis() {
        let (lo, hi) = period_range([1.0, 2.0, -4.0]);
        assert!((lo - std::f64::consts::TAU / 4.0).abs() < 1e-15);
        assert!((hi - std::f64::consts::TAU).abs() < 1e-15);
        let omega = analysis::Axis::parse("omega:-4:2:3").unwrap();
        let f = analysis::Axis::parse("f:0:1:3").unwrap();
        assert_eq!(
            forcing_periods(&[&f, &omega], 9.0),
            period_range([-4.0, -1.0, 2.0])
        );
        assert_eq!(forcing_periods(&[&f], 2.0), period_range([2.0]));
    }
}
