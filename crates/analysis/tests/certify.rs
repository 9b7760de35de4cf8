//! Certified classes on systems with known answers: a damped linear
//! oscillator (period 1, exact multipliers), a slowly contracting one
//! (certified although its λ1 is inside the window's resolution), the
//! driven pendulum (|μ|² = e^(−T/q) exactly), the two-well Duffing period-1
//! and period-2 orbits and its chaos at (d, F) = (0.25, 0.40), a
//! two-frequency torus; and the rule that a contracting run is never
//! chaotic or quasi-periodic.

use std::f64::consts::{SQRT_2, TAU};

use analysis::{
    AttractorClass, CertifiedClass, CertifyOptions, ClassifyOptions, Jacobian, OdeSystem,
    OrbitOptions, PeriodicCertifyOptions, TorusOptions, Uncertain, certified_orbit,
    classified_orbit, propose_periods, torus_evidence,
};

use crate::forced::{Duffing, ForcedLinear};

fn options(transient: f64, record: f64) -> CertifyOptions {
    CertifyOptions {
        classify: ClassifyOptions {
            orbit: OrbitOptions {
                transient,
                record,
                ..Default::default()
            },
            ..Default::default()
        },
        ..Default::default()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn a_damped_linear_oscillator_is_periodic_one_with_its_exact_multipliers() {
    let sys = ForcedLinear {
        zeta: 0.1,
        f: 1.0,
        omega: 1.3,
    };
    let r = certified_orbit(&sys, 0.0, [1.0, 0.0], &options(200.0, 300.0)).unwrap();
    let CertifiedClass::Periodic(c) = &r.class else {
        panic!("{:?}", r.class)
    };
    let t = TAU / 1.3;
    assert_eq!(c.period, 1);
    // |μ| = e^{−ζT} for both of the complex pair, to the RK4 error
    assert!(rel(c.max_mu, (-0.1 * t).exp()) < 1e-8, "{}", c.max_mu);
    assert!(rel(c.implied_lambda1, -0.1) < 1e-7, "{}", c.implied_lambda1);
    // Newton from the latest section point: one step of a linear map
    assert!(c.newton_residual < 1e-12 && c.newton_iterations <= 2);
    let exact = sys.exact_section_point();
    let x = r.periodic.as_ref().expect("the full certificate").x;
    assert!((x[0] - exact[0]).abs() < 1e-8 && (x[1] - exact[1]).abs() < 1e-8);
}

#[test]
fn a_slowly_contracting_orbit_is_certified_although_its_exponent_is_unresolved() {
    // λ1 = −0.002, a fifth of the window's resolution 10 / 1000
    let sys = ForcedLinear {
        zeta: 0.002,
        f: 1.0,
        omega: 1.3,
    };
    let opts = options(50.0, 1000.0);
    let old = classified_orbit(&sys, 0.0, [1.0, 0.0], &opts.classify).unwrap();
    assert!(
        !matches!(old.class, AttractorClass::Periodic { .. }),
        "{}",
        old.class
    );
    let r = certified_orbit(&sys, 0.0, [1.0, 0.0], &opts).unwrap();
    let CertifiedClass::Periodic(c) = &r.class else {
        panic!("{:?}", r.class)
    };
    assert_eq!(c.period, 1);
    assert!(c.implied_lambda1.abs() < r.resolution / 4.0);
    assert!(
        rel(c.implied_lambda1, -0.002) < 1e-6,
        "{}",
        c.implied_lambda1
    );
    // the trajectory approaches at the leading multiplier's rate
    let rate = c.approach_rate.expect("a transient still visible");
    assert!(rel(rate, -0.002 * TAU / 1.3) < 0.05, "{rate}");
}

/// `θ'' + θ'/q + sin θ = g cos ω_D t` (Baker & Gollub, *Chaotic Dynamics*).
struct Pendulum {
    q: f64,
    g: f64,
    omega: f64,
}

impl OdeSystem<2> for Pendulum {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        [
            x[1],
            -x[1] / self.q - x[0].sin() + self.g * (self.omega * t).cos(),
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU / self.omega)
    }
}

impl Jacobian<2> for Pendulum {
    fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0, 1.0], [-x[0].cos(), -1.0 / self.q]]
    }
}

#[test]
fn the_driven_pendulum_period_one_orbit_has_the_liouville_modulus() {
    let sys = Pendulum {
        q: 2.0,
        g: 0.5,
        omega: 2.0 / 3.0,
    };
    let r = certified_orbit(&sys, 0.0, [0.0, 0.0], &options(300.0, 300.0)).unwrap();
    let CertifiedClass::Periodic(c) = &r.class else {
        panic!("{:?}", r.class)
    };
    assert_eq!(c.period, 1);
    // a complex pair: |μ|² = det M = exp(−T/q), exactly in the ODE
    let mu = &r
        .periodic
        .as_ref()
        .expect("the full certificate")
        .multipliers;
    assert!(mu[0].im.abs() > 1e-6, "{mu:?}");
    let t = TAU / sys.omega;
    assert!(rel(c.max_mu * c.max_mu, (-t / sys.q).exp()) < 1e-8);
}

