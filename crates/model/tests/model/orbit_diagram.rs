//! Orbit diagrams of the paper's model: determinism across thread counts,
//! escapes, and a small diagram summarised by label counts.

use std::collections::BTreeMap;

use analysis::{
    label_runs, linspace, orbit_diagram, Control, Direction, EscapeBound, Orbit,
    OrbitDiagramOptions, OrbitLabel, OrbitOptions, StartPolicy,
};
use model::{FuelSlosh, InitialState, Params, Variant, ESCAPE_RADIUS};

/// F ∈ [0, 1] in `n` values; record 100; continued values get the same
/// transient as fresh ones (the parameter step is coarse).
fn model_sweep(variant: Variant, n: usize, start: StartPolicy, transient: f64) -> Vec<Orbit<4>> {
    let p = Params::default();
    let values = linspace(0.0, 1.0, n);
    orbit_diagram(
        &values,
        |f| FuelSlosh::new(&Params { f, ..p }, variant),
        0.0,
        InitialState::PAPER.to_array(),
        &OrbitDiagramOptions {
            orbit: OrbitOptions {
                transient,
                record: 100.0,
                escape: EscapeBound::new(ESCAPE_RADIUS),
                ..Default::default()
            },
            start,
            continued_transient: None,
        },
        &Control::default(),
    )
    .unwrap()
}

#[test]
fn results_are_bitwise_identical_for_any_thread_count() {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let bits = |r: &[Orbit<4>]| -> Vec<u64> {
        r.iter()
            .flat_map(|o| {
                o.maxima
                    .iter()
                    .flat_map(|m| [m.t, m.value])
                    .chain(o.section.iter().flatten().copied())
                    .chain(o.end)
                    .map(f64::to_bits)
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    for start in [
        StartPolicy::Fresh,
        StartPolicy::Continuation(Direction::Backward),
    ] {
        let one = pool(1).install(|| model_sweep(Variant::DoubleWell, 24, start, 200.0));
        let three = pool(3).install(|| model_sweep(Variant::DoubleWell, 24, start, 200.0));
        assert_eq!(bits(&one), bits(&three), "{}", start.name());
        let labels = |r: &[Orbit<4>]| r.iter().map(|o| o.label).collect::<Vec<_>>();
        assert_eq!(labels(&one), labels(&three));
    }
}

#[test]
fn escaped_values_carry_no_points_and_break_the_continuation() {
    let fwd = model_sweep(
        Variant::Printed,
        21,
        StartPolicy::Continuation(Direction::Forward),
        200.0,
    );
    let fresh = model_sweep(Variant::Printed, 21, StartPolicy::Fresh, 200.0);
    let mut saw_escape = false;
    for r in [&fwd, &fresh] {
        for o in r {
            if let Some(t) = o.escape_time() {
                saw_escape = true;
                assert_eq!(o.label, OrbitLabel::Escaped);
                assert!(o.maxima.is_empty() && o.section.is_empty());
                assert!(o.outcome().escape().is_some());
                assert!(t > 0.0 && o.end.iter().all(|v| v.is_finite()));
            }
        }
    }
    assert!(saw_escape, "the printed model escapes at some F ≤ 1");
    // after an escape the branch restarts from the initial state
    for w in fwd.windows(2) {
        if w[0].label.is_escaped() {
            assert!(!w[1].continued);
        }
    }
}

/// Counts of labels per start policy (periods listed as `pN × count`).
fn check_summary(results: &[(StartPolicy, Vec<Orbit<4>>)]) -> String {
    let mut out = String::new();
    for (start, r) in results {
        let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
        let mut periods: BTreeMap<usize, usize> = BTreeMap::new();
        for o in r {
            *kinds.entry(o.label.name()).or_default() += 1;
            if let Some(p) = o.label.period() {
                *periods.entry(p).or_default() += 1;
            }
        }
        let kinds: Vec<String> = kinds.iter().map(|(k, n)| format!("{k} {n}")).collect();
        let periods: Vec<String> = periods.iter().map(|(p, n)| format!("p{p}×{n}")).collect();
        out += &format!(
            "{:<8} {} ({})\n",
            start.name(),
            kinds.join(", "),
            periods.join(" ")
        );
    }
    out
}

#[test]
fn quick_diagram_of_the_model_summarised() {
    // F ∈ [0, 1], 21 values, transient 1000, record 100.
    // Counts only: the chaotic point clouds themselves are not reproducible
    // across platforms, but which values are periodic, aperiodic or escape
    // is robust away from the boundaries between regimes.
    let mut text = String::new();
    for variant in [Variant::Printed, Variant::DoubleWell] {
        let results: Vec<(StartPolicy, Vec<Orbit<4>>)> = StartPolicy::ALL
            .iter()
            .map(|&s| (s, model_sweep(variant, 21, s, 1000.0)))
            .collect();
        text += &format!("{variant}\n{}", check_summary(&results));
    }
    // The printed model escapes from the stated x0 for F ≥ 0.4 but stays
    // bounded to F = 0.75 when continued from smaller F (hysteresis).
    insta::assert_snapshot!(text, @r"
    printed
    fresh    escaped 13, periodic 8 (p1×8)
    forward  escaped 5, periodic 16 (p1×16)
    backward escaped 13, periodic 8 (p1×8)
    double-well
    fresh    aperiodic 17, periodic 4 (p1×2 p4×2)
    forward  aperiodic 18, periodic 3 (p1×2 p4×1)
    backward aperiodic 17, periodic 4 (p1×1 p3×1 p4×2)
    ");
}

#[test]
fn label_runs_read_off_a_branch() {
    let r = model_sweep(Variant::DoubleWell, 21, StartPolicy::Fresh, 1000.0);
    let labels: Vec<OrbitLabel> = r.iter().map(|o| o.label).collect();
    let runs = label_runs(&labels);
    assert_eq!(runs.first().map(|r| r.first), Some(0));
    assert_eq!(runs.last().map(|r| r.last), Some(20));
    // F = 0: the unforced double well settles at an equilibrium, a fixed
    // point of the stroboscopic map
    assert_eq!(labels[0], OrbitLabel::Periodic { period: 1 });
}
