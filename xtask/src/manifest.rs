//! `manifest.json`: one entry per artifact, tracing every file to the
//! code revision, parameters and settings that made it; and the one-entry
//! manifest beside a plane file ([`manifest_name`]).

use serde::{Deserialize, Serialize};

use crate::paths;

/// The manifest of an output directory.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct Manifest {
    /// The command that writes it.
    pub generated_by: String,
    /// One entry per (id, variant).
    pub artifacts: Vec<Entry>,
    /// The artifacts (`id/variant`) the run writing this manifest was asked
    /// for and has not written: while it runs, what is still to come; after
    /// a stop (a signal, a failure, a `kill -9`), what it did not write.
    /// Empty (and not written out) once a run finished.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub not_written: Vec<String>,
}

/// One artifact: a figure for one variant, or a table.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Entry {
    /// Registry id, e.g. `fig4`.
    pub id: String,
    /// Variant name, or `"all"` for entries covering every selected variant.
    pub variant: String,
    /// What of the paper it reproduces.
    pub reproduces: String,
    /// Files, relative to the output directory.
    pub files: Vec<String>,
    /// Every parameter, as used.
    pub parameters: serde_json::Value,
    /// `quick` or `publication`.
    pub quality: String,
    /// Wall time to produce it.
    pub seconds: f64,
    /// `git rev-parse HEAD` at the start of the run (`-dirty` if tracked
    /// files had uncommitted changes), or `unknown`.
    pub git_revision: String,
    /// Figure-specific facts (escape time, …).
    #[serde(default)]
    pub summary: serde_json::Map<String, serde_json::Value>,
}

impl Manifest {
    /// Parse, or `None` if the text is not a manifest (it is then rebuilt).
    pub fn parse(text: &str) -> Option<Manifest> {
        serde_json::from_str(text).ok()
    }

    /// Replace the entry with the same `(id, variant)`, or add it.
    pub fn upsert(&mut self, entry: Entry) {
        match self
            .artifacts
            .iter_mut()
            .find(|e| e.id == entry.id && e.variant == entry.variant)
        {
            Some(slot) => *slot = entry,
            None => self.artifacts.push(entry),
        }
    }

    /// Drop the entry of `(id, variant)`, if any: done before an artifact
    /// writes its files, so that no entry ever claims a file that another
    /// run may have half replaced.
    pub fn forget(&mut self, id: &str, variant: &str) {
        self.artifacts
            .retain(|e| !(e.id == id && e.variant == variant));
    }

    /// Order entries by registry position, then variant name, then id.
    pub fn sort(&mut self) {
        let pos = |id: &str| {
            figures::FIGURES
                .iter()
                .position(|f| f.id == id)
                .unwrap_or(usize::MAX)
        };
        // the audit's two entries (its evidence and its judging) are not
        // figures: by id after them
        self.artifacts
            .sort_by(|a, b| (pos(&a.id), &a.variant, &a.id).cmp(&(pos(&b.id), &b.variant, &b.id)));
    }

    /// Pretty JSON with a trailing newline.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("manifest serialises") + "\n"
    }
}

/// The manifest beside plane file `name`: `NAME.manifest.json` (`NAME`
/// without its extension).
pub fn manifest_name(name: &str) -> String {
    let stem = std::path::Path::new(name)
        .file_stem()
        .map_or_else(|| name.to_string(), |s| s.to_string_lossy().into_owned());
    format!("{stem}.manifest.json")
}

/// [`git_revision`] of this workspace ([`paths::workspace_root`]).
pub fn workspace_revision() -> String {
    git_revision(&paths::workspace_root())
}

/// The git revision of the workspace, `-dirty` if tracked files changed.
pub fn git_revision(root: &std::path::Path) -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(root)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match git(&["rev-parse", "HEAD"]) {
        Some(rev) if !rev.is_empty() => {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty {
                format!("{rev}-dirty")
            } else {
                rev
            }
        }
        _ => "unknown".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A manifest whose summary holds `values`, as a run writes it.
    fn with_summary(values: &[f64]) -> Manifest {
        let mut summary = serde_json::Map::new();
        for (i, v) in values.iter().enumerate() {
            summary.insert(format!("v{i}"), (*v).into());
        }
        Manifest {
            generated_by: "cargo xtask figures".into(),
            artifacts: vec![Entry {
                id: "fig7".into(),
                variant: "printed".into(),
                reproduces: String::new(),
                files: vec![],
                parameters: serde_json::to_value(model::Params::default()).unwrap(),
                quality: "quick".into(),
                seconds: 0.123,
                git_revision: "unknown".into(),
                summary,
            }],
            not_written: Vec::new(),
        }
    }

    #[test]
    fn a_manifest_read_back_is_written_with_the_same_text() {
        use proptest::prelude::*;
        use proptest::test_runner::{Config, RngSeed, TestRunner};

        let round_trips = |values: &[f64]| {
            let text = with_summary(values).to_json();
            let again = Manifest::parse(&text).expect("parses").to_json();
            text == again
        };
        // the number an `--only` run moved by one ulp, and others
        assert!(round_trips(&[
            0.182_321_667_574_483_98,
            0.051_000_000_000_000_004,
            1e-300
        ]));
        // then summaries of numbers of every magnitude and of every
        // finite bit pattern (subnormals, signed zeros)
        use proptest::num::f64::{NEGATIVE, NORMAL, POSITIVE, SUBNORMAL, ZERO};
        let number = prop_oneof![
            (-300.0..300.0f64, -1.0..1.0f64).prop_map(|(e, m)| 10f64.powf(e) * m),
            POSITIVE | NEGATIVE | NORMAL | SUBNORMAL | ZERO,
        ];
        let config = Config {
            cases: 64,
            failure_persistence: None,
            rng_seed: RngSeed::Fixed(14),
            ..Config::default()
        };
        let result = TestRunner::new(config).run(&prop::collection::vec(number, 1..64), |values| {
            prop_assert!(round_trips(&values), "the text of {values:?} changed");
            Ok(())
        });
        if let Err(e) = result {
            panic!("{e}");
        }
    }
}
