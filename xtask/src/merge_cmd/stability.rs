//! Stability shards (files of `cargo xtask stability --shard K/N`) merged
//! into the result file of the unsharded run: the set is checked, then
//! each value is finished from the shards' outcomes, discovery run again
//! as the unsharded run does ([`Sweep::merge`]).

use std::path::Path;

use analysis::{merge_with, Axis, BasinOutcome, ShardPart, StateBox};
use figures::compute::stability::Sweep;
use figures::FigureError;
use model::{Inputs, Variant};

use super::planes::MergeReport;
use crate::cancel;
use crate::cli::MergeArgs;
use crate::error::XtaskError;
use crate::outfile::OutFile;
use crate::paths;
use crate::stability_file::{
    header, parse_shard, result_text, StabilityHeader, MAX_SAMPLES, MAX_STATES, MAX_VALUES,
};

fn file_error(path: &Path, message: String) -> XtaskError {
    XtaskError::PlaneInput {
        option: "merge",
        message: format!("stability shard file {}: {message}", path.display()),
    }
}

/// The box of a header's `box` text, `min0,…,min3..max0,…,max3` (each
/// side one CSV row of four numbers).
fn bounds(text: &str) -> Option<([f64; 4], [f64; 4])> {
    let (a, b) = text.split_once("..")?;
    let four = |t: &str| -> Option<[f64; 4]> {
        let row = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(t.as_bytes())
            .into_records()
            .next()?
            .ok()?;
        let v: Vec<f64> = row.iter().map(|x| x.parse().ok()).collect::<Option<_>>()?;
        v.try_into().ok()
    };
    Some((four(a)?, four(b)?))
}

/// `cargo xtask merge` of stability shard files: read and check every
/// shard (the set as `merge_with` of `analysis` checks it: same header,
/// same `N`, each shard once, none missing, each with its draws, the same
/// values in each), check that the header is one this build writes for
/// its own inputs (the merge runs discovery again), finish every value and
/// write the result file: the bytes of the unsharded run.
///
/// # Errors
/// A file that cannot be read or is not a shard file (named), a bad set
/// ([`XtaskError::Merge`], naming the files), a header this build would
/// not write, computation and file errors.
pub fn merge(args: &MergeArgs, out: &OutFile) -> Result<MergeReport, XtaskError> {
    let mut parts: Vec<ShardPart<StabilityHeader, Vec<BasinOutcome<4>>>> = Vec::new();
    let mut values: Option<(String, Vec<f64>)> = None;
    for f in &args.files {
        let path = paths::from_cli(f);
        let text = std::fs::read_to_string(&path).map_err(|e| file_error(f, e.to_string()))?;
        let sf =
            parse_shard(&f.display().to_string(), &text).map_err(|e| XtaskError::PlaneInput {
                option: "merge",
                message: format!("stability shard file {e}"),
            })?;
        match &values {
            None => values = Some((f.display().to_string(), sf.values.clone())),
            Some((first, v)) if *v != sf.values => {
                return Err(file_error(
                    f,
                    format!(
                        "its {} values are not those of {first} ({}): a truncated or foreign shard",
                        sf.values.len(),
                        v.len()
                    ),
                ))
            }
            _ => {}
        }
        // per draw, its outcome at every value
        let draws = sf.range.len();
        if let Some(k) = sf.outcomes.iter().position(|o| o.len() != draws) {
            return Err(file_error(
                f,
                format!(
                    "value {k}: {} points where its range has {draws} (truncated or padded)",
                    sf.outcomes[k].len(),
                ),
            ));
        }
        let mut by_draw: Vec<Vec<BasinOutcome<4>>> = vec![Vec::new(); draws];
        for list in sf.outcomes {
            for (d, o) in list.into_iter().enumerate() {
                by_draw[d].push(o);
            }
        }
        parts.push(ShardPart {
            label: f.display().to_string(),
            header: sf.header,
            shard: sf.shard,
            range: sf.range,
            points: by_draw,
        });
    }
    let shards = parts.len();
    let (label, samples) = parts
        .first()
        .map(|p| (p.label.clone(), p.header.samples))
        .ok_or(XtaskError::Merge(analysis::ShardError::NoParts))?;
    let label = Path::new(&label);
    if samples == 0 || samples > MAX_SAMPLES {
        return Err(file_error(
            label,
            format!("`# samples: {samples}`: between 1 and {MAX_SAMPLES}"),
        ));
    }
    let (head, by_draw) =
        merge_with(parts, samples, StabilityHeader::difference).map_err(XtaskError::Merge)?;
    let values = values.map(|(_, v)| v).unwrap_or_default();
    // the header must be the one this build writes for the run it names
    let variant = Variant::from_name(&head.variant)
        .map_err(|e| file_error(label, format!("`# variant`: {e}")))?;
    let sweep = Axis::parse(&head.sweep)
        .ok()
        .filter(|a| a.n <= MAX_VALUES && a.n.saturating_mul(samples) <= MAX_STATES)
        .ok_or_else(|| {
            file_error(
                label,
                format!(
                    "`# sweep: {}`: name:min:max:count, at most {MAX_VALUES} values and \
                     {MAX_STATES} draws in all",
                    head.sweep
                ),
            )
        })?;
    if values != sweep.values() {
        return Err(file_error(
            label,
            format!("its values are not those of `# sweep: {}`", head.sweep),
        ));
    }
    let inputs = Inputs::from_json(&head.inputs)
        .map_err(|e| file_error(label, format!("`# inputs`: {e}")))?;
    let (min, max) = bounds(&head.bounds)
        .ok_or_else(|| file_error(label, format!("`# box: {}`: not a box", head.bounds)))?;
    let states = StateBox {
        min,
        max,
        samples,
        seed: head.seed,
        t0: 0.0,
    };
    let slice = match head.states.as_str() {
        "box" => false,
        "slice" => true,
        other => {
            return Err(file_error(
                label,
                format!("`# states: {other}`: box or slice"),
            ))
        }
    };
    let ours = header(variant, &sweep, &states, slice, &inputs);
    if let Some(d) = ours.difference(&head) {
        return Err(file_error(
            label,
            format!(
                "this build would write another header for the run it names ({d}): merge \
                 shards with the code and settings that wrote them (the merge runs discovery again)"
            ),
        ));
    }
    let mut by_value: Vec<Vec<BasinOutcome<4>>> = vec![Vec::with_capacity(samples); values.len()];
    for draw in by_draw {
        for (k, o) in draw.into_iter().enumerate() {
            by_value[k].push(o);
        }
    }
    let sweep_run = Sweep {
        inputs: &inputs,
        variant,
        field: &sweep.name,
        states,
    };
    let ctl = cancel::control();
    out.check_dir_writable()?;
    let failed = |e: FigureError| XtaskError::figure("stability", variant.name(), e);
    let g = sweep_run.merge(&values, by_value, &ctl).map_err(failed)?;
    let text = result_text(&head, &g);
    out.write_streamed("stability.csv", |w| {
        w.write_all(text.as_bytes()).map_err(|e| out.io_error(e))
    })
    .map_err(failed)?;
    Ok(MergeReport {
        out: out.path().to_path_buf(),
        shards,
        points: samples,
        manifest: Err("stability runs keep no manifest".into()),
    })
}
