use super::*;

#[test]
fn an_escaping_lane_is_frozen_and_the_others_go_on() {
    let mut d = duffings::<4>(1, true);
    d[2] = blow_up(d[2]);
    let mut x0 = starts::<2, 4>(2, 1.0);
    x0[2] = [3.0, 0.0];
    // a norm escape (the default bound) and a non-finite one (a bound the
    // arithmetic overflows before)
    for bound in [1e6, 1e300] {
        let opts = EnsembleOptions {
            escape: EscapeBound::new(bound),
            ..Default::default()
        };
        let out = state_matches(DuffingLanes(d), d, [0.0; 4], x0, &opts, 3000);
        // (above 1e154 the squared norm overflows to infinity, which a
        // bound of 1e300 lets through, so that run ends non-finite, with
        // the scalar stepper's last state, whatever it is)
        let e = out[2].escape().expect("lane 2 escapes");
        assert!(e.t < 30.0);
        assert!([0, 1, 3].iter().all(|&l| out[l].is_completed()));
        let v0 = unit(9);
        let l1 = tangent_matches(DuffingLanes(d), d, [0.0; 4], x0, v0, &opts, 3000);
        assert!(l1[0].is_some() && l1[1].is_some() && l1[3].is_some());
    }
    // reason shapes
    let opts = EnsembleOptions::default();
    let mut e = Ensemble::new(DuffingLanes(d), [0.0; 4], x0, &opts).unwrap();
    e.run(3000);
    assert_eq!(e.active(), 3);
    assert!(matches!(
        e.escape(2).unwrap().reason,
        analysis::EscapeReason::NormExceeded { .. }
    ));
}

#[test]
fn every_lane_escaping_stops_the_run_and_initial_escapes_are_frozen() {
    let d = duffings::<4>(3, true).map(blow_up);
    let mut x0 = [[3.0, 0.0]; 4];
    x0[1] = [f64::NAN, 0.0];
    x0[3] = [2e6, 0.0];
    let opts = EnsembleOptions::default();
    let out = state_matches(DuffingLanes(d), d, [0.0; 4], x0, &opts, 2000);
    assert!(out.iter().all(|o| !o.is_completed()));
    let mut e = Ensemble::new(DuffingLanes(d), [0.0; 4], x0, &opts).unwrap();
    assert_eq!(e.active(), 2);
    assert_eq!(e.escape(1).unwrap().t, 0.0);
    e.run(1_000_000);
    assert_eq!(e.active(), 0);
    assert!(e.steps() < 1_000_000);
    assert!(e.lane_state(4).is_none() && e.escape(4).is_none() && e.lane_t(4).is_none());
}

#[test]
fn bad_options_are_errors_not_panics() {
    let d = duffings::<4>(0, true);
    let x0 = [[0.0; 2]; 4];
    let bad = [
        EnsembleOptions {
            dt: 0.0,
            ..Default::default()
        },
        EnsembleOptions {
            dt: f64::NAN,
            ..Default::default()
        },
        EnsembleOptions {
            escape: EscapeBound::new(-1.0),
            ..Default::default()
        },
        EnsembleOptions {
            renorm_interval: f64::INFINITY,
            ..Default::default()
        },
    ];
    for o in bad {
        assert!(o.validate().is_err());
        assert!(Ensemble::new(DuffingLanes(d), [0.0; 4], x0, &o).is_err());
        assert!(EnsembleTangent::new(DuffingLanes(d), [0.0; 4], x0, x0, &o).is_err());
        assert!(ScalarTangent::new(d[0], 0.0, x0[0], x0[0], &o).is_err());
    }
    let ok = EnsembleOptions::default();
    let mut t0 = [0.0; 4];
    t0[3] = f64::INFINITY;
    assert!(Ensemble::new(DuffingLanes(d), t0, x0, &ok).is_err());
    let mut v0 = [[1.0, 0.0]; 4];
    v0[2][1] = f64::NAN;
    let err = EnsembleTangent::new(DuffingLanes(d), [0.0; 4], x0, v0, &ok).unwrap_err();
    assert!(err.to_string().contains("v0"), "{err}");
}

#[test]
fn a_lane_frozen_where_its_field_is_not_finite_stays_frozen() {
    // lane 0 grows by R(ah) = R(4) = 34.3 a step (its stages reach 29 x),
    // so its third step goes from about 1 to 34.3, past the bound and the
    // wall at 30, where its field is infinite: stepping it by zero is then
    // not standing still (`x + 0·∞` is NaN). The run must still be step
    // after step, the lane's entries the escape's last state, the other
    // lanes unaffected.
    let sys = [Wall(400.0), Wall(1.0), Wall(-0.5), Wall(2.0)];
    let x0 = [[1.0 / (34.333 * 34.333)], [1.0], [2.0], [0.5]];
    let opts = EnsembleOptions {
        escape: EscapeBound::new(30.0),
        ..Default::default()
    };
    let out = state_matches(PerLane(sys), sys, [0.0; 4], x0, &opts, 200);
    let e = out[0].escape().expect("lane 0 escapes");
    let last = e.last_state[0];
    assert!(
        last.is_finite() && !sys[0].field(last).is_finite(),
        "{last}"
    );
    assert!(out[1..].iter().all(Outcome::is_completed));
    let mut a = Ensemble::new(PerLane(sys), [0.0; 4], x0, &opts).unwrap();
    let mut b = a.clone();
    a.run(200);
    for _ in 0..200 {
        b.step();
    }
    let bits_of = |x: &Lanes<1, 4>| x.map(|c| c.map(f64::to_bits));
    assert_eq!(bits_of(a.states()), bits_of(b.states()));
    assert_eq!(a.states()[0][0].to_bits(), last.to_bits());
    let v0 = [[1.0]; 4];
    let mut a = EnsembleTangent::new(PerLane(sys), [0.0; 4], x0, v0, &opts).unwrap();
    let mut b = a.clone();
    a.run(200);
    for _ in 0..200 {
        b.step();
    }
    assert_eq!(bits_of(a.states()), bits_of(b.states()));
    assert_eq!(bits_of(a.vectors()), bits_of(b.vectors()));
    assert_eq!(
        a.log_growth().map(f64::to_bits),
        b.log_growth().map(f64::to_bits)
    );
    tangent_matches(PerLane(sys), sys, [0.0; 4], x0, v0, &opts, 200);
}
