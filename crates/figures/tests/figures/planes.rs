//! The planes on the paper's model: λ1 at the Table 1 point agrees with the
//! Lyapunov table within errors, a plane computed point by point or in
//! shards is the same bits, and the quick planes stay tiny.

use std::ops::ControlFlow;

use analysis::{lyapunov_spectrum, Axis, Control, LyapunovOutcome, PlaneGrid, PlanePoint, Shard};
use figures::planes::{for_each_point, row, PLANES};
use figures::settings;
use figures::Quality;
use model::{FuelSlosh, Inputs, Params, Variant};

fn points(grid: &PlaneGrid, range: std::ops::Range<usize>, q: Quality) -> Vec<PlanePoint> {
    let s = settings::planes::settings(q);
    let mut out = Vec::new();
    for_each_point(
        &Inputs::PAPER,
        Variant::DoubleWell,
        grid,
        range,
        &settings::planes::certify(&s),
        &Control::default(),
        |p| {
            out.push(p);
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    out
}

#[test]
fn lambda1_at_table_1_agrees_with_the_lyapunov_table_within_errors() {
    let p = Params::TABLE_1;
    // the Table 1 point on the (F, ω) plane's axes, publication windows
    let grid = PlaneGrid {
        x: Axis::new("f", p.f, p.f, 1).unwrap(),
        y: Axis::new("omega", p.omega, p.omega, 1).unwrap(),
    };
    let pt = points(&grid, 0..1, Quality::Publication)[0];
    let (l, s) = (pt.lambda1().unwrap(), pt.sigma().unwrap());
    assert!(pt.class.is_chaotic(), "{pt:?}");
    // the Lyapunov table's spectrum at Table 1 (its quick windows)
    let sys = FuelSlosh::new(&p, Variant::DoubleWell);
    let opts = settings::lyapunov(Quality::Quick);
    let LyapunovOutcome::Completed(spec) =
        lyapunov_spectrum(&sys, 0.0, Inputs::PAPER.initial.to_array(), &opts).unwrap()
    else {
        panic!("the double-well model stays bounded at Table 1");
    };
    let (lt, st) = (spec.exponents[0], spec.uncertainty[0]);
    let combined = (s * s + st * st).sqrt();
    assert!(
        (l - lt).abs() <= 3.0 * combined,
        "plane λ1 = {l} ± {s}, table λ1 = {lt} ± {st}"
    );
}

#[test]
fn a_plane_in_shards_or_point_by_point_is_the_same_bits() {
    let spec = &PLANES[0];
    let grid = PlaneGrid {
        x: Axis::new(spec.x.0, spec.x.1, spec.x.2, 5).unwrap(),
        y: Axis::new(spec.y.0, spec.y.1, spec.y.2, 3).unwrap(),
    };
    let text = |p: &[PlanePoint]| p.iter().map(|p| row(&grid, p)).collect::<Vec<_>>();
    let whole = text(&points(&grid, 0..grid.len(), Quality::Quick));
    let single: Vec<String> = (0..grid.len())
        .flat_map(|i| text(&points(&grid, i..i + 1, Quality::Quick)))
        .collect();
    assert_eq!(single, whole);
    for n in [3, 7] {
        let merged: Vec<String> = (1..=n)
            .flat_map(|k| {
                let r = Shard::new(k, n).unwrap().range(grid.len());
                text(&points(&grid, r, Quality::Quick))
            })
            .collect();
        assert_eq!(merged, whole, "{n} shards");
    }
}
