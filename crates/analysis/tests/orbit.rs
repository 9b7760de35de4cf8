//! Orbits and orbit diagrams on systems with known answers: maxima located
//! between steps, period labels from the stroboscopic section, both
//! integrators, start policies, cancellation and bad options.

use std::f64::consts::{FRAC_PI_2, TAU};
use std::sync::atomic::AtomicBool;

use crate::common;
use common::{Decay, Oscillator};

use analysis::{
    AnalysisError, Cancelled, Control, Direction, Dopri5Tolerances, Jacobian, OdeSystem, Orbit,
    OrbitDiagramOptions, OrbitIntegrator, OrbitLabel, OrbitOptions, StartPolicy, WindowUnit,
    detect_period, linspace, locate_maximum, orbit, orbit_diagram, orbit_grid,
};

/// `x'' + 2ζω0 x' + ω0² x = F1 sin(ωt) + F2 sin(ωt/2)`. With `F2 = 0` it is
/// forced at `ω`; otherwise its forcing period is `4π/ω`.
#[derive(Clone, Copy)]
struct ForcedLinear {
    zeta: f64,
    omega0: f64,
    f1: f64,
    f2: f64,
    omega: f64,
}

impl ForcedLinear {
    fn new(zeta: f64, f: f64, omega: f64) -> Self {
        Self {
            zeta,
            omega0: 1.0,
            f1: f,
            f2: 0.0,
            omega,
        }
    }

    /// Steady-state amplitude of the response to `F1 sin(ωt)` alone.
    fn amplitude(&self) -> f64 {
        let (w0, w) = (self.omega0, self.omega);
        self.f1 / ((w0 * w0 - w * w).powi(2) + (2.0 * self.zeta * w0 * w).powi(2)).sqrt()
    }
}

impl OdeSystem<2> for ForcedLinear {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        let forcing = self.f1 * (self.omega * t).sin() + self.f2 * (0.5 * self.omega * t).sin();
        [
            x[1],
            -self.omega0 * self.omega0 * x[0] - 2.0 * self.zeta * self.omega0 * x[1] + forcing,
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(if self.f2 == 0.0 {
            TAU / self.omega
        } else {
            2.0 * TAU / self.omega
        })
    }
}
impl Jacobian<2> for ForcedLinear {
    fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
        [
            [0.0, 1.0],
            [-self.omega0 * self.omega0, -2.0 * self.zeta * self.omega0],
        ]
    }
}

/// Errors of [`locate_maximum`] on `y = sin t` around its maximum at π/2,
/// and of the best sample, for a few steps: value and location.
fn check_maximum_location(steps: &[f64]) -> String {
    let mut out = String::from("h      value error  time error   best-sample value error\n");
    for &h in steps {
        // an off-centre bracket: the maximum sits at 37 % of the step
        let t0 = FRAC_PI_2 - 0.37 * h;
        let t1 = t0 + h;
        let m = locate_maximum(t0, h, t0.sin(), t0.cos(), t1.sin(), t1.cos());
        let sample = t0.sin().max(t1.sin());
        out += &format!(
            "{h:<6} {:<12.1e} {:<12.1e} {:.1e}\n",
            (m.value - 1.0).abs(),
            (m.t - FRAC_PI_2).abs(),
            1.0 - sample
        );
    }
    out
}

