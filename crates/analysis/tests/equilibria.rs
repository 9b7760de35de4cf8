//! Equilibria, eigenvalues and classification on Lorenz, whose equilibria
//! and characteristic polynomials are known in closed form.

use crate::common;

use common::sig;

use analysis::{
    Complex, EquilibriumOptions, Jacobian, Kind, OdeSystem, ZERO_TOL, classify, divergence,
    eigenvalues, find_equilibria,
};

struct Lorenz {
    sigma: f64,
    rho: f64,
    beta: f64,
}

impl OdeSystem<3> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
        let [x, y, z] = *x;
        [
            self.sigma * (y - x),
            x * (self.rho - z) - y,
            x * y - self.beta * z,
        ]
    }
}
impl Jacobian<3> for Lorenz {
    fn jacobian(&self, _t: f64, x: &[f64; 3]) -> [[f64; 3]; 3] {
        let [x, y, z] = *x;
        [
            [-self.sigma, self.sigma, 0.0],
            [self.rho - z, -1.0, -x],
            [y, x, -self.beta],
        ]
    }
}

const LORENZ: Lorenz = Lorenz {
    sigma: 10.0,
    rho: 28.0,
    beta: 8.0 / 3.0,
};

fn show(z: &Complex) -> String {
    format!(
        "{} {} {}i",
        sig(z.re, 6),
        if z.im < 0.0 { '-' } else { '+' },
        sig(z.im.abs(), 6)
    )
}

/// Render every equilibrium found with its residual bound, eigenvalues and kind.
fn check_equilibria<S: Jacobian<3>>(sys: &S, opts: &EquilibriumOptions<3>) -> String {
    let found = find_equilibria(sys, opts).unwrap();
    let mut out = String::new();
    for e in &found {
        let j = sys.jacobian(0.0, &e.x);
        let ev = eigenvalues(&j).unwrap();
        let c = classify(&ev, ZERO_TOL);
        let x: Vec<String> = e.x.iter().map(|v| sig(*v, 6)).collect();
        let ev: Vec<String> = ev.iter().map(show).collect();
        out += &format!(
            "x* = ({})  residual<1e-10: {}  {} (index {})\n    λ = {}\n",
            x.join(", "),
            e.residual < 1e-10,
            c.kind,
            c.index,
            ev.join(", ")
        );
    }
    out
}

