//! The two basin file formats of `cargo xtask basins` and `merge`, written
//! and read back bit for bit (numbers in Rust's shortest round-trip form).
//!
//! The **map file**: a `#` header ([`BasinHeader`]: variant, points per
//! axis, settings, inputs, git revision; then shard `1/1` and its points),
//! one `# attractor …` line per attractor, then
//! `theta0,q0,attractor,time,undecided_because` per point in grid order
//! (`x` fastest; attractor `-1` for an escape, `-2` for an undecided point;
//! time the escape or capture time, or the end of the run; why a point is
//! undecided, [`analysis::UndecidedReason::name`], empty for the others).
//!
//! The **shard file**: the same header (shard `K/N`, its points
//! [`analysis::Shard::range`] of the `N²` points), then one [`BasinOutcome`]
//! per point: `c,id,t` (captured), `e,t` (escaped), `f,v…` (not captured,
//! its tail recurrent: the tail's section points, four components each),
//! `g,v…` (not captured, to be matched by features: the eight features),
//! `u` (not captured, not recurrent, no feature matching: undecided).
//!
//! Version 2 of both: undecided points (`-2`, `u`), `g` without the last
//! section point. Version 3: the points are the centres of `n × n` equal
//! cells of the slice ([`analysis::SliceAxis`]), no longer a grid with both
//! ends included. A file of an earlier version is refused by its first
//! line.

use std::io::Write;
use std::ops::Range;

use analysis::{BasinMap, BasinOutcome, BasinPoint, Shard};
use figures::csv::HeaderLines;
use model::Variant;

/// First line of a map file.
pub const MAP_FORMAT: &str = "# fuel-slosh basins v3";
/// First line of a shard file.
pub const SHARD_FORMAT: &str = "# fuel-slosh basin shard v3";
/// The column line of a map file.
const MAP_COLUMNS: &str = "theta0,q0,attractor,time,undecided_because";
/// The column line of a shard file.
const SHARD_COLUMNS: &str = "outcome";

/// The most points per axis (`N² = 10⁶` points): the map, and the merge of
/// its shards, hold every point's outcome, and a point no attractor
/// captured keeps its last `record_periods` section points for the late
/// merge (9.6 kB each) if they are recurrent. Measured: 1000 × 1000 of `printed` at Table 1 peaks
/// at 91 MB; 200 × 200 at F = 0.6 (where every bounded point is matched
/// late) at 15 MB, about 250 MB at 1000 × 1000, inside the 300 MB bound.
pub const MAX_N: usize = 1000;

/// Everything the shards of one map must agree on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BasinHeader {
    /// Variant name.
    pub variant: String,
    /// Points per axis.
    pub n: usize,
    /// The basin options (their `Debug` text).
    pub settings: String,
    /// The parameters (F included) and initial condition, one-line JSON.
    pub inputs: String,
    /// The code's git revision.
    pub git_revision: String,
}

const KEYS: [&str; 5] = ["variant", "n", "settings", "inputs", "git_revision"];

impl BasinHeader {
    fn fields(&self) -> [String; 5] {
        [
            self.variant.clone(),
            self.n.to_string(),
            self.settings.clone(),
            self.inputs.clone(),
            self.git_revision.clone(),
        ]
    }

    /// The header lines of a file of `format` holding shard `shard`
    /// (points `range`).
    fn text(&self, format: &str, shard: Shard, range: &Range<usize>) -> String {
        header_text(format, &KEYS, &self.fields(), shard, range)
    }

    /// What differs from `other` (the first differing key, both values),
    /// or `None`.
    pub fn difference(&self, other: &BasinHeader) -> Option<String> {
        first_difference(&KEYS, &self.fields(), &other.fields())
    }
}

/// The `#` header of a shard or whole file (of the basin and stability
/// formats alike): the format line, `# key: value` per key, then the
/// shard and its points.
pub(crate) fn header_text(
    format: &str,
    keys: &[&str],
    fields: &[String],
    shard: Shard,
    range: &Range<usize>,
) -> String {
    let mut s = format!("{format}\n");
    for (k, v) in keys.iter().zip(fields) {
        s += &format!("# {k}: {v}\n");
    }
    s += &format!(
        "# shard: {shard}\n# points: {}..{}\n",
        range.start, range.end
    );
    s
}