fn duffing(delta: f64, gamma: f64, omega: f64) -> Duffing {
    Duffing {
        delta,
        alpha: -1.0,
        beta: 1.0,
        gamma,
        omega,
    }
}

#[test]
fn the_two_well_duffing_period_one_and_two_orbits_are_certified_minimal() {
    // Guckenheimer & Holmes §2.2: δ = 0.3, ω = 1.2; period 1 at γ = 0.2,
    // period 2 at γ = 0.28 (the period-2 orbit is also the period-4 one:
    // certified at its minimal period whichever return is closest)
    let delta = 0.3;
    for (gamma, period) in [(0.2, 1), (0.28, 2)] {
        let r = certified_orbit(
            &duffing(delta, gamma, 1.2),
            0.0,
            [1.0, 0.0],
            &options(1000.0, 300.0),
        )
        .unwrap();
        let CertifiedClass::Periodic(c) = &r.class else {
            panic!("γ = {gamma}: {:?}", r.class)
        };
        assert_eq!(c.period, period, "γ = {gamma}");
        assert!(c.max_mu < 1.0);
        // a complex pair: |μ|² = det = e^{−δkT}, so the implied λ1 is −δ/2
        let mu = &r
            .periodic
            .as_ref()
            .expect("the full certificate")
            .multipliers;
        assert!(mu[0].im.abs() > 1e-6, "{mu:?}");
        assert!(
            rel(c.implied_lambda1, -delta / 2.0) < 1e-7,
            "{}",
            c.implied_lambda1
        );
        // and the window's λ1 agrees within its error
        let (l, s) = (
            r.run.evidence.lambda1.unwrap(),
            r.run.evidence.sigma.unwrap(),
        );
        assert!(
            (l - c.implied_lambda1).abs() <= 3.0 * s,
            "γ = {gamma}: {l} ± {s}"
        );
    }
}

#[test]
fn the_two_well_duffing_at_d_025_f_040_is_certified_chaotic() {
    let r = certified_orbit(
        &duffing(0.25, 0.40, 1.0),
        0.0,
        [1.0, 0.0],
        &options(500.0, 3000.0),
    )
    .unwrap();
    let CertifiedClass::Chaotic(c) = &r.class else {
        panic!("{:?}", r.class)
    };
    assert!(c.lower_bound > c.resolution && c.k >= 0.5, "{c:?}");
}

/// A damped linear oscillator forced at ω = 1 beside an unforced Hopf
/// oscillator `ṙ = r(1 − r²)`, `φ̇ = √2`: on the section at `T = 2π` the
/// circle `r = 1` turns by `√2` turns a period, an invariant curve with
/// rotation number `√2 − 1`; exponents 0 (along it), −ζ and −2.
struct TorusSystem;

impl OdeSystem<4> for TorusSystem {
    fn rhs(&self, t: f64, x: &[f64; 4]) -> [f64; 4] {
        let [p, v, u, w] = *x;
        let g = 1.0 - u * u - w * w;
        [
            v,
            -p - 0.2 * v + t.cos(),
            u * g - SQRT_2 * w,
            w * g + SQRT_2 * u,
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU)
    }
}

impl Jacobian<4> for TorusSystem {
    fn jacobian(&self, _t: f64, x: &[f64; 4]) -> [[f64; 4]; 4] {
        let [_, _, u, w] = *x;
        let g = 1.0 - u * u - w * w;
        [
            [0.0, 1.0, 0.0, 0.0],
            [-1.0, -0.2, 0.0, 0.0],
            [0.0, 0.0, g - 2.0 * u * u, -2.0 * u * w - SQRT_2],
            [0.0, 0.0, -2.0 * u * w + SQRT_2, g - 2.0 * w * w],
        ]
    }
}

#[test]
fn the_torus_jacobian_is_the_derivative_of_its_field() {
    let x = [0.3, -0.2, 0.7, 0.4];
    let j = TorusSystem.jacobian(1.0, &x);
    let e = 1e-6;
    for c in 0..4 {
        let (mut a, mut b) = (x, x);
        a[c] += e;
        b[c] -= e;
        let (fa, fb) = (TorusSystem.rhs(1.0, &a), TorusSystem.rhs(1.0, &b));
        for r in 0..4 {
            let fd = (fa[r] - fb[r]) / (2.0 * e);
            assert!((fd - j[r][c]).abs() < 1e-8, "({r},{c})");
        }
    }
}

