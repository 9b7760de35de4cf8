//! Two-parameter planes: where chaos lives, where the periodic windows are
//! and where the model escapes, over (F, ω) and (Kc, ωs), every other
//! parameter as given (Table 1 by default). Not a figure of the paper: the
//! planes hold the slices of Figures 7 and 8 (drawn on them) and judge the
//! claim that chaos persists across the parameter ranges
//! ([`crate::audit`], `fig7.robust`).
//!
//! Each point is one run of [`analysis::Plane::for_each`] (ensemble lanes,
//! Figure 8's classification: λ1 ± σ, the 0-1 test, the section period,
//! the class rule) from the stated initial condition, at the resolution of
//! [`crate::settings::planes`].
//!
//! Files (per variant): `planes.png` (per plane, λ1 on a diverging scale
//! centred on zero with escapes in their own colour, and the class map with
//! periodic regions by period; the Table 1 point and the Figure 7 and 8
//! slices drawn on both), `planes.csv` (one row per plane: counts and
//! chaotic fraction and area per class; committed) and
//! `planes_<plane>_points.csv` (every point, in the format of
//! [`COLUMNS`]; regenerated, git-ignored).
//!
//! The points are computed by [`crate::compute::planes`]; `format.rs` is
//! the format of the plane files of `cargo xtask plane` (a `#` header,
//! [`PlaneHeader`], then the rows of [`COLUMNS`]), so that the figure's
//! point data and the command's files are one format; `draw.rs` draws the
//! maps.

mod curves_page;
mod draw;
mod format;
mod overlay;

pub use curves_page::write_curves_page;
pub use format::{
    parse_file, row, row_fields, settings_text, PlaneFile, PlaneHeader, COLUMNS, FORMAT,
};
// the plane computation `cargo xtask plane` runs, where it has always been
pub use crate::compute::planes::{for_each_point, validate_axes, validate_axis, PLANES};

use analysis::WindowUnit;
use serde::Serialize;

use crate::artifact::{variant_csv, Artifact};
use crate::compute::curves::VariantCurves;
use crate::compute::planes::{self as data, ClassCounts, PlaneData};
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Layout};
use crate::settings::planes::{certify, settings, Settings};
use crate::settings::Quality;
use crate::text::num;

/// The planes of a variant (id `planes`).
pub struct Planes;

/// One plane in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlaneSummary {
    /// Plane id.
    pub plane: &'static str,
    /// `x:min:max:n`.
    pub x: String,
    /// `y:min:max:n`.
    pub y: String,
    /// Class counts.
    #[serde(flatten)]
    pub counts: ClassCounts,
}

/// The manifest facts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// `rk4 h=…` and the windows.
    pub integrator: String,
    /// Per plane.
    pub planes: Vec<PlaneSummary>,
}

impl Artifact for Planes {
    const REPRODUCES: &'static str =
        "λ1, class, period and escape over the (F, ω) and (Kc, ωs) planes (not in the paper)";
    type Settings = Settings;
    type Data = (Vec<PlaneData>, VariantCurves);
    type Summary = Summary;

    fn settings(quality: Quality) -> Settings {
        settings(quality)
    }

    fn compute(job: &Job<'_>, s: &Settings) -> Result<Self::Data, FigureError> {
        let data = data::compute(&job.inputs(), job.variant, s, job.progress, job.cancel)?;
        job.evidence.planes.of(job.variant).keep(data.clone());
        let curves = job.curves(job.variant)?.clone();
        Ok((data, curves))
    }

    fn render(
        job: &Job<'_>,
        s: &Settings,
        (data, curves): &Self::Data,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let mut files = Vec::new();
        let mut rows = Vec::new();
        for d in data {
            files.push(write_points(job, d)?);
            rows.push(PlaneSummary {
                plane: d.spec.id,
                x: d.grid.x.to_string(),
                y: d.grid.y.to_string(),
                counts: d.counts(),
            });
        }
        files.push(variant_csv(job, "planes.csv", &data::summary_csv(data))?);
        let c = certify(s);
        let o = c.classify;
        let unit = match s.windows {
            WindowUnit::Time => "s",
            WindowUnit::Periods => "forcing periods",
        };
        let caption = vec![
            plot::variant_line(job.variant),
            plot::params_caption(&job.params),
            format!(
                "{};  classical RK4, h = T/⌈T/{}⌉; transient {} {unit}, window {} {unit}; {} × {} points per plane",
                plot::initial_caption(&job.initial.to_array()),
                o.orbit.dt,
                num(s.transient, 4),
                num(s.record, 4),
                s.nx,
                s.ny
            ),
            format!(
                "{} (at T = {} {unit}: {})",
                c.describe(),
                num(s.record, 4),
                resolution_text(s, &o),
            ),
            "curves: the located folds, period doublings and Neimark–Sacker points of the F and Kc branches continued in the plane's two parameters (minimally augmented systems; curves.csv), solid where a stable orbit bifurcates".into(),
        ];
        let drawing = plot::Figure::new(
            &LAYOUT,
            caption,
            draw::Drawn {
                data,
                curves,
                params: job.params,
            },
        );
        files.push(plot::render_png(
            job.out,
            &job.variant_file("planes.png"),
            &drawing,
        )?);
        Ok((
            files,
            Summary {
                integrator: match s.windows {
                    WindowUnit::Time => format!(
                        "rk4 dt={} transient={} record={}",
                        o.orbit.dt, s.transient, s.record
                    ),
                    WindowUnit::Periods => format!(
                        "rk4 dt={} transient={} record={} (forcing periods)",
                        o.orbit.dt, s.transient, s.record
                    ),
                },
                planes: rows,
            },
        ))
    }
}

