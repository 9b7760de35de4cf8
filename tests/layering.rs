//! The layering of every crate, as ARCHITECTURE.md states it, checked over
//! the source: no module imports a module of its own layer or above, and no
//! two files import each other, directly or around a circle.
//!
//! ARCHITECTURE.md holds one fenced block with the info string `layers`, a
//! line per crate: `<crate dir>: a b | c | d e`, layers bottom to top,
//! separated by `|`. A module may use the modules of the layers before its
//! own; modules of one layer (peers) may not use each other. Every
//! top-level module of the crate must be listed, so a new module has to be
//! placed.
//!
//! The references are the paths `crate::…`, `super::…` and `self::…` in
//! code (comments and doc comments are left out, so a doc link is not an
//! import). A path resolves to the longest prefix that is a module of the
//! crate. A module's own descendants are not counted (a `mod.rs` declares
//! and re-exports its children); a path that reaches no module below the
//! crate root (an item re-exported by `lib.rs`) is an error: inside the
//! crate a dependency is named by its module.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path inside one crate: `["integrate", "rk4"]`; the root is `[]`.
type ModPath = Vec<String>;

/// One crate's source: module path -> file, and the references of each file.
struct Crate {
    files: BTreeMap<ModPath, PathBuf>,
}

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rs_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of `file` under `src` (`lib.rs` is the root, `a/mod.rs`
/// and `a.rs` are `a`); `None` for a binary root (`main.rs`, `bin/`).
fn module_path(src: &Path, file: &Path) -> Option<ModPath> {
    let rel = file.strip_prefix(src).unwrap();
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().unwrap();
    if parts.first().is_some_and(|p| p == "bin") || (parts.is_empty() && last == "main.rs") {
        return None;
    }
    match last.as_str() {
        "lib.rs" | "mod.rs" => {}
        other => parts.push(other.trim_end_matches(".rs").to_string()),
    }
    Some(parts)
}

fn load(src: &Path) -> Crate {
    let mut paths = Vec::new();
    rs_files(src, &mut paths);
    let files = paths
        .into_iter()
        .filter_map(|f| module_path(src, &f).map(|m| (m, f)))
        .collect();
    Crate { files }
}

/// The code of a file without its comments (line, doc and block comments)
/// and without the contents of string literals.
fn code_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let mut i = 0;
    let mut block = 0usize;
    while i < b.len() {
        if block > 0 {
            if b[i..].starts_with(b"*/") {
                block -= 1;
                i += 2;
            } else if b[i..].starts_with(b"/*") {
                block += 1;
                i += 2;
            } else {
                if b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
        } else if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            block = 1;
            i += 2;
        } else if b[i] == b'"' {
            // a string: skip to its closing quote (escapes honoured)
            out.push('"');
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            out.push('"');
            i += 1;
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // a char literal such as '"' or '\n' (a lifetime has no closing quote)
            let close = b[i + 1..].iter().position(|&c| c == b'\'').unwrap() + i + 1;
            out.push_str("' '");
            i = close + 1;
        } else {
            let ch = text[i..].chars().next().unwrap();
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

/// Every path that starts at `crate`, `super` or `self` in `code`, with
/// `use` groups (`a::{b, c::{d}}`) expanded; each as its segments and the
/// position it starts at.
fn paths(code: &str) -> Vec<(usize, Vec<String>)> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts_word = i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        let head = ["crate::", "super::", "self::"]
            .into_iter()
            .any(|h| b[i..].starts_with(h.as_bytes()));
        if head && starts_word && (i < 2 || &b[i - 2..i] != b"::") {
            let (tree, end) = use_tree(code, i);
            out.extend(tree.into_iter().map(|t| (i, t)));
            i = end;
        } else {
            i += 1;
        }
    }
    out
}

/// The inline modules of `code` (`mod name { … }`): name and the byte
/// range of the block.
fn inline_modules(code: &str) -> Vec<(String, std::ops::Range<usize>)> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(k) = code[i..].find("mod ") {
        let at = i + k;
        i = at + 4;
        if at > 0 && (b[at - 1].is_ascii_alphanumeric() || b[at - 1] == b'_') {
            continue;
        }
        let rest = &code[i..];
        let name_len = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        let after = rest[name_len..].trim_start();
        if name_len == 0 || !after.starts_with('{') {
            continue;
        }
        let open = code.len() - after.len();
        let mut depth = 0;
        let mut close = code.len();
        for (j, &c) in b[open..].iter().enumerate() {
            match c {
                b'{' => depth += 1,
                b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        close = open + j;
                        break;
                    }
                }
                _ => {}
            }
        }
        out.push((rest[..name_len].to_string(), open..close));
    }
    out
}

