//! The two file formats of `cargo xtask stability` and its `merge`,
//! written and read back bit for bit (numbers in Rust's shortest
//! round-trip form).
//!
//! Both start with a `#` header ([`StabilityHeader`]: variant, sweep,
//! states, box, samples, seed, settings, inputs, git revision; then the
//! shard and its draws).
//!
//! The **result file** (`# fuel-slosh stability v1`): one
//! `# attractor ID: …` line per global attractor (the values it lives at,
//! its largest share), then `value,attractor,count,share,lower,upper`: per
//! value of the sweep, one row per attractor alive there (by global id),
//! then the escapes (attractor `-1`) and the undecided draws (`-2`); the
//! share with its 95 % Wilson interval.
//!
//! The **shard file** (`# fuel-slosh stability shard v1`): the header
//! (shard `K/N`, its draws [`analysis::Shard::range`]), the column line
//! `outcome`, then per value a line `# value K: V` followed by one
//! [`BasinOutcome`] per draw of the shard, in the rows of the basin shard
//! file ([`crate::basin_file`]).

use std::io::Write;
use std::ops::Range;

use analysis::{Axis, BasinOutcome, GlobalContinuation, Shard, StateBox};
use model::{Inputs, Variant};

use figures::csv::{read_rows, read_table, HeaderLines};

use crate::basin_file::{
    first_difference, header_text, parse_outcome, settings_text, write_outcomes,
};
use crate::manifest::workspace_revision;

/// The most values of the sweep.
pub const MAX_VALUES: usize = 1000;
/// The most draws per value.
pub const MAX_SAMPLES: usize = 1_000_000;
/// The most draws over all values (samples × values): twice the largest
/// run the issue asks for (100 values × 10⁴ draws).
pub const MAX_STATES: usize = 2_000_000;

/// The header every file of the plan's run carries.
pub fn header(
    variant: Variant,
    sweep: &Axis,
    states: &StateBox<4>,
    slice: bool,
    inputs: &Inputs,
) -> StabilityHeader {
    StabilityHeader {
        variant: variant.name().to_string(),
        sweep: format!("{}:{}:{}:{}", sweep.name, sweep.min, sweep.max, sweep.n),
        states: if slice { "slice" } else { "box" }.to_string(),
        bounds: bounds_text(&states.min, &states.max),
        samples: states.samples,
        seed: states.seed,
        settings: settings_text(variant),
        inputs: serde_json::to_string(inputs).expect("inputs serialise"),
        git_revision: workspace_revision(),
    }
}

/// First line of a result file.
pub const RESULT_FORMAT: &str = "# fuel-slosh stability v1";
/// First line of a shard file.
pub const SHARD_FORMAT: &str = "# fuel-slosh stability shard v1";
const RESULT_COLUMNS: &str = "value,attractor,count,share,lower,upper";
const SHARD_COLUMNS: &str = "outcome";

const KEYS: [&str; 9] = [
    "variant",
    "sweep",
    "states",
    "box",
    "samples",
    "seed",
    "settings",
    "inputs",
    "git_revision",
];

/// Everything the shards of one run must agree on, as the text of each
/// key (variant, sweep, states, box, samples, seed, settings, inputs,
/// git_revision, in that order).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StabilityHeader {
    /// Variant name.
    pub variant: String,
    /// The sweep, `field:min:max:count`.
    pub sweep: String,
    /// `box` or `slice`.
    pub states: String,
    /// The box, `min0,…,min3..max0,…,max3`.
    pub bounds: String,
    /// Draws per value.
    pub samples: usize,
    /// The seed of the draws.
    pub seed: u64,
    /// The basin options (their `Debug` text).
    pub settings: String,
    /// The parameters and initial condition, one-line JSON.
    pub inputs: String,
    /// The code's git revision.
    pub git_revision: String,
}

