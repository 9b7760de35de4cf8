//! Basin stability by Monte Carlo and the global continuation of
//! attractors: exact answers by symmetry, agreement with a basin map,
//! matching that holds across a step that changes nothing, a death where
//! the escape equation's well loses its attractor.

use super::*;
use analysis::{
    GlobalContinuation, InitialStates, MAX_SAMPLES, MatchOptions, StateBox, basin_stability,
    basin_stability_shard, finish_basin_stability, global_continuation, global_continuation_shard,
    section_distance,
};

/// The unforced double well of [`DoubleWell`] with a third component
/// `z' = −k z` that does not act on it: its point attractors are
/// `(±1, 0, 0)` for every `k`, and `(x, v, z) ↦ (−x, −v, z)` maps the
/// field at `(x, v, z)`'s `(x, v)` part to its mirror, whatever `z`: so
/// each basin takes exactly half of any box symmetric in `(x, v)`, in the
/// full 3-D box and on any slice of fixed `z`.
struct DoubleWell3 {
    k: f64,
}
impl OdeSystem<3> for DoubleWell3 {
    fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
        [
            x[1],
            -0.5 * x[1] + x[0] - x[0] * x[0] * x[0],
            -self.k * x[2],
        ]
    }
}

fn cube(samples: usize, z: Option<f64>) -> StateBox<3> {
    let (zmin, zmax) = z.map_or((-2.0, 2.0), |z| (z, z));
    StateBox {
        min: [-2.0, -2.0, zmin],
        max: [2.0, 2.0, zmax],
        samples,
        seed: 2013,
        t0: 0.0,
    }
}

/// The options of the autonomous maps, with cells coarse enough for the
/// decaying `z` to settle into the attractor's cell within capture.
fn options3() -> BasinOptions {
    BasinOptions {
        max_periods: 400,
        ..autonomous()
    }
}

/// A share within its interval of ½, the two wells' shares equal up to
/// the draws.
fn halves(bs: &analysis::BasinStability<3>) {
    assert_eq!(bs.attractors.len(), 2, "{:?}", bs.attractors);
    assert_eq!(
        (bs.fractions.escaped.count, bs.fractions.undecided.count),
        (0, 0)
    );
    for f in &bs.fractions.attractors {
        assert!(f.lower < 0.5 && 0.5 < f.upper, "{f:?}");
    }
    for a in &bs.attractors {
        let p = a.sample.last().unwrap();
        assert!((p[0].abs() - 1.0).abs() < 1e-3 && p[1].abs() < 1e-3 && p[2].abs() < 1e-3);
    }
}

#[test]
fn the_double_well_takes_half_of_the_box_and_half_of_a_slice() {
    let ctl = Control::default();
    let sys = DoubleWell3 { k: 1.0 };
    let full = basin_stability(&sys, &cube(2000, None), &[], &options3(), &ctl).unwrap();
    halves(&full);
    let slice = basin_stability(&sys, &cube(2000, Some(0.7)), &[], &options3(), &ctl).unwrap();
    halves(&slice);
    // the slice's draws keep z as given
    assert!((0..2000).all(|i| cube(2000, Some(0.7)).state(i)[2] == 0.7));
}

#[test]
fn a_sample_is_the_same_for_any_thread_count_and_any_sharding() {
    let (sys, states, opts) = (DoubleWell3 { k: 1.0 }, cube(300, None), options3());
    let ctl = Control::default();
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| basin_stability(&sys, &states, &[], &opts, &ctl).unwrap())
    };
    let one = run(1);
    assert_eq!(one, run(2));
    let outcomes: Vec<_> = (1..=3)
        .flat_map(|k| {
            let shard = Shard::new(k, 3).unwrap();
            basin_stability_shard(&sys, &states, &[], &opts, shard, &ctl)
                .unwrap()
                .outcomes
        })
        .collect();
    assert_eq!(
        finish_basin_stability(&sys, &states, &[], &opts, outcomes, &ctl).unwrap(),
        one
    );
    // state i is draws 3i … 3i + 2 of one SplitMix64 stream
    let mut rng = SplitMix64::new(2013);
    for i in 0..5 {
        for (c, v) in states.state(i).into_iter().enumerate() {
            assert_eq!(v, rng.uniform(-2.0, 2.0), "state {i}, component {c}");
        }
    }
}

