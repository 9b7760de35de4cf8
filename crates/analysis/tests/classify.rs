//! Attractor classification from one run: a torus, a slowly contracting
//! periodic orbit, a long period and an escape are never counted as chaos;
//! a forced periodic orbit, a limit cycle and Lorenz get their classes; the
//! orbit behind a classification is bit for bit [`orbit`]'s.

use crate::common;

use analysis::{
    AttractorClass, ClassRule, ClassifiedDiagramOptions, ClassifiedOrbit, ClassifyOptions, Control,
    Evidence, FiniteDifference, Jacobian, OdeSystem, OrbitOptions, StartPolicy, Undecided,
    classified_orbit, classified_orbit_diagram, orbit,
};
use common::{BlowUp, Lorenz, VanDerPol};

/// `ẍ + 2ζẋ + ω0² x = F cos ωt`: one stable periodic orbit (λ1 = −ζ) for
/// ζ > 0; for ζ = 0 and ω0/ω irrational a torus (λ1 = 0).
#[derive(Clone, Copy)]
struct ForcedLinear {
    zeta: f64,
    omega0: f64,
    omega: f64,
}

impl OdeSystem<2> for ForcedLinear {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        [
            x[1],
            -2.0 * self.zeta * x[1] - self.omega0 * self.omega0 * x[0] + (self.omega * t).cos(),
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU / self.omega)
    }
}

impl Jacobian<2> for ForcedLinear {
    fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0, 1.0], [-self.omega0 * self.omega0, -2.0 * self.zeta]]
    }
}

