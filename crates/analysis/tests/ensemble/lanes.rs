use super::*;

#[test]
fn duffing_lanes_are_scalar_runs_bit_for_bit() {
    for seed in 0..8 {
        let d = duffings::<4>(seed, true);
        let t0 = std::array::from_fn(|l| 0.37 * l as f64 - 0.5);
        let x0 = starts::<2, 4>(seed + 100, 1.5);
        let opts = EnsembleOptions {
            dt: 0.01 + 0.005 * seed as f64,
            ..Default::default()
        };
        let out = state_matches(DuffingLanes(d), d, t0, x0, &opts, STEPS);
        assert!(out.iter().all(Outcome::is_completed));
        // the adapter, and 8 lanes
        state_matches(PerLane(d), d, t0, x0, &opts, STEPS);
        let d8 = duffings::<8>(seed, true);
        let t8 = std::array::from_fn(|l| 0.1 * l as f64);
        state_matches(DuffingLanes(d8), d8, t8, starts(seed, 1.0), &opts, STEPS);
        // 3 lanes: not a multiple of 4, so `lane_ops` takes its plain loops
        let d3 = duffings::<3>(seed, true);
        state_matches(
            DuffingLanes(d3),
            d3,
            [0.0, 0.2, 0.4],
            starts(seed, 1.0),
            &opts,
            STEPS,
        );
    }
}

#[test]
fn mixed_fast_path_lanes_through_the_adapter() {
    // lanes 1 and 3 without the fast path: `rhs` for them, as the scalar
    // stepper does, beside the rotation clock of the others
    let mut d = duffings::<4>(7, true);
    d[1].fast = false;
    d[3].fast = false;
    state_matches(
        PerLane(d),
        d,
        [0.0; 4],
        starts(3, 1.0),
        &Default::default(),
        STEPS,
    );
    let v0 = unit(5);
    tangent_matches(
        PerLane(d),
        d,
        [0.0; 4],
        starts(3, 1.0),
        v0,
        &Default::default(),
        STEPS,
    );
}

#[test]
fn lorenz_lanes_are_scalar_runs_bit_for_bit() {
    let sys: [Lorenz; 4] = std::array::from_fn(|l| Lorenz {
        sigma: 10.0,
        rho: 24.0 + 2.0 * l as f64,
        beta: 8.0 / 3.0,
    });
    let x0 = starts::<3, 4>(11, 10.0);
    let opts = EnsembleOptions {
        dt: 0.005,
        ..Default::default()
    };
    state_matches(PerLane(sys), sys, [0.0; 4], x0, &opts, 4000);
    let l1 = tangent_matches(PerLane(sys), sys, [0.0; 4], x0, unit(12), &opts, 40_000);
    // rho = 28 (lane 2) is the classic chaotic Lorenz, λ1 ≈ 0.906 (200 time
    // units: a loose check that the growth is the exponent)
    let l = l1[2].unwrap();
    assert!((0.75..1.05).contains(&l), "{l1:?}");
}

#[test]
fn duffing_tangent_lanes_are_scalar_runs_bit_for_bit() {
    for seed in 0..4 {
        let d = duffings::<4>(seed, true);
        let t0 = std::array::from_fn(|l| 0.25 * l as f64);
        let x0 = starts::<2, 4>(seed + 50, 1.0);
        let opts = EnsembleOptions {
            renorm_interval: 0.07 * (seed + 1) as f64,
            ..Default::default()
        };
        tangent_matches(DuffingLanes(d), d, t0, x0, unit(seed), &opts, STEPS);
        tangent_matches(PerLane(d), d, t0, x0, unit(seed), &opts, STEPS);
        let d8 = duffings::<8>(seed, true);
        tangent_matches(
            DuffingLanes(d8),
            d8,
            [0.0; 8],
            starts(seed, 1.0),
            unit(seed),
            &opts,
            1500,
        );
        // 3 lanes: the plain-loop path of `lane_ops`
        let d3 = duffings::<3>(seed, true);
        tangent_matches(
            DuffingLanes(d3),
            d3,
            [0.0; 3],
            starts(seed, 1.0),
            unit(seed),
            &opts,
            1500,
        );
    }
}

