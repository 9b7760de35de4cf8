//! The data the audit judges, computed once per run: Figure 7's sweeps,
//! Figure 8's classified orbit diagrams, the Lyapunov table's spectra, the
//! convergence ladders, the basin maps, the continued branches and their
//! located points on the ladder, and the planes.
//!
//! A `cargo xtask figures` run hands one [`EvidenceStore`] to every job and
//! then to the audit: each figure keeps what it computed, and the audit reads
//! it instead of computing it again (at the figure's own, publication,
//! resolution). What no figure of the run computed (a variant outside the
//! figure set, or a standalone `cargo xtask audit`) the audit computes with
//! the same function and the same settings, so the numbers are the same.
//! [`write_evidence`] (`files.rs`) writes that data for a variant without
//! committed figures as compact files, so that every verdict has data a
//! reader can open; `kept.rs` is the once-per-run cell.
//!
//! The family holds the types of [`crate::compute`] and writes through the
//! atomic [`Output`](crate::Output); the job, every figure and the audit
//! use it.

mod files;
mod kept;

pub use files::{on_attractor_dir, write_evidence, write_evidence_in, EVIDENCE_DIR};
pub use kept::{Kept, PerVariant};

use model::Variant;

use crate::compute::basin_maps::BasinData;
use crate::compute::branches::VariantBranches;
use crate::compute::convergence::VariantConvergence;
use crate::compute::curves::VariantCurves;
use crate::compute::diagrams::Panel;
use crate::compute::planes::PlaneData;
use crate::compute::point_ladders::PointLadder;
use crate::compute::spectra::VariantSpectra;
use crate::compute::spots::Spot;
use crate::compute::stability::Continued;
use crate::compute::sweeps::PanelResult;
use crate::compute::tangency::Located;

/// Each data set of a run, kept at most once (per variant where the
/// figure is per variant).
#[derive(Debug, Default)]
pub struct EvidenceStore {
    /// Figure 7's sweeps.
    pub sweeps: PerVariant<Vec<PanelResult>>,
    /// Figure 8's classified orbit diagrams.
    pub diagrams: PerVariant<Vec<Panel>>,
    /// The Lyapunov table's spectra, every variant.
    pub spectra: Kept<Vec<VariantSpectra>>,
    /// The convergence table's ladders, every variant.
    pub convergence: Kept<Vec<VariantConvergence>>,
    /// The basin maps of the printed equations (and the double well's).
    pub basin_maps: Kept<BasinData>,
    /// The continued branches (the `branches` figure, the `bifurcations`
    /// table and the audit read the same).
    pub branches: PerVariant<VariantBranches>,
    /// Every located bifurcation point of every variant on the ladder.
    pub point_ladders: Kept<Vec<PointLadder>>,
    /// Figure 7's spot values on the ladder, every variant.
    pub spots: Kept<Vec<Spot>>,
    /// The planes.
    pub planes: PerVariant<Vec<PlaneData>>,
    /// The bifurcation curves over the planes (the `curves` artifact and
    /// the `planes` figure read the same).
    pub curves: PerVariant<VariantCurves>,
    /// The planes on every
    /// [`RUNG_STRIDE`](crate::settings::planes::RUNG_STRIDE)-th value of
    /// each axis with their RK4 step bound halved (the audit's rung).
    pub planes_half_step: PerVariant<Vec<PlaneData>>,
    /// The attractors continued in F with their basin shares (the
    /// `stability` artifact and the audit read the same).
    pub stability: PerVariant<Continued>,
    /// The tangency of the saddle's manifolds (the `stability` artifact and
    /// the audit read the same).
    pub tangency: PerVariant<Located>,
    /// The evidence of the audit's second reading of a variant, from a
    /// point of its bounded Table 1 attractor (its own runs, sweeps and
    /// planes, from that point): filled by the audit's evidence step,
    /// read by its judging.
    pub on_attractor: PerVariant<Box<EvidenceStore>>,
}

impl EvidenceStore {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// The (initially empty) store of the second reading of `v`
    /// ([`EvidenceStore::on_attractor`]).
    pub fn on_attractor_of(&self, v: Variant) -> &EvidenceStore {
        self.on_attractor.of(v).or_default()
    }

    /// Whether Figure 7 and Figure 8 of `v` were kept by figures of this
    /// run.
    pub fn has_figures(&self, v: Variant) -> bool {
        self.sweeps.of(v).get().is_some() && self.diagrams.of(v).get().is_some()
    }
}
