//! The plane file of `cargo xtask plane` and of the planes' point data: a
//! `#` header ([`PlaneHeader`]: variant, axes, settings, inputs, revision,
//! shard and range), the column line [`COLUMNS`], then one row per point in
//! index order; [`parse_file`] reads one back for `cargo xtask merge`.

use std::ops::Range;

use analysis::{AttractorClass, Axis, CertifyOptions, ClassifyOptions, PlaneGrid, PlanePoint};

/// First line of a plane file.
pub const FORMAT: &str = "# fuel-slosh plane v2";

/// The columns of a point row (empty cells for absent values): index,
/// `(ix, iy)`, `(x, y)`, the certified class, its period, why undecided
/// (short), λ1, σ, K, return distance, escape time, λ1, σ, K of the halved
/// window; then the certificate: max |μ|, Newton's residual and the λ1 the
/// multipliers imply (periodic), the resolution `c/T` and the window `T`
/// of the last round, the rounds run, and why undecided (a code of
/// [`analysis::CertifiedClass::undecided_code`]).
pub const COLUMNS: &str = "index,ix,iy,x,y,class,period,undecided,lambda1,sigma,k,\
                           return_distance,escape_time,lambda1_half,sigma_half,k_half,\
                           max_mu,newton_residual,implied_lambda1,resolution,window,rounds,\
                           undecided_because";

/// A value as its shortest exact text (`{:?}` of `f64`), or empty.
fn cell(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:?}"))
}

/// The row of a point (no newline), written through the `csv` crate
/// ([`crate::csv::row_text`]): the bytes of its [`row_fields`] joined by
/// commas.
pub fn row(grid: &PlaneGrid, p: &PlanePoint) -> String {
    crate::csv::row_text(row_fields(grid, p))
}

/// The cells of a point's row, in the order of [`COLUMNS`], each as its
/// text (numbers in their shortest exact form, empty for absent values).
pub fn row_fields(grid: &PlaneGrid, p: &PlanePoint) -> [String; 23] {
    let (ix, iy) = grid.coords(p.index);
    let e = &p.evidence;
    let undecided = match p.class {
        AttractorClass::Undecided(u) => u.name(),
        _ => "",
    };
    let periodic = match p.certified {
        analysis::CertifiedClass::Periodic(c) => Some(c),
        _ => None,
    };
    let text = |v: &dyn std::fmt::Display| v.to_string();
    [
        text(&p.index),
        text(&ix),
        text(&iy),
        format!("{:?}", p.x),
        format!("{:?}", p.y),
        p.class.name().to_string(),
        p.class.period().map_or(String::new(), |n| n.to_string()),
        undecided.to_string(),
        cell(e.lambda1),
        cell(e.sigma),
        cell(e.k),
        cell(e.return_distance),
        cell(e.escape_time),
        cell(p.halved.lambda1),
        cell(p.halved.sigma),
        cell(p.halved.k),
        cell(periodic.map(|c| c.max_mu)),
        cell(periodic.map(|c| c.newton_residual)),
        cell(periodic.map(|c| c.implied_lambda1)),
        format!("{:?}", p.resolution),
        format!("{:?}", e.window),
        text(&p.rounds),
        p.certified.undecided_code().unwrap_or_default(),
    ]
}

/// The settings of a plane run as one line of text (every option that
/// changes a point's result).
pub fn settings_text(quality: &str, c: &CertifyOptions) -> String {
    let o = &c.classify;
    let p = &c.periodic;
    let t = &c.torus;
    let certify = format!(
        " max_record={:?} max_period={} recurrence_tol={:?} candidates={} residual_tol={:?} \
         max_iter={} min_damping={:?} minimal_tol={:?} approach_periods={} rate_tol={:?} \
         floor={:?} torus_points={} gap_ratio={:?} max_gap={:?} rotation_tol={:?} \
         max_denominator={} second_exponent_window={:?}",
        c.max_record,
        p.max_period,
        p.recurrence_tol,
        p.candidates,
        p.residual_tol,
        p.max_iter,
        p.min_damping,
        p.minimal_tol,
        p.approach_periods,
        p.rate_tol,
        p.floor,
        t.min_points,
        t.gap_ratio,
        t.max_gap,
        t.rotation_tol,
        t.max_denominator,
        c.second_exponent_window,
    );
    classify_text(quality, o) + &certify
}