#[test]
fn lorenz_equilibria_match_the_closed_form() {
    let opts = EquilibriumOptions::in_box([-20.0, -20.0, -5.0], [20.0, 20.0, 50.0]);
    let found = find_equilibria(&LORENZ, &opts).unwrap();
    let r = (LORENZ.beta * (LORENZ.rho - 1.0)).sqrt();
    let exact = [
        [-r, -r, LORENZ.rho - 1.0],
        [0.0, 0.0, 0.0],
        [r, r, LORENZ.rho - 1.0],
    ];
    assert_eq!(found.len(), 3, "{found:?}");
    for (f, e) in found.iter().zip(&exact) {
        for i in 0..3 {
            assert!(
                (f.x[i] - e[i]).abs() < 1e-12 * (1.0 + e[i].abs()),
                "{:?} vs {e:?}",
                f.x
            );
        }
        assert!(f.residual < 1e-10);
    }
    insta::assert_snapshot!(check_equilibria(&LORENZ, &opts), @"
    x* = (-8.48528e0, -8.48528e0, 2.70000e1)  residual<1e-10: true  saddle-focus (index 2)
        λ = -1.38546e1 + 0.00000e0i, 9.39556e-2 - 1.01945e1i, 9.39556e-2 + 1.01945e1i
    x* = (0.00000e0, 0.00000e0, 0.00000e0)  residual<1e-10: true  saddle (index 1)
        λ = -2.28277e1 + 0.00000e0i, -2.66667e0 + 0.00000e0i, 1.18277e1 + 0.00000e0i
    x* = (8.48528e0, 8.48528e0, 2.70000e1)  residual<1e-10: true  saddle-focus (index 2)
        λ = -1.38546e1 + 0.00000e0i, 9.39556e-2 - 1.01945e1i, 9.39556e-2 + 1.01945e1i
    ");
}

/// Each eigenvalue must be a root of the closed-form characteristic polynomial.
#[test]
fn lorenz_eigenvalues_are_roots_of_the_characteristic_polynomials() {
    let Lorenz {
        sigma: s,
        rho: r,
        beta: b,
    } = LORENZ;
    let eval = |c: &[f64], z: Complex| {
        // Horner in complex arithmetic, highest power first
        c.iter().fold(Complex::new(0.0, 0.0), |acc, &k| {
            Complex::new(
                acc.re * z.re - acc.im * z.im + k,
                acc.re * z.im + acc.im * z.re,
            )
        })
    };
    // origin: (λ + β)(λ² + (σ+1)λ − σ(ρ−1))
    let origin = [
        1.0,
        s + 1.0 + b,
        b * (s + 1.0) - s * (r - 1.0),
        -s * b * (r - 1.0),
    ];
    // C±: λ³ + (σ+β+1)λ² + β(σ+ρ)λ + 2σβ(ρ−1)
    let cpm = [1.0, s + b + 1.0, b * (s + r), 2.0 * s * b * (r - 1.0)];
    let q = (b * (r - 1.0)).sqrt();
    for (x, poly) in [
        ([0.0, 0.0, 0.0], origin),
        ([q, q, r - 1.0], cpm),
        ([-q, -q, r - 1.0], cpm),
    ] {
        for z in eigenvalues(&LORENZ.jacobian(0.0, &x)).unwrap() {
            let p = eval(&poly, z);
            assert!(
                p.abs() < 1e-10 * (1.0 + z.abs()).powi(3),
                "λ = {z} leaves residual {}",
                p.abs()
            );
        }
    }
    let ev0 = eigenvalues(&LORENZ.jacobian(0.0, &[0.0; 3])).unwrap();
    let root = ((s + 1.0).powi(2) + 4.0 * s * (r - 1.0)).sqrt();
    let expect = [(-(s + 1.0) - root) / 2.0, -b, (-(s + 1.0) + root) / 2.0];
    for (z, e) in ev0.iter().zip(expect) {
        assert!((z.re - e).abs() < 1e-12 && z.im == 0.0, "{z} vs {e}");
    }
    assert_eq!(classify(&ev0, ZERO_TOL).kind, Kind::Saddle);
}

#[test]
fn divergence_is_the_trace() {
    for x in [[0.0, 0.0, 0.0], [1.0, -2.0, 30.0]] {
        assert_eq!(
            divergence(&LORENZ, 0.0, &x),
            -(LORENZ.sigma + 1.0 + LORENZ.beta)
        );
    }
}

/// A linear system has exactly one equilibrium, found from every start.
#[test]
fn a_linear_system_has_one_equilibrium_with_known_eigenvalues() {
    struct Linear;
    impl OdeSystem<2> for Linear {
        fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
            [-x[0] + 2.0 * x[1] - 1.0, -3.0 * x[1] + 3.0]
        }
    }
    impl Jacobian<2> for Linear {
        fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
            [[-1.0, 2.0], [0.0, -3.0]]
        }
    }
    let found = find_equilibria(
        &Linear,
        &EquilibriumOptions::in_box([-5.0, -5.0], [5.0, 5.0]),
    )
    .unwrap();
    assert_eq!(found.len(), 1);
    assert!((found[0].x[0] - 1.0).abs() < 1e-14 && (found[0].x[1] - 1.0).abs() < 1e-14);
    let ev = eigenvalues(&Linear.jacobian(0.0, &found[0].x)).unwrap();
    assert_eq!(ev, vec![Complex::new(-3.0, 0.0), Complex::new(-1.0, 0.0)]);
    assert_eq!(classify(&ev, ZERO_TOL).kind, Kind::StableNode);
}

#[test]
fn bad_boxes_are_named_errors() {
    let e = find_equilibria(
        &LORENZ,
        &EquilibriumOptions::in_box([1.0, 0.0, 0.0], [0.0, 1.0, 1.0]),
    )
    .unwrap_err();
    assert!(e.to_string().contains("lower/upper"), "{e}");
    let opts = EquilibriumOptions {
        grid: 0,
        ..EquilibriumOptions::in_box([0.0; 3], [1.0; 3])
    };
    assert!(
        find_equilibria(&LORENZ, &opts)
            .unwrap_err()
            .to_string()
            .contains("`grid`")
    );
}
