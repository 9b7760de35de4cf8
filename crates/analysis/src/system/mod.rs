//! What a system is: the capability traits every algorithm is generic
//! over ([`traits`]: [`OdeSystem`](crate::OdeSystem) asks only for the
//! right-hand side, [`Jacobian`](crate::Jacobian) adds the Jacobian and
//! tangent map, [`TimeDerivative`](crate::TimeDerivative) `∂f/∂t`), and
//! [`finite_difference`]: central differences, the reference a hand-written
//! Jacobian is checked against, and the
//! [`FiniteDifference`](crate::FiniteDifference) adapter that gives both
//! to a system that writes only `rhs`.
//!
//! **May use:** [`crate::base`].

pub mod finite_difference;
pub mod traits;
