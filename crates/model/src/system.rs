//! The coupled pitch / fuel-slosh vector field for any [`Variant`].

use analysis::{mul_add, Jacobian, OdeSystem, TimeDerivative};

use crate::params::Params;
use crate::variant::{SloshDrive, Variant};

/// The model of Eq. (1), state `x = [θ, q, φ, ψ]`, for one parameter set
/// and one [`Variant`].
///
/// # The explicit substitution
/// Eq. (1) has `q̇` on the right of the `ψ̇` equation. The paper says it
/// substitutes the `q̇` expression to get an explicit state-space form; so
/// does this type: with
///
/// ```text
/// a(θ, q, φ, t) = s_lin ωn² θ + s_cub α θ³ − 2ζωn q + Kc φ + F sin ωt     (= q̇)
/// ```
///
/// the vector field is
///
/// ```text
/// θ̇ = q
/// q̇ = a(θ, q, φ, t)
/// φ̇ = ψ
/// ψ̇ = −ωs² φ − cs ψ − β a(θ, q, φ, t)     (slosh driven by pitch acceleration)
///   or −ωs² φ − cs ψ − β θ                 (driven by pitch displacement)
/// ```
///
/// so, for acceleration drive, `ψ̇ = −β s_lin ωn² θ − β s_cub α θ³ + 2βζωn q
/// − (ωs² + βKc) φ − cs ψ − βF sin ωt`. The signs `s_lin`, `s_cub` and the
/// drive come from [`Variant::spec`]; `printed` is `s_lin = −1`,
/// `s_cub = +1`, acceleration drive.
///
/// # Jacobian
/// With `k(θ) = s_lin ωn² + 3 s_cub α θ²`:
///
/// ```text
///       ⎡ 0         1          0             0   ⎤
/// J  =  ⎢ k         −2ζωn      Kc            0   ⎥
///       ⎢ 0         0          0             1   ⎥
///       ⎣ −βk       2βζωn      −ωs² − βKc    −cs ⎦   (acceleration drive)
///       ⎣ −β        0          −ωs²          −cs ⎦   (displacement drive)
/// ```
///
/// For `printed` this is the paper's printed Jacobian. Its trace, the
/// divergence, is `−2ζωn − cs` for every variant and every state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FuelSlosh {
    params: Params,
    variant: Variant,
    pub(crate) lin: f64,
    pub(crate) cub: f64,
    pub(crate) damp: f64,
    pub(crate) kc: f64,
    pub(crate) f: f64,
    pub(crate) omega: f64,
    pub(crate) ws2: f64,
    pub(crate) cs: f64,
    /// β for acceleration drive, else 0.
    pub(crate) beta_acc: f64,
    /// β for displacement drive, else 0.
    pub(crate) beta_disp: f64,
}