impl StabilityHeader {
    fn fields(&self) -> [String; 9] {
        [
            self.variant.clone(),
            self.sweep.clone(),
            self.states.clone(),
            self.bounds.clone(),
            self.samples.to_string(),
            self.seed.to_string(),
            self.settings.clone(),
            self.inputs.clone(),
            self.git_revision.clone(),
        ]
    }

    fn text(&self, format: &str, shard: Shard, range: &Range<usize>) -> String {
        header_text(format, &KEYS, &self.fields(), shard, range)
    }

    /// What differs from `other` (the first differing key, both values),
    /// or `None`.
    pub fn difference(&self, other: &StabilityHeader) -> Option<String> {
        first_difference(&KEYS, &self.fields(), &other.fields())
    }
}

/// The text of a box: `min0,…,min3..max0,…,max3`.
pub fn bounds_text(min: &[f64; 4], max: &[f64; 4]) -> String {
    let join = |v: &[f64; 4]| v.map(|x| x.to_string()).join(",");
    format!("{}..{}", join(min), join(max))
}

/// The whole result file of `g` under `head`.
pub fn result_text(head: &StabilityHeader, g: &GlobalContinuation<4>) -> String {
    let mut s = head.text(RESULT_FORMAT, Shard::WHOLE, &(0..head.samples));
    let field = head.sweep.split(':').next().unwrap_or("value");
    s += &format!("# attractors: {}\n", g.lifetimes.len());
    for l in &g.lifetimes {
        let (k, count) = (l.born..=l.last)
            .filter_map(|k| {
                let v = &g.values[k];
                v.local(l.id)
                    .map(|i| (k, v.stability.fractions.attractors[i].count))
            })
            .fold(
                (l.born, 0),
                |best, (k, c)| if c > best.1 { (k, c) } else { best },
            );
        s += &format!(
            "# attractor {}: {field} = {} to {}, largest share {count}/{} at {field} = {}\n",
            l.id, g.values[l.born].value, g.values[l.last].value, head.samples, g.values[k].value
        );
    }
    s += RESULT_COLUMNS;
    s.push('\n');
    for v in &g.values {
        let fr = &v.stability.fractions;
        let mut alive: Vec<(i64, &analysis::Fraction)> = v
            .ids
            .iter()
            .zip(&fr.attractors)
            .map(|(&id, f)| (id as i64, f))
            .collect();
        alive.sort_by_key(|r| r.0);
        let rows = alive
            .into_iter()
            .chain([(-1, &fr.escaped), (-2, &fr.undecided)]);
        for (id, f) in rows {
            s += &format!(
                "{},{id},{},{},{},{}\n",
                v.value, f.count, f.value, f.lower, f.upper
            );
        }
    }
    s
}

/// Write the head of shard `shard` (draws `range`) of the run `head`
/// describes, up to its column line; the values follow by
/// [`write_value`], one at a time as they are computed.
///
/// # Errors
/// The writer's.
pub fn write_shard_head(
    w: &mut (dyn Write + Send),
    head: &StabilityHeader,
    shard: Shard,
    range: &Range<usize>,
) -> std::io::Result<()> {
    w.write_all(head.text(SHARD_FORMAT, shard, range).as_bytes())?;
    writeln!(w, "{SHARD_COLUMNS}")
}

/// Write value `k` (`value`) of a shard file: its line, then one outcome
/// per draw.
///
/// # Errors
/// The writer's.
pub fn write_value(
    w: &mut (dyn Write + Send),
    k: usize,
    value: f64,
    outcomes: &[BasinOutcome<4>],
) -> std::io::Result<()> {
    writeln!(w, "# value {k}: {value}")?;
    write_outcomes(w, outcomes)
}

/// A shard file read back.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardFile {
    /// The header.
    pub header: StabilityHeader,
    /// The shard.
    pub shard: Shard,
    /// The draws it covers.
    pub range: Range<usize>,
    /// The values, as written.
    pub values: Vec<f64>,
    /// Per value, one outcome per draw of the range.
    pub outcomes: Vec<Vec<BasinOutcome<4>>>,
}

