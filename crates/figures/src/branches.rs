//! The continued periodic-orbit branches of Figure 8's four panels,
//! drawn over the orbit-diagram cloud (registry id `branches`): stable
//! solid, unstable dashed, colour by period, bifurcation points marked by
//! type. The branches are computed by [`crate::compute::branches`] (its
//! docs state the method), the cloud is Figure 8's
//! ([`crate::compute::diagrams`], from the run's store).
//!
//! Files: `<variant>/branches_<panel>.{png,svg}` for `f`, `omega`, `k_c`
//! and `c_s`, and
//! beside each `branches_<panel>.csv`, one row per branch point and per
//! located bifurcation point.

use analysis::{BifurcationKind, Complex, Direction, PeriodicOrbit};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::artifact::{page, variant_csv, Artifact};
use crate::compute::branches::VariantBranches;
use crate::compute::branches::{Curve, Detected, Origin, PanelBranches, SeedSource};
use crate::compute::diagrams::Panel;
use crate::csv::Csv;
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Axes, DrawResult, Frame, Layout, Panels, PALETTE};
use crate::settings::branches::{settings, Settings, DT};
use crate::settings::Quality;
use crate::text::{num, sig};

/// Title, size and grid of a page.
const LAYOUT: Layout = Layout::new(
    "Figure 8 with its continued periodic-orbit branches",
    (1600, 1250),
    (1, 1),
);

/// The frame of the chart.
const FRAME: Frame = Frame::new(12, Some(24), (52, 80), 235, (16, 18));

/// The branches over Figure 8 (registry id `branches`).
#[derive(Debug, Clone, Copy)]
pub struct Branches;

/// The manifest facts of one variant's branches.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Curves continued per panel.
    pub curves: std::collections::BTreeMap<&'static str, usize>,
    /// Located bifurcation points per panel, `kind (period k) at value`.
    pub bifurcations: std::collections::BTreeMap<&'static str, Vec<String>>,
    /// The longest period reached per panel.
    pub longest_period: std::collections::BTreeMap<&'static str, usize>,
}

impl Artifact for Branches {
    const REPRODUCES: &'static str = "Figure 8 (all four panels) with the continued periodic-orbit branches: stability, folds, period doublings and their cascades, Neimark–Sacker points";
    type Settings = Settings;
    type Data = (VariantBranches, Vec<Panel>);
    type Summary = Summary;

    fn settings(quality: Quality) -> Settings {
        settings(quality)
    }

    /// The branches (kept for the table and the audit) and Figure 8's
    /// panels (from the run's store, or computed with Figure 8's function
    /// and settings).
    fn compute(job: &Job<'_>, _: &Settings) -> Result<Self::Data, FigureError> {
        let b = job.branches(job.variant)?.clone();
        Ok((b, job.diagrams(job.variant)?.clone()))
    }

    fn render(
        job: &Job<'_>,
        s: &Settings,
        (b, diagram): &Self::Data,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let mut files = Vec::new();
        let mut summary = Summary {
            curves: Default::default(),
            bifurcations: Default::default(),
            longest_period: Default::default(),
        };
        for pb in &b.panels {
            let cloud = diagram.iter().find(|d| d.name == pb.name);
            files.push(variant_csv(
                job,
                &format!("branches_{}.csv", pb.name),
                &points_csv(pb),
            )?);
            let caption = caption(job, s, pb);
            files.extend(page(
                job,
                &format!("branches_{}", pb.name),
                &LAYOUT,
                caption,
                Chart {
                    pb,
                    cloud,
                    bins: s.cloud_bins,
                },
            )?);
            summary.curves.insert(pb.name, pb.curves.len());
            summary.bifurcations.insert(
                pb.name,
                pb.detected
                    .iter()
                    .map(|d| {
                        format!(
                            "{} (period {}) at {}",
                            d.point.kind,
                            d.point.orbit.period,
                            sig(d.point.p, 6)
                        )
                    })
                    .collect(),
            );
            summary.longest_period.insert(
                pb.name,
                pb.curves.iter().map(|c| c.branch.period).max().unwrap_or(0),
            );
        }
        Ok((files, summary))
    }
}

