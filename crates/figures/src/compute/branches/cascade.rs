//! Following a period-doubling cascade from a doubling of a period-1
//! branch ([`analysis::period_doubling_cascade_from`]): at every doubling
//! the daughter branch is accepted only if it collapses onto its parent
//! with the square-root law ([`analysis::switch_branch`]), so the cascade
//! chains only branches verifiably born from each other, up to the
//! settings' longest period, with the Feigenbaum ratios of its doubling
//! values.

use analysis::{
    period_doubling_cascade_from, BifurcationPoint, Branch, CascadeOptions, CascadeStop, Control,
    Direction, PeriodicOrbitError,
};
use model::FuelSlosh;

use super::continuation::{continuation_options, curve_of, stop_text};
use super::{Birth, CascadeRun, Curve, Origin};
use crate::error::FigureError;
use crate::settings::branches::Settings;

/// The direction `branch` went on in past `pd` (the sign of the parameter
/// step between the two consecutive points nearest to it).
pub(super) fn heading_at(branch: &Branch<4>, pd: &BifurcationPoint<4>) -> Direction {
    let pts = &branch.points;
    let d = |i: usize| {
        let x = pts[i].orbit.x();
        let y = pd.orbit.x();
        (pts[i].p - pd.p).powi(2) + x.iter().zip(&y).map(|(a, b)| (a - b).powi(2)).sum::<f64>()
    };
    let pair = (1..pts.len()).min_by(|&a, &b| (d(a - 1) + d(a)).total_cmp(&(d(b - 1) + d(b))));
    match pair {
        Some(i) if pts[i].p < pts[i - 1].p => Direction::Backward,
        _ => Direction::Forward,
    }
}

/// A followed cascade before its branches join the panel's curves.
pub(super) struct Followed {
    run: CascadeRun,
    /// The doubled branches in order, with (doubling value, collapse
    /// exponent) of their birth.
    branches: Vec<(Curve, f64, f64)>,
}

/// The cascade from the period doubling `pd` of a period-1 curve heading
/// `heading` past it, of the family `make` over `range`, as cascade
/// `index` (see [`join`]). A daughter not found or not born at the
/// doubling ends the run with the reason. Independent of every other
/// cascade, so cascades run in parallel.
///
/// # Errors
/// Analysis errors (cancellation among them).
#[allow(clippy::too_many_arguments)]
pub(super) fn follow(
    make: impl Fn(f64) -> FuelSlosh + Copy + Sync,
    pd: &BifurcationPoint<4>,
    heading: Direction,
    s: &Settings,
    range: (f64, f64),
    index: usize,
    ctl: &Control<'_>,
) -> Result<Followed, FigureError> {
    let opts = CascadeOptions {
        continuation: continuation_options(s, range, heading),
        max_period: s.max_period.max(4),
        switch_dp: 1e-3,
    };
    let cas = match period_doubling_cascade_from(make, pd, heading, &opts, ctl) {
        Ok(c) => c,
        Err(PeriodicOrbitError::Analysis(e)) => return Err(e.into()),
        Err(e) => {
            return Ok(Followed {
                run: CascadeRun {
                    doublings: vec![(1, pd.p)],
                    feigenbaum: Vec::new(),
                    stop: format!("the cascade could not be started: {e}"),
                    supercritical: vec![],
                    points: vec![pd.clone()],
                    collapse_exponents: Vec::new(),
                },
                branches: Vec::new(),
            })
        }
    };
    let d: Vec<(usize, f64)> = cas
        .doublings
        .iter()
        .map(|b| (b.orbit.period, b.p))
        .collect();
    // a doubled orbit is stable right after its birth: its branch's first point
    let mut supercritical: Vec<bool> = cas
        .branches
        .iter()
        .map(|br| br.points.first().is_some_and(|pt| pt.orbit.stable))
        .collect();
    supercritical.truncate(d.len());
    let stop = match &cas.stop {
        CascadeStop::MaxPeriod => format!(
            "followed to period {} (the settings' bound)",
            opts.max_period
        ),
        CascadeStop::NoDoubling { period } => {
            let why = cas
                .branches
                .last()
                .map_or(String::new(), |b| stop_text(&b.stop));
            format!("the period-{period} branch ended without doubling ({why})")
        }
        CascadeStop::SwitchFailed { period, error } => format!(
            "no period-{} branch born at the doubling of period {period}: {error}",
            2 * period
        ),
    };
    let branches = cas
        .branches
        .into_iter()
        .enumerate()
        .map(|(i, br)| {
            (
                curve_of(&make, Origin::Cascade { cascade: index }, br),
                cas.doublings[i].p,
                cas.collapses[i].exponent,
            )
        })
        .collect();
    Ok(Followed {
        run: CascadeRun {
            doublings: d,
            feigenbaum: cas.feigenbaum,
            stop,
            supercritical,
            points: cas.doublings,
            collapse_exponents: cas.collapses.iter().map(|c| c.exponent).collect(),
        },
        branches,
    })
}

/// Push the branches of `f` to `curves`, each born of the one before and
/// the first of the period-1 curve `parent`, and give back the cascade.
pub(super) fn join(f: Followed, parent: usize, curves: &mut Vec<Curve>) -> CascadeRun {
    let mut parent = parent;
    for (mut c, at, exponent) in f.branches {
        c.born = Some(Birth {
            parent,
            at,
            exponent,
        });
        parent = curves.len();
        curves.push(c);
    }
    f.run
}
