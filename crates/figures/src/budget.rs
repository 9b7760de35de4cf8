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
//! The other artifacts' work does not depend on the inputs; nothing else
//! is checked here (a run that escapes ends early, and cancellation is
//! polled between values).

use model::Inputs;
#[cfg(test)]
use model::{FuelSlosh, Variant};

use crate::error::{BudgetExceeded, FigureError};
use crate::job::Quality;
use crate::settings;
use crate::text::num;

/// An orbit run may cost at most this many times its cost at Table 1's ω.
pub const MAX_RUN_FACTOR: f64 = 4.0;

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

/// A parameter value as a reader wrote it: plain for ordinary magnitudes,
/// in exponent form otherwise (`1e-15`, not `0.000000000000001`).
fn as_written(v: f64) -> String {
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
    if !ids.iter().any(|id| *id == "fig8" || *id == "audit") {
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
    let steps = run_steps(omega, &s);
    let reference = run_steps(model::Params::default().omega, &s);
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
    fn table_1_and_moderate_frequencies_pass() {
        for q in [Quality::Quick, Quality::Publication] {
            for w in [1.1, 0.5, 2.0, 20.0, -1.1, 500.0] {
                check(&with_omega(w), q, &["fig8"], "p.json").unwrap();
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
            (1e6, "RK4 steps"),
            (1e10, "RK4 steps"),
            (1e43, "RK4 steps"),
            (f64::MAX, "RK4 steps"),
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
        // a period between the quick and the publication window
        assert!(check(&with_omega(0.05), Quality::Quick, &["fig8"], "x").is_err());
        check(&with_omega(0.05), Quality::Publication, &["fig8"], "x").unwrap();
    }
}
