//! The crate's vocabulary, used by every family above it: the one error
//! type ([`AnalysisError`](crate::AnalysisError), naming the option, its
//! value and the requirement), cancellation and progress of long runs
//! ([`control`]), deterministic parallel sweeps over values of any `Copy`
//! type ([`sweep`](mod@sweep)), a seeded generator and random orthonormal
//! bases ([`random`]), small dense linear algebra (modified Gram–Schmidt
//! [`qr`], Gaussian elimination, fused `a·b + c` through
//! [`mul_add`](crate::mul_add)) and the packed lane arithmetic of the
//! ensembles ([`lane_ops`], the crate's only `unsafe`).
//!
//! **May use:** nothing of this crate (the bottom layer; its files use
//! each other without a circle).

pub mod control;
pub(crate) mod error;
pub mod lane_ops;
pub(crate) mod linsolve;
pub mod qr;
pub mod random;
pub mod sweep;
pub(crate) mod vector;
