//! The parameter types: what a run is given. [`Params`] (Eq. (1)'s
//! coefficients, Table 1 by default), [`InitialState`] (the state at
//! `t = 0`, the one stated after Table 1 by default) and [`Inputs`] (both
//! together: what a parameter file sets).

use serde::Serialize;

/// Parameters of Eq. (1). Defaults are Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Params {
    /// ωn, aircraft pitch natural frequency (rad/s). Table 1: 1.0.
    pub omega_n: f64,
    /// ζ, aerodynamic damping ratio. Table 1: 0.02.
    pub zeta: f64,
    /// α, nonlinear (cubic) pitch stiffness coefficient. Table 1: 1.0.
    pub alpha: f64,
    /// ωs, slosh natural frequency (rad/s). Table 1: 1.8.
    pub omega_s: f64,
    /// cs, slosh damping coefficient (1/s). Table 1: 0.05.
    pub c_s: f64,
    /// β, pitch-to-slosh coupling coefficient. Table 1: 1.2.
    pub beta: f64,
    /// Kc, slosh-to-pitch coupling coefficient (1/s²). Table 1: 0.6.
    pub k_c: f64,
    /// F, forcing amplitude (rad/s²). Table 1: 0.4.
    pub f: f64,
    /// ω, forcing frequency (rad/s). Table 1: 1.1.
    pub omega: f64,
}

/// The initial condition `[θ0, q0, φ0, ψ0]`. Default: the one stated after
/// Table 1 (θ0 = 0.05, q0 = 0, φ0 = 0.02, ψ0 = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InitialState {
    /// θ(0), pitch angle (rad). Paper: 0.05.
    pub theta0: f64,
    /// q(0), pitch rate (rad/s). Paper: 0.
    pub q0: f64,
    /// φ(0), slosh angle (rad). Paper: 0.02 (Fig. 6 uses 0.2).
    pub phi0: f64,
    /// ψ(0), slosh rate (rad/s). Paper: 0.
    pub psi0: f64,
}

impl InitialState {
    /// The initial condition stated after Table 1.
    pub const PAPER: InitialState = InitialState {
        theta0: 0.05,
        q0: 0.0,
        phi0: 0.02,
        psi0: 0.0,
    };

    /// As a state vector `[θ0, q0, φ0, ψ0]`.
    pub fn to_array(&self) -> [f64; 4] {
        [self.theta0, self.q0, self.phi0, self.psi0]
    }
}

impl Default for InitialState {
    fn default() -> Self {
        Self::PAPER
    }
}

/// Everything a parameter file sets: the parameters and the initial
/// condition. JSON keys are the field names of both (see [`FIELDS`](super::fields::FIELDS)); a
/// partial JSON object overrides only the fields it names (see
/// [`Inputs::from_json`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Inputs {
    /// The parameters of Eq. (1).
    #[serde(flatten)]
    pub params: Params,
    /// The initial condition.
    #[serde(flatten)]
    pub initial: InitialState,
}

impl Default for Params {
    fn default() -> Self {
        Self::TABLE_1
    }
}

impl Params {
    /// Table 1 of the paper.
    pub const TABLE_1: Params = Params {
        omega_n: 1.0,
        zeta: 0.02,
        alpha: 1.0,
        omega_s: 1.8,
        c_s: 0.05,
        beta: 1.2,
        k_c: 0.6,
        f: 0.4,
        omega: 1.1,
    };

    /// A copy with the forcing removed (F = 0): the autonomous system the
    /// paper's equilibrium analysis uses.
    pub fn unforced(&self) -> Params {
        Params { f: 0.0, ..*self }
    }
}

impl Inputs {
    /// Table 1 and the initial condition stated after it.
    pub const PAPER: Inputs = Inputs {
        params: Params::TABLE_1,
        initial: InitialState::PAPER,
    };

    /// The same with the forcing removed (F = 0; see [`Params::unforced`]).
    pub fn unforced(&self) -> Inputs {
        Inputs {
            params: self.params.unforced(),
            initial: self.initial,
        }
    }
}
