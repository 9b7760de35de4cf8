//! Integrating a system: one [`Stepper`](crate::Stepper) abstraction
//! ([`stepper`]) implemented by fixed-step RK4 ([`rk4`](mod@rk4)), adaptive
//! Dormand–Prince with dense output ([`dopri5`](mod@dopri5)), the state
//! with `k` tangent vectors by RK4 ([`tangent`]) or DOPRI5
//! ([`tangent_dopri5`]), and `L` trajectories stepped together in SIMD
//! lanes ([`ensemble`]); how a run ends ([`outcome`]: completed or a typed
//! escape), the one place an escape is detected
//! ([`EscapeBound::step`](crate::EscapeBound::step), [`escape`]), and the
//! sampled result ([`trajectory`]).
//!
//! **May use:** [`crate::base`], [`crate::system`].

pub mod dopri5;
pub mod ensemble;
pub mod escape;
pub mod outcome;
pub mod rk4;
pub mod stepper;
pub mod tangent;
pub mod tangent_dopri5;
pub mod trajectory;
