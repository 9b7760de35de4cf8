//! The coupled aircraft-pitch / fuel-slosh model of Kooli & Pehlivan,
//! "Chaos Analysis of a Fuel-Slosh Coupled Aircraft System": its
//! parameters ([`Params`], Table 1), its readings ([`Variant`]) and its
//! vector field ([`FuelSlosh`], an [`analysis::OdeSystem<4>`]).
//!
//! Eq. (1) as printed, state `[θ, q, φ, ψ]`:
//!
//! ```text
//! θ̇ = q
//! q̇ = −ωn² θ + α θ³ − 2ζωn q + Kc φ + F sin(ωt)
//! φ̇ = ψ
//! ψ̇ = −ωs² φ − cs ψ − β q̇
//! ```
//!
//! This crate does no I/O: parameters are parsed from text, never from
//! files.
//!
//! ```
//! use model::{FuelSlosh, Params, Variant};
//! let sys = FuelSlosh::new(&Params::default(), Variant::Printed);
//! assert!((sys.divergence() + 0.09).abs() < 1e-15);
//! ```
#![warn(missing_docs)]

mod ensemble;
mod equilibria;
mod params;
mod system;
mod variant;

pub use ensemble::FuelSloshLanes;
pub use equilibria::{equilibria, Equilibria, Equilibrium, EquilibriumName};
pub use params::{
    field, Constraint, Field, FieldKind, InitialState, Inputs, Params, ParamsError, FIELDS,
};
pub use system::FuelSlosh;
pub use variant::{SloshDrive, Variant, VariantSpec};

/// Escape radius used for this model's figures and sweeps: `|x| > 100`.
///
/// The attractors of the bounded variants have `|x|` of order 1–5; a pitch
/// angle of 100 rad is about 16 turns, physically meaningless, and the
/// softening cubic of the printed model blows up in finite time shortly
/// after (θ̈ ≈ αθ³), so the escape time hardly depends on this choice.
pub const ESCAPE_RADIUS: f64 = 100.0;
