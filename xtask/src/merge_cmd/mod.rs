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
