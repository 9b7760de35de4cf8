//! Are two artifact trees the same? The committed tree (the workspace's
//! `figures/` and the audit in `paper/`) against a regenerated one laid
//! out alike: every in-scope file ([`in_scope`]) byte for byte, except
//! `figures/manifest.json`, which is compared as JSON without each
//! artifact's `seconds` and `git_revision` (and fails if the committed one
//! records a `-dirty` revision). Every difference is a [`Finding`].
//!
//! Plain functions over two directories, so they are tested on small
//! synthetic trees; `cargo xtask figures --check` ([`crate::check`]) runs
//! them on the real ones.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use serde_json::Value;

/// The manifest, relative to a tree's root.
pub const MANIFEST: &str = "figures/manifest.json";

/// The manifest fields that legitimately change from run to run.
pub const VOLATILE_FIELDS: [&str; 2] = ["seconds", "git_revision"];

/// Whether `rel` (a `/`-separated path relative to a tree's root) is a
/// generated, committed artifact that the check compares.
///
/// In scope: everything under `figures/` except the hand-written
/// `figures/README.md`, the git-ignored point clouds (`*_points.csv`) and
/// write temporaries (`.tmp-*`); and the audit, `paper/AUDIT.md`,
/// `paper/audit.json`, its claim pages `paper/claims/**` and its evidence
/// files `paper/evidence/**`. The rest
/// of `paper/` (`claims.json`, `README.md`) is written by hand.
pub fn in_scope(rel: &str) -> bool {
    let name = rel.rsplit('/').next().unwrap_or(rel);
    if name.starts_with(".tmp-") {
        return false;
    }
    match rel.strip_prefix("figures/") {
        Some(inner) => inner != "README.md" && !name.ends_with("_points.csv"),
        None => {
            rel == "paper/AUDIT.md"
                || rel == "paper/audit.json"
                || rel.starts_with("paper/claims/")
                || rel == "paper/verdicts.png"
                || rel == "paper/verdicts.svg"
                || rel.starts_with("paper/evidence/")
        }
    }
}

/// Every in-scope file of the tree at `root` (under `root/figures` and
/// `root/paper`), as `/`-separated relative paths. Missing directories
/// contribute nothing.
///
/// # Errors
/// A directory that exists but cannot be read.
pub fn artifact_files(root: &Path) -> std::io::Result<BTreeSet<String>> {
    let mut files = BTreeSet::new();
    for top in ["figures", "paper"] {
        let dir = root.join(top);
        if dir.is_dir() {
            walk(&dir, top, &mut files)?;
        }
    }
    files.retain(|f| in_scope(f));
    Ok(files)
}

fn walk(dir: &Path, rel: &str, out: &mut BTreeSet<String>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let name = format!("{rel}/{}", entry.file_name().to_string_lossy());
        if entry.file_type()?.is_dir() {
            walk(&entry.path(), &name, out)?;
        } else {
            out.insert(name);
        }
    }
    Ok(())
}

/// One reason the committed artifacts are not fresh.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Finding {
    /// Both exist, and the contents differ.
    Differs {
        /// Relative path.
        path: String,
        /// Where and how.
        detail: String,
    },
    /// Committed, but the code no longer produces it.
    NotRegenerated {
        /// Relative path.
        path: String,
    },
    /// Produced by the code, but not committed.
    NotCommitted {
        /// Relative path.
        path: String,
    },
    /// The committed manifest records artifacts made from uncommitted code.
    DirtyRevision {
        /// Relative path of the manifest.
        path: String,
        /// The artifacts (`id (variant)`) with a `-dirty` revision.
        artifacts: Vec<String>,
    },
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Finding::Differs { path, detail } => write!(f, "{path}: differs ({detail})"),
            Finding::NotRegenerated { path } => {
                write!(
                    f,
                    "{path}: committed, but not regenerated (stale: delete it)"
                )
            }
            Finding::NotCommitted { path } => {
                write!(f, "{path}: regenerated, but not committed")
            }
            Finding::DirtyRevision { path, artifacts } => {
                const SHOWN: usize = 4;
                let mut names = artifacts[..artifacts.len().min(SHOWN)].join(", ");
                if artifacts.len() > SHOWN {
                    names += &format!(", and {} more", artifacts.len() - SHOWN);
                }
                write!(
                    f,
                    "{path}: git_revision ends in -dirty for {} artifact(s) ({names}): \
                     regenerate from a clean, committed tree",
                    artifacts.len(),
                )
            }
        }
    }
}

