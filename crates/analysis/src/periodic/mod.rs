//! Periodic orbits of forced systems, on their stroboscopic map: the period
//! map `P^k` on the orbit diagrams' step grid with its monodromy matrix
//! ([`strobe`]), Newton shooting for period-`k` orbits with Floquet
//! multipliers and the Liouville check ([`periodic_orbit`](mod@periodic_orbit)),
//! the fold, period-doubling and Neimark–Sacker test functions
//! ([`bifurcation_points`]), pseudo-arclength continuation in one
//! parameter with those points located ([`continuation`]), and branch
//! switching along period-doubling cascades ([`cascade`]), and curves of
//! those points in two parameters with the codimension-two points on them
//! ([`two_parameter`]). Orbits of a system with angle coordinates may run
//! round its cylinder: a winding ([`winding`]) shifts the residual, and a
//! declared half-period symmetry ([`symmetry`]) turns a branch point of a
//! symmetric orbit into a pitchfork.
//!
//! **May use:** [`crate::base`], [`crate::system`], [`crate::integrate`],
//! [`crate::local`], [`crate::spectrum`], [`crate::orbits`].

pub(crate) mod arclength;
pub mod bifurcation_points;
pub mod branch_switch;
pub mod cascade;
pub mod continuation;
pub mod monodromy;
pub mod periodic_orbit;
pub mod periodic_schur;
pub mod shooting;
pub mod strobe;
pub mod symmetry;
pub mod two_parameter;
pub mod winding;
