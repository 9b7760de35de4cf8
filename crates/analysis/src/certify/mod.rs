//! Certified attractor classes of forced systems: every label carries the
//! certificate that earns it, and anything without one is undecided with
//! its reason.
//!
//! [`classify`](mod@crate::classify) reads a class off one window's evidence
//! (a section that returns within a tolerance, λ1 against the resolution
//! `max(zσ, c/T)`), so a slowly contracting periodic orbit whose transient
//! has not died, with `|λ1|` below `c/T`, is not recognised. This family
//! asks for positive evidence instead:
//!
//! * **periodic k** ([`periodic_certificate`]): Newton on `P^k − id` from the
//!   trajectory's latest section point converged, `k` minimal, every Floquet
//!   multiplier inside the unit circle, and the trajectory's own distance to
//!   the orbit shrinking at the rate the leading multiplier predicts;
//! * **chaotic**: λ1's lower bound `λ1 − zσ` above the resolution `c/T`, and
//!   the 0-1 test agreeing;
//! * **quasi-periodic** ([`torus`]): λ1 within its error of zero, the second
//!   exponent negative beyond its error, the 0-1 test regular, and the
//!   section points on a closed invariant curve with a converged, not
//!   small-denominator rational, rotation number;
//! * otherwise **undecided**, with one reason from a fixed list
//!   ([`Uncertain`]).
//!
//! The class is a pure function of the run's evidence, what certification
//! established ([`decide`](decide::decide) on [`Facts`](decide::Facts)) and
//! the rule, so it can be re-read under another rule without integrating.
//! [`certified_orbit`](certified_orbit::certified_orbit) runs one orbit and
//! certifies it; [`certify_record`](certified_orbit::certify_record)
//! certifies a run made elsewhere (a plane's SIMD lane).
//!
//! **May use:** [`crate::base`], [`crate::system`], [`crate::integrate`],
//! [`crate::local`], [`crate::spectrum`], [`crate::orbits`],
//! [`crate::periodic`], [`crate::classify`](mod@crate::classify).

pub mod certified_class;
pub mod certified_orbit;
pub mod decide;
pub mod options;
pub mod periodic_certificate;
pub mod torus;

pub use certified_class::Uncertain;
