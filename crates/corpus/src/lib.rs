//! Test support shared by the crates that read files from users: a corpus
//! of malformed inputs, each of which must be rejected with a message that
//! contains its expected fragment.
//!
//! A corpus is a directory of `*.json` files and an `expected.txt` that
//! lists `file<TAB>fragment`, one file a line (`#` starts a comment).
//! Every `*.json` in the directory must be listed there and every listed
//! file must exist, so that adding a file without its expectation fails.
//!
//! ```no_run
//! corpus::assert_rejected(std::path::Path::new("tests/corpus/params"), 30, |text| {
//!     text.parse::<f64>()
//! });
//! ```
#![warn(missing_docs)]

use std::collections::BTreeSet;
use std::fmt::{Debug, Display};
use std::path::Path;

/// Check the corpus in `dir` against `parse`: every listed file is
/// rejected with a message containing its fragment, every `*.json` is
/// listed, and there are at least `min_files`.
///
/// # Panics
/// On any file accepted, any message without its fragment, an unlisted or
/// twice-listed file, a missing file, or a corpus smaller than `min_files`,
/// naming each.
pub fn assert_rejected<T: Debug, E: Display>(
    dir: &Path,
    min_files: usize,
    parse: impl Fn(&str) -> Result<T, E>,
) {
    let expected = std::fs::read_to_string(dir.join("expected.txt")).unwrap();
    let mut listed = BTreeSet::new();
    let mut failures = Vec::new();
    for line in expected.lines() {
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        let (file, fragment) = line
            .split_once('\t')
            .unwrap_or_else(|| panic!("expected.txt: no tab in {line:?}"));
        assert!(listed.insert(file.to_string()), "{file} listed twice");
        let text =
            std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        match parse(&text) {
            Ok(p) => failures.push(format!("{file}: accepted as {p:?}")),
            Err(e) => {
                let message = e.to_string();
                if !message.contains(fragment) {
                    failures.push(format!("{file}: {message:?} lacks {fragment:?}"));
                }
            }
        }
    }
    let on_disk: BTreeSet<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".json"))
        .collect();
    let unlisted: Vec<_> = on_disk.difference(&listed).collect();
    assert!(
        unlisted.is_empty(),
        "files not in expected.txt: {unlisted:?}"
    );
    assert!(listed.len() >= min_files, "only {} files", listed.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
