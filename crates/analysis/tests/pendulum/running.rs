//! Running orbits: the pendulum driven over the top once per forcing
//! period, found with its winding, continued to its period doubling, the
//! doubled orbit (winding 2) switched onto and the doubling found again on
//! a finer grid, and a cascade from there.

use super::*;

use analysis::{
    AnalysisError, BifurcationKind, Branch, COLLAPSE_TOL, CascadeOptions, CascadeStop,
    ContinuationOptions, Control, Direction, PeriodicOrbit, PeriodicOrbitError,
    PeriodicOrbitOptions, Rk4Stepper, Shooting, Stepper, StopReason, StrobeGrid, Winding,
    continue_orbit, period_doubling_cascade_from, periodic_orbit, relocate_bifurcation, strobe_map,
    switch_branch, symmetry_distance,
};

/// One turn of `θ` per period.
fn once() -> PeriodicOrbitOptions {
    PeriodicOrbitOptions {
        winding: Winding::turns(0, 1),
        ..Default::default()
    }
}

/// The orbit winding once per period at `A = 1.35` (the attractor there,
/// from the mirror image of the one a trajectory from rest falls onto,
/// which winds `−1` times; rounded).
fn running() -> PeriodicOrbit<2> {
    periodic_orbit(&classic(1.35), [0.9, 1.9], &once()).unwrap()
}

/// `−φ_{T/2}(x)`: the section point of the mirror image of the orbit
/// through `x`.
fn mirror(p: &Pendulum, x: [f64; 2]) -> [f64; 2] {
    let steps = 1000;
    let mut st = Rk4Stepper::new(p, 0.0, x, p.period() / 2.0 / steps as f64);
    while st.steps() < steps {
        st.step().unwrap();
    }
    let y = st.state();
    [-y[0], -y[1]]
}

fn invalid_option<const N: usize>(e: &PeriodicOrbitError<N>) -> &'static str {
    match e {
        PeriodicOrbitError::Analysis(AnalysisError::InvalidOption { option, .. }) => option,
        e => panic!("not an invalid option: {e}"),
    }
}

#[test]
fn a_running_orbit_winds_once_per_period_and_has_the_liouville_multipliers() {
    let p = classic(1.35);
    let o = running();
    assert_eq!(o.winding, Winding::turns(0, 1));
    assert!(o.residual <= once().residual_tol, "{}", o.residual);
    // the map takes θ once round the cylinder and v back
    let grid = StrobeGrid::new(&p, &once().strobe).unwrap();
    let x = o.x();
    let y = strobe_map(&p, &grid, x, 1).unwrap();
    assert!((y[0] - x[0] - TAU).abs() < 1e-9, "{x:?} -> {y:?}");
    assert!((y[1] - x[1]).abs() < 1e-9, "{x:?} -> {y:?}");
    // stable, a complex pair of modulus e^{−γT/2}: the shift changes no
    // multiplier
    assert!(o.stable);
    assert!(o.multipliers[0].im.abs() > 1e-3, "{:?}", o.multipliers);
    let modulus = p.det(1).sqrt();
    for mu in &o.multipliers {
        assert!((mu.abs() / modulus - 1.0).abs() < 1e-7, "{mu:?}");
    }
    assert!(o.liouville.rel_diff < 1e-8, "{:?}", o.liouville);
    // not symmetric: its mirror image winds the other way, with the same
    // multipliers
    let d = symmetry_distance(&p, &o).unwrap();
    assert!(d > 0.1, "{d}");
    let back = PeriodicOrbitOptions {
        winding: Winding::turns(0, -1),
        ..once()
    };
    let m = periodic_orbit(&p, mirror(&p, x), &back).unwrap();
    assert!(m.iterations <= 1, "{}", m.iterations);
    let y = strobe_map(&p, &grid, m.x(), 1).unwrap();
    assert!((y[0] - m.x()[0] + TAU).abs() < 1e-9);
    for (a, b) in o.multipliers.iter().zip(&m.multipliers) {
        assert!(
            (a.re - b.re).abs() + (a.im - b.im).abs() < 1e-8,
            "{a:?} {b:?}"
        );
    }
    // the same orbit by single shooting (the same residual for k = 1)
    let single = PeriodicOrbitOptions {
        shooting: Shooting::Single,
        ..once()
    };
    let s = periodic_orbit(&p, [0.9, 1.9], &single).unwrap();
    assert_eq!(s.x(), x);
}

#[test]
fn a_winding_needs_the_angle_declared() {
    let p = classic(1.35);
    // the field is the same, the cylinder is not declared
    let e = periodic_orbit(&Undeclared(p), [0.9, 1.9], &once()).unwrap_err();
    assert_eq!(invalid_option(&e), "winding");
    let text = e.to_string();
    assert!(
        text.contains("coordinate 0") && text.contains("angle"),
        "{text}"
    );
    let opts = ContinuationOptions {
        orbit: once(),
        ..ContinuationOptions::in_range(1.3, 1.4)
    };
    let e = continue_orbit(|a| Undeclared(classic(a)), 1.35, [0.9, 1.9], &opts).unwrap_err();
    assert_eq!(invalid_option(&e), "winding");
    // v is not an angle
    let v = PeriodicOrbitOptions {
        winding: Winding::turns(1, 1),
        ..once()
    };
    let e = periodic_orbit(&p, [0.9, 1.9], &v).unwrap_err();
    assert_eq!(invalid_option(&e), "winding");
}

