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
    let f = basin_fractions(&map.labels(), 2).unwrap();
    let (fr, escaped) = (f.attractors, f.escaped);
    assert_eq!((escaped.count, f.undecided.count), (0, 0));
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
    let f = basin_fractions(&map.labels(), 0).unwrap();
    assert!(f.attractors.is_empty());
    assert_eq!((f.escaped.count, f.escaped.value), (100, 1.0));
    assert_eq!(f.undecided.count, 0);
    let i = integrity(&map, BasinLabel::is_safe, Some(0.5), Some((0.0, 0.0))).unwrap();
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
    let f = basin_fractions(&one.labels(), one.attractors.len()).unwrap();
    assert_eq!(f.escaped.count, 0);
    assert!(f.attractors.iter().all(|f| f.count > 0));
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
    // cells see the strange attractor only as its seeds' pieces, and
    // leave most points undecided (their tails do not revisit their
    // cells), not as many late "attractors" ...
    assert!(by_cells.attractors.iter().all(|a| a.discovered));
    let f = basin_fractions(&by_cells.labels(), by_cells.attractors.len()).unwrap();
    assert!(f.undecided.value > 0.5, "{f:?}");
    // ... features keep it whole
    let featured: Vec<_> = by_features
        .attractors
        .iter()
        .filter(|a| a.features.is_some())
        .collect();
    assert_eq!(featured.len(), 1, "{:?}", by_features.attractors);
    let f = basin_fractions(&by_features.labels(), by_features.attractors.len()).unwrap();
    assert_eq!(f.escaped.count, 0);
    assert!(f.attractors[featured[0].id].value > 0.9, "{f:?}");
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
    let bounded = refined.labels().iter().filter(|l| l.is_safe()).count();
    assert!(bounded > 0 && bounded < 21 * 21 / 4, "{bounded}");
}

/// The lightly damped double well `x'' + 0.05 x' − x + x³ = 0`: the foci
/// at (±1, 0) of [`DoubleWell`], reached in slow spirals (decay time
/// 2/0.05 = 40).
struct SlowWell;
impl OdeSystem<2> for SlowWell {
    fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
        [x[1], -0.05 * x[1] + x[0] - x[0] * x[0] * x[0]]
    }
}

#[test]
fn a_slow_transient_is_undecided_not_an_extra_attractor() {
    let run = |max_periods| {
        let opts = BasinOptions {
            seeds_per_axis: 2,
            discovery_periods: 600,
            record_periods: 40,
            max_periods,
            ..autonomous()
        };
        basins(&SlowWell, &square(6, 2.0), &opts, &Control::default()).unwrap()
    };
    // 100 periods: the points still spiralling (22 of 36) are undecided; the two foci
    // are the only attractors, both discovered
    let short = run(100);
    assert_eq!(short.attractors.len(), 2, "{:?}", short.attractors);
    assert!(short.attractors.iter().all(|a| a.discovered));
    let undecided: Vec<usize> = (0..short.points.len())
        .filter(|&k| short.points[k].label() == BasinLabel::Undecided)
        .collect();
    assert!(!undecided.is_empty());
    for &k in &undecided {
        assert_eq!(
            short.points[k],
            BasinPoint::Undecided {
                t: 100.0,
                reason: analysis::UndecidedReason::NotRecurrent
            }
        );
    }
    // the fractions are the foci's, the undecided share, and sum to 1
    let f = basin_fractions(&short.labels(), 2).unwrap();
    assert_eq!(f.undecided.count, undecided.len());
    assert_eq!(f.escaped.count, 0);
    let sum: usize = f.attractors.iter().map(|a| a.count).sum::<usize>() + f.undecided.count;
    assert_eq!(sum, 36);
    let total: f64 = f.attractors.iter().map(|a| a.value).sum::<f64>() + f.undecided.value;
    assert!((total - 1.0).abs() < 1e-15, "{total}");
    assert!(f.undecided.lower > 0.0 && f.undecided.upper < 1.0, "{f:?}");
    // undecided is neither safe nor escaped
    let i = integrity(&short, BasinLabel::is_safe, None, None).unwrap();
    assert_eq!(i.safe_fraction, (36 - undecided.len()) as f64 / 36.0);
    // given time, each undecided point reaches one of the two foci, and
    // the decided points keep their attractor
    let long = run(1000);
    assert_eq!(long.attractors.len(), 2);
    for (k, (s, l)) in short.points.iter().zip(&long.points).enumerate() {
        assert!(l.label().is_safe(), "{k}: {l:?}");
        if s.label().is_safe() {
            assert_eq!(s.label(), l.label(), "{k}");
        }
    }
}

