//! The validity domain of a run, checked before any work: the integration
//! steps that the inputs imply, against stated budgets, so that a
//! parameter file whose run would take hours or fill the memory is refused
//! with the estimate and the parameter responsible, instead of running.
//!
//! # What depends on the inputs
//! Every artifact integrates with a fixed step over fixed windows, except
//! the orbit runs of Figure 8 and of the audit (which judges Figure 8 for
//! every variant): there the step is `T/⌈T/h⌉` for the forcing period
//! `T = 2π/|ω|` and both windows are rounded up to whole periods, so the
//! forcing frequency ω sets the work of every value of the F, Kc and cs
//! panels. Two rules, both stated in the refusal:
//! * **a window holds a period**: `T` must not exceed Figure 8's recording
//!   window (100 s quick, 300 s publication), else the section has one
//!   point and the window is stretched to whole periods (ω = 10⁻⁶ asked
//!   for 6·10¹¹ steps);
//! * **work per value**: an orbit run may take at most [`MAX_RUN_FACTOR`]
//!   times the steps it takes at Table 1's ω at the same resolution (a large
//!   ω shrinks the step to `T` and keeps one section point per period:
//!   ω = 10⁶ asked for 5·10⁷ points per run).
//!
//! * **0-1 samples per value**: the classification of a value (Figure 8,
//!   the planes, the audit's runs) samples θ [`settings::fig8::SAMPLES_PER_PERIOD`]
//!   times per forcing period, at least once per step, and the 0-1 test
//!   costs `O(N²)` in its `N` samples: `N` may be at most
//!   [`MAX_RUN_FACTOR`] times its value at Table 1's ω (ω = 482 gave
//!   15 400 samples, seconds per value, against 72);
//! * **steps per period**: the basins, the branches and the bifurcation
//!   table integrate whole forcing periods (600 per basin point, the period
//!   map of every Newton step), so a period may hold at most
//!   [`MAX_RUN_FACTOR`] times the steps it holds at Table 1's ω (ω = 0.1
//!   holds 6 284, against 572).
//!
//! The other artifacts integrate with fixed steps whose counts do not
//! depend on the inputs (a stiff input makes RK4 blow up, and the run ends
//! early as an escape), except the DOPRI5 rungs of the convergence table:
//! an adaptive step shrinks without bound on a stiff system (`c_s = 10⁴`
//! took 2 min 40 s of a quick run). They cannot be estimated before the
//! run, so they are capped while running ([`dopri5_attempts`]): a rung
//! that reaches the cap stops with a typed error and is written as a
//! missing value with that reason.

use model::Inputs;
#[cfg(test)]
use model::{FuelSlosh, Variant};

use crate::error::{BudgetExceeded, FigureError};
use crate::settings::{self, Quality};
use crate::text::num;

/// An orbit run may cost at most this many times its cost at Table 1's ω.
pub const MAX_RUN_FACTOR: f64 = 4.0;

/// Attempts (accepted and rejected steps) a DOPRI5 Lyapunov run may take
/// per second of integrated time: a mean step of at least 1 ms. At Table 1
/// the finest rung (`rtol = 1e-12`) takes 230–360 per second (hardening,
/// double-well, double-well-eq2), so the cap is about 3× the worst of
/// them.
pub const MAX_DOPRI5_ATTEMPTS_PER_SECOND: f64 = 1000.0;

/// The attempt cap of a DOPRI5 Lyapunov run with the windows of `opts`
/// ([`analysis::Dopri5Tolerances::max_attempts`]):
/// `⌈(transient + averaging) × MAX_DOPRI5_ATTEMPTS_PER_SECOND⌉`.
pub fn dopri5_attempts(opts: &analysis::LyapunovOptions) -> u64 {
    let window = opts.transient + opts.averaging;
    // saturating: a window beyond u64 steps is capped at u64::MAX
    (window * MAX_DOPRI5_ATTEMPTS_PER_SECOND).ceil() as u64
}

/// The Lyapunov options of `base` on the ladder's `rung`, a DOPRI5 rung
/// capped at [`dopri5_attempts`] of `base`'s windows (the convergence
/// table's and Figure 7's spots' runs).
pub fn rung_options(
    rung: &analysis::Integrator,
    base: &analysis::LyapunovOptions,
) -> analysis::LyapunovOptions {
    let mut opts = rung.lyapunov_options(base);
    if let analysis::TangentIntegrator::Dopri5(tol) = &mut opts.integrator {
        tol.max_attempts = dopri5_attempts(base);
    }
    opts
}

