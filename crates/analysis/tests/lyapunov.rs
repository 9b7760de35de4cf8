//! Lyapunov-spectrum validation: problems with exactly known exponents,
//! published reference spectra (Lorenz; the forced two-well Duffing), the
//! re-orthonormalisation against faer's QR, the autonomous extension's zero,
//! and bitwise thread-count independence of a parameter sweep.
//!
//! Runtime: well under a second in the test profile (opt-level 3).

use crate::common;
use common::{BlowUp, Decay};

use analysis::{
    Control, EscapeBound, EscapeReason, InitialBasis, Jacobian, LyapunovOptions, LyapunovOutcome,
    LyapunovSpectrum, OdeSystem, TangentIntegrator, TimeDerivative, kaplan_yorke_dimension,
    lyapunov_spectrum, lyapunov_spectrum_extended, qr_mgs, sweep,
};

fn completed<const N: usize>(o: LyapunovOutcome<N>) -> LyapunovSpectrum<N> {
    match o {
        LyapunovOutcome::Completed(s) => s,
        other => panic!("expected a completed run, got {other:?}"),
    }
}

/// Exponents with uncertainties at fixed significant figures, for messages
/// and snapshots.
fn render<const N: usize>(s: &LyapunovSpectrum<N>) -> String {
    s.exponents
        .iter()
        .zip(&s.uncertainty)
        .map(|(l, u)| format!("{l:+.6e} ± {u:.1e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

// --- linear systems: exact answers ------------------------------------------

/// `ẋ = A x` with `A` upper block-triangular and non-normal: eigenvalues
/// −0.1 and −0.7 ± 1.5i, so the exponents are (−0.1, −0.7, −0.7).
struct Linear;

const A: [[f64; 3]; 3] = [[-0.1, 5.0, 1.0], [0.0, -0.7, 1.5], [0.0, -1.5, -0.7]];

impl OdeSystem<3> for Linear {
    fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| (0..3).map(|j| A[i][j] * x[j]).sum())
    }
}
impl Jacobian<3> for Linear {
    fn jacobian(&self, _t: f64, _x: &[f64; 3]) -> [[f64; 3]; 3] {
        A
    }
}

/// `ln|R(h a)| / h` for the RK4 stability function
/// `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`: the exact exponent of the RK4 map
/// of `ẋ = a x` (complex `a = (re, im)`).
fn rk4_exponent(re: f64, im: f64, h: f64) -> f64 {
    let (zr, zi) = (re * h, im * h);
    let mul = |(a, b): (f64, f64), (c, d): (f64, f64)| (a * c - b * d, a * d + b * c);
    let z = (zr, zi);
    let z2 = mul(z, z);
    let z3 = mul(z2, z);
    let z4 = mul(z3, z);
    let r = (
        1.0 + z.0 + z2.0 / 2.0 + z3.0 / 6.0 + z4.0 / 24.0,
        z.1 + z2.1 / 2.0 + z3.1 / 6.0 + z4.1 / 24.0,
    );
    (r.0 * r.0 + r.1 * r.1).sqrt().ln() / h
}

#[test]
fn linear_system_has_exactly_the_rk4_exponents_of_its_eigenvalues() {
    let opts = LyapunovOptions {
        transient: 100.0,
        averaging: 2000.0,
        ..Default::default()
    };
    let s = completed(lyapunov_spectrum(&Linear, 0.0, [1.0, -1.0, 0.5], &opts).unwrap());
    let h = opts.dt;
    let l1 = rk4_exponent(-0.1, 0.0, h);
    let l23 = rk4_exponent(-0.7, 1.5, h);
    // the RK4 map's exponents differ from the eigenvalues by O(h⁴ a⁵)
    assert!((l1 + 0.1).abs() < 1e-9 && (l23 + 0.7).abs() < 1e-8);
    // λ1 is separated by a gap of 0.6: after the transient it is exact to
    // rounding; the pair's sum is exact (a 2-volume), each member carries
    // the O(1/T) wobble of the rotating plane.
    let e = &s.exponents;
    assert!((e[0] - l1).abs() < 1e-12, "{}", render(&s));
    assert!((e[1] + e[2] - 2.0 * l23).abs() < 1e-11, "{}", render(&s));
    assert!(
        (e[1] - l23).abs() < 1e-3 && (e[2] - l23).abs() < 1e-3,
        "{}",
        render(&s)
    );
    // Liouville: Σλ = tr A up to the RK4 error of the determinant
    let smd = s.sum_minus_divergence.unwrap();
    assert!(
        (s.divergence + 1.5).abs() < 1e-14 && smd.abs() < 1e-8,
        "{smd}"
    );
    // the first exponent does not fluctuate at all between batches
    assert!(s.uncertainty[0] < 1e-12);
}

/// `ẋ = diag(a) x`: every exponent is exact from the first interval on.
struct Diagonal([f64; 4]);

impl OdeSystem<4> for Diagonal {
    fn rhs(&self, _t: f64, x: &[f64; 4]) -> [f64; 4] {
        std::array::from_fn(|i| self.0[i] * x[i])
    }
}
impl Jacobian<4> for Diagonal {
    fn jacobian(&self, _t: f64, _x: &[f64; 4]) -> [[f64; 4]; 4] {
        std::array::from_fn(|i| std::array::from_fn(|j| if i == j { self.0[i] } else { 0.0 }))
    }
}

#[test]
fn diagonal_system_exponents_are_exact_in_any_basis_order() {
    let a = [-0.05, -0.3, -1.0, -2.5];
    let opts = LyapunovOptions {
        transient: 50.0,
        averaging: 200.0,
        basis: InitialBasis::Identity,
        ..Default::default()
    };
    let s = completed(lyapunov_spectrum(&Diagonal(a), 0.0, [1.0; 4], &opts).unwrap());
    for (j, &aj) in a.iter().enumerate() {
        let exact = rk4_exponent(aj, 0.0, opts.dt);
        assert!(
            (s.exponents[j] - exact).abs() < 1e-12,
            "{j}: {}",
            render(&s)
        );
    }
    // the convergence history of an exact problem is flat
    assert_eq!(s.history.len(), 100);
    let last = &s.history.last().unwrap().exponents;
    assert!((last[3] - s.exponents[3]).abs() < 1e-12);
    // k = 2: the two largest only; no sum check without the full spectrum
    let two = completed(
        lyapunov_spectrum(
            &Diagonal(a),
            0.0,
            [1.0; 4],
            &LyapunovOptions { k: Some(2), ..opts },
        )
        .unwrap(),
    );
    assert_eq!(two.exponents.len(), 2);
    assert!(two.sum_minus_divergence.is_none());
    assert!((two.exponents[1] - s.exponents[1]).abs() < 1e-13);
}

// --- Lorenz -------------------------------------------------------------------

struct Lorenz;

impl OdeSystem<3> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
        let [x, y, z] = *x;
        [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z]
    }
}
impl Jacobian<3> for Lorenz {
    fn jacobian(&self, _t: f64, x: &[f64; 3]) -> [[f64; 3]; 3] {
        let [x, y, z] = *x;
        [[-10.0, 10.0, 0.0], [28.0 - z, -1.0, -x], [y, x, -8.0 / 3.0]]
    }
}

