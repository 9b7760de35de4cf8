use super::*;

#[test]
fn one_three_and_seven_shards_merge_into_the_unsharded_map() {
    let cases = [
        // periodic orbits found by discovery, and late ones (short capture window)
        (
            Duffing { gamma: 0.1 },
            BasinOptions {
                cell: 0.05,
                seeds_per_axis: 2,
                discovery_periods: 100,
                record_periods: 40,
                capture: 40,
                max_periods: 40,
                ..Default::default()
            },
        ),
        // a chaotic attractor split by cells into many late ones
        (Duffing { gamma: 0.3 }, chaotic_options_short(None)),
        // the same matched by features
        (
            Duffing { gamma: 0.3 },
            chaotic_options_short(Some(FeatureMatching { tolerance: 0.25 })),
        ),
    ];
    for (sys, opts) in &cases {
        let slice = square(9, 1.5);
        let whole = basins(sys, &slice, opts, &Control::default()).unwrap();
        let t_end = opts.max_periods as f64 * std::f64::consts::TAU;
        assert!(
            whole.points.iter().any(|p| matches!(
                p,
                BasinPoint::Attractor { t, .. } | BasinPoint::Undecided { t, .. } if *t >= t_end - 1e-9
            )),
            "some points go through the late merge"
        );
        for count in [1, 3, 7] {
            assert_eq!(sharded(sys, &slice, opts, count), whole, "{count} shards");
        }
    }
}

#[test]
fn outcomes_of_another_slice_are_refused() {
    let sys = Duffing { gamma: 0.1 };
    let opts = chaotic_options(None);
    let part = basin_shard(
        &sys,
        &square(4, 1.0),
        &opts,
        Shard::WHOLE,
        &Control::default(),
    )
    .unwrap();
    let e = finish_basins(&sys, &square(5, 1.0), &opts, part, &Control::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("outcomes"), "{e}");
}

#[test]
fn lane_shards_merge_into_the_unsharded_scalar_map() {
    let sys = Duffing { gamma: 0.3 };
    let lanes = PerLane([sys; BASIN_LANES]);
    let slice = square(9, 1.5);
    for opts in [
        chaotic_options_short(None),
        chaotic_options_short(Some(FeatureMatching { tolerance: 0.25 })),
    ] {
        let whole = basins(&sys, &slice, &opts, &Control::default()).unwrap();
        for count in [1, 3, 7] {
            let outcomes: Vec<BasinOutcome<2>> = (1..=count)
                .flat_map(|k| {
                    let shard = Shard::new(k, count).unwrap();
                    // lane and scalar shards alike
                    if k % 2 == 0 {
                        basin_shard(&sys, &slice, &opts, shard, &Control::default()).unwrap()
                    } else {
                        basin_shard_lanes(&sys, &lanes, &slice, &opts, shard, &Control::default())
                            .unwrap()
                    }
                })
                .collect();
            let lane_only: Vec<BasinOutcome<2>> = (1..=count)
                .flat_map(|k| {
                    let shard = Shard::new(k, count).unwrap();
                    basin_shard_lanes(&sys, &lanes, &slice, &opts, shard, &Control::default())
                        .unwrap()
                })
                .collect();
            let mixed = finish_basins(&sys, &slice, &opts, outcomes, &Control::default()).unwrap();
            let lane = finish_basins(&sys, &slice, &opts, lane_only, &Control::default()).unwrap();
            assert_eq!(mixed, whole, "{count} shards, mixed");
            assert_eq!(lane, whole, "{count} shards, lanes");
        }
    }
}
