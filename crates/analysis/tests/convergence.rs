//! Convergence evidence: observed orders on problems with known solutions,
//! a chaotic average agreeing across integrators, the target-precision
//! run, the DOPRI5 tangent engine, and the rule as a table.

use crate::common;

use analysis::{
    Agreement, Control, ConvergenceOptions, Dopri5Stepper, Dopri5Tolerances, Estimate,
    ExitTimeOptions, Integrator, Jacobian, LyapunovOptions, LyapunovOutcome, LyapunovSpectrum,
    OdeSystem, PrecisionTarget, QuantityKind, Stepper, TangentIntegrator, TimeDerivative,
    WindowStop, convergence_study, exit_time, lyapunov_spectrum, lyapunov_spectrum_extended,
    observed_order,
};
use common::{BlowUp, sig};

/// Lorenz (σ = 10, ρ = 28, β = 8/3) with its Jacobian.
struct Lorenz;
impl OdeSystem<3> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
        let [x, y, z] = *x;
        [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z]
    }
}
impl Jacobian<3> for Lorenz {
    fn jacobian(&self, _t: f64, x: &[f64; 3]) -> [[f64; 3]; 3] {
        let [x, y, z] = *x;
        [[-10.0, 10.0, 0.0], [28.0 - z, -1.0, -x], [y, x, -8.0 / 3.0]]
    }
}

/// `ẋ = A x`, eigenvalues −0.5 and −2.
struct Linear;
impl OdeSystem<2> for Linear {
    fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
        [-0.5 * x[0] + x[1], -2.0 * x[1]]
    }
}
impl Jacobian<2> for Linear {
    fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
        [[-0.5, 1.0], [0.0, -2.0]]
    }
}

/// A forced damped oscillator `x'' + 0.2 x' + x = cos t`: exponents of the
/// forced system −0.1 ± 0 (a focus, both −ζ), and an exact zero in the
/// extension.
struct Forced;
impl OdeSystem<2> for Forced {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        [x[1], -x[0] - 0.2 * x[1] + t.cos()]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU)
    }
}
impl Jacobian<2> for Forced {
    fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0, 1.0], [-1.0, -0.2]]
    }
}
impl TimeDerivative<2> for Forced {
    fn time_derivative(&self, t: f64, _x: &[f64; 2]) -> [f64; 2] {
        [0.0, -t.sin()]
    }
}

fn completed<const N: usize>(o: LyapunovOutcome<N>) -> LyapunovSpectrum<N> {
    match o {
        LyapunovOutcome::Completed(s) => s,
        other => panic!("not completed: {other:?}"),
    }
}

/// DOPRI5 with a fixed step `h` (tolerances so loose that every step is
/// accepted, `h_max = h`): the state at `t_end`.
fn dopri5_fixed<S: OdeSystem<N>, const N: usize>(
    sys: S,
    x0: [f64; N],
    h: f64,
    t_end: f64,
) -> [f64; N] {
    let tol = Dopri5Tolerances {
        rtol: 1e6,
        atol: 1e6,
        h_initial: Some(h),
        h_max: h,
        max_attempts: u64::MAX,
    };
    let mut st = Dopri5Stepper::new(sys, 0.0, x0, tol);
    st.stop_at(t_end);
    while st.t() < t_end {
        st.step().unwrap();
    }
    *st.state()
}

fn check_order(name: &str, steps: [f64; 3], values: [f64; 3], exact: f64) -> String {
    let (p, richardson) = observed_order(steps, values).expect("in the asymptotic range");
    let true_error = (values[0] - exact).abs();
    format!(
        "{name}: order {p:.2}, Richardson error {} (true {})",
        sig(richardson, 2),
        sig(true_error, 2)
    )
}