/// The running orbit's doubling as this continuation locates it (to
/// `locate_tol = 1e-8` relative) with `dt = 0.01`; relocated with `dt =
/// 0.005` it moves by 4e-9 (the RK4 error of a faster orbit than the
/// librating ones, still below the location tolerance, which sets the
/// tolerances here).
const RUNNING_DOUBLING: f64 = 1.424_873_247_2;
/// How far a located value may be from its pin or its relocation.
const PINNED: f64 = 3e-8;

/// The running branch from `A = 1.35` continued up to its doubling.
fn to_doubling() -> (ContinuationOptions, Branch<2>) {
    let opts = ContinuationOptions {
        orbit: once(),
        stop_at: Some(BifurcationKind::PeriodDoubling),
        ..ContinuationOptions::in_range(1.3, 1.5)
    };
    let b = continue_orbit(classic, 1.35, running().x(), &opts).unwrap();
    assert_eq!(
        b.stop,
        StopReason::Bifurcation(BifurcationKind::PeriodDoubling)
    );
    (opts, b)
}

#[test]
fn the_running_orbit_is_continued_to_its_doubling_and_the_doubled_orbit_winds_twice() {
    let (opts, b) = to_doubling();
    for pt in &b.points {
        let o = &pt.orbit;
        assert_eq!(o.winding, Winding::turns(0, 1));
        assert!(
            o.residual <= 1e3 * opts.orbit.residual_tol,
            "{}",
            o.residual
        );
        assert!(o.liouville.rel_diff < 1e-8);
        assert!((o.liouville.det / classic(pt.p).det(1) - 1.0).abs() < 1e-7);
    }
    let pd = b.bifurcations.last().unwrap();
    assert!((pd.p - RUNNING_DOUBLING).abs() < PINNED, "{}", pd.p);
    // the multipliers there: −1 and −e^{−γT}
    let mu = &pd.orbit.multipliers;
    let other = -classic(pd.p).det(1);
    assert!(
        (mu[0].re + 1.0).abs() < 1e-6 && (mu[1].re - other).abs() < 1e-6,
        "{mu:?}"
    );
    // found again on a grid of half the step (the winding, like the
    // period, taken from the branch)
    let mut fine = opts;
    fine.orbit.strobe.dt = 0.005;
    fine.orbit.winding = Winding::NONE;
    let again = relocate_bifurcation(classic, &b, pd, &fine, &Control::default()).unwrap();
    assert_eq!(again.orbit.winding, Winding::turns(0, 1));
    assert!((again.p - pd.p).abs() < PINNED, "{} {}", again.p, pd.p);
    // the doubled orbit: period 2, twice round the cylinder, born there
    let sw = switch_branch(classic, pd, 1e-2, &opts).unwrap();
    let o = &sw.orbit;
    assert_eq!((o.period, o.winding), (2, Winding::turns(0, 2)));
    assert!(
        (sw.collapse.exponent - 0.5).abs() <= COLLAPSE_TOL,
        "{:?}",
        sw.collapse
    );
    assert!(
        o.residual <= 1e3 * opts.orbit.residual_tol,
        "{}",
        o.residual
    );
    // once round in each period, but genuinely of period 2
    let [x0, x1] = [o.points[0], o.points[1]];
    let grid = StrobeGrid::new(&classic(sw.p), &opts.orbit.strobe).unwrap();
    let y = strobe_map(&classic(sw.p), &grid, x1, 1).unwrap();
    assert!((y[0] - x0[0] - 2.0 * TAU).abs() < 1e-8 && (y[1] - x0[1]).abs() < 1e-8);
    assert!((x1[0] - x0[0] - TAU).abs() + (x1[1] - x0[1]).abs() > 1e-4);
    assert!((o.liouville.det / classic(sw.p).det(2) - 1.0).abs() < 1e-7);
    // the same orbit by single shooting on P² (the shift on P²(x) − x)
    let single = PeriodicOrbitOptions {
        period: 2,
        winding: Winding::turns(0, 2),
        shooting: Shooting::Single,
        ..once()
    };
    let s = periodic_orbit(&classic(sw.p), x0, &single).unwrap();
    assert!((s.x()[0] - x0[0]).abs() + (s.x()[1] - x0[1]).abs() < 1e-8);
}

#[test]
fn a_cascade_from_the_running_doubling_carries_the_winding() {
    let (mut opts, b) = to_doubling();
    // the cascade's options ask for no winding: the doubling's is used
    opts.orbit.winding = Winding::NONE;
    opts.stop_at = None;
    let c = CascadeOptions {
        continuation: opts,
        max_period: 4,
        ..Default::default()
    };
    let pd = b.bifurcations.last().unwrap();
    let cas =
        period_doubling_cascade_from(classic, pd, Direction::Forward, &c, &Control::default())
            .unwrap();
    assert_eq!(cas.stop, CascadeStop::MaxPeriod, "{:?}", cas.stop);
    let periods: Vec<_> = cas
        .doublings
        .iter()
        .map(|d| (d.orbit.period, d.orbit.winding))
        .collect();
    assert_eq!(
        periods,
        [(1, Winding::turns(0, 1)), (2, Winding::turns(0, 2))]
    );
    assert!(cas.doublings[1].p > pd.p);
    for pt in &cas.branches[0].points {
        assert!(pt.orbit.residual <= 1e3 * opts.orbit.residual_tol);
    }
}
