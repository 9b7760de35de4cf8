//! What certification adds to one classified run, at the planes' settings
//! (300 s transient, 300 s window, dt = 0.01), on the forced two-well
//! Duffing oscillator `x'' + δx' − x + x³ = γ cos ωt`.
//!
//! `cargo bench -p chaos-analysis --bench certify`
//!
//! * `classified/period1`, `certified/period1` — δ = 0.3, γ = 0.2, ω = 1.2:
//!   a period-1 orbit (Newton on one period from the latest section point).
//! * `classified/chaos`, `certified/chaos` — δ = 0.25, γ = 0.4, ω = 1:
//!   chaos (periods proposed, Newton tried and failing, no torus test).

use std::hint::black_box;

use analysis::{CertifyOptions, ClassifyOptions, OrbitOptions, certified_orbit, classified_orbit};
use criterion::{Criterion, criterion_group, criterion_main};

// the tests' forced systems (the Duffing oscillator with its fast path)
#[path = "../tests/forced/mod.rs"]
mod forced;
use forced::Duffing;

fn options() -> CertifyOptions {
    CertifyOptions {
        classify: ClassifyOptions {
            orbit: OrbitOptions {
                transient: 300.0,
                record: 300.0,
                ..Default::default()
            },
            ..Default::default()
        },
        ..Default::default()
    }
}

fn certify(c: &mut Criterion) {
    let opts = options();
    for (name, sys) in [
        (
            "period1",
            Duffing {
                delta: 0.3,
                alpha: -1.0,
                beta: 1.0,
                gamma: 0.2,
                omega: 1.2,
            },
        ),
        (
            "chaos",
            Duffing {
                delta: 0.25,
                alpha: -1.0,
                beta: 1.0,
                gamma: 0.4,
                omega: 1.0,
            },
        ),
    ] {
        c.bench_function(&format!("classified/{name}"), |b| {
            b.iter(|| classified_orbit(black_box(&sys), 0.0, [1.0, 0.0], &opts.classify).unwrap())
        });
        c.bench_function(&format!("certified/{name}"), |b| {
            b.iter(|| certified_orbit(black_box(&sys), 0.0, [1.0, 0.0], &opts).unwrap())
        });
    }
}

criterion_group!(benches, certify);
criterion_main!(benches);
