//! Figure 8: bifurcation diagrams — the local maxima of θ versus the
//! forcing amplitude F ∈ [0, 1], the forcing frequency ω ∈ [0.5, 2], the
//! slosh-to-pitch coupling Kc ∈ [0, 1.5] and the slosh damping
//! cs ∈ [0, 0.3], every other parameter as given (Table 1 by default).
//!
//! Each panel is computed three times with [`analysis::orbit_diagram()`]:
//! from the stated initial condition at every value (`fresh`, grey), and by
//! forward and backward continuation (each value starts from the previous
//! value's end state; blue and orange), so coexisting attractors and
//! hysteresis show up as disagreement between the colours instead of
//! depending on how the sweep happened to be run. Each value is labelled
//! from its stroboscopic section (periodic with period n, aperiodic) or as
//! escaped; escaped values have no points and are marked by red ticks in a
//! strip below the data, one row per sweep kind.
//!
//! Files: `<variant>/fig8.png` (PNG only: pixel markers; an SVG of 10⁶
//! points would be ~90 MB), `fig8.csv` — one row per parameter value and
//! sweep kind: parameter, value, sweep, start, label, period, escape time,
//! transient, return distance, number and range of maxima (committed) — and
//! `fig8_points.csv`, every plotted maximum (parameter, value, sweep,
//! theta_max; large, regenerated, git-ignored).

use std::collections::BTreeMap;

use analysis::{AttractorClass, CertifiedOrbit, OrbitOptions, StartPolicy};
use model::ESCAPE_RADIUS;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::artifact::{variant_csv, Artifact};
use crate::compute::diagrams::{self, Panel};
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Axes, DrawResult, Frame, Layout, Panels, ESCAPE_COLOR, FONT, PALETTE};
use crate::settings::fig8::{settings, Settings, DT};
use crate::settings::Quality;
use crate::text::num;

/// Title, size and panel grid of the page.
const LAYOUT: Layout = Layout::new(
    "Figure 8 — bifurcation diagrams: local maxima of θ",
    (2000, 1840),
    (2, 2),
);

/// The frame of the four panels.
const FRAME: Frame = Frame::new(10, Some(24), (48, 72), 240, (15, 17));

/// Figure 8 (registry id `fig8`).
#[derive(Debug, Clone, Copy)]
pub struct Fig8;

/// How the values of one sweep are labelled and classified.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LabelCounts {
    /// Values whose section returns (period label).
    pub periodic: usize,
    /// Values whose section does not return.
    pub aperiodic: usize,
    /// Escaped values.
    pub escaped: usize,
    /// Periodic values per period (keys: the period as text).
    pub periods: BTreeMap<String, usize>,
    /// Values per attractor class (keys: [`AttractorClass::name`]).
    pub classes: BTreeMap<&'static str, usize>,
}

impl LabelCounts {
    fn new(sweep: &[CertifiedOrbit<4>]) -> Self {
        let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
        let mut periods: BTreeMap<String, usize> = BTreeMap::new();
        let mut classes: BTreeMap<&'static str, usize> = BTreeMap::new();
        for c in sweep {
            let o = &c.run.orbit;
            *kinds.entry(o.label.name()).or_default() += 1;
            if let Some(n) = o.label.period() {
                *periods.entry(n.to_string()).or_default() += 1;
            }
            *classes.entry(c.class.name()).or_default() += 1;
        }
        let kind = |k| kinds.get(k).copied().unwrap_or(0);
        Self {
            periodic: kind("periodic"),
            aperiodic: kind("aperiodic"),
            escaped: kind("escaped"),
            periods,
            classes,
        }
    }
}

/// The manifest facts of Figure 8.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The integrator and its largest step.
    pub integrator: String,
    /// Values per panel.
    pub values_per_panel: usize,
    /// Transient of a fresh start (s).
    pub transient: f64,
    /// Transient of a continued value (s).
    pub continued_transient: f64,
    /// Recording window (s).
    pub record: f64,
    /// Per panel (swept parameter) and start policy.
    pub labels: BTreeMap<&'static str, BTreeMap<&'static str, LabelCounts>>,
    /// Maxima plotted.
    pub points: usize,
}