/// Compare the committed tree at `committed` with the regenerated tree at
/// `regenerated` (each with `figures/` and `paper/` below it).
///
/// Returns the number of files compared (the union of both sets) and every
/// finding, in path order; no findings means fresh.
///
/// # Errors
/// A directory or file that cannot be read.
pub fn compare(committed: &Path, regenerated: &Path) -> std::io::Result<(usize, Vec<Finding>)> {
    let ours = artifact_files(committed)?;
    let theirs = artifact_files(regenerated)?;
    let mut findings = Vec::new();
    for path in ours.union(&theirs) {
        let (a, b) = (ours.contains(path), theirs.contains(path));
        if !b {
            findings.push(Finding::NotRegenerated { path: path.clone() });
            if path == MANIFEST {
                let text = std::fs::read_to_string(committed.join(path))?;
                findings.extend(dirty_finding(&text));
            }
            continue;
        }
        if !a {
            findings.push(Finding::NotCommitted { path: path.clone() });
            continue;
        }
        let (x, y) = (
            std::fs::read(committed.join(path))?,
            std::fs::read(regenerated.join(path))?,
        );
        if path == MANIFEST {
            let (x, y) = (String::from_utf8_lossy(&x), String::from_utf8_lossy(&y));
            findings.extend(dirty_finding(&x));
            let details = compare_manifests(&x, &y);
            if !details.is_empty() {
                findings.push(Finding::Differs {
                    path: path.clone(),
                    detail: format!(
                        "beyond {}: {}",
                        VOLATILE_FIELDS.join(" and "),
                        details.join("; ")
                    ),
                });
            }
        } else if let Some(detail) = byte_difference(&x, &y) {
            findings.push(Finding::Differs {
                path: path.clone(),
                detail,
            });
        }
    }
    Ok((ours.union(&theirs).count(), findings))
}

/// `None` if equal, else sizes and the first differing byte (and its line).
pub fn byte_difference(committed: &[u8], regenerated: &[u8]) -> Option<String> {
    if committed == regenerated {
        return None;
    }
    let at = committed
        .iter()
        .zip(regenerated)
        .take_while(|(a, b)| a == b)
        .count();
    let line = 1 + committed[..at].iter().filter(|&&c| c == b'\n').count();
    Some(format!(
        "committed {} bytes, regenerated {} bytes; first difference at byte {at}, line {line}",
        committed.len(),
        regenerated.len()
    ))
}

fn dirty_finding(manifest: &str) -> Option<Finding> {
    let artifacts = dirty_artifacts(manifest);
    (!artifacts.is_empty()).then(|| Finding::DirtyRevision {
        path: MANIFEST.into(),
        artifacts,
    })
}

/// The artifacts (`id (variant)`) of a manifest whose `git_revision` ends
/// in `-dirty`: made from code that was not committed.
pub fn dirty_artifacts(manifest: &str) -> Vec<String> {
    let Ok(v) = serde_json::from_str::<Value>(manifest) else {
        return Vec::new();
    };
    artifacts(&v)
        .filter(|a| {
            a.get("git_revision")
                .and_then(Value::as_str)
                .is_some_and(|r| r.ends_with("-dirty"))
        })
        .map(artifact_name)
        .collect()
}

fn artifacts(manifest: &Value) -> impl Iterator<Item = &Value> {
    manifest
        .get("artifacts")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
}

fn artifact_name(a: &Value) -> String {
    let s = |k: &str| a.get(k).and_then(Value::as_str).unwrap_or("?").to_string();
    format!("{} ({})", s("id"), s("variant"))
}

/// The manifest with [`VOLATILE_FIELDS`] removed from every artifact.
fn normalised(manifest: &Value) -> Value {
    let mut v = manifest.clone();
    if let Some(list) = v.get_mut("artifacts").and_then(Value::as_array_mut) {
        for a in list.iter_mut().filter_map(Value::as_object_mut) {
            for k in VOLATILE_FIELDS {
                a.remove(k);
            }
        }
    }
    v
}

