//! The two-parameter bifurcation curves over a variant's planes: every
//! fold, period doubling and Neimark–Sacker point the `branches` located
//! on the F and Kc panels (at the plane's fixed ω or ωs, Table 1 by
//! default) continued in the plane's two parameters,
//! (F, ω) and (Kc, ωs), by [`analysis::continue_curve`], both ways to the
//! plane's edges, with the codimension-two points met on the way.
//!
//! Which points start a curve: kinds fold, period doubling and
//! Neimark–Sacker (a branch point or pitchfork is not a generic
//! codimension-one point: in a system with a symmetry its curve is the
//! fold curve of the symmetric subspace, which this does not follow), of
//! period at most [`Settings::max_period`]; a symmetric twin (the same
//! kind and period at the same value, the double-well variants' mirror
//! orbits) once; at most [`Settings::max_starts`] per plane, lowest period
//! first. A curve that cannot be started or continued ends with its reason
//! recorded; it never aborts the run.
//!
//! A codimension-two point is listed once per plane: on the first curve
//! that meets it (a fold-flip lies on a fold and on a flip curve).
//!
//! **The check against the one-parameter points.** Where a curve crosses
//! the plane's fixed line again (`b` = the fixed ω or ωs) away from its
//! start, the one-parameter continuation at that line should have located
//! a point of the same kind and period there: each such crossing is
//! matched against the panel's located points, within the crossing's
//! error (the step across the line) ([`Crossing`]).

use std::sync::atomic::AtomicBool;

use analysis::{
    continue_curve, BifurcationCurve, BifurcationKind, BifurcationPoint, Control, CurveOptions,
    Direction, PeriodicOrbitError,
};
use model::{FuelSlosh, InitialState, Inputs, Params, Variant};

use crate::compute::branches::{continuation_options, same_value, PanelBranches, VariantBranches};
use crate::compute::family::field;
use crate::compute::planes::{PlaneSpec, PLANES};
use crate::csv::Csv;
use crate::error::FigureError;
use crate::settings::curves::Settings;
use crate::text::sig;

/// A crossing of the fixed line by a curve away from its start.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// The first parameter there (linear interpolation across the line).
    pub a: f64,
    /// Its error: the step across the line, in the plane.
    pub error: f64,
    /// The located one-parameter point of the same kind and period within
    /// `error` (its value), if any.
    pub matched: Option<f64>,
}

/// One continued curve.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneCurve {
    /// The located point it starts from.
    pub start: BifurcationPoint<4>,
    /// Its initial direction in the second parameter.
    pub direction: Direction,
    /// The curve.
    pub curve: BifurcationCurve<4>,
    /// Its crossings of the fixed line.
    pub crossings: Vec<Crossing>,
}

/// The curves of one plane.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneCurves {
    /// Which plane.
    pub spec: PlaneSpec,
    /// The value of the second parameter the starts were located at.
    pub fixed: f64,
    /// Every curve, in start order, forward before backward.
    pub curves: Vec<PlaneCurve>,
    /// Starts that failed, with their reason.
    pub failures: Vec<String>,
    /// Located points not continued, with why (kind, period or count).
    pub skipped: Vec<String>,
}

/// The curves of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantCurves {
    /// Which variant.
    pub variant: Variant,
    /// Per plane, in [`PLANES`] order.
    pub planes: Vec<PlaneCurves>,
}

/// `"increasing"` or `"decreasing"` (the second parameter at the start).
pub fn direction_name(d: Direction) -> &'static str {
    match d {
        Direction::Forward => "increasing",
        Direction::Backward => "decreasing",
    }
}

/// The family of the plane `spec`: `p` with its two fields set.
fn family2(
    p: Params,
    variant: Variant,
    spec: &PlaneSpec,
) -> Result<impl Fn(f64, f64) -> FuelSlosh + Copy + Sync, FigureError> {
    let (sx, sy) = (field(spec.x.0)?.set, field(spec.y.0)?.set);
    Ok(move |a: f64, b: f64| {
        let mut inputs = Inputs {
            params: p,
            initial: InitialState::PAPER,
        };
        sx(&mut inputs, a);
        sy(&mut inputs, b);
        FuelSlosh::new(&inputs.params, variant)
    })
}

