//! The one interface of every registry entry: an [`Artifact`] has settings
//! per [`Quality`], computes typed data from a [`Job`], and renders that
//! data to files and a typed summary; [`run`] composes the three into what
//! the registry calls. The helpers below write what several artifacts
//! write alike: a per-variant CSV ([`variant_csv`]), a page as PNG + SVG
//! ([`page`]), and the outcome of one integration in a summary
//! ([`Ended`]).

use analysis::Escape;
use serde::Serialize;

use crate::csv::Csv;
use crate::error::FigureError;
use crate::job::{Job, Produced, Quality};
use crate::plot::{self, Layout, Panels};
use crate::text::num;

/// A figure or table: what it reproduces, its settings, its computation
/// and its drawing, apart.
pub trait Artifact {
    /// What of the paper it reproduces (one line, for the registry and the
    /// manifest).
    const REPRODUCES: &'static str;
    /// Its resolution (from [`crate::settings`]).
    type Settings;
    /// The typed result of the computation.
    type Data;
    /// The facts recorded in the manifest; must serialise to a JSON object.
    type Summary: Serialize;

    /// The settings at a quality.
    fn settings(quality: Quality) -> Self::Settings;

    /// Compute (polling `job.cancel`, drawing progress on `job.progress`);
    /// writes nothing.
    ///
    /// # Errors
    /// [`FigureError::Cancelled`], invalid parameters, analysis errors.
    fn compute(job: &Job<'_>, settings: &Self::Settings) -> Result<Self::Data, FigureError>;

    /// Write the files of `data`; returns their names (relative to the
    /// output root, in the order written) and the summary.
    ///
    /// # Errors
    /// File and plotting errors, naming the file.
    fn render(
        job: &Job<'_>,
        settings: &Self::Settings,
        data: &Self::Data,
    ) -> Result<(Vec<String>, Self::Summary), FigureError>;
}

/// Settings, compute, a last cancellation check, render: what every
/// registry entry runs.
///
/// # Errors
/// As [`Artifact::compute`] and [`Artifact::render`].
///
/// # Panics
/// If `A::Summary` does not serialise to a JSON object (a bug of `A`).
pub fn run<A: Artifact>(job: &Job<'_>) -> Result<Produced, FigureError> {
    let settings = A::settings(job.quality);
    let data = A::compute(job, &settings)?;
    job.check_cancelled()?;
    let (files, summary) = A::render(job, &settings, &data)?;
    match serde_json::to_value(summary) {
        Ok(serde_json::Value::Object(summary)) => Ok(Produced { files, summary }),
        other => panic!("a summary must serialise to a JSON object, got {other:?}"),
    }
}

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

/// The `integrator` of a summary for RK4 at a fixed step `dt`.
pub fn rk4_integrator(dt: f64) -> String {
    format!("rk4 h={dt}")
}

#[cfg(test)]
mod tests {
    use analysis::EscapeReason;

    use super::*;
    use crate::fig4_time_series::Summary;

    /// A summary as the manifest records it: through a JSON object.
    fn manifest_json(summary: &Summary) -> String {
        serde_json::to_value(summary).unwrap().to_string()
    }

    #[test]
    fn a_summary_keeps_its_json_types_and_leaves_absent_keys_out() {
        let escape = Escape {
            t: 8.55,
            last_t: 8.54,
            last_state: [0.0; 4],
            reason: EscapeReason::NonFinite,
        };
        let summary = |escape: Option<&Escape<4>>| Summary {
            integrator: rk4_integrator(0.01),
            t_end: 300.0,
            samples: 6001,
            ended: Ended::new(escape),
        };
        // keys sorted by name whatever the field order; a count is an
        // integer, a time a float; the escape keys only where it escaped
        assert_eq!(
            manifest_json(&summary(None)),
            r#"{"integrator":"rk4 h=0.01","outcome":"completed","samples":6001,"t_end":300.0}"#
        );
        assert_eq!(
            manifest_json(&summary(Some(&escape))),
            r#"{"escape_reason":"state became non-finite","escape_time":8.55,"integrator":"rk4 h=0.01","outcome":"escaped","samples":6001,"t_end":300.0}"#
        );
        assert_eq!(Ended::without_reason(Some(&escape)).escape_reason, None);
    }
}
