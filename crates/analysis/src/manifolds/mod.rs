//! Invariant manifolds of saddle orbits of the stroboscopic map and the
//! tangency where a saddle's unstable manifold first crosses its stable
//! manifold: the global event that erodes a safe basin (Thompson 1989;
//! Soliman & Thompson 1989). The family: [`saddle`] (a period-1 saddle of
//! the stroboscopic map continued in a parameter, with its unstable
//! multiplier and direction), [`unstable_manifold`] (one branch of its
//! one-dimensional unstable manifold, grown from a fundamental domain
//! refined so the curve stays resolved, and whether it crosses), [`tangency`]
//! (the parameter of the first crossing, by bisection, with its errors)
//! and [`melnikov`] (the Melnikov threshold of a damped, forced Duffing
//! oscillator, in closed form and by quadrature: the first-order answer
//! the crossing is checked against).
//!
//! **May use:** [`crate::base`], [`crate::system`], [`crate::integrate`],
//! [`crate::periodic`].

pub mod melnikov;
pub mod saddle;
pub mod tangency;
pub mod unstable_manifold;