fn origin_text(pb: &PanelBranches, o: Origin) -> String {
    match o {
        Origin::Seed { seed, direction } => format!(
            "seed {seed} {}",
            match direction {
                Direction::Forward => "forward",
                Direction::Backward => "backward",
            }
        ),
        Origin::Cascade { cascade } => format!(
            "cascade {cascade} from {}",
            pb.cascades
                .get(cascade)
                .and_then(|c| c.doublings.first())
                .map_or(String::new(), |d| sig(d.1, 6))
        ),
        Origin::BranchPoint { value } => format!("branch point at {}", sig(value, 6)),
        Origin::Window { value, period } => {
            format!("period-{period} window at {}", sig(value, 6))
        }
    }
}

/// How a curve was obtained, with its birth for a switched branch: "…;
/// born from curve 3 at 0.0582204 (collapse exponent 0.50)".
fn origin_and_birth(pb: &PanelBranches, c: &crate::compute::branches::Curve) -> String {
    let o = origin_text(pb, c.origin);
    match c.born {
        Some(b) => format!(
            "{o}; born from curve {} at {} (collapse exponent {:.2})",
            b.parent,
            sig(b.at, 6),
            b.exponent
        ),
        None => o,
    }
}

/// `branches_<panel>.csv`: one row per branch point (`kind = point`) and
/// per located bifurcation point (`kind` = its type): curve, origin,
/// period, value, stability, the largest maximum of θ, the section point,
/// the multipliers (by decreasing modulus, real and imaginary parts) and
/// the Liouville check.
pub fn points_csv(pb: &PanelBranches) -> String {
    let mut csv = Csv::new(&[
        "curve",
        "origin",
        "kind",
        "period",
        "value",
        "stable",
        "theta_max",
        "theta",
        "q",
        "phi",
        "psi",
        "mu1_re",
        "mu1_im",
        "mu2_re",
        "mu2_im",
        "mu3_re",
        "mu3_im",
        "mu4_re",
        "mu4_im",
        "liouville_rel_diff",
        "residual",
    ]);
    let mut row = |ci: usize, kind: &str, p: f64, o: &PeriodicOrbit<4>, top: Option<f64>| {
        let mut cells = vec![
            ci.to_string(),
            origin_and_birth(pb, &pb.curves[ci]).replace(',', ";"),
            kind.to_string(),
            o.period.to_string(),
            p.to_string(),
            o.stable.to_string(),
            top.map_or(String::new(), |t| t.to_string()),
        ];
        cells.extend(o.x().iter().map(|v| v.to_string()));
        for j in 0..4 {
            let z = o
                .multipliers
                .get(j)
                .copied()
                .unwrap_or(Complex::new(f64::NAN, 0.0));
            cells.push(z.re.to_string());
            cells.push(z.im.to_string());
        }
        cells.push(format!("{:.3e}", o.liouville.rel_diff));
        cells.push(format!("{:.3e}", o.residual));
        csv.row_cells(&cells);
    };
    for (ci, c) in pb.curves.iter().enumerate() {
        for (pt, m) in c.branch.points.iter().zip(&c.maxima) {
            row(ci, "point", pt.p, &pt.orbit, m.first().copied());
        }
    }
    for d in &pb.detected {
        row(
            d.curve,
            d.point.kind.name(),
            d.point.p,
            &d.point.orbit,
            Some(d.theta_max),
        );
    }
    csv.into_string()
}

