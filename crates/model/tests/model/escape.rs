//! The printed model with Table 1 parameters leaves every bounded region:
//! a result, reported with its time, on which both integrators agree.

use analysis::{dopri5, rk4, Dopri5Options, EscapeBound, Rk4Options};
use model::{FuelSlosh, InitialState, Params, Variant, ESCAPE_RADIUS};

fn escape_times(variant: Variant) -> (Option<f64>, Option<f64>) {
    let p = Params::default();
    let sys = FuelSlosh::new(&p, variant);
    let bound = EscapeBound::new(ESCAPE_RADIUS);
    let a = rk4(
        &sys,
        0.0,
        InitialState::PAPER.to_array(),
        &Rk4Options {
            duration: 200.0,
            dt: 1e-3,
            sample_dt: 1.0,
            escape: bound,
        },
    )
    .unwrap();
    let b = dopri5(
        &sys,
        0.0,
        InitialState::PAPER.to_array(),
        &Dopri5Options {
            duration: 200.0,
            sample_dt: 1.0,
            escape: bound,
            ..Default::default()
        },
    )
    .unwrap();
    (
        a.outcome.escape().map(|e| e.t),
        b.outcome.escape().map(|e| e.t),
    )
}

#[test]
fn printed_model_escapes_from_the_stated_initial_condition() {
    let (rk, dp) = escape_times(Variant::Printed);
    let (rk, dp) = (
        rk.expect("RK4 reports an escape"),
        dp.expect("DOPRI5 reports an escape"),
    );
    // RK4 at h = 1e-3 resolves the escape time to one step; DOPRI5 locates it
    // by bisection on its dense output.
    assert!((rk - dp).abs() < 2e-3, "RK4 {rk} vs DOPRI5 {dp}");
    // Pinned at 3 decimals: the RK4 step (1e-3) bounds the agreement; the
    // DOPRI5 value itself (rtol 1e-10, not chaotic over 9 time units) is
    // far more precise, and 8.5451 is not near a rounding boundary.
    insta::assert_snapshot!(format!("escape time (|x| > {ESCAPE_RADIUS}) = {dp:.3}"), @"escape time (|x| > 100) = 8.545");
}

#[test]
fn hardening_model_stays_bounded_at_table_1() {
    let (rk, dp) = escape_times(Variant::Hardening);
    assert_eq!((rk, dp), (None, None));
}