impl Artifact for Fig8 {
    const REPRODUCES: &'static str = "Figure 8: bifurcation diagrams, maxima of θ versus F, ω, Kc, cs (fresh starts and forward/backward continuation)";
    type Settings = Settings;
    type Data = Vec<Panel>;
    type Summary = Summary;

    fn settings(quality: Quality) -> Settings {
        settings(quality)
    }

    /// The 12 sweeps ([`diagrams::compute`]), kept for the audit.
    fn compute(job: &Job<'_>, s: &Settings) -> Result<Vec<Panel>, FigureError> {
        let panels = diagrams::compute(
            job.params,
            job.initial.to_array(),
            job.variant,
            *s,
            job.progress,
            job.cancel,
        )?;
        job.evidence.diagrams.of(job.variant).keep(panels.clone());
        Ok(panels)
    }

    /// The CSVs and the PNG.
    fn render(
        job: &Job<'_>,
        s: &Settings,
        panels: &Vec<Panel>,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let (p, variant, x0) = (job.params, job.variant, job.initial.to_array());
        let orbit_defaults = OrbitOptions::default();
        let mut files = vec![variant_csv(
            job,
            "fig8.csv",
            &diagrams::summary_csv(panels),
        )?];
        files.push(write_points(job, panels)?);

        let grid_h = panels
            .first()
            .and_then(|pn| pn.sweeps.first())
            .and_then(|sw| sw.first())
            .map(|o| o.run.orbit.grid.h);
        let caption = vec![
            plot::variant_line(variant),
            format!(
                "{};  each panel sweeps one parameter, the others as listed",
                plot::params_caption(&p)
            ),
            format!(
                "local maxima of θ in the recording window, located by cubic Hermite interpolation between RK4 steps; h = T/⌈T/{DT}⌉ for the forcing period T = 2π/ω{}; {} values per panel",
                grid_h.map_or(String::new(), |h| format!(" (h = {} s at ω = {})", num(h, 6), num(p.omega, 6))),
                s.values
            ),
            format!(
                "grey, fresh: every value from {}, transient {} s, recording {} s (both rounded up to whole forcing periods)",
                plot::initial_caption(&x0),
                num(s.transient, 6),
                num(s.record, 6)
            ),
            format!(
                "blue / orange, forward / backward continuation: each value from the previous value's end state; transient shortened to {} s since it starts on (next to) an attractor — the first value and any value after an escape start from x(0) with the full transient",
                num(s.continued_transient, 6)
            ),
            format!(
                "certified class per value (strip below the data; rows: fresh, forward, backward) from the recording window of the same run; section return within {} relative, periods ≤ {}",
                num(orbit_defaults.period_tol, 3),
                orbit_defaults.max_period,
            ),
            format!(
                "λ1 from one tangent vector aligned over the last {} s of the transient, σ from 10 batch means; K = 0-1 test (Gottwald & Melbourne 2009) on θ sampled {} times per forcing period",
                num(crate::settings::fig8::ALIGN, 3),
                crate::settings::fig8::SAMPLES_PER_PERIOD,
            ),
            analysis::CertifyOptions {
                classify: analysis::ClassifyOptions {
                    rule: crate::settings::class_rule(),
                    ..Default::default()
                },
                ..Default::default()
            }
            .describe(),
        ];
        let drawing = plot::Figure::new(&LAYOUT, caption, Diagram { panels });
        files.push(plot::render_png(
            job.out,
            &job.variant_file("fig8.png"),
            &drawing,
        )?);

        let labels = panels
            .iter()
            .map(|pn| {
                let per = StartPolicy::ALL
                    .iter()
                    .zip(&pn.sweeps)
                    .map(|(start, sw)| (start.name(), LabelCounts::new(sw)))
                    .collect();
                (pn.name, per)
            })
            .collect();
        let points = panels
            .iter()
            .flat_map(|pn| pn.sweeps.iter().flatten())
            .map(|o| o.run.orbit.maxima.len())
            .sum();
        let summary = Summary {
            integrator: format!("rk4 h<={DT}"),
            values_per_panel: s.values,
            transient: s.transient,
            continued_transient: s.continued_transient,
            record: s.record,
            labels,
            points,
        };
        Ok((files, summary))
    }
}