/// The first key whose values differ, as `its KEY is `B`, not `A``.
pub(crate) fn first_difference(keys: &[&str], a: &[String], b: &[String]) -> Option<String> {
    keys.iter()
        .zip(a.iter().zip(b))
        .find(|(_, (a, b))| a != b)
        .map(|(k, (a, b))| format!("its {k} is `{b}`, not `{a}`"))
}

/// The settings text of a variant's basin options (the header's
/// `settings`).
pub fn settings_text(variant: Variant) -> String {
    format!("{:?}", figures::settings::basin_options(variant))
}

/// The whole map file of `map` under `head`.
pub fn map_text(head: &BasinHeader, map: &BasinMap<4>) -> String {
    let n = map.points.len();
    let mut s = head.text(MAP_FORMAT, Shard::WHOLE, &(0..n));
    s += &format!("# attractors: {}\n", map.attractors.len());
    for a in &map.attractors {
        let p = a.sample.last().copied().unwrap_or([f64::NAN; 4]);
        s += &format!(
            "# attractor {}: {}, {} cells, {}, last section point {} {} {} {}\n",
            a.id,
            if a.discovered { "discovered" } else { "late" },
            a.cells.len(),
            if a.features.is_some() {
                "matched by features"
            } else {
                "matched by cells"
            },
            p[0],
            p[1],
            p[2],
            p[3]
        );
    }
    s += MAP_COLUMNS;
    s.push('\n');
    for (k, p) in map.points.iter().enumerate() {
        let x = map.slice.point(k);
        let (id, because) = match p {
            BasinPoint::Attractor { id, .. } => (*id as i64, ""),
            BasinPoint::Escaped { .. } => (-1, ""),
            BasinPoint::Undecided { reason, .. } => (-2, reason.name()),
        };
        s += &format!("{},{},{id},{},{because}\n", x[0], x[1], p.time());
    }
    s
}

/// The cells of one shard row, each as its text (numbers in Rust's
/// shortest round-trip form).
pub(crate) fn outcome_fields(o: &BasinOutcome<4>) -> Vec<String> {
    let row = |kind: &str, v: &[f64]| -> Vec<String> {
        std::iter::once(kind.to_string())
            .chain(v.iter().map(f64::to_string))
            .collect()
    };
    match o {
        BasinOutcome::Captured { id, t } => vec!["c".into(), id.to_string(), t.to_string()],
        BasinOutcome::Escaped { t } => row("e", &[*t]),
        BasinOutcome::Free { tail } => {
            let flat: Vec<f64> = tail.iter().flatten().copied().collect();
            row("f", &flat)
        }
        BasinOutcome::Featured { features } => row("g", features),
        BasinOutcome::Undecided => row("u", &[]),
    }
}

/// Write the shard rows of `outcomes` through a CSV writer
/// ([`figures::csv::row_writer`]).
pub(crate) fn write_outcomes(
    w: &mut (dyn Write + Send),
    outcomes: &[BasinOutcome<4>],
) -> std::io::Result<()> {
    let mut rows = figures::csv::row_writer(w);
    for o in outcomes {
        rows.write_record(outcome_fields(o))?;
    }
    rows.flush()
}

