//! The cost of one 0-1 test (100 frequencies, `n_cut = N/10`) at the
//! series lengths of a plane point: the lag-window form `zero_one_test`
//! against the direct form of the definition `zero_one_test_direct`.
//!
//! `cargo bench -p chaos-analysis --bench zero_one`
//!
//! * `zero_one/lag_windows/N`, `zero_one/direct/N` — one test on `N`
//!   iterates of the logistic map at r = 4 (the cost does not depend on
//!   the series). `N` = 352: the 4 samples per forcing period of a 500 s
//!   window at ω = 1.1 (88 periods); 640: the same window at ω = 2 (the
//!   plane's largest); 2000: a window of 500 forcing periods.

use std::hint::black_box;

use analysis::{ZeroOneOptions, zero_one_test, zero_one_test_direct};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn logistic(len: usize) -> Vec<f64> {
    let mut x = 0.3;
    (0..len + 1000)
        .map(|_| {
            x = 4.0 * x * (1.0 - x);
            x
        })
        .skip(1000)
        .collect()
}

fn zero_one(c: &mut Criterion) {
    let opts = ZeroOneOptions::default();
    let mut g = c.benchmark_group("zero_one");
    for n in [352, 640, 2000] {
        let s = logistic(n);
        g.bench_with_input(BenchmarkId::new("lag_windows", n), &s, |b, s| {
            b.iter(|| zero_one_test(black_box(s), &opts).unwrap().k)
        });
        g.bench_with_input(BenchmarkId::new("direct", n), &s, |b, s| {
            b.iter(|| zero_one_test_direct(black_box(s), &opts).unwrap().k)
        });
    }
    g.finish();
}

criterion_group!(benches, zero_one);
criterion_main!(benches);