#[test]
fn run_is_step_after_step() {
    // `run(n)` keeps the lanes in locals between steps (frozen lanes step
    // by zero, and an escape steps again for the states before it); it
    // must be `n` calls of `step`, escapes included: two at different
    // steps of one run, and with a bound of 1e300 a lane whose field
    // overflows where it is frozen
    let mut d = duffings::<4>(4, true);
    d[1] = blow_up(d[1]);
    d[2] = blow_up(d[2]);
    let mut x0 = starts::<2, 4>(6, 1.0);
    x0[1] = [3.0, 0.0];
    x0[2] = [2.5, 0.0];
    for bound in [1e6, 1e300] {
        let opts = EnsembleOptions {
            escape: EscapeBound::new(bound),
            ..Default::default()
        };
        let mut a = Ensemble::new(DuffingLanes(d), [0.0; 4], x0, &opts).unwrap();
        let mut b = a.clone();
        assert_eq!(a.run(STEPS), 2);
        for _ in 0..STEPS {
            b.step();
        }
        assert_eq!(a.steps(), b.steps());
        let (t1, t2) = (a.escape(1).unwrap().t, a.escape(2).unwrap().t);
        assert!(t1 != t2, "two escapes at different steps");
        for l in 0..4 {
            assert_eq!(
                bits(&a.lane_state(l).unwrap()),
                bits(&b.lane_state(l).unwrap())
            );
            assert_eq!(a.escape(l).map(escape_bits), b.escape(l).map(escape_bits));
        }
        assert_eq!(
            a.states().map(|c| c.map(f64::to_bits)),
            b.states().map(|c| c.map(f64::to_bits))
        );
        let v0 = unit(2);
        let mut a = EnsembleTangent::new(DuffingLanes(d), [0.0; 4], x0, v0, &opts).unwrap();
        let mut b = a.clone();
        a.run(STEPS);
        for _ in 0..STEPS {
            b.step();
        }
        for l in 0..4 {
            assert_eq!(
                bits(&a.lane_state(l).unwrap()),
                bits(&b.lane_state(l).unwrap())
            );
            assert_eq!(a.escape(l).map(escape_bits), b.escape(l).map(escape_bits));
            assert_eq!(a.log_growth()[l].to_bits(), b.log_growth()[l].to_bits());
        }
        assert_eq!(
            a.vectors().map(|c| c.map(f64::to_bits)),
            b.vectors().map(|c| c.map(f64::to_bits))
        );
    }
    let opts = EnsembleOptions::default();
    let v0 = unit(2);
    let mut a = EnsembleTangent::new(DuffingLanes(d), [0.0; 4], x0, v0, &opts).unwrap();
    a.run(STEPS);
    // and an explicit renormalisation agrees with the scalar one
    let mut s = ScalarTangent::new(d[0], 0.0, x0[0], v0[0], &opts).unwrap();
    for _ in 0..STEPS {
        s.step();
    }
    assert_eq!(a.renormalise()[0].to_bits(), s.renormalise().to_bits());
    assert_eq!(a.log_growth()[0].to_bits(), s.log_growth().to_bits());
    a.reset_growth();
    assert_eq!(a.log_growth(), [0.0; 4]);
    assert_eq!(a.lambda1(), [None; 4]);
}

#[test]
fn a_transient_then_the_tangent_is_the_scalar_hand_off() {
    // state only through a transient, then one vector per lane on the same
    // grid: lane by lane the `Rk4Stepper` -> one-vector stepper hand-off
    let d = duffings::<4>(9, true);
    let t0 = [0.0, 0.1, 0.2, 0.3];
    let x0 = starts::<2, 4>(10, 1.0);
    let opts = EnsembleOptions::default();
    let transient = 3 * PHASE_RESYNC_STEPS + 77;
    let mut e = Ensemble::new(DuffingLanes(d), t0, x0, &opts).unwrap();
    e.run(transient);
    let v0 = unit(11);
    let mut t = e.with_tangent(v0, 0.05).unwrap();
    let mut st: Vec<_> = (0..4)
        .map(|l| {
            let mut s = Rk4Stepper::new(&d[l], t0[l], x0[l], opts.dt);
            for _ in 0..transient {
                opts.escape.step(&mut s).unwrap();
            }
            ScalarTangent::from_rk4(s, v0[l], opts.escape, 0.05).unwrap()
        })
        .collect();
    for n in 0..STEPS {
        t.step();
        for (l, s) in st.iter_mut().enumerate() {
            s.step();
            let v: [f64; 2] = std::array::from_fn(|i| t.vectors()[i][l]);
            assert_eq!(bits(&t.lane_state(l).unwrap()), bits(&s.state()), "{l} {n}");
            assert_eq!(bits(&v), bits(&s.vector()), "{l} {n}");
            assert_eq!(t.log_growth()[l].to_bits(), s.log_growth().to_bits());
        }
    }
    assert_eq!(t.steps(), transient + STEPS);
    // bad hand-off options are errors
    let e = Ensemble::new(DuffingLanes(d), t0, x0, &opts).unwrap();
    assert!(e.clone().with_tangent(v0, 0.0).is_err());
    assert!(e.with_tangent([[f64::NAN, 0.0]; 4], 0.1).is_err());
    let s = Rk4Stepper::new(d[0], 0.0, x0[0], 0.01);
    assert!(ScalarTangent::from_rk4(s.clone(), v0[0], EscapeBound::new(0.0), 0.1).is_err());
    assert!(ScalarTangent::from_rk4(s, v0[0], opts.escape, -1.0).is_err());
}
