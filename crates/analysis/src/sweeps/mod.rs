//! Many runs over parameters: orbit diagrams with an explicit start policy
//! ([`orbit_diagram`](mod@orbit_diagram)), the classified orbit diagram
//! ([`classified_diagram`]) and its certified twin ([`certified_diagram`]),
//! two-parameter planes of λ1 ± σ, certified class, period and escape time
//! on ensemble lanes ([`plane`](mod@plane)), and shards
//! `K/N` of a list of points with their checked merge ([`shard`]).
//! Every result depends only on its inputs, never on threads or shards.
//!
//! **May use:** every family below it: [`crate::base`] to
//! [`crate::certify`](mod@crate::certify).

pub mod certified_diagram;
pub mod classified_diagram;
pub mod orbit_diagram;
pub mod plane;
pub mod plane_grid;
pub(crate) mod plane_group;
pub mod shard;
