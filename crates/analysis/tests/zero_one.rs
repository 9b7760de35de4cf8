//! The 0-1 test for chaos (Gottwald & Melbourne 2009, correlation method)
//! on series whose character is known: the logistic map in periodic windows
//! and in chaos, a quasi-periodic signal, and two flows integrated with
//! [`rk4`]: Lorenz (chaos) and the van der Pol limit cycle.
//!
//! Flows: RK4 step 0.01, 100 time units of transient discarded, then
//! `N = 2000` samples of `x` at spacing 0.5 time units (Lorenz: a little
//! under its oscillation period ≈ 0.6–0.8 around a wing; van der Pol μ = 1:
//! period ≈ 6.66, so ≈ 13 samples per cycle). Lorenz sampled ten times more
//! densely (spacing 0.05: the 2000 samples span only 100 time units) gives
//! a much lower `K`, as GM 2009 warn for oversampled flows.

use crate::common;

use common::{Lorenz, VanDerPol, sig};

use analysis::{
    OdeSystem, Rk4Options, ZeroOne, ZeroOneOptions, rk4, zero_one_test, zero_one_test_direct,
};

/// `N = 2000` iterates of the logistic map `x ↦ r x (1 − x)` from 0.3,
/// after 1000 discarded.
fn logistic(r: f64) -> Vec<f64> {
    let mut x = 0.3;
    (0..3000)
        .map(|_| {
            x = r * x * (1.0 - x);
            x
        })
        .skip(1000)
        .collect()
}

/// Component `i` of `N = 2000` samples of a flow at spacing `spacing`,
/// RK4 step 0.01, after `transient` time units.
fn flow_series<S: OdeSystem<M>, const M: usize>(
    sys: &S,
    x0: [f64; M],
    i: usize,
    transient: f64,
    spacing: f64,
) -> Vec<f64> {
    let opts = Rk4Options {
        dt: 0.01,
        duration: transient + 2000.0 * spacing,
        sample_dt: spacing,
        ..Default::default()
    };
    let run = rk4(sys, 0.0, x0, &opts).unwrap();
    assert!(run.outcome.is_completed());
    let skip = run.t.iter().position(|&t| t > transient - 1e-9).unwrap();
    let s: Vec<f64> = run.x[skip..].iter().map(|x| x[i]).collect();
    s[..2000].to_vec()
}

/// The test with default options, rendered: `K`, `N`, `n_cut`, and the
/// quartiles of the `K_c` at 3 significant figures.
fn check_zero_one(series: &[f64]) -> (ZeroOne, String) {
    let r = zero_one_test(series, &ZeroOneOptions::default()).unwrap();
    let mut k = r.k_values.clone();
    k.sort_by(f64::total_cmp);
    let q = |f: f64| sig(k[((k.len() - 1) as f64 * f).round() as usize], 3);
    let text = format!(
        "K = {}  N = {}  n_cut = {}  K_c quartiles [{}, {}, {}]",
        sig(r.k, 3),
        r.n,
        r.n_cut,
        q(0.25),
        q(0.5),
        q(0.75)
    );
    (r, text)
}

/// One line per `(label, series)`, from [`check_zero_one`]; the results
/// are returned for the hard assertions.
fn check_all(cases: &[(&str, Vec<f64>)]) -> (Vec<ZeroOne>, String) {
    let mut out = String::new();
    let mut results = Vec::new();
    for (label, series) in cases {
        let (r, text) = check_zero_one(series);
        out += &format!("{label:<28} {text}\n");
        results.push(r);
    }
    (results, out)
}

/// `cos(n √2) + 0.5 cos(n √3)`, `n = 1..=2000`: two incommensurate
/// frequencies, a quasi-periodic signal.
fn quasi_periodic() -> Vec<f64> {
    (1..=2000)
        .map(|n| {
            let n = f64::from(n);
            (n * 2f64.sqrt()).cos() + 0.5 * (n * 3f64.sqrt()).cos()
        })
        .collect()
}

#[test]
fn logistic_map_periodic_windows_give_zero_and_chaos_gives_one() {
    let cases = [
        ("r = 3.55 (period 8)", logistic(3.55)),
        ("r = 3.83 (period-3 window)", logistic(3.83)),
        ("r = 3.97 (chaos)", logistic(3.97)),
        ("r = 4 (chaos)", logistic(4.0)),
    ];
    let (r, text) = check_all(&cases);
    insta::assert_snapshot!("logistic", text);
    assert!(r[0].k.abs() < 0.1, "{}", r[0].k);
    assert!(r[1].k.abs() < 0.1, "{}", r[1].k);
    assert!(r[2].k > 0.9, "{}", r[2].k);
    assert!(r[3].k > 0.9, "{}", r[3].k);
}

#[test]
fn quasi_periodic_and_flows() {
    let lorenz = |spacing| flow_series(&Lorenz, [1.0, 1.0, 1.0], 0, 100.0, spacing);
    let cases = [
        ("quasi-periodic √2, √3", quasi_periodic()),
        ("Lorenz x, spacing 0.5", lorenz(0.5)),
        ("Lorenz x, spacing 0.05", lorenz(0.05)),
        (
            "van der Pol x, spacing 0.5",
            flow_series(&VanDerPol, [1.0, 0.0], 0, 100.0, 0.5),
        ),
    ];
    let (r, text) = check_all(&cases);
    insta::assert_snapshot!("quasi_periodic_and_flows", text);
    assert!(r[0].k.abs() < 0.1, "quasi-periodic {}", r[0].k);
    assert!(r[1].k > 0.8, "Lorenz {}", r[1].k);
    // oversampled: 2000 samples span only 100 time units, and K drops
    assert!(r[2].k < r[1].k - 0.3, "oversampled Lorenz {}", r[2].k);
    assert!(r[3].k.abs() < 0.1, "van der Pol {}", r[3].k);
}