#[test]
fn rk4_exit_time_has_order_4_and_dopri5_order_5() {
    // x' = x² from 1 reaches |x| = 10 at t = 1 − 1/10 exactly.
    let exact = 0.9;
    let opts = ExitTimeOptions {
        radius: 10.0,
        duration: 2.0,
        ..Default::default()
    };
    let steps = [0.02, 0.01, 0.005];
    let rk4 = steps.map(|h| {
        exit_time(&BlowUp, 0.0, [1.0], &Integrator::Rk4 { h }, &opts)
            .unwrap()
            .unwrap()
    });
    let line = check_order("rk4 exit time", steps, rk4, exact);
    let (p, r) = observed_order(steps, rk4).unwrap();
    assert!((p - 4.0).abs() < 0.3, "{line}");
    assert!(((rk4[0] - exact).abs() / r - 1.0).abs() < 0.3, "{line}");

    // DOPRI5 at fixed steps, on the oscillator x'' = −x: x(t) = cos t.
    let hs = [0.2, 0.1, 0.05];
    let x = hs.map(|h| dopri5_fixed(common::Oscillator, [1.0, 0.0], h, 10.0)[0]);
    let line5 = check_order("dopri5 state at t = 10", hs, x, 10f64.cos());
    let (p5, _) = observed_order(hs, x).unwrap();
    assert!((p5 - 5.0).abs() < 0.3, "{line5}");
    insta::assert_snapshot!(format!("{line}\n{line5}"), @r"
    rk4 exit time: order 3.94, Richardson error 2.1e-6 (true 2.1e-6)
    dopri5 state at t = 10: order 5.10, Richardson error 8.8e-7 (true 8.8e-7)
    ");
}

#[test]
fn the_exit_time_ladder_converges_on_the_blow_up() {
    let opts = ExitTimeOptions {
        radius: 10.0,
        duration: 2.0,
        ..Default::default()
    };
    let conv = ConvergenceOptions {
        h: 0.02,
        ..Default::default()
    };
    let study = convergence_study(
        &conv,
        &[QuantityKind::Deterministic],
        |rung| {
            Ok(exit_time(&BlowUp, 0.0, [1.0], rung, &opts)?.map(|t| {
                vec![Estimate {
                    value: t,
                    error: 1e-6,
                }]
            }))
        },
        &Control::default(),
    )
    .unwrap();
    let q = &study.quantities[0];
    let lines: Vec<String> = study
        .ladder
        .iter()
        .zip(&q.values)
        .map(|(i, v)| format!("{}: {}", i.describe(), sig(v.unwrap().value - 0.9, 2)))
        .collect();
    assert!((q.observed_order.unwrap() - 4.0).abs() < 0.3);
    assert_eq!(q.agreement, Agreement::Agrees);
    // every DOPRI5 rung within its tolerance of the exact 0.9
    for v in &q.values[3..] {
        assert!((v.unwrap().value - 0.9).abs() < 1e-7);
    }
    insta::assert_snapshot!(lines.join("\n"), @r"
    rk4 h=0.02: 2.1e-6
    rk4 h=0.01: 1.4e-7
    rk4 h=0.005: 8.6e-9
    dopri5 rtol=1e-8: 1.2e-9
    dopri5 rtol=1e-10: -2.0e-11
    dopri5 rtol=1e-12: -2.0e-13
    ");
}

#[test]
fn dopri5_tangent_exponents_are_the_flows_to_the_tolerance() {
    let tol = Dopri5Tolerances {
        rtol: 1e-10,
        atol: 1e-12,
        ..Default::default()
    };
    let opts = LyapunovOptions {
        integrator: TangentIntegrator::Dopri5(tol),
        transient: 10.0,
        averaging: 100.0,
        ..Default::default()
    };
    let s = completed(lyapunov_spectrum(&Linear, 0.0, [1.0, 1.0], &opts).unwrap());
    assert!((s.exponents[0] + 0.5).abs() < 1e-8, "{:?}", s.exponents);
    assert!((s.exponents[1] + 2.0).abs() < 1e-8, "{:?}", s.exponents);
    assert!(s.sum_minus_divergence.unwrap().abs() < 1e-8);
    assert_eq!(s.stop, WindowStop::Fixed);

    // the extension of a forced focus: (0, −0.1, −0.1) in some order, and
    // the same spectrum as RK4 over the same window (both converged)
    let opts = LyapunovOptions {
        averaging: 2000.0,
        ..opts
    };
    let s =
        completed(lyapunov_spectrum_extended::<_, 2, 3>(&Forced, 0.0, [0.0, 0.0], &opts).unwrap());
    let mut e = s.exponents.clone();
    e.sort_by(|a, b| b.total_cmp(a));
    assert!(
        e[0].abs() < 1e-3 && (e[1] + 0.1).abs() < 1e-2 && (e[2] + 0.1).abs() < 1e-2,
        "{e:?}"
    );
    assert!(s.sum_minus_divergence.unwrap().abs() < 1e-8);
    let rk4 = LyapunovOptions {
        integrator: TangentIntegrator::Rk4,
        ..opts
    };
    let r =
        completed(lyapunov_spectrum_extended::<_, 2, 3>(&Forced, 0.0, [0.0, 0.0], &rk4).unwrap());
    for (a, b) in s.exponents.iter().zip(&r.exponents) {
        assert!(
            (a - b).abs() < 1e-5,
            "dopri5 {:?} rk4 {:?}",
            s.exponents,
            r.exponents
        );
    }
}

#[test]
fn lorenz_lambda1_agrees_across_integrators_within_errors() {
    let base = LyapunovOptions {
        k: Some(1),
        transient: 50.0,
        averaging: 1000.0,
        history_points: 0,
        ..Default::default()
    };
    let conv = ConvergenceOptions {
        rtols: vec![1e-8, 1e-10],
        ..Default::default()
    };
    let study = convergence_study(
        &conv,
        &[QuantityKind::Average],
        |rung| {
            let o =
                lyapunov_spectrum(&Lorenz, 0.0, [1.0, 1.0, 1.0], &rung.lyapunov_options(&base))?;
            Ok(match o.spectrum() {
                Some(s) => Ok(vec![Estimate {
                    value: s.exponents[0],
                    error: s.uncertainty[0],
                }]),
                None => Err("no spectrum".into()),
            })
        },
        &Control::default(),
    )
    .unwrap();
    let q = &study.quantities[0];
    let text: Vec<String> = study
        .ladder
        .iter()
        .zip(&q.values)
        .map(|(i, v)| {
            let v = v.unwrap();
            format!(
                "{}: {} ± {}",
                i.describe(),
                sig(v.value, 3),
                sig(v.error, 1)
            )
        })
        .collect();
    assert_eq!(q.agreement, Agreement::Agrees, "{}", text.join("\n"));
    assert_eq!(q.observed_order, None, "an average gets no order");
    for v in &q.values {
        let v = v.unwrap();
        assert!(
            (v.value - 0.9056).abs() < 3.0 * v.error + 0.01,
            "{}",
            text.join("\n")
        );
    }
}

#[test]
fn a_target_precision_run_stops_at_its_target() {
    let target = PrecisionTarget {
        half_width: 0.02,
        ..PrecisionTarget::new(0.02)
    };
    let opts = LyapunovOptions {
        k: Some(1),
        transient: 50.0,
        averaging: 200.0,
        history_points: 0,
        target: Some(target),
        ..Default::default()
    };
    let s = completed(lyapunov_spectrum(&Lorenz, 0.0, [1.0, 1.0, 1.0], &opts).unwrap());
    let WindowStop::TargetReached { half_width } = s.stop else {
        panic!("{:?}", s.stop)
    };
    assert!(half_width <= 0.02);
    assert!((half_width - 1.96 * s.uncertainty[0]).abs() < 1e-15);
    assert!(
        s.averaging_time > 200.0,
        "the fixed window was too short: it grew"
    );
    assert_eq!(s.batch_means.len() as f64 * 20.0, s.averaging_time.round());
    // the known exponent lies inside the interval (with the O(1/T) bias)
    assert!(
        (s.exponents[0] - 0.9056).abs() < 2.0 * half_width,
        "{}",
        s.exponents[0]
    );

    // a target out of reach stops at the limit and says so
    let opts = LyapunovOptions {
        target: Some(PrecisionTarget {
            half_width: 1e-6,
            z: 1.96,
            max_averaging: 400.0,
        }),
        ..opts
    };
    let s = completed(lyapunov_spectrum(&Lorenz, 0.0, [1.0, 1.0, 1.0], &opts).unwrap());
    assert!(matches!(s.stop, WindowStop::LimitReached { half_width } if half_width > 1e-6));
    assert_eq!(s.averaging_time.round(), 400.0);
}

#[test]
fn bad_options_are_named() {
    let bad = |o: LyapunovOptions| {
        lyapunov_spectrum(&Linear, 0.0, [1.0, 1.0], &o)
            .unwrap_err()
            .to_string()
    };
    let tol = Dopri5Tolerances {
        rtol: -1.0,
        ..Default::default()
    };
    let e = bad(LyapunovOptions {
        integrator: TangentIntegrator::Dopri5(tol),
        ..Default::default()
    });
    assert!(e.contains("rtol"), "{e}");
    let e = bad(LyapunovOptions {
        target: Some(PrecisionTarget::new(0.0)),
        ..Default::default()
    });
    assert!(e.contains("target.half_width"), "{e}");
    let e = convergence_study(
        &ConvergenceOptions {
            h: f64::NAN,
            ..Default::default()
        },
        &[],
        |_| Ok(Ok(vec![])),
        &Control::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`h`"), "{e}");
    let e = exit_time(
        &BlowUp,
        0.0,
        [1.0],
        &Integrator::Rk4 { h: 0.0 },
        &ExitTimeOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`h`"), "{e}");
}

/// The rule on made-up rungs: (value, error) per rung of the default
/// ladder (6 rungs), or `None` for a rung without a value.
/// (value, error) of each of the 6 rungs, `None` for a rung without one.
type Rungs = [Option<(f64, f64)>; 6];

fn check_rule(rows: &[(&str, Rungs)]) -> String {
    let mut out = Vec::new();
    for (name, rungs) in rows {
        let study = convergence_study(
            &ConvergenceOptions::default(),
            &[QuantityKind::Deterministic],
            |rung| {
                let i = ConvergenceOptions::default()
                    .ladder()
                    .iter()
                    .position(|r| r == rung)
                    .unwrap();
                Ok(rungs[i]
                    .map(|(value, error)| vec![Estimate { value, error }])
                    .ok_or_else(|| "escaped".to_string()))
            },
            &Control::default(),
        )
        .unwrap();
        let q = &study.quantities[0];
        let agreement = match &q.agreement {
            Agreement::Agrees => "agrees".to_string(),
            Agreement::Disagrees { rung, ratio } => {
                format!("disagrees at rung {rung} (ratio {ratio:.2})")
            }
            Agreement::Missing { rung, reason } => format!("missing at rung {rung} ({reason})"),
        };
        out.push(format!(
            "{name}: {agreement}; spread {}; widened {}; order {}; rtol order {}",
            q.spread.map_or("—".into(), |v| sig(v, 2)),
            q.widened_error.map_or("—".into(), |v| sig(v, 2)),
            q.observed_order.map_or("—".into(), |v| format!("{v:.2}")),
            q.tolerance_order.map_or("—".into(), |v| format!("{v:.2}")),
        ));
    }
    out.join("\n")
}

#[test]
fn the_rule_as_a_table() {
    let e = 1e-3;
    let s = |v: f64| Some((v, e));
    insta::assert_snapshot!(check_rule(&[
        ("identical", [s(1.0), s(1.0), s(1.0), s(1.0), s(1.0), s(1.0)]),
        ("within 3σ combined", [s(1.0), s(1.004), s(0.996), s(1.0), s(1.0), s(1.0)]),
        ("one rung at 5σ", [s(1.0), s(1.0), s(1.0), s(1.0), s(1.0 + 5.0 * e * 2f64.sqrt()), s(1.0)]),
        ("order-4 ladder", [Some((1.0 + 16e-4, 0.0)), Some((1.0 + 1e-4, 0.0)), Some((1.0 + 1e-4 / 16.0, 0.0)), Some((1.0, 0.0)), Some((1.0, 0.0)), Some((1.0, 0.0))]),
        ("a rung escaped", [s(1.0), s(1.0), None, s(1.0), s(1.0), s(1.0)]),
        ("the reference escaped", [None, s(1.0), s(1.0), s(1.0), s(1.0), s(1.0)]),
        // DOPRI5 errors 1e-6, 1e-8, 1e-10 at rtol 1e-8, 1e-10, 1e-12: order 1 in rtol
        ("DOPRI5 order 1 in rtol", [Some((1.0 + 16e-4, 0.0)), Some((1.0 + 1e-4, 0.0)), Some((1.0 + 1e-4 / 16.0, 0.0)), Some((1.0 + 1e-6, 0.0)), Some((1.0 + 1e-8, 0.0)), Some((1.0 + 1e-10, 0.0))]),
        // an order-4 RK4 ladder whose differences are below the DOPRI5 rungs' spread: no order
        ("RK4 below the DOPRI5 spread", [Some((1.0 + 16e-10, 0.0)), Some((1.0 + 1e-10, 0.0)), Some((1.0 + 1e-10 / 16.0, 0.0)), Some((1.0, 0.0)), Some((1.0 + 1e-8, 0.0)), Some((1.0 - 1e-8, 0.0))]),
        // differences 5.1e-7 then 4e-10: p = 10.3, beyond twice RK4's order
        ("superconvergent", [Some((1.0 + 5.12e-7, 0.0)), Some((1.0 + 4e-10, 0.0)), Some((1.0, 0.0)), Some((1.0, 0.0)), Some((1.0, 0.0)), Some((1.0, 0.0))]),
    ]), @r"
    identical: agrees; spread 0.0e0; widened 1.0e-3; order —; rtol order —
    within 3σ combined: agrees; spread 4.0e-3; widened 1.0e-3; order —; rtol order —
    one rung at 5σ: disagrees at rung 4 (ratio 1.67); spread 7.1e-3; widened 7.1e-3; order —; rtol order —
    order-4 ladder: disagrees at rung 1 (ratio inf); spread 1.6e-3; widened 1.6e-3; order 4.00; rtol order —
    a rung escaped: missing at rung 2 (escaped); spread 0.0e0; widened 1.0e-3; order —; rtol order —
    the reference escaped: missing at rung 0 (escaped); spread —; widened —; order —; rtol order —
    DOPRI5 order 1 in rtol: disagrees at rung 1 (ratio inf); spread 1.6e-3; widened 1.6e-3; order 4.00; rtol order 1.00
    RK4 below the DOPRI5 spread: disagrees at rung 1 (ratio inf); spread 1.2e-8; widened 1.2e-8; order —; rtol order —
    superconvergent: disagrees at rung 1 (ratio inf); spread 5.1e-7; widened 5.1e-7; order —; rtol order —
    ");
}