/// A `# value K: V` line of a shard's body and the rows after it, up to
/// the next such line.
struct ValueRows<'a> {
    /// The value line's number in the file and its text.
    line: (u64, &'a str),
    /// The number of the first line of its rows, and their text.
    rows: (u64, &'a str),
}

/// The body of a shard file (from its line `first_line`) cut at its
/// `# value` lines: the text before the first (the column line), then
/// each value line and its rows.
fn cut_at_values(first_line: u64, body: &str) -> ((u64, &str), Vec<ValueRows<'_>>) {
    let mut lines = HeaderLines::new(body);
    // (value line number, its text, byte where it starts, byte after it)
    let mut cuts = Vec::new();
    loop {
        let at = body.len() - lines.rest().1.len();
        let Some((n, line)) = lines.next() else { break };
        if line.starts_with("# value ") {
            cuts.push((n, line, at, body.len() - lines.rest().1.len()));
        }
    }
    let abs = |n: u64| first_line + n - 1;
    let head = (
        first_line,
        &body[..cuts.first().map_or(body.len(), |c| c.2)],
    );
    let values = cuts
        .iter()
        .enumerate()
        .map(|(i, &(n, line, _, after))| {
            let end = cuts.get(i + 1).map_or(body.len(), |c| c.2);
            ValueRows {
                line: (abs(n), line),
                rows: (abs(n + 1), &body[after..end]),
            }
        })
        .collect();
    (head, values)
}

/// Parse shard file `file` (its name, for the messages) of text `text`:
/// the `#` header line by line, then the column line and, per value, its
/// `# value K: V` line and one outcome per row as CSV
/// ([`figures::csv::read_rows`]; rows of any length, each checked for its
/// kind).
///
/// # Errors
/// A message naming the file and the line that is wrong.
pub fn parse_shard(file: &str, text: &str) -> Result<ShardFile, String> {
    let mut lines = HeaderLines::new(text);
    match lines.next() {
        Some((_, SHARD_FORMAT)) => {}
        Some((_, RESULT_FORMAT)) => {
            return Err(format!(
                "{file}: a whole stability result, not a shard (write shards with \
                 `cargo xtask stability --shard K/N`)"
            ))
        }
        _ => {
            return Err(format!(
                "{file}: not a stability shard file: its first line is not `{SHARD_FORMAT}`"
            ))
        }
    }
    let mut value = |key: &str| -> Result<String, String> {
        let (k, line) = lines.next().unwrap_or((0, ""));
        line.strip_prefix(&format!("# {key}: "))
            .map(str::to_string)
            .ok_or_else(|| format!("{file}, line {k}: expected `# {key}: …`, found `{line}`"))
    };
    let mut f: Vec<String> = Vec::with_capacity(KEYS.len());
    for key in KEYS {
        f.push(value(key)?);
    }
    let whole = |key: &str, t: &str| {
        t.parse::<u64>()
            .map_err(|_| format!("{file}: `# {key}: {t}`: expected a whole number"))
    };
    let samples = whole("samples", &f[4])? as usize;
    let seed = whole("seed", &f[5])?;
    let shard = Shard::parse(&value("shard")?).map_err(|e| format!("{file}: {e}"))?;
    let points = value("points")?;
    let range = points
        .split_once("..")
        .and_then(|(a, b)| Some(a.parse::<usize>().ok()?..b.parse::<usize>().ok()?))
        .ok_or_else(|| format!("{file}: `# points: {points}`: expected a..b"))?;
    let (first_line, body) = lines.rest();
    let ((head_line, head), cuts) = cut_at_values(first_line, body);
    read_table(file, head, head_line, true, SHARD_COLUMNS, |_| {
        Err("an outcome before `# value 0: …`".into())
    })?;
    let (mut values, mut outcomes): (Vec<f64>, Vec<Vec<BasinOutcome<4>>>) = (vec![], vec![]);
    for ValueRows {
        line: (k, l),
        rows: (rows_line, rows),
    } in cuts
    {
        let v = l["# value ".len()..]
            .split_once(": ")
            .filter(|(i, _)| i.parse::<usize>().ok() == Some(values.len()))
            .and_then(|(_, v)| v.parse::<f64>().ok().filter(|v| v.is_finite()))
            .ok_or_else(|| {
                format!(
                    "{file}, line {k}: expected `# value {}: ` and a finite number, found `{l}`",
                    values.len()
                )
            })?;
        let mut list = Vec::with_capacity(range.len());
        read_rows(file, rows, rows_line, true, |r| {
            list.push(parse_outcome(r.fields)?);
            Ok(())
        })?;
        values.push(v);
        outcomes.push(list);
    }
    Ok(ShardFile {
        header: StabilityHeader {
            variant: f[0].clone(),
            sweep: f[1].clone(),
            states: f[2].clone(),
            bounds: f[3].clone(),
            samples,
            seed,
            settings: f[6].clone(),
            inputs: f[7].clone(),
            git_revision: f[8].clone(),
        },
        shard,
        range,
        values,
        outcomes,
    })
}

/// Whether `text` is a stability shard or result file (the merge's
/// dispatch).
pub fn is_stability_file(text: &str) -> bool {
    matches!(text.lines().next(), Some(SHARD_FORMAT | RESULT_FORMAT))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn head() -> StabilityHeader {
        StabilityHeader {
            variant: "printed".into(),
            sweep: "f:0:1:2".into(),
            states: "box".into(),
            bounds: bounds_text(&[-1.5; 4], &[1.5; 4]),
            samples: 4,
            seed: 2013,
            settings: "S".into(),
            inputs: "{}".into(),
            git_revision: "abc".into(),
        }
    }

    #[test]
    fn a_shard_file_reads_back_bit_for_bit() {
        let outcomes = vec![
            vec![
                BasinOutcome::Captured {
                    id: 0,
                    t: 0.1 + 0.2,
                },
                BasinOutcome::Escaped { t: 3.0 },
            ],
            vec![BasinOutcome::Undecided, BasinOutcome::Escaped { t: 1e-300 }],
        ];
        let shard = Shard::new(1, 2).unwrap();
        let mut w: Vec<u8> = Vec::new();
        write_shard_head(&mut w, &head(), shard, &(0..2)).unwrap();
        for (k, o) in outcomes.iter().enumerate() {
            write_value(&mut w, k, k as f64, o).unwrap();
        }
        let back = parse_shard("s.csv", std::str::from_utf8(&w).unwrap()).unwrap();
        assert_eq!(back.header, head());
        assert_eq!((back.shard, back.range), (shard, 0..2));
        assert_eq!(back.values, [0.0, 1.0]);
        assert_eq!(back.outcomes, outcomes);
        let text = String::from_utf8(w).unwrap();
        for (bad, says) in [
            (text.replace("# value 1: 1", "# value 2: 1"), "line 17"),
            (text.replace("# value 0: 0", "# value 0: NaN"), "finite"),
            (text.replace("# samples: 4", "# samples: -4"), "samples"),
            (text.replace("c,0,", "c,x,"), "line 15"),
            (
                text.replacen("# fuel-slosh stability shard v1", "x", 1),
                "first line",
            ),
            (text.replace("# value 0: 0\n", ""), "before `# value 0"),
            // a quoted cell is one cell: `3,5` is not a number
            (
                text.replace("\ne,3\n", "\ne,\"3,5\"\n"),
                "s.csv, line 16: `3,5` is not a number (the row `e,\"3,5\"`)",
            ),
            (text.replace("\nc,0,", "\nc,"), "s.csv, line 15: 2 fields"),
            // cut short in its last row
            (
                text[..text.rfind("\ne,").unwrap() + 2].to_string(),
                "s.csv, line 19: 1 fields",
            ),
        ] {
            let e = parse_shard("s.csv", &bad).unwrap_err();
            assert!(e.starts_with("s.csv") && e.contains(says), "{e}");
        }
    }
}
