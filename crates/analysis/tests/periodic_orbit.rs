//! Periodic orbits of forced systems by Newton on the stroboscopic map:
//! the forced linear oscillator (orbit and multipliers known exactly), the
//! Duffing oscillator, the Liouville check on every orbit, and typed
//! failures for bad options and failed Newton runs.

use crate::common;
use crate::forced;

use std::f64::consts::TAU;

use common::sig;
use forced::{Duffing, ForcedLinear, cpow, rk4_stability};

use analysis::{
    AnalysisError, Complex, Jacobian, OdeSystem, OrbitOptions, PeriodicOrbit, PeriodicOrbitError,
    PeriodicOrbitOptions, StrobeGrid, StrobeOptions, monodromy, orbit, periodic_orbit, strobe_map,
};

fn show(z: &Complex) -> String {
    if z.im == 0.0 {
        sig(z.re, 8)
    } else {
        format!(
            "{} {} {}i",
            sig(z.re, 8),
            if z.im < 0.0 { '-' } else { '+' },
            sig(z.im.abs(), 8)
        )
    }
}

/// Render an orbit: its grid, section points, multipliers with their
/// moduli and the stability; asserts the Liouville check (`< 1e-8`) and
/// that every point maps to the next.
fn check_orbit<S: Jacobian<N>, const N: usize>(sys: &S, orbit: &PeriodicOrbit<N>) -> String {
    assert!(
        orbit.liouville.rel_diff < 1e-8,
        "Liouville: {:?}",
        orbit.liouville
    );
    assert!(orbit.residual <= 1e-10, "residual {}", orbit.residual);
    let k = orbit.points.len();
    for (i, x) in orbit.points.iter().enumerate() {
        let next = strobe_map(sys, &orbit.grid, *x, 1).unwrap();
        let expect = orbit.points[(i + 1) % k];
        let d: f64 = (0..N).map(|j| (next[j] - expect[j]).powi(2)).sum::<f64>();
        assert!(d.sqrt() < 1e-9, "point {i} does not map to the next");
    }
    let mut out = format!(
        "period {}  M = {} steps of h = {}  stable: {}\n",
        orbit.period,
        orbit.grid.steps_per_period,
        sig(orbit.grid.h, 6),
        orbit.stable
    );
    for x in &orbit.points {
        let x: Vec<String> = x.iter().map(|v| sig(*v, 8)).collect();
        out += &format!("  x = ({})\n", x.join(", "));
    }
    for z in &orbit.multipliers {
        out += &format!("  μ = {}   |μ| = {}\n", show(z), sig(z.abs(), 8));
    }
    out += &format!(
        "  det M = {}  exp ∫div f = {}  Liouville < 1e-8: true\n",
        sig(orbit.liouville.det, 8),
        sig(orbit.liouville.exp_div_integral, 8)
    );
    out
}

