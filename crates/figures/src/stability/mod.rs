//! Beyond the paper: global stability. The attractors of the printed
//! equations and of the two-well reading (`double-well`) followed in the
//! forcing amplitude F with the share of initial states each one takes
//! (basin stability, Menck et al. 2013), in a 4-D box of initial states
//! around the origin and on the basin maps' (θ0, q0) slice: which
//! attractor owns which part of the safe set, where each is born and
//! dies, and how fast the safe share falls.
//!
//! Files: `<variant>/stability.{png,svg}` (the shares against F, stacked:
//! each attractor, the undecided states, the escapes; the located
//! bifurcations of Figure 8a's branches marked; on the printed slice the
//! erosion maps' safe fraction over it), `<variant>/stability.csv` (set,
//! F, outcome: the attractor's global id, −1 for the escapes, −2 for the
//! undecided; count, share and its 95 % interval, the matching distance),
//! and `tables/stability.{md,json}` (the attractors with their certified
//! classes at both ends of their life, the bifurcations located there, the
//! shares at every F, and the slice's Monte-Carlo safe share against the
//! erosion maps').
//!
//! The data is computed by [`crate::compute::stability`]; `table.rs` writes
//! the tables, `draw.rs` the pages.

mod draw;
mod table;

pub use table::{render_json, render_markdown};

use analysis::{fraction, Fraction};
use model::Variant;

use crate::artifact::{table_files, Artifact};
use crate::compute::basin_maps;
use crate::compute::stability::{Continued, VARIANTS};
use crate::compute::tangency::Located;
use crate::csv::Csv;
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Layout};
use crate::settings::{self, Quality};

/// The `attractor` cell of the escapes in the CSV.
pub const CSV_ESCAPED: f64 = -1.0;
/// The `attractor` cell of the undecided states in the CSV.
pub const CSV_UNDECIDED: f64 = -2.0;

/// The global-stability artifact (registry id `stability`).
#[derive(Debug, Clone, Copy)]
pub struct Stability;

/// What the artifact renders.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityPage {
    /// One per variant of [`VARIANTS`].
    pub variants: Vec<Continued>,
    /// Per variant, the located bifurcations of Figure 8a's branches: F
    /// and kind.
    pub points: Vec<Vec<(f64, &'static str)>>,
    /// The printed erosion maps' safe shares (F, share with its interval,
    /// the map's points read as draws).
    pub erosion: Vec<(f64, Fraction)>,
    /// The erosion maps' points per axis.
    pub erosion_n: usize,
    /// The erosion maps' integrity measures against F, printed only
    /// ([`integrity_of`]).
    pub integrity: Vec<IntegrityPoint>,
    /// Per variant, the tangency of its saddle's manifolds.
    pub tangencies: Vec<Located>,
    /// Per variant, the basin map the manifold is drawn over (the printed
    /// Table 1 map, the double-well map).
    pub maps: Vec<Option<analysis::BasinMap<4>>>,
}

/// The integrity of the safe basin on one erosion map (Soliman & Thompson
/// 1989, *Integrity measures quantifying the erosion of smooth and fractal
/// basins of attraction*, J. Sound Vib. 135, 453).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegrityPoint {
    /// F.
    pub f: f64,
    /// The safe fraction of the map.
    pub safe: f64,
    /// GIM: the safe fraction over the F = 0 map's.
    pub gim: Option<f64>,
    /// The radius of the largest safe disc centred at the attractor
    /// ([`analysis::Integrity::local`]), in slice units (rad, rad/s).
    pub lim_radius: Option<f64>,
    /// LIM: that radius over its F = 0 value.
    pub lim: Option<f64>,
}

/// The integrity measures of the erosion maps (in F order, the first at
/// F = 0): the GIM, and the LIM centred at the (θ, q) of the attractor
/// that holds most of the map's safe points (its last section point
/// projected on the slice), both over their F = 0 values. A map without
/// an attractor has LIM 0.
///
/// # Errors
/// [`analysis::AnalysisError`] for an empty map.
pub fn integrity_of(
    erosion: &[basin_maps::ErosionPoint],
) -> Result<Vec<IntegrityPoint>, FigureError> {
    let mut out: Vec<IntegrityPoint> = Vec::with_capacity(erosion.len());
    for e in erosion {
        let labels = e.map.labels();
        let owner = e
            .map
            .attractors
            .iter()
            .max_by_key(|a| {
                labels
                    .iter()
                    .filter(|l| **l == analysis::BasinLabel::Attractor(a.id))
                    .count()
            })
            .and_then(|a| a.sample.last().map(|x| (x[0], x[1])));
        let reference = out.first().map(|p| p.safe);
        let i = analysis::integrity(&e.map, analysis::BasinLabel::is_safe, reference, owner)?;
        let lim_radius = if owner.is_none() { Some(0.0) } else { i.local };
        let lim0 = out.first().and_then(|p| p.lim_radius).filter(|r| *r > 0.0);
        out.push(IntegrityPoint {
            f: e.f,
            safe: i.safe_fraction,
            gim: if out.is_empty() { Some(1.0) } else { i.global },
            lim_radius,
            lim: match (out.is_empty(), lim_radius, lim0) {
                (true, Some(r), _) if r > 0.0 => Some(1.0),
                (false, Some(r), Some(r0)) => Some(r / r0),
                _ => None,
            },
        });
    }
    Ok(out)
}

