//! The unit tests' scratch output directory and quick [`Job`]: run an
//! artifact and read back the files it wrote.

use std::sync::atomic::AtomicBool;

use model::{InitialState, Params, Variant};

use super::Artifact;
use crate::error::FigureError;
use crate::evidence::EvidenceStore;
use crate::job::{Job, Produced};
use crate::ledger::Ledger;
use crate::output::Output;
use crate::progress::Progress;
use crate::settings::Quality;

/// A scratch output directory and the inputs of a [`Job`], for unit tests.
pub(crate) struct Scratch {
    /// The output root (a fresh temporary directory).
    pub out: Output,
    /// Hidden progress bars.
    pub progress: Progress,
    /// An empty ledger.
    pub ledger: Ledger,
    /// The cancel flag.
    pub cancel: AtomicBool,
    /// The variants of an all-variant job.
    pub variants: [Variant; 2],
    /// The evidence store.
    pub evidence: EvidenceStore,
}

impl Scratch {
    /// A fresh directory named after `name` and the process.
    pub fn new(name: &str) -> Self {
        let root = std::env::temp_dir().join(format!("{name}-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        Self {
            out: Output::new(root),
            progress: Progress::hidden(),
            ledger: Ledger::default(),
            cancel: AtomicBool::new(false),
            variants: [Variant::Printed, Variant::DoubleWell],
            evidence: EvidenceStore::new(),
        }
    }

    /// Run artifact `A` quickly for `variant` into this directory.
    pub fn run<A: Artifact>(&self, variant: Variant) -> Result<Produced, FigureError> {
        super::run::<A>(&self.job(variant))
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

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(self.out.root());
    }
}