fn caption(job: &Job<'_>, s: &Settings, pb: &PanelBranches) -> Vec<String> {
    let (sym, _) = pb.symbol_unit();
    let seeds: Vec<String> = pb
        .seeds
        .iter()
        .enumerate()
        .map(|(i, sd)| {
            format!(
                "{i}: from {} ({}stable)",
                match sd.source {
                    SeedSource::Initial => "x(0) after the transient".to_string(),
                    SeedSource::Equilibrium(n) => n.label().to_string(),
                },
                if sd.orbit.stable { "" } else { "un" }
            )
        })
        .collect();
    let mut lines = vec![
        plot::variant_line(job.variant),
        plot::params_caption(&job.params),
        format!(
            "grey: Figure 8's maxima of θ (fresh, forward, backward sweeps; {} values); lines: local maxima of θ along continued periodic orbits, solid stable, dashed unstable, colour by period",
            s.diagram.values
        ),
        format!(
            "period-1 seeds at {sym} = {} by Newton on the stroboscopic map (RK4, h = T/⌈T/{DT}⌉, residual ≤ {}): {}",
            sig(pb.seeds.first().map_or(pb.range.0, |s| s.value), 4),
            sig(s.residual_tol, 2),
            if seeds.is_empty() { "no seed converged".to_string() } else { seeds.join("; ") }
        ),
        format!(
            "pseudo-arclength continuation (Keller 1977), ds ≤ {}, ≤ {} steps per direction; folds, period doublings, Neimark–Sacker points by their test functions (Kuznetsov, Elements of Applied Bifurcation Theory, §10.3); cascades followed to period {}",
            num(s.ds_max, 3),
            s.max_steps,
            s.max_period
        ),
    ];
    // one entry per (kind, period, value): a symmetric twin is listed once
    let mut pts: Vec<String> = Vec::new();
    for d in &pb.detected {
        let t = format!(
            "{} (k = {}) at {sym} = {}",
            d.point.kind,
            d.point.orbit.period,
            sig(d.point.p, 5)
        );
        if !pts.contains(&t) {
            pts.push(t);
        }
    }
    const SHOWN: usize = 7;
    lines.push(if pts.is_empty() {
        "no bifurcation point located in the range".into()
    } else if pts.len() > SHOWN {
        format!(
            "located: {}, … ({} in all, every one in the CSV)",
            pts[..SHOWN].join(", "),
            pts.len()
        )
    } else {
        format!("located: {}", pts.join(", "))
    });
    for (i, c) in pb.cascades.iter().enumerate() {
        lines.push(format!(
            "cascade {i}: doublings at {}; {}",
            c.doublings
                .iter()
                .map(|(k, p)| format!("{k}→{} {}", 2 * k, sig(*p, 5)))
                .collect::<Vec<_>>()
                .join(", "),
            c.stop
        ));
    }
    lines
}

/// Colour of a period: 1, 2, 4, … along the palette.
fn period_color(k: usize) -> RGBColor {
    let i = (usize::BITS - k.max(1).leading_zeros() - 1) as usize;
    PALETTE[i % PALETTE.len()]
}

struct Chart<'a> {
    pb: &'a PanelBranches,
    cloud: Option<&'a Panel>,
    bins: usize,
}

impl Panels for Chart<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        match areas.first() {
            Some(a) => draw_chart(self, a),
            None => Ok(()),
        }
    }
}

/// Pieces of one maximum index `j` of a curve: consecutive points of the
/// same stability with at least `j + 1` maxima.
fn pieces(c: &Curve, j: usize) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    for (pt, m) in c.branch.points.iter().zip(&c.maxima) {
        let Some(&y) = m.get(j) else {
            out.push((pt.orbit.stable, Vec::new()));
            continue;
        };
        match out.last_mut() {
            Some((st, piece)) if *st == pt.orbit.stable && !piece.is_empty() => {
                piece.push((pt.p, y));
            }
            Some((st, piece)) if *st != pt.orbit.stable && !piece.is_empty() => {
                // join the pieces at the change of stability
                let last = *piece.last().expect("non-empty");
                out.push((pt.orbit.stable, vec![last, (pt.p, y)]));
            }
            _ => out.push((pt.orbit.stable, vec![(pt.p, y)])),
        }
    }
    out.retain(|(_, p)| !p.is_empty());
    out
}

