//! Generic tools for the numerical study of ODE systems `ẋ = f(t, x)`:
//!
//! The crate is built in families, one folder each, layered bottom to top:
//! a family uses only the families above it in this table (checked by
//! the workspace's `tests/layering.rs` against ARCHITECTURE.md).
//!
//! | family | what it holds |
//! |---|---|
//! | [`base`] | errors, cancel and progress ([`Control`]), deterministic parallel [`sweep`]s, a seeded generator, small dense linear algebra, packed lane arithmetic ([`lane_ops`]) |
//! | [`system`] | capability traits: [`OdeSystem`] (right-hand side, forcing period, `sin`/`cos` fast path), [`Jacobian`] (and tangent map), [`TimeDerivative`]; the [`FiniteDifference`] adapter |
//! | [`integrate`] | one [`Stepper`] abstraction: fixed-step [`rk4`](fn@rk4), adaptive [`dopri5`](fn@dopri5) with [`DenseOutput`], state + tangent vectors ([`TangentStepper`], [`Dopri5TangentStepper`]); `L` trajectories in SIMD lanes ([`Ensemble`], [`EnsembleTangent`]); typed escapes, detected once in [`EscapeBound::step`] |
//! | [`local`] | [`find_equilibria`] by Newton from a grid, faer [`eigenvalues`] with a deterministic order and their classification, [`divergence`](fn@divergence), [`match_distance`] |
//! | [`spectrum`] | Benettin/QR [`lyapunov_spectrum`] with batch-means uncertainty, autonomous extension, target precision; [`kaplan_yorke_dimension`] with its uncertainty; the [`zero_one_test`] for chaos |
//! | [`orbits`] | one recorded run ([`orbit`](fn@orbit): maxima, stroboscopic section, label) on its step grid ([`orbit_grid`]); Hermite maxima; [`detect_period`] |
//! | [`periodic`] | the stroboscopic map with its monodromy matrix ([`strobe_map`], [`monodromy`]); Newton shooting for period-`k` orbits with Floquet multipliers and the Liouville check ([`periodic_orbit`](fn@periodic_orbit)); pseudo-arclength [`continue_orbit`] with fold, period-doubling and Neimark–Sacker points located; branch switching along [`period_doubling_cascade`]s with Feigenbaum ratios |
//! | [`classify`](mod@classify) | the class of one run with its evidence and the one [`ClassRule`] ([`classified_orbit`]) |
//! | [`sweeps`] | [`orbit_diagram`](fn@orbit_diagram)s with start policies, the [`classified_orbit_diagram`], two-parameter planes ([`Plane`]) on ensemble lanes, shards `K/N` and their [`merge`] |
//! | [`basins`](mod@basins) | [`basins`](fn@basins) of attraction on a slice of initial states, with attractors matched on the fly ([`BasinMap`]); fractions, entropy, uncertainty exponent, integrity; Monte-Carlo [`basin_stability`] of a [`StateBox`]; the [`global_continuation`] of attractors across a parameter |
//! | [`manifolds`] | a period-1 [`Saddle`] of the stroboscopic map continued in a parameter; the [`unstable_branch`] of its unstable manifold, refined; the first crossing ([`locate_tangency`]); the Melnikov threshold of a forced Duffing oscillator ([`MelnikovDuffing`]) |
//! | [`evidence`] | a quantity recomputed on a ladder of integrators ([`convergence_study`]): observed order, Richardson error, agreement within errors; [`exit_time`]s |
//!
//! Every public item is re-exported here at the root (`analysis::rk4`,
//! `analysis::BasinMap`, ...): that is the API; the family paths are for
//! reading. One example per family, each a doc test, is in the
//! workspace's `docs/analysis.md`; how code written against an earlier
//! version moves is in `CHANGELOG.md`.
//!
//! Everything here is generic over the traits of [`system`]; this crate
//! knows nothing about any particular model and never touches files. A
//! user who writes only `rhs` can integrate at once, and gets every
//! algorithm that needs a Jacobian through [`FiniteDifference`].
//!
//! ```
//! use analysis::{rk4, OdeSystem, Rk4Options, Stepper};
//!
//! /// Harmonic oscillator x'' = -x.
//! struct Oscillator;
//! impl OdeSystem<2> for Oscillator {
//!     fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] { [x[1], -x[0]] }
//! }
//!
//! let opts = Rk4Options { duration: 3.0, ..Default::default() };
//! let run = rk4(&Oscillator, 0.0, [1.0, 0.0], &opts).unwrap();
//! let (t, x) = run.last().unwrap();
//! assert!((x[0] - t.cos()).abs() < 1e-9); // x(t) = cos t
//! ```
#![warn(missing_docs)]