/// The lag-window form ([`zero_one_test`]) and the direct form of the
/// definition ([`zero_one_test_direct`]) give the same `K_c` and `K` to
/// 1e-9 on every series above, and on their first halves (as a plane's
/// halved window reads them).
#[test]
fn the_lag_window_form_gives_the_k_of_the_direct_form() {
    let lorenz = |spacing| flow_series(&Lorenz, [1.0, 1.0, 1.0], 0, 100.0, spacing);
    let cases = [
        ("logistic r = 3.55", logistic(3.55)),
        ("logistic r = 3.83", logistic(3.83)),
        ("logistic r = 3.97", logistic(3.97)),
        ("logistic r = 4", logistic(4.0)),
        ("quasi-periodic", quasi_periodic()),
        ("Lorenz 0.5", lorenz(0.5)),
        ("Lorenz 0.05", lorenz(0.05)),
        (
            "van der Pol",
            flow_series(&VanDerPol, [1.0, 0.0], 0, 100.0, 0.5),
        ),
    ];
    let opts = ZeroOneOptions::default();
    for (label, series) in &cases {
        for s in [&series[..], &series[..series.len() / 2]] {
            let fast = zero_one_test(s, &opts).unwrap();
            let direct = zero_one_test_direct(s, &opts).unwrap();
            let worst = fast
                .k_values
                .iter()
                .zip(&direct.k_values)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-9,
                "{label}, N = {}: K_c differ by {worst}",
                s.len()
            );
            assert!(
                (fast.k - direct.k).abs() <= 1e-9,
                "{label}, N = {}: K {} vs {}",
                s.len(),
                fast.k,
                direct.k
            );
        }
    }
}

#[test]
fn a_constant_series_gives_zero_at_every_frequency() {
    let r = zero_one_test(&[0.7; 100], &ZeroOneOptions::default()).unwrap();
    assert!(r.k_values.iter().all(|&k| k == 0.0), "{:?}", r.k_values);
    assert_eq!((r.k, r.n, r.n_cut), (0.0, 100, 10));
}

#[test]
fn bad_input_is_rejected_naming_the_option() {
    let ok = logistic(4.0);
    let mut nan = ok.clone();
    nan[7] = f64::NAN;
    let d = ZeroOneOptions::default();
    let pi = std::f64::consts::PI;
    let cases: [(&[f64], ZeroOneOptions, &str); 12] = [
        (&ok[..19], d, "series length"),
        (&[], d, "series length"),
        (&nan, d, "series"),
        (&[f64::INFINITY; 30], d, "series"),
        (
            &ok,
            ZeroOneOptions {
                frequencies: 0,
                ..d
            },
            "frequencies",
        ),
        (
            &ok,
            ZeroOneOptions {
                c_range: (0.0, 1.0),
                ..d
            },
            "c_range",
        ),
        (
            &ok,
            ZeroOneOptions {
                c_range: (1.0, 1.0),
                ..d
            },
            "c_range",
        ),
        (
            &ok,
            ZeroOneOptions {
                c_range: (1.0, pi),
                ..d
            },
            "c_range",
        ),
        (
            &ok,
            ZeroOneOptions {
                c_range: (f64::NAN, 1.0),
                ..d
            },
            "c_range",
        ),
        (
            &ok,
            ZeroOneOptions {
                n_cut_fraction: 0.0,
                ..d
            },
            "n_cut_fraction",
        ),
        (
            &ok,
            ZeroOneOptions {
                n_cut_fraction: 0.6,
                ..d
            },
            "n_cut_fraction",
        ),
        // 20 points · 0.05 = n_cut 1
        (
            &ok[..20],
            ZeroOneOptions {
                n_cut_fraction: 0.05,
                ..d
            },
            "n_cut_fraction",
        ),
    ];
    for (series, opts, name) in cases {
        match zero_one_test(series, &opts) {
            Err(analysis::AnalysisError::InvalidOption { option, .. }) => {
                assert_eq!(option, name, "len {} {opts:?}", series.len());
            }
            other => panic!(
                "len {} {opts:?}: expected `{name}`, got {other:?}",
                series.len()
            ),
        }
    }
    let e = zero_one_test(&nan, &d).unwrap_err().to_string();
    assert!(e.contains("NaN at index 7"), "{e}");
    // the smallest accepted: 20 points, n_cut = 2
    let r = zero_one_test(&ok[..20], &d).unwrap();
    assert_eq!((r.n, r.n_cut), (20, 2));
}

#[test]
fn seeded_and_sized_as_asked() {
    let s = logistic(3.9);
    let opts = ZeroOneOptions {
        frequencies: 10,
        seed: 42,
        ..Default::default()
    };
    let a = zero_one_test(&s, &opts).unwrap();
    let b = zero_one_test(&s, &opts).unwrap();
    let bits = |r: &ZeroOne| -> Vec<u64> {
        let mut v: Vec<u64> = r.k_values.iter().map(|k| k.to_bits()).collect();
        v.extend(r.c_values.iter().map(|c| c.to_bits()));
        v.push(r.k.to_bits());
        v
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!((a.k_values.len(), a.c_values.len()), (10, 10));
    let (lo, hi) = opts.c_range;
    assert!(a.c_values.iter().all(|&c| lo < c && c < hi));
    // an even count: K is the mean of the two middle K_c
    let mut k = a.k_values.clone();
    k.sort_by(f64::total_cmp);
    assert_eq!(a.k, 0.5 * (k[4] + k[5]));
    let other = zero_one_test(&s, &ZeroOneOptions { seed: 43, ..opts }).unwrap();
    assert_ne!(other.c_values, a.c_values);
}
