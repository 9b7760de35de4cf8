//! Generic tools for the numerical study of ODE systems: fixed-step and
//! adaptive integrators with escape detection, equilibria (Newton from a
//! grid) with eigenvalues and stability classification, divergence, and
//! deterministic parallel parameter sweeps.
//!
//! Everything here is generic over [`OdeSystem`]; this crate knows nothing
//! about any particular model and never touches files.
//!
//! ```
//! use analysis::{OdeSystem, Rk4Options, rk4};
//!
//! /// Harmonic oscillator x'' = -x.
//! struct Oscillator;
//! impl OdeSystem<2> for Oscillator {
//!     fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] { [x[1], -x[0]] }
//!     fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] { [[0.0, 1.0], [-1.0, 0.0]] }
//! }
//!
//! let run = rk4(&Oscillator, 0.0, [1.0, 0.0], 3.0, &Rk4Options::default()).unwrap();
//! let (t, x) = run.last().unwrap();
//! assert!((x[0] - t.cos()).abs() < 1e-9); // x(t) = cos t
//! ```
#![warn(missing_docs)]

mod bifurcation;
mod divergence;
mod dopri5;
mod eigen;
mod equilibria;
mod error;
mod escape;
mod finite_difference;
pub mod kaplan_yorke;
mod linsolve;
pub mod lyapunov;
pub mod qr;
mod rk4;
mod sweep;
mod system;
mod trajectory;
mod vector;

pub use bifurcation::{
    bifurcation, detect_period, label_runs, locate_maximum, orbit, orbit_grid, BifurcationError,
    BifurcationOptions, LabelRun, Maximum, Orbit, OrbitGrid, OrbitLabel, OrbitOptions, StartPolicy,
};
pub use divergence::divergence;
pub use dopri5::{dopri5, Dopri5Options};
pub use eigen::{classify, eigenvalues, Classification, Complex, EigenError, Kind, ZERO_TOL};
pub use equilibria::{find_equilibria, EquilibriumOptions, FoundEquilibrium};
pub use error::AnalysisError;
pub use escape::{Escape, EscapeBound, EscapeReason, Outcome};
pub use finite_difference::{jacobian_error, jacobian_fd};
pub use kaplan_yorke::kaplan_yorke_dimension;
pub use lyapunov::{
    lyapunov_spectrum, lyapunov_spectrum_extended, HistoryPoint, InitialBasis, LyapunovOptions,
    LyapunovOutcome, LyapunovSpectrum, TangentStepper,
};
pub use qr::qr_mgs;
pub use rk4::{rk4, rk4_step, Rk4Options, Rk4Stepper, PHASE_RESYNC_STEPS};
pub use sweep::{continuation, linspace, sweep, Cancelled, Direction, SweepControl};
pub use system::OdeSystem;
pub use trajectory::Trajectory;
pub use vector::mul_add;
