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
use std::io::Write;

use analysis::{
    classified_orbit_diagram, linspace, AnalysisError, AttractorClass, Cancelled,
    ClassifiedDiagramOptions, ClassifiedOrbit, Control, OrbitOptions, StartPolicy,
};
use model::{FuelSlosh, InitialState, Inputs, Params, ESCAPE_RADIUS};
use plotters::coord::Shift;
use plotters::prelude::*;
use rayon::prelude::*;

use crate::artifact::{variant_csv, Artifact};
use crate::csv::Csv;
use crate::error::FigureError;
use crate::job::{Job, Quality};
use crate::plot::{self, Axes, DrawResult, Frame, Layout, Panels, ESCAPE_COLOR, FONT, PALETTE};
use crate::settings::fig8::{classify, settings, Settings, DT};
use crate::text::num;

/// Title, size and panel grid of the page.
const LAYOUT: Layout = Layout::new(
    "Figure 8 — bifurcation diagrams: local maxima of θ",
    (2000, 1840),
    (2, 2),
);

/// The frame of the four panels.
const FRAME: Frame = Frame::new(10, Some(24), (48, 72), 240, (15, 17));

/// The swept parameters: JSON name and range.
pub const PANELS: [(&str, f64, f64); 4] = [
    ("f", 0.0, 1.0),
    ("omega", 0.5, 2.0),
    ("k_c", 0.0, 1.5),
    ("c_s", 0.0, 0.3),
];

/// One panel's three sweeps, in [`StartPolicy::ALL`] order.
#[derive(Debug, Clone)]
pub struct Panel {
    /// JSON name of the swept parameter.
    pub name: &'static str,
    /// Its values.
    pub values: Vec<f64>,
    /// One classified orbit per value, for each start policy of
    /// [`StartPolicy::ALL`].
    pub sweeps: Vec<Vec<ClassifiedOrbit<4>>>,
}

fn symbol_unit(name: &str) -> (&'static str, &'static str) {
    model::field(name).map_or(("?", ""), |f| (f.symbol, f.unit))
}