fn draw_chart<DB: DrawingBackend>(c: &Chart<'_>, area: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let pb = c.pb;
    let (sym, unit) = pb.symbol_unit();
    let (x_lo, x_hi) = pb.range;
    let cloud_vals = c
        .cloud
        .into_iter()
        .flat_map(|p| p.sweeps.iter().flatten())
        .flat_map(|o| o.run.orbit.maxima.iter().map(|m| m.value));
    let stable_vals = pb.curves.iter().flat_map(|cv| {
        cv.branch
            .points
            .iter()
            .zip(&cv.maxima)
            .filter(|(pt, _)| pt.orbit.stable)
            .flat_map(|(_, m)| m.iter().copied())
    });
    let (lo, hi) = plot::padded_range(cloud_vals.chain(stable_vals), 0.06);
    let axes = Axes::new(
        (x_lo, x_hi),
        (lo, hi),
        format!("{sym} ({unit})"),
        "θ at local maxima (rad)",
    )
    .title(
        format!("local maxima of θ versus {sym}: orbit diagram and continued branches"),
        20,
    );
    let mut chart = plot::chart(area, &FRAME, &axes)?;
    // the cloud, binned: per value, runs of occupied bins as segments
    if let Some(cl) = c.cloud {
        let bins = c.bins.max(10);
        let bin = |y: f64| (((y - lo) / (hi - lo)) * bins as f64).floor() as i64;
        let grey = RGBColor(175, 175, 175);
        let mut segs = Vec::new();
        for (i, &v) in cl.values.iter().enumerate() {
            let mut occ: Vec<i64> = cl
                .sweeps
                .iter()
                .filter_map(|sw| sw.get(i))
                .flat_map(|o| o.run.orbit.maxima.iter().map(|m| bin(m.value)))
                .filter(|b| (0..bins as i64).contains(b))
                .collect();
            occ.sort_unstable();
            occ.dedup();
            let mut k = 0;
            while k < occ.len() {
                let start = occ[k];
                while k + 1 < occ.len() && occ[k + 1] == occ[k] + 1 {
                    k += 1;
                }
                let y0 = lo + (start as f64) * (hi - lo) / bins as f64;
                let y1 = lo + (occ[k] as f64 + 1.0) * (hi - lo) / bins as f64;
                segs.push(PathElement::new(
                    vec![(v, y0), (v, y1)],
                    grey.stroke_width(2),
                ));
                k += 1;
            }
        }
        chart
            .draw_series(segs)?
            .label("Figure 8 orbit diagram (all sweeps)")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 10, y + 5)], grey.filled()));
    }
    // branches
    let mut periods: Vec<usize> = pb.curves.iter().map(|c| c.branch.period).collect();
    periods.sort_unstable();
    periods.dedup();
    for cv in &pb.curves {
        let color = period_color(cv.branch.period);
        let width = cv.maxima.iter().map(Vec::len).max().unwrap_or(0);
        for j in 0..width {
            for (stable, piece) in pieces(cv, j) {
                for part in plot::clip_polyline(&piece, (lo, hi)) {
                    if stable {
                        chart.draw_series(LineSeries::new(part, color.stroke_width(3)))?;
                    } else {
                        chart.draw_series(DashedLineSeries::new(
                            part,
                            6,
                            4,
                            color.stroke_width(2),
                        ))?;
                    }
                }
            }
        }
    }
    for k in periods {
        let color = period_color(k);
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(format!("period {k}, stable"))
            .legend(plot::line_key(color, 3));
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(format!("period {k}, unstable (dashed)"))
            .legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (7, 0)], color.stroke_width(2))
                    + PathElement::new(vec![(12, 0), (19, 0)], color.stroke_width(2))
            });
    }
    // bifurcation markers
    let inside = |d: &&Detected| d.theta_max >= lo && d.theta_max <= hi;
    let marks = |kind: BifurcationKind| pb.detected.iter().filter(move |d| d.point.kind == kind);
    chart
        .draw_series(
            marks(BifurcationKind::Fold)
                .filter(inside)
                .map(|d| TriangleMarker::new((d.point.p, d.theta_max), 9, BLACK.filled())),
        )?
        .label("fold (μ = +1)")
        .legend(|(x, y)| TriangleMarker::new((x + 10, y), 7, BLACK.filled()));
    if marks(BifurcationKind::BranchPoint).next().is_some() {
        chart
            .draw_series(
                marks(BifurcationKind::BranchPoint)
                    .filter(inside)
                    .map(|d| TriangleMarker::new((d.point.p, d.theta_max), 9, BLUE.filled())),
            )?
            .label("branch point (μ = +1, no fold)")
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 7, BLUE.filled()));
    }
    if marks(BifurcationKind::Pitchfork).next().is_some() {
        let green = RGBColor(0, 140, 60);
        chart
            .draw_series(
                marks(BifurcationKind::Pitchfork)
                    .filter(inside)
                    .map(move |d| TriangleMarker::new((d.point.p, d.theta_max), 9, green.filled())),
            )?
            .label("symmetry-breaking pitchfork (μ = +1, symmetric orbit)")
            .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 7, green.filled()));
    }
    chart
        .draw_series(
            marks(BifurcationKind::PeriodDoubling)
                .filter(inside)
                .map(|d| Circle::new((d.point.p, d.theta_max), 7, RGBColor(200, 0, 0).filled())),
        )?
        .label("period doubling (μ = −1)")
        .legend(|(x, y)| Circle::new((x + 10, y), 6, RGBColor(200, 0, 0).filled()));
    chart
        .draw_series(
            marks(BifurcationKind::NeimarkSacker)
                .filter(inside)
                .map(|d| {
                    Cross::new(
                        (d.point.p, d.theta_max),
                        8,
                        RGBColor(120, 0, 160).stroke_width(3),
                    )
                }),
        )?
        .label("Neimark–Sacker (|μ| = 1, complex pair)")
        .legend(|(x, y)| Cross::new((x + 10, y), 6, RGBColor(120, 0, 160).stroke_width(3)));
    if pb.curves.is_empty() {
        let what = "no periodic orbit found to continue";
        plot::nothing_to_plot(&mut chart, what, (x_lo, x_hi), (lo, hi))?;
    }
    plot::legend(&mut chart, SeriesLabelPosition::UpperLeft, 14)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use model::Variant;

    use super::*;
    use crate::artifact::Scratch;

    #[test]
    fn quick_run_writes_both_panels_with_their_csvs() {
        let scratch = Scratch::new("branches");
        // Figure 8's cloud on 10 values per panel instead of the quick 80:
        // the pages and CSVs are the same files, drawn over a sparser cloud
        let v = Variant::DoubleWell;
        let sparse = crate::settings::fig8::Settings {
            values: 10,
            ..crate::settings::fig8::settings(Quality::Quick)
        };
        let x0 = model::InitialState::PAPER.to_array();
        let (params, progress) = (model::Params::default(), &scratch.progress);
        let cloud =
            crate::compute::diagrams::compute(params, x0, v, sparse, progress, &scratch.cancel);
        scratch.evidence.diagrams.of(v).keep(cloud.unwrap());
        let made = scratch.run::<Branches>(v).unwrap();
        assert_eq!(
            made.files,
            [
                "double-well/branches_f.csv",
                "double-well/branches_f.png",
                "double-well/branches_f.svg",
                "double-well/branches_omega.csv",
                "double-well/branches_omega.png",
                "double-well/branches_omega.svg",
                "double-well/branches_k_c.csv",
                "double-well/branches_k_c.png",
                "double-well/branches_k_c.svg",
                "double-well/branches_c_s.csv",
                "double-well/branches_c_s.png",
                "double-well/branches_c_s.svg",
            ]
        );
        let csv = scratch.read("double-well/branches_f.csv");
        let mut rows = csv.lines();
        assert!(rows
            .next()
            .unwrap()
            .starts_with("curve,origin,kind,period,value"));
        assert!(csv.lines().count() > 20);
        assert!(!csv.contains("NaN"), "every orbit has its four multipliers");
    }
}