/// How two manifests differ once [`VOLATILE_FIELDS`] are ignored: one line
/// per difference (at most a few per artifact), empty if they agree.
pub fn compare_manifests(committed: &str, regenerated: &str) -> Vec<String> {
    let parse = |t: &str| serde_json::from_str::<Value>(t).map(|v| normalised(&v));
    let (a, b) = match (parse(committed), parse(regenerated)) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) => return vec![format!("the committed manifest is not valid JSON: {e}")],
        (_, Err(e)) => return vec![format!("the regenerated manifest is not valid JSON: {e}")],
    };
    if a == b {
        // serde_json parses decimals to within an ulp, so two numbers that
        // differ only in their last digit can parse equal: compare the
        // lines as written too (the manifest is pretty-printed, one field a
        // line), ignoring the volatile fields
        return textual_difference(committed, regenerated)
            .into_iter()
            .collect();
    }
    let mut out = Vec::new();
    // everything but the artifact list
    let strip = |v: &Value| {
        let mut v = v.clone();
        if let Some(o) = v.as_object_mut() {
            o.remove("artifacts");
        }
        v
    };
    diff_values("", &strip(&a), &strip(&b), &mut out);
    // artifacts, matched by (id, variant)
    let keyed = |v: &Value| -> BTreeMap<String, Value> {
        artifacts(v)
            .map(|x| (artifact_name(x), x.clone()))
            .collect()
    };
    let (ka, kb) = (keyed(&a), keyed(&b));
    for (name, x) in &ka {
        match kb.get(name) {
            None => out.push(format!("entry {name} is committed but not regenerated")),
            Some(y) => {
                let mut d = Vec::new();
                diff_values("", x, y, &mut d);
                const SHOWN: usize = 3;
                let more = d.len().saturating_sub(SHOWN);
                d.truncate(SHOWN);
                if more > 0 {
                    d.push(format!("and {more} more"));
                }
                if !d.is_empty() {
                    out.push(format!("entry {name}: {}", d.join(", ")));
                }
            }
        }
    }
    for name in kb.keys().filter(|n| !ka.contains_key(*n)) {
        out.push(format!("entry {name} is regenerated but not committed"));
    }
    if out.is_empty() {
        out.push("the artifacts are listed in a different order (or repeated)".into());
    }
    out
}

/// The first line on which two pretty-printed manifests differ, the lines
/// of [`VOLATILE_FIELDS`] left out.
fn textual_difference(committed: &str, regenerated: &str) -> Option<String> {
    let kept = |t: &str| -> Vec<(usize, String)> {
        t.lines()
            .enumerate()
            .filter(|(_, l)| {
                let key = l.trim_start();
                !VOLATILE_FIELDS
                    .iter()
                    .any(|f| key.starts_with(&format!("\"{f}\":")))
            })
            .map(|(i, l)| (i + 1, l.trim().to_string()))
            .collect()
    };
    let (a, b) = (kept(committed), kept(regenerated));
    let first = a.iter().zip(&b).find(|(x, y)| x.1 != y.1);
    match first {
        Some(((line, x), (_, y))) => Some(format!(
            "line {line}: committed `{x}`, regenerated `{y}` (the same number to the \
             parser, not as written)"
        )),
        None if a.len() != b.len() => Some(format!(
            "{} lines committed, {} regenerated",
            a.len(),
            b.len()
        )),
        None => None,
    }
}

/// Append `path: committed X, regenerated Y` for every leaf where `a` and
/// `b` differ (objects by key, equal-length arrays by index).
fn diff_values(path: &str, a: &Value, b: &Value, out: &mut Vec<String>) {
    if a == b {
        return;
    }
    let join = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys: BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            for k in keys {
                let null = Value::Null;
                let (p, q) = (x.get(k), y.get(k));
                match (p, q) {
                    (Some(_), None) => out.push(format!("{} only committed", join(k))),
                    (None, Some(_)) => out.push(format!("{} only regenerated", join(k))),
                    _ => diff_values(&join(k), p.unwrap_or(&null), q.unwrap_or(&null), out),
                }
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                diff_values(&format!("{path}[{i}]"), p, q, out);
            }
        }
        _ => out.push(format!(
            "{}: committed {}, regenerated {}",
            if path.is_empty() { "(value)" } else { path },
            short(a),
            short(b)
        )),
    }
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    const MAX: usize = 60;
    if s.chars().count() > MAX {
        format!("{}…", s.chars().take(MAX).collect::<String>())
    } else {
        s
    }
}

#[cfg(test)]
mod tests;