/// The steps of one fresh orbit run of Figure 8 at forcing frequency
/// `omega` (transient + recording window, both rounded up to whole
/// periods, as [`analysis::orbit_grid`] does), in floating point so that
/// counts beyond any integer type are estimated too.
fn run_steps(omega: f64, s: &settings::fig8::Settings) -> f64 {
    let dt = settings::fig8::classify(s).orbit.dt;
    let period = std::f64::consts::TAU / omega.abs();
    let per_period = (period / dt).ceil().max(1.0);
    let periods = |window: f64| (window / period * (1.0 - 1e-12)).ceil();
    (periods(s.transient) + periods(s.record).max(1.0)) * per_period
}

/// The 0-1 samples of one classified value with recording window `record`
/// at forcing frequency `omega`: one every `max(⌊m/4⌋, 1)` steps of the
/// `m = ⌈T/h⌉` per period (as [`analysis::classified_orbit`] samples), over
/// the window rounded up to whole periods.
fn zero_one_samples(omega: f64, record: f64) -> f64 {
    let dt = settings::fig8::DT;
    let period = std::f64::consts::TAU / omega.abs();
    let per_period = (period / dt).ceil().max(1.0);
    let spacing = (per_period / settings::fig8::SAMPLES_PER_PERIOD as f64)
        .floor()
        .max(1.0);
    let periods = (record / period * (1.0 - 1e-12)).ceil().max(1.0);
    (periods * per_period / spacing).floor()
}

/// RK4 steps in one forcing period at `omega` (`⌈T/h⌉`, Figure 8's step).
fn steps_per_period(omega: f64) -> f64 {
    (std::f64::consts::TAU / omega.abs() / settings::fig8::DT)
        .ceil()
        .max(1.0)
}