/// The starts of a panel (module docs) and the texts of those skipped.
fn starts(panel: &PanelBranches, s: &Settings) -> (Vec<BifurcationPoint<4>>, Vec<String>) {
    let mut chosen: Vec<BifurcationPoint<4>> = Vec::new();
    let mut skipped = Vec::new();
    let mut candidates: Vec<&BifurcationPoint<4>> =
        panel.detected.iter().map(|d| &d.point).collect();
    candidates.sort_by_key(|b| b.orbit.period);
    for b in candidates {
        let what = format!("{} of period {} at {}", b.kind, b.orbit.period, b.p);
        let generic = matches!(
            b.kind,
            BifurcationKind::Fold
                | BifurcationKind::PeriodDoubling
                | BifurcationKind::NeimarkSacker
        );
        if !generic {
            skipped.push(format!("{what}: not a generic codimension-one point"));
        } else if b.orbit.period > s.max_period {
            skipped.push(format!("{what}: period above {}", s.max_period));
        } else if chosen
            .iter()
            .any(|c| c.kind == b.kind && c.orbit.period == b.orbit.period && same_value(c.p, b.p))
        {
            // a symmetric twin: the same curve in the plane
        } else if chosen.len() >= s.max_starts {
            skipped.push(format!("{what}: beyond {} starts", s.max_starts));
        } else {
            chosen.push(b.clone());
        }
    }
    (chosen, skipped)
}

/// The crossings of `b = fixed` by `curve` after its first point, matched
/// against `panel`'s located points.
fn crossings(curve: &BifurcationCurve<4>, fixed: f64, panel: &PanelBranches) -> Vec<Crossing> {
    let pts = &curve.points;
    let mut out = Vec::new();
    for w in pts.windows(2).skip(1) {
        let (p, q) = (&w[0], &w[1]);
        let (u, v) = (p.b - fixed, q.b - fixed);
        if u * v > 0.0 || u == 0.0 {
            continue;
        }
        let t = u / (u - v);
        let a = p.a + t * (q.a - p.a);
        let error = (q.a - p.a).hypot(q.b - p.b);
        let matched = panel
            .detected
            .iter()
            .map(|d| &d.point)
            .filter(|d| d.kind == curve.kind && d.orbit.period == curve.period)
            .map(|d| d.p)
            .filter(|x| (x - a).abs() <= error)
            .min_by(|x, y| (x - a).abs().total_cmp(&(y - a).abs()));
        out.push(Crossing { a, error, matched });
    }
    out
}

/// The curves of `variant` over its planes (see the module docs).
///
/// # Errors
/// An invalid parameter field or value, cancellation.
pub fn compute(
    p: Params,
    variant: Variant,
    s: &Settings,
    branches: &VariantBranches,
    cancel: &AtomicBool,
) -> Result<VariantCurves, FigureError> {
    let mut planes = Vec::new();
    for spec in PLANES {
        let Some(panel) = branches.panel(spec.x.0) else {
            continue;
        };
        planes.push(compute_plane(p, variant, s, spec, panel, cancel)?);
    }
    Ok(VariantCurves { variant, planes })
}

