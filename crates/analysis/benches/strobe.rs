//! The cost of one stroboscopic map with its monodromy matrix, the unit of
//! work of Newton shooting and continuation, on a forced Duffing
//! oscillator `x'' + 0.3x' − x + x³ = 0.2 cos 1.2t` (524 RK4 steps of
//! h ≈ 0.01 per period).
//!
//! `cargo bench -p chaos-analysis --bench strobe`
//!
//! * `period_map_with_monodromy` — `monodromy(sys, grid, x, 1)`: the state,
//!   the 2 × 2 variational matrix and the divergence integral.
//! * `period_map_state_only` — `strobe_map(sys, grid, x, 1)`, for scale.

use std::hint::black_box;

use analysis::{StrobeGrid, StrobeOptions, monodromy, strobe_map};
use criterion::{Criterion, criterion_group, criterion_main};

// the tests' forced systems (the Duffing oscillator with its fast path)
#[path = "../tests/forced/mod.rs"]
mod forced;
use forced::Duffing;

fn period_map(c: &mut Criterion) {
    let sys = Duffing {
        delta: 0.3,
        alpha: -1.0,
        beta: 1.0,
        gamma: 0.2,
        omega: 1.2,
    };
    let grid = StrobeGrid::new(&sys, &StrobeOptions::default()).unwrap();
    let x = [0.5683889646797948, 0.4127265977520008];
    c.bench_function("period_map_with_monodromy", |b| {
        b.iter(|| monodromy(black_box(&sys), &grid, black_box(x), 1).unwrap())
    });
    c.bench_function("period_map_state_only", |b| {
        b.iter(|| strobe_map(black_box(&sys), &grid, black_box(x), 1).unwrap())
    });
}

criterion_group!(benches, period_map);
criterion_main!(benches);
