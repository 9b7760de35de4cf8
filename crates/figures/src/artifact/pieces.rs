//! What several artifacts write alike: a per-variant CSV, a page as PNG +
//! SVG, the states of a run as CSV, the caption lines of one RK4 run, a
//! table as Markdown + JSON, and how an integration ended.

use analysis::Escape;
use serde::Serialize;

use crate::csv::Csv;
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Layout, Panels};
use crate::text::num;

/// Write `text` as the per-variant file `name`; returns its name.
///
/// # Errors
/// File errors, naming the file.
pub fn variant_csv(job: &Job<'_>, name: &str, text: &str) -> Result<String, FigureError> {
    job.out.write(&job.variant_file(name), text.as_bytes())
}

/// Draw a page of `layout` with `caption` and `panels` to the per-variant
/// `<stem>.png` and `<stem>.svg`; returns both names.
///
/// # Errors
/// As [`plot::render_pair`].
pub fn page<P: Panels>(
    job: &Job<'_>,
    stem: &str,
    layout: &Layout,
    caption: Vec<String>,
    panels: P,
) -> Result<Vec<String>, FigureError> {
    let drawing = plot::Figure::new(layout, caption, panels);
    plot::render_pair(job.out, &job.variant_file(stem), &drawing)
}

/// The CSV `t,theta,q,phi,psi` of state samples.
pub fn states_csv<'a>(samples: impl IntoIterator<Item = (f64, &'a [f64; 4])>) -> String {
    let mut csv = Csv::new(&["t", "theta", "q", "phi", "psi"]);
    for (t, x) in samples {
        csv.row(&[t, x[0], x[1], x[2], x[3]]);
    }
    csv.into_string()
}

/// The caption lines of one RK4 run of step `dt` from the job's initial
/// condition, plotted every `every` steps: variant, parameters, and the
/// initial condition with the integrator (`span` follows the step, e.g.
/// `", t ∈ [0, 300] s"`).
pub fn rk4_caption(job: &Job<'_>, dt: f64, every: usize, span: &str) -> Vec<String> {
    vec![
        plot::variant_line(job.variant),
        plot::params_caption(&job.params),
        format!(
            "{};  classical RK4, h = {dt} s{span}, plotted every {} s",
            plot::initial_caption(&job.initial.to_array()),
            num(dt * every as f64, 3)
        ),
    ]
}

/// How an integration ended, as summaries record it: `outcome`
/// (`completed` or `escaped`) and, for an escape, its time and (where the
/// figure records it) its reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ended {
    /// `completed` or `escaped`.
    pub outcome: &'static str,
    /// Escape time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub escape_time: Option<f64>,
    /// Why it escaped.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub escape_reason: Option<String>,
}

impl Ended {
    /// From an escape, if any, with its reason.
    pub fn new(escape: Option<&Escape<4>>) -> Self {
        match escape {
            None => Self {
                outcome: "completed",
                escape_time: None,
                escape_reason: None,
            },
            Some(e) => Self {
                outcome: "escaped",
                escape_time: Some(e.t),
                escape_reason: Some(e.reason.to_string()),
            },
        }
    }

    /// As [`Ended::new`] without the reason.
    pub fn without_reason(escape: Option<&Escape<4>>) -> Self {
        Self {
            escape_reason: None,
            ..Self::new(escape)
        }
    }
}

/// Write the table `tables/<stem>.md` and `tables/<stem>.json` (pretty
/// JSON, one trailing newline); returns both names.
///
/// # Errors
/// File errors, naming the file.
pub fn table_files(
    job: &Job<'_>,
    stem: &str,
    markdown: &str,
    json: &serde_json::Value,
) -> Result<Vec<String>, FigureError> {
    let json = serde_json::to_string_pretty(json).expect("json serialises") + "\n";
    Ok(vec![
        job.out
            .write(&format!("tables/{stem}.md"), markdown.as_bytes())?,
        job.out
            .write(&format!("tables/{stem}.json"), json.as_bytes())?,
    ])
}

/// The `integrator` of a summary for RK4 at a fixed step `dt`.
pub fn rk4_integrator(dt: f64) -> String {
    format!("rk4 h={dt}")
}
