//! Beyond the paper: basins of attraction on the (θ0, q0) slice of
//! initial states (φ0, ψ0 as stated, forcing phase 0): of the printed
//! equations at Table 1 and as the forcing amplitude F grows — the
//! question the paper's escaping trajectory leaves open: do the printed
//! equations have a bounded attractor at Table 1, and does the stated
//! initial condition lie in its basin? — and of the two-well reading
//! (`double-well`) at Table 1, whose chaotic attractor is the one the
//! paper's "negative divergence … bounded attractor" reasoning is about.
//!
//! Files: `printed/basins.{png,svg}` (the Table 1 map, the safe basins
//! at six F, and the double-well map), `printed/basins.csv` (the Table 1
//! map: θ0, q0, attractor (−1 for an escape, −2 for an undecided point),
//! time, and why a point is undecided), `double-well/basins.csv` (the same
//! for the two-well reading), `printed/basins_erosion.{png,svg,csv}` (the safe
//! fraction, GIM and integrity factor against F, Table 1's F marked), and
//! `tables/basins.{md,json}` (the attractors found, their classes and
//! basin fractions with 95 % intervals, the escaped and the undecided
//! fractions, basin entropy, uncertainty exponent, and the stated
//! condition's fate, for both readings).
//!
//! A point that neither escapes nor is captured by a known attractor in
//! its run, and whose tail is not recurrent, is *undecided* (step 3 of
//! [`analysis::basins`](mod@analysis::basins)): grey on the maps (the
//! planes' undecided grey), its own fraction in the tables, neither safe
//! nor escaped.
//!
//! The printed reading's attractors are periodic and matched by occupancy
//! cells; the two-well reading's chaotic attractor (D_KY ≈ 3.5) does not
//! revisit its cells and is matched by features
//! ([`analysis::FeatureMatching`], tolerance
//! [`TWO_WELL_FEATURE_TOLERANCE`](crate::settings::TWO_WELL_FEATURE_TOLERANCE)).
//!
//! The maps are computed by [`crate::compute::basin_maps`]; `table.rs`
//! writes `tables/basins.{md,json}`, `draw.rs` the pages.

mod draw;
mod table;

// the map computation `cargo xtask basins` runs, where it has always been
pub use crate::compute::basin_maps::{lane_basins, slice};
pub use table::{render_json, render_markdown};

use analysis::{BasinMap, BasinPoint, Control};

/// The `attractor` cell of an escape in the maps' CSV.
pub const CSV_ESCAPED: f64 = -1.0;
/// The `attractor` cell of an undecided point in the maps' CSV.
pub const CSV_UNDECIDED: f64 = -2.0;
use model::Variant;

use crate::artifact::{table_files, Artifact};
use crate::compute::basin_maps::{compute_with, BasinData, HALF_WIDTH};
use crate::csv::Csv;
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Layout};
use crate::settings::{BasinSettings, Quality};
use crate::text::num;
use model::ESCAPE_RADIUS;

/// The forcing amplitudes of the safe-basin panels.
pub const PANEL_F: [f64; 6] = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];

/// The basin artifact (registry id `basins`).
#[derive(Debug, Clone, Copy)]
pub struct Basins;

/// The manifest facts.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Attractors on the Table 1 map.
    pub attractors: usize,
    /// Their classes.
    pub classes: Vec<String>,
    /// The escaping fraction of the Table 1 map.
    pub escaped_fraction: f64,
    /// The undecided fraction of the Table 1 map.
    pub undecided_fraction: f64,
    /// The stated condition's escape time (absent when it stays bounded).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stated_escape_time: Option<f64>,
    /// Points per axis (Table 1 map, erosion maps).
    pub resolution: (usize, usize),
}

impl Artifact for Basins {
    const REPRODUCES: &'static str = "Beyond the paper: basins and safe-basin erosion of the printed equations on the (θ0, q0) slice; does a bounded attractor exist at Table 1, and is the stated condition in its basin?";
    type Settings = BasinSettings;
    type Data = BasinData;
    type Summary = Summary;

    fn settings(quality: Quality) -> BasinSettings {
        crate::settings::basins(quality)
    }

    fn compute(job: &Job<'_>, s: &BasinSettings) -> Result<BasinData, FigureError> {
        let bar = job.progress.bar(
            (s.f_count + 1 + usize::from(s.double_well_n > 0)) as u64,
            "basins",
        );
        let ctl = Control {
            cancel: Some(job.cancel),
            on_progress: None,
        };
        let r = job
            .evidence
            .basin_maps
            .or(|| compute_with(&job.inputs(), s, &ctl, &|| bar.inc(1)))
            .cloned();
        bar.finish_and_clear();
        r
    }