#[test]
fn monte_carlo_shares_agree_with_the_basin_map_of_the_forced_duffing() {
    // the two period-1 attractors of the forced two-well Duffing at γ = 0.1
    let (sys, opts, ctl) = (
        Duffing { gamma: 0.1 },
        duffing_options(),
        Control::default(),
    );
    let map = basins(&sys, &square(40, 2.0), &opts, &ctl).unwrap();
    let states = StateBox {
        min: [-2.0; 2],
        max: [2.0; 2],
        samples: 1600,
        seed: 7,
        t0: 0.0,
    };
    let mc = basin_stability(&sys, &states, &[], &opts, &ctl).unwrap();
    let on_map = basin_fractions(&map.labels(), map.attractors.len()).unwrap();
    assert_eq!(mc.attractors.len(), 2);
    assert_eq!(map.attractors.len(), 2);
    for a in &mc.attractors {
        // the same orbit: its map twin shares a cell
        let twin = map
            .attractors
            .iter()
            .find(|b| a.cells.iter().any(|c| b.cells.binary_search(c).is_ok()))
            .expect("each Monte-Carlo attractor is one of the map's");
        let (p, q) = (&mc.fractions.attractors[a.id], &on_map.attractors[twin.id]);
        let half = |f: &analysis::Fraction| (f.upper - f.lower) / 2.0;
        assert!(
            (p.value - q.value).abs() <= half(p).hypot(half(q)),
            "{p:?} against {q:?}"
        );
    }
}

fn continued(ks: &[f64]) -> GlobalContinuation<3> {
    let (states, opts, ctl) = (cube(400, None), options3(), Control::default());
    global_continuation(ks, &MatchOptions::default(), &ctl, |k, seeds| {
        basin_stability(&DoubleWell3 { k }, &states, seeds, &opts, &ctl)
    })
    .unwrap()
}

#[test]
fn shards_of_a_continuation_merge_to_the_unsharded_one() {
    let ks = [0.5, 1.0, 2.0];
    let (states, opts, ctl) = (cube(400, None), options3(), Control::default());
    let parts: Vec<Vec<Vec<_>>> = (1..=3)
        .map(|k| {
            let shard = Shard::new(k, 3).unwrap();
            let mut values = Vec::new();
            global_continuation_shard(
                &ks,
                &ctl,
                |k, seeds| {
                    basin_stability_shard(&DoubleWell3 { k }, &states, seeds, &opts, shard, &ctl)
                },
                |v, o| {
                    assert_eq!(v, values.len());
                    values.push(o);
                    Ok(())
                },
            )
            .unwrap();
            values
        })
        .collect();
    let mut at_value = (0..ks.len()).map(|v| parts.iter().flat_map(|p| p[v].clone()).collect());
    let merged = global_continuation(&ks, &MatchOptions::default(), &ctl, |k, seeds| {
        let outcomes = at_value.next().unwrap();
        finish_basin_stability(&DoubleWell3 { k }, &states, seeds, &opts, outcomes, &ctl)
    })
    .unwrap();
    assert_eq!(merged, continued(&ks));
}

#[test]
fn attractors_a_parameter_does_not_move_keep_their_ids() {
    let g = continued(&[0.5, 1.0, 2.0]);
    assert_eq!(g.lifetimes.len(), 2, "{:?}", g.lifetimes);
    for l in &g.lifetimes {
        assert_eq!((l.born, l.last), (0, 2));
    }
    let first = &g.values[0];
    for v in &g.values[1..] {
        assert_eq!(v.ids.len(), 2);
        for (local, &id) in v.ids.iter().enumerate() {
            // the same well, at a distance of the capture's resolution
            let here = v.stability.attractors[local].sample.last().unwrap();
            let there = first.stability.attractors[first.local(id).unwrap()]
                .sample
                .last()
                .unwrap();
            assert!((here[0] - there[0]).abs() < 1e-3, "{here:?} {there:?}");
            assert!(v.distances[local].unwrap() < 0.1, "{:?}", v.distances);
        }
    }
}

#[test]
fn the_escape_equation_loses_its_well_and_the_death_is_recorded() {
    // Thompson's escape equation: a bounded attractor in the well at small
    // F; at F = 0.5 every state of the box escapes (its well has no
    // attractor), so the attractor dies after the values that have one
    let states = StateBox {
        min: [-0.8, -0.8],
        max: [1.2, 0.8],
        samples: 300,
        seed: 11,
        t0: 0.0,
    };
    let (opts, ctl) = (escape_options(), Control::default());
    let fs = [0.02, 0.04, 0.5];
    let g = global_continuation(&fs, &MatchOptions::default(), &ctl, |f, seeds| {
        basin_stability(&Escape { f }, &states, seeds, &opts, &ctl)
    })
    .unwrap();
    assert_eq!(g.lifetimes.len(), 1, "{:?}", g.lifetimes);
    assert_eq!((g.lifetimes[0].born, g.lifetimes[0].last), (0, 1));
    let last = &g.values[2].stability.fractions;
    assert_eq!(last.escaped.count, 300);
    // the safe share falls as F grows while the attractor lives
    let safe = |k: usize| g.values[k].stability.fractions.attractors[0].value;
    assert!(
        safe(0) > safe(1) && safe(1) > 0.0,
        "{} {}",
        safe(0),
        safe(1)
    );
}