/// The integrity measures as CSV (empty cells where a measure is
/// undefined).
fn integrity_csv(points: &[IntegrityPoint]) -> String {
    let cell = |v: Option<f64>| v.map_or(String::new(), |x| x.to_string());
    let mut s = String::from("f,safe_fraction,gim,lim_radius,lim\n");
    for p in points {
        s += &format!(
            "{},{},{},{},{}\n",
            p.f,
            p.safe,
            cell(p.gim),
            cell(p.lim_radius),
            cell(p.lim)
        );
    }
    s
}

impl StabilityPage {
    /// The erosion maps' shares where they are of `v`'s equations (the
    /// printed ones), else none.
    pub fn erosion_of(&self, v: Variant) -> &[(f64, Fraction)] {
        if v == Variant::Printed {
            &self.erosion
        } else {
            &[]
        }
    }
}

/// The manifest facts of one variant.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VariantSummary {
    /// The variant.
    pub variant: String,
    /// Values of F.
    pub values: usize,
    /// Draws per value.
    pub samples: usize,
    /// Attractors followed in the box.
    pub attractors_box: usize,
    /// Attractors followed on the slice.
    pub attractors_slice: usize,
    /// F values where the slice agrees with the erosion maps, and how many
    /// were compared.
    pub erosion_agreement: (usize, usize),
}

/// The manifest facts.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// One per variant.
    pub variants: Vec<VariantSummary>,
}

fn manifold_title(v: Variant) -> &'static str {
    match v {
        Variant::Printed => "The hilltop saddle's unstable manifold over the basins, printed equations (beyond the paper)",
        _ => "The origin saddle's unstable manifold over the basins, two-well reading (beyond the paper)",
    }
}

/// The drawn branch as CSV: a row per point and image.
fn manifold_csv(b: &analysis::ManifoldBranch<4>) -> String {
    let mut csv = Csv::new(&["u", "period", "theta", "q", "phi", "psi"]);
    for (u, path) in b.u.iter().zip(&b.paths) {
        for (k, x) in path.iter().enumerate() {
            csv.row(&[*u, k as f64, x[0], x[1], x[2], x[3]]);
        }
    }
    csv.into_string()
}

fn title(v: Variant) -> &'static str {
    match v {
        Variant::Printed => "Global stability of the printed equations (beyond the paper)",
        _ => "Global stability of the two-well reading (beyond the paper)",
    }
}

impl Artifact for Stability {
    const REPRODUCES: &'static str = "Beyond the paper: the attractors continued in F with their basin shares (Monte-Carlo basin stability) in a 4-D box and on the (θ0, q0) slice, printed and double-well";
    type Settings = ();
    type Data = StabilityPage;
    type Summary = Summary;

    fn settings(_quality: Quality) {}

