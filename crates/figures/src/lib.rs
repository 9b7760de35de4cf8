//! The paper's figures and tables.
//!
//! One module per figure, named after the paper's figure; each is listed
//! in [`FIGURES`], which `cargo xtask figures` walks. A module computes
//! with `model` and `analysis`, writes a CSV of exactly what it plots
//! beside a PNG (and SVG where sensible) through [`Output`], whose writes
//! are atomic, and returns what it wrote for the manifest.
//!
//! | id | module | reproduces |
//! |---|---|---|
//! | `tables` | [`table_equilibria`] | equilibrium section: equilibria, eigenvalues, stability, divergence |
//! | `lyapunov` | [`table_lyapunov`] | Lyapunov spectra and Kaplan–Yorke dimension, every variant |
//! | `fig4` | [`fig4_time_series`] | Figure 4, time series |
//! | `fig5` | [`fig5_phase_portraits`] | Figure 5, the six phase portraits |
//! | `fig6` | [`fig6_sensitivity`] | Figure 6, sensitivity to initial conditions |
//! | `fig7` | [`fig7_lyapunov_sweeps`] | Figure 7, Lyapunov spectrum versus parameters |
//! | `fig8` | [`fig8_bifurcation`] | Figure 8, bifurcation diagrams |
#![warn(missing_docs)]

pub mod artifact;
pub mod audit;
pub mod csv;
mod error;
pub mod fig4_time_series;
pub mod fig5_phase_portraits;
pub mod fig6_sensitivity;
pub mod fig7_lyapunov_sweeps;
pub mod fig8_bifurcation;
mod job;
pub mod ledger;
mod output;
pub mod plot;
mod registry;
pub mod settings;
pub mod table_equilibria;
pub mod table_lyapunov;
pub mod text;

pub use artifact::{run, Artifact};
pub use error::FigureError;
pub use job::{Job, Produced, Progress, Quality, Scope};
pub use output::{Output, TEMP_PREFIX};
pub use registry::{figure, FigureSpec, FIGURES};
