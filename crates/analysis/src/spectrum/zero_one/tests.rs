//! The unit tests of the 0-1 test: the blocked sums give the bits of
//! one lag and one frequency at a time, and the two forms agree.

use crate::base::random::SplitMix64;
use crate::spectrum::statistics::{correlation_with_index, median};
use crate::spectrum::zero_one::direct::*;
use crate::spectrum::zero_one::lag_windows::*;
use crate::spectrum::zero_one::statistic::*;

/// The sums one lag at a time, as the test computed them before the
/// lag blocks: the reference for their bits.
fn sums_one_lag_at_a_time(p: &[f64], q: &[f64], n_cut: usize) -> Vec<f64> {
    let n = p.len();
    (1..=n_cut)
        .map(|lag| {
            p[lag..]
                .iter()
                .zip(&p[..n - lag])
                .zip(q[lag..].iter().zip(&q[..n - lag]))
                .map(|((pa, pb), (qa, qb))| (pa - pb).powi(2) + (qa - qb).powi(2))
                .sum::<f64>()
        })
        .collect()
}

#[test]
fn lag_blocks_give_the_bits_of_one_lag_at_a_time() {
    let mut rng = SplitMix64::new(7);
    for (n, n_cut) in [
        (20, 2),
        (40, 15),
        (40, 16),
        (41, 17),
        (200, 20),
        (2000, 200),
        (1001, 500),
    ] {
        // a random walk (chaos-like) and a bounded oscillation
        let mut walk = 0.0;
        let p: Vec<f64> = (0..n)
            .map(|_| {
                walk += rng.next_open01() - 0.5;
                walk
            })
            .collect();
        let q: Vec<f64> = (0..n).map(|j| (j as f64 * 0.7).sin() * 3.0).collect();
        let mut out = vec![f64::NAN; n_cut];
        displacement_sums(&p, &q, &mut out);
        let reference = sums_one_lag_at_a_time(&p, &q, n_cut);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&out), bits(&reference), "n = {n}, n_cut = {n_cut}");
    }
}

/// Series of known character at lengths the planes and the tests use:
/// chaos (logistic map r = 4, a random walk's steps), a period 8, a
/// quasi-periodic signal far from zero mean (as θ in one well), and a
/// constant.
fn series_cases() -> Vec<(String, Vec<f64>)> {
    let logistic = |r: f64, len: usize| {
        let mut x = 0.3;
        (0..len + 1000)
            .map(|_| {
                x = r * x * (1.0 - x);
                x
            })
            .skip(1000)
            .collect::<Vec<_>>()
    };
    let mut rng = SplitMix64::new(3);
    let mut out = Vec::new();
    for len in [20, 41, 160, 333, 640, 1000, 2000] {
        out.push((format!("logistic r = 4, N = {len}"), logistic(4.0, len)));
        out.push((format!("logistic r = 3.55, N = {len}"), logistic(3.55, len)));
        out.push((
            format!("offset torus, N = {len}"),
            (0..len)
                .map(|j| {
                    let j = j as f64;
                    1.3 + 0.1 * (j * 2f64.sqrt()).cos() + 0.05 * (j * 0.37).sin()
                })
                .collect(),
        ));
        out.push((
            format!("noise, N = {len}"),
            (0..len).map(|_| rng.next_open01() - 0.2).collect(),
        ));
        out.push((format!("constant, N = {len}"), vec![0.7; len]));
    }
    out
}

/// The window sums of [`LagWindows::new`] one lag at a time, each
/// recurrence alone (its reference).
fn windows_one_lag_at_a_time(phi: &[f64], mean: f64, n_cut: usize) -> Vec<f64> {
    let n = phi.len();
    let psi: Vec<f64> = phi.iter().map(|v| v - mean).collect();
    let a = |d: usize, k: usize| {
        let (x, y) = (psi[k - d], psi[k]);
        x * y + mean * (x + y)
    };
    let mut w = Vec::new();
    for (d, &t) in lagged_sums(&psi, mean, n_cut).iter().enumerate() {
        let (mut g, mut head, mut tail) = (t, t, 0.0);
        w.push(g);
        for len in 1..n_cut - d {
            tail += a(d, n - len);
            head -= a(d, d + len);
            g = g - tail + head;
            w.push(g);
        }
    }
    w
}

