//! The driven damped pendulum `θ'' + γ θ' + sin θ = A cos ωt`, written
//! here as a user outside the crate would, with an angle: running orbits
//! on the cylinder found and continued with their winding, and the
//! symmetric orbit's symmetry-breaking pitchfork before the doubling of
//! its daughters (the route of Grebogi, Ott & Yorke, and of Baker &
//! Gollub, *Chaotic Dynamics: an Introduction*, 2nd ed., 1996, ch. 3, at
//! `γ = 1/q = 0.5`, `ω = 2/3`).
//!
//! What is known, exactly:
//!
//! * **The cylinder.** `f(t, θ + 2π, v) = f(t, θ, v)`: `θ` is an angle of
//!   period `2π` and a period-`k` orbit may close after `m` whole turns,
//!   `P^k(x) = x + 2π m e_θ` (a running orbit, mean angular velocity
//!   `m ω / k`).
//! * **Liouville.** `div f = −γ`, so `det DP^k = μ_1 μ_2 = e^{−γ k T}`
//!   (`T = 2π/ω`) for every orbit. A complex pair has `|μ| = e^{−γ k T/2}
//!   < 1`, so an orbit loses stability only through a real multiplier:
//!   `+1` (fold or branch point), the other then `e^{−γkT}`, or `−1` (period
//!   doubling), the other `−e^{−γkT}`. No Neimark–Sacker point exists.
//! * **Symmetry.** `f(−x, t + T/2) = −f(x, t)` (`sin` is odd and `cos ωt`
//!   changes sign half a period on): `S = −I`. The image of an orbit
//!   through `x*` is the orbit through `−φ_{T/2}(x*)`; it has winding `−m`,
//!   so a running orbit is never symmetric and comes with a mirror image
//!   winding the other way. Small forcing gives one librating orbit near
//!   the linear response, symmetric; where it loses symmetry (a multiplier
//!   `+1` without a fold) two mirror-image asymmetric orbits are born: a
//!   pitchfork.
#![allow(dead_code)] // not every module uses every helper

use std::f64::consts::TAU;

use analysis::{Jacobian, OdeSystem, jacobian_error};

mod running;
mod symmetry_breaking;

/// `θ'' + γ θ' + sin θ = A cos ωt` in the state `(θ, v)`, with its angle,
/// its symmetry and the `sin`/`cos` fast path declared.
#[derive(Debug, Clone, Copy)]
pub struct Pendulum {
    pub gamma: f64,
    pub a: f64,
    pub omega: f64,
}

/// The classic parameters `γ = 0.5`, `ω = 2/3` at forcing amplitude `a`.
pub fn classic(a: f64) -> Pendulum {
    Pendulum {
        gamma: 0.5,
        a,
        omega: 2.0 / 3.0,
    }
}

impl Pendulum {
    /// `T = 2π / ω`.
    pub fn period(&self) -> f64 {
        TAU / self.omega
    }

    /// `det DP^k = e^{−γ k T}`.
    pub fn det(&self, k: usize) -> f64 {
        (-self.gamma * k as f64 * self.period()).exp()
    }
}

impl OdeSystem<2> for Pendulum {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        self.rhs_at_phase(t, (self.omega * t).sin_cos(), x)
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(self.period())
    }
    fn half_period_symmetry(&self) -> Option<[f64; 2]> {
        Some([-1.0, -1.0])
    }
    fn angle_coordinates(&self) -> &[(usize, f64)] {
        &[(0, TAU)]
    }
    fn sin_cos_omega(&self) -> Option<f64> {
        Some(self.omega)
    }
    fn rhs_at_phase(&self, _t: f64, (_s, c): (f64, f64), x: &[f64; 2]) -> [f64; 2] {
        let [theta, v] = *x;
        [v, -self.gamma * v - theta.sin() + self.a * c]
    }
}

impl Jacobian<2> for Pendulum {
    fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0, 1.0], [-x[0].cos(), -self.gamma]]
    }
}

/// The same field with neither the angle nor the symmetry declared.
pub struct Undeclared(pub Pendulum);

impl OdeSystem<2> for Undeclared {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        self.0.rhs(t, x)
    }
    fn forcing_period(&self) -> Option<f64> {
        self.0.forcing_period()
    }
}

impl Jacobian<2> for Undeclared {
    fn jacobian(&self, t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        self.0.jacobian(t, x)
    }
}

#[test]
fn the_pendulum_jacobian_matches_finite_differences() {
    let p = classic(1.2);
    // over the cylinder (θ beyond ±π too), at several forcing phases
    for (t, x) in [
        (0.0, [0.0, 0.0]),
        (1.3, [2.5, -1.7]),
        (4.0, [-4.0, 0.3]),
        (7.7, [9.0, 2.2]),
    ] {
        let e = jacobian_error(&p, t, &x);
        assert!(e < 1e-8, "t = {t}, x = {x:?}: {e:e}");
    }
    // the declarations: θ an angle, S = −I half a period later, exactly
    let t = 0.7;
    let x = [1.1, -0.4];
    let f = p.rhs(t, &x);
    let g = p.rhs(t + p.period() / 2.0, &[-x[0], -x[1]]);
    assert!((g[0] + f[0]).abs() < 1e-15 && (g[1] + f[1]).abs() < 1e-14);
    assert!((p.rhs(t, &[x[0] + TAU, x[1]])[1] - f[1]).abs() < 1e-14);
}