/// The 12 sweeps of one variant (4 panels × [`StartPolicy::ALL`]) at
/// resolution `s`, every value classified ([`classify`]), run in parallel
/// on the current rayon pool. The audit reads these same panels.
///
/// # Errors
/// An invalid swept parameter value (e.g. a `--params` file that makes
/// one invalid), or cancellation.
pub fn compute(
    p: Params,
    x0: [f64; 4],
    variant: model::Variant,
    s: Settings,
    progress: &crate::job::Progress,
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<Vec<Panel>, FigureError> {
    // validate every swept value before computing anything
    let mut axes = Vec::new();
    for (name, a, b) in PANELS {
        let values = linspace(a, b, s.values);
        for &v in &values {
            p.with(name, v)?;
        }
        let field = model::field(name).ok_or_else(|| {
            FigureError::Params(model::ParamsError::UnknownField { field: name.into() })
        })?;
        axes.push((name, field, values));
    }
    let opts = |start| ClassifiedDiagramOptions {
        classify: classify(&s),
        start,
        continued_transient: Some(s.continued_transient),
    };

    let bar = progress.bar(
        (PANELS.len() * StartPolicy::ALL.len() * s.values) as u64,
        &format!("fig8 {}", variant.name()),
    );
    let tick = || bar.inc(1);
    let ctl = Control {
        cancel: Some(cancel),
        on_progress: Some(&tick),
    };
    // 4 panels × 3 policies; fresh sweeps are parallel inside, continuations
    // sequential, so running all 12 on the pool keeps every core busy.
    // Results depend only on the inputs, never on the scheduling.
    let tasks: Vec<(usize, StartPolicy)> = (0..axes.len())
        .flat_map(|i| StartPolicy::ALL.map(|st| (i, st)))
        .collect();
    let results: Vec<Result<Vec<ClassifiedOrbit<4>>, AnalysisError>> = tasks
        .par_iter()
        .map(|&(i, start)| {
            let (_, field, values) = &axes[i];
            let set = field.set;
            let make = |v: f64| {
                let mut q = Inputs {
                    params: p,
                    initial: InitialState::PAPER,
                };
                set(&mut q, v);
                FuelSlosh::new(&q.params, variant)
            };
            classified_orbit_diagram(values, make, 0.0, x0, &opts(start), &ctl)
        })
        .collect();
    bar.finish_and_clear();
    let mut results = results.into_iter();
    let mut panels = Vec::new();
    for (name, _, values) in axes {
        let sweeps = StartPolicy::ALL
            .iter()
            .map(|_| {
                results
                    .next()
                    .unwrap_or(Err(AnalysisError::Cancelled(Cancelled)))
                    .map_err(FigureError::from)
            })
            .collect::<Result<Vec<_>, _>>()?;
        panels.push(Panel {
            name,
            values,
            sweeps,
        });
    }
    Ok(panels)
}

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
    fn new(sweep: &[ClassifiedOrbit<4>]) -> Self {
        let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
        let mut periods: BTreeMap<String, usize> = BTreeMap::new();
        let mut classes: BTreeMap<&'static str, usize> = BTreeMap::new();
        for c in sweep {
            let o = &c.orbit;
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

    /// The 12 sweeps ([`compute`]), kept for the audit.
    fn compute(job: &Job<'_>, s: &Settings) -> Result<Vec<Panel>, FigureError> {
        let panels = compute(
            job.params,
            job.initial.to_array(),
            job.variant,
            *s,
            job.progress,
            job.cancel,
        )?;
        job.evidence.keep_fig8(job.variant, &panels);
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
        let mut files = vec![variant_csv(job, "fig8.csv", &summary_csv(panels))?];
        files.push(write_points(job, panels)?);

        let grid_h = panels
            .first()
            .and_then(|pn| pn.sweeps.first())
            .and_then(|sw| sw.first())
            .map(|o| o.orbit.grid.h);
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
                "class per value (strip below the data; rows: fresh, forward, backward) from the recording window of the same run; section return within {} relative, periods ≤ {}",
                num(orbit_defaults.period_tol, 3),
                orbit_defaults.max_period,
            ),
            format!(
                "λ1 from one tangent vector aligned over the last {} s of the transient, σ from 10 batch means; K = 0-1 test (Gottwald & Melbourne 2009) on θ sampled {} times per forcing period",
                num(crate::settings::fig8::ALIGN, 3),
                crate::settings::fig8::SAMPLES_PER_PERIOD,
            ),
            format!("class rule: {}", crate::settings::class_rule().describe()),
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
            .map(|o| o.orbit.maxima.len())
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
fn class_counts_text(sweep: &[ClassifiedOrbit<4>]) -> String {
    let count = |f: fn(&AttractorClass) -> bool| sweep.iter().filter(|c| f(&c.class)).count();
    format!(
        "{}/{}/{}/{}/{}",
        count(|c| c.is_chaotic()),
        count(|c| matches!(c, AttractorClass::QuasiPeriodic)),
        count(|c| c.period().is_some()),
        count(|c| c.is_undecided()),
        count(|c| matches!(c, AttractorClass::Escaped)),
    )
}

/// `fig8.csv`: one row per parameter value and sweep kind (label, class,
/// λ1, K, range of maxima).
pub fn summary_csv(panels: &[Panel]) -> String {
    let mut csv = Csv::new(&[
        "parameter",
        "value",
        "sweep",
        "start",
        "label",
        "period",
        "escape_time",
        "transient",
        "return_distance",
        "n_maxima",
        "maxima_min",
        "maxima_max",
        "lambda1",
        "lambda1_sigma",
        "k01",
        "class",
        "undecided_because",
    ]);
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let sci = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.4e}"));
    for pn in panels {
        for (start, sw) in StartPolicy::ALL.iter().zip(&pn.sweeps) {
            for (v, c) in pn.values.iter().zip(sw) {
                let o = &c.orbit;
                let range = o.maxima_range();
                let escape = o.escape_time();
                let lambda = c.lambda1.as_ref();
                csv.row_cells(&[
                    pn.name.to_string(),
                    v.to_string(),
                    start.name().to_string(),
                    if o.continued { "previous" } else { "x0" }.to_string(),
                    o.label.name().to_string(),
                    o.label.period().map_or(String::new(), |n| n.to_string()),
                    opt(escape),
                    o.grid.transient_time().to_string(),
                    o.return_distance
                        .map_or(String::new(), |d| format!("{d:.3e}")),
                    o.maxima.len().to_string(),
                    opt(range.map(|r| r.0)),
                    opt(range.map(|r| r.1)),
                    sci(lambda.map(|l| l.value)),
                    sci(lambda.map(|l| l.sigma)),
                    c.k.map_or(String::new(), |k| format!("{k:.3}")),
                    c.class.name().to_string(),
                    match c.class {
                        AttractorClass::Undecided(u) => u.name().to_string(),
                        _ => String::new(),
                    },
                ]);
            }
        }
    }
    csv.into_string()
}

/// `fig8_points.csv`, streamed (it has ~10⁶ rows at publication resolution).
fn write_points(job: &Job<'_>, panels: &[Panel]) -> Result<String, FigureError> {
    let rel = job.variant_file("fig8_points.csv");
    let dest = job.out.path(&rel);
    job.out.write_with(&rel, |tmp| {
        let io = |source| FigureError::Io {
            path: dest.clone(),
            source,
        };
        let file = std::fs::File::create(tmp).map_err(io)?;
        let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
        writeln!(w, "parameter,value,sweep,theta_max").map_err(io)?;
        for pn in panels {
            for (start, sw) in StartPolicy::ALL.iter().zip(&pn.sweeps) {
                for (v, c) in pn.values.iter().zip(sw) {
                    for m in &c.orbit.maxima {
                        writeln!(w, "{},{v},{},{}", pn.name, start.name(), m.value).map_err(io)?;
                    }
                }
            }
        }
        w.flush().map_err(io)
    })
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
    let (symbol, unit) = symbol_unit(pn.name);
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
            .flat_map(|o| o.orbit.maxima.iter().map(|m| m.value)),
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
            o.orbit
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
                class_color(&o.class).stroke_width(1),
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
        .all(|o| o.orbit.maxima.is_empty())
    {
        chart.draw_series(std::iter::once(Text::new(
            "no bounded value: nothing to plot",
            (x_lo + 0.3 * (x_hi - x_lo), lo + 0.5 * span),
            (FONT, 18).into_font(),
        )))?;
    }
    plot::legend(&mut chart, SeriesLabelPosition::UpperLeft, 14)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::job::{Quality, Scratch};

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
            assert_eq!(c.len(), 17, "{r}");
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