/// The examples of `docs/analysis.md`, one per family, compiled and run as
/// doc tests.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/analysis.md")]
pub struct DocsAnalysisExamples;

pub mod base;
pub mod basins;
pub mod certify;
pub mod classify;
pub mod evidence;
pub mod integrate;
pub mod local;
pub mod manifolds;
pub mod orbits;
pub mod periodic;
pub mod spectrum;
pub mod sweeps;
pub mod system;

pub use base::control::{Cancelled, Control, interrupt_flag, interrupted};
pub use base::error::AnalysisError;
pub use base::lane_ops;
pub use base::qr::{orthonormalise_columns, qr_mgs};
pub use base::random::{SplitMix64, random_orthonormal};
pub use base::sweep::{Direction, continuation, linspace, sweep};
pub use base::vector::mul_add;
pub use basins::attractor::{
    Attractor, BASIN_LANES, BasinLabel, BasinMap, BasinPoint, Cell, UndecidedReason,
};
pub use basins::capture::BasinOutcome;
pub use basins::cells::features;
pub use basins::global_continuation::{
    GlobalContinuation, GlobalValue, Lifetime, MatchOptions, global_continuation,
    global_continuation_shard, match_attractors, section_distance,
};
pub use basins::initial_states::InitialStates;
pub use basins::map::{basin_shard, basin_shard_lanes, basins, basins_lanes, finish_basins};
pub use basins::measures::{
    BasinFractions, Fraction, Integrity, Uncertainty, basin_entropy, basin_fractions,
    distance_to_unsafe, fraction, integrity, uncertainty_exponent,
};
pub use basins::options::{BasinOptions, FeatureMatching};
pub use basins::slice::{Slice, SliceAxis};
pub use basins::stability::{
    BasinStability, StabilityShard, basin_stability, basin_stability_lanes, basin_stability_shard,
    basin_stability_shard_lanes, continuation_seeds, finish_basin_stability,
};
pub use basins::state_box::{MAX_SAMPLES, StateBox};
pub use certify::certified_class::{
    CertifiedClass, ChaosCertificate, Check, Disagreement, TorusCertificate, Uncertain,
};
pub use certify::certified_orbit::{
    CertifiedOrbit, RunRecord, certified_orbit, certify_classified, certify_record, round_options,
};
pub use certify::decide::{Facts, decide};
pub use certify::options::{CertifyOptions, PeriodicCertifyOptions, TorusOptions};
pub use certify::periodic_certificate::{
    NotPeriodic, PeriodicCertificate, PeriodicFacts, certify_periodic, propose_periods,
};
pub use certify::torus::{TorusEvidence, torus_evidence};
pub use classify::classified_orbit::{ClassifiedOrbit, ClassifyOptions, classified_orbit};
pub use classify::rule::{AttractorClass, ClassRule, Evidence, Lambda1, Undecided, exponent_sign};
pub use evidence::convergence::{
    Agreement, ConvergenceOptions, ConvergenceStudy, Estimate, Integrator, QuantityConvergence,
    QuantityKind, convergence_study, observed_order,
};
pub use evidence::exit_time::{ExitTimeOptions, exit_time};
pub use integrate::dopri5::{Dopri5Options, Dopri5Stepper, Dopri5Tolerances, dopri5};
pub use integrate::ensemble::lanes::{
    LaneJacobian, LaneSystem, Lanes, PerLane, from_lanes, per_component, per_lane, to_lanes,
};
pub use integrate::ensemble::options::EnsembleOptions;
pub use integrate::ensemble::scalar_tangent::ScalarTangent;
pub use integrate::ensemble::state::Ensemble;
pub use integrate::ensemble::tangent::EnsembleTangent;
pub use integrate::escape::EscapeBound;
pub use integrate::outcome::{Escape, EscapeReason, Outcome};
pub use integrate::rk4::{PHASE_RESYNC_STEPS, Rk4Options, Rk4Stepper, rk4, rk4_step};
pub use integrate::stepper::{DenseOutput, Stepper, steps_for};
pub use integrate::tangent::{Extended, TangentSpace, TangentStepper, Variational};
pub use integrate::tangent_dopri5::Dopri5TangentStepper;
pub use integrate::trajectory::Trajectory;
pub use local::divergence::divergence;
pub use local::eigen::{
    Classification, Complex, EigenError, Kind, ZERO_TOL, classify, eigenvalues,
};
pub use local::equilibria::{EquilibriumOptions, FoundEquilibrium, find_equilibria};
pub use local::matching::match_distance;
pub use manifolds::melnikov::{MelnikovDuffing, Separatrix};
pub use manifolds::saddle::{Saddle, SaddleOptions, continue_saddle, saddle_orbit};
pub use manifolds::tangency::{Tangency, TangencyOptions, crosses_at_ends, locate_tangency};
pub use manifolds::unstable_manifold::{
    Crossing, ManifoldBranch, ManifoldOptions, unstable_branch,
};
pub use orbits::extrema::{Maximum, locate_maximum};
pub use orbits::grid::{OrbitGrid, OrbitIntegrator, OrbitOptions, WindowUnit, orbit_grid};
pub use orbits::orbit::{Orbit, orbit};
pub use orbits::period::{LabelRun, OrbitLabel, detect_period, label_runs};
pub use periodic::bifurcation_points::{BifurcationKind, BifurcationPoint, TestFunctions};
pub use periodic::branch_switch::{
    COLLAPSE_TOL, Collapse, SwitchError, SwitchedOrbit, switch_branch, switch_branch_pair,
};
pub use periodic::cascade::{
    Cascade, CascadeOptions, CascadeStop, period_doubling_cascade, period_doubling_cascade_from,
    period_doubling_cascade_with,
};
pub use periodic::continuation::branch::{Branch, BranchPoint, StopReason};
pub use periodic::continuation::continue_orbit::{continue_orbit, continue_orbit_with};
pub use periodic::continuation::options::{ContinuationOptions, FD_REFINEMENTS};
pub use periodic::continuation::relocate::{RelocateError, relocate_bifurcation};
pub use periodic::monodromy::{Monodromy, monodromy};
pub use periodic::periodic_orbit::{
    Liouville, PeriodicOrbit, PeriodicOrbitError, PeriodicOrbitOptions, Shooting,
    floquet_multipliers,
};
pub use periodic::periodic_schur::product_multipliers;
pub use periodic::shooting::periodic_orbit;
pub use periodic::strobe::{
    Advanced, StrobeGrid, StrobeIntegrator, StrobeOptions, advance_periods, strobe_map,
};
pub use periodic::symmetry::{SYMMETRY_TOL, is_symmetric, symmetry_distance};
pub use periodic::two_parameter::codim2::{Codim2Kind, Codim2Point};
pub use periodic::two_parameter::curve::{BifurcationCurve, CurvePoint, CurveStop, continue_curve};
pub use periodic::two_parameter::locate::LOCATE_TOL;
pub use periodic::two_parameter::options::CurveOptions;
pub use periodic::winding::Winding;
pub use spectrum::kaplan_yorke::{
    kaplan_yorke_by_signs, kaplan_yorke_dimension, kaplan_yorke_with_uncertainty,
};
pub use spectrum::lyapunov::benettin::{
    lyapunov_spectrum, lyapunov_spectrum_extended, lyapunov_spectrum_extended_with,
    lyapunov_spectrum_with,
};
pub use spectrum::lyapunov::options::{
    InitialBasis, LyapunovOptions, PrecisionTarget, TangentIntegrator, WindowStop,
};
pub use spectrum::lyapunov::spectrum::{HistoryPoint, LyapunovOutcome, LyapunovSpectrum};
pub use spectrum::zero_one::statistic::{
    ZeroOne, ZeroOneOptions, zero_one_test, zero_one_test_direct,
};
pub use sweeps::certified_diagram::{CertifiedDiagramOptions, certified_orbit_diagram};
pub use sweeps::classified_diagram::{ClassifiedDiagramOptions, classified_orbit_diagram};
pub use sweeps::orbit_diagram::{OrbitDiagramOptions, StartPolicy, orbit_diagram};
pub use sweeps::plane::{BLOCK, LANES, Plane, PlaneOptions, PlanePoint};
pub use sweeps::plane_grid::{Axis, PlaneGrid};
pub use sweeps::shard::{Shard, ShardError, ShardPart, merge, merge_with};
pub use system::finite_difference::FiniteDifference;
pub use system::finite_difference::{jacobian_error, jacobian_fd};
pub use system::traits::{Jacobian, OdeSystem, TimeDerivative};
