//! `cargo xtask merge <files…> --out file`: assemble the shards of one
//! plane (files of `cargo xtask plane --shard K/N`, `planes.rs`), of one
//! basin map (of `cargo xtask basins --shard K/N`, `basins.rs`) or of one
//! stability run (of `cargo xtask stability --shard K/N`, `stability.rs`;
//! both recognised by the first file's first line) into the file of the
//! unsharded run,
//! byte for byte. The set is checked before anything is written
//! (`merge_with` of `analysis`): every file must be a shard of the
//! same run (variant, axes or points per axis, settings, inputs and git
//! revision), of the same `N`, each shard once, none missing, each with
//! exactly its points; every error names the file.

mod basins;
mod planes;
mod stability;

pub use planes::MergeReport;

use crate::basin_file::is_basin_file;
use crate::cli::MergeArgs;
use crate::error::XtaskError;
use crate::outfile::OutFile;
use crate::paths;
use crate::stability_file::is_stability_file;

/// Check `--out` (not a directory, not one of the inputs), then merge the
/// shards by their kind.
///
/// # Errors
/// [`XtaskError::PlaneInput`] for an `--out` that is a directory or one of
/// the inputs; [`XtaskError::PlaneFile`] for a first file that cannot be
/// read; then those of the plane or the basin merge.
/// Every shard is a readable file, and together they fit the contract's
/// memory bound held three times over ([`crate::contract`]): checked from
/// their sizes before any is read.
///
/// # Errors
/// [`XtaskError::PlaneFile`] naming a shard that is missing or a
/// directory; [`XtaskError::Contract`] past the bound.
fn check_sizes(files: &[std::path::PathBuf]) -> Result<(), XtaskError> {
    let mut total = 0.0;
    for f in files {
        let meta = std::fs::metadata(paths::from_cli(f)).map_err(|e| XtaskError::PlaneFile {
            path: f.clone(),
            message: e.to_string(),
        })?;
        if meta.is_dir() {
            return Err(XtaskError::PlaneFile {
                path: f.clone(),
                message: "is a directory, not a shard file".into(),
            });
        }
        total += meta.len() as f64;
    }
    crate::contract::check(
        "merge",
        &format!(
            "{} shard file(s) of {:.2} GiB",
            files.len(),
            total / crate::contract::GIB
        ),
        crate::contract::Cost::new(0.0, 3.0 * total),
        "merge fewer, smaller shards (a plane's shards can be merged by rows of the plane)",
    )
}

pub fn run(args: &MergeArgs) -> Result<MergeReport, XtaskError> {
    let out = OutFile::given(&args.out);
    out.check_not_dir()?;
    for f in &args.files {
        if paths::from_cli(f) == out.path() {
            return Err(XtaskError::input(
                "--out",
                format!("{} is also an input", out.path().display()),
            ));
        }
    }
    check_sizes(&args.files)?;
    if let Some(first) = args.files.first() {
        let text =
            std::fs::read_to_string(paths::from_cli(first)).map_err(|e| XtaskError::PlaneFile {
                path: first.clone(),
                message: e.to_string(),
            })?;
        if is_basin_file(&text) {
            return basins::merge(args, &out);
        }
        if is_stability_file(&text) {
            return stability::merge(args, &out);
        }
    }
    planes::merge(args, &out)
}