fn classify_text(quality: &str, o: &ClassifyOptions) -> String {
    format!(
        "quality={quality} dt={:?} windows={} transient={:?} record={:?} align={:?} reorth={:?} \
         batches={} seed={} samples_per_period={} component={} period_tol={:?} max_period={} \
         escape={:?} sigma_factor={:?} resolution={:?} k_chaos={:?} zero_one={:?}",
        o.orbit.dt,
        o.orbit.windows.name(),
        o.orbit.transient,
        o.orbit.record,
        o.align,
        o.reorth_interval,
        o.batches,
        o.seed,
        o.samples_per_period,
        o.zero_one_component,
        o.orbit.period_tol,
        o.orbit.max_period,
        o.orbit.escape.max_norm,
        o.rule.sigma_factor,
        o.rule.resolution,
        o.rule.k_chaos,
        o.zero_one,
    )
}

/// What every shard of one plane shares: the header of a plane file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlaneHeader {
    /// Variant name.
    pub variant: String,
    /// x axis (`name:min:max:n`).
    pub x: String,
    /// y axis.
    pub y: String,
    /// [`settings_text`].
    pub settings: String,
    /// The parameters and initial condition (one-line JSON).
    pub inputs: String,
    /// The code's git revision.
    pub git_revision: String,
}

/// The keys of a header, in file order (then `shard` and `points`).
const KEYS: [&str; 6] = ["variant", "x", "y", "settings", "inputs", "git_revision"];

impl PlaneHeader {
    fn fields(&self) -> [&str; 6] {
        [
            &self.variant,
            &self.x,
            &self.y,
            &self.settings,
            &self.inputs,
            &self.git_revision,
        ]
    }

    /// The header lines of a file holding shard `shard` (points `range`),
    /// ending with the column line.
    pub fn text(&self, shard: analysis::Shard, range: &Range<usize>) -> String {
        let mut s = format!("{FORMAT}\n");
        for (k, v) in KEYS.iter().zip(self.fields()) {
            s += &format!("# {k}: {v}\n");
        }
        s += &format!(
            "# shard: {shard}\n# points: {}..{}\n{COLUMNS}\n",
            range.start, range.end
        );
        s
    }

    /// What differs from `other` (the first differing key, both values),
    /// or `None`.
    pub fn difference(&self, other: &PlaneHeader) -> Option<String> {
        KEYS.iter()
            .zip(self.fields().iter().zip(other.fields()))
            .find(|(_, (a, b))| *a != b)
            .map(|(k, (a, b))| format!("its {k} is `{b}`, not `{a}`"))
    }

    /// The grid the header's axes describe.
    ///
    /// # Errors
    /// A message for an axis that does not parse.
    pub fn grid(&self) -> Result<PlaneGrid, String> {
        let axis = |t: &str| Axis::parse(t).map_err(|e| e.to_string());
        Ok(PlaneGrid {
            x: axis(&self.x)?,
            y: axis(&self.y)?,
        })
    }
}

/// A plane file read back: its header, shard, range and point rows (as
/// text, each checked to carry its index).
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneFile {
    /// The header.
    pub header: PlaneHeader,
    /// The shard.
    pub shard: analysis::Shard,
    /// The points it covers.
    pub range: Range<usize>,
    /// The point rows, without newlines.
    pub rows: Vec<String>,
}

