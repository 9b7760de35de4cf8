//! A corpus of malformed parameter files: each must be rejected with a
//! message containing its expected fragment.
//!
//! `tests/corpus/params/expected.txt` lists `file<TAB>fragment`, one file a
//! line (`#` starts a comment). Every `*.json` in the directory must be
//! listed there and every listed file must exist, so that adding a file
//! without its expectation fails.

use std::collections::BTreeSet;
use std::path::Path;

#[test]
fn every_malformed_parameter_file_is_rejected_with_its_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/params");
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
        match model::Inputs::from_json(&text) {
            Ok(p) => failures.push(format!("{file}: accepted as {p:?}")),
            Err(e) => {
                let message = e.to_string();
                if !message.contains(fragment) {
                    failures.push(format!("{file}: {message:?} lacks {fragment:?}"));
                }
            }
        }
    }
    let on_disk: BTreeSet<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".json"))
        .collect();
    let unlisted: Vec<_> = on_disk.difference(&listed).collect();
    assert!(
        unlisted.is_empty(),
        "files not in expected.txt: {unlisted:?}"
    );
    assert!(listed.len() >= 30, "only {} files", listed.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
