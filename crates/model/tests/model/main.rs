//! The model's integration tests, one binary (each file in `tests/` would
//! be a binary of its own, compiled and linked separately): one module per
//! subject.

mod classify;
mod corpus;
mod ensemble;
mod equilibria;
mod escape;
mod jacobian;
mod orbit_diagram;
mod params;
mod property;