/// `x'' + 0.2x' + x = cos 1.3t`: Newton lands on the exact periodic
/// solution up to the RK4 error, in one step (the map is affine), and the
/// multipliers are those of the RK4 map, `R(hλ)^M`, to rounding, and
/// `e^{λT}` to `O(h⁴)`.
#[test]
fn forced_linear_oscillator_orbit_and_multipliers_are_exact() {
    let sys = ForcedLinear {
        zeta: 0.1,
        f: 1.0,
        omega: 1.3,
    };
    let orbit = periodic_orbit(&sys, [0.0, 0.0], &PeriodicOrbitOptions::default()).unwrap();
    assert!(orbit.iterations <= 2, "{} iterations", orbit.iterations);
    let exact = sys.exact_section_point();
    for i in 0..2 {
        assert!(
            (orbit.x()[i] - exact[i]).abs() < 1e-9,
            "{:?} vs {exact:?}",
            orbit.x()
        );
    }
    let (h, m) = (orbit.grid.h, orbit.grid.steps_per_period);
    let t = TAU / sys.omega;
    // each multiplier against the nearest of R(hλ)^M and of e^{λT} (the
    // pair's arguments wrap around ±π, so pair by distance)
    let near = |mu: &Complex, list: &[Complex]| {
        list.iter()
            .map(|z| (mu.re - z.re).hypot(mu.im - z.im))
            .fold(f64::INFINITY, f64::min)
    };
    let lambda = sys.lambda();
    let rk4: Vec<Complex> = lambda
        .iter()
        .map(|l| cpow(rk4_stability(Complex::new(h * l.re, h * l.im)), m))
        .collect();
    let flow: Vec<Complex> = lambda
        .iter()
        .map(|l| {
            let r = (l.re * t).exp();
            Complex::new(r * (l.im * t).cos(), r * (l.im * t).sin())
        })
        .collect();
    for mu in &orbit.multipliers {
        assert!(near(mu, &rk4) < 1e-13, "{mu} vs {rk4:?}");
        assert!(near(mu, &flow) < 1e-8, "{mu} vs {flow:?}");
    }
    // a section at another phase: the exact solution at t0 = 1
    let at_one = PeriodicOrbitOptions {
        strobe: StrobeOptions {
            t0: 1.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let shifted = periodic_orbit(&sys, [0.0, 0.0], &at_one).unwrap();
    let [a, bw] = sys.exact_section_point();
    let (w, b) = (sys.omega, bw / sys.omega);
    let exact_one = [
        a * w.cos() + b * w.sin(),
        -a * w * w.sin() + b * w * w.cos(),
    ];
    for (got, want) in shifted.x().iter().zip(&exact_one) {
        assert!((got - want).abs() < 1e-9, "{:?}", shifted.x());
    }
    let exact: Vec<String> = exact.iter().map(|v| sig(*v, 8)).collect();
    insta::assert_snapshot!(
        "forced_linear",
        format!(
            "exact x = ({})\n{}",
            exact.join(", "),
            check_orbit(&sys, &orbit)
        )
    );
}

/// The period-1 orbit of the two-well Duffing oscillator
/// `x'' + 0.3x' − x + x³ = γ cos 1.2t` (Guckenheimer & Holmes,
/// *Nonlinear Oscillations, Dynamical Systems, and Bifurcations of Vector
/// Fields*, §2.2) in the right well at γ = 0.2, from a rough guess, and the
/// period-2 orbit at γ = 0.28 (from a section point of its orbit diagram):
/// the multipliers of the period-2 orbit are those of P² at either point.
#[test]
fn duffing_period_one_and_period_two_orbits() {
    let duffing = |gamma| Duffing {
        delta: 0.3,
        alpha: -1.0,
        beta: 1.0,
        gamma,
        omega: 1.2,
    };
    let p1 = periodic_orbit(&duffing(0.2), [1.0, 0.0], &PeriodicOrbitOptions::default()).unwrap();
    // quadratic convergence: a handful of iterations from a rough guess
    assert!(p1.iterations <= 8, "{} iterations", p1.iterations);
    // the map is the orbit diagrams' own (same step grid): a long run lands
    // on the Newton orbit to rounding, not to the O(h⁴) of another grid
    let run = orbit(
        &duffing(0.2),
        0.0,
        [1.0, 0.0],
        &OrbitOptions {
            transient: 2000.0,
            record: 20.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(run.grid.steps_per_period, Some(p1.grid.steps_per_period));
    for (a, b) in run.section[0].iter().zip(&p1.x()) {
        assert!(
            (a - b).abs() < 1e-13,
            "{:?} vs {:?}",
            run.section[0],
            p1.x()
        );
    }
    let opts2 = PeriodicOrbitOptions {
        period: 2,
        ..Default::default()
    };
    let p2 = periodic_orbit(&duffing(0.28), [0.59, 0.38], &opts2).unwrap();
    // the two points of the period-2 orbit have the same multipliers
    let other = periodic_orbit(&duffing(0.28), p2.points[1], &opts2).unwrap();
    for (a, b) in p2.multipliers.iter().zip(&other.multipliers) {
        assert!((a.re - b.re).abs() < 1e-9 && (a.im - b.im).abs() < 1e-9);
    }
    // a period-2 orbit is not a period-1 orbit
    let d = (p2.points[0][0] - p2.points[1][0]).abs();
    assert!(d > 0.1, "{d}");
    insta::assert_snapshot!(
        "duffing",
        format!(
            "γ = 0.2\n{}γ = 0.28\n{}",
            check_orbit(&duffing(0.2), &p1),
            check_orbit(&duffing(0.28), &p2)
        )
    );
}

/// Newton converges quadratically, because the monodromy matrix is the
/// exact derivative of the RK4 map: the residual after n iterations (the
/// last residual of a run stopped at `max_iter = n`) roughly squares.
#[test]
fn newton_converges_quadratically() {
    let sys = Duffing {
        delta: 0.3,
        alpha: -1.0,
        beta: 1.0,
        gamma: 0.2,
        omega: 1.2,
    };
    let guess = [0.7, 0.3];
    let mut res = Vec::new();
    for n in 1..=6 {
        let o = PeriodicOrbitOptions {
            max_iter: n,
            residual_tol: 1e-15,
            step_tol: 1e-300,
            ..Default::default()
        };
        match periodic_orbit(&sys, guess, &o) {
            Err(PeriodicOrbitError::NoConvergence { residual, .. }) => res.push(residual),
            Ok(orbit) => {
                res.push(orbit.residual);
                break;
            }
            Err(e) => panic!("{e}"),
        }
    }
    // quadratic: r_{n+1} ≤ C r_n² while above rounding
    for w in res.windows(2) {
        if w[1] > 1e-13 {
            assert!(w[1] < 10.0 * w[0] * w[0], "{res:?}");
        }
    }
    assert!(*res.last().unwrap() < 1e-13, "{res:?}");
    let text: Vec<String> = res
        .iter()
        .enumerate()
        .map(|(i, r)| {
            format!(
                "{}: {}",
                i + 1,
                if *r < 1e-13 {
                    "< 1e-13".into()
                } else {
                    sig(*r, 2)
                }
            )
        })
        .collect();
    insta::assert_snapshot!("newton_residuals", text.join("\n"));
}

/// The monodromy matrix is the derivative of the map: central differences
/// of `P²` agree with it to the differences' error, and the state of
/// [`monodromy`] is the state-only map bit for bit.
#[test]
fn the_monodromy_matrix_is_the_derivative_of_the_map() {
    let sys = Duffing {
        delta: 0.2,
        alpha: 1.0,
        beta: 1.0,
        gamma: 0.3,
        omega: 1.35,
    };
    let grid = StrobeGrid::new(&sys, &StrobeOptions::default()).unwrap();
    let x0 = [0.3, -0.4];
    let m = monodromy(&sys, &grid, x0, 2).unwrap();
    assert_eq!(m.x, strobe_map(&sys, &grid, x0, 2).unwrap());
    assert_eq!(m.points.len(), 2);
    assert_eq!(m.points[1], strobe_map(&sys, &grid, x0, 1).unwrap());
    let e = 1e-6;
    for j in 0..2 {
        let mut a = x0;
        let mut b = x0;
        a[j] += e;
        b[j] -= e;
        let (pa, pb) = (
            strobe_map(&sys, &grid, a, 2).unwrap(),
            strobe_map(&sys, &grid, b, 2).unwrap(),
        );
        for i in 0..2 {
            let fd = (pa[i] - pb[i]) / (2.0 * e);
            assert!(
                (fd - m.matrix[i][j]).abs() < 1e-7 * (1.0 + fd.abs()),
                "({i},{j})"
            );
        }
    }
    // constant divergence −δ: the integral is −δ·2T to rounding
    assert!((m.div_integral + 0.2 * 2.0 * grid.period).abs() < 1e-12);
}

/// `x' = 1`, "forced" with period 1: `P(x) = x + 1`, `M = 1`, so `I − M = 0`.
struct Drift;
impl OdeSystem<1> for Drift {
    fn rhs(&self, _t: f64, _x: &[f64; 1]) -> [f64; 1] {
        [1.0]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(1.0)
    }
}
impl Jacobian<1> for Drift {
    fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[0.0]]
    }
}

/// `x' = x² + cos 2πt`: blows up from `x = 2` within the first period.
struct Blow;
impl OdeSystem<1> for Blow {
    fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] {
        [x[0] * x[0] + (TAU * t).cos()]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(1.0)
    }
}
impl Jacobian<1> for Blow {
    fn jacobian(&self, _t: f64, x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[2.0 * x[0]]]
    }
}

