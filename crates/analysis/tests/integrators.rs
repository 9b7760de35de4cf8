//! Integrator validation against problems with known solutions.

use crate::common;
use common::{BlowUp, Oscillator};

use analysis::{
    Dopri5Options, Dopri5Tolerances, EscapeBound, EscapeReason, Jacobian, OdeSystem, Outcome,
    Rk4Options, dopri5, rk4,
};

/// x' = -x + sin t, x(0) = 0; exact x(t) = (sin t - cos t + e^{-t}) / 2.
/// `harmonic` selects whether the rotation fast path is declared.
struct Relax {
    harmonic: bool,
}

impl OdeSystem<1> for Relax {
    fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] {
        [-x[0] + t.sin()]
    }
    fn sin_cos_omega(&self) -> Option<f64> {
        self.harmonic.then_some(1.0)
    }
    fn rhs_at_phase(&self, _t: f64, sc: (f64, f64), x: &[f64; 1]) -> [f64; 1] {
        [-x[0] + sc.0]
    }
}
impl Jacobian<1> for Relax {
    fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[-1.0]]
    }
}

fn exact(t: f64) -> f64 {
    (t.sin() - t.cos() + (-t).exp()) / 2.0
}

fn rk4_error(sys: &Relax, h: f64, t_end: f64) -> f64 {
    let run = rk4(
        sys,
        0.0,
        [0.0],
        &Rk4Options {
            duration: t_end,
            dt: h,
            ..Default::default()
        },
    )
    .unwrap();
    let (t, x) = run.last().unwrap();
    (x[0] - exact(t)).abs()
}

#[test]
fn rk4_converges_with_order_four() {
    for harmonic in [false, true] {
        let sys = Relax { harmonic };
        let errs: Vec<f64> = [0.2, 0.1, 0.05, 0.025]
            .iter()
            .map(|&h| rk4_error(&sys, h, 10.0))
            .collect();
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (order - 4.0).abs() < 0.15,
                "harmonic={harmonic}: observed order {order}, errors {errs:?}"
            );
        }
    }
}

#[test]
fn harmonic_fast_path_matches_plain_rhs() {
    // long enough to cross several re-synchronisations of the phase clock
    let opts = Rk4Options {
        dt: 0.01,
        sample_dt: 1.0,
        ..Default::default()
    };
    let a = rk4(
        &Relax { harmonic: false },
        0.3,
        [0.1],
        &Rk4Options {
            duration: 300.0,
            ..opts
        },
    )
    .unwrap();
    let b = rk4(
        &Relax { harmonic: true },
        0.3,
        [0.1],
        &Rk4Options {
            duration: 300.0,
            ..opts
        },
    )
    .unwrap();
    assert_eq!(a.t, b.t);
    for (xa, xb) in a.x.iter().zip(&b.x) {
        assert!((xa[0] - xb[0]).abs() < 1e-12, "{} vs {}", xa[0], xb[0]);
    }
}

#[test]
fn dopri5_meets_its_tolerance_at_every_sample() {
    let opts = Dopri5Options {
        tolerances: Dopri5Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        },
        sample_dt: 0.1,
        ..Default::default()
    };
    let run = dopri5(
        &Relax { harmonic: false },
        0.0,
        [0.0],
        &Dopri5Options {
            duration: 20.0,
            ..opts
        },
    )
    .unwrap();
    assert!(run.outcome.is_completed());
    assert_eq!(run.len(), 201);
    assert_eq!(*run.t.last().unwrap(), 20.0);
    let worst = run
        .t
        .iter()
        .zip(&run.x)
        .map(|(&t, x)| (x[0] - exact(t)).abs())
        .fold(0.0, f64::max);
    // dense output is 4th order; global error stays near the tolerance
    assert!(worst < 1e-8, "worst dense-output error {worst}");
}

