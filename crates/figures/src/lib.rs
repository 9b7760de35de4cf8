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
//! | `fig4` | [`fig4_time_series`] | Figure 4, time series |
//! | `fig5` | [`fig5_phase_portraits`] | Figure 5, the six phase portraits |
//! | `fig8` | [`fig8_bifurcation`] | Figure 8, bifurcation diagrams |
#![warn(missing_docs)]

pub mod csv;
mod error;
pub mod fig4_time_series;
pub mod fig5_phase_portraits;
pub mod fig8_bifurcation;
pub mod ledger;
mod output;
pub mod plot;
mod registry;
pub mod table_equilibria;
pub mod text;

pub use error::FigureError;
pub use output::{Output, TEMP_PREFIX};
pub use registry::{figure, FigureSpec, Job, Produced, Progress, Quality, Scope, FIGURES};