#[test]
fn lorenz_spectrum_matches_the_published_values() {
    // Published: (0.9056, 0, −14.5723) (Sprott, *Chaos and Time-Series
    // Analysis*, 2003, Table A.1 / Viswanath 1998 for λ1).
    let opts = LyapunovOptions {
        averaging: 10_000.0,
        ..Default::default()
    };
    let s = completed(lyapunov_spectrum(&Lorenz, 0.0, [1.0, 1.0, 1.0], &opts).unwrap());
    let e = &s.exponents;
    assert!((e[0] / 0.9056 - 1.0).abs() < 0.02, "{}", render(&s));
    assert!(e[1].abs() < 0.01, "{}", render(&s));
    assert!((e[2] / -14.5723 - 1.0).abs() < 0.02, "{}", render(&s));
    // the reference lies within a few standard errors (batch means)
    assert!(
        (e[0] - 0.9056).abs() < 5.0 * s.uncertainty[0] + 0.002,
        "{}",
        render(&s)
    );
    // divergence −σ − 1 − β; the sum check is limited by the RK4 error
    assert!((s.divergence + 10.0 + 1.0 + 8.0 / 3.0).abs() < 1e-9);
    assert!(s.sum_minus_divergence.unwrap().abs() < 1e-3);
    let d = kaplan_yorke_dimension(e).unwrap();
    assert!((d - 2.062).abs() < 0.005, "D_KY = {d}");
}

// --- forced two-well Duffing ------------------------------------------------