#[test]
fn maxima_are_located_far_better_than_the_step() {
    // value error O(h⁴) (bound h⁴/384), time error O(h³); the best sample is
    // off by O(h²)
    insta::assert_snapshot!(check_maximum_location(&[0.2, 0.1, 0.05]), @r"
    h      value error  time error   best-sample value error
    0.2    3.6e-6       4.0e-5       2.7e-3
    0.1    2.3e-7       5.1e-6       6.8e-4
    0.05   1.4e-8       6.3e-7       1.7e-4
    ");
}

#[test]
fn maxima_of_an_integrated_oscillator_are_on_the_exact_solution() {
    let phi0: f64 = 0.3;
    let opts = OrbitOptions {
        dt: 0.05,
        transient: 0.0,
        record: 40.0,
        ..Default::default()
    };
    let o = orbit(&Oscillator, 0.0, [phi0.cos(), -phi0.sin()], &opts).unwrap();
    // maxima at 2πk − φ0 for k = 1..6 inside (0, 40]
    assert_eq!(o.maxima.len(), 6, "{:?}", o.maxima);
    for (k, m) in o.maxima.iter().enumerate() {
        let t_exact = TAU * (k + 1) as f64 - phi0;
        assert!((m.t - t_exact).abs() < 1e-5, "t {} vs {t_exact}", m.t);
        assert!((m.value - 1.0).abs() < 1e-6, "value {}", m.value);
    }
    // autonomous: labelled from the maxima sequence
    assert_eq!(o.label, OrbitLabel::Periodic { period: 1 });
    assert!(o.section.is_empty());
}

#[test]
fn a_forced_linear_oscillator_is_period_one_at_its_analytic_amplitude() {
    let sys = ForcedLinear::new(0.1, 0.5, 1.3);
    let opts = OrbitOptions {
        transient: 250.0,
        record: 60.0,
        ..Default::default()
    };
    let o = orbit(&sys, 0.0, [0.3, 0.0], &opts).unwrap();
    assert_eq!(o.label, OrbitLabel::Periodic { period: 1 });
    assert!(o.return_distance.unwrap() < 1e-9, "{:?}", o.return_distance);
    // one maximum per forcing period, all at the steady-state amplitude
    let periods = (o.grid.record_steps / o.grid.steps_per_period.unwrap()) as usize;
    assert!(o.maxima.len().abs_diff(periods) <= 1, "{}", o.maxima.len());
    let a = sys.amplitude();
    for m in &o.maxima {
        assert!((m.value - a).abs() < 1e-8, "{} vs {a}", m.value);
    }
    // the grid: whole periods, step at most dt, section on the grid
    let t = TAU / 1.3;
    assert!((o.grid.period.unwrap() - t).abs() < 1e-15);
    assert!(o.grid.h <= 0.01 && o.grid.transient_time() >= 250.0 - 1e-9);
    assert_eq!(o.section.len(), periods + 1);
}

#[test]
fn the_adaptive_integrator_finds_the_same_orbit() {
    let sys = ForcedLinear::new(0.1, 0.5, 1.3);
    let opts = OrbitOptions {
        transient: 250.0,
        record: 60.0,
        integrator: OrbitIntegrator::Dopri5(Dopri5Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        }),
        ..Default::default()
    };
    let o = orbit(&sys, 0.0, [0.3, 0.0], &opts).unwrap();
    let fixed = orbit(
        &sys,
        0.0,
        [0.3, 0.0],
        &OrbitOptions {
            integrator: OrbitIntegrator::Rk4,
            ..opts
        },
    )
    .unwrap();
    assert_eq!(o.label, OrbitLabel::Periodic { period: 1 });
    assert!(o.return_distance.unwrap() < 1e-8, "{:?}", o.return_distance);
    // the same windows, the same number of section points and maxima
    assert_eq!(o.section.len(), fixed.section.len());
    assert!(o.maxima.len().abs_diff(fixed.maxima.len()) <= 1);
    let a = sys.amplitude();
    for m in &o.maxima {
        assert!((m.value - a).abs() < 1e-6, "{} vs {a}", m.value);
    }
    // section points agree with the fixed-step ones to the accuracy of both
    for (p, q) in o.section.iter().zip(&fixed.section) {
        assert!((p[0] - q[0]).abs() < 1e-7 && (p[1] - q[1]).abs() < 1e-7);
    }
    // the maxima of the two integrators coincide in time too
    for (m, n) in o.maxima.iter().zip(&fixed.maxima) {
        assert!((m.t - n.t).abs() < 1e-4, "{} vs {}", m.t, n.t);
    }
}

#[test]
fn a_subharmonic_response_sampled_at_the_fast_period_is_period_two() {
    let sys = ForcedLinear {
        f2: 0.15,
        ..ForcedLinear::new(0.1, 0.5, 1.3)
    };
    let fast = TAU / 1.3;
    let opts = OrbitOptions {
        transient: 250.0,
        record: 80.0,
        period: Some(fast),
        ..Default::default()
    };
    let o = orbit(&sys, 0.0, [0.0, 0.0], &opts).unwrap();
    assert_eq!(o.label, OrbitLabel::Periodic { period: 2 });
    // the peaks alternate between two heights
    let mut heights: Vec<f64> = o.maxima.iter().map(|m| m.value).collect();
    heights.sort_by(f64::total_cmp);
    heights.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    assert_eq!(heights.len(), 2, "{heights:?}");
    // sampled at its own (slow) forcing period it is period one
    let slow = orbit(
        &sys,
        0.0,
        [0.0, 0.0],
        &OrbitOptions {
            period: None,
            ..opts
        },
    )
    .unwrap();
    assert_eq!(slow.label, OrbitLabel::Periodic { period: 1 });
}