fn options(transient: f64, record: f64) -> ClassifyOptions {
    ClassifyOptions {
        orbit: OrbitOptions {
            transient,
            record,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// One line per case: class, λ1 ± σ, K, period (3 significant figures).
fn check_class<const N: usize>(name: &str, r: &ClassifiedOrbit<N>) -> String {
    let e = &r.evidence;
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
    format!(
        "{name}: {} (λ1 {} ± {}, K {}, period {}, window {:.1})",
        r.class,
        f(e.lambda1),
        f(e.sigma),
        f(e.k),
        e.return_period.map_or("-".to_string(), |p| p.to_string()),
        e.window
    )
}

#[test]
fn classes_of_systems_with_known_answers() {
    let mut lines = Vec::new();

    // a forced, damped linear oscillator: period 1, λ1 = −ζ
    let damped = ForcedLinear {
        zeta: 0.1,
        omega0: 1.0,
        omega: 1.3,
    };
    let r = classified_orbit(&damped, 0.0, [1.0, 0.0], &options(200.0, 300.0)).unwrap();
    assert_eq!(r.class, AttractorClass::Periodic { period: 1 });
    assert!((r.evidence.lambda1.unwrap() + 0.1).abs() < 1e-3);
    lines.push(check_class("forced damped oscillator", &r));

    // the undamped oscillator at an irrational frequency ratio: a torus
    let torus = ForcedLinear {
        zeta: 0.0,
        omega0: 1.0,
        omega: std::f64::consts::SQRT_2 - 1.0,
    };
    let r = classified_orbit(&torus, 0.0, [1.0, 0.0], &options(100.0, 3000.0)).unwrap();
    assert_eq!(r.class, AttractorClass::QuasiPeriodic);
    lines.push(check_class("two-frequency torus", &r));

    // a long period: ω0 / ω = 20 / 1 + 1/20 → the section returns after 20
    // periods, above max_period = 16; undamped, λ1 = 0
    let long = ForcedLinear {
        zeta: 0.0,
        omega0: 1.0,
        omega: 20.0 / 401.0,
    };
    let r = classified_orbit(
        &long,
        0.0,
        [0.0, 0.0],
        &options(0.0, 20.0 * 401.0 * 2.0 * 3.2),
    )
    .unwrap();
    assert_eq!(r.class, AttractorClass::QuasiPeriodic);
    lines.push(check_class("period 20 (> max_period)", &r));

    // slowly contracting: the free oscillation has not died out after the
    // transient, so the section does not return, yet λ1 = −ζ < 0
    let slow = ForcedLinear {
        zeta: 0.02,
        omega0: 1.0,
        omega: 1.3,
    };
    let r = classified_orbit(&slow, 0.0, [1.0, 0.0], &options(50.0, 1000.0)).unwrap();
    assert_eq!(
        r.class,
        AttractorClass::Undecided(Undecided::ContractingWithoutPeriod)
    );
    lines.push(check_class("slowly contracting periodic orbit", &r));

    // escape
    let r = classified_orbit(&BlowUp, 0.0, [1.0], &options(0.0, 10.0)).unwrap();
    assert_eq!(r.class, AttractorClass::Escaped);
    assert!(r.evidence.escape_time.is_some());
    lines.push(check_class("blow-up", &r));

    // autonomous: Lorenz is chaotic, van der Pol a limit cycle
    let r = classified_orbit(
        &FiniteDifference::new(Lorenz),
        0.0,
        [1.0, 1.0, 1.0],
        &options(50.0, 500.0),
    )
    .unwrap();
    assert_eq!(r.class, AttractorClass::Chaotic);
    assert!((r.evidence.lambda1.unwrap() - 0.906).abs() < 0.1);
    lines.push(check_class("Lorenz", &r));
    let r = classified_orbit(
        &FiniteDifference::new(VanDerPol),
        0.0,
        [2.0, 0.0],
        &options(50.0, 500.0),
    )
    .unwrap();
    assert_eq!(r.class, AttractorClass::Periodic { period: 1 });
    lines.push(check_class("van der Pol", &r));

    insta::assert_snapshot!(lines.join("\n"));
}

#[test]
fn the_orbit_behind_a_class_is_bit_for_bit_the_plain_orbit() {
    let sys = ForcedLinear {
        zeta: 0.05,
        omega0: 1.0,
        omega: 1.7,
    };
    let opts = options(30.0, 60.0);
    let c = classified_orbit(&sys, 0.0, [0.3, -0.1], &opts).unwrap();
    assert_eq!(c.orbit, orbit(&sys, 0.0, [0.3, -0.1], &opts.orbit).unwrap());
    let fd = FiniteDifference::new(Lorenz);
    let opts = options(5.0, 20.0);
    let c = classified_orbit(&fd, 0.0, [1.0, 1.0, 1.0], &opts).unwrap();
    assert_eq!(
        c.orbit,
        orbit(&Lorenz, 0.0, [1.0, 1.0, 1.0], &opts.orbit).unwrap()
    );
}

#[test]
fn a_classified_diagram_is_the_orbit_diagram_with_classes() {
    let values = [0.05, 0.1, 0.2];
    let make = |z: f64| ForcedLinear {
        zeta: z,
        omega0: 1.0,
        omega: 1.3,
    };
    let opts = options(100.0, 200.0);
    for start in StartPolicy::ALL {
        let c = classified_orbit_diagram(
            &values,
            make,
            0.0,
            [1.0, 0.0],
            &ClassifiedDiagramOptions {
                classify: opts,
                start,
                continued_transient: Some(100.0),
            },
            &Control::default(),
        )
        .unwrap();
        let plain = analysis::orbit_diagram(
            &values,
            make,
            0.0,
            [1.0, 0.0],
            &analysis::OrbitDiagramOptions {
                orbit: opts.orbit,
                start,
                continued_transient: Some(100.0),
            },
            &Control::default(),
        )
        .unwrap();
        for (c, p) in c.iter().zip(&plain) {
            assert_eq!(&c.orbit, p);
        }
        // the strongly damped end is periodic with λ1 ≈ −ζ
        let last = c.last().unwrap();
        assert_eq!(last.class, AttractorClass::Periodic { period: 1 });
        assert!((last.evidence.lambda1.unwrap() + 0.2).abs() < 1e-3);
    }
}

fn evidence(lambda1: f64, sigma: f64, k: f64, period: Option<usize>) -> Evidence {
    Evidence {
        window: 1000.0,
        escape_time: None,
        lambda1: Some(lambda1),
        sigma: Some(sigma),
        k: Some(k),
        return_period: period,
        return_distance: None,
        forced: true,
        stationary: false,
    }
}

#[test]
fn the_rule_as_a_table() {
    let rule = ClassRule::default();
    // tol = max(3σ, 10/T) = max(3σ, 0.01)
    let cases = [
        (evidence(-0.05, 0.001, 0.0, Some(2)), "period 2"),
        (
            evidence(-0.002, 0.001, 0.0, Some(2)),
            "undecided (returns, but λ1 not negative beyond its error)",
        ),
        (evidence(0.05, 0.001, 0.95, None), "chaotic"),
        // 3σ = 0.06 > 0.05: not resolved; a chaotic K then disagrees
        (
            evidence(0.05, 0.02, 0.95, None),
            "undecided (λ1 ≈ 0 but the 0-1 test chaotic)",
        ),
        (evidence(0.05, 0.02, 0.0, None), "quasi-periodic"),
        (
            evidence(0.05, 0.001, 0.2, None),
            "undecided (λ1 > 0 but the 0-1 test regular)",
        ),
        (evidence(0.0, 0.001, 0.05, None), "quasi-periodic"),
        (
            evidence(0.0, 0.001, 0.9, None),
            "undecided (λ1 ≈ 0 but the 0-1 test chaotic)",
        ),
        (
            evidence(-0.05, 0.001, 0.0, None),
            "undecided (λ1 < 0 but no period found)",
        ),
        (
            Evidence {
                escape_time: Some(3.0),
                ..evidence(0.5, 0.0, 1.0, None)
            },
            "escaped",
        ),
        (
            Evidence {
                lambda1: None,
                ..evidence(0.5, 0.0, 1.0, None)
            },
            "undecided (no exponent (tangent breakdown))",
        ),
        (
            Evidence {
                k: None,
                ..evidence(0.5, 0.0, 1.0, None)
            },
            "undecided (λ1 > 0 but the 0-1 test regular)",
        ),
    ];
    for (e, want) in cases {
        assert_eq!(rule.classify(&e).to_string(), want, "{e:?}");
    }
    // the resolution term: at T = 100 an exponent of 0.05 is not resolved
    let short = Evidence {
        window: 100.0,
        ..evidence(0.05, 0.001, 0.95, None)
    };
    assert_eq!(
        rule.classify(&short),
        AttractorClass::Undecided(Undecided::ZeroOneWithoutExponent)
    );
}

#[test]
fn bad_options_are_named() {
    let sys = ForcedLinear {
        zeta: 0.1,
        omega0: 1.0,
        omega: 1.0,
    };
    let bad = [
        (
            ClassifyOptions {
                batches: 1,
                ..Default::default()
            },
            "batches",
        ),
        (
            ClassifyOptions {
                zero_one_component: 2,
                ..Default::default()
            },
            "zero_one_component",
        ),
        (
            ClassifyOptions {
                reorth_interval: 0.0,
                ..Default::default()
            },
            "reorth_interval",
        ),
        (
            ClassifyOptions {
                samples_per_period: 0,
                ..Default::default()
            },
            "samples_per_period",
        ),
    ];
    for (opts, name) in bad {
        let err = classified_orbit(&sys, 0.0, [0.0, 0.0], &opts).unwrap_err();
        assert!(err.to_string().contains(name), "{err}");
    }
}
