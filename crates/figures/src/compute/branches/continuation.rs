//! The continuation of one panel's orbits: the family of systems, the
//! options of the period map and of the continuation, the maxima of θ a
//! branch point is drawn at, and the texts of how a branch stopped.

use analysis::{
    orbit, BifurcationPoint, Branch, ContinuationOptions, Direction, EscapeBound, OrbitOptions,
    PeriodicOrbit, PeriodicOrbitError, PeriodicOrbitOptions, StopReason, StrobeOptions,
};
use model::{FuelSlosh, ESCAPE_RADIUS};

use super::{Curve, Origin};
use crate::compute::diagrams::PANELS;
use crate::error::FigureError;
use crate::settings::branches::{Settings, DT};
use crate::text::sig;

/// The range of a Figure 8 panel.
pub(super) fn range_of(name: &str) -> (f64, f64) {
    PANELS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map_or((0.0, 1.0), |(_, a, b)| (*a, *b))
}

/// The map options: Figure 8's step grid and escape bound.
pub(super) fn strobe() -> StrobeOptions {
    StrobeOptions {
        dt: DT,
        escape: EscapeBound::new(ESCAPE_RADIUS),
        ..Default::default()
    }
}

/// The continuation options of a panel.
pub fn continuation_options(
    s: &Settings,
    range: (f64, f64),
    dir: Direction,
) -> ContinuationOptions {
    ContinuationOptions {
        orbit: PeriodicOrbitOptions {
            strobe: strobe(),
            residual_tol: s.residual_tol,
            ..Default::default()
        },
        direction: dir,
        ds: s.ds,
        ds_max: s.ds_max,
        max_steps: s.max_steps,
        ..ContinuationOptions::in_range(range.0, range.1)
    }
}

pub(super) fn to_figure_error(e: PeriodicOrbitError<4>) -> FigureError {
    match e {
        PeriodicOrbitError::Analysis(a) => FigureError::Analysis(a),
        other => FigureError::Audit {
            what: "continuation".into(),
            message: other.to_string(),
        },
    }
}

/// The local maxima of θ over the `k` periods of `orbit` (decreasing),
/// from a run of `2k` periods on Figure 8's grid keeping the maxima of the
/// middle `k` periods (none lost at the window's ends).
pub fn orbit_maxima(sys: &FuelSlosh, o: &PeriodicOrbit<4>) -> Vec<f64> {
    let k = o.period as f64;
    let t = o.grid.period;
    let opts = OrbitOptions {
        component: 0,
        dt: DT,
        transient: 0.0,
        record: 2.0 * k * t,
        escape: EscapeBound::new(ESCAPE_RADIUS),
        ..Default::default()
    };
    let Ok(run) = orbit(sys, 0.0, o.x(), &opts) else {
        return Vec::new();
    };
    let (a, b) = (0.5 * k * t, 1.5 * k * t);
    let mut m: Vec<f64> = run
        .maxima
        .iter()
        .filter(|m| m.t >= a && m.t < b)
        .map(|m| m.value)
        .collect();
    m.sort_by(|x, y| y.total_cmp(x));
    m
}

pub(super) fn curve_of(
    make: &impl Fn(f64) -> FuelSlosh,
    origin: Origin,
    branch: Branch<4>,
) -> Curve {
    let maxima = branch
        .points
        .iter()
        .map(|pt| orbit_maxima(&make(pt.p), &pt.orbit))
        .collect();
    Curve {
        origin,
        born: None,
        branch,
        maxima,
    }
}

/// Whether two parameter values are the same bifurcation's (a symmetric
/// twin of a double-well orbit bifurcates at the same value): within
/// `1e-7 max(1, |b|)`.
pub fn same_value(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-7 * b.abs().max(1.0)
}

/// Whether two bifurcation points are the same (kind, period, value and
/// orbit).
pub(super) fn same_point(a: &BifurcationPoint<4>, b: &BifurcationPoint<4>) -> bool {
    let near = |x: &[f64; 4], y: &[f64; 4]| {
        let d: f64 = x.iter().zip(y).map(|(u, v)| (u - v) * (u - v)).sum();
        d.sqrt() <= 1e-4 * (1.0 + x.iter().map(|u| u * u).sum::<f64>().sqrt())
    };
    a.kind == b.kind
        && a.orbit.period == b.orbit.period
        && (a.p - b.p).abs() <= 1e-6 * a.p.abs().max(1.0)
        && b.orbit.points.iter().any(|y| near(&a.orbit.x(), y))
}

/// Why a branch stopped, as text.
pub fn stop_text(s: &StopReason<4>) -> String {
    match s {
        StopReason::RangeEnd { p } => format!("reached the range end {}", sig(*p, 4)),
        StopReason::Escaped(e) => {
            format!("the corrector's trajectory escaped (t = {} s)", sig(e.t, 3))
        }
        StopReason::NewtonFailed { p, residual } => format!(
            "the corrector failed after {} (residual {})",
            sig(*p, 6),
            if residual.is_finite() {
                format!("{residual:.1e}")
            } else {
                "—".into()
            }
        ),
        StopReason::StepLimit => "step limit".into(),
        StopReason::Bifurcation(k) => format!("stopped at the {k}"),
    }
}
