//! Systems with known answers, shared by the integration tests.
#![allow(dead_code)] // each test crate uses some of them

use analysis::{Jacobian, OdeSystem};

/// Harmonic oscillator `x'' = −x`: `x(t) = cos(t + φ0)`, maxima 1 at
/// `t = 2πk − φ0`; from `(1, 0)`, `x(t) = cos t` exactly.
pub struct Oscillator;
impl OdeSystem<2> for Oscillator {
    fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
        [x[1], -x[0]]
    }
}
impl Jacobian<2> for Oscillator {
    fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0, 1.0], [-1.0, 0.0]]
    }
}

/// `x' = x²`, `x(0) = 1`: blows up at `t = 1`; `|x| = B` at `t = 1 − 1/B`.
pub struct BlowUp;
impl OdeSystem<1> for BlowUp {
    fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
        [x[0] * x[0]]
    }
}
impl Jacobian<1> for BlowUp {
    fn jacobian(&self, _t: f64, x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[2.0 * x[0]]]
    }
}

/// `x' = −x`: no maxima, exponent −1.
pub struct Decay;
impl OdeSystem<1> for Decay {
    fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
        [-x[0]]
    }
}
impl Jacobian<1> for Decay {
    fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[-1.0]]
    }
}

/// Lorenz (σ = 10, ρ = 28, β = 8/3) with only `rhs`: chaotic, λ1 ≈ 0.906.
pub struct Lorenz;
impl OdeSystem<3> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
        let [x, y, z] = *x;
        [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z]
    }
}

/// Van der Pol `x'' − μ (1 − x²) x' + x = 0`, μ = 1: a stable limit cycle
/// of period ≈ 6.66.
pub struct VanDerPol;
impl OdeSystem<2> for VanDerPol {
    fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
        [x[1], (1.0 - x[0] * x[0]) * x[1] - x[0]]
    }
}

/// `v` with `n` significant figures, `-0` printed as `0`.
pub fn sig(v: f64, n: usize) -> String {
    let s = format!("{:.*e}", n - 1, v);
    let (m, e) = s.split_once('e').unwrap();
    let m = if m
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        m.trim_start_matches('-')
    } else {
        m
    };
    format!("{m}e{e}")
}
