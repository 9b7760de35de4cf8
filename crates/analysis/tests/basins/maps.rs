use super::*;

#[test]
fn the_damped_double_well_has_two_mirror_basins_of_equal_measure() {
    let map = basins(
        &DoubleWell,
        &square(40, 2.0),
        &autonomous(),
        &Control::default(),
    )
    .unwrap();
    assert_eq!(map.attractors.len(), 2, "{:?}", map.attractors);
    for a in &map.attractors {
        let p = a.sample.last().unwrap();
        assert!(
            (p[0].abs() - 1.0).abs() < 1e-3 && p[1].abs() < 1e-3,
            "{p:?}"
        );
        assert!(a.discovered);
    }
    let (fr, escaped) = basin_fractions(&map.labels(), 2).unwrap();
    assert_eq!(escaped.count, 0);
    // mirror points (x, v) and (−x, −v) reach mirror attractors
    let labels = map.labels();
    let n = labels.len();
    let mirrored = (0..n).filter(|&k| labels[k] != labels[n - 1 - k]).count();
    assert_eq!(mirrored, n, "every point's mirror goes to the other well");
    assert_eq!(fr[0].count, fr[1].count);
    assert!(fr[0].lower < 0.5 && 0.5 < fr[0].upper);
    // captured before the end of the run
    let late: Vec<(usize, &BasinPoint)> = map
        .points
        .iter()
        .enumerate()
        .filter(|(_, p)| !matches!(p, BasinPoint::Attractor { t, .. } if *t < 300.0))
        .collect();
    assert!(late.is_empty(), "{late:?}");
}

#[test]
fn a_slice_where_everything_escapes() {
    let map = basins(
        &Runaway,
        &square(10, 1.0),
        &autonomous(),
        &Control::default(),
    )
    .unwrap();
    assert!(map.attractors.is_empty());
    assert!(
        map.points
            .iter()
            .all(|p| matches!(p, BasinPoint::Escaped { t } if *t > 0.0))
    );
    let (fr, escaped) = basin_fractions(&map.labels(), 0).unwrap();
    assert!(fr.is_empty());
    assert_eq!((escaped.count, escaped.value), (100, 1.0));
    let i = integrity(&map, |l| l.is_some(), Some(0.5), Some((0.0, 0.0))).unwrap();
    assert_eq!(i.safe_fraction, 0.0);
    assert_eq!(i.global, Some(0.0));
    assert_eq!(i.factor, Some(0.0));
    assert_eq!(i.local, Some(0.0));
}

#[test]
fn a_forced_map_is_the_same_for_any_thread_count() {
    let one = forced_map(1);
    let two = forced_map(2);
    assert_eq!(one, two);
    // two wells, each with its own periodic orbit at γ = 0.1
    assert!(one.attractors.len() >= 2, "{}", one.attractors.len());
    let (fr, escaped) = basin_fractions(&one.labels(), one.attractors.len()).unwrap();
    assert_eq!(escaped.count, 0);
    assert!(fr.iter().all(|f| f.count > 0));
}

#[test]
fn bad_options_are_named() {
    let err = |o: BasinOptions, s: Slice<2>| {
        basins(&DoubleWell, &s, &o, &Control::default())
            .unwrap_err()
            .to_string()
    };
    let e = err(BasinOptions::default(), square(4, 1.0));
    assert!(e.contains("period"), "{e}");
    let e = err(
        BasinOptions {
            cell: 0.0,
            ..autonomous()
        },
        square(4, 1.0),
    );
    assert!(e.contains("`cell`"), "{e}");
    let mut s = square(4, 1.0);
    s.y.component = 0;
    let e = err(autonomous(), s);
    assert!(e.contains("y.component"), "{e}");
    let mut s = square(4, 1.0);
    s.x.n = 0;
    let e = err(autonomous(), s);
    assert!(e.contains("x.n"), "{e}");
}

#[test]
fn common_sig_is_shared() {
    // the shared helpers compile in this test crate too
    assert_eq!(common::sig(0.5, 2), "5.0e-1");
}

/// The erosion of the escape equation's safe basin at ω = 0.85: nearly
/// intact up to F ≈ 0.07, a sharp fall (Soliman & Thompson 1989's
/// "Dover cliff") before F = 0.09, and no bounded attractor left above
/// Thompson's (1989, Proc. R. Soc. Lond. A 421, 195) steady-state escape
/// threshold F ≈ 0.108. The thresholds are the literature's; the fractions
/// are this code's (a 28 × 28 slice), checked here against that shape,
/// not against digitised curves.
#[test]
fn the_safe_basin_of_the_escape_equation_erodes() {
    let fs = [0.0, 0.02, 0.07, 0.09, 0.11];
    let safe: Vec<f64> = fs.iter().map(|&f| escape_safe_fraction(f)).collect();
    let gim: Vec<f64> = safe.iter().map(|s| s / safe[0]).collect();
    assert!(gim[1] > 0.95 && gim[2] > 0.85, "{gim:?}");
    assert!(gim[3] < 0.3, "{gim:?}");
    assert_eq!(gim[4], 0.0, "{gim:?}");
    assert!(gim.windows(2).all(|w| w[1] <= w[0]), "{gim:?}");
}

#[test]
fn a_chaotic_attractor_is_one_attractor_by_its_features() {
    let sys = Duffing { gamma: 0.3 };
    let slice = square(8, 1.5);
    let by_cells = basins(&sys, &slice, &chaotic_options(None), &Control::default()).unwrap();
    let matching = FeatureMatching { tolerance: 0.25 };
    let by_features = basins(
        &sys,
        &slice,
        &chaotic_options(Some(matching)),
        &Control::default(),
    )
    .unwrap();
    // cells split the strange attractor into many pieces ...
    assert!(
        by_cells.attractors.len() > 10,
        "{}",
        by_cells.attractors.len()
    );
    // ... features keep it whole
    let featured: Vec<_> = by_features
        .attractors
        .iter()
        .filter(|a| a.features.is_some())
        .collect();
    assert_eq!(featured.len(), 1, "{:?}", by_features.attractors);
    let (fr, escaped) =
        basin_fractions(&by_features.labels(), by_features.attractors.len()).unwrap();
    assert_eq!(escaped.count, 0);
    assert!(fr[featured[0].id].value > 0.9, "{fr:?}");
}

#[test]
fn a_small_safe_basin_the_seeds_miss_is_found_by_refining_them() {
    let run = |rounds| {
        let opts = BasinOptions {
            seeds_per_axis: 2,
            discovery_rounds: rounds,
            ..autonomous()
        };
        basins(&EscapeWell, &square(21, 3.0), &opts, &Control::default()).unwrap()
    };
    // the corner seeds all escape: the well is found only late, by the
    // points that stayed (each ran max_periods)
    let coarse = run(0);
    assert_eq!(coarse.attractors.len(), 1);
    assert!(!coarse.attractors[0].discovered);
    // one refinement puts a seed at the origin, the well's bottom
    let refined = run(2);
    assert_eq!(refined.attractors.len(), 1);
    assert!(refined.attractors[0].discovered);
    // the same points stay, now captured before max_periods
    assert_eq!(coarse.labels(), refined.labels());
    let t_max = 300.0;
    assert!(
        refined
            .points
            .iter()
            .all(|p| !matches!(p, BasinPoint::Attractor { t, .. } if *t >= t_max))
    );
    let bounded = refined.labels().iter().filter(|l| l.is_some()).count();
    assert!(bounded > 0 && bounded < 21 * 21 / 4, "{bounded}");
}