#[test]
fn dopri5_and_rk4_agree_on_oscillator() {
    let t_end = 50.0;
    let a = dopri5(
        &Oscillator,
        0.0,
        [1.0, 0.0],
        &Dopri5Options {
            duration: t_end,
            sample_dt: 1.0,
            ..Default::default()
        },
    )
    .unwrap();
    let b = rk4(
        &Oscillator,
        0.0,
        [1.0, 0.0],
        &Rk4Options {
            duration: t_end,
            dt: 1e-3,
            sample_dt: 1.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(a.len(), b.len());
    for ((ta, xa), (tb, xb)) in a.t.iter().zip(&a.x).zip(b.t.iter().zip(&b.x)) {
        assert!((ta - tb).abs() < 1e-9);
        assert!((xa[0] - ta.cos()).abs() < 1e-7, "dopri5 at {ta}");
        assert!((xb[0] - tb.cos()).abs() < 1e-9, "rk4 at {tb}");
    }
}

#[test]
fn escape_is_a_typed_outcome_with_its_time() {
    let bound = EscapeBound::new(1e3);
    let exact_t = 1.0 - 1e-3;
    let r = rk4(
        &BlowUp,
        0.0,
        [1.0],
        &Rk4Options {
            duration: 5.0,
            dt: 1e-4,
            escape: bound,
            ..Default::default()
        },
    )
    .unwrap();
    let Outcome::Escaped(e) = r.outcome else {
        panic!("rk4 did not report the escape")
    };
    assert!(matches!(e.reason, EscapeReason::NormExceeded { .. }));
    assert!((e.t - exact_t).abs() < 2e-4, "rk4 escape at {}", e.t);
    assert!(r.x.iter().all(|x| x[0].is_finite()));
    assert_eq!(r.last().unwrap(), (e.last_t, e.last_state));

    let d = dopri5(
        &BlowUp,
        0.0,
        [1.0],
        &Dopri5Options {
            duration: 5.0,
            escape: bound,
            ..Default::default()
        },
    )
    .unwrap();
    let Outcome::Escaped(e) = d.outcome else {
        panic!("dopri5 did not report the escape")
    };
    assert!((e.t - exact_t).abs() < 1e-7, "dopri5 escape at {}", e.t);
    assert!(
        d.x.iter()
            .all(|x| x[0].is_finite() && x[0].abs() <= 1e3 * (1.0 + 1e-9))
    );
}

#[test]
fn non_finite_start_escapes_at_once() {
    let r = rk4(
        &BlowUp,
        2.0,
        [f64::NAN],
        &Rk4Options {
            duration: 5.0,
            ..Default::default()
        },
    )
    .unwrap();
    let e = r.outcome.escape().expect("escaped");
    assert_eq!((e.t, e.reason), (2.0, EscapeReason::NonFinite));
    assert!(r.is_empty());
}

#[test]
fn bad_options_are_named_errors() {
    let msg = |e: analysis::AnalysisError| e.to_string();
    let e = rk4(
        &BlowUp,
        0.0,
        [0.0],
        &Rk4Options {
            duration: 1.0,
            dt: 0.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(msg(e).contains("`dt`"));
    let e = rk4(
        &BlowUp,
        0.0,
        [0.0],
        &Rk4Options {
            duration: -1.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(msg(e).contains("`duration`"));
    let e = rk4(
        &BlowUp,
        0.0,
        [0.0],
        &Rk4Options {
            duration: 1.0,
            sample_dt: 0.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(msg(e).contains("`sample_dt`"));
    let e = dopri5(
        &BlowUp,
        0.0,
        [0.0],
        &Dopri5Options {
            duration: 1.0,
            tolerances: Dopri5Tolerances {
                rtol: f64::NAN,
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(msg(e).contains("`rtol`"));
    let e = dopri5(
        &BlowUp,
        0.0,
        [0.0],
        &Dopri5Options {
            duration: 1.0,
            max_steps: 3,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, analysis::AnalysisError::TooManySteps { .. }));
}
