//! A user's Lorenz system with only `rhs`: it integrates with both
//! integrators, and through the finite-difference adapter gets a Lyapunov
//! spectrum within 1 % of the reference (0.9056, 0, −14.5723) (Sprott,
//! *Chaos and Time-Series Analysis*, 2003, table A.1).

use analysis::{
    Dopri5Options, FiniteDifference, LyapunovOptions, OdeSystem, Rk4Options, dopri5,
    lyapunov_spectrum, rk4,
};

struct Lorenz;

impl OdeSystem<3> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
        let [x, y, z] = *x;
        [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z]
    }
}

#[test]
fn rhs_only_integrates_with_both_integrators() {
    let x0 = [1.0, 1.0, 1.0];
    let a = rk4(
        &Lorenz,
        0.0,
        x0,
        &Rk4Options {
            duration: 5.0,
            dt: 1e-4,
            ..Default::default()
        },
    )
    .unwrap();
    let b = dopri5(
        &Lorenz,
        0.0,
        x0,
        &Dopri5Options {
            duration: 5.0,
            sample_dt: 5.0,
            ..Default::default()
        },
    )
    .unwrap();
    let (ta, xa) = a.last().unwrap();
    let (tb, xb) = b.last().unwrap();
    assert!((ta - 5.0).abs() < 1e-12 && tb == 5.0);
    // chaotic, but 5 time units is short enough for both to agree closely
    for i in 0..3 {
        assert!((xa[i] - xb[i]).abs() < 1e-5, "{xa:?} vs {xb:?}");
    }
}

#[test]
fn finite_difference_spectrum_is_within_one_percent() {
    let opts = LyapunovOptions {
        transient: 100.0,
        averaging: 10_000.0,
        ..Default::default()
    };
    let run =
        lyapunov_spectrum(&FiniteDifference::new(Lorenz), 0.0, [1.0, 1.0, 1.0], &opts).unwrap();
    let s = run.spectrum().expect("bounded");
    let l = &s.exponents;
    assert!((l[0] - 0.9056).abs() < 0.01 * 0.9056, "λ1 = {}", l[0]);
    // the zero exponent: within 1 % of the largest
    assert!(l[1].abs() < 0.01 * 0.9056, "λ2 = {}", l[1]);
    assert!((l[2] + 14.5723).abs() < 0.01 * 14.5723, "λ3 = {}", l[2]);
    // Σλ = ⟨∇·f⟩ = −(10 + 1 + 8/3) exactly for Lorenz
    assert!((s.divergence + 41.0 / 3.0).abs() < 1e-6, "{}", s.divergence);
}
