//! Basin shards (files of `cargo xtask basins --shard K/N`) merged into
//! the map file of the unsharded run: the set is checked, the capture pass
//! of every shard is finished by discovery run again, as the unsharded run
//! does ([`finish_basins`]).

use std::path::Path;

// to become `analysis::merge_with` with the analysis families
use analysis::merge_with;
use analysis::{finish_basins, BasinOutcome, ShardPart};
use figures::FigureError;
use model::{FuelSlosh, Inputs, Variant};

use super::planes::MergeReport;
use crate::basin_file::{map_text, parse_shard, settings_text, BasinHeader, MAX_N};
use crate::cancel;
use crate::cli::MergeArgs;
use crate::error::XtaskError;
use crate::manifest::workspace_revision;
use crate::outfile::OutFile;
use crate::paths;

fn file_error(path: &Path, message: String) -> XtaskError {
    XtaskError::PlaneInput {
        option: "merge",
        message: format!("basin shard file {}: {message}", path.display()),
    }
}

/// `cargo xtask merge` of basin shard files: read and check every shard
/// (the set as `merge_with` of `analysis` checks it: same header, same `N`,
/// each shard once, none missing, each with its points), check that this
/// build has the shards' revision and settings (the merge runs discovery
/// again), finish the map ([`finish_basins`]) and write the map file: the
/// bytes of the unsharded run.
///
/// # Errors
/// A file that cannot be read or is not a shard file (named), a bad set
/// ([`XtaskError::Merge`], naming the files), shards of another revision
/// or settings than this build's, computation and file errors.
pub fn merge(args: &MergeArgs, out: &OutFile) -> Result<MergeReport, XtaskError> {
    let mut parts: Vec<ShardPart<BasinHeader, BasinOutcome<4>>> = Vec::new();
    for f in &args.files {
        let path = paths::from_cli(f);
        let text = std::fs::read_to_string(&path).map_err(|e| file_error(f, e.to_string()))?;
        let sf =
            parse_shard(&f.display().to_string(), &text).map_err(|e| XtaskError::PlaneInput {
                option: "merge",
                message: format!("basin shard file {e}"),
            })?;
        parts.push(ShardPart {
            label: f.display().to_string(),
            header: sf.header,
            shard: sf.shard,
            range: sf.range,
            points: sf.outcomes,
        });
    }
    let shards = parts.len();
    let first = parts
        .first()
        .map(|p| (p.label.clone(), p.header.n))
        .ok_or(XtaskError::Merge(analysis::ShardError::NoParts))?;
    let (label, n) = first;
    let points = n
        .checked_mul(n)
        .filter(|_| (2..=MAX_N).contains(&n))
        .ok_or_else(|| {
            file_error(
                Path::new(&label),
                format!("`# n: {n}`: between 2 and {MAX_N}"),
            )
        })?;
    let (head, outcomes) =
        merge_with(parts, points, BasinHeader::difference).map_err(XtaskError::Merge)?;
    // this build must be the shards' (discovery runs again)
    let variant = Variant::from_name(&head.variant)
        .map_err(|e| file_error(Path::new(&label), format!("`# variant`: {e}")))?;
    let here = workspace_revision();
    if head.git_revision != here {
        return Err(file_error(
            Path::new(&label),
            format!(
                "the shards were written at revision {}, this build is {here}: merge them with the \
                 code that wrote them (the merge runs the discovery pass again)",
                head.git_revision
            ),
        ));
    }
    let settings = settings_text(variant);
    if head.settings != settings {
        return Err(file_error(
            Path::new(&label),
            format!(
                "its settings `{}` are not this build's `{settings}` for {}",
                head.settings, head.variant
            ),
        ));
    }
    let inputs = Inputs::from_json(&head.inputs)
        .map_err(|e| file_error(Path::new(&label), format!("`# inputs`: {e}")))?;
    if serde_json::to_string(&inputs).expect("inputs serialise") != head.inputs {
        return Err(file_error(
            Path::new(&label),
            "`# inputs` do not read back to the same values".into(),
        ));
    }
    let sys = FuelSlosh::new(&inputs.params, variant);
    let slice = figures::basins::slice(&inputs, n);
    let opts = figures::settings::basin_options(variant);
    let ctl = cancel::control();
    out.check_dir_writable()?;
    let failed = |e: FigureError| XtaskError::figure("basins", variant.name(), e);
    let map = finish_basins(&sys, &slice, &opts, outcomes, &ctl).map_err(|e| failed(e.into()))?;
    let text = map_text(&head, &map);
    out.write_streamed("basins.csv", |w| {
        w.write_all(text.as_bytes()).map_err(|e| out.io_error(e))
    })
    .map_err(failed)?;
    Ok(MergeReport {
        out: out.path().to_path_buf(),
        shards,
        points,
        manifest: Err("basin maps keep no manifest".into()),
    })
}
