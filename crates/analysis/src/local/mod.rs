//! Local analysis of a vector field at a point: its equilibria by Newton's
//! method from a grid ([`equilibria`]), the eigenvalues of a Jacobian with
//! a deterministic order and their classification ([`eigen`], faer), the
//! divergence `tr J` ([`divergence`](mod@divergence)), and the best matching
//! of two lists of complex numbers, e.g. computed against reported
//! eigenvalues ([`matching`]).
//!
//! **May use:** [`crate::base`], [`crate::system`], [`crate::integrate`].

pub mod divergence;
pub mod eigen;
pub mod equilibria;
pub mod matching;