/// The columns of [`LagWindows::new`] one after another, and a check
/// that its padding is zero.
fn lag_windows_column_by_column(phi: &[f64], mean: f64, n_cut: usize) -> Vec<f64> {
    let windows = LagWindows::new(phi, mean, n_cut);
    let columns: Vec<f64> = (0..n_cut)
        .flat_map(|d| windows.column(d).to_vec())
        .collect();
    let nonzero = |v: &[f64]| v.iter().filter(|w| **w != 0.0).count();
    assert_eq!(nonzero(&windows.w), nonzero(&columns), "padding not zero");
    columns
}

#[test]
fn window_sums_four_lags_at_a_time_are_one_lag_at_a_time_bit_for_bit() {
    // n_cut from 2 (a block of two lags alone) through 200, blocks of
    // four full or short
    let opts = ZeroOneOptions::default();
    for (label, phi) in series_cases() {
        for frac in [0.1, 0.25, 0.5] {
            let opts = ZeroOneOptions {
                n_cut_fraction: frac,
                ..opts
            };
            let (n_cut, mean, _) = checked(&phi, &opts).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&lag_windows_column_by_column(&phi, mean, n_cut)),
                bits(&windows_one_lag_at_a_time(&phi, mean, n_cut)),
                "{label}, n_cut = {n_cut}"
            );
        }
    }
}

#[test]
fn blocks_of_frequencies_are_one_frequency_at_a_time_bit_for_bit() {
    // every series case, and frequency counts that fill the blocks of
    // four, leave one short, or are fewer than one block
    for frequencies in [1, 3, 4, 5, 7, 100] {
        let opts = ZeroOneOptions {
            frequencies,
            ..Default::default()
        };
        for (label, phi) in series_cases() {
            let (n_cut, mean, c_values) = checked(&phi, &opts).unwrap();
            let windows = LagWindows::new(&phi, mean, n_cut);
            let (mut cos, mut d) = (vec![0.0; n_cut + 1], vec![0.0; n_cut]);
            let one_at_a_time: Vec<u64> = c_values
                .iter()
                .map(|&c| windows.k_of_c(mean, c, &mut cos, &mut d).to_bits())
                .collect();
            let blocked: Vec<u64> = windows
                .k_values(mean, &c_values)
                .iter()
                .map(|k| k.to_bits())
                .collect();
            assert_eq!(blocked, one_at_a_time, "{label}, {frequencies} frequencies");
        }
    }
}

