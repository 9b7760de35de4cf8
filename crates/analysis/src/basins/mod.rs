//! Basins of attraction on a slice of initial states: which attractor
//! each point reaches, or its escape, with attractors found and matched on
//! the fly and capture by recurrence on occupancy cells. The family:
//! [`slice`](mod@slice) (the grid of initial states), [`options`] (the options and
//! feature matching), [`attractor`] (cells, attractors, what a point
//! reaches, and the map [`BasinMap`](crate::BasinMap) with its
//! [`labels`](crate::BasinMap::labels) and
//! [`attractors`](crate::BasinMap::attractors)), [`cells`] (occupancy cells
//! and the rule that two samples are one attractor), `registry` (the
//! attractors found so far), `capture` (the discovery and capture passes),
//! [`map`] (the entry points: [`basins`](crate::basins()), its shards and
//! lanes, [`finish_basins`](crate::finish_basins)) and [`measures`]
//! (fractions with Wilson intervals, basin entropy, uncertainty exponent,
//! integrity).
//!
//! **May use:** every family below it: [`crate::base`] to
//! [`crate::sweeps`].

pub mod attractor;
pub(crate) mod capture;
pub mod cells;
pub mod map;
pub mod measures;
pub mod options;
pub(crate) mod registry;
pub mod slice;