/// An unforced system (no period).
struct Free;
impl OdeSystem<1> for Free {
    fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
        [-x[0]]
    }
}
impl Jacobian<1> for Free {
    fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[-1.0]]
    }
}

fn kind<const N: usize>(e: &PeriodicOrbitError<N>) -> String {
    match e {
        PeriodicOrbitError::Analysis(AnalysisError::InvalidOption { option, .. }) => {
            format!("invalid option `{option}`")
        }
        PeriodicOrbitError::Analysis(other) => format!("invalid: {other}"),
        PeriodicOrbitError::Escaped { iteration, .. } => {
            format!("escaped at iteration {iteration}")
        }
        PeriodicOrbitError::Singular { iteration, .. } => {
            format!("singular at iteration {iteration}")
        }
        PeriodicOrbitError::NoConvergence {
            iterations,
            residual,
            ..
        } => format!(
            "no convergence after {iterations} (residual > 1e-10: {})",
            *residual > 1e-10
        ),
        PeriodicOrbitError::Eigen(e) => format!("eigen: {e}"),
    }
}

/// Bad options, a system without a period, a singular `I − M`, an escape
/// and an iteration limit: each a typed error, with a message, never a
/// panic.
#[test]
fn bad_options_and_newton_failures_are_typed() {
    let d = PeriodicOrbitOptions::default();
    let duffing = Duffing {
        delta: 0.3,
        alpha: -1.0,
        beta: 1.0,
        gamma: 0.2,
        omega: 1.2,
    };
    let cases: Vec<(&str, String, String)> = vec![
        {
            let e = periodic_orbit(
                &duffing,
                [1.0, 0.0],
                &PeriodicOrbitOptions { period: 0, ..d },
            )
            .unwrap_err();
            ("period 0", kind(&e), e.to_string())
        },
        {
            let o = PeriodicOrbitOptions {
                residual_tol: f64::NAN,
                ..d
            };
            let e = periodic_orbit(&duffing, [1.0, 0.0], &o).unwrap_err();
            ("residual_tol NaN", kind(&e), e.to_string())
        },
        {
            let o = PeriodicOrbitOptions {
                strobe: StrobeOptions {
                    dt: -0.01,
                    ..Default::default()
                },
                ..d
            };
            let e = periodic_orbit(&duffing, [1.0, 0.0], &o).unwrap_err();
            ("dt < 0", kind(&e), e.to_string())
        },
        {
            let e = periodic_orbit(
                &duffing,
                [1.0, 0.0],
                &PeriodicOrbitOptions { max_iter: 0, ..d },
            )
            .unwrap_err();
            ("max_iter 0", kind(&e), e.to_string())
        },
        {
            let e = periodic_orbit(&Free, [1.0], &d).unwrap_err();
            ("unforced", kind(&e), e.to_string())
        },
        {
            let e = periodic_orbit(&Drift, [0.0], &d).unwrap_err();
            ("x' = 1", kind(&e), e.to_string())
        },
        {
            let e = periodic_orbit(&Blow, [2.0], &d).unwrap_err();
            ("blow-up", kind(&e), e.to_string())
        },
        {
            let e = periodic_orbit(&duffing, [f64::NAN, 0.0], &d).unwrap_err();
            ("NaN guess", kind(&e), e.to_string())
        },
        {
            let o = PeriodicOrbitOptions { max_iter: 1, ..d };
            let e = periodic_orbit(&duffing, [-0.3, 0.9], &o).unwrap_err();
            ("max_iter 1", kind(&e), e.to_string())
        },
    ];
    let mut out = String::new();
    for (case, k, msg) in cases {
        // the message, without the numbers that are not the point
        let msg: String = msg.split(" at t = ").next().unwrap().to_string();
        let msg = msg.split(" (residual").next().unwrap();
        out += &format!("{case:<17} {k}\n{:<17} {msg}\n", "");
    }
    insta::assert_snapshot!("failures", out);
}

