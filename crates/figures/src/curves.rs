//! The bifurcation curves in the planes' two parameters (registry id
//! `curves`; not in the paper): the fold, period-doubling and
//! Neimark–Sacker points of the `branches` continued in (F, ω) and
//! (Kc, ωs), computed by [`crate::compute::curves`] (its docs state the
//! method and which points start a curve), drawn on the `planes` figure.
//!
//! Files (per variant): `curves.csv`, one row per curve point (plane,
//! curve, kind, period, direction, the two parameters, the critical
//! multiplier, whether the other multipliers are inside the unit circle,
//! whether a Neimark–Sacker point is a neutral saddle), and
//! `curves_codim2.csv`, one row per codimension-two point (plane, curve,
//! kind, the two parameters and their error bound).

use serde::Serialize;

use crate::artifact::{variant_csv, Artifact};
use crate::compute::curves::{codim2_csv, direction_name, points_csv, PlaneCurve, VariantCurves};
use crate::error::FigureError;
use crate::job::Job;
use crate::settings::curves::{settings, Settings};
use crate::settings::Quality;
use crate::text::{at_error, sig};

/// The curves of a variant (registry id `curves`).
#[derive(Debug, Clone, Copy)]
pub struct Curves;

/// One plane's curves in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlaneSummary {
    /// Plane id.
    pub plane: &'static str,
    /// The fixed second parameter the starts were located at.
    pub fixed: f64,
    /// `kind (period k) from value, direction: points, stop`.
    pub curves: Vec<String>,
    /// `kind at (a ± e, b ± e)` per codimension-two point.
    pub codim2: Vec<String>,
    /// Crossings of the fixed line, and how many match a located
    /// one-parameter point of the same kind and period.
    pub crossings: usize,
    /// Of which matched.
    pub crossings_matched: usize,
    /// Failed starts with their reason.
    pub failures: Vec<String>,
    /// Located points not continued.
    pub skipped: usize,
}

/// The manifest facts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Per plane.
    pub planes: Vec<PlaneSummary>,
}

/// How a curve stopped, in words.
pub fn stop_text(c: &PlaneCurve) -> String {
    match &c.curve.stop {
        analysis::CurveStop::RangeEnd { a, b } => {
            format!("left the plane at ({}, {})", sig(*a, 6), sig(*b, 6))
        }
        analysis::CurveStop::Escaped(_) => "the orbit escaped".into(),
        analysis::CurveStop::NewtonFailed { a, b, .. } => {
            format!("the corrector failed at ({}, {})", sig(*a, 6), sig(*b, 6))
        }
        analysis::CurveStop::StepLimit => "step limit".into(),
        analysis::CurveStop::Closed { shift: 0 } => "closed".into(),
        analysis::CurveStop::Closed { shift } => format!(
            "back at its start with the section points shifted by {shift} (it passed through an orbit of lower period)"
        ),
    }
}

/// The curve's label in files: `kind pk from value (direction)`.
pub fn curve_label(c: &PlaneCurve) -> String {
    format!(
        "{} p{} from {} ({})",
        c.curve.kind,
        c.curve.period,
        sig(c.start.p, 8),
        direction_name(c.direction)
    )
}

impl Artifact for Curves {
    const REPRODUCES: &'static str = "fold, period-doubling and Neimark–Sacker curves in (F, ω) and (Kc, ωs), with their codimension-two points (not in the paper)";
    type Settings = Settings;
    type Data = VariantCurves;
    type Summary = Summary;

    fn settings(quality: Quality) -> Settings {
        settings(quality)
    }

    fn compute(job: &Job<'_>, _: &Settings) -> Result<VariantCurves, FigureError> {
        job.curves(job.variant).cloned()
    }

    fn render(
        job: &Job<'_>,
        _: &Settings,
        data: &VariantCurves,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let files = vec![
            variant_csv(job, "curves.csv", &points_csv(&data.planes))?,
            variant_csv(job, "curves_codim2.csv", &codim2_csv(&data.planes))?,
        ];
        let planes = data
            .planes
            .iter()
            .map(|p| {
                let crossings: Vec<_> = p.curves.iter().flat_map(|c| &c.crossings).collect();
                PlaneSummary {
                    plane: p.spec.id,
                    fixed: p.fixed,
                    curves: p
                        .curves
                        .iter()
                        .map(|c| {
                            format!(
                                "{}: {} points, {}",
                                curve_label(c),
                                c.curve.points.len(),
                                stop_text(c)
                            )
                        })
                        .collect(),
                    codim2: p
                        .curves
                        .iter()
                        .flat_map(|c| &c.curve.codim2)
                        .map(|z| {
                            format!(
                                "{} at ({}, {})",
                                z.kind,
                                at_error(z.a, z.error),
                                at_error(z.b, z.error)
                            )
                        })
                        .collect(),
                    crossings: crossings.len(),
                    crossings_matched: crossings.iter().filter(|x| x.matched.is_some()).count(),
                    failures: p.failures.clone(),
                    skipped: p.skipped.len(),
                }
            })
            .collect();
        Ok((files, Summary { planes }))
    }
}

#[cfg(test)]
mod tests {
    use model::Variant;

    use super::*;
    use crate::artifact::Scratch;

    #[test]
    fn the_quick_curves_of_the_printed_model_follow_its_neimark_sacker_point() {
        let scratch = Scratch::new("curves");
        let produced = scratch.run::<Curves>(Variant::Printed).unwrap();
        assert_eq!(
            produced.files,
            ["printed/curves.csv", "printed/curves_codim2.csv"]
        );
        let csv = scratch.read("printed/curves.csv");
        let mut lines = csv.lines();
        assert_eq!(
            lines.next(),
            Some("plane,curve,kind,period,direction,x,y,critical_re,critical_im,others_stable,neutral_saddle")
        );
        // the (F, ω) curves start at the F branch's Neimark–Sacker point on
        // ω = 1.1, both ways; on the unit circle but where a 1:1
        // resonance turned the pair real (a neutral saddle)
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert!(
            rows.iter().any(|r| r[4] == "increasing") && rows.iter().any(|r| r[4] == "decreasing")
        );
        for r in &rows {
            assert_eq!((r[0], r[2], r[3]), ("f_omega", "Neimark-Sacker", "1"));
            let (re, im): (f64, f64) = (r[7].parse().unwrap(), r[8].parse().unwrap());
            if r[10] == "false" {
                assert!((re.hypot(im) - 1.0).abs() < 1e-5, "{r:?}");
            } else {
                assert!(im == 0.0 && re > 1.0, "{r:?}");
            }
        }
        let first = &rows[0];
        assert_eq!(first[6], "1.1000000");
        let planes = produced.summary["planes"].as_array().unwrap();
        assert_eq!(planes[0]["plane"], "f_omega");
        assert_eq!(planes[0]["failures"].as_array().unwrap().len(), 0);
    }
}