#[test]
fn period_detection_finds_the_smallest_period_within_tolerance() {
    let seq = |pattern: &[f64], n: usize, noise: f64| -> Vec<[f64; 1]> {
        (0..n)
            .map(|j| [pattern[j % pattern.len()] + noise * ((j * 7919) % 13) as f64 / 13.0])
            .collect()
    };
    assert_eq!(detect_period(&seq(&[0.5], 20, 0.0), 8, 1e-3).0, Some(1));
    assert_eq!(
        detect_period(&seq(&[0.5, 0.7], 20, 0.0), 8, 1e-3).0,
        Some(2)
    );
    assert_eq!(
        detect_period(&seq(&[0.1, 0.9, 0.3, 0.6], 40, 1e-5), 8, 1e-3).0,
        Some(4)
    );
    // noise above the tolerance: no period, and the closest return is given
    let (p, d) = detect_period(&seq(&[0.5, 0.7], 20, 0.1), 8, 1e-3);
    assert_eq!(p, None);
    assert!(d.unwrap() > 1e-3);
    // too short to confirm period 4 (needs 2n points)
    let (p, d) = detect_period(&seq(&[0.1, 0.9, 0.3, 0.6], 7, 0.0), 8, 1e-3);
    assert_eq!(p, None);
    // closest return: n = 2, max(|0.3 − 0.1|, |0.6 − 0.9|) = 0.3
    assert!((d.unwrap() - 0.3).abs() < 1e-12, "{d:?}");
}

