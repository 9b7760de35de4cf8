//! Readings of the paper's equations, as data.
//!
//! The paper is not self-consistent: Eq. (1) as printed has a softening
//! cubic and a slosh pendulum driven by pitch *acceleration*, while its
//! equilibrium section (Eq. 2, "two stable foci E± and a saddle near the
//! origin") only holds for other sign conventions. Each reading is a
//! [`Variant`]; all share one vector field, parameterised by the
//! [`VariantSpec`] signs below, so no variant is an edit of another's code.

/// What drives the slosh pendulum in the ψ̇ equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SloshDrive {
    /// `ψ̇ = −ωs²φ − cs ψ − β q̇` with q̇ substituted (Eq. 1 as printed).
    PitchAcceleration,
    /// `ψ̇ = −ωs²φ − cs ψ − β θ` (what Eq. 2's second line implies).
    PitchDisplacement,
}

/// The data that defines a variant: the pitch-stiffness signs and the slosh
/// drive. With them the pitch acceleration is
/// `q̇ = s_lin ωn² θ + s_cub α θ³ − 2ζωn q + Kc φ + F sin ωt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariantSpec {
    /// CLI spelling, e.g. `"double-well"`.
    pub name: &'static str,
    /// One line: what it changes relative to Eq. (1) as printed.
    pub summary: &'static str,
    /// Which passage of the paper motivates it.
    pub motivation: &'static str,
    /// `s_lin`: sign of the `ωn² θ` term in q̇ (printed: −1).
    pub linear_sign: f64,
    /// `s_cub`: sign of the `α θ³` term in q̇ (printed: +1).
    pub cubic_sign: f64,
    /// What drives the slosh pendulum.
    pub slosh_drive: SloshDrive,
    /// The two acceleration equations, for captions and docs.
    pub equations: &'static str,
}

/// A named reading of the paper's model. [`Variant::Printed`] is the
/// default: Eq. (1) exactly as printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum Variant {
    /// `printed` — Eq. (1) exactly as printed (softening cubic, slosh driven
    /// by pitch acceleration). The default.
    #[default]
    Printed,
    /// `hardening` — cubic sign reversed (q̇ = −ωn²θ − αθ³ − …): the classic
    /// hardening Duffing form that "Duffing-type" may mean.
    Hardening,
    /// `double-well` — linear stiffness sign reversed (q̇ = +ωn²θ − αθ³ − …):
    /// the reading under which "two stable foci E± and a saddle at the
    /// origin" can hold.
    DoubleWell,
    /// `double-well-eq2` — double-well pitch, and the slosh pendulum driven
    /// by pitch displacement (ψ̇ = −ωs²φ − cs ψ − βθ) as Eq. (2) implies.
    DoubleWellEq2,
}

impl Variant {
    /// Every variant, printed first.
    pub const ALL: [Variant; 4] = [
        Variant::Printed,
        Variant::Hardening,
        Variant::DoubleWell,
        Variant::DoubleWellEq2,
    ];

    /// The defining data.
    pub fn spec(self) -> &'static VariantSpec {
        match self {
            Variant::Printed => &PRINTED,
            Variant::Hardening => &HARDENING,
            Variant::DoubleWell => &DOUBLE_WELL,
            Variant::DoubleWellEq2 => &DOUBLE_WELL_EQ2,
        }
    }

    /// CLI spelling.
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// Parse a CLI spelling.
    ///
    /// # Errors
    /// A message listing the known names.
    pub fn from_name(name: &str) -> Result<Variant, String> {
        Variant::ALL
            .into_iter()
            .find(|v| v.name() == name)
            .ok_or_else(|| {
                let known: Vec<&str> = Variant::ALL.iter().map(|v| v.name()).collect();
                format!(
                    "unknown variant `{name}`; known variants: {}",
                    known.join(", ")
                )
            })
    }
}

impl std::fmt::Display for Variant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Variant {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Variant::from_name(s)
    }
}

const PRINTED: VariantSpec = VariantSpec {
    name: "printed",
    summary: "Eq. (1) exactly as printed: softening cubic +αθ³, slosh driven by pitch acceleration −β·dq/dt (substituted).",
    motivation: "Eq. (1) and the Jacobian printed in the equilibrium section.",
    linear_sign: -1.0,
    cubic_sign: 1.0,
    slosh_drive: SloshDrive::PitchAcceleration,
    equations: "q' = -ωn²θ + αθ³ - 2ζωn q + Kc φ + F sin ωt;  ψ' = -ωs²φ - cs ψ - β q'",
};

const HARDENING: VariantSpec = VariantSpec {
    name: "hardening",
    summary: "Cubic term sign reversed (dq/dt = −ωn²θ − αθ³ − …): hardening Duffing stiffness.",
    motivation: "\"modeled as a Duffing-type oscillator\" (Aircraft Control and Pitch Dynamics; Fuel Slosh Model).",
    linear_sign: -1.0,
    cubic_sign: -1.0,
    slosh_drive: SloshDrive::PitchAcceleration,
    equations: "q' = -ωn²θ - αθ³ - 2ζωn q + Kc φ + F sin ωt;  ψ' = -ωs²φ - cs ψ - β q'",
};

const DOUBLE_WELL: VariantSpec = VariantSpec {
    name: "double-well",
    summary: "Linear stiffness sign reversed (dq/dt = +ωn²θ − αθ³ − …): a two-well (bistable) Duffing pitch.",
    motivation: "\"the trajectory orbits the two stable foci E± before intermittently crossing the saddle region near the origin\" (Fig. 5 discussion).",
    linear_sign: 1.0,
    cubic_sign: -1.0,
    slosh_drive: SloshDrive::PitchAcceleration,
    equations: "q' = +ωn²θ - αθ³ - 2ζωn q + Kc φ + F sin ωt;  ψ' = -ωs²φ - cs ψ - β q'",
};

const DOUBLE_WELL_EQ2: VariantSpec = VariantSpec {
    name: "double-well-eq2",
    summary: "Two-well pitch, and the slosh pendulum driven by pitch displacement (dψ/dt = −ωs²φ − cs ψ − βθ).",
    motivation: "Eq. (2), whose second line −ωs²φ* − βθ* = 0 and printed E± = (±0.8819, 0, ∓0.3266, 0) follow from this form.",
    linear_sign: 1.0,
    cubic_sign: -1.0,
    slosh_drive: SloshDrive::PitchDisplacement,
    equations: "q' = +ωn²θ - αθ³ - 2ζωn q + Kc φ + F sin ωt;  ψ' = -ωs²φ - cs ψ - β θ",
};
