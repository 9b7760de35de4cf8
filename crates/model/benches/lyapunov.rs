//! Per-step cost of the Lyapunov-spectrum engine on the paper's 4-D model.
//!
//! `cargo bench -p fuel-slosh-model --bench lyapunov`
//!
//! * `tangent_rk4_step` — one RK4 step of the state and 4 tangent vectors,
//!   with the escape check of every step and one modified Gram–Schmidt
//!   re-orthonormalisation every 10 steps, amortised (target ≤ 40 ns).
//!
//! Each benchmark iteration runs [`BATCH`] intervals of 10 steps through
//! [`TangentStepper::run_interval`] — exactly the loop of
//! `analysis::lyapunov_spectrum` — folds the growth factors into a product
//! as the driver does, and reports the time divided by the number of steps.
//!
//! The `double-well` variant is used because it stays bounded at Table 1
//! (the printed model escapes after ~8.5 time units); every variant costs
//! the same arithmetic.

use std::hint::black_box;
use std::time::{Duration, Instant};

use analysis::{EscapeBound, Stepper, TangentStepper};
use criterion::{criterion_group, criterion_main, Criterion};
use model::{FuelSlosh, InitialState, Params, Variant, ESCAPE_RADIUS};

/// Intervals per benchmark iteration.
const BATCH: u64 = 100;
/// Steps per re-orthonormalisation.
const STEPS: u64 = 10;

fn tangent_rk4_step(c: &mut Criterion) {
    let p = Params::default();
    let sys = FuelSlosh::new(&p, Variant::DoubleWell);
    let identity = std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))));
    let mut st = TangentStepper::<_, 4, 4>::variational(
        sys,
        0.0,
        InitialState::PAPER.to_array(),
        0.01,
        identity,
        4,
    );
    let bound = EscapeBound::new(ESCAPE_RADIUS);
    let mut prod = [1.0f64; 4];
    c.bench_function("tangent_rk4_step", |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                for _ in 0..BATCH {
                    let r = st
                        .run_interval(STEPS, &bound)
                        .expect("double-well stays bounded");
                    for j in 0..4 {
                        prod[j] *= r[j];
                    }
                }
                // keep the product finite, as the driver's fold does
                for p in prod.iter_mut() {
                    *p = black_box(p.ln()).exp().clamp(1e-100, 1e100);
                }
            }
            black_box(st.state());
            Duration::from_secs_f64(start.elapsed().as_secs_f64() / (BATCH * STEPS) as f64)
        })
    });
}

criterion_group!(benches, tangent_rk4_step);
criterion_main!(benches);