/// The curves of one plane `spec` (any two parameter fields and ranges)
/// from the located points of `panel`, the one-parameter branches of
/// `spec.x` at `p` (see the module docs).
///
/// # Errors
/// An invalid parameter field or value, cancellation.
pub fn compute_plane(
    p: Params,
    variant: Variant,
    s: &Settings,
    spec: PlaneSpec,
    panel: &PanelBranches,
    cancel: &AtomicBool,
) -> Result<PlaneCurves, FigureError> {
    let inputs = Inputs {
        params: p,
        initial: InitialState::PAPER,
    };
    let fixed = (field(spec.y.0)?.get)(&inputs);
    let make = family2(p, variant, &spec)?;
    let (chosen, skipped) = starts(panel, s);
    let ctl = Control {
        cancel: Some(cancel),
        on_progress: None,
    };
    let run = |b: &BifurcationPoint<4>,
               dir: Direction|
     -> Result<Result<BifurcationCurve<4>, String>, FigureError> {
        let mut c = continuation_options(&s.branches, (spec.x.1, spec.x.2), dir);
        c.ds = s.ds;
        c.ds_max = s.ds_max;
        c.max_steps = s.max_steps;
        let opts = CurveOptions {
            continuation: c,
            b_min: spec.y.1,
            b_max: spec.y.2,
            max_plane_step: s.max_plane_step,
            ..CurveOptions::default()
        };
        match continue_curve(make, b, fixed, &opts, &ctl) {
            Ok(curve) => Ok(Ok(curve)),
            Err(PeriodicOrbitError::Analysis(e)) => Err(FigureError::from(e)),
            Err(e) => Ok(Err(format!(
                "{} of period {} at {} ({}): {e}",
                b.kind,
                b.orbit.period,
                b.p,
                direction_name(dir)
            ))),
        }
    };
    let mut curves: Vec<PlaneCurve> = Vec::new();
    let mut failures = Vec::new();
    let mut skipped = skipped;
    for b in &chosen {
        // a start another curve already passed through: the same curve
        if let Some(on) = curves.iter().find(|c| {
            c.curve.kind == b.kind
                && c.curve.period == b.orbit.period
                && c.crossings
                    .iter()
                    .any(|x| x.matched.is_some_and(|m| same_value(m, b.p)))
        }) {
            skipped.push(format!(
                "{} of period {} at {}: on the curve from {}",
                b.kind, b.orbit.period, b.p, on.start.p
            ));
            continue;
        }
        let (up, down) = rayon::join(
            || run(b, Direction::Forward),
            || run(b, Direction::Backward),
        );
        for (dir, r) in [(Direction::Forward, up), (Direction::Backward, down)] {
            match r? {
                Ok(mut curve) => {
                    // a codimension-two point another curve of the plane
                    // met already (a fold-flip lies on a fold and a flip
                    // curve; both directions of a closed curve)
                    curve.codim2.retain(|z| {
                        !curves.iter().flat_map(|c| &c.curve.codim2).any(|y| {
                            y.kind == z.kind
                                && (y.a - z.a).hypot(y.b - z.b) <= 1e-4 + y.error + z.error
                        })
                    });
                    // a closed curve was traced whole by its first
                    // direction (not one that came back relabelled: the
                    // other direction is another stretch)
                    let closed = curves.last().is_some_and(|c| {
                        c.start == *b && c.curve.stop == analysis::CurveStop::Closed { shift: 0 }
                    });
                    if !closed {
                        curves.push(PlaneCurve {
                            crossings: crossings(&curve, fixed, panel),
                            start: b.clone(),
                            direction: dir,
                            curve,
                        });
                    }
                }
                Err(why) => failures.push(why),
            }
        }
    }
    Ok(PlaneCurves {
        spec,
        fixed,
        curves,
        failures,
        skipped,
    })
}

/// The CSV of every point of the curves of `planes`: plane, curve, kind,
/// period, direction, both parameters, the critical multiplier, whether
/// the other multipliers are inside the unit circle, neutral saddle.
pub fn points_csv(planes: &[PlaneCurves]) -> String {
    let mut csv = Csv::new(&[
        "plane",
        "curve",
        "kind",
        "period",
        "direction",
        "x",
        "y",
        "critical_re",
        "critical_im",
        "others_stable",
        "neutral_saddle",
    ]);
    for p in planes {
        for (i, c) in p.curves.iter().enumerate() {
            for q in &c.curve.points {
                csv.row_cells(&[
                    p.spec.id.to_string(),
                    i.to_string(),
                    c.curve.kind.name().to_string(),
                    c.curve.period.to_string(),
                    direction_name(c.direction).to_string(),
                    sig(q.a, 8),
                    sig(q.b, 8),
                    sig(q.critical.re, 6),
                    sig(q.critical.im, 6),
                    q.others_stable.to_string(),
                    q.neutral_saddle.to_string(),
                ]);
            }
        }
    }
    csv.into_string()
}

/// The CSV of every codimension-two point of the curves of `planes` with
/// its error bound.
pub fn codim2_csv(planes: &[PlaneCurves]) -> String {
    let mut csv = Csv::new(&["plane", "curve", "kind", "x", "y", "error"]);
    for p in planes {
        for (i, c) in p.curves.iter().enumerate() {
            for z in &c.curve.codim2 {
                csv.row_cells(&[
                    p.spec.id.to_string(),
                    i.to_string(),
                    z.kind.name().to_string(),
                    sig(z.a, 6),
                    sig(z.b, 6),
                    sig(z.error, 1),
                ]);
            }
        }
    }
    csv.into_string()
}
