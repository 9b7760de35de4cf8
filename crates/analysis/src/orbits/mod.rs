//! One recorded run of a (forced) system: its step grid of whole forcing
//! periods ([`grid`]), the run itself with its maxima, stroboscopic section
//! and label ([`orbit`](mod@orbit)), maxima located between samples by
//! cubic Hermite interpolation ([`extrema`]), and the period of a section
//! with the label it gives ([`period`]).
//!
//! **May use:** [`crate::base`], [`crate::system`], [`crate::integrate`],
//! [`crate::local`], [`crate::spectrum`].

pub mod extrema;
pub mod grid;
pub mod orbit;
pub mod period;
