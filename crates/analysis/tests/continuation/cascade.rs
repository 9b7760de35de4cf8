use super::*;

/// The cascade 1 → 2 → … → 64 of the two-well oscillator, by branch
/// switching at every doubling, with `dt = 0.005` (the Liouville check of
/// a period-32 orbit is 32 times that of one period: `O(kT h⁴)`). The
/// ratios approach Feigenbaum's δ = 4.6692 (Feigenbaum 1978).
#[test]
fn duffing_cascade_to_period_64_gives_feigenbaum_ratios() {
    let mut opts = CascadeOptions::default();
    opts.continuation.p_min = 0.2;
    opts.continuation.p_max = 0.3;
    opts.continuation.orbit.strobe.dt = 0.005;
    let c = period_doubling_cascade(two_well, 0.2, TWO_WELL_START, &opts).unwrap();
    assert_eq!(c.stop, CascadeStop::MaxPeriod);
    assert_eq!(c.doublings.len(), 6);
    let mut out = String::new();
    for b in &c.branches {
        out += &check_branch(b);
    }
    for (n, d) in c.doublings.iter().enumerate() {
        assert_eq!(d.orbit.period, 1 << n);
        out += &format!(
            "p_{} = {} (period {} → {})\n",
            n + 1,
            sig(d.p, 9),
            d.orbit.period,
            2 * d.orbit.period
        );
    }
    for (n, delta) in c.feigenbaum.iter().enumerate() {
        out += &format!("δ_{} = {}\n", n + 2, sig(*delta, 4));
    }
    for delta in &c.feigenbaum[1..] {
        assert!((delta - 4.6692).abs() < 0.05, "{:?}", c.feigenbaum);
    }
    // every doubled orbit is a genuine one: its points differ from those
    // half a period (k periods) on
    for b in &c.branches[1..] {
        let o = &b.points[0].orbit;
        let half = o.period / 2;
        assert!((o.points[0][0] - o.points[half][0]).abs() > 1e-4);
    }
    // switching needs a period doubling
    let mut fold = c.doublings[0].clone();
    fold.kind = BifurcationKind::Fold;
    let e = switch_at_period_doubling(two_well, &fold, 1e-3, &opts.continuation).unwrap_err();
    assert_eq!(option_of(&e), "bifurcation", "{e}");
    insta::assert_snapshot!("duffing_cascade", out);
}

/// Branch switching where Newton at a fixed parameter fails (here: it
/// is given one iteration, `orbit.max_iter = 1`, so no guess `x* ± ε v`
/// converges): the switch falls back to the corrector with the amplitude
/// along the eigenvector fixed and the parameter free (at most
/// `2 · corrector_max_iter = 16` iterations), which finds the stable period-2
/// orbit born at the supercritical doubling, on its side (`p > p*`) at
/// `p − p* = O(ε²)`, the same orbit as the fixed-parameter switch
/// continues from.
#[test]
fn switching_falls_back_to_a_free_parameter_at_a_period_doubling() {
    let opts = ContinuationOptions {
        stop_at: Some(BifurcationKind::PeriodDoubling),
        ..ContinuationOptions::in_range(0.2, 0.3)
    };
    let b = continue_orbit(two_well, 0.2, TWO_WELL_START, &opts).unwrap();
    let pd = b.bifurcations.last().unwrap().clone();
    assert_eq!(pd.kind, BifurcationKind::PeriodDoubling);
    let mut one = opts;
    one.orbit.max_iter = 1;
    let (p, o) = switch_at_period_doubling(two_well, &pd, 1e-3, &one).unwrap();
    assert_eq!(o.period, 2);
    assert!(p > pd.p && p - pd.p < 1e-4, "p − p* = {:e}", p - pd.p);
    assert!(o.stable && o.residual <= 1e-10, "{:?}", o.multipliers);
    let x = o.x();
    let other = o.points[1];
    let apart = ((x[0] - other[0]).powi(2) + (x[1] - other[1]).powi(2)).sqrt();
    assert!(apart > 1e-3, "not a period-1 orbit: {apart:e}");
    // the fixed-parameter switch (default max_iter) finds the same branch:
    // its orbit at p* + 10⁻³ continued back to p meets this one
    let (p1, o1) = switch_at_period_doubling(two_well, &pd, 1e-3, &opts).unwrap();
    assert!((p1 - pd.p - 1e-3).abs() < 1e-12);
    let back = continue_orbit(
        two_well,
        p1,
        o1.x(),
        &ContinuationOptions {
            orbit: PeriodicOrbitOptions {
                period: 2,
                ..opts.orbit
            },
            direction: Direction::Backward,
            stop_at: None,
            ds: 1e-3,
            ds_max: 1e-3,
            ..ContinuationOptions::in_range(p, p1)
        },
    )
    .unwrap();
    let end = back.points.last().unwrap();
    assert_eq!(end.p, p);
    let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    // (so close to the doubling `DP² − I` is nearly singular along v, and
    // a residual of 10⁻¹⁰ leaves ~10⁻⁶ in x; the orbit is 2·10⁻³ from x*)
    let near = d(end.orbit.x(), x).min(d(end.orbit.x(), other));
    assert!(near < 1e-5 && d(x, pd.orbit.x()) > 1e-3, "{near:e}");
}