impl FuelSlosh {
    /// The model for `params` under `variant`. `params` is taken as given;
    /// validate it first ([`Params::validate`]) if it came from a user.
    pub fn new(params: &Params, variant: Variant) -> Self {
        let spec = variant.spec();
        let p = params;
        let (beta_acc, beta_disp) = match spec.slosh_drive {
            SloshDrive::PitchAcceleration => (p.beta, 0.0),
            SloshDrive::PitchDisplacement => (0.0, p.beta),
        };
        Self {
            params: *p,
            variant,
            lin: spec.linear_sign * p.omega_n * p.omega_n,
            cub: spec.cubic_sign * p.alpha,
            damp: 2.0 * p.zeta * p.omega_n,
            kc: p.k_c,
            f: p.f,
            omega: p.omega,
            ws2: p.omega_s * p.omega_s,
            cs: p.c_s,
            beta_acc,
            beta_disp,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The variant.
    pub fn variant(&self) -> Variant {
        self.variant
    }

    /// The same model without forcing (F = 0): the autonomous system of the
    /// paper's equilibrium analysis.
    pub fn unforced(&self) -> FuelSlosh {
        FuelSlosh::new(&self.params.unforced(), self.variant)
    }

    /// The pitch acceleration `q̇ = a(θ, q, φ, t)` given `sin ωt`.
    #[inline(always)]
    pub fn pitch_acceleration(&self, x: &[f64; 4], sin_wt: f64) -> f64 {
        let [th, q, ph, _] = *x;
        // Ordered for the latency of an RK stage (each stage's inputs depend
        // on the previous stage): the forcing is known early, θ arrives
        // before φ, and q last. The cubic is (αθ)(θ²), two independent
        // products computed while the linear terms accumulate; q's term is
        // fused last. This shortens the step's dependency chain by ~20 %.
        let linear = mul_add(self.kc, ph, mul_add(self.lin, th, self.f * sin_wt));
        let cubic = (self.cub * th) * (th * th);
        mul_add(-self.damp, q, linear + cubic)
    }

    /// `k(θ) = ∂q̇/∂θ = s_lin ωn² + 3 s_cub α θ²`.
    #[inline(always)]
    pub fn pitch_stiffness(&self, theta: f64) -> f64 {
        self.lin + 3.0 * self.cub * theta * theta
    }

    /// The divergence `∇·f = tr J = −2ζωn − cs`, the same at every state.
    pub fn divergence(&self) -> f64 {
        -self.damp - self.cs
    }

    #[inline(always)]
    fn field(&self, x: &[f64; 4], sin_wt: f64) -> [f64; 4] {
        let [th, q, ph, ps] = *x;
        let acc = self.pitch_acceleration(x, sin_wt);
        // the explicit substitution of q̇ into the slosh equation
        let psi_dot = mul_add(
            -self.beta_acc,
            acc,
            mul_add(-self.ws2, ph, mul_add(-self.cs, ps, -self.beta_disp * th)),
        );
        [q, acc, ps, psi_dot]
    }
}

impl OdeSystem<4> for FuelSlosh {
    #[inline]
    fn rhs(&self, t: f64, x: &[f64; 4]) -> [f64; 4] {
        self.field(x, (self.omega * t).sin())
    }
    /// `2π/|ω|`: the paper's sections and stroboscopic maps.
    #[inline]
    fn forcing_period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU / self.omega.abs())
    }
    /// Every variant is odd in the state (restoring force, coupling and
    /// slosh drive) and forced by `F sin ωt`, which changes sign half a
    /// period later: `f(−x, t + T/2) = −f(x, t)`.
    #[inline]
    fn half_period_symmetry(&self) -> Option<[f64; 4]> {
        Some([-1.0; 4])
    }

    #[inline(always)]
    fn sin_cos_omega(&self) -> Option<f64> {
        Some(self.omega)
    }
    #[inline(always)]
    fn rhs_at_phase(&self, _t: f64, sin_cos: (f64, f64), x: &[f64; 4]) -> [f64; 4] {
        self.field(x, sin_cos.0)
    }
}
impl Jacobian<4> for FuelSlosh {
    fn jacobian(&self, _t: f64, x: &[f64; 4]) -> [[f64; 4]; 4] {
        let k = self.pitch_stiffness(x[0]);
        let (ba, bd) = (self.beta_acc, self.beta_disp);
        [
            [0.0, 1.0, 0.0, 0.0],
            [k, -self.damp, self.kc, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [
                -ba * k - bd,
                ba * self.damp,
                -self.ws2 - ba * self.kc,
                -self.cs,
            ],
        ]
    }
    #[inline(always)]
    fn tangent(&self, _t: f64, x: &[f64; 4], v: &[f64; 4]) -> [f64; 4] {
        let k = self.pitch_stiffness(x[0]);
        let dacc = k * v[0] - self.damp * v[1] + self.kc * v[2];
        [
            v[1],
            dacc,
            v[3],
            -self.ws2 * v[2] - self.cs * v[3] - self.beta_acc * dacc - self.beta_disp * v[0],
        ]
    }
}
impl TimeDerivative<4> for FuelSlosh {
    fn time_derivative(&self, t: f64, _x: &[f64; 4]) -> [f64; 4] {
        let g = self.f * self.omega * (self.omega * t).cos();
        [0.0, g, 0.0, -self.beta_acc * g]
    }
}