#[test]
fn a_two_frequency_torus_is_certified_quasi_periodic() {
    let r = certified_orbit(
        &TorusSystem,
        0.0,
        [0.0, 0.0, 0.5, 0.0],
        &options(200.0, 2000.0),
    )
    .unwrap();
    let CertifiedClass::QuasiPeriodic(c) = &r.class else {
        panic!("{:?}", r.class)
    };
    assert!(c.curve.torus && c.curve.rational.is_none());
    assert!(
        (c.curve.rotation_number - (SQRT_2 - 1.0)).abs() < 2e-3,
        "{c:?}"
    );
    assert!(c.lambda2 < -0.05, "{c:?}");
}

#[test]
fn proposed_periods_and_torus_evidence_on_made_up_sections() {
    // a period-3 sequence with a little noise: 3 and 6 proposed
    let section: Vec<[f64; 2]> = (0..40)
        .map(|j| [[1.0, 0.0], [0.0, 2.0], [-1.0, -1.0]][j % 3])
        .map(|p| [p[0] + 1e-4, p[1]])
        .collect();
    let (k, best) = propose_periods(&section, 8, 0.05);
    assert_eq!(k, vec![3, 6]);
    // closest return first
    let drift: Vec<[f64; 1]> = (0..20)
        .map(|j| [[0.0, 1.0][j % 2] + 1e-3 * j as f64])
        .collect();
    assert_eq!(propose_periods(&drift, 4, 0.5).0, vec![2, 4]);
    assert_eq!(best, Some(0.0));
    let opts = TorusOptions::default();
    // three clusters are not a curve
    let clusters: Vec<[f64; 2]> = (0..300)
        .map(|j| {
            let a = TAU * (j % 3) as f64 / 3.0 + 1e-3 * (j as f64).sin();
            [a.cos(), a.sin()]
        })
        .collect();
    assert!(!torus_evidence(&clusters, &opts).unwrap().closed);
    // a circle turned by the golden angle is one
    let golden = (5f64.sqrt() - 1.0) / 2.0;
    let circle: Vec<[f64; 2]> = (0..300)
        .map(|j| {
            let a = TAU * golden * j as f64;
            [2.0 + a.cos(), 0.5 * a.sin()]
        })
        .collect();
    let e = torus_evidence(&circle, &opts).unwrap();
    assert!(e.torus, "{e:?}");
    // about the centroid of an ellipse the angle does not turn uniformly:
    // the mean increment is within 1/(2n) of the rotation number
    assert!(
        (e.rotation_number - (golden - 1.0)).abs() < 0.5 / 300.0,
        "{e:?}"
    );
    // a cloud (a deterministic scatter in an annulus) is not
    let cloud: Vec<[f64; 2]> = (0..300)
        .map(|j| {
            let a = TAU * golden * j as f64;
            let r = 1.0 + 0.3 * ((j * 7919) % 101) as f64 / 101.0;
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    assert!(!torus_evidence(&cloud, &opts).unwrap().closed);
    // too few points: no evidence
    assert!(torus_evidence(&circle[..10], &opts).is_none());
}

#[test]
fn a_contracting_run_is_never_chaotic_or_quasi_periodic() {
    // the two-well Duffing (δ = 0.3, ω = 1.2) over γ from 0.1 to 0.45 on a
    // short window: every run with λ1 + 3σ < 0 is periodic, escaped, or
    // undecided because its transient is still shrinking
    let opts = options(200.0, 200.0);
    let mut contracting = 0;
    for i in 0..12 {
        let gamma = 0.1 + 0.35 * i as f64 / 11.0;
        let r = certified_orbit(&duffing(0.3, gamma, 1.2), 0.0, [1.0, 0.0], &opts).unwrap();
        let e = &r.run.evidence;
        let (Some(l), Some(s)) = (e.lambda1, e.sigma) else {
            continue;
        };
        if l + 3.0 * s < 0.0 {
            contracting += 1;
            assert!(
                matches!(
                    r.class,
                    CertifiedClass::Periodic(_)
                        | CertifiedClass::Escaped { .. }
                        | CertifiedClass::Undecided(Uncertain::TransientShrinking(_))
                ),
                "γ = {gamma}: {:?}",
                r.class
            );
        }
        if let CertifiedClass::QuasiPeriodic(c) = &r.class {
            assert!(c.curve.torus);
        }
    }
    assert!(contracting >= 4, "{contracting}");
}

#[test]
fn bad_options_are_named_before_any_work() {
    let sys = ForcedLinear {
        zeta: 0.1,
        f: 1.0,
        omega: 1.3,
    };
    let bad = |o: CertifyOptions, name: &str| {
        let e = certified_orbit(&sys, 0.0, [1.0, 0.0], &o).unwrap_err();
        assert!(e.to_string().contains(name), "{e} lacks {name}");
    };
    let with = |p: PeriodicCertifyOptions| CertifyOptions {
        periodic: p,
        ..Default::default()
    };
    bad(
        with(PeriodicCertifyOptions {
            max_period: 0,
            ..Default::default()
        }),
        "max_period",
    );
    bad(
        with(PeriodicCertifyOptions {
            rate_tol: 1.5,
            ..Default::default()
        }),
        "rate_tol",
    );
    bad(
        with(PeriodicCertifyOptions {
            recurrence_tol: f64::NAN,
            ..Default::default()
        }),
        "recurrence_tol",
    );
    bad(
        CertifyOptions {
            torus: TorusOptions {
                gap_ratio: 0.0,
                ..Default::default()
            },
            ..Default::default()
        },
        "gap_ratio",
    );
    bad(
        CertifyOptions {
            second_exponent_window: -1.0,
            ..Default::default()
        },
        "second_exponent_window",
    );
    bad(
        CertifyOptions {
            max_record: Some(10.0),
            ..Default::default()
        },
        "max_record",
    );
    // an autonomous system has no stroboscopic map
    let e = certified_orbit(
        &crate::common::Decay,
        0.0,
        [1.0],
        &CertifyOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("forcing_period"), "{e}");
}

/// `ẋ = −x³ − εx` with a (zero-amplitude) forcing period 2π: the sink at 0
/// has the multiplier `e^{−2πε}`, but from `x = 3` the transient decays
/// algebraically, far faster than that multiplier allows while `x² ≫ ε`.
pub(crate) struct Cubic {
    pub(crate) eps: f64,
}

impl OdeSystem<1> for Cubic {
    fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] {
        [-x[0] * x[0] * x[0] - self.eps * x[0] + 0.0 * t.cos()]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU)
    }
}

