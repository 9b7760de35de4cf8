//! The computations the figures, the tables and the audit share: per data
//! set its types, the one function that computes it from the inputs and
//! the settings, and the CSV that holds it where the figure's own file and
//! the audit's evidence file are the same. A figure or table module draws
//! and tabulates this data; the audit judges it; the run's
//! [`EvidenceStore`](crate::evidence::EvidenceStore) keeps each set once.
//!
//! | module | data | drawn or tabulated by |
//! |---|---|---|
//! | [`sweeps`] | Figure 7's Lyapunov spectra along four parameters | `fig7` |
//! | [`diagrams`] | Figure 8's classified orbit diagrams | `fig8`, `branches` |
//! | [`spectra`] | the Table 1 spectra, forced and autonomous | `lyapunov` |
//! | [`convergence`] | the Table 1 spectra and escape times on the integrator ladder | `convergence`, `lyapunov` |
//! | [`spots`] | Figure 7's spot values on the ladder | `fig7_convergence` |
//! | [`basin_maps`] | the basin maps and the safe-basin erosion | `basins` |
//! | [`branches`] | the continued periodic-orbit branches | `branches`, `bifurcations` |
//! | [`point_ladders`] | their located points on the ladder | `bifurcations` |
//! | [`planes`] | the two-parameter planes | `planes` |
//! | [`curves`] | the bifurcation curves in the planes' two parameters | `curves`, `planes` |
//! | [`stability`] | the attractors continued in F with their Monte-Carlo basin shares | `stability`, the audit |
//! | [`tangency`] | the tangency of the saddle's manifolds, its rungs, Melnikov's threshold | `stability`, the audit |
//!
//! [`family`] holds the one-parameter families of the model that the
//! sweeps and the branches continue in. The family uses the settings, the
//! progress bars, the CSV writer, the number formats and the budget's run
//! caps; never a figure or table module, the job, the store or the audit.

pub mod basin_maps;
pub mod branches;
pub mod convergence;
pub mod curves;
pub mod diagrams;
pub mod family;
pub mod planes;
pub mod point_ladders;
pub mod spectra;
pub mod spots;
pub mod stability;
pub mod sweeps;
pub mod tangency;
