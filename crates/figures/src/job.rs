//! What a run of a registry entry gets and returns: the [`Job`] (parameters,
//! variant, resolution, output, progress, ledger, cancel flag, the run's
//! evidence store), its [`Scope`], and what it [`Produced`].

use std::sync::atomic::{AtomicBool, Ordering};

use model::{InitialState, Params, Variant};

use crate::compute::branches::{self, VariantBranches};
use crate::compute::convergence::{self, VariantConvergence};
use crate::compute::curves::{self, VariantCurves};
use crate::compute::diagrams::{self, Panel};
use crate::compute::stability::{self, Continued};
use crate::compute::tangency::{self, Located};
use crate::error::FigureError;
use crate::evidence::EvidenceStore;
use crate::ledger::Ledger;
use crate::output::Output;
use crate::progress::Progress;
use crate::settings::{self, Quality};

/// Whether an entry is run once per selected variant or once for all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// Once per variant, files under `<out>/<variant>/`.
    PerVariant,
    /// Once, covering every selected variant (tables).
    AllVariants,
}

/// What one run of a registry entry gets.
#[derive(Debug)]
pub struct Job<'a> {
    /// Parameters (Table 1 unless overridden by `--params`).
    pub params: Params,
    /// The initial condition (the paper's unless overridden by `--params`).
    pub initial: InitialState,
    /// The variant, for [`Scope::PerVariant`] entries.
    pub variant: Variant,
    /// Every selected variant (for [`Scope::AllVariants`] entries).
    pub variants: &'a [Variant],
    /// Resolution.
    pub quality: Quality,
    /// Where files go.
    pub out: &'a Output,
    /// Progress bars.
    pub progress: &'a Progress,
    /// The paper's claims (`paper/claims.json`), for tables that put the
    /// paper's values beside computed ones.
    pub ledger: &'a Ledger,
    /// Set by Ctrl-C; long computations poll it and return
    /// [`FigureError::Cancelled`].
    pub cancel: &'a AtomicBool,
    /// Where figures keep the data the audit of the same run judges.
    pub evidence: &'a EvidenceStore,
}

impl Job<'_> {
    /// The parameters and the initial condition together, as a parameter
    /// file states them (and as tables record them).
    pub fn inputs(&self) -> model::Inputs {
        model::Inputs {
            params: self.params,
            initial: self.initial,
        }
    }

    /// [`FigureError::Cancelled`] once Ctrl-C was pressed.
    ///
    /// # Errors
    /// As described.
    pub fn check_cancelled(&self) -> Result<(), FigureError> {
        if self.cancel.load(Ordering::Relaxed) {
            Err(FigureError::Cancelled)
        } else {
            Ok(())
        }
    }

    /// `<variant>/<name>` for per-variant files.
    pub fn variant_file(&self, name: &str) -> String {
        format!("{}/{name}", self.variant.name())
    }
}

/// The data sets one figure or table reads from another's computation:
/// the run's, or computed with the owner's function and settings and kept
/// (so the numbers are the owner's either way).
impl Job<'_> {
    /// Figure 8's panels of `v`.
    ///
    /// # Errors
    /// As [`diagrams::compute`].
    pub fn diagrams(&self, v: Variant) -> Result<&Vec<Panel>, FigureError> {
        let s = settings::fig8::settings(self.quality);
        self.evidence.diagrams.of(v).or(|| {
            let x0 = self.initial.to_array();
            diagrams::compute(self.params, x0, v, s, self.progress, self.cancel)
        })
    }

    /// The continued branches of `v` (the `branches` figure's).
    ///
    /// # Errors
    /// As [`branches::compute`].
    pub fn branches(&self, v: Variant) -> Result<&VariantBranches, FigureError> {
        let s = settings::branches::settings(self.quality);
        self.evidence.branches.of(v).or(|| {
            let diagrams = self.diagrams(v)?;
            branches::compute(
                self.params,
                self.initial.to_array(),
                v,
                &s,
                diagrams,
                self.cancel,
            )
        })
    }

    /// The attractors of `v` continued in F with their basin shares (the
    /// `stability` artifact's), calling `tick` once per value and set.
    ///
    /// # Errors
    /// As [`stability::compute_with`].
    pub fn stability(&self, v: Variant, tick: &dyn Fn()) -> Result<&Continued, FigureError> {
        let s = settings::stability::settings(self.quality, v);
        self.evidence.stability.of(v).or(|| {
            let ctl = analysis::Control {
                cancel: Some(self.cancel),
                on_progress: None,
            };
            stability::compute_with(&self.inputs(), v, &s, &ctl, tick)
        })
    }

    /// The tangency of `v`'s saddle manifolds (the `stability` artifact's).
    ///
    /// # Errors
    /// Cancellation ([`tangency::compute_or_reason`]).
    pub fn tangency(&self, v: Variant) -> Result<&Located, FigureError> {
        self.evidence.tangency.of(v).or(|| {
            let ctl = analysis::Control {
                cancel: Some(self.cancel),
                on_progress: None,
            };
            tangency::compute_or_reason(&self.params, v, self.quality, &ctl)
        })
    }

    /// The bifurcation curves of `v` over its planes (the `curves`
    /// artifact's, drawn on the planes).
    ///
    /// # Errors
    /// As [`curves::compute`] and [`Job::branches`].
    pub fn curves(&self, v: Variant) -> Result<&VariantCurves, FigureError> {
        let s = settings::curves::settings(self.quality);
        self.evidence.curves.of(v).or(|| {
            let branches = self.branches(v)?;
            curves::compute(self.params, v, &s, branches, self.cancel)
        })
    }

    /// The convergence ladders of every variant (the convergence table's).
    ///
    /// # Errors
    /// As [`convergence::compute_at`].
    pub fn convergence(&self) -> Result<&Vec<VariantConvergence>, FigureError> {
        let x0 = self.initial.to_array();
        self.evidence.convergence.or(|| {
            let label = "convergence";
            convergence::compute_at(
                &self.params,
                x0,
                &Variant::ALL,
                self.quality,
                self.progress,
                label,
                self.cancel,
            )
        })
    }
}

/// What a run produced: files (relative to the output root) and facts worth
/// recording in the manifest (e.g. an escape time).
#[derive(Debug, Clone, Default)]
pub struct Produced {
    /// Relative paths of the files written.
    pub files: Vec<String>,
    /// Figure-specific facts, as JSON.
    pub summary: serde_json::Map<String, serde_json::Value>,
}
