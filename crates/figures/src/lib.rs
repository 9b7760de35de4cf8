//! The paper's figures and tables.
//!
//! One module per figure, named after the paper's figure; each defines one
//! [`Artifact`] (settings per quality, a typed computation, a drawing that
//! writes the files and returns a typed summary), listed in [`FIGURES`] as
//! [`run`]`::<A>`, which `cargo xtask figures` walks. A module computes
//! with `model` and `analysis`, writes a CSV of exactly what it plots
//! beside a PNG (and SVG where sensible) through [`Output`], whose writes
//! are atomic, and returns what it wrote for the manifest.
//!
//! The modules form layers, each using only those below it (stated in
//! ARCHITECTURE.md and checked by the workspace's layering test):
//!
//! 1. [`text`], [`csv`], [`ledger`], [`settings`] and the progress bars:
//!    number formats, data files, the paper's claims, every resolution;
//! 2. the error type; then [`budget`] and the atomic [`Output`]; then the
//!    plotting kit [`plot`];
//! 3. [`compute`]: the computations figures and the audit share, each data
//!    set with its types, its one function and its CSV;
//! 4. [`evidence`]: the run's [`EvidenceStore`] of that data;
//! 5. the [`Job`] an entry runs with, and [`artifact`]: the interface and
//!    the pieces artifacts write alike;
//! 6. the figure and table modules below, none of which imports another;
//! 7. [`audit`], which judges the paper's claims on the same data;
//! 8. the registry [`FIGURES`].
//!
//! | id | module | artifact | reproduces |
//! |---|---|---|---|
//! | `tables` | [`table_equilibria`] | [`EquilibriumTables`](table_equilibria::EquilibriumTables) | equilibrium section: equilibria, eigenvalues, stability, divergence |
//! | `convergence` | [`table_convergence`] | [`ConvergenceTable`](table_convergence::ConvergenceTable) | beyond the paper: the Table 1 exponents and escape times on a ladder of integrators |
//! | `lyapunov` | [`table_lyapunov`] | [`LyapunovTable`](table_lyapunov::LyapunovTable) | Lyapunov spectra and Kaplan–Yorke dimension, every variant |
//! | `fig4` | [`fig4_time_series`] | [`Fig4`](fig4_time_series::Fig4) | Figure 4, time series |
//! | `fig5` | [`fig5_phase_portraits`] | [`Fig5`](fig5_phase_portraits::Fig5) | Figure 5, the six phase portraits |
//! | `fig6` | [`fig6_sensitivity`] | [`Fig6`](fig6_sensitivity::Fig6) | Figure 6, sensitivity to initial conditions |
//! | `fig7` | [`fig7_lyapunov_sweeps`] | [`Fig7`](fig7_lyapunov_sweeps::Fig7) | Figure 7, Lyapunov spectrum versus parameters |
//! | `fig8` | [`fig8_bifurcation`] | [`Fig8`](fig8_bifurcation::Fig8) | Figure 8, bifurcation diagrams |
//! | `basins` | [`basins`](mod@basins) | [`Basins`](basins::Basins) | beyond the paper: basins and safe-basin erosion of the printed equations |
//! | `branches` | [`branches`] | [`Branches`](branches::Branches) | beyond the paper: Figure 8's four panels with the continued periodic-orbit branches and their bifurcation points |
//! | `bifurcations` | [`table_bifurcations`] | [`BifurcationTable`](table_bifurcations::BifurcationTable) | beyond the paper: every located bifurcation point of the branches, every variant |
//! | `planes` | [`planes`] | [`Planes`](planes::Planes) | beyond the paper: λ1, class, period and escape over the (F, ω) and (Kc, ωs) planes, with the Figure 7 and 8 slices |
#![warn(missing_docs)]

pub mod artifact;
pub mod audit;
pub mod basins;
pub mod branches;
pub mod budget;
pub mod compute;
pub mod csv;
pub mod curves;
mod error;
pub mod evidence;
pub mod fig4_time_series;
pub mod fig5_phase_portraits;
pub mod fig6_sensitivity;
pub mod fig7_convergence;
pub mod fig7_lyapunov_sweeps;
pub mod fig8_bifurcation;
mod job;
pub mod ledger;
mod output;
pub mod planes;
pub mod plot;
mod progress;
mod registry;
pub mod settings;
pub mod stability;
pub mod table_bifurcations;
pub mod table_convergence;
pub mod table_equilibria;
pub mod table_lyapunov;
pub mod text;

pub use artifact::{run, Artifact};
pub use error::{BudgetExceeded, FigureError};
pub use evidence::EvidenceStore;
pub use job::{Job, Produced, Scope};
pub use output::{Output, TEMP_PREFIX};
pub use progress::Progress;
pub use registry::{figure, FigureSpec, FIGURES};
pub use settings::Quality;
