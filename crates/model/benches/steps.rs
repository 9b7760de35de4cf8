//! Per-step costs of the integrators on the paper's 4-D model.
//!
//! `cargo bench -p fuel-slosh-model --bench steps`
//!
//! * `state_rk4_step` — one RK4 step of the state only (target ≤ 20 ns).
//! * `tangent_dopri5_step` — one DOPRI5 step (attempt) of the state and
//!   four tangent vectors at rtol = atol = 1e-10, re-orthonormalised every
//!   0.1 s as in the Lyapunov spectrum: the cost behind the DOPRI5 rungs of
//!   the convergence tables (about 690 ns before the stage sums were
//!   unrolled, 300 ns after, on the 2-core workplace VM, 2026-12-17).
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

use analysis::{Dopri5TangentStepper, Dopri5Tolerances, Rk4Stepper, Stepper, Variational};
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

fn tangent_dopri5_step(c: &mut Criterion) {
    let p = Params::default();
    let sys = FuelSlosh::new(&p, Variant::DoubleWell);
    let tol = Dopri5Tolerances {
        rtol: 1e-10,
        atol: 1e-10,
        ..Default::default()
    };
    let mut id = [[0.0; 4]; 4];
    for (i, row) in id.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let x0 = InitialState::PAPER.to_array();
    let mut st = Dopri5TangentStepper::<_, 4, 4>::new(Variational(sys), 0.0, x0, id, 4, tol);
    let mut next = 0.1;
    c.bench_function("tangent_dopri5_step", |b| {
        b.iter_custom(|iters| {
            let before = st.attempts();
            let start = Instant::now();
            for _ in 0..iters * BATCH / 8 {
                st.stop_at(next);
                while st.t() < next {
                    st.step().expect("bounded");
                }
                black_box(st.reorthonormalise());
                next += 0.1;
            }
            let attempts = (st.attempts() - before).max(1);
            // per attempt, scaled to `iters` iterations
            Duration::from_secs_f64(start.elapsed().as_secs_f64() * iters as f64 / attempts as f64)
        })
    });
}

criterion_group!(benches, state_rk4_step, tangent_dopri5_step);
criterion_main!(benches);