/// `chaotic/quasi-periodic/periodic/undecided/escaped` counts of a sweep.
fn class_counts_text(sweep: &[CertifiedOrbit<4>]) -> String {
    let count = |f: fn(&AttractorClass) -> bool| {
        sweep
            .iter()
            .filter(|c| f(&c.class.attractor_class()))
            .count()
    };
    format!(
        "{}/{}/{}/{}/{}",
        count(|c| c.is_chaotic()),
        count(|c| matches!(c, AttractorClass::QuasiPeriodic)),
        count(|c| c.period().is_some()),
        count(|c| c.is_undecided()),
        count(|c| matches!(c, AttractorClass::Escaped)),
    )
}

/// `fig8_points.csv`, streamed (it has ~10⁶ rows at publication resolution).
fn write_points(job: &Job<'_>, panels: &[Panel]) -> Result<String, FigureError> {
    let rows = panels.iter().flat_map(|pn| {
        StartPolicy::ALL
            .iter()
            .zip(&pn.sweeps)
            .flat_map(move |(start, sw)| {
                pn.values.iter().zip(sw).flat_map(move |(v, c)| {
                    c.run
                        .orbit
                        .maxima
                        .iter()
                        .map(move |m| format!("{},{v},{},{}", pn.name, start.name(), m.value))
                })
            })
    });
    let header = "parameter,value,sweep,theta_max".to_string();
    job.out.write_lines(
        &job.variant_file("fig8_points.csv"),
        std::iter::once(header).chain(rows),
    )
}

/// Colours of the sweep kinds: fresh, forward, backward.
const SWEEP_COLORS: [RGBColor; 3] = [RGBColor(90, 90, 90), PALETTE[0], PALETTE[1]];

struct Diagram<'a> {
    panels: &'a [Panel],
}

impl Panels for Diagram<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        for (k, (pn, area)) in self.panels.iter().zip(areas.iter()).enumerate() {
            draw_panel(pn, k, area)?;
        }
        Ok(())
    }
}

/// Colours of the attractor classes in the class strip, with their legend
/// names.
const CLASS_COLORS: [(&str, RGBColor); 5] = [
    ("chaotic", RGBColor(120, 0, 160)),
    ("quasi-periodic", PALETTE[2]),
    ("periodic", PALETTE[5]),
    ("undecided", RGBColor(185, 185, 185)),
    ("escaped", ESCAPE_COLOR),
];

fn class_color(c: &AttractorClass) -> RGBColor {
    let name = c.name();
    CLASS_COLORS
        .iter()
        .find(|(n, _)| *n == name)
        .map_or(BLACK, |(_, col)| *col)
}