#[test]
fn a_late_feature_vector_matching_no_discovered_attractor_is_undecided() {
    // a tolerance no two chaotic samples meet: each of the 2² seeds founds
    // its own feature attractor; a late point matches only its own seed's
    // (the same run, the same features), so every other point is undecided
    // instead of founding one more attractor
    let sys = Duffing { gamma: 0.3 };
    let opts = chaotic_options_short(Some(FeatureMatching { tolerance: 1e-9 }));
    let slice = square(5, 1.5);
    let map = basins(&sys, &slice, &opts, &Control::default()).unwrap();
    assert_eq!(map.attractors.len(), 4, "{:?}", map.attractors);
    assert!(map.attractors.iter().all(|a| a.discovered));
    let seeds = [0, 4, 20, 24];
    for (k, p) in map.points.iter().enumerate() {
        if seeds.contains(&k) {
            assert!(p.label().is_safe(), "{k}: {p:?}");
        } else {
            assert!(
                matches!(
                    p,
                    BasinPoint::Undecided {
                        reason: analysis::UndecidedReason::NoFeatureMatch,
                        ..
                    }
                ),
                "{k}: {p:?}"
            );
        }
    }
}

/// `ẋ = −x (R² − |x|²)` in the plane: the origin attracts the open disc
/// `|x| < R` and everything outside it runs off, so the origin's share of
/// the box `[−1, 1]²` is exactly `π R² / 4`.
#[derive(Clone, Copy)]
struct Disc;
const DISC_R: f64 = 0.8;
impl OdeSystem<2> for Disc {
    fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
        let g = DISC_R * DISC_R - (x[0] * x[0] + x[1] * x[1]);
        [-x[0] * g, -x[1] * g]
    }
}

/// A basin inside the box has its area share on the grid: the points are
/// the centres of equal cells, so the share of points estimates the share
/// of area. On a grid with both ends included the share would come out low
/// by `((n − 1)/n)² = 0.96` (0.4826 here), outside the tolerance: a
/// lattice-point count of a disc errs by far less than that.
#[test]
fn a_disc_basin_has_its_area_share_on_a_cell_centred_grid() {
    let opts = BasinOptions {
        escape: analysis::EscapeBound::new(5.0),
        ..autonomous()
    };
    let map = basins(&Disc, &square(50, 1.0), &opts, &Control::default()).unwrap();
    assert_eq!(map.attractors.len(), 1, "{:?}", map.attractors);
    let f = basin_fractions(&map.labels(), 1).unwrap();
    let exact = std::f64::consts::PI * DISC_R * DISC_R / 4.0;
    let share = f.attractors[0].value;
    assert!((share - exact).abs() < 0.006, "{share} against {exact}");
    assert_eq!(f.undecided.count, 0);
    assert_eq!(f.attractors[0].count + f.escaped.count, 2500);
    // the axis: cell centres, the middle for one value
    let a = SliceAxis {
        component: 0,
        min: -1.0,
        max: 1.0,
        n: 4,
    };
    assert_eq!(
        (0..4).map(|i| a.value(i)).collect::<Vec<_>>(),
        [-0.75, -0.25, 0.25, 0.75]
    );
    assert_eq!(
        (a.step(), a.cell_of(-1.0), a.cell_of(0.1), a.cell_of(2.0)),
        (0.5, 0, 2, 3)
    );
    let one = SliceAxis { n: 1, ..a };
    assert_eq!(one.value(0), 0.0);
}
