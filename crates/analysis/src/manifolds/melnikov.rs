//! The Melnikov threshold of a damped, forced Duffing oscillator
//! `x'' + δx' + c1 x + c3 x³ = F sin ωt`: the first-order (in `δ` and `F`)
//! amplitude at which the saddle's stable and unstable manifolds first
//! touch.
//!
//! # Method
//! Melnikov's method (Guckenheimer & Holmes 1983, §4.5). With
//! `ωn = √|c1|`, `a = √|c3|`, the unperturbed separatrix and the Melnikov
//! function are
//!
//! * softening single well (`c1 > 0`, `c3 < 0`; hilltop saddles at
//!   `±ωn/a`): the heteroclinic orbit `x₀ = (ωn/a) tanh(ωn t/√2)`,
//!   `v₀ = (ωn²/(√2 a)) sech²(ωn t/√2)`;
//! * double well (`c1 < 0`, `c3 > 0`; saddle at the origin): the homoclinic
//!   orbit `x₀ = (√2 ωn/a) sech(ωn t)`, `v₀ = −(√2 ωn²/a) sech(ωn t) tanh(ωn t)`;
//!
//! `M(t₀) = ∫ v₀(t) [−δ v₀(t) + F sin ω(t + t₀)] dt = −δ I₂ + F (I_c sin ωt₀ + I_s cos ωt₀)`
//! with `I₂ = ∫ v₀²`, `I_c = ∫ v₀ cos ωt`, `I_s = ∫ v₀ sin ωt`. `M` has a
//! simple zero (the manifolds cross) once `F √(I_c² + I_s²) > δ I₂`:
//!
//! * softening: `I₂ = 2√2 ωn³/(3a²)`, `|I_c| = √2 πω / (a sinh(πω/(√2 ωn)))`,
//!   `F_M = 2 δ ωn³ sinh(πω/(√2 ωn)) / (3πω a)`;
//! * double well: `I₂ = 4ωn³/(3a²)`, `|I_s| = √2 πω / (a cosh(πω/(2ωn)))`,
//!   `F_M = 2√2 δ ωn³ cosh(πω/(2ωn)) / (3πω a)` (Guckenheimer & Holmes's
//!   `γ/δ > 4 cosh(πω/2)/(3√2 πω)` at `ωn = a = 1`).
//!
//! [`MelnikovDuffing::threshold_by_quadrature`] computes `I₂`, `I_c`, `I_s`
//! by the trapezoidal rule on the same separatrix (exponentially accurate
//! for these analytic, exponentially decaying integrands), the check that
//! the closed forms are the integrals.

use crate::base::error::{AnalysisError, require_positive};

/// The oscillator `x'' + δx' + c1 x + c3 x³ = F sin ωt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MelnikovDuffing {
    /// The damping `δ`.
    pub delta: f64,
    /// The linear stiffness `c1`.
    pub c1: f64,
    /// The cubic stiffness `c3`.
    pub c3: f64,
    /// The forcing frequency `ω`.
    pub omega: f64,
}

/// Which separatrix the oscillator has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Separatrix {
    /// Heteroclinic orbits between two hilltop saddles (softening well).
    Heteroclinic,
    /// Homoclinic orbits of the saddle at the origin (double well).
    Homoclinic,
}

impl MelnikovDuffing {
    /// The separatrix of the signs of `c1`, `c3`.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming `c3` for a hardening single
    /// well (`c1 > 0`, `c3 > 0`: no saddle) or signs with no separatrix,
    /// naming `delta` or `omega` when not positive.
    pub fn separatrix(&self) -> Result<Separatrix, AnalysisError> {
        require_positive("delta", self.delta)?;
        require_positive("omega", self.omega)?;
        match (self.c1 > 0.0, self.c3 > 0.0) {
            (true, false) if self.c3 < 0.0 => Ok(Separatrix::Heteroclinic),
            (false, true) if self.c1 < 0.0 => Ok(Separatrix::Homoclinic),
            _ => Err(AnalysisError::invalid(
                "c3",
                self.c3,
                "a separatrix: c1 > 0 > c3 (softening) or c1 < 0 < c3 (double well)",
            )),
        }
    }

    /// The separatrix velocity `v₀(t)`.
    fn v0(&self, kind: Separatrix, t: f64) -> f64 {
        let (wn, a) = (self.c1.abs().sqrt(), self.c3.abs().sqrt());
        match kind {
            Separatrix::Heteroclinic => {
                let s = 1.0 / (wn * t / std::f64::consts::SQRT_2).cosh();
                wn * wn / (std::f64::consts::SQRT_2 * a) * s * s
            }
            Separatrix::Homoclinic => {
                let u = wn * t;
                -std::f64::consts::SQRT_2 * wn * wn / a * u.tanh() / u.cosh()
            }
        }
    }

    /// `F_M` in closed form (module docs).
    ///
    /// # Errors
    /// As [`separatrix`](Self::separatrix).
    pub fn threshold(&self) -> Result<f64, AnalysisError> {
        let (wn, a) = (self.c1.abs().sqrt(), self.c3.abs().sqrt());
        let pi_w = std::f64::consts::PI * self.omega;
        Ok(match self.separatrix()? {
            Separatrix::Heteroclinic => {
                2.0 * self.delta * wn.powi(3) * (pi_w / (std::f64::consts::SQRT_2 * wn)).sinh()
                    / (3.0 * pi_w * a)
            }
            Separatrix::Homoclinic => {
                2.0 * std::f64::consts::SQRT_2
                    * self.delta
                    * wn.powi(3)
                    * (pi_w / (2.0 * wn)).cosh()
                    / (3.0 * pi_w * a)
            }
        })
    }

    /// `F_M = δ I₂ / √(I_c² + I_s²)` with the integrals by the trapezoidal
    /// rule on `[−L, L]`, `L = 40/ωn` (the integrands are below `e⁻⁴⁰` of
    /// their peak there), in `steps` steps.
    ///
    /// # Errors
    /// As [`separatrix`](Self::separatrix); naming `steps` when below 2.
    pub fn threshold_by_quadrature(&self, steps: usize) -> Result<f64, AnalysisError> {
        let kind = self.separatrix()?;
        if steps < 2 {
            return Err(AnalysisError::invalid("steps", steps, ">= 2"));
        }
        let l = 40.0 / self.c1.abs().sqrt();
        let h = 2.0 * l / steps as f64;
        let (mut i2, mut ic, mut is) = (0.0, 0.0, 0.0);
        for k in 0..=steps {
            let t = -l + k as f64 * h;
            let w = if k == 0 || k == steps { 0.5 } else { 1.0 };
            let v = self.v0(kind, t);
            i2 += w * v * v;
            ic += w * v * (self.omega * t).cos();
            is += w * v * (self.omega * t).sin();
        }
        Ok(self.delta * i2 / ic.hypot(is))
    }
}