/// The paths of the use tree (or plain path) starting at `start`, and the
/// index just after it.
fn use_tree(code: &str, start: usize) -> (Vec<Vec<String>>, usize) {
    let b = code.as_bytes();
    let mut i = start;
    let mut prefix: Vec<String> = Vec::new();
    loop {
        let s = i;
        while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
            i += 1;
        }
        if i > s {
            prefix.push(code[s..i].to_string());
        }
        if b[i..].starts_with(b"::") {
            i += 2;
            if i < b.len() && b[i] == b'{' {
                // a group: split at top-level commas, each a tree of its own
                let mut depth = 0;
                let open = i;
                let mut close = i;
                for (k, &c) in b[open..].iter().enumerate() {
                    match c {
                        b'{' => depth += 1,
                        b'}' => {
                            depth -= 1;
                            if depth == 0 {
                                close = open + k;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                let inner = &code[open + 1..close];
                let mut out = Vec::new();
                let mut depth = 0;
                let mut from = 0;
                let ib = inner.as_bytes();
                for k in 0..=ib.len() {
                    let at_end = k == ib.len();
                    if !at_end {
                        match ib[k] {
                            b'{' => depth += 1,
                            b'}' => depth -= 1,
                            _ => {}
                        }
                    }
                    if at_end || (ib[k] == b',' && depth == 0) {
                        let part = inner[from..k].trim();
                        from = k + 1;
                        if part.is_empty() {
                            continue;
                        }
                        if part == "self" {
                            out.push(prefix.clone());
                            continue;
                        }
                        let (subs, _) = use_tree(part, 0);
                        for sub in subs {
                            let mut p = prefix.clone();
                            p.extend(sub);
                            out.push(p);
                        }
                    }
                }
                return (out, close + 1);
            }
            continue;
        }
        return (vec![prefix], i);
    }
}

/// The module a path resolves to, from module `here` (a file module, or an
/// inline module inside one): the longest prefix that is a file module of
/// the crate. `None` for a path that stops at
/// the crate root.
fn resolve(krate: &Crate, here: &ModPath, path: &[String]) -> Option<ModPath> {
    let mut base: ModPath = Vec::new();
    let mut rest = path;
    match path.first().map(String::as_str) {
        Some("crate") => rest = &path[1..],
        Some("self") => {
            base = here.clone();
            rest = &path[1..];
        }
        Some("super") => {
            base = here.clone();
            while rest.first().is_some_and(|s| s == "super") {
                base.pop();
                rest = &rest[1..];
            }
        }
        _ => return None,
    }
    let mut best = None;
    let mut p = base.clone();
    if krate.files.contains_key(&p) && !p.is_empty() {
        best = Some(p.clone());
    }
    for seg in rest {
        p.push(seg.clone());
        if krate.files.contains_key(&p) {
            best = Some(p.clone());
        }
    }
    best
}

/// The module-to-module references of a crate: for each file module, the
/// modules it uses (itself, its descendants and the root left out), and
/// the references that stop at the crate root.
fn references(krate: &Crate) -> (BTreeMap<ModPath, BTreeSet<ModPath>>, Vec<String>) {
    let mut edges = BTreeMap::new();
    let mut via_root = Vec::new();
    for (m, file) in &krate.files {
        let code = code_only(&std::fs::read_to_string(file).unwrap());
        let inline = inline_modules(&code);
        let mut uses = BTreeSet::new();
        for (at, path) in paths(&code) {
            let mut here = m.clone();
            here.extend(
                inline
                    .iter()
                    .filter(|(_, r)| r.contains(&at))
                    .map(|(name, _)| name.clone()),
            );
            match resolve(krate, &here, &path) {
                Some(to) if to.starts_with(m) => {}
                Some(to) => {
                    uses.insert(to);
                }
                None if m.is_empty() => {}
                None => via_root.push(format!(
                    "{}: `{}` is reached through the crate root; name its module",
                    file.display(),
                    path.join("::")
                )),
            }
        }
        edges.insert(m.clone(), uses);
    }
    (edges, via_root)
}

/// The circles of a directed graph (its strongly connected components of
/// more than one node), each as its sorted members.
fn circles(edges: &BTreeMap<ModPath, BTreeSet<ModPath>>) -> Vec<Vec<ModPath>> {
    // Tarjan's algorithm, recursive (the graphs have tens of nodes)
    struct State<'a> {
        edges: &'a BTreeMap<ModPath, BTreeSet<ModPath>>,
        index: BTreeMap<ModPath, usize>,
        low: BTreeMap<ModPath, usize>,
        stack: Vec<ModPath>,
        on_stack: BTreeSet<ModPath>,
        out: Vec<Vec<ModPath>>,
    }
    fn visit(s: &mut State, v: &ModPath) {
        let n = s.index.len();
        s.index.insert(v.clone(), n);
        s.low.insert(v.clone(), n);
        s.stack.push(v.clone());
        s.on_stack.insert(v.clone());
        for w in s.edges.get(v).into_iter().flatten() {
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on_stack.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on_stack.remove(&w);
                let done = &w == v;
                comp.push(w);
                if done {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                s.out.push(comp);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in edges.keys() {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The `layers` block of ARCHITECTURE.md: crate dir -> layers, bottom first.
fn stated_layers(architecture: &str) -> BTreeMap<String, Vec<Vec<String>>> {
    let start = architecture
        .find("```layers\n")
        .expect("ARCHITECTURE.md has a ```layers block");
    let body = &architecture[start + "```layers\n".len()..];
    let body = &body[..body.find("```").expect("the layers block is closed")];
    body.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let (krate, layers) = line
                .split_once(':')
                .unwrap_or_else(|| panic!("a layers line is `crate: a | b`: {line}"));
            let layers = layers
                .split('|')
                .map(|l| l.split_whitespace().map(String::from).collect())
                .collect();
            (krate.trim().to_string(), layers)
        })
        .collect()
}

fn show(m: &ModPath) -> String {
    if m.is_empty() {
        "(root)".into()
    } else {
        m.join("::")
    }
}

/// Every violation of crate `dir` against its stated `layers`.
fn violations(root: &Path, dir: &str, layers: &[Vec<String>]) -> Vec<String> {
    let krate = load(&root.join(dir).join("src"));
    let (edges, mut bad) = references(&krate);
    let layer_of: BTreeMap<&str, usize> = layers
        .iter()
        .enumerate()
        .flat_map(|(i, l)| l.iter().map(move |m| (m.as_str(), i)))
        .collect();
    let top: BTreeSet<&String> = krate.files.keys().filter_map(|m| m.first()).collect();
    for m in &top {
        if !layer_of.contains_key(m.as_str()) {
            bad.push(format!(
                "{dir}: module `{m}` is in no layer of ARCHITECTURE.md"
            ));
        }
    }
    for m in layer_of.keys() {
        if !top.iter().any(|t| t == m) {
            bad.push(format!(
                "{dir}: ARCHITECTURE.md lists `{m}`, which is not a module"
            ));
        }
    }
    for (from, tos) in &edges {
        let (Some(f), true) = (from.first(), !from.is_empty()) else {
            continue;
        };
        for to in tos {
            let Some(t) = to.first() else { continue };
            if f == t {
                continue;
            }
            if let (Some(&lf), Some(&lt)) = (layer_of.get(f.as_str()), layer_of.get(t.as_str())) {
                if lt >= lf {
                    let why = if lt == lf {
                        "its peer"
                    } else {
                        "a layer above"
                    };
                    bad.push(format!(
                        "{dir}: `{}` uses `{}`, {why}",
                        show(from),
                        show(to)
                    ));
                }
            }
        }
    }
    for circle in circles(&edges) {
        let names: Vec<String> = circle.iter().map(show).collect();
        bad.push(format!("{dir}: import circle among {}", names.join(", ")));
    }
    bad
}

#[test]
fn every_crate_keeps_its_stated_layering_and_has_no_import_circle() {
    let root = end_to_end::workspace_root();
    let architecture = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let stated = stated_layers(&architecture);
    for dir in ["crates/analysis", "crates/model", "crates/figures", "xtask"] {
        assert!(
            stated.contains_key(dir),
            "ARCHITECTURE.md states no layering for {dir}"
        );
    }
    let bad: Vec<String> = stated
        .iter()
        .flat_map(|(dir, layers)| violations(&root, dir, layers))
        .collect();
    assert!(
        bad.is_empty(),
        "{} violations:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

#[test]
fn the_checker_sees_groups_super_and_circles() {
    let code = code_only(
        "use crate::a::{b::C, d::{E, F}, self};\n// use crate::zz::Y;\nlet s = \"crate::q\"; super::g::h();",
    );
    let p: Vec<String> = paths(&code).iter().map(|(_, p)| p.join("::")).collect();
    assert_eq!(
        p,
        [
            "crate::a::b::C",
            "crate::a::d::E",
            "crate::a::d::F",
            "crate::a",
            "super::g::h"
        ]
    );
    let m = |s: &str| -> ModPath { s.split("::").map(String::from).collect() };
    let edges: BTreeMap<ModPath, BTreeSet<ModPath>> = [
        (m("a"), [m("b")].into()),
        (m("b"), [m("c")].into()),
        (m("c"), [m("a")].into()),
        (m("d"), [m("a")].into()),
    ]
    .into();
    assert_eq!(circles(&edges), vec![vec![m("a"), m("b"), m("c")]]);
}
