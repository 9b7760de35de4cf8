//! The cost of a plane point on the paper's model (`double-well`), with
//! the publication settings of the `planes` figure (transient 300 s,
//! window 300 s, h = T/⌈T/0.01⌉, λ1 with 10 batches, the 0-1 test where
//! the section has no period).
//!
//! `cargo bench -p fuel-slosh-model --bench plane`
//!
//! * `plane_point_lanes` — [`LANES`] points of one row (F = 0.40 … 0.47
//!   at ω = 1.1) through `Plane::points` on [`LANES`] lanes (the planes'
//!   width), per point.
//! * `plane_point_scalar` — the same points by `classified_orbit` (the
//!   scalar engine), per point.

use std::hint::black_box;
use std::time::{Duration, Instant};

use analysis::{
    classified_orbit, Axis, ClassifyOptions, Control, EscapeBound, OrbitOptions, Plane, PlaneGrid,
    PlaneOptions, LANES,
};
use criterion::{criterion_group, criterion_main, Criterion};
use model::{FuelSlosh, FuelSloshLanes, InitialState, Params, Variant, ESCAPE_RADIUS};

fn opts() -> ClassifyOptions {
    ClassifyOptions {
        orbit: OrbitOptions {
            dt: 0.01,
            transient: 300.0,
            record: 300.0,
            escape: EscapeBound::new(ESCAPE_RADIUS),
            ..Default::default()
        },
        align: 50.0,
        samples_per_period: 4,
        keep_section: false,
        ..Default::default()
    }
}

fn make(f: f64, omega: f64) -> FuelSlosh {
    let p = Params {
        f,
        omega,
        ..Params::default()
    };
    FuelSlosh::new(&p, Variant::DoubleWell)
}

fn grid() -> PlaneGrid {
    PlaneGrid {
        x: Axis::new("f", 0.40, 0.40 + 0.01 * (LANES - 1) as f64, LANES).unwrap(),
        y: Axis::new("omega", 1.1, 1.1, 1).unwrap(),
    }
}

fn bench(c: &mut Criterion) {
    let o = opts();
    let g = grid();
    let x0 = InitialState::PAPER.to_array();
    let mut group = c.benchmark_group("plane");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    group.bench_function("plane_point_lanes", |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                let start = PlaneOptions {
                    t0: 0.0,
                    x0,
                    certify: analysis::CertifyOptions {
                        classify: o,
                        ..Default::default()
                    },
                };
                let p = Plane::new(&g, make)
                    .with_lanes(FuelSloshLanes::<LANES>::new)
                    .points(0..LANES, &start, &Control::default())
                    .unwrap();
                black_box(p);
            }
            start.elapsed() / LANES as u32
        })
    });
    group.bench_function("plane_point_scalar", |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                for i in 0..LANES {
                    let (f, w) = g.values(i);
                    black_box(classified_orbit(&make(f, w), 0.0, x0, &o).unwrap());
                }
            }
            start.elapsed() / LANES as u32
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
