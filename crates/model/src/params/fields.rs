//! The field registry: every field of [`Inputs`] once, with its JSON key,
//! the paper's symbol, meaning, unit, constraint and accessors
//! ([`FIELDS`]). Parsing, validation, messages and parameter sweeps by
//! name all go through it.

use super::inputs::Inputs;

/// Whether a field is a parameter of Eq. (1) or part of the initial
/// condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKind {
    /// A field of [`Params`](super::inputs::Params).
    Parameter,
    /// A field of [`InitialState`](super::inputs::InitialState).
    Initial,
}

/// What values a field accepts (besides being finite, which all must be).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraint {
    /// Any finite value.
    Any,
    /// A damping: finite and ≥ 0.
    NonNegative,
    /// A frequency: finite and > 0.
    Positive,
}

/// One field of a parameter file: its JSON key, the paper's symbol,
/// meaning, unit, constraint, kind and accessors. [`FIELDS`] lists them
/// all; parsing, validation and parameter sweeps by name all go through
/// it.
#[derive(Clone, Copy)]
pub struct Field {
    /// JSON key and CLI spelling, e.g. `"k_c"`.
    pub name: &'static str,
    /// The paper's symbol, e.g. `"Kc"`.
    pub symbol: &'static str,
    /// Meaning (Table 1 wording).
    pub meaning: &'static str,
    /// Unit, e.g. `"rad/s"`, or `"1"` for dimensionless.
    pub unit: &'static str,
    /// Accepted values.
    pub constraint: Constraint,
    /// Parameter or initial condition.
    pub kind: FieldKind,
    /// Read the field.
    pub get: fn(&Inputs) -> f64,
    /// Write the field.
    pub set: fn(&mut Inputs, f64),
}

impl std::fmt::Debug for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Field").field("name", &self.name).finish()
    }
}

macro_rules! field {
    ($name:ident, $sym:expr, $meaning:expr, $unit:expr, $c:ident) => {
        field!(params, Parameter, $name, $sym, $meaning, $unit, $c)
    };
    (initial $name:ident, $sym:expr, $meaning:expr, $unit:expr) => {
        field!(initial, Initial, $name, $sym, $meaning, $unit, Any)
    };
    ($part:ident, $kind:ident, $name:ident, $sym:expr, $meaning:expr, $unit:expr, $c:ident) => {
        Field {
            name: stringify!($name),
            symbol: $sym,
            meaning: $meaning,
            unit: $unit,
            constraint: Constraint::$c,
            kind: FieldKind::$kind,
            get: |p| p.$part.$name,
            set: |p, v| p.$part.$name = v,
        }
    };
}

/// Every field of [`Inputs`]: the parameters in Table 1 order, then the
/// initial condition.
pub const FIELDS: &[Field] = &[
    field!(
        omega_n,
        "ωn",
        "aircraft pitch natural frequency",
        "rad/s",
        Positive
    ),
    field!(zeta, "ζ", "aerodynamic damping ratio", "1", NonNegative),
    field!(
        alpha,
        "α",
        "nonlinear pitch stiffness coefficient",
        "1/(rad² s²)",
        Any
    ),
    field!(omega_s, "ωs", "slosh natural frequency", "rad/s", Positive),
    field!(c_s, "cs", "slosh damping coefficient", "1/s", NonNegative),
    field!(beta, "β", "pitch-to-slosh coupling coefficient", "1", Any),
    field!(
        k_c,
        "Kc",
        "slosh-to-pitch coupling coefficient",
        "1/s²",
        Any
    ),
    field!(f, "F", "forcing amplitude", "rad/s²", Any),
    field!(omega, "ω", "forcing frequency", "rad/s", Positive),
    field!(initial theta0, "θ0", "initial pitch angle", "rad"),
    field!(initial q0, "q0", "initial pitch rate", "rad/s"),
    field!(initial phi0, "φ0", "initial slosh angle", "rad"),
    field!(initial psi0, "ψ0", "initial slosh rate", "rad/s"),
];

/// Look a field up by its JSON name.
pub fn field(name: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.name == name)
}