/// Parse the cells of one shard row.
pub(crate) fn parse_outcome(fields: &csv::StringRecord) -> Result<BasinOutcome<4>, String> {
    let mut parts = fields.iter();
    let kind = parts.next().unwrap_or("");
    let nums: Vec<f64> = parts
        .map(|p| {
            p.parse::<f64>()
                .map_err(|_| format!("`{p}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let point = |c: &[f64]| -> [f64; 4] { [c[0], c[1], c[2], c[3]] };
    match (kind, nums.len()) {
        ("c", 2) => {
            let id = nums[0];
            if id < 0.0 || id.fract() != 0.0 || id > u32::MAX as f64 {
                return Err(format!("`{id}` is not an attractor id"));
            }
            Ok(BasinOutcome::Captured {
                id: id as usize,
                t: nums[1],
            })
        }
        ("e", 1) => Ok(BasinOutcome::Escaped { t: nums[0] }),
        ("f", k) if k > 0 && k % 4 == 0 => Ok(BasinOutcome::Free {
            tail: nums.chunks(4).map(point).collect(),
        }),
        ("g", 8) => Ok(BasinOutcome::Featured { features: nums }),
        ("u", 0) => Ok(BasinOutcome::Undecided),
        _ => Err(format!(
            "{} fields: expected `c,id,t`, `e,t`, `f,` and section points of four values, \
             `g,` and 8 values, or `u`",
            fields.len()
        )),
    }
}

/// A shard file read back.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardFile {
    /// The header.
    pub header: BasinHeader,
    /// The shard.
    pub shard: Shard,
    /// The points it covers.
    pub range: Range<usize>,
    /// One outcome per point.
    pub outcomes: Vec<BasinOutcome<4>>,
}

/// Parse shard file `file` (its name, for the messages) of text `text`:
/// the `#` header line by line, then the column line and one outcome per
/// row as CSV ([`figures::csv::read_rows`]; rows of any length, each
/// checked for its kind).
///
/// # Errors
/// A message naming the file and the line that is wrong.
pub fn parse_shard(file: &str, text: &str) -> Result<ShardFile, String> {
    let mut lines = HeaderLines::new(text);
    match lines.next() {
        Some((_, SHARD_FORMAT)) => {}
        Some((_, MAP_FORMAT)) => return Err(format!(
            "{file}: a whole basin map, not a shard (write shards with `cargo xtask basins --shard K/N`)"
        )),
        _ => {
            return Err(format!(
                "{file}: not a basin shard file: its first line is not `{SHARD_FORMAT}`"
            ))
        }
    }
    let mut value = |key: &str| -> Result<String, String> {
        let (k, line) = lines.next().unwrap_or((0, ""));
        line.strip_prefix(&format!("# {key}: "))
            .map(str::to_string)
            .ok_or_else(|| format!("{file}, line {k}: expected `# {key}: …`, found `{line}`"))
    };
    let variant = value("variant")?;
    let n_text = value("n")?;
    let n = n_text
        .parse::<usize>()
        .map_err(|_| format!("{file}: `# n: {n_text}`: expected a whole number"))?;
    let settings = value("settings")?;
    let inputs = value("inputs")?;
    let git_revision = value("git_revision")?;
    let shard = Shard::parse(&value("shard")?).map_err(|e| format!("{file}: {e}"))?;
    let points = value("points")?;
    let range = points
        .split_once("..")
        .and_then(|(a, b)| Some(a.parse::<usize>().ok()?..b.parse::<usize>().ok()?))
        .ok_or_else(|| format!("{file}: `# points: {points}`: expected a..b"))?;
    let (first_line, body) = lines.rest();
    let mut outcomes = Vec::with_capacity(range.len());
    figures::csv::read_table(file, body, first_line, true, SHARD_COLUMNS, |r| {
        outcomes.push(parse_outcome(r.fields)?);
        Ok(())
    })?;
    Ok(ShardFile {
        header: BasinHeader {
            variant,
            n,
            settings,
            inputs,
            git_revision,
        },
        shard,
        range,
        outcomes,
    })
}

/// Write shard file `shard` (points `range`, one outcome each) of the map
/// `head` describes.
///
/// # Errors
/// The writer's.
pub fn write_shard(
    w: &mut (dyn Write + Send),
    head: &BasinHeader,
    shard: Shard,
    range: &Range<usize>,
    outcomes: &[BasinOutcome<4>],
) -> std::io::Result<()> {
    w.write_all(head.text(SHARD_FORMAT, shard, range).as_bytes())?;
    writeln!(w, "{SHARD_COLUMNS}")?;
    write_outcomes(w, outcomes)
}

/// Whether `text` is a basin shard or map file (the merge's dispatch).
pub fn is_basin_file(text: &str) -> bool {
    matches!(text.lines().next(), Some(SHARD_FORMAT | MAP_FORMAT))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One shard row read back through CSV, as the shard reader reads it.
    fn parse_row(line: &str) -> Result<BasinOutcome<4>, String> {
        let mut out = None;
        figures::csv::read_rows("row", line, 1, true, |r| {
            out = Some(parse_outcome(r.fields)?);
            Ok(())
        })?;
        out.ok_or_else(|| "no row".into())
    }

    #[test]
    fn every_outcome_reads_back_bit_for_bit() {
        let outcomes = [
            BasinOutcome::Captured {
                id: 3,
                t: 0.1 + 0.2,
            },
            BasinOutcome::Escaped { t: 1e-300 },
            BasinOutcome::Free {
                tail: vec![[1.0 / 3.0, -0.0, 5e-324, 1e300], [2.0, -1.5, 0.7, f64::MAX]],
            },
            BasinOutcome::Featured {
                features: (0..8).map(|k| (k as f64).sqrt() / 7.0).collect(),
            },
            BasinOutcome::Undecided,
        ];
        // the bytes the writer wrote before it went through csv
        let mut w: Vec<u8> = Vec::new();
        write_outcomes(&mut w, &outcomes[..2]).unwrap();
        assert_eq!(w, format!("c,3,{}\ne,{}\n", 0.1 + 0.2, 1e-300).as_bytes());
        for o in &outcomes {
            let row = figures::csv::row_text(outcome_fields(o));
            assert_eq!(row, outcome_fields(o).join(","));
            let back = parse_row(&row).unwrap();
            assert_eq!(format!("{back:?}"), format!("{o:?}"));
            assert_eq!(&back, o);
        }
        for bad in [
            "c,1",
            "c,-1,2",
            "c,1.5,2",
            "e",
            "f,1,2,3",
            "g,1",
            "x,1",
            "e,a",
            "u,1",
            "g,1,2,3,4,5,6,7,8,9,10,11,12",
            "e,\"1,5\"",
        ] {
            assert!(parse_row(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_bad_row_of_a_shard_file_is_refused_naming_the_file_and_the_line() {
        let head = BasinHeader {
            variant: "printed".into(),
            n: 2,
            settings: "S { a: 1, b: 2 }".into(),
            inputs: r#"{"f":0.4,"omega":1.1}"#.into(),
            git_revision: "abc".into(),
        };
        let outcomes = [
            BasinOutcome::Captured { id: 0, t: 2.5 },
            BasinOutcome::Escaped { t: 3.0 },
            BasinOutcome::Undecided,
            BasinOutcome::Free {
                tail: vec![[1.0, 2.0, 3.0, 4.0]],
            },
        ];
        let mut w: Vec<u8> = Vec::new();
        write_shard(&mut w, &head, Shard::WHOLE, &(0..4), &outcomes).unwrap();
        let text = String::from_utf8(w).unwrap();
        // the header's values hold commas and are not CSV; rows from line 10
        assert_eq!(parse_shard("b.csv", &text).unwrap().outcomes, outcomes);
        // a quoted cell is one cell, as CSV has it
        let quoted = text.replace("\ne,3\n", "\n\"e\",\"3\"\n");
        assert_eq!(parse_shard("b.csv", &quoted).unwrap().outcomes, outcomes);
        for (bad, says) in [
            (
                text.replace("\ne,3\n", "\ne,\"3,5\"\n"),
                "b.csv, line 11: `3,5` is not a number (the row `e,\"3,5\"`)",
            ),
            (
                text.replace("\nc,0,2.5\n", "\nc,0\n"),
                "b.csv, line 10: 2 fields: expected `c,id,t`",
            ),
            (
                text[..text.len() - "3,4\n".len() - 1].to_string(),
                "b.csv, line 13: 3 fields: expected",
            ),
            // an unclosed quote takes the rest of the file into its cell
            (
                text.replace("\nu\n", "\nu,\"\n"),
                "b.csv, line 12: `\nf,1,2,3,4\n` is not a number (the row `u,\"\\nf,1,2,3,4`)",
            ),
            (
                text.replace("\noutcome\n", "\noutcomes\n"),
                "b.csv, line 9: expected the column line `outcome`",
            ),
        ] {
            let e = parse_shard("b.csv", &bad).unwrap_err();
            assert!(e.starts_with(says), "{e}");
        }
    }
}
