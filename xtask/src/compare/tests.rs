//! The comparison on small synthetic trees.

use std::path::PathBuf;

use super::*;

/// A scratch tree under cargo's temp dir with the given files.
fn tree(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let root = std::env::temp_dir()
        .join(format!("xtask-check-test-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&root);
    for (rel, text) in files {
        let p = root.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    std::fs::create_dir_all(&root).unwrap();
    root
}

fn manifest(rev: &str, seconds: f64, escape: f64) -> String {
    serde_json::to_string_pretty(&serde_json::json!({
        "generated_by": "cargo xtask figures",
        "artifacts": [
            {"id": "fig4", "variant": "printed", "files": ["printed/fig4.csv"],
             "seconds": seconds, "git_revision": rev, "quality": "publication",
             "summary": {"escape_time": escape}},
            {"id": "tables", "variant": "all", "files": ["tables/equilibria.md"],
             "seconds": seconds, "git_revision": rev, "quality": "publication",
             "summary": {}}
        ]
    }))
    .unwrap()
}

const BASE: &[(&str, &str)] = &[
    ("figures/printed/fig4.csv", "t,theta\n0,1\n"),
    ("figures/tables/equilibria.md", "| E |\n"),
    ("paper/AUDIT.md", "# Audit\n"),
    ("paper/audit.json", "{}\n"),
];

fn with(extra: &[(&'static str, &'static str)]) -> Vec<(&'static str, &'static str)> {
    let mut v: Vec<_> = BASE.to_vec();
    for (k, t) in extra {
        v.retain(|(p, _)| p != k);
        v.push((k, t));
    }
    v
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

fn findings(name: &str, committed: &[(&str, &str)], regen: &[(&str, &str)]) -> Vec<Finding> {
    let a = tree(&format!("{name}-committed"), committed);
    let b = tree(&format!("{name}-regenerated"), regen);
    compare(&a, &b).unwrap().1
}

#[test]
fn identical_trees_are_fresh() {
    let m = leak(manifest("abc", 1.0, 8.5));
    let files = with(&[(MANIFEST, m)]);
    let a = tree("same-a", &files);
    let b = tree("same-b", &files);
    let (n, f) = compare(&a, &b).unwrap();
    assert_eq!(f, vec![]);
    assert_eq!(n, 5);
}

#[test]
fn differing_bytes_are_named_with_where() {
    let f = findings(
        "bytes",
        BASE,
        &with(&[("figures/printed/fig4.csv", "t,theta\n0,2\n")]),
    );
    assert_eq!(f.len(), 1, "{f:?}");
    let msg = f[0].to_string();
    assert!(
        msg.starts_with("figures/printed/fig4.csv: differs"),
        "{msg}"
    );
    assert!(msg.contains("byte 10, line 2"), "{msg}");
}

#[test]
fn a_committed_file_not_regenerated_is_named() {
    let f = findings(
        "missing",
        &with(&[("figures/hardening/fig4.png", "png")]),
        BASE,
    );
    assert_eq!(
        f,
        vec![Finding::NotRegenerated {
            path: "figures/hardening/fig4.png".into()
        }]
    );
    assert!(f[0].to_string().contains("not regenerated"));
}

#[test]
fn a_regenerated_file_not_committed_is_named() {
    let f = findings("extra", BASE, &with(&[("figures/tables/new.md", "x")]));
    assert_eq!(
        f,
        vec![Finding::NotCommitted {
            path: "figures/tables/new.md".into()
        }]
    );
}

#[test]
fn every_difference_is_listed() {
    let committed = with(&[("figures/printed/fig4.png", "a")]);
    let regen = with(&[
        ("figures/printed/fig4.csv", "other"),
        ("paper/audit.json", "[]\n"),
        ("figures/printed/fig5.png", "b"),
    ]);
    let f = findings("all", &committed, &regen);
    let paths: Vec<String> = f.iter().map(|x| x.to_string()).collect();
    assert_eq!(f.len(), 4, "{paths:#?}");
    for p in [
        "figures/printed/fig4.csv: differs",
        "figures/printed/fig4.png: committed, but not",
        "figures/printed/fig5.png: regenerated, but not",
        "paper/audit.json: differs",
    ] {
        assert!(paths.iter().any(|x| x.starts_with(p)), "{p}: {paths:#?}");
    }
}

#[test]
fn hand_written_ignored_and_temporary_files_are_out_of_scope() {
    let committed = with(&[
        ("figures/README.md", "hand-written"),
        ("paper/claims.json", "{}"),
        ("paper/README.md", "hand-written"),
        ("paper/notes.md", "hand-written"),
        ("figures/printed/fig8_points.csv", "big"),
    ]);
    let regen = with(&[
        ("figures/double-well/fig8_points.csv", "big"),
        ("figures/printed/.tmp-123-fig4.png", "partial"),
    ]);
    assert_eq!(findings("scope", &committed, &regen), vec![]);
    assert!(in_scope("figures/manifest.json"));
    assert!(in_scope("figures/printed/README.md"));
    assert!(!in_scope("README.md"));
    assert!(in_scope("paper/evidence/hardening/fig8.csv"));
    assert!(in_scope("paper/claims/div.bounded.md"));
    assert!(!in_scope("paper/claims.json"));
    assert!(in_scope("paper/verdicts.png"));
    assert!(!in_scope("paper/evidence/hardening/.tmp-1-fig8.csv"));
    assert!(!in_scope("paper/claims.json"));
}

#[test]
fn numbers_that_differ_in_their_last_digit_are_a_difference() {
    // 0.051 and 0.051000000000000004 are one ulp apart; serde_json
    // (without float_roundtrip) may parse both to the same f64
    let a = manifest("abc", 1.0, 0.051);
    let b = a.replace("0.051", "0.051000000000000004");
    assert_ne!(a, b);
    let d = compare_manifests(&a, &b);
    assert_eq!(d.len(), 1, "{d:?}");
    assert!(d[0].contains("0.051000000000000004"), "{d:?}");
}

#[test]
fn manifest_differing_only_in_seconds_and_revision_is_fresh() {
    let a = leak(manifest("abc", 1.0, 8.5));
    let b = leak(manifest("def-dirty", 2.5, 8.5));
    assert_eq!(compare_manifests(a, b), Vec::<String>::new());
    let f = findings(
        "manifest-ok",
        &with(&[(MANIFEST, a)]),
        &with(&[(MANIFEST, b)]),
    );
    assert_eq!(f, vec![]);
}

#[test]
fn a_dirty_committed_manifest_fails_with_the_remedy() {
    let a = leak(manifest("abc-dirty", 1.0, 8.5));
    let b = leak(manifest("abc", 1.0, 8.5));
    let f = findings("dirty", &with(&[(MANIFEST, a)]), &with(&[(MANIFEST, b)]));
    assert_eq!(f.len(), 1, "{f:?}");
    let msg = f[0].to_string();
    assert!(
        msg.contains("figures/manifest.json")
            && msg.contains("-dirty")
            && msg.contains("fig4 (printed), tables (all)")
            && msg.contains("regenerate from a clean, committed tree"),
        "{msg}"
    );
}

#[test]
fn a_differing_manifest_summary_fails_naming_the_field() {
    let a = leak(manifest("abc", 1.0, 8.5));
    let b = leak(manifest("abc", 1.0, 8.75));
    let f = findings("summary", &with(&[(MANIFEST, a)]), &with(&[(MANIFEST, b)]));
    assert_eq!(f.len(), 1, "{f:?}");
    let msg = f[0].to_string();
    assert!(
        msg.starts_with("figures/manifest.json: differs")
            && msg.contains("fig4 (printed)")
            && msg.contains("summary.escape_time: committed 8.5, regenerated 8.75"),
        "{msg}"
    );
}

#[test]
fn manifest_entries_present_on_one_side_only_are_named() {
    let a = manifest("abc", 1.0, 8.5);
    let mut v: Value = serde_json::from_str(&a).unwrap();
    v["artifacts"].as_array_mut().unwrap().remove(1);
    let b = v.to_string();
    assert_eq!(
        compare_manifests(&a, &b),
        vec!["entry tables (all) is committed but not regenerated"]
    );
    assert_eq!(
        compare_manifests(&b, &a),
        vec!["entry tables (all) is regenerated but not committed"]
    );
    assert!(compare_manifests("{", &a)[0].contains("not valid JSON"));
}
