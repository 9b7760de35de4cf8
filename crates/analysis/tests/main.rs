//! The integration tests of `analysis`, one binary: each module is a
//! family's tests against systems with known answers (linear, Lorenz,
//! Duffing, Van der Pol, ...), through the public API only.

mod common;
mod forced;

mod basins;
mod certified_diagram;
mod certify;
mod classify;
mod continuation;
mod convergence;
mod core;
mod ensemble;
mod equilibria;
mod integrators;
mod lorenz;
mod lyapunov;
mod manifolds;
mod orbit;
mod pendulum;
mod periodic_orbit;
mod plane;
mod shard;
mod shooting;
mod zero_one;
