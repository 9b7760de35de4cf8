//! The one interface of every registry entry: an [`Artifact`] has settings
//! per [`Quality`], computes typed data from a [`Job`], and renders that
//! data to files and a typed summary; [`run`] composes the three into what
//! the registry calls. `pieces.rs` holds what several artifacts write
//! alike: a per-variant CSV ([`variant_csv`]), a page as PNG + SVG
//! ([`page`]), a table as Markdown + JSON ([`table_files`]), and the
//! outcome of one integration in a summary ([`Ended`]); `scratch.rs` the
//! unit tests' output directory and quick job.
//!
//! The family uses the job, the plotting kit, the CSV writer and the
//! number formats below it; every figure and table module uses it.

mod pieces;
#[cfg(test)]
mod scratch;

pub use pieces::{
    generated_by, initial_item, page, parameters_item, rk4_caption, rk4_integrator, states_csv,
    table_files, variant_csv, Ended,
};
#[cfg(test)]
pub(crate) use scratch::Scratch;

use serde::Serialize;

use crate::error::FigureError;
use crate::job::{Job, Produced};
use crate::settings::Quality;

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

#[cfg(test)]
mod tests {
    use analysis::{Escape, EscapeReason};

    use super::*;

    /// A summary such as Figure 4's: a string, a float, a count and an
    /// outcome flattened into it.
    #[derive(Serialize)]
    struct Summary {
        integrator: String,
        t_end: f64,
        samples: usize,
        #[serde(flatten)]
        ended: Ended,
    }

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
