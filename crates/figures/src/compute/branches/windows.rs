//! Seeds from the periodic windows Figure 8 saw: every run of consecutive
//! values of one sweep certified periodic with the same period `k ≥ 1` is a
//! window, and its middle value's certified orbit (Newton's converged
//! section point, stable by its multipliers) is a seed. A seed whose orbit
//! already lies on a continued branch of its period (the same orbit, any
//! phase) is dropped, so a family counts once however many windows and
//! sweeps show it.

use analysis::{BranchPoint, CertifiedClass};

use super::Curve;
use crate::compute::diagrams::Panel;

/// A stable periodic orbit seen by Figure 8, to continue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowSeed {
    /// The parameter value (the window's middle).
    pub value: f64,
    /// The period.
    pub period: usize,
    /// The certified section point.
    pub x: [f64; 4],
    /// The window's width in grid values.
    pub width: usize,
}

/// The windows of `panel`'s sweeps, widest first (ties by value).
pub fn window_seeds(panel: &Panel) -> Vec<WindowSeed> {
    let mut out: Vec<WindowSeed> = Vec::new();
    for sweep in &panel.sweeps {
        let period_of = |i: usize| match sweep[i].class {
            CertifiedClass::Periodic(f) => Some(f.period),
            _ => None,
        };
        let mut i = 0;
        while i < sweep.len() {
            let Some(k) = period_of(i) else {
                i += 1;
                continue;
            };
            let start = i;
            while i < sweep.len() && period_of(i) == Some(k) {
                i += 1;
            }
            let mid = (start + i - 1) / 2;
            if let Some(cert) = &sweep[mid].periodic {
                out.push(WindowSeed {
                    value: panel.values[mid],
                    period: k,
                    x: cert.x,
                    width: i - start,
                });
            }
        }
    }
    out.sort_by(|a, b| b.width.cmp(&a.width).then(a.value.total_cmp(&b.value)));
    // the same window seen by several sweeps (same value, period and orbit)
    let same = |a: &WindowSeed, b: &WindowSeed| {
        a.period == b.period
            && a.value == b.value
            && a.x
                .iter()
                .zip(&b.x)
                .all(|(u, v)| (u - v).abs() <= 1e-6 * (1.0 + u.abs()))
    };
    let mut kept: Vec<WindowSeed> = Vec::new();
    for w in out {
        if !kept.iter().any(|k| same(k, &w)) {
            kept.push(w);
        }
    }
    kept
}

/// Whether the orbit through `x` at `value` lies on `curve` (of the same
/// `period`): two consecutive points of it bracketing `value` whose section
/// points, interpolated linearly to `value`, pass within `tol · (1 + |x|)`
/// of `x` (any of the `k` points, so any phase).
pub fn on_curve(curve: &Curve, value: f64, period: usize, x: &[f64; 4], tol: f64) -> bool {
    let scale = 1.0 + x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let near = |a: &BranchPoint<4>, b: &BranchPoint<4>| {
        let w = if b.p != a.p {
            (value - a.p) / (b.p - a.p)
        } else {
            0.0
        };
        a.orbit.points.iter().zip(&b.orbit.points).any(|(pa, pb)| {
            let d: f64 = (0..4)
                .map(|i| (pa[i] + w * (pb[i] - pa[i]) - x[i]).powi(2))
                .sum();
            d.sqrt() <= tol * scale
        })
    };
    curve.branch.period == period
        && curve.branch.points.windows(2).any(|w| {
            let (lo, hi) = (w[0].p.min(w[1].p), w[0].p.max(w[1].p));
            value >= lo && value <= hi && near(&w[0], &w[1])
        })
}

/// What became of one window seed.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowOutcome {
    /// The seed.
    pub seed: WindowSeed,
    /// "continued as curves i and j", "on curve i already", or why not.
    pub outcome: String,
}

/// Continue, in both directions over `range`, the seeds of `windows` whose
/// orbit is not on a curve yet (at most `*budget` of them, widest windows
/// first; `budget` is lowered by each seed tried), pushing their curves;
/// one outcome per seed looked at. A seed whose Newton run or continuation
/// fails is recorded with the reason, never aborts the panel.
///
/// # Errors
/// Cancellation.
pub(super) fn follow(
    make: impl Fn(f64) -> model::FuelSlosh + Copy + Sync,
    windows: &[WindowSeed],
    budget: &mut usize,
    s: &crate::settings::branches::Settings,
    range: (f64, f64),
    curves: &mut Vec<Curve>,
    ctl: &analysis::Control<'_>,
) -> Result<Vec<WindowOutcome>, crate::error::FigureError> {
    use analysis::{continue_orbit_with, periodic_orbit, Direction, PeriodicOrbitError};

    use super::continuation::{continuation_options, curve_of, strobe};
    use super::Origin;

    let mut out = Vec::new();
    for w in windows {
        if *budget == 0 {
            break;
        }
        if let Some(i) = curves
            .iter()
            .position(|c| on_curve(c, w.value, w.period, &w.x, 1e-2))
        {
            out.push(WindowOutcome {
                seed: *w,
                outcome: format!("on curve {i} already"),
            });
            continue;
        }
        *budget -= 1;
        let opts = analysis::PeriodicOrbitOptions {
            period: w.period,
            strobe: strobe(),
            residual_tol: s.residual_tol,
            ..Default::default()
        };
        let orbit = match periodic_orbit(&make(w.value), w.x, &opts) {
            Ok(o) => o,
            Err(PeriodicOrbitError::Analysis(e)) => return Err(e.into()),
            Err(e) => {
                out.push(WindowOutcome {
                    seed: *w,
                    outcome: format!("Newton failed at the seed: {e}"),
                });
                continue;
            }
        };
        let mut made = Vec::new();
        let mut why = Vec::new();
        for dir in [Direction::Forward, Direction::Backward] {
            let mut c = continuation_options(s, range, dir);
            c.orbit.period = w.period;
            match continue_orbit_with(make, w.value, orbit.x(), &c, ctl) {
                Ok(b) => {
                    made.push(curves.len());
                    let origin = Origin::Window {
                        value: w.value,
                        period: w.period,
                    };
                    curves.push(curve_of(&make, origin, b));
                }
                Err(PeriodicOrbitError::Analysis(e)) => return Err(e.into()),
                Err(e) => why.push(e.to_string()),
            }
        }
        let mut outcome = match made.as_slice() {
            [] => "not continued".to_string(),
            [a] => format!("continued as curve {a}"),
            m => format!(
                "continued as curves {}",
                m.iter()
                    .map(|i| i.to_string())
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
        };
        for y in why {
            outcome += &format!("; a direction failed: {y}");
        }
        out.push(WindowOutcome { seed: *w, outcome });
    }
    Ok(out)
}
