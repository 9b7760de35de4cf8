//! Ensemble stepping against the scalar steppers on the paper's model, as
//! the **minimum** over repetitions: a number that stays put on a machine
//! shared with other work, where the criterion means of
//! `cargo bench -p fuel-slosh-model --bench ensemble` move by 50 %.
//!
//! `cargo bench -p fuel-slosh-model --bench lane_timing [-- L]`
//!
//! (a bench target without criterion's harness, so that `cargo test`
//! does not build it, as it would an example)
//!
//! Prints ns per trajectory-step (escape check included) for the scalar
//! steppers and for `L` = 2, 4, 8, 16 (or only the given `L` of 4 or 8).
//! `RENORM=<time>` sets the renormalisation interval of the tangent
//! vector (default 0.1, as `classified_orbit`).

use std::hint::black_box;
use std::time::Instant;

use analysis::{Ensemble, EnsembleOptions, EnsembleTangent, Rk4Stepper, ScalarTangent, Stepper};
use model::{FuelSloshLanes, InitialState};

mod common;
use common::models;

/// Steps per repetition.
const STEPS: u64 = 20_000;
/// Repetitions; the fastest is reported.
const REPS: usize = 40;

fn opts() -> EnsembleOptions {
    let renorm = std::env::var("RENORM")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.1);
    common::opts(renorm)
}

fn best(name: &str, trajectories: u64, mut run: impl FnMut()) {
    let mut t = f64::INFINITY;
    for _ in 0..REPS {
        let start = Instant::now();
        run();
        t = t.min(start.elapsed().as_secs_f64());
    }
    let ns = t * 1e9 / (STEPS * trajectories) as f64;
    println!("{name:24} {ns:6.2} ns per trajectory-step");
}

fn lanes<const L: usize>() {
    let o = opts();
    let x0 = [InitialState::PAPER.to_array(); L];
    let mut e =
        Ensemble::new(FuelSloshLanes::new(models::<L>()), [0.0; L], x0, &o).expect("valid options");
    best(&format!("ensemble state, L = {L}"), L as u64, || {
        e.run(STEPS);
        black_box(e.states());
    });
    let v0 = [[1.0, 0.0, 0.0, 0.0]; L];
    let mut t = EnsembleTangent::new(FuelSloshLanes::new(models::<L>()), [0.0; L], x0, v0, &o)
        .expect("valid options");
    best(&format!("ensemble tangent, L = {L}"), L as u64, || {
        t.run(STEPS);
        black_box(t.vectors());
    });
    assert_eq!(e.active() + t.active(), 2 * L, "no lane escapes");
}

fn main() {
    // `cargo bench` adds `--bench` (and passes what follows `--`)
    let lanes_asked = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    match lanes_asked.as_deref() {
        Some("4") => return lanes::<4>(),
        Some("8") => return lanes::<8>(),
        _ => {}
    }
    let o = opts();
    let sys = models::<1>()[0];
    let x0 = InitialState::PAPER.to_array();
    let mut st = Rk4Stepper::new(sys, 0.0, x0, o.dt);
    best("scalar state", 1, || {
        for _ in 0..STEPS {
            o.escape.step(&mut st).expect("double-well stays bounded");
        }
        black_box(st.state());
    });
    let mut tg = ScalarTangent::new(sys, 0.0, x0, [1.0, 0.0, 0.0, 0.0], &o).expect("valid options");
    best("scalar tangent", 1, || {
        for _ in 0..STEPS {
            tg.step();
        }
        black_box(tg.vector());
    });
    lanes::<2>();
    lanes::<4>();
    lanes::<8>();
    lanes::<16>();
}
