//! Per-step costs of the integrators on the paper's 4-D model.
//!
//! `cargo bench -p fuel-slosh-model --bench steps`
//!
//! * `state_rk4_step` — one RK4 step of the state only (target ≤ 20 ns).
//!
//! Each benchmark iteration runs a batch of [`BATCH`] consecutive steps and
//! reports the time divided by the batch, i.e. the steady-state cost of one
//! step inside an integration loop (as in a sweep), without the harness's
//! per-iteration call overhead.
//!
//! The `double-well` variant is used because it stays bounded at Table 1
//! (the printed model escapes after ~8.5 time units); every variant costs
//! the same arithmetic.

use std::hint::black_box;
use std::time::{Duration, Instant};

use analysis::{Rk4Stepper, Stepper};
use criterion::{criterion_group, criterion_main, Criterion};
use model::{FuelSlosh, InitialState, Params, Variant};

const BATCH: u64 = 1000;

fn state_rk4_step(c: &mut Criterion) {
    let p = Params::default();
    let sys = FuelSlosh::new(&p, Variant::DoubleWell);
    let mut st = Rk4Stepper::new(sys, 0.0, InitialState::PAPER.to_array(), 0.01);
    c.bench_function("state_rk4_step", |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                for _ in 0..BATCH {
                    st.advance();
                }
                black_box(st.state());
            }
            Duration::from_secs_f64(start.elapsed().as_secs_f64() / BATCH as f64)
        })
    });
}

criterion_group!(benches, state_rk4_step);
criterion_main!(benches);