/// `ẍ + 0.25 ẋ − x + x³ = F sin t`, declaring its harmonic forcing so the
/// fast path is exercised.
#[derive(Clone, Copy)]
struct Duffing {
    f: f64,
}

impl Duffing {
    fn field(&self, x: &[f64; 2], sin_t: f64) -> [f64; 2] {
        [x[1], -0.25 * x[1] + x[0] - x[0].powi(3) + self.f * sin_t]
    }
}

impl OdeSystem<2> for Duffing {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        self.field(x, t.sin())
    }
    fn sin_cos_omega(&self) -> Option<f64> {
        Some(1.0)
    }
    fn rhs_at_phase(&self, _t: f64, sc: (f64, f64), x: &[f64; 2]) -> [f64; 2] {
        self.field(x, sc.0)
    }
}
impl Jacobian<2> for Duffing {
    fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0, 1.0], [1.0 - 3.0 * x[0] * x[0], -0.25]]
    }
}
impl TimeDerivative<2> for Duffing {
    fn time_derivative(&self, t: f64, _x: &[f64; 2]) -> [f64; 2] {
        [0.0, self.f * t.cos()]
    }
}

const DUFFING_OPTS: LyapunovOptions = LyapunovOptions {
    dt: 0.01,
    reorth_interval: 0.1,
    transient: 100.0,
    averaging: 20_000.0,
    k: None,
    basis: InitialBasis::Random { seed: 1 },
    batches: 10,
    history_points: 100,
    escape: EscapeBound { max_norm: 1e6 },
    integrator: TangentIntegrator::Rk4,
    target: None,
};

#[test]
fn forced_duffing_largest_exponent_matches_the_reference() {
    let sys = Duffing { f: 0.4 };
    let s = completed(lyapunov_spectrum(&sys, 0.0, [0.1, 0.0], &DUFFING_OPTS).unwrap());
    assert!(
        (s.exponents[0] / 0.157 - 1.0).abs() < 0.05,
        "{}",
        render(&s)
    );
    // 2-D forced: the two exponents sum to the (constant) divergence −0.25
    assert!((s.divergence + 0.25).abs() < 1e-14);
    assert!(s.sum_minus_divergence.unwrap().abs() < 1e-8);
    assert!(s.uncertainty[0] < 0.01, "{}", render(&s));
}

#[test]
fn autonomous_extension_adds_an_exact_zero_in_its_rank_not_last() {
    let sys = Duffing { f: 0.4 };
    let plain = completed(lyapunov_spectrum(&sys, 0.0, [0.1, 0.0], &DUFFING_OPTS).unwrap());
    let ext = completed(
        lyapunov_spectrum_extended::<_, 2, 3>(&sys, 0.0, [0.1, 0.0], &DUFFING_OPTS).unwrap(),
    );
    let (p, e) = (&plain.exponents, &ext.exponents);
    // random start: Gram–Schmidt ranks the phase exponent second
    assert!(e[1].abs() < 1e-4, "{}", render(&ext));
    assert!(
        e[1].abs() < 10.0 * ext.uncertainty[1] + 1e-6,
        "{}",
        render(&ext)
    );
    // the other two are the forced system's own exponents (same trajectory)
    assert!((e[0] - p[0]).abs() < 1e-9 && (e[2] - p[1]).abs() < 1e-4);
    // the phase direction adds nothing to the divergence
    assert!(ext.sum_minus_divergence.unwrap().abs() < 1e-8);

    // from the identity basis the zero sits last by construction, exactly
    let id = completed(
        lyapunov_spectrum_extended::<_, 2, 3>(
            &sys,
            0.0,
            [0.1, 0.0],
            &LyapunovOptions {
                basis: InitialBasis::Identity,
                averaging: 1000.0,
                ..DUFFING_OPTS
            },
        )
        .unwrap(),
    );
    assert_eq!(id.exponents[2], 0.0, "{}", render(&id));
}

// --- the QR against faer ------------------------------------------------------

