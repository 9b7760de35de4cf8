//! Basins of attraction and global stability: which attractor each
//! initial state reaches, or its escape, with attractors found and matched
//! on the fly and capture by recurrence on occupancy cells. The family:
//! [`initial_states`] (the trait every set of initial states implements),
//! [`slice`](mod@slice) (a grid on a slice), [`state_box`] (a random
//! sample of a box), [`options`] (the options and feature matching),
//! [`attractor`] (cells, attractors, what a point reaches, and the map
//! [`BasinMap`](crate::BasinMap) with its
//! [`labels`](crate::BasinMap::labels) and
//! [`attractors`](crate::BasinMap::attractors)), [`cells`] (occupancy cells
//! and the rule that two samples are one attractor), `registry` (the
//! attractors found so far), `capture` (the discovery and capture passes,
//! over any [`InitialStates`](crate::InitialStates)), [`map`] (the entry
//! points of a map: [`basins`](crate::basins()), its shards and lanes,
//! [`finish_basins`](crate::finish_basins)), [`stability`] (Monte-Carlo
//! basin stability of any set of states), [`global_continuation`] (the
//! attractors and their shares followed across a parameter) and
//! [`measures`] (fractions with Wilson intervals, basin entropy,
//! uncertainty exponent, integrity).
//!
//! **May use:** every family below it: [`crate::base`] to
//! [`crate::sweeps`].

pub mod attractor;
pub(crate) mod capture;
pub mod cells;
pub mod global_continuation;
pub mod initial_states;
pub mod map;
pub mod measures;
pub mod options;
pub(crate) mod registry;
pub mod slice;
pub mod stability;
pub mod state_box;
