//! Property tests: for every variant, the analytic Jacobian, tangent map,
//! ∂f/∂t and the harmonic fast path agree with finite differences and with
//! each other at random states, times and parameters.

use analysis::{jacobian_fd, Jacobian, OdeSystem, SplitMix64, TimeDerivative};
use model::{FuelSlosh, Params, Variant};

/// A seeded generator, so failures reproduce.
type Rng = SplitMix64;

fn random_params(rng: &mut Rng) -> Params {
    Params {
        omega_n: rng.uniform(0.5, 2.0),
        zeta: rng.uniform(0.0, 0.2),
        alpha: rng.uniform(0.1, 2.0),
        omega_s: rng.uniform(0.5, 3.0),
        c_s: rng.uniform(0.0, 0.3),
        beta: rng.uniform(-1.5, 1.5),
        k_c: rng.uniform(-1.5, 1.5),
        f: rng.uniform(0.0, 1.0),
        omega: rng.uniform(0.5, 2.0),
    }
}

const CASES: usize = 300;

#[test]
fn jacobian_matches_central_differences_for_every_variant() {
    let mut rng = Rng::new(1);
    for variant in Variant::ALL {
        for case in 0..CASES {
            let p = if case == 0 {
                Params::default()
            } else {
                random_params(&mut rng)
            };
            let sys = FuelSlosh::new(&p, variant);
            let x: [f64; 4] = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            let t = rng.uniform(0.0, 100.0);
            let a = sys.jacobian(t, &x);
            let n = jacobian_fd(&sys, t, &x, 1e-5);
            for i in 0..4 {
                for j in 0..4 {
                    let tol = 1e-7 * (1.0 + a[i][j].abs());
                    assert!(
                        (a[i][j] - n[i][j]).abs() < tol,
                        "{variant} case {case}: J[{i}][{j}] = {} vs FD {}",
                        a[i][j],
                        n[i][j]
                    );
                }
            }
        }
    }
}

#[test]
fn tangent_map_is_the_jacobian_product() {
    let mut rng = Rng::new(2);
    for variant in Variant::ALL {
        for _ in 0..CASES {
            let sys = FuelSlosh::new(&random_params(&mut rng), variant);
            let x: [f64; 4] = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            let v: [f64; 4] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            let j = sys.jacobian(0.0, &x);
            let jv = sys.tangent(0.0, &x, &v);
            for i in 0..4 {
                let dense: f64 = (0..4).map(|k| j[i][k] * v[k]).sum();
                assert!(
                    (jv[i] - dense).abs() < 1e-12 * (1.0 + dense.abs()),
                    "{variant}: row {i}"
                );
            }
        }
    }
}

#[test]
fn time_derivative_and_phase_fast_path_agree_with_rhs() {
    let mut rng = Rng::new(3);
    for variant in Variant::ALL {
        for _ in 0..CASES {
            let sys = FuelSlosh::new(&random_params(&mut rng), variant);
            let x: [f64; 4] = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            let t = rng.uniform(0.0, 100.0);
            let w = sys
                .sin_cos_omega()
                .expect("forced model declares its frequency");
            let fast = sys.rhs_at_phase(t, (w * t).sin_cos(), &x);
            let plain = sys.rhs(t, &x);
            assert_eq!(fast, plain, "{variant}");
            let h = 1e-5;
            let (fp, fm) = (sys.rhs(t + h, &x), sys.rhs(t - h, &x));
            let dt = sys.time_derivative(t, &x);
            for i in 0..4 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!(
                    (dt[i] - fd).abs() < 1e-7 * (1.0 + fd.abs()),
                    "{variant}: ∂f{i}/∂t {} vs {fd}",
                    dt[i]
                );
            }
        }
    }
}

#[test]
fn divergence_is_the_trace_everywhere() {
    let mut rng = Rng::new(4);
    for variant in Variant::ALL {
        for _ in 0..CASES {
            let p = random_params(&mut rng);
            let sys = FuelSlosh::new(&p, variant);
            let x: [f64; 4] = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            let j = sys.jacobian(0.0, &x);
            let trace: f64 = (0..4).map(|i| j[i][i]).sum();
            let closed_form = -2.0 * p.zeta * p.omega_n - p.c_s;
            assert!((trace - sys.divergence()).abs() < 1e-15);
            assert!((trace - closed_form).abs() < 1e-14);
        }
    }
}

#[test]
fn printed_jacobian_is_the_papers_formula() {
    // The paper's printed J, entry by entry, at an arbitrary θ*.
    let p = Params::default();
    let sys = FuelSlosh::new(&p, Variant::Printed);
    let th: f64 = 0.8819;
    let k = -p.omega_n.powi(2) + 3.0 * p.alpha * th * th;
    let printed = [
        [0.0, 1.0, 0.0, 0.0],
        [k, -2.0 * p.zeta * p.omega_n, p.k_c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [
            -p.beta * k,
            2.0 * p.beta * p.zeta * p.omega_n,
            -p.omega_s.powi(2) - p.beta * p.k_c,
            -p.c_s,
        ],
    ];
    let j = sys.jacobian(0.0, &[th, 0.0, -0.3266, 0.0]);
    for i in 0..4 {
        for c in 0..4 {
            assert!((j[i][c] - printed[i][c]).abs() < 1e-15, "J[{i}][{c}]");
        }
    }
}

#[test]
fn variants_round_trip_their_names() {
    for v in Variant::ALL {
        assert_eq!(Variant::from_name(v.name()), Ok(v));
        assert!(!v.spec().summary.is_empty() && !v.spec().motivation.is_empty());
    }
    assert_eq!(Variant::default(), Variant::Printed);
    let e = Variant::from_name("double well").unwrap_err();
    assert!(e.contains("double-well-eq2"), "{e}");
}

/// The declared half-period symmetry holds: `f(S x, t + T/2) = S f(x, t)`
/// with `S = −I` for every variant, at random states, times and parameters
/// (the forcing `F sin ωt` changes sign half a period later; every other
/// term is odd in the state).
#[test]
fn the_declared_half_period_symmetry_holds_for_every_variant() {
    let mut rng = Rng::new(7);
    for variant in Variant::ALL {
        for _ in 0..CASES {
            let p = random_params(&mut rng);
            let sys = FuelSlosh::new(&p, variant);
            let s = sys.half_period_symmetry().expect("declared");
            let half = 0.5 * sys.forcing_period().unwrap();
            let x: [f64; 4] = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            let t = rng.uniform(0.0, 100.0);
            let sx: [f64; 4] = std::array::from_fn(|i| s[i] * x[i]);
            let a = sys.rhs(t + half, &sx);
            let b = sys.rhs(t, &x);
            for i in 0..4 {
                let want = s[i] * b[i];
                assert!(
                    (a[i] - want).abs() <= 1e-12 * (1.0 + want.abs()),
                    "{variant:?}: component {i}: {} vs {want}",
                    a[i]
                );
            }
        }
    }
}
