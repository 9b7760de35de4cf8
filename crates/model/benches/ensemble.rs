//! Per-trajectory-step costs of ensemble stepping (SIMD lanes) on the
//! paper's 4-D model, beside the scalar steppers measured the same way.
//!
//! `cargo bench -p fuel-slosh-model --bench ensemble`
//!
//! * `scalar_state_step` — one `Rk4Stepper` step checked by
//!   `EscapeBound::step` (the loop of a plane point).
//! * `scalar_tangent_step` — one `ScalarTangent` step: state + one tangent
//!   vector, escape check, renormalisation every 10 steps amortised.
//! * `ensemble_state_step/L` — one `Ensemble` step of `L` lanes (escape
//!   check of every lane included), per trajectory (target ≤ 5 ns).
//! * `ensemble_tangent_step/L` — one `EnsembleTangent` step of `L` lanes,
//!   per trajectory (target ≤ 10 ns).
//!
//! Each benchmark iteration runs [`BATCH`] consecutive steps (one `run`
//! call for the ensembles, as a plane point is integrated) and reports
//! the time divided by `BATCH × L`: the steady-state cost of one
//! trajectory-step. Every lane is a `double-well` model (bounded at
//! Table 1) with its own forcing amplitude, so no lane escapes.
//!
//! The criterion means move by 50 % on a machine shared with other work;
//! `cargo bench -p fuel-slosh-model --bench lane_timing` measures the same
//! steps as a minimum over repetitions.

use std::hint::black_box;
use std::time::{Duration, Instant};

use analysis::{Ensemble, EnsembleTangent, Rk4Stepper, ScalarTangent, Stepper};
use criterion::{criterion_group, criterion_main, Criterion};
use model::{FuelSloshLanes, InitialState};

mod common;
use common::models;

const BATCH: u64 = 1000;

fn opts() -> analysis::EnsembleOptions {
    common::opts(0.1)
}

/// Benchmark `name`: each iteration is `batch` ([`BATCH`] steps of
/// `trajectories` trajectories), reported per trajectory-step.
fn bench(c: &mut Criterion, name: &str, trajectories: u64, mut batch: impl FnMut()) {
    c.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                batch();
            }
            Duration::from_secs_f64(start.elapsed().as_secs_f64() / (BATCH * trajectories) as f64)
        })
    });
}

fn scalar(c: &mut Criterion) {
    let o = opts();
    let sys = models::<1>()[0];
    let x0 = InitialState::PAPER.to_array();
    let mut st = Rk4Stepper::new(sys, 0.0, x0, o.dt);
    bench(c, "scalar_state_step", 1, || {
        for _ in 0..BATCH {
            o.escape.step(&mut st).expect("double-well stays bounded");
        }
        black_box(st.state());
    });
    let mut tg = ScalarTangent::new(sys, 0.0, x0, [1.0, 0.0, 0.0, 0.0], &o).unwrap();
    bench(c, "scalar_tangent_step", 1, || {
        for _ in 0..BATCH {
            tg.step();
        }
        black_box(tg.vector());
    });
    assert!(tg.escape().is_none());
}

fn lanes<const L: usize>(c: &mut Criterion) {
    let o = opts();
    let x0 = [InitialState::PAPER.to_array(); L];
    let mut e = Ensemble::new(FuelSloshLanes::new(models::<L>()), [0.0; L], x0, &o).unwrap();
    bench(c, &format!("ensemble_state_step/{L}"), L as u64, || {
        e.run(BATCH);
        black_box(e.states());
    });
    assert_eq!(e.active(), L);
    let v0 = [[1.0, 0.0, 0.0, 0.0]; L];
    let mut t =
        EnsembleTangent::new(FuelSloshLanes::new(models::<L>()), [0.0; L], x0, v0, &o).unwrap();
    bench(c, &format!("ensemble_tangent_step/{L}"), L as u64, || {
        t.run(BATCH);
        black_box(t.vectors());
    });
    assert_eq!(t.active(), L);
}

criterion_group!(benches, scalar, lanes::<4>, lanes::<8>);
criterion_main!(benches);