    fn compute(job: &Job<'_>, _s: &()) -> Result<StabilityPage, FigureError> {
        let total: usize = VARIANTS
            .iter()
            .map(|&v| 2 * settings::stability::settings(job.quality, v).f_count)
            .sum();
        let bar = job.progress.bar(total as u64, "stability");
        let mut variants = Vec::new();
        let mut points = Vec::new();
        let mut tangencies = Vec::new();
        for v in VARIANTS {
            variants.push(job.stability(v, &|| bar.inc(1))?.clone());
            tangencies.push(job.tangency(v)?.clone());
            let located = job
                .branches(v)?
                .panel("f")
                .map(|p| {
                    let mut v: Vec<(f64, &'static str)> = p
                        .detected
                        .iter()
                        .map(|d| (d.point.p, d.point.kind.name()))
                        .collect();
                    v.sort_by(|a, b| a.0.total_cmp(&b.0));
                    v
                })
                .unwrap_or_default();
            points.push(located);
        }
        bar.finish_and_clear();
        let bs = settings::basins(job.quality);
        let ctl = analysis::Control {
            cancel: Some(job.cancel),
            on_progress: None,
        };
        let maps = job
            .evidence
            .basin_maps
            .or(|| basin_maps::compute(&job.inputs(), &bs, &ctl))?;
        let erosion = maps
            .erosion
            .iter()
            .map(|e| {
                let safe = e.map.points.iter().filter(|p| p.label().is_safe()).count();
                (e.f, fraction(safe, e.map.points.len()))
            })
            .collect();
        let integrity = integrity_of(&maps.erosion)?;
        let maps = VARIANTS
            .iter()
            .map(|v| match v {
                Variant::Printed => Some(maps.table1.clone()),
                _ => maps.double_well.as_ref().map(|d| d.map.clone()),
            })
            .collect();
        Ok(StabilityPage {
            variants,
            points,
            erosion,
            erosion_n: bs.erosion_n,
            integrity,
            tangencies,
            maps,
        })
    }

    fn render(
        job: &Job<'_>,
        _s: &(),
        page: &StabilityPage,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let inputs = job.inputs();
        let mut files = Vec::new();
        let mut summaries = Vec::new();
        for (i, c) in page.variants.iter().enumerate() {
            let dir = c.variant.name();
            files.push(
                job.out
                    .write(&format!("{dir}/stability.csv"), csv(c).as_bytes())?,
            );
            let erosion: Vec<(f64, f64)> = page
                .erosion_of(c.variant)
                .iter()
                .map(|(f, s)| (*f, s.value))
                .collect();
            let s = &c.settings;
            let mut caption = vec![
                format!("{}; {}; F swept.", plot::variant_line(c.variant), plot::params_caption(&inputs.params)),
                format!(
                    "Shares of {} uniform draws of initial states (seed {}) reaching each attractor, undecided, or escaping (‖x‖ > 100), at {} values of F; attractors matched across F by the distance of their section points (colours: global ids).",
                    s.samples, s.seed, s.f_count
                ),
                "Ticks at the top: bifurcations located on Figure 8a's continued branches. Red: the tangency of the saddle's manifolds (solid) and the Melnikov threshold of the pitch equation alone (dashed).".to_string(),
            ];
            let integrity: &[IntegrityPoint] = if erosion.is_empty() {
                &[]
            } else {
                &page.integrity
            };
            if !erosion.is_empty() {
                caption.push(format!(
                    "Slice panel, from the {0} × {0} basin maps: their safe fraction (black, the erosion curve), GIM (safe fraction over its F = 0 value, dashed) and LIM (the largest safe disc about the attractor over its F = 0 value, dotted).",
                    page.erosion_n
                ));
                files.push(job.out.write(
                    &format!("{dir}/stability_integrity.csv"),
                    integrity_csv(integrity).as_bytes(),
                )?);
            }
            let layout = Layout::new(title(c.variant), (1500, 650), (1, 2));
            let drawing = plot::Figure::new(
                &layout,
                caption,
                draw::StackPanels {
                    c,
                    points: &page.points[i],
                    erosion: &erosion,
                    erosion_n: page.erosion_n,
                    integrity,
                    tangency: page.tangencies[i].as_ref().ok(),
                },
            );
            files.extend(plot::render_pair(
                job.out,
                &format!("{dir}/stability"),
                &drawing,
            )?);
            let drawn = page.tangencies[i]
                .as_ref()
                .ok()
                .and_then(|t| Some((t, t.branch.as_ref()?)));
            if let (Some((t, branch)), Some(map)) = (drawn, &page.maps[i]) {
                files.push(job.out.write(
                    &format!("{dir}/stability_manifold.csv"),
                    manifold_csv(branch).as_bytes(),
                )?);
                let layout = Layout::new(manifold_title(c.variant), (1000, 1050), (1, 1));
                let caption = vec![
                    plot::variant_line(c.variant),
                    format!("{}.", plot::params_caption(&inputs.params)),
                    format!(
                        "The inner branch of the saddle's unstable manifold at F = {} (past its tangency, F ≈ {}): its images over {} forcing periods,",
                        crate::text::num(inputs.params.f, 3),
                        crate::text::num(t.coupled.p, 3),
                        crate::compute::tangency::MANIFOLD_PERIODS
                    ),
                    "projected on (θ, q) (a curve in the 4-D state space, not its section with the slice), over the (θ0, q0) basin map".to_string(),
                    "(white: escapes; tints: attractors). Red ✕: the saddle's section point; gaps: where the curve is not resolved.".to_string(),
                ];
                let drawing = plot::Figure::new(
                    &layout,
                    caption,
                    draw::ManifoldPanel {
                        branch,
                        map,
                        saddle: t.branch_saddle.map(|x| (x[0], x[1])),
                    },
                );
                files.extend(plot::render_pair(
                    job.out,
                    &format!("{dir}/stability_manifold"),
                    &drawing,
                )?);
            }
            let a = table::agreements(c, page.erosion_of(c.variant));
            summaries.push(VariantSummary {
                variant: dir.to_string(),
                values: c.f.len(),
                samples: s.samples,
                attractors_box: c.full.lifetimes.len(),
                attractors_slice: c.slice.lifetimes.len(),
                erosion_agreement: (a.iter().filter(|a| a.agrees()).count(), a.len()),
            });
        }
        let md = render_markdown(&inputs, job.quality, page);
        let js = render_json(&inputs, job.quality, page);
        files.extend(table_files(job, "stability", &md, &js)?);
        Ok((
            files,
            Summary {
                variants: summaries,
            },
        ))
    }
}

/// The CSV of one variant: a row per set, F and outcome.
fn csv(c: &Continued) -> String {
    let mut csv = Csv::new(&[
        "set",
        "f",
        "attractor",
        "count",
        "share",
        "lower",
        "upper",
        "distance",
    ]);
    for (set, g) in [("box", &c.full), ("slice", &c.slice)] {
        for (k, v) in g.values.iter().enumerate() {
            let fr = &v.stability.fractions;
            let row = |csv: &mut Csv, label: f64, f: &Fraction, d: Option<f64>| {
                let mut cells = vec![set.to_string()];
                cells.extend(
                    [c.f[k], label, f.count as f64, f.value, f.lower, f.upper]
                        .iter()
                        .map(|x| x.to_string()),
                );
                cells.push(d.map_or(String::new(), |d| d.to_string()));
                csv.row_cells(&cells);
            };
            for (local, &id) in v.ids.iter().enumerate() {
                row(
                    &mut csv,
                    id as f64,
                    &fr.attractors[local],
                    v.distances[local],
                );
            }
            row(&mut csv, CSV_UNDECIDED, &fr.undecided, None);
            row(&mut csv, CSV_ESCAPED, &fr.escaped, None);
        }
    }
    csv.into_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::artifact::Scratch;

    #[test]
    fn quick_run_writes_pages_csv_and_table() {
        let scratch = Scratch::new("stability");
        let made = scratch.run::<Stability>(Variant::Printed).unwrap();
        assert_eq!(
            made.files,
            [
                "printed/stability.csv",
                "printed/stability_integrity.csv",
                "printed/stability.png",
                "printed/stability.svg",
                "printed/stability_manifold.csv",
                "printed/stability_manifold.png",
                "printed/stability_manifold.svg",
                "double-well/stability.csv",
                "double-well/stability.png",
                "double-well/stability.svg",
                "double-well/stability_manifold.csv",
                "double-well/stability_manifold.png",
                "double-well/stability_manifold.svg",
                "tables/stability.md",
                "tables/stability.json"
            ]
        );
        let csv = scratch.read("printed/stability.csv");
        assert!(!csv.contains("NaN") && !csv.contains("inf"), "{csv}");
        // the shares of one set and F sum to 1
        let s = settings::stability::settings(Quality::Quick, Variant::Printed);
        let first_f: f64 = csv
            .lines()
            .skip(1)
            .filter(|l| l.starts_with("box,0,"))
            .map(|l| l.split(',').nth(4).unwrap().parse::<f64>().unwrap())
            .sum();
        assert!((first_f - 1.0).abs() < 1e-12, "{first_f}");
        let md = scratch.read("tables/stability.md");
        assert!(
            md.contains("## `printed`") && md.contains("## `double-well`"),
            "{md}"
        );
        assert!(md.contains(&format!("{} draws", s.samples)), "{md}");
        // the unforced printed equations: one attractor, certified periodic
        // (the stable equilibrium), present from the first F
        assert!(md.contains("| #0 | 0 – "), "{md}");
        assert!(md.contains("period 1"), "{md}");
        // the tangency of the printed hilltop saddle: the coupled model's
        // above its pitch equation's, which is at Melnikov's threshold
        let js: serde_json::Value =
            serde_json::from_str(&scratch.read("tables/stability.json")).unwrap();
        let t = &js["variants"][0]["tangency"];
        let (f, alone, m) = (
            t["f"].as_f64().unwrap(),
            t["uncoupled_f"].as_f64().unwrap(),
            t["melnikov"].as_f64().unwrap(),
        );
        assert!(((alone - m) / m).abs() < 0.02, "{alone} against {m}");
        assert!(f > 1.2 * alone, "{f} against {alone}");
        assert!(md.contains("In plain words"), "{md}");
        // GIM is the safe fraction over its F = 0 value; both measures are
        // 1 at F = 0 and fall as the basin erodes
        let rows: Vec<Vec<f64>> = scratch
            .read("printed/stability_integrity.csv")
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        assert!(rows.len() >= 2);
        assert_eq!((rows[0][0], rows[0][2], rows[0][4]), (0.0, 1.0, 1.0));
        for r in &rows {
            assert_eq!(r[2], r[1] / rows[0][1], "{r:?}");
        }
        let last = rows.last().unwrap();
        assert!(last[2] < 1.0 && last[4] < 1.0, "{last:?}");
    }
}