/// A parameter value as a reader wrote it: plain for ordinary magnitudes,
/// in exponent form otherwise (`1e-15`, not `0.000000000000001`).
pub fn as_written(v: f64) -> String {
    if v == 0.0 || (1e-3..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Check that a run of the artifacts `ids` (registry ids and `audit`) with
/// `inputs` at `quality` stays within the budgets (see the module docs);
/// `source` names the parameter file in messages (e.g. `p.json`, or
/// `Table 1`).
///
/// # Errors
/// [`FigureError::Budget`] naming the parameter, its value, the file, the
/// estimate and the budget.
pub fn check(
    inputs: &Inputs,
    quality: Quality,
    ids: &[&str],
    source: &str,
) -> Result<(), FigureError> {
    let any = |names: &[&str]| ids.iter().any(|id| names.contains(id));
    let (classified, periodic) = (
        any(&["fig8", "planes", "audit"]),
        any(&["basins", "branches", "bifurcations", "audit"]),
    );
    if !classified && !periodic {
        return Ok(());
    }
    let s = settings::fig8::settings(quality);
    let omega = inputs.params.omega;
    let refuse = |estimate: String, budget: String| {
        FigureError::Budget(Box::new(BudgetExceeded {
            parameter: "omega".into(),
            value: as_written(omega),
            source: source.into(),
            estimate,
            budget,
        }))
    };
    let period = std::f64::consts::TAU / omega.abs();
    // NaN or infinite periods fail too (ω = 0 has no period)
    if period.is_nan() || period > s.record {
        return Err(refuse(
            format!(
                "the forcing period 2π/|ω| = {} s is longer than Figure 8's recording window of {} s",
                num(period, 3),
                num(s.record, 3)
            ),
            "a window must hold at least one forcing period".into(),
        ));
    }
    let table_1 = model::Params::default().omega;
    if periodic {
        let (m, reference) = (steps_per_period(omega), steps_per_period(table_1));
        if m.is_nan() || m > MAX_RUN_FACTOR * reference {
            return Err(refuse(
                format!(
                    "a forcing period would hold {} RK4 steps, {}× its {} at Table 1's ω \
                     (the basins, branches and bifurcation table integrate whole periods)",
                    num(m, 3),
                    num(m / reference, 3),
                    num(reference, 3)
                ),
                format!("at most {}×", num(MAX_RUN_FACTOR, 3)),
            ));
        }
    }
    if classified {
        let planes = settings::planes::settings(quality);
        for (what, record) in [("a Figure 8", s.record), ("a plane", planes.record)] {
            let (n, reference) = (
                zero_one_samples(omega, record),
                zero_one_samples(table_1, record),
            );
            if n.is_nan() || n > MAX_RUN_FACTOR * reference {
                return Err(refuse(
                    format!(
                        "the 0-1 test of {what} value would read {} samples, {}× its {} at \
                         Table 1's ω (its cost grows as the square)",
                        num(n, 3),
                        num(n / reference, 3),
                        num(reference, 3)
                    ),
                    format!("at most {}×", num(MAX_RUN_FACTOR, 3)),
                ));
            }
        }
    }
    let steps = run_steps(omega, &s);
    let reference = run_steps(table_1, &s);
    // NaN-safe: a count that is not a number is refused too
    if steps.is_nan() || steps > MAX_RUN_FACTOR * reference {
        return Err(refuse(
            format!(
                "a Figure 8 value would need {} RK4 steps, {}× its {} at Table 1's ω",
                num(steps, 3),
                num(steps / reference, 3),
                num(reference, 3)
            ),
            format!("at most {}×", num(MAX_RUN_FACTOR, 3)),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_omega(omega: f64) -> Inputs {
        let mut q = Inputs::PAPER;
        q.params.omega = omega;
        q
    }

    #[test]
    fn the_estimate_is_the_grid_the_orbit_runs_on() {
        let s = settings::fig8::settings(Quality::Publication);
        for w in [1.1, 0.05, 3.0, 250.0, 2500.0] {
            let p = model::Params {
                omega: w,
                ..Default::default()
            };
            let g = analysis::orbit_grid(
                &FuelSlosh::new(&p, Variant::Printed),
                &settings::fig8::classify(&s).orbit,
            )
            .unwrap();
            let exact = (g.transient_steps + g.record_steps) as f64;
            assert_eq!(run_steps(w, &s), exact, "ω = {w}");
        }
        assert_eq!(as_written(1e-15), "1e-15");
        assert_eq!(as_written(0.001), "0.001");
        assert_eq!(as_written(1.1), "1.1");
        assert_eq!(as_written(1e43), "1e43");
    }

    #[test]
    fn the_dopri5_cap_is_the_window_times_the_rate() {
        let quick = settings::lyapunov(Quality::Quick);
        assert_eq!(dopri5_attempts(&quick), 2_200_000);
        let publication = settings::lyapunov(Quality::Publication);
        assert_eq!(dopri5_attempts(&publication), 51_000_000);
    }

    #[test]
    fn table_1_and_moderate_frequencies_pass() {
        for q in [Quality::Quick, Quality::Publication] {
            for w in [1.1, 0.5, 0.3, 2.0, 4.0, -1.1] {
                check(&with_omega(w), q, &["audit"], "p.json").unwrap();
            }
        }
        // nothing but Figure 8 and the audit depends on ω
        check(
            &with_omega(1e-6),
            Quality::Quick,
            &["fig7", "tables"],
            "p.json",
        )
        .unwrap();
    }

    #[test]
    fn extreme_frequencies_are_refused_naming_omega_and_the_file() {
        let cases = [
            (1e-6, "longer than Figure 8's recording window"),
            (1e-15, "longer than Figure 8's recording window"),
            (0.0, "longer than Figure 8's recording window"),
            (0.001, "longer than Figure 8's recording window"),
            (1e6, "the 0-1 test of a Figure 8 value would read"),
            (1e10, "the 0-1 test"),
            (1e43, "the 0-1 test"),
            (f64::MAX, "the 0-1 test"),
            // seconds per aperiodic value in the 0-1 test: 319 periods of
            // 32 steps, one sample every 8
            (
                20.0,
                "the 0-1 test of a Figure 8 value would read 1276 samples",
            ),
            (482.511, "the 0-1 test"),
            // basins, branches: a period of ⌈6283.2⌉ = 6284 steps
            (0.1, "a forcing period would hold 6284 RK4 steps"),
        ];
        for (w, fragment) in cases {
            let e = check(&with_omega(w), Quality::Quick, &["audit"], "p.json").unwrap_err();
            let msg = e.to_string();
            assert!(
                msg.starts_with("omega = ") && msg.contains("in p.json"),
                "{msg}"
            );
            assert!(msg.contains(fragment), "{w}: {msg}");
            assert!(!msg.contains("0.0000") && !msg.contains("NaN"), "{msg}");
        }
        // each rule only for the artifacts it is about
        check(&with_omega(0.1), Quality::Quick, &["fig8"], "x").unwrap();
        assert!(check(&with_omega(0.1), Quality::Quick, &["basins"], "x").is_err());
        check(&with_omega(20.0), Quality::Quick, &["branches"], "x").unwrap();
        assert!(check(&with_omega(20.0), Quality::Quick, &["planes"], "x").is_err());
        // the RK4-step rule still speaks where the 0-1 rule does not
        let e = check(&with_omega(1e6), Quality::Quick, &["branches"], "x").unwrap_err();
        assert!(e.to_string().contains("RK4 steps"), "{e}");
        // a period between the quick and the publication window
        assert!(check(&with_omega(0.05), Quality::Quick, &["fig8"], "x").is_err());
        check(&with_omega(0.05), Quality::Publication, &["fig8"], "x").unwrap();
    }
}