/// The resolution `c/T` of the window, in words (a range over the
/// plane's forcing periods when the window is counted in periods).
fn resolution_text(s: &Settings, o: &analysis::ClassifyOptions) -> String {
    match s.windows {
        WindowUnit::Time => format!(
            "|λ1| < {} is not resolved",
            num(o.rule.resolution / s.record, 2)
        ),
        WindowUnit::Periods => format!(
            "|λ1| < {}·ω/(2π·{}) is not resolved",
            num(o.rule.resolution, 4),
            num(s.record, 4)
        ),
    }
}

/// `planes_<id>_points.csv`, streamed.
fn write_points(job: &Job<'_>, d: &PlaneData) -> Result<String, FigureError> {
    let rel = job.variant_file(&format!("planes_{}_points.csv", d.spec.id));
    let rows = d.points.iter().map(|p| row(&d.grid, p));
    job.out
        .write_lines(&rel, std::iter::once(COLUMNS.to_string()).chain(rows))
}

/// Title, size and panel grid: one row per plane, λ1 left, classes right.
const LAYOUT: Layout = Layout::new(
    "Two-parameter planes: largest Lyapunov exponent λ1 and attractor class",
    (2000, 1900),
    (2, 2),
);

#[cfg(test)]
mod tests {
    use model::Variant;

    use super::*;
    use crate::artifact::Scratch;

    #[test]
    fn the_quick_planes_write_their_files_and_keep_their_data() {
        let scratch = Scratch::new("planes");
        let produced = scratch.run::<Planes>(Variant::DoubleWell).unwrap();
        assert_eq!(
            produced.files,
            [
                "double-well/planes_f_omega_points.csv",
                "double-well/planes_kc_omegas_points.csv",
                "double-well/planes.csv",
                "double-well/planes.png",
            ]
        );
        let s = settings(Quality::Quick);
        let points = scratch.read("double-well/planes_f_omega_points.csv");
        assert!(points.starts_with(&format!("{COLUMNS}\n0,0,0,0.0,0.5,")));
        assert_eq!(points.lines().count(), 1 + s.nx * s.ny);
        assert!(!points.contains("NaN") && !points.contains("inf"));
        // every point carries its certificate: a periodic one Newton's
        // residual at rounding level and max |μ| < 1, an undecided one its
        // reason, every one its window's resolution
        let mut rows = ::csv::Reader::from_reader(points.as_bytes());
        let header = rows.headers().unwrap().clone();
        let col = |name: &str| header.iter().position(|h| h == name).unwrap();
        for r in rows.records() {
            let r = r.unwrap();
            let num = |name: &str| r[col(name)].parse::<f64>().unwrap();
            let c = crate::settings::planes::classify(&s).rule.resolution;
            assert_eq!(num("resolution"), c / num("window"), "{r:?}");
            match &r[col("class")] {
                "periodic" => {
                    assert!(
                        num("newton_residual") < 1e-9 && num("max_mu") < 1.0,
                        "{r:?}"
                    )
                }
                "undecided" => assert!(!r[col("undecided_because")].is_empty(), "{r:?}"),
                _ => assert_eq!(&r[col("undecided_because")], "", "{r:?}"),
            }
        }
        let summary = scratch.read("double-well/planes.csv");
        assert!(summary.starts_with("plane,x,y,points,chaotic,"));
        assert!(summary.contains("\nf_omega,f:0.0:1.0:6,omega:0.5:2.0:6,36,"));
        let kept = scratch
            .evidence
            .planes
            .of(Variant::DoubleWell)
            .or(|| panic!("the figure kept its planes"))
            .unwrap();
        assert_eq!(kept.len(), 2);
        assert_eq!(kept[0].points.len(), s.nx * s.ny);
        // written through csv, a row is its cells joined: no cell is quoted
        for p in &kept[0].points {
            assert_eq!(
                row(&kept[0].grid, p),
                row_fields(&kept[0].grid, p).join(",")
            );
        }
        let planes = produced.summary["planes"].as_array().unwrap();
        assert_eq!(planes[0]["points"], 36);
        // the Table 1 point of the (F, ω) plane is the nearest grid point
        let p = kept[0].nearest(0.4, 1.1).unwrap();
        assert_eq!((p.x, p.y), (0.4, 1.1));
    }
}
