//! Every path the workspace uses, resolved from the workspace root, so the
//! xtask works from any working directory.

use std::path::{Path, PathBuf};

/// The workspace root (the parent of this crate's manifest directory).
pub fn workspace_root() -> PathBuf {
    let xtask = Path::new(env!("CARGO_MANIFEST_DIR"));
    xtask.parent().unwrap_or(xtask).to_path_buf()
}

/// `figures/`: generated figures, data and tables (committed).
pub fn figures_dir() -> PathBuf {
    workspace_root().join("figures")
}

/// `paper/`: the paper's reported values, and the generated audit.
pub fn paper_dir() -> PathBuf {
    workspace_root().join("paper")
}

/// `paper/claims.json`: the claims ledger.
pub fn claims() -> PathBuf {
    paper_dir().join("claims.json")
}

/// The manifest inside an output directory.
pub fn manifest(out: &Path) -> PathBuf {
    out.join("manifest.json")
}

/// `--out` as given ([`from_cli`]), or `default()`.
pub fn given_or(out: Option<&Path>, default: fn() -> PathBuf) -> PathBuf {
    out.map(from_cli).unwrap_or_else(default)
}

/// A user-given path, relative to the caller's working directory.
pub fn from_cli(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

/// Scratch tree of `cargo xtask figures --check` (`figures/` and `paper/`
/// regenerated there, never in the workspace's own): `target/xtask-check`.
pub fn check_scratch() -> PathBuf {
    workspace_root().join("target").join("xtask-check")
}
