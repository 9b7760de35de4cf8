use super::*;

/// Bad options are named errors; a step limit and the range end are stop
/// reasons, not errors.
#[test]
fn bad_options_are_named_and_stops_are_reasons() {
    let d = ContinuationOptions::in_range(0.2, 0.3);
    let bad = [
        ContinuationOptions { p_max: 0.1, ..d },
        ContinuationOptions {
            p_min: f64::NAN,
            ..d
        },
        ContinuationOptions { ds: 1.0, ..d },
        ContinuationOptions { ds_min: 0.0, ..d },
        ContinuationOptions { max_steps: 0, ..d },
        ContinuationOptions { fd_step: -1.0, ..d },
        ContinuationOptions { fd_rtol: 0.0, ..d },
        ContinuationOptions {
            locate_tol: f64::INFINITY,
            ..d
        },
        ContinuationOptions {
            orbit: PeriodicOrbitOptions {
                strobe: StrobeOptions {
                    t0: f64::NAN,
                    ..Default::default()
                },
                ..Default::default()
            },
            ..d
        },
    ];
    let mut out = String::new();
    for o in &bad {
        let e = continue_orbit(two_well, 0.25, TWO_WELL_START, o).unwrap_err();
        out += &format!("{:<14} {e}\n", option_of(&e));
    }
    let e = continue_orbit(two_well, 0.1, TWO_WELL_START, &d).unwrap_err();
    out += &format!("{:<14} {e}\n", option_of(&e));
    let cascade = CascadeOptions {
        max_period: 1,
        ..Default::default()
    };
    let e = period_doubling_cascade(two_well, 0.2, TWO_WELL_START, &cascade).unwrap_err();
    out += &format!("{:<14} {e}\n", option_of(&e));
    insta::assert_snapshot!("bad_options", out);

    let few = ContinuationOptions { max_steps: 2, ..d };
    let b = continue_orbit(two_well, 0.2, TWO_WELL_START, &few).unwrap();
    assert_eq!(b.stop, StopReason::StepLimit);
    assert_eq!(b.points.len(), 3);
    // a start that is not near an orbit: Newton's failure, typed
    let tight = ContinuationOptions {
        orbit: PeriodicOrbitOptions {
            max_iter: 1,
            ..Default::default()
        },
        ..d
    };
    let e = continue_orbit(two_well, 0.2, [-0.3, 0.9], &tight).unwrap_err();
    assert!(matches!(e, PeriodicOrbitError::NoConvergence { .. }), "{e}");
}

/// `x' = p x² − 1 + 0.1 cos t`: the stable orbit near `x = −1/√p` grows
/// without bound as `p → 0⁺`, so a continuation down in `p` with escape
/// bound 10 stops with a typed escape, its last point inside the bound.
#[test]
fn a_branch_that_leaves_the_escape_bound_stops_with_an_escape() {
    #[derive(Clone, Copy)]
    struct Runaway {
        p: f64,
    }
    impl OdeSystem<1> for Runaway {
        fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] {
            [self.p * x[0] * x[0] - 1.0 + 0.1 * t.cos()]
        }
        fn forcing_period(&self) -> Option<f64> {
            Some(TAU)
        }
    }
    impl Jacobian<1> for Runaway {
        fn jacobian(&self, _t: f64, x: &[f64; 1]) -> [[f64; 1]; 1] {
            [[2.0 * self.p * x[0]]]
        }
    }
    let mut opts = ContinuationOptions::in_range(-1.0, 1.0);
    opts.direction = Direction::Backward;
    opts.ds_max = 1.0;
    opts.orbit.strobe.escape = EscapeBound::new(10.0);
    let b = continue_orbit(|p| Runaway { p }, 1.0, [-1.0], &opts).unwrap();
    assert!(matches!(b.stop, StopReason::Escaped(_)), "{:?}", b.stop);
    let last = b.points.last().unwrap();
    assert!(last.orbit.stable && last.orbit.x()[0] < -1.0 && last.orbit.x()[0] > -10.0);
    assert!(last.p > 0.0 && last.p < 0.05, "{}", last.p);
}

