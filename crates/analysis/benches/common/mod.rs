//! The forced Duffing oscillator `x'' + δx' + αx + βx³ = γ cos ωt` shared
//! by the benches (with the `sin`/`cos` fast path).

use std::f64::consts::TAU;

use analysis::{Jacobian, OdeSystem};

/// The oscillator's coefficients.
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
