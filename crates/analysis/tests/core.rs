//! The stepping core and its small pieces: every stepper behind one trait,
//! dense output, the escape check written once, one cancel type, option
//! errors that carry text, sweeps over any value type, the
//! finite-difference adapter.

use std::error::Error;
use std::sync::atomic::AtomicBool;

use crate::common;
use common::{BlowUp, Oscillator};

use analysis::{
    AnalysisError, Cancelled, Control, DenseOutput, Dopri5Stepper, Dopri5Tolerances, EscapeBound,
    EscapeReason, FiniteDifference, Jacobian, LyapunovOptions, OdeSystem, Rk4Stepper, Stepper,
    TangentStepper, jacobian_error, lyapunov_spectrum_with, sweep,
};

/// Run any stepper to `t_end` and return its state: the trait is all the
/// driver needs.
fn run_to<St: Stepper<2>>(st: &mut St, t_end: f64) -> [f64; 2] {
    while st.t() < t_end - 1e-12 {
        st.step().unwrap();
    }
    *st.state()
}

#[test]
fn every_stepper_runs_behind_one_trait_and_resets() {
    let identity = [[1.0, 0.0], [0.0, 1.0]];
    let mut rk4 = Rk4Stepper::new(Oscillator, 0.0, [1.0, 0.0], 0.01);
    let mut dp = Dopri5Stepper::new(Oscillator, 0.0, [1.0, 0.0], Dopri5Tolerances::default());
    dp.stop_at(1.0);
    let mut tan =
        TangentStepper::<_, 2, 2>::variational(Oscillator, 0.0, [1.0, 0.0], 0.01, identity, 2);
    for x in [
        run_to(&mut rk4, 1.0),
        run_to(&mut dp, 1.0),
        run_to(&mut tan, 1.0),
    ] {
        assert!((x[0] - 1f64.cos()).abs() < 1e-9, "{x:?}");
    }
    // RK4 and the tangent stepper advance the state with the same arithmetic
    assert_eq!(rk4.state(), tan.state());
    assert_eq!(rk4.steps(), 100);
    rk4.reset(0.0, [1.0, 0.0]);
    assert_eq!((rk4.t(), rk4.steps(), *rk4.state()), (0.0, 0, [1.0, 0.0]));
    let again = run_to(&mut rk4, 1.0);
    assert_eq!(&again, tan.state());
}

#[test]
fn dense_output_is_accurate_inside_a_step() {
    let tol = Dopri5Tolerances {
        rtol: 1e-10,
        atol: 1e-12,
        ..Default::default()
    };
    let mut st = Dopri5Stepper::new(Oscillator, 0.0, [1.0, 0.0], tol);
    let mut worst: f64 = 0.0;
    while st.t() < 10.0 {
        st.step().unwrap();
        let (a, b) = (st.t_prev(), st.t());
        for j in 0..=4 {
            let s = a + (b - a) * j as f64 / 4.0;
            worst = worst.max((st.interpolate(s)[0] - s.cos()).abs());
        }
        assert_eq!(st.derivative(), &Oscillator.rhs(st.t(), st.state()));
    }
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn the_escape_check_is_the_same_for_every_stepper() {
    let bound = EscapeBound::new(100.0);
    // RK4: the escape is at the end of the first step beyond the bound
    let mut rk4 = Rk4Stepper::new(BlowUp, 0.0, [1.0], 1e-3);
    let e = loop {
        if let Err(e) = bound.step(&mut rk4) {
            break e;
        }
    };
    assert!(matches!(e.reason, EscapeReason::NormExceeded { .. }));
    assert!(e.last_state[0] > 100.0 && (e.t - rk4.t()).abs() < 1e-15);
    // DOPRI5: the crossing |x| = 100 (t = 0.99 exactly) located in the step
    let mut dp = Dopri5Stepper::new(BlowUp, 0.0, [1.0], Dopri5Tolerances::default());
    let e = loop {
        if let Err(e) = bound.step(&mut dp) {
            break e;
        }
    };
    assert!((e.t - 0.99).abs() < 1e-6, "{}", e.t);
    assert!((e.last_state[0] - 100.0).abs() < 1e-3, "{:?}", e.last_state);
    // a non-finite start is an escape at once
    let e = bound.check_initial(2.0, &[f64::NAN]).unwrap();
    assert_eq!((e.t, e.reason), (2.0, EscapeReason::NonFinite));
}

#[test]
fn long_runs_and_sweeps_share_one_cancel_type() {
    let flag = AtomicBool::new(true);
    let ctl = Control {
        cancel: Some(&flag),
        on_progress: None,
    };
    let e = lyapunov_spectrum_with(
        &Oscillator,
        0.0,
        [1.0, 0.0],
        &LyapunovOptions::default(),
        &ctl,
    )
    .unwrap_err();
    assert_eq!(e, AnalysisError::Cancelled(Cancelled));
    assert!(e.is_cancelled());
    assert!(e.source().is_some());
    assert_eq!(sweep(&[1, 2, 3], |_, v| v, &ctl), Err(Cancelled));
    // progress: one tick per batch
    let ticks = std::sync::atomic::AtomicUsize::new(0);
    let count = || {
        ticks.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    let ctl = Control {
        cancel: None,
        on_progress: Some(&count),
    };
    let opts = LyapunovOptions {
        transient: 1.0,
        averaging: 10.0,
        batches: 5,
        ..Default::default()
    };
    lyapunov_spectrum_with(&Oscillator, 0.0, [1.0, 0.0], &opts, &ctl).unwrap();
    assert_eq!(ticks.load(std::sync::atomic::Ordering::Relaxed), 5);
}

#[test]
fn option_errors_carry_the_value_as_text() {
    let opts = LyapunovOptions {
        batches: 1,
        ..Default::default()
    };
    let e = lyapunov_spectrum_with(&Oscillator, 0.0, [1.0, 0.0], &opts, &Control::default())
        .unwrap_err();
    assert_eq!(
        e,
        AnalysisError::InvalidOption {
            option: "batches",
            value: "1".into(),
            requirement: ">= 2 (the uncertainty needs a spread)",
        }
    );
    assert_eq!(
        e.to_string(),
        "option `batches` = 1: must be >= 2 (the uncertainty needs a spread)"
    );
    let wrapped = AnalysisError::AtValue {
        index: 3,
        value: "0.5".into(),
        source: Box::new(e.clone()),
    };
    assert_eq!(wrapped.source().map(|s| s.to_string()), Some(e.to_string()));
}

#[test]
fn sweeps_run_over_any_copy_value() {
    let pairs = [(0usize, 1.5f64), (1, 2.5), (2, -1.0)];
    let r = sweep(&pairs, |i, (j, v)| (i == j, v * 2.0), &Control::default()).unwrap();
    assert_eq!(r, vec![(true, 3.0), (true, 5.0), (true, -2.0)]);
}

#[test]
fn the_finite_difference_jacobian_matches_a_written_one() {
    let fd = FiniteDifference::new(Oscillator);
    let x = [0.3, -0.7];
    let a = Oscillator.jacobian(0.0, &x);
    let n = fd.jacobian(0.0, &x);
    for i in 0..2 {
        for j in 0..2 {
            assert!((a[i][j] - n[i][j]).abs() < 1e-9);
        }
    }
    assert!(jacobian_error(&Oscillator, 0.0, &x) < 1e-9);
}