/// `x' = −x + sin(p / ℓ) cos t` with `ℓ = 10⁻⁷`: the periodic orbit is
/// `x(0) = sin(p / ℓ) / 2` exactly, and the map varies in `p` on a scale
/// ten times below the default first difference step `δ₀ = 10⁻⁶` (as
/// `P^k` of a long unstable orbit does: on the period-32 orbit of the
/// fuel-slosh cascade `D(10⁻⁶)` was 40 % off). The unchecked quotient
/// (`fd_rtol` so large that `D(δ₀)` always passes) has the wrong sign, and
/// the corrector fails; the checked one quarters `δ` until two quotients
/// agree, and the branch follows the exact solution to the range end
/// (`p = ℓ`, before the turn at `πℓ/2`, whose radius of curvature in
/// `(x, p)` is `2ℓ²`).
#[test]
fn the_parameter_derivative_is_checked_against_a_quarter_step() {
    const L: f64 = 1e-7;
    #[derive(Clone, Copy)]
    struct Fast {
        p: f64,
    }
    impl OdeSystem<1> for Fast {
        fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] {
            [-x[0] + (self.p / L).sin() * t.cos()]
        }
        fn forcing_period(&self) -> Option<f64> {
            Some(TAU)
        }
    }
    impl Jacobian<1> for Fast {
        fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] {
            [[-1.0]]
        }
    }
    let mut opts = ContinuationOptions::in_range(0.0, L);
    opts.ds = 0.01;
    opts.ds_max = 0.02;
    opts.ds_min = 1e-6;
    let make = |p| Fast { p };
    let b = continue_orbit(make, 0.0, [0.0], &opts).unwrap();
    assert_eq!(b.stop, StopReason::RangeEnd { p: L }, "{:?}", b.stop);
    assert!(b.points.len() > 10);
    // to within what the corrector accepts: a step below `step_tol` with
    // |G| ≤ 10³ residual_tol = 10⁻⁷, and |1 − m| ≈ 1 here
    for pt in &b.points {
        let exact = (pt.p / L).sin() / 2.0;
        assert!(
            (pt.orbit.x()[0] - exact).abs() < 2e-7,
            "p = {:e}: x = {} against {exact}",
            pt.p,
            pt.orbit.x()[0]
        );
    }
    let unchecked = ContinuationOptions {
        fd_rtol: 1e3,
        ..opts
    };
    let u = continue_orbit(make, 0.0, [0.0], &unchecked).unwrap();
    assert!(
        matches!(u.stop, StopReason::NewtonFailed { .. }),
        "unchecked: {:?} after {} points",
        u.stop,
        u.points.len()
    );
}

/// A set cancel flag stops a continuation and a cascade with
/// `Cancelled`, returning nothing; progress ticks once per step.
#[test]
fn continuation_is_cancellable_and_reports_progress() {
    let d = ContinuationOptions::in_range(0.2, 0.3);
    let flag = std::sync::atomic::AtomicBool::new(true);
    let ctl = Control {
        cancel: Some(&flag),
        on_progress: None,
    };
    let cancelled = PeriodicOrbitError::Analysis(AnalysisError::Cancelled(Cancelled));
    let e = continue_orbit_with(two_well, 0.2, TWO_WELL_START, &d, &ctl).unwrap_err();
    assert_eq!(e, cancelled);
    let e = period_doubling_cascade_with(
        two_well,
        0.2,
        TWO_WELL_START,
        &CascadeOptions::default(),
        &ctl,
    )
    .unwrap_err();
    assert_eq!(e, cancelled);
    let n = std::sync::atomic::AtomicUsize::new(0);
    let tick = || {
        n.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    let ctl = Control {
        cancel: None,
        on_progress: Some(&tick),
    };
    let b = continue_orbit_with(two_well, 0.2, TWO_WELL_START, &d, &ctl).unwrap();
    // every step but the last (at the range end) ticks
    assert_eq!(n.into_inner(), b.points.len() - 2);
}
