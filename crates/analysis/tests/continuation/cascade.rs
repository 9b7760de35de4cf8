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
    // the multipliers span many decades along the cascade, and their
    // product still equals exp ∫ div f dt to the RK4 truncation error: the
    // small ones are right (the explicit product keeps them only to
    // ε · max|μ| absolutely)
    let mut span = 0.0f64;
    for b in &c.branches {
        for pt in &b.points {
            let (l, mu) = (pt.orbit.liouville, &pt.orbit.multipliers);
            span = span.max(mu[0].abs() / mu[mu.len() - 1].abs());
            assert!(l.multiplier_rel_diff < 1e-7, "p = {}: {l:?} {mu:?}", pt.p);
        }
    }
    assert!(span > 1e6, "the multipliers span only {span:e}");
    // every daughter is born at its parent's doubling: the square-root law
    assert_eq!(c.collapses.len(), 5);
    for (n, col) in c.collapses.iter().enumerate() {
        assert!(
            (col.exponent - 0.5).abs() <= COLLAPSE_TOL,
            "switch {n}: {col:?}"
        );
        // and the daughter branch starts within its sample distance of the flip
        let start = c.branches[n + 1].points[0].p;
        assert!((start - c.doublings[n].p).abs() <= col.samples[0].0 * (1.0 + 1e-9));
    }
    // switching needs a period doubling or a branch point
    let mut fold = c.doublings[0].clone();
    fold.kind = BifurcationKind::Fold;
    let e = switch_branch(two_well, &fold, 1e-3, &opts.continuation).unwrap_err();
    let SwitchError::Analysis(e) = e else {
        panic!("{e}")
    };
    assert!(
        matches!(
            e,
            AnalysisError::InvalidOption {
                option: "bifurcation",
                ..
            }
        ),
        "{e}"
    );
    insta::assert_snapshot!("duffing_cascade", out);
}

/// The switch lands on the daughter born at the doubling: the corrector
/// with the amplitude along the carried eigenvector fixed and the parameter
/// free finds the stable period-2 orbit of the supercritical doubling at
/// `p − p* = O(ε²)`, on its side (`p > p*`), and the same correction at
/// half the amplitude gives the square-root law (exponent `1/2`). With
/// single and multiple shooting the orbit is the same.
#[test]
fn the_switched_daughter_collapses_onto_its_parent() {
    let opts = ContinuationOptions {
        stop_at: Some(BifurcationKind::PeriodDoubling),
        ..ContinuationOptions::in_range(0.2, 0.3)
    };
    let b = continue_orbit(two_well, 0.2, TWO_WELL_START, &opts).unwrap();
    let pd = b.bifurcations.last().unwrap().clone();
    assert_eq!(pd.kind, BifurcationKind::PeriodDoubling);
    let s = switch_branch(two_well, &pd, 1e-3, &opts).unwrap();
    assert_eq!(s.orbit.period, 2);
    assert!(s.p > pd.p && s.p - pd.p < 1e-3, "p − p* = {:e}", s.p - pd.p);
    assert!(
        s.orbit.stable && s.orbit.residual <= 1e-10,
        "{:?}",
        s.orbit.multipliers
    );
    assert!((s.collapse.exponent - 0.5).abs() < 0.05, "{:?}", s.collapse);
    let [(d1, a1), (d2, a2)] = s.collapse.samples;
    assert!(d2 < d1 && a2 < a1 && a2 > 0.0);
    // single shooting fixes the amplitude at x_0 only, so it lands at
    // another point of the same daughter branch: multiple shooting at that
    // parameter from it finds the same orbit
    let mut single = opts;
    single.orbit.shooting = Shooting::Single;
    let s1 = switch_branch(two_well, &pd, 1e-3, &single).unwrap();
    assert!(
        (s1.collapse.exponent - 0.5).abs() < 0.05,
        "{:?}",
        s1.collapse
    );
    let again = periodic_orbit(
        &two_well(s1.p),
        s1.orbit.x(),
        &PeriodicOrbitOptions {
            period: 2,
            ..opts.orbit
        },
    )
    .unwrap();
    let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    assert!(
        d(again.x(), s1.orbit.x()) < 1e-8,
        "{:e}",
        d(again.x(), s1.orbit.x())
    );
}

/// A doubling claimed at the wrong parameter (the true one moved by
/// 0.01): the daughter the corrector reaches lies 0.01 away, beyond the
/// allowed distance, and the orbits Newton finds at `p* ± dp` do not
/// shrink with the square-root law towards the claimed point; no branch is
/// accepted as born there.
#[test]
fn a_daughter_of_another_point_is_not_accepted() {
    let opts = ContinuationOptions {
        stop_at: Some(BifurcationKind::PeriodDoubling),
        ..ContinuationOptions::in_range(0.2, 0.3)
    };
    let b = continue_orbit(two_well, 0.2, TWO_WELL_START, &opts).unwrap();
    let mut pd = b.bifurcations.last().unwrap().clone();
    pd.p += 0.01;
    let e = switch_branch(two_well, &pd, 1e-3, &opts).unwrap_err();
    assert!(
        matches!(e, SwitchError::NotBorn { .. } | SwitchError::NotFound(_)),
        "{e}"
    );
}