impl Jacobian<1> for Cubic {
    fn jacobian(&self, _t: f64, x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[-3.0 * x[0] * x[0] - self.eps]]
    }
}

#[test]
fn a_transient_that_does_not_contract_at_the_multipliers_rate_is_not_certified() {
    let sys = Cubic { eps: 0.001 };
    let run = classified_orbit(&sys, 0.0, [3.0], &options(0.0, 300.0).classify).unwrap();
    let opts = PeriodicCertifyOptions::default();
    let escape = OrbitOptions::default().escape;
    let why = analysis::certify_periodic(&sys, 0.0, 0.01, escape, &run.orbit.section, &opts)
        .unwrap()
        .unwrap_err();
    let analysis::NotPeriodic::NotApproaching {
        period: 1,
        measured,
        predicted,
    } = why
    else {
        panic!("{why:?}")
    };
    assert!(measured < 3.0 * predicted, "{measured} vs {predicted}");
    // once the transient is in the linear regime the same sink is certified
    let late = classified_orbit(&sys, 0.0, [0.01], &options(0.0, 300.0).classify).unwrap();
    let c = analysis::certify_periodic(&sys, 0.0, 0.01, escape, &late.orbit.section, &opts)
        .unwrap()
        .unwrap();
    assert!(rel(c.facts.implied_lambda1, -0.001) < 1e-6);
}

#[test]
fn an_undecided_run_goes_on_with_doubled_windows_up_to_its_limit() {
    let sys = Cubic { eps: 0.001 };
    let one = certified_orbit(&sys, 0.0, [3.0], &options(0.0, 300.0)).unwrap();
    assert!(
        matches!(one.class, CertifiedClass::Undecided(_)),
        "{:?}",
        one.class
    );
    assert_eq!(one.rounds, 1);
    // with a limit the transient dies into the linear regime and the sink
    // is certified; the window it needed is reported
    let grown = CertifyOptions {
        max_record: Some(9600.0),
        ..options(0.0, 300.0)
    };
    let r = certified_orbit(&sys, 0.0, [3.0], &grown).unwrap();
    let CertifiedClass::Periodic(c) = &r.class else {
        panic!("{:?}", r.class)
    };
    assert!(rel(c.implied_lambda1, -0.001) < 1e-6);
    assert!(r.rounds > 1 && r.rounds <= 6, "{} rounds", r.rounds);
    let window = r.run.evidence.window;
    assert!(window > 300.0 && window <= 9600.0 + TAU, "{window}");
    assert!(r.integrated > window);
    // a run certified at once makes one round whatever the limit
    let linear = ForcedLinear {
        zeta: 0.1,
        f: 1.0,
        omega: 1.3,
    };
    let first = CertifyOptions {
        max_record: Some(9600.0),
        ..options(200.0, 300.0)
    };
    assert_eq!(
        certified_orbit(&linear, 0.0, [1.0, 0.0], &first)
            .unwrap()
            .rounds,
        1
    );
}