    fn render(
        job: &Job<'_>,
        s: &BasinSettings,
        d: &BasinData,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let inputs = job.inputs();
        let dir = Variant::Printed.name();
        let mut files = Vec::new();
        // the Table 1 maps as CSV
        let map_csv = |m: &BasinMap<4>| {
            let mut csv = Csv::new(&["theta0", "q0", "attractor", "time", "undecided_because"]);
            for (k, p) in m.points.iter().enumerate() {
                let x = m.slice.point(k);
                let (label, because) = match p {
                    BasinPoint::Attractor { id, .. } => (*id as f64, ""),
                    BasinPoint::Escaped { .. } => (CSV_ESCAPED, ""),
                    BasinPoint::Undecided { reason, .. } => (CSV_UNDECIDED, reason.name()),
                };
                csv.row_cells(&[
                    x[0].to_string(),
                    x[1].to_string(),
                    label.to_string(),
                    p.time().to_string(),
                    because.to_string(),
                ]);
            }
            csv.into_string()
        };
        files.push(
            job.out
                .write(&format!("{dir}/basins.csv"), map_csv(&d.table1).as_bytes())?,
        );
        if let Some(dw) = &d.double_well {
            files.push(job.out.write(
                &format!("{}/basins.csv", Variant::DoubleWell.name()),
                map_csv(&dw.map).as_bytes(),
            )?);
        }
        let mut csv = Csv::new(&[
            "f",
            "safe_fraction",
            "gim",
            "integrity_factor",
            "attractors",
        ]);
        let safe0 = d.erosion.first().map_or(f64::NAN, |e| e.safe);
        for e in &d.erosion {
            let gim = if safe0 > 0.0 {
                e.safe / safe0
            } else {
                f64::NAN
            };
            csv.row(&[
                e.f,
                e.safe,
                gim,
                e.factor.unwrap_or(f64::NAN),
                e.map.attractors.len() as f64,
            ]);
        }
        files.push(job.out.write(
            &format!("{dir}/basins_erosion.csv"),
            csv.into_string().as_bytes(),
        )?);

        let caption = vec![
            format!("Printed reading, Eq. (1) as printed; {}.", plot::params_caption(&inputs.params)),
            format!(
                "Slice: θ0, q0 ∈ [−{HALF_WIDTH}, {HALF_WIDTH}], φ0 = {}, ψ0 = {} (as stated), forcing phase 0; escape when ‖x‖ > {ESCAPE_RADIUS}; RK4, {} steps per forcing period.",
                num(inputs.initial.phi0, 3),
                num(inputs.initial.psi0, 3),
                d.table1.steps_per_period
            ),
            "White: escapes; grey: undecided (bounded at the end of its run, no attractor reached or certified); colours: the attractor reached; ✕: the stated initial condition.".to_string(),
            "Last panel: the two-well reading (double-well) at Table 1, its chaotic attractor matched by features.".to_string(),
        ];
        let layout = Layout::new(
            "Basins of the printed equations and of the double well (beyond the paper)",
            (1500, 1050),
            (2, 4),
        );
        let drawing = plot::Figure::new(&layout, caption, draw::MapPanels { d, inputs: &inputs });
        files.extend(plot::render_pair(
            job.out,
            &format!("{dir}/basins"),
            &drawing,
        )?);

        let layout = Layout::new(
            "Safe-basin erosion of the printed equations (beyond the paper)",
            (1100, 650),
            (1, 1),
        );
        let caption = vec![
            format!(
                "Safe fraction of the (θ0, q0) slice ({0} × {0}) and its integrity against F; GIM = safe area / safe area at F = 0; IF = radius of the largest safe disc.",
                s.erosion_n
            ),
            format!("Dashed line: Table 1's F = {}.", num(inputs.params.f, 3)),
        ];
        let drawing = plot::Figure::new(
            &layout,
            caption,
            draw::ErosionPanel {
                d,
                f_table: inputs.params.f,
            },
        );
        files.extend(plot::render_pair(
            job.out,
            &format!("{dir}/basins_erosion"),
            &drawing,
        )?);

        let md = render_markdown(&inputs, job.quality, s, d);
        let js = render_json(&inputs, job.quality, s, d);
        files.extend(table_files(job, "basins", &md, &js)?);
        let f = table::fractions(&d.table1);
        Ok((
            files,
            Summary {
                attractors: d.table1.attractors.len(),
                classes: d.classes.iter().map(|c| c.to_string()).collect(),
                escaped_fraction: f.escaped.value,
                undecided_fraction: f.undecided.value,
                stated_escape_time: d.stated_escape,
                resolution: (s.n, s.erosion_n),
            },
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::artifact::Scratch;

    #[test]
    fn quick_run_writes_maps_erosion_and_table() {
        let scratch = Scratch::new("basins");
        let made = scratch.run::<Basins>(Variant::Printed).unwrap();
        assert_eq!(
            made.files,
            [
                "printed/basins.csv",
                "double-well/basins.csv",
                "printed/basins_erosion.csv",
                "printed/basins.png",
                "printed/basins.svg",
                "printed/basins_erosion.png",
                "printed/basins_erosion.svg",
                "tables/basins.md",
                "tables/basins.json"
            ]
        );
        let s = crate::settings::basins(Quality::Quick);
        let map = scratch.read("printed/basins.csv");
        assert_eq!(map.lines().count(), 1 + s.n * s.n);
        let erosion = scratch.read("printed/basins_erosion.csv");
        assert_eq!(erosion.lines().count(), 1 + s.f_count);
        for text in [&map, &erosion] {
            assert!(!text.contains("inf"), "{text}");
        }
        let md = scratch.read("tables/basins.md");
        // the stated condition escapes; the table says so, with its time
        assert!(md.contains("escapes at t = 8.55"), "{md}");
        // the unforced map's safe set is the GIM reference
        let first = erosion.lines().nth(1).unwrap();
        assert!(first.starts_with("0,"), "{first}");
        assert!(first.split(',').nth(2) == Some("1"), "{first}");
    }
}