fn draw_panel<DB: DrawingBackend>(pn: &Panel, k: usize, area: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (symbol, unit) = plot::symbol_unit(pn.name);
    let letter = (b'a' + k as u8) as char;
    let (head, plot_area) = area.split_vertically(50);
    head.draw(&Text::new(
        format!("({letter}) maxima of θ versus {symbol}"),
        (16, 6),
        (FONT, 20).into_font(),
    ))?;
    let counts: Vec<String> = StartPolicy::ALL
        .iter()
        .zip(&pn.sweeps)
        .map(|(st, sw)| format!("{} {}", st.name(), class_counts_text(sw)))
        .collect();
    head.draw(&Text::new(
        format!(
            "chaotic/quasi-periodic/periodic/undecided/escaped values: {}",
            counts.join(", ")
        ),
        (16, 30),
        (FONT, 15).into_font(),
    ))?;

    let (x_lo, x_hi) = (
        pn.values.first().copied().unwrap_or(0.0),
        pn.values.last().copied().unwrap_or(1.0),
    );
    let (lo, hi) = plot::padded_range(
        pn.sweeps
            .iter()
            .flatten()
            .flat_map(|o| o.run.orbit.maxima.iter().map(|m| m.value)),
        0.04,
    );
    let span = hi - lo;
    // the class strip below the data: three rows (fresh, forward, backward),
    // one tick per value in the colour of its class
    let strip = 0.16 * span;
    let y_lo = lo - strip;
    let row_y = |r: usize| lo - strip * (r as f64 + 0.5) / 3.0;
    let axes = Axes::new(
        (x_lo, x_hi),
        (y_lo, hi),
        format!("{symbol} ({unit})"),
        "θ at local maxima (rad)",
    )
    .y_ticks_from(lo);
    let mut chart = plot::chart(&plot_area, &FRAME, &axes)?;

    let names = [
        "fresh start",
        "forward continuation",
        "backward continuation",
    ];
    for (r, (sw, color)) in pn.sweeps.iter().zip(SWEEP_COLORS).enumerate() {
        let style = if r == 2 {
            color.mix(0.7)
        } else {
            color.mix(1.0)
        };
        let pts = pn.values.iter().zip(sw).flat_map(|(&v, o)| {
            o.run
                .orbit
                .maxima
                .iter()
                .map(move |m| Pixel::new((v, m.value), style))
        });
        chart
            .draw_series(pts)?
            .label(names[r])
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 10, y + 5)], color.filled()));
    }
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(x_lo, lo), (x_hi, lo)],
        BLACK.mix(0.4).stroke_width(1),
    )))?;
    let half_row = strip / 6.0 * 0.8;
    for (r, sw) in pn.sweeps.iter().enumerate() {
        let y = row_y(r);
        let ticks = pn.values.iter().zip(sw).map(|(&v, o)| {
            PathElement::new(
                vec![(v, y - half_row), (v, y + half_row)],
                class_color(&o.class.attractor_class()).stroke_width(1),
            )
        });
        chart.draw_series(ticks)?;
        // row name on a light box, readable over a solid run of ticks
        chart.draw_series(std::iter::once(
            EmptyElement::at((x_lo, y))
                + Rectangle::new([(3, -8), (40, 7)], WHITE.mix(0.85).filled())
                + Text::new(
                    ["fresh", "fwd", "bwd"][r],
                    (6, -7),
                    (FONT, 12).into_font().color(&BLACK),
                ),
        ))?;
    }
    for (name, color) in CLASS_COLORS {
        let label = if name == "escaped" {
            format!("escaped (|x| > {ESCAPE_RADIUS})")
        } else {
            name.to_string()
        };
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x + 5, y - 6), (x + 5, y + 6)], color.stroke_width(3))
            });
    }
    if pn
        .sweeps
        .iter()
        .flatten()
        .all(|o| o.run.orbit.maxima.is_empty())
    {
        let what = "no bounded value: nothing to plot";
        plot::nothing_to_plot(&mut chart, what, (x_lo, x_hi), (lo, hi))?;
    }
    plot::legend(&mut chart, SeriesLabelPosition::UpperLeft, 14)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::artifact::Scratch;
    use crate::settings::Quality;

    #[test]
    fn quick_run_writes_summary_points_and_png() {
        let scratch = Scratch::new("fig8");
        let made = scratch.run::<Fig8>(model::Variant::Printed).unwrap();
        assert_eq!(
            made.files,
            [
                "printed/fig8.csv",
                "printed/fig8_points.csv",
                "printed/fig8.png"
            ]
        );
        let summary = scratch.read("printed/fig8.csv");
        let rows: Vec<&str> = summary.lines().collect();
        assert_eq!(rows.len(), 1 + 4 * 3 * settings(Quality::Quick).values);
        // escaped rows carry their time and no maxima; nothing is NaN
        let mut escaped = 0;
        for r in &rows[1..] {
            let c: Vec<&str> = r.split(',').collect();
            assert_eq!(c.len(), 23, "{r}");
            assert!(!r.contains("NaN") && !r.contains("inf"), "{r}");
            if c[4] == "escaped" {
                escaped += 1;
                assert_eq!(c[15], "escaped");
                assert!(c[6].parse::<f64>().unwrap() > 0.0);
                assert_eq!(c[9], "0");
            }
        }
        assert!(escaped > 0, "the printed model escapes somewhere");
        let points = scratch.read("printed/fig8_points.csv");
        assert_eq!(
            points.lines().next(),
            Some("parameter,value,sweep,theta_max")
        );
        assert!(points.lines().count() > 100);
        // cancelled: an error, and no further files
        scratch
            .cancel
            .store(true, std::sync::atomic::Ordering::Relaxed);
        assert!(matches!(
            scratch.run::<Fig8>(model::Variant::Printed),
            Err(FigureError::Cancelled)
        ));
    }
}
