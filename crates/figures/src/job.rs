//! What a run of a registry entry gets and returns: the [`Job`] (parameters,
//! variant, resolution, output, progress, ledger, cancel flag), its
//! [`Quality`] and [`Scope`], [`Progress`] bars, and what it [`Produced`].

use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use model::{InitialState, Params, Variant};

use crate::error::FigureError;
use crate::output::Output;

/// Resolution of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Quality {
    /// Low resolution, seconds in total; used by tests.
    Quick,
    /// The resolution the committed figures are made at.
    Publication,
}

impl Quality {
    /// Lower-case name, as in captions, tables and the manifest.
    pub fn name(self) -> &'static str {
        match self {
            Quality::Quick => "quick",
            Quality::Publication => "publication",
        }
    }
}

/// Whether an entry is run once per selected variant or once for all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// Once per variant, files under `<out>/<variant>/`.
    PerVariant,
    /// Once, covering every selected variant (tables).
    AllVariants,
}

/// Progress reporting for long computations (stderr, hidden when stderr is
/// not a terminal).
#[derive(Debug, Clone)]
pub struct Progress {
    multi: MultiProgress,
}

impl Progress {
    /// Progress bars on stderr (drawn only on a terminal).
    pub fn stderr() -> Self {
        Self {
            multi: MultiProgress::with_draw_target(ProgressDrawTarget::stderr()),
        }
    }

    /// No output at all.
    pub fn hidden() -> Self {
        Self {
            multi: MultiProgress::with_draw_target(ProgressDrawTarget::hidden()),
        }
    }

    /// A bar of `len` units labelled `label`.
    pub fn bar(&self, len: u64, label: &str) -> ProgressBar {
        let style = ProgressStyle::with_template(
            "{prefix:>14} [{bar:30}] {pos}/{len} {msg} ({elapsed}, eta {eta})",
        )
        .map(|s| s.progress_chars("=> "))
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        let pb = self.multi.add(ProgressBar::new(len));
        pb.set_style(style);
        pb.set_prefix(label.to_string());
        pb
    }

    /// The underlying indicatif handle.
    pub fn multi(&self) -> &MultiProgress {
        &self.multi
    }

    /// Print a line without breaking the bars (plain stderr when hidden).
    pub fn println(&self, line: &str) {
        if self.multi.is_hidden() {
            eprintln!("{line}");
        } else {
            let _ = self.multi.println(line);
        }
    }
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
    pub ledger: &'a crate::ledger::Ledger,
    /// Set by Ctrl-C; long computations poll it and return
    /// [`FigureError::Cancelled`].
    pub cancel: &'a AtomicBool,
    /// Where figures keep the data the audit of the same run judges.
    pub evidence: &'a crate::evidence::EvidenceStore,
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

/// What a run produced: files (relative to the output root) and facts worth
/// recording in the manifest (e.g. an escape time).
#[derive(Debug, Clone, Default)]
pub struct Produced {
    /// Relative paths of the files written.
    pub files: Vec<String>,
    /// Figure-specific facts, as JSON.
    pub summary: serde_json::Map<String, serde_json::Value>,
}

/// A scratch output directory and the inputs of a [`Job`], for unit tests.
#[cfg(test)]
pub(crate) struct Scratch {
    /// The output root (a fresh temporary directory).
    pub out: Output,
    /// Hidden progress bars.
    pub progress: Progress,
    /// An empty ledger.
    pub ledger: crate::ledger::Ledger,
    /// The cancel flag.
    pub cancel: AtomicBool,
    /// The variants of an all-variant job.
    pub variants: [Variant; 2],
    /// The evidence store.
    pub evidence: crate::evidence::EvidenceStore,
}

#[cfg(test)]
impl Scratch {
    /// A fresh directory named after `name` and the process.
    pub fn new(name: &str) -> Self {
        let root = std::env::temp_dir().join(format!("{name}-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        Self {
            out: Output::new(root),
            progress: Progress::hidden(),
            ledger: crate::ledger::Ledger::default(),
            cancel: AtomicBool::new(false),
            variants: [Variant::Printed, Variant::DoubleWell],
            evidence: crate::evidence::EvidenceStore::new(),
        }
    }

    /// Run artifact `A` quickly for `variant` into this directory.
    pub fn run<A: crate::artifact::Artifact>(
        &self,
        variant: Variant,
    ) -> Result<Produced, FigureError> {
        crate::artifact::run::<A>(&self.job(variant))
    }

    /// The text of the file `rel` written here.
    pub fn read(&self, rel: &str) -> String {
        std::fs::read_to_string(self.out.path(rel)).unwrap()
    }

    /// A quick job for `variant` writing into this directory.
    pub fn job(&self, variant: Variant) -> Job<'_> {
        Job {
            params: Params::default(),
            initial: InitialState::PAPER,
            variant,
            variants: &self.variants,
            quality: Quality::Quick,
            out: &self.out,
            progress: &self.progress,
            ledger: &self.ledger,
            cancel: &self.cancel,
            evidence: &self.evidence,
        }
    }
}

#[cfg(test)]
impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(self.out.root());
    }
}
