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

use std::f64::consts::TAU;
use std::hint::black_box;

use analysis::{Jacobian, OdeSystem, StrobeGrid, StrobeOptions, monodromy, strobe_map};
use criterion::{Criterion, criterion_group, criterion_main};

struct Duffing {
    delta: f64,
    alpha: f64,
    beta: f64,
    gamma: f64,
    omega: f64,
}

impl OdeSystem<2> for Duffing {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        self.rhs_at_phase(t, (self.omega * t).sin_cos(), x)
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU / self.omega)
    }
    fn sin_cos_omega(&self) -> Option<f64> {
        Some(self.omega)
    }
    fn rhs_at_phase(&self, _t: f64, (_s, c): (f64, f64), x: &[f64; 2]) -> [f64; 2] {
        let [q, v] = *x;
        [
            v,
            -self.delta * v - self.alpha * q - self.beta * q * q * q + self.gamma * c,
        ]
    }
}

impl Jacobian<2> for Duffing {
    fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        [
            [0.0, 1.0],
            [-self.alpha - 3.0 * self.beta * x[0] * x[0], -self.delta],
        ]
    }
}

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
