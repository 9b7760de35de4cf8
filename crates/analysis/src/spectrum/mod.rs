//! Exponents and indicators of chaos along one trajectory: the Lyapunov
//! spectrum by Benettin's QR method with batch-means errors, over a window
//! or to a target precision, and of the autonomous extension
//! ([`lyapunov`]); the Kaplan–Yorke dimension with its uncertainty
//! ([`kaplan_yorke`]); the 0-1 test for chaos on a scalar series
//! ([`zero_one`]); and the statistics of estimates they share
//! ([`statistics`]: batch means, median, correlation).
//!
//! **May use:** [`crate::base`], [`crate::system`], [`crate::integrate`],
//! [`crate::local`].

pub mod kaplan_yorke;
pub mod lyapunov;
pub mod statistics;
pub mod zero_one;