#[test]
fn lag_windows_give_the_mean_square_displacement_of_the_direct_form() {
    let opts = ZeroOneOptions::default();
    for (label, phi) in series_cases() {
        let (n_cut, mean, c_values) = checked(&phi, &opts).unwrap();
        let n = phi.len();
        let windows = LagWindows::new(&phi, mean, n_cut);
        let (mut p, mut q) = (vec![0.0; n], vec![0.0; n]);
        let mut sums = vec![0.0; n_cut];
        let mut cos = vec![0.0; n_cut + 1];
        let mut d = vec![0.0; n_cut];
        let mut worst = 0.0_f64;
        for &c in &c_values {
            translation(&phi, c, &mut p, &mut q);
            displacement_sums(&p, &q, &mut sums);
            windows.displacement(c, &mut cos, &mut d);
            // relative to the largest M_c(n) of this c: at a lag of
            // whole periods of a periodic series M_c(n) itself can be
            // ~1e-7 of it, and both forms then carry rounding of the
            // size of ε times the scale, not times that value
            let direct: Vec<f64> = (1..=n_cut)
                .map(|lag| sums[lag - 1] / (n - lag) as f64)
                .collect();
            let scale = direct.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for lag in 1..=n_cut {
                let v_osc = mean * mean * (1.0 - (lag as f64 * c).cos()) / (1.0 - c.cos());
                let (m, md) = (d[lag - 1] + v_osc, direct[lag - 1]);
                assert!(
                    (m - md).abs() <= 1e-9 * scale,
                    "{label}, c = {c}, n = {lag}: M {m} vs direct {md} (scale {scale})"
                );
                // and D_c = M_c − V_osc, to 1e-10 of that scale (the
                // worst case measured: 5e-12, a period-8 series at
                // N = 2000: the cosine sums of a periodic series cancel
                // their terms by a factor ~n_cut)
                assert!(
                    (d[lag - 1] - (md - v_osc)).abs() <= 1e-10 * scale,
                    "{label}, c = {c}, n = {lag}: D {} vs direct {}",
                    d[lag - 1],
                    md - v_osc
                );
            }
            worst = worst.max(
                (1..=n_cut)
                    .map(|lag| {
                        let v_osc = mean * mean * (1.0 - (lag as f64 * c).cos()) / (1.0 - c.cos());
                        (d[lag - 1] + v_osc - direct[lag - 1]).abs() / scale.max(1e-300)
                    })
                    .fold(0.0, f64::max),
            );
        }
        eprintln!("{label}: largest |ΔM_c(n)| / max M_c = {worst:.1e}");
    }
}

#[test]
fn lag_windows_give_the_k_of_the_direct_form() {
    let opts = ZeroOneOptions::default();
    for (label, phi) in series_cases() {
        let fast = zero_one_test(&phi, &opts).unwrap();
        let direct = zero_one_test_direct(&phi, &opts).unwrap();
        assert_eq!(fast.c_values, direct.c_values);
        assert_eq!((fast.n, fast.n_cut), (direct.n, direct.n_cut));
        for (i, (a, b)) in fast.k_values.iter().zip(&direct.k_values).enumerate() {
            assert!((a - b).abs() <= 1e-9, "{label}, K_c {i}: {a} vs {b}");
        }
        assert!(
            (fast.k - direct.k).abs() <= 1e-9,
            "{label}: K {} vs {}",
            fast.k,
            direct.k
        );
    }
}

#[test]
fn cos_multiples_are_within_a_few_ulps() {
    let mut out = vec![0.0; 300];
    for c in [0.63, 1.0, 2.0, 2.51] {
        cos_multiples(c, &mut out);
        for (d, &v) in out.iter().enumerate() {
            // both carry the rounding of an argument `k c` (the
            // reference's at `k = d`, the rotation's at the last
            // re-synchronisation): up to d c ε/2 each, plus ~32
            // rotations of a few ulps
            let reference = (d as f64 * c).cos();
            let tol = d as f64 * c * f64::EPSILON + 64.0 * f64::EPSILON;
            assert!(
                (v - reference).abs() <= tol,
                "c = {c}, d = {d}: {v} vs {reference}"
            );
        }
    }
}

#[test]
fn median_of_odd_and_even_counts() {
    assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
    assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
    assert_eq!(median(&[0.7]), 0.7);
}

#[test]
fn correlation_of_a_line_is_one_and_of_a_constant_is_zero() {
    let up: Vec<f64> = (0..10).map(|k| 2.0 * k as f64 + 1.0).collect();
    assert!((correlation_with_index(&up, 20.0) - 1.0).abs() < 1e-14);
    let down: Vec<f64> = up.iter().map(|v| -v).collect();
    assert!((correlation_with_index(&down, 20.0) + 1.0).abs() < 1e-14);
    assert_eq!(correlation_with_index(&[5.0; 10], 5.0), 0.0);
}