#[test]
fn the_section_distance_is_the_hausdorff_distance() {
    let a = [[0.0, 0.0], [1.0, 0.0]];
    let b = [[0.0, 0.0], [1.0, 0.0], [1.0, 3.0]];
    assert_eq!(section_distance(&a, &a), 0.0);
    // b's farthest point from a is (1, 3), 3 away; every a point is in b
    assert_eq!(section_distance(&a, &b), 3.0);
    assert_eq!(section_distance(&b, &a), 3.0);
    assert_eq!(section_distance(&a, &[]), f64::INFINITY);
}

#[test]
fn a_half_width_sets_the_sample_size() {
    let n = StateBox::<2>::samples_for_half_width(0.01).unwrap();
    assert_eq!(n, 9600);
    // Wilson's half-width is largest at p = ½, and there it is ≤ 0.01
    let f = fraction(n / 2, n);
    assert!((f.upper - f.lower) / 2.0 <= 0.01);
    let f = fraction(n / 2, n - 2);
    assert!((f.upper - f.lower) / 2.0 > 0.01, "n is the smallest");
    for bad in [0.0, -0.1, 0.5, f64::NAN, 1e-4] {
        let e = StateBox::<2>::samples_for_half_width(bad).unwrap_err();
        assert!(e.to_string().contains("half_width"), "{e}");
    }
}

#[test]
fn bad_boxes_are_refused_before_any_work() {
    let ctl = Control::default();
    let good = cube(10, None);
    let cases: [(StateBox<3>, &str); 5] = [
        (StateBox { samples: 0, ..good }, "samples"),
        (
            StateBox {
                samples: MAX_SAMPLES + 1,
                ..good
            },
            "samples",
        ),
        (
            StateBox {
                max: [2.0, -3.0, 2.0],
                ..good
            },
            "max",
        ),
        (
            StateBox {
                min: [f64::NAN, -2.0, -2.0],
                ..good
            },
            "min",
        ),
        (
            StateBox {
                t0: f64::INFINITY,
                ..good
            },
            "t0",
        ),
    ];
    for (states, field) in cases {
        let e =
            basin_stability(&DoubleWell3 { k: 1.0 }, &states, &[], &options3(), &ctl).unwrap_err();
        assert!(
            matches!(&e, analysis::AnalysisError::InvalidOption { option, .. } if *option == field),
            "{field}: {e}"
        );
    }
    let e = global_continuation::<3>(&[], &MatchOptions::default(), &ctl, |_, _| unreachable!())
        .unwrap_err();
    assert!(e.to_string().contains("values"), "{e}");
}

#[test]
fn matching_pairs_the_nearest_sets_whatever_their_order() {
    let g = continued(&[1.0]);
    let found = &g.values[0].stability.attractors;
    let swapped: Vec<_> = found.iter().rev().cloned().collect();
    let m = analysis::match_attractors(found, &swapped, &MatchOptions::default());
    assert_eq!(m.iter().map(|m| m.unwrap().0).collect::<Vec<_>>(), [1, 0]);
    // a finite bound below the wells' distance (2) still matches each to
    // itself; a bound below the capture's resolution matches nothing new
    let far: Vec<_> = found
        .iter()
        .map(|a| analysis::Attractor {
            sample: a.sample.iter().map(|p| [p[0] + 0.5, p[1], p[2]]).collect(),
            ..a.clone()
        })
        .collect();
    let near = MatchOptions { max_distance: 1.0 };
    assert!(
        analysis::match_attractors(found, &far, &near)
            .iter()
            .all(Option::is_some)
    );
    let strict = MatchOptions { max_distance: 0.4 };
    assert!(
        analysis::match_attractors(found, &far, &strict)
            .iter()
            .all(Option::is_none)
    );
}

#[test]
fn a_seed_from_the_previous_value_finds_an_attractor_the_sample_misses() {
    // states beyond the escape equation's hilltop all escape; the well's
    // attractor is found only from the seed, with a share of 0
    let states = StateBox {
        min: [1.3, 0.5],
        max: [1.4, 0.8],
        samples: 20,
        seed: 1,
        t0: 0.0,
    };
    let (opts, ctl) = (escape_options(), Control::default());
    let sys = Escape { f: 0.04 };
    let alone = basin_stability(&sys, &states, &[], &opts, &ctl).unwrap();
    assert!(alone.attractors.is_empty());
    let seeded = basin_stability(&sys, &states, &[[0.0, 0.0]], &opts, &ctl).unwrap();
    assert_eq!(seeded.attractors.len(), 1);
    assert_eq!(seeded.fractions.attractors[0].count, 0);
    assert_eq!(seeded.fractions.escaped.count, 20);
}
