//! Basins of attraction on a slice of initial states: the map of which
//! attractor each point reaches, or its escape, with attractors found and
//! matched on the fly and capture by recurrence on occupancy cells
//! ([`map`]: [`basins`](crate::basins()), [`BasinMap`](crate::BasinMap)
//! with its labels and attractors, shards of the capture pass), and the
//! measures of a map ([`measures`]: fractions with Wilson intervals, basin
//! entropy, uncertainty exponent, integrity).
//!
//! **May use:** every family below it: [`crate::base`] to
//! [`crate::sweeps`].

pub mod map;
pub mod measures;
