//! The orbit-diagram workload on the paper's 4-D model.
//!
//! `cargo bench -p fuel-slosh-model --bench orbit_diagram`
//!
//! * `orbit_record_step` — cost of one step of the recording loop (RK4 step,
//!   escape check, maximum detection and refinement, stroboscopic
//!   sampling), from a run with no transient divided by its step count;
//!   compare `state_rk4_step` in the `steps` bench.
//! * `orbit_one_value` — one parameter value of a publication-resolution
//!   Figure 8 sweep: transient 1000 + recording 300 time units at h ≈ 0.01
//!   (≈ 1.3·10⁵ steps), maxima and label included.
//!
//! * `classified_record_step` — the same recording loop with one tangent
//!   vector (λ1, renormalised every 0.1) and the 0-1 samples: the per-step
//!   cost of the classification Figure 8 now carries (the 0-1 test itself,
//!   once per run, included).
//! * `classified_one_value` — `orbit_one_value` classified as Figure 8
//!   does: the tangent vector over the last 50 time units of the transient
//!   and the recording window.
//!
//! The `double-well` variant is used because it stays bounded at Table 1
//! (chaotic there, so the maxima refinement runs at its usual rate).

use std::hint::black_box;
use std::time::{Duration, Instant};

use analysis::{classified_orbit, orbit, orbit_grid, ClassifyOptions, EscapeBound, OrbitOptions};
use criterion::{criterion_group, criterion_main, Criterion};
use model::{FuelSlosh, InitialState, Params, Variant, ESCAPE_RADIUS};

fn workload() -> (FuelSlosh, [f64; 4]) {
    let p = Params::default();
    (
        FuelSlosh::new(&p, Variant::DoubleWell),
        InitialState::PAPER.to_array(),
    )
}

fn orbit_record_step(c: &mut Criterion) {
    let (sys, x0) = workload();
    let opts = OrbitOptions {
        transient: 0.0,
        record: 100.0,
        escape: EscapeBound::new(ESCAPE_RADIUS),
        ..Default::default()
    };
    let steps = orbit_grid(&sys, &opts).unwrap().record_steps;
    c.bench_function("orbit_record_step", |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                black_box(orbit(&sys, 0.0, black_box(x0), &opts).unwrap());
            }
            Duration::from_secs_f64(start.elapsed().as_secs_f64() / steps as f64)
        })
    });
}

fn orbit_one_value(c: &mut Criterion) {
    let (sys, x0) = workload();
    let opts = OrbitOptions {
        escape: EscapeBound::new(ESCAPE_RADIUS),
        ..Default::default()
    };
    let mut group = c.benchmark_group("orbit");
    group.sample_size(20);
    group.bench_function("orbit_one_value", |b| {
        b.iter(|| black_box(orbit(&sys, 0.0, black_box(x0), &opts).unwrap()))
    });
    group.finish();
}

fn classified_record_step(c: &mut Criterion) {
    let (sys, x0) = workload();
    let opts = ClassifyOptions {
        orbit: OrbitOptions {
            transient: 0.0,
            record: 100.0,
            escape: EscapeBound::new(ESCAPE_RADIUS),
            ..Default::default()
        },
        align: 0.0,
        ..Default::default()
    };
    let steps = orbit_grid(&sys, &opts.orbit).unwrap().record_steps;
    c.bench_function("classified_record_step", |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                black_box(classified_orbit(&sys, 0.0, black_box(x0), &opts).unwrap());
            }
            Duration::from_secs_f64(start.elapsed().as_secs_f64() / steps as f64)
        })
    });
}

fn classified_one_value(c: &mut Criterion) {
    let (sys, x0) = workload();
    let opts = ClassifyOptions {
        orbit: OrbitOptions {
            escape: EscapeBound::new(ESCAPE_RADIUS),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut group = c.benchmark_group("orbit");
    group.sample_size(20);
    group.bench_function("classified_one_value", |b| {
        b.iter(|| black_box(classified_orbit(&sys, 0.0, black_box(x0), &opts).unwrap()))
    });
    group.finish();
}

criterion_group!(
    benches,
    orbit_record_step,
    orbit_one_value,
    classified_record_step,
    classified_one_value
);
criterion_main!(benches);
