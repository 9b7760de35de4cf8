//! Periodically forced systems with known answers, shared by the periodic
//! orbit and continuation tests.
#![allow(dead_code)] // each test crate uses some of them

use std::f64::consts::TAU;

use analysis::{Complex, Jacobian, OdeSystem};

/// `x'' + 2ζx' + x = F cos ωt`: linear, so its periodic orbit and
/// multipliers are known exactly.
#[derive(Debug, Clone, Copy)]
pub struct ForcedLinear {
    pub zeta: f64,
    pub f: f64,
    pub omega: f64,
}

impl ForcedLinear {
    /// The exact periodic solution at `t = 0`: `x = a cos ωt + b sin ωt`
    /// with `(1 − ω²) a + 2ζω b = F`, `(1 − ω²) b − 2ζω a = 0`.
    pub fn exact_section_point(&self) -> [f64; 2] {
        let (w, z) = (self.omega, self.zeta);
        let d = (1.0 - w * w).powi(2) + (2.0 * z * w).powi(2);
        let a = self.f * (1.0 - w * w) / d;
        let b = self.f * 2.0 * z * w / d;
        [a, b * w]
    }

    /// The eigenvalues `λ = −ζ ± i√(1 − ζ²)` of the linear part (`ζ < 1`).
    pub fn lambda(&self) -> [Complex; 2] {
        let im = (1.0 - self.zeta * self.zeta).sqrt();
        [Complex::new(-self.zeta, im), Complex::new(-self.zeta, -im)]
    }
}

impl OdeSystem<2> for ForcedLinear {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        [
            x[1],
            -x[0] - 2.0 * self.zeta * x[1] + self.f * (self.omega * t).cos(),
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU / self.omega)
    }
}

impl Jacobian<2> for ForcedLinear {
    fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0, 1.0], [-1.0, -2.0 * self.zeta]]
    }
}

/// The Duffing oscillator `x'' + δx' + αx + βx³ = γ cos ωt`, with the
/// `sin`/`cos` fast path.
#[derive(Debug, Clone, Copy)]
pub struct Duffing {
    pub delta: f64,
    pub alpha: f64,
    pub beta: f64,
    pub gamma: f64,
    pub omega: f64,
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

/// The RK4 stability function `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`.
pub fn rk4_stability(z: Complex) -> Complex {
    let mul =
        |a: Complex, b: Complex| Complex::new(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re);
    // Horner: 1 + z (1 + z/2 (1 + z/3 (1 + z/4)))
    let mut acc = Complex::new(1.0, 0.0);
    for k in [4.0, 3.0, 2.0, 1.0] {
        let t = mul(z, acc);
        acc = Complex::new(1.0 + t.re / k, t.im / k);
    }
    acc
}

/// `z^n` for a complex `z` by repeated squaring.
pub fn cpow(z: Complex, mut n: u64) -> Complex {
    let mul =
        |a: Complex, b: Complex| Complex::new(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re);
    let (mut base, mut acc) = (z, Complex::new(1.0, 0.0));
    while n > 0 {
        if n & 1 == 1 {
            acc = mul(acc, base);
        }
        base = mul(base, base);
        n >>= 1;
    }
    acc
}

/// `x'' + 0.3x' − x + x³ = γ cos 1.2t`, the two-well Duffing oscillator of
/// Guckenheimer & Holmes, *Nonlinear Oscillations, Dynamical Systems, and
/// Bifurcations of Vector Fields* (1983), §2.2, whose period-1 orbit in a
/// well period-doubles on the way to chaos as γ grows.
pub fn two_well(gamma: f64) -> Duffing {
    Duffing {
        delta: 0.3,
        alpha: -1.0,
        beta: 1.0,
        gamma,
        omega: 1.2,
    }
}