/// The same orbits with the map computed by adaptive DOPRI5
/// (`StrobeIntegrator::Dopri5`): the multipliers of the forced linear
/// oscillator are `e^{λT}` of the flow to the tolerance (not the RK4 map's
/// `R(hλ)^M`), the orbit is the exact periodic solution, the divergence
/// integral is `−2ζ T` and the Liouville check holds; the Duffing period-1
/// orbit agrees with the RK4 one to the RK4 error.
#[test]
fn dopri5_map_gives_the_flows_orbit_and_multipliers() {
    use analysis::{Dopri5Tolerances, StrobeIntegrator};
    let dopri = |rtol: f64| PeriodicOrbitOptions {
        strobe: StrobeOptions {
            integrator: StrobeIntegrator::Dopri5(Dopri5Tolerances {
                rtol,
                atol: rtol * 1e-2,
                ..Default::default()
            }),
            ..Default::default()
        },
        residual_tol: 1e-9,
        ..Default::default()
    };
    let sys = ForcedLinear {
        zeta: 0.1,
        f: 1.0,
        omega: 1.3,
    };
    let orbit = periodic_orbit(&sys, [0.0, 0.0], &dopri(1e-12)).unwrap();
    let exact = sys.exact_section_point();
    for (x, e) in orbit.x().iter().zip(exact) {
        assert!((x - e).abs() < 1e-10, "{:?}", orbit.x());
    }
    let t = TAU / sys.omega;
    for (mu, l) in orbit.multipliers.iter().zip(sys.lambda()) {
        let r = (l.re * t).exp();
        let (re, im) = (r * (l.im * t).cos(), r * (l.im * t).sin());
        let d = (mu.re - re).hypot(mu.im.abs() - im.abs());
        assert!(d < 1e-10, "{mu} vs {re} ± {im}i");
    }
    assert!((orbit.liouville.exp_div_integral.ln() + 2.0 * sys.zeta * t).abs() < 1e-12);
    assert!(orbit.liouville.rel_diff < 1e-10, "{:?}", orbit.liouville);

    let duffing = Duffing {
        delta: 0.3,
        alpha: -1.0,
        beta: 1.0,
        gamma: 0.2,
        omega: 1.2,
    };
    let rk4 = periodic_orbit(&duffing, [1.0, 0.0], &PeriodicOrbitOptions::default()).unwrap();
    let dp = periodic_orbit(&duffing, [1.0, 0.0], &dopri(1e-11)).unwrap();
    for (a, b) in rk4.x().iter().zip(&dp.x()) {
        assert!((a - b).abs() < 1e-8, "{:?} vs {:?}", rk4.x(), dp.x());
    }
    assert!(dp.liouville.rel_diff < 1e-8, "{:?}", dp.liouville);
    // a bad tolerance is an invalid option, not a panic
    let bad = periodic_orbit(&duffing, [1.0, 0.0], &dopri(-1.0)).unwrap_err();
    assert!(matches!(
        bad,
        PeriodicOrbitError::Analysis(AnalysisError::InvalidOption { .. })
    ));
}