#[test]
fn a_component_without_maxima_is_stationary() {
    let o = orbit(
        &Decay,
        0.0,
        [1.0],
        &OrbitOptions {
            transient: 1.0,
            record: 10.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(o.label, OrbitLabel::Stationary);
    assert!(o.maxima.is_empty());
}

fn range(o: &Orbit<2>) -> (f64, f64) {
    o.maxima_range().expect("maxima")
}

#[test]
fn fresh_and_continuation_agree_where_the_attractor_is_unique() {
    // damped linear forced oscillator: one attractor for every ω
    let omegas = linspace(0.5, 2.0, 40);
    let make = |w: f64| ForcedLinear::new(0.2, 0.4, w);
    let orbit_opts = OrbitOptions {
        transient: 150.0,
        record: 40.0,
        ..Default::default()
    };
    let run = |start| {
        orbit_diagram(
            &omegas,
            make,
            0.0,
            [1.0, -0.5],
            &OrbitDiagramOptions {
                orbit: orbit_opts,
                start,
                continued_transient: Some(100.0),
            },
            &Control::default(),
        )
        .unwrap()
    };
    let fresh = run(StartPolicy::Fresh);
    for direction in [Direction::Forward, Direction::Backward] {
        let cont = run(StartPolicy::Continuation(direction));
        for (i, (a, b)) in fresh.iter().zip(&cont).enumerate() {
            assert_eq!(a.label, OrbitLabel::Periodic { period: 1 }, "ω #{i}");
            assert_eq!(a.label, b.label, "ω #{i} {direction:?}");
            let (ra, rb) = (range(a), range(b));
            assert!(
                (ra.0 - rb.0).abs() < 1e-7 && (ra.1 - rb.1).abs() < 1e-7,
                "ω #{i} {direction:?}: {ra:?} vs {rb:?}"
            );
            assert!((ra.1 - make(omegas[i]).amplitude()).abs() < 1e-7);
        }
        // the first value visited starts from x0 with the full transient; the
        // others continue with the shorter one
        let first = match direction {
            Direction::Forward => 0,
            Direction::Backward => omegas.len() - 1,
        };
        assert!(
            cont.iter()
                .enumerate()
                .all(|(i, o)| o.continued == (i != first))
        );
        assert!(cont[first].grid.transient_time() >= 150.0 - 1e-9);
        let other = if first == 0 { 1 } else { first - 1 };
        assert!(cont[other].grid.transient_time() < 110.0);
    }
}

#[test]
fn cancellation_and_bad_options_are_reported() {
    let flag = AtomicBool::new(true);
    let ctl = Control {
        cancel: Some(&flag),
        on_progress: None,
    };
    let values = [0.5, 1.0];
    let make = |w: f64| ForcedLinear::new(0.1, 0.5, w);
    for start in StartPolicy::ALL {
        let opts = OrbitDiagramOptions {
            start,
            ..Default::default()
        };
        assert_eq!(
            orbit_diagram(&values, make, 0.0, [0.0, 0.0], &opts, &ctl).unwrap_err(),
            AnalysisError::Cancelled(Cancelled)
        );
    }
    let bad = OrbitDiagramOptions {
        orbit: OrbitOptions {
            component: 2,
            ..Default::default()
        },
        ..Default::default()
    };
    let e = orbit_diagram(&values, make, 0.0, [0.0, 0.0], &bad, &Control::default()).unwrap_err();
    assert!(e.to_string().contains("component"), "{e}");
    let bad = OrbitDiagramOptions {
        continued_transient: Some(f64::NAN),
        ..Default::default()
    };
    let e = orbit_diagram(&values, make, 0.0, [0.0, 0.0], &bad, &Control::default()).unwrap_err();
    assert!(e.to_string().contains("continued_transient"), "{e}");
    // a system whose forcing frequency is zero has no period
    let e = orbit_diagram(
        &[1.0, 0.0],
        make,
        0.0,
        [0.0, 0.0],
        &OrbitDiagramOptions::default(),
        &Control::default(),
    )
    .unwrap_err();
    assert!(matches!(e, AnalysisError::AtValue { index: 1, .. }), "{e}");
    assert!(e.to_string().contains("#1 = 0"), "{e}");
}

#[test]
fn whole_periods_survive_rounding() {
    struct Forced;
    impl OdeSystem<1> for Forced {
        fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] {
            [-x[0] + t.sin()]
        }
        fn forcing_period(&self) -> Option<f64> {
            Some(std::f64::consts::TAU)
        }
    }
    let tau = std::f64::consts::TAU;
    let opts = OrbitOptions {
        transient: 3.0 * tau,
        record: 2.0 * tau,
        ..Default::default()
    };
    let g = orbit_grid(&Forced, &opts).unwrap();
    let m = g.steps_per_period.unwrap();
    assert_eq!(m, 629);
    assert_eq!(g.transient_steps, 3 * m);
    assert_eq!(g.record_steps, 2 * m);
    assert!(g.h <= 0.01);
}

#[test]
fn bad_orbit_options_are_named() {
    let e = OrbitOptions {
        component: 3,
        ..Default::default()
    }
    .validate(2)
    .unwrap_err();
    assert!(e.to_string().contains("component"), "{e}");
    let e = OrbitOptions {
        transient: -1.0,
        ..Default::default()
    }
    .validate(2)
    .unwrap_err();
    assert!(e.to_string().contains("transient"), "{e}");
    let long = OrbitOptions {
        record: 1e300,
        ..Default::default()
    };
    let e = orbit_grid(&Oscillator, &long).unwrap_err();
    assert!(e.to_string().contains("record"), "{e}");
}

#[test]
fn windows_in_periods_are_that_many_periods_at_every_forcing_frequency() {
    for omega in [0.5, 1.1, 2.0, 7.3] {
        let sys = ForcedLinear::new(0.1, 1.0, omega);
        let periods = OrbitOptions {
            transient: 200.0,
            record: 500.0,
            windows: WindowUnit::Periods,
            ..Default::default()
        };
        let g = orbit_grid(&sys, &periods).unwrap();
        let m = g.steps_per_period.unwrap();
        assert_eq!(
            (g.transient_steps, g.record_steps),
            (200 * m, 500 * m),
            "ω = {omega}"
        );
        // the same grid as the time windows of exactly those periods
        let t = sys.forcing_period().unwrap();
        let time = OrbitOptions {
            transient: 200.0 * t,
            record: 500.0 * t,
            ..Default::default()
        };
        assert_eq!(orbit_grid(&sys, &time).unwrap(), g, "ω = {omega}");
    }
    let zero = OrbitOptions {
        transient: 0.0,
        record: 1.0,
        windows: WindowUnit::Periods,
        ..Default::default()
    };
    let g = orbit_grid(&ForcedLinear::new(0.1, 1.0, 1.0), &zero).unwrap();
    assert_eq!(
        (g.transient_steps, g.record_steps),
        (0, g.steps_per_period.unwrap())
    );
}

#[test]
fn windows_in_periods_need_whole_numbers_and_a_period() {
    let sys = ForcedLinear::new(0.1, 1.0, 1.0);
    for (transient, record, named) in [
        (2.5, 3.0, "transient"),
        (2.0, 0.5, "record"),
        (2.0, 1.5, "record"),
    ] {
        let o = OrbitOptions {
            transient,
            record,
            windows: WindowUnit::Periods,
            ..Default::default()
        };
        let e = orbit_grid(&sys, &o).unwrap_err().to_string();
        assert!(e.contains(named) && e.contains("whole number"), "{e}");
    }
    let o = OrbitOptions {
        transient: 2.0,
        record: 3.0,
        windows: WindowUnit::Periods,
        ..Default::default()
    };
    let e = orbit_grid(&Oscillator, &o).unwrap_err().to_string();
    assert!(e.contains("windows") && e.contains("section period"), "{e}");
}
