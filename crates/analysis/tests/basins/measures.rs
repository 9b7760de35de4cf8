use super::*;

#[test]
fn wilson_intervals() {
    let f = fraction(5, 10);
    assert!(
        (f.lower - 0.236_593).abs() < 1e-5 && (f.upper - 0.763_407).abs() < 1e-5,
        "{f:?}"
    );
    let f = fraction(0, 20);
    assert_eq!(f.lower, 0.0);
    assert!((f.upper - 0.161_125).abs() < 1e-5, "{f:?}");
    // none and all are exact at every size (the rounded formula gave a
    // lower bound of 2e-19 for none of 1600)
    for total in 1..=2500 {
        assert_eq!(fraction(0, total).lower, 0.0, "{total}");
        assert_eq!(fraction(total, total).upper, 1.0, "{total}");
    }
}

#[test]
fn basin_entropy_of_constructed_maps() {
    let ln2 = std::f64::consts::LN_2;
    let checker = grid(8, 8, |i, j| Some((i + j) % 2));
    let (sb, sbb) = basin_entropy(&checker, 8, 8, 2).unwrap();
    assert!((sb - ln2).abs() < 1e-15 && (sbb - ln2).abs() < 1e-15);
    let aligned = grid(8, 8, |i, _| Some((i < 4) as usize));
    assert_eq!(basin_entropy(&aligned, 8, 8, 2).unwrap(), (0.0, 0.0));
    // a boundary through the middle of a column of boxes: 4 of 16 boxes
    // half and half
    let straddle = grid(8, 8, |i, _| if i < 3 { Some(0) } else { None });
    let (sb, sbb) = basin_entropy(&straddle, 8, 8, 2).unwrap();
    assert!((sb - ln2 / 4.0).abs() < 1e-15 && (sbb - ln2).abs() < 1e-15);
    assert!(basin_entropy(&straddle, 8, 8, 9).is_err());
    assert!(basin_entropy(&straddle, 8, 7, 2).is_err());
}

#[test]
fn a_smooth_boundary_has_uncertainty_exponent_one() {
    let half = grid(128, 128, |i, j| Some((2 * i + j / 8 < 140) as usize));
    let u = uncertainty_exponent(&half, 128, 128).unwrap();
    let alpha = u.alpha.unwrap();
    assert!((alpha - 1.0).abs() < 0.05, "α = {alpha}, {:?}", u.curve);
    let plain = grid(16, 16, |_, _| Some(0));
    assert_eq!(uncertainty_exponent(&plain, 16, 16).unwrap().alpha, None);
}

#[test]
fn the_distance_transform_is_the_brute_force_distance() {
    let (nx, ny, dx, dy) = (13, 7, 0.3, 0.7);
    let mut rng = SplitMix64::new(7);
    let unsafe_: Vec<bool> = (0..nx * ny).map(|_| rng.next_open01() < 0.1).collect();
    let d = distance_to_unsafe(&unsafe_, nx, ny, dx, dy);
    for j in 0..ny {
        for i in 0..nx {
            let brute = (0..nx * ny)
                .filter(|&k| unsafe_[k])
                .map(|k| {
                    let (a, b) = ((k % nx) as f64, (k / nx) as f64);
                    ((i as f64 - a) * dx).hypot((j as f64 - b) * dy)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                (d[j * nx + i] - brute).abs() < 1e-12,
                "({i}, {j}): {} vs {brute}",
                d[j * nx + i]
            );
        }
    }
    assert!(
        distance_to_unsafe(&[false; 6], 3, 2, 1.0, 1.0)
            .iter()
            .all(|d| d.is_infinite())
    );
}

#[test]
fn integrity_of_a_safe_square_with_an_unsafe_rim_column() {
    // 11 × 11 cells of [−0.5, 10.5]², points 0, 1, …, 10: column x = 0 unsafe
    let slice = Slice {
        base: [0.0; 2],
        x: SliceAxis {
            component: 0,
            min: -0.5,
            max: 10.5,
            n: 11,
        },
        y: SliceAxis {
            component: 1,
            min: -0.5,
            max: 10.5,
            n: 11,
        },
        t0: 0.0,
    };
    let points = (0..121)
        .map(|k| {
            if k % 11 == 0 {
                BasinPoint::Escaped { t: 1.0 }
            } else {
                BasinPoint::Attractor { id: 0, t: 1.0 }
            }
        })
        .collect();
    let map = BasinMap {
        slice,
        period: 1.0,
        steps_per_period: 1,
        attractors: Vec::new(),
        points,
    };
    let i = integrity(&map, BasinLabel::is_safe, Some(1.0), Some((4.2, 5.0))).unwrap();
    assert!((i.safe_fraction - 110.0 / 121.0).abs() < 1e-15);
    assert!((i.global.unwrap() - 110.0 / 121.0).abs() < 1e-15);
    assert_eq!(i.factor, Some(10.0));
    assert_eq!(i.local, Some(4.0));
}
