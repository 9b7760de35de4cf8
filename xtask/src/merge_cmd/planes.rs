//! Plane shards (files of `cargo xtask plane --shard K/N`) merged into the
//! plane file of the unsharded run, byte for byte, with a manifest whose
//! time is the shards' summed.

use std::path::PathBuf;

// to become `analysis::merge_with` with the analysis families
use analysis::merge_with;
use analysis::{Shard, ShardPart};
use figures::planes::{parse_file, PlaneHeader};
use figures::Output;

use crate::cli::MergeArgs;
use crate::error::XtaskError;
use crate::manifest::{manifest_name, Entry};
use crate::outfile::OutFile;
use crate::paths;

/// What a merge did.
#[derive(Debug, Clone)]
pub struct MergeReport {
    /// The file written.
    pub out: PathBuf,
    /// Shards merged.
    pub shards: usize,
    /// Points in the plane.
    pub points: usize,
    /// The merged plane's manifest (the shards' times summed), or why
    /// there is none (a shard without its manifest).
    pub manifest: Result<PathBuf, String>,
}

/// Read and check every plane shard, then write the merged file and its
/// manifest.
///
/// # Errors
/// [`XtaskError::PlaneFile`] for a file that cannot be read,
/// [`XtaskError::PlaneFormat`] for one that is not a plane file (naming
/// the line), [`XtaskError::Merge`] for a bad set (naming the files),
/// [`XtaskError::OutDir`] for an `--out` whose directory cannot be written.
pub fn merge(args: &MergeArgs, out: &OutFile) -> Result<MergeReport, XtaskError> {
    let mut parts: Vec<ShardPart<PlaneHeader, String>> = Vec::new();
    let mut n = None;
    for f in &args.files {
        let path = paths::from_cli(f);
        let label = f.display().to_string();
        let file_err = |message: String| XtaskError::PlaneFile {
            path: f.clone(),
            message,
        };
        let text = std::fs::read_to_string(&path).map_err(|e| file_err(e.to_string()))?;
        let pf = parse_file(&label, &text).map_err(XtaskError::PlaneFormat)?;
        if n.is_none() {
            n = Some(pf.header.grid().map_err(file_err)?.len());
        }
        parts.push(ShardPart {
            label,
            header: pf.header,
            shard: pf.shard,
            range: pf.range,
            points: pf.rows,
        });
    }
    let shards = parts.len();
    let n = n.unwrap_or(0);
    let (header, rows) =
        merge_with(parts, n, PlaneHeader::difference).map_err(XtaskError::Merge)?;
    out.check_dir_writable()?;
    let mut text = header.text(Shard::WHOLE, &(0..n));
    for r in &rows {
        text += r;
        text.push('\n');
    }
    let name = out.name("plane.csv");
    let dir = out.dir();
    let output = Output::new(&dir);
    output
        .write(&name, text.as_bytes())
        .map_err(XtaskError::Manifest)?;
    let manifest = match merged_manifest(&args.files, &header, &name, n) {
        Ok(entry) => {
            let file = manifest_name(&name);
            let json = serde_json::to_string_pretty(&entry).expect("an entry serialises") + "\n";
            output
                .write_record(&file, json.as_bytes())
                .map_err(XtaskError::Manifest)?;
            Ok(dir.join(file))
        }
        Err(missing) => Err(missing),
    };
    Ok(MergeReport {
        out: out.path().to_path_buf(),
        shards,
        points: n,
        manifest,
    })
}

/// The manifest of the merged plane from the shards' manifests (each
/// [`manifest_name`] beside its shard file): the inputs
/// and settings of the plane, `seconds` the **sum** of the shards' wall
/// times (their compute time run one after another), and per shard its
/// wall time, thread count and load. `Err` names the shard files whose
/// manifest is missing or unreadable (the merged plane is written all the
/// same; only its time is then unknown).
fn merged_manifest(
    files: &[PathBuf],
    header: &PlaneHeader,
    name: &str,
    n: usize,
) -> Result<Entry, String> {
    let mut entries = Vec::new();
    let mut missing = Vec::new();
    for f in files {
        let path = paths::from_cli(f);
        let file = path
            .file_name()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let m = path.with_file_name(manifest_name(&file));
        match std::fs::read_to_string(&m)
            .ok()
            .and_then(|t| serde_json::from_str::<Entry>(&t).ok())
        {
            Some(e) => entries.push(e),
            None => missing.push(f.display().to_string()),
        }
    }
    if !missing.is_empty() {
        return Err(format!(
            "no manifest for the merged plane: none readable beside {}",
            missing.join(", ")
        ));
    }
    // shard order, whatever the order of the files
    entries.sort_by_key(|e| {
        e.summary
            .get("shard")
            .and_then(|s| s.as_str())
            .and_then(|s| Shard::parse(s).ok())
            .map_or(usize::MAX, |s| s.index)
    });
    let first = entries.first().ok_or("no shard files")?.clone();
    let seconds: f64 = entries.iter().map(|e| e.seconds).sum();
    let mut summary = serde_json::Map::new();
    let mut put = |k: &str, v: serde_json::Value| {
        summary.insert(k.to_string(), v);
    };
    put("x", header.x.clone().into());
    put("y", header.y.clone().into());
    put("shard", Shard::WHOLE.to_string().into());
    put("points", format!("0..{n}").into());
    put("settings", header.settings.clone().into());
    put(
        "seconds_are",
        "the sum of the shards' wall times (a scheduler running them at once takes about the longest)"
            .into(),
    );
    let shard_list: Vec<serde_json::Value> = entries
        .iter()
        .map(|e| {
            let get = |k: &str| e.summary.get(k).cloned().unwrap_or(serde_json::Value::Null);
            serde_json::json!({
                "shard": get("shard"),
                "seconds": e.seconds,
                "threads": get("threads"),
                "load_average_at_start": get("load_average_at_start"),
            })
        })
        .collect();
    put("shards", shard_list.into());
    Ok(Entry {
        files: vec![name.to_string()],
        seconds,
        git_revision: header.git_revision.clone(),
        summary,
        ..first
    })
}