/// Parse plane file `file` (its name, for the messages) of text `text`:
/// the header line by line, then the column line and the rows as CSV
/// ([`crate::csv::read_rows`]: every row as long as the column line).
///
/// # Errors
/// A message naming the file and the line that is wrong.
pub fn parse_file(file: &str, text: &str) -> Result<PlaneFile, String> {
    let mut lines = crate::csv::HeaderLines::new(text);
    if lines.next().map(|(_, l)| l) != Some(FORMAT) {
        return Err(format!(
            "{file}: not a plane file: its first line is not `{FORMAT}`"
        ));
    }
    let mut value = |key: &str| -> Result<String, String> {
        let (k, line) = lines.next().unwrap_or((0, ""));
        line.strip_prefix(&format!("# {key}: "))
            .map(str::to_string)
            .ok_or_else(|| {
                format!("{file}, line {k}: expected the header line `# {key}: …`, found `{line}`")
            })
    };
    let mut f = [(); 6].map(|_| String::new());
    for (slot, k) in f.iter_mut().zip(KEYS) {
        *slot = value(k)?;
    }
    let shard = analysis::Shard::parse(&value("shard")?).map_err(|e| format!("{file}: {e}"))?;
    let points = value("points")?;
    let range = points
        .split_once("..")
        .and_then(|(a, b)| Some(a.parse::<usize>().ok()?..b.parse::<usize>().ok()?))
        .ok_or_else(|| format!("{file}: `# points: {points}`: expected a..b"))?;
    let [variant, x, y, settings, inputs, git_revision] = f;
    let header = PlaneHeader {
        variant,
        x,
        y,
        settings,
        inputs,
        git_revision,
    };
    let (first_line, body) = lines.rest();
    let mut rows = Vec::with_capacity(range.len());
    crate::csv::read_table(file, body, first_line, false, COLUMNS, |r| {
        let want = range.start + rows.len();
        let index = r.fields.get(0).and_then(|s| s.parse::<usize>().ok());
        if index != Some(want) {
            return Err(format!("not the row of point {want}"));
        }
        rows.push(r.text.to_string());
        Ok(())
    })?;
    Ok(PlaneFile {
        header,
        shard,
        range,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_header_round_trips_and_names_what_differs() {
        let h = PlaneHeader {
            variant: "printed".into(),
            x: "f:0.0:1.0:3".into(),
            y: "omega:0.5:2.0:2".into(),
            settings: "quality=quick".into(),
            inputs: "{}".into(),
            git_revision: "abc".into(),
        };
        let text = h.text(analysis::Shard::WHOLE, &(0..0));
        let f = parse_file("p.csv", &text).unwrap();
        assert_eq!(f.header, h);
        let other = PlaneHeader {
            git_revision: "def".into(),
            ..h.clone()
        };
        assert_eq!(
            h.difference(&other).unwrap(),
            "its git_revision is `def`, not `abc`"
        );
        // rows as CSV, each as long as the column line, each its point's
        let cells = |first: &str| {
            let mut c = vec![first.to_string(); 1];
            c.resize(COLUMNS.split(',').count(), String::new());
            c.join(",")
        };
        let rows = format!("{}\n{}\n", cells("\"0\""), cells("1"));
        let f = parse_file("p.csv", &(text.clone() + &rows)).unwrap();
        assert_eq!(f.rows, [cells("\"0\""), cells("1")]);
        for (bad, says) in [
            (
                format!("{}\n{}\n", cells("0"), cells("1") + ","),
                "p.csv, line 12: 24 fields where the first row has 23 (the row `1,,,",
            ),
            (
                format!("{}\n1,", cells("0")),
                "p.csv, line 12: 2 fields where",
            ),
            (
                format!("{}\n{}\n", cells("0"), cells("2")),
                "p.csv, line 12: not the row of point 1",
            ),
        ] {
            let e = parse_file("p.csv", &(text.clone() + &bad)).unwrap_err();
            assert!(e.starts_with(says), "{e}");
        }
        assert!(parse_file("p.csv", "nonsense")
            .unwrap_err()
            .starts_with("p.csv: not a plane file"));
    }
}
