//! Following a period-doubling cascade from a doubling of a period-1
//! branch: the doubled orbit next to the doubling
//! ([`analysis::switch_at_period_doubling`]), then the cascade
//! ([`analysis::period_doubling_cascade_with`]) up to the settings' longest
//! period, with the Feigenbaum ratios of its doubling values.

use analysis::{
    period_doubling_cascade_with, switch_at_period_doubling, BifurcationPoint, CascadeOptions,
    CascadeStop, Control, Direction, PeriodicOrbitError,
};
use model::FuelSlosh;

use super::continuation::{continuation_options, curve_of, stop_text};
use super::{CascadeRun, Curve, Origin};
use crate::error::FigureError;
use crate::settings::branches::Settings;

/// The cascade from the period doubling `pd` of a period-1 branch of the
/// family `make` over `range`; its branches are pushed to `curves` with the
/// origin of cascade `index`. A doubled orbit not found, or a period-2
/// branch that cannot be started, ends the run with the reason.
///
/// # Errors
/// Analysis errors (cancellation among them).
pub(super) fn follow(
    make: impl Fn(f64) -> FuelSlosh + Copy + Sync,
    pd: &BifurcationPoint<4>,
    s: &Settings,
    range: (f64, f64),
    index: usize,
    curves: &mut Vec<Curve>,
    ctl: &Control<'_>,
) -> Result<CascadeRun, FigureError> {
    let base = continuation_options(s, range, Direction::Forward);
    let dp = 1e-3 * pd.p.abs().max(1.0);
    Ok(match switch_at_period_doubling(make, pd, dp, &base) {
        Err(PeriodicOrbitError::Analysis(e)) => return Err(e.into()),
        Err(e) => CascadeRun {
            doublings: vec![(1, pd.p)],
            feigenbaum: Vec::new(),
            stop: format!("no period-2 orbit found next to the doubling: {e}"),
            supercritical: vec![],
            points: vec![pd.clone()],
        },
        Ok((p1, o2)) => {
            let mut cont = continuation_options(
                s,
                range,
                if p1 >= pd.p {
                    Direction::Forward
                } else {
                    Direction::Backward
                },
            );
            cont.orbit.period = 2;
            let opts = CascadeOptions {
                continuation: cont,
                max_period: s.max_period.max(4),
                switch_dp: 1e-3,
            };
            let first_stable = o2.stable;
            match period_doubling_cascade_with(make, p1, o2.x(), &opts, ctl) {
                Err(PeriodicOrbitError::Analysis(e)) => return Err(e.into()),
                Err(e) => CascadeRun {
                    doublings: vec![(1, pd.p)],
                    feigenbaum: Vec::new(),
                    stop: format!("the period-2 branch could not be started: {e}"),
                    supercritical: vec![first_stable],
                    points: vec![pd.clone()],
                },
                Ok(cas) => {
                    let mut d = vec![(1, pd.p)];
                    d.extend(cas.doublings.iter().map(|b| (b.orbit.period, b.p)));
                    let mut points = vec![pd.clone()];
                    points.extend(cas.doublings.iter().cloned());
                    let mut supercritical = vec![first_stable];
                    // a doubled orbit is stable right after its birth:
                    // the next branch's first point
                    for br in cas.branches.iter().skip(1) {
                        supercritical.push(br.points.first().is_some_and(|pt| pt.orbit.stable));
                    }
                    supercritical.truncate(d.len());
                    let feigenbaum = d
                        .windows(3)
                        .map(|w| (w[1].1 - w[0].1) / (w[2].1 - w[1].1))
                        .collect();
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
                            "no period-{} orbit found next to the doubling of period {period}: {error}",
                            2 * period
                        ),
                    };
                    for br in cas.branches {
                        curves.push(curve_of(&make, Origin::Cascade { cascade: index }, br));
                    }
                    CascadeRun {
                        doublings: d,
                        feigenbaum,
                        stop,
                        supercritical,
                        points,
                    }
                }
            }
        }
    })
}