#[test]
fn modified_gram_schmidt_matches_faer_householder_qr() {
    use faer::Mat;
    // a fixed, moderately conditioned 5 x 4 matrix and a 4 x 4 one
    let a5: [[f64; 4]; 5] = [
        [0.8, -1.2, 0.3, 2.0],
        [1.5, 0.4, -0.7, 0.1],
        [-0.2, 2.2, 1.1, -0.5],
        [0.9, 0.0, -1.8, 0.6],
        [0.3, -0.6, 0.5, 1.4],
    ];
    let (q, r) = qr_mgs(&a5).unwrap();
    let m = Mat::<f64>::from_fn(5, 4, |i, j| a5[i][j]);
    let qr = m.qr();
    let (fq, fr) = (qr.compute_thin_Q(), qr.thin_R());
    for j in 0..4 {
        // Householder R may have negative diagonal entries: compare up to sign
        let sign = fr[(j, j)].signum();
        assert!((r[j][j] - fr[(j, j)].abs()).abs() < 1e-13, "R[{j}][{j}]");
        for i in 0..5 {
            assert!((q[i][j] - sign * fq[(i, j)]).abs() < 1e-13, "Q[{i}][{j}]");
        }
        for l in j..4 {
            assert!((r[j][l] - sign * fr[(j, l)]).abs() < 1e-13, "R[{j}][{l}]");
        }
    }
    // the hot-loop variant (in place, diagonal only) agrees
    let a4: [[f64; 4]; 4] = std::array::from_fn(|i| a5[i]);
    let mut b = a4;
    let d = analysis::orthonormalise_columns(&mut b, 4);
    let fr4 = Mat::<f64>::from_fn(4, 4, |i, j| a4[i][j]).qr();
    for (j, dj) in d.iter().enumerate() {
        assert!((dj - fr4.thin_R()[(j, j)].abs()).abs() < 1e-13);
    }
}

// --- escapes, and sweeps that do not depend on the thread count ------------

#[test]
fn a_blow_up_is_a_typed_escape_not_nan() {
    let opts = LyapunovOptions {
        escape: EscapeBound::new(1e3),
        ..Default::default()
    };
    let out = lyapunov_spectrum(&BlowUp, 0.0, [0.5], &opts).unwrap();
    let e = out.escape().expect("escapes");
    // x(t) = 1 / (2 − t) blows up at t = 2, during the transient; RK4 with
    // h = 0.01 reports it within a step or two of the singularity
    assert!((1.99..=2.02).contains(&e.t), "{e:?}");
    assert!(e.last_state[0].is_finite());
    assert!(matches!(e.reason, EscapeReason::NormExceeded { .. }));
    assert!(out.spectrum().is_none());
}

#[test]
fn a_sweep_is_bitwise_identical_for_any_thread_count() {
    let amplitudes = analysis::linspace(0.2, 0.5, 7);
    let opts = LyapunovOptions {
        transient: 50.0,
        averaging: 200.0,
        ..Default::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                sweep(
                    &amplitudes,
                    |_, f| lyapunov_spectrum(&Duffing { f }, 0.0, [0.1, 0.0], &opts).unwrap(),
                    &Control::default(),
                )
                .unwrap()
            })
    };
    let one = run(1);
    let three = run(3);
    assert_eq!(one.len(), 7);
    // every field, history included, compared exactly
    assert_eq!(one, three);
    let bits = |v: &[LyapunovOutcome<2>]| -> Vec<u64> {
        v.iter()
            .flat_map(|o| o.spectrum().unwrap().exponents.clone())
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&one), bits(&three));
}

#[test]
fn bad_options_are_named_in_errors() {
    let run = |o: LyapunovOptions| lyapunov_spectrum(&Decay, 0.0, [1.0], &o).unwrap_err();
    let d = LyapunovOptions::default();
    for (opts, name) in [
        (LyapunovOptions { dt: 0.0, ..d }, "dt"),
        (
            LyapunovOptions {
                reorth_interval: f64::NAN,
                ..d
            },
            "reorth_interval",
        ),
        (
            LyapunovOptions {
                transient: -1.0,
                ..d
            },
            "transient",
        ),
        (
            LyapunovOptions {
                averaging: 0.0,
                ..d
            },
            "averaging",
        ),
        (LyapunovOptions { batches: 1, ..d }, "batches"),
        (LyapunovOptions { k: Some(2), ..d }, "k"),
        (LyapunovOptions { k: Some(0), ..d }, "k"),
    ] {
        let msg = run(opts).to_string();
        assert!(msg.contains(&format!("`{name}`")), "{name}: {msg}");
    }
    let e = lyapunov_spectrum(&Decay, 0.0, [f64::NAN], &d).unwrap_err();
    assert!(e.to_string().contains("x0"));
}
