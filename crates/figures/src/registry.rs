//! The list of everything `cargo xtask figures` produces, and the job
//! description each entry is run with.

use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use model::{Params, Variant};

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
}

impl Job<'_> {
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

/// One entry of the registry.
#[derive(Debug, Clone, Copy)]
pub struct FigureSpec {
    /// Identifier used by `--only` and in the manifest, e.g. `"fig4"`.
    pub id: &'static str,
    /// What of the paper it reproduces.
    pub reproduces: &'static str,
    /// Per variant or once.
    pub scope: Scope,
    /// Compute and write.
    pub run: fn(&Job<'_>) -> Result<Produced, FigureError>,
}

/// Everything `cargo xtask figures` makes, in order.
pub const FIGURES: &[FigureSpec] = &[
    FigureSpec {
        id: "tables",
        reproduces: crate::table_equilibria::REPRODUCES,
        scope: Scope::AllVariants,
        run: crate::table_equilibria::run,
    },
    FigureSpec {
        id: "lyapunov",
        reproduces: crate::table_lyapunov::REPRODUCES,
        scope: Scope::AllVariants,
        run: crate::table_lyapunov::run,
    },
    FigureSpec {
        id: "fig4",
        reproduces: crate::fig4_time_series::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig4_time_series::run,
    },
    FigureSpec {
        id: "fig5",
        reproduces: crate::fig5_phase_portraits::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig5_phase_portraits::run,
    },
    FigureSpec {
        id: "fig6",
        reproduces: crate::fig6_sensitivity::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig6_sensitivity::run,
    },
    FigureSpec {
        id: "fig7",
        reproduces: crate::fig7_lyapunov_sweeps::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig7_lyapunov_sweeps::run,
    },
    FigureSpec {
        id: "fig8",
        reproduces: crate::fig8_bifurcation::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig8_bifurcation::run,
    },
];

/// Look an entry up by id.
pub fn figure(id: &str) -> Option<&'static FigureSpec> {
    FIGURES.iter().find(|f| f.id == id)
}
