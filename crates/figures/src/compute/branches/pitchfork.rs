//! The two branches born at a branch point of a period-1 branch (a
//! multiplier through `+1` where the branch does not turn: in the
//! symmetric variants the symmetry-breaking pitchfork of the symmetric
//! orbit), each found by the checked switch
//! ([`analysis::switch_branch_pair`]: it must collapse onto the parent with
//! the square-root law) and continued away from the point over the panel's
//! range.

use analysis::{
    continue_orbit_with, switch_branch_pair, BifurcationPoint, Control, Direction,
    PeriodicOrbitError, SwitchError,
};
use model::FuelSlosh;

use super::continuation::{continuation_options, curve_of, to_figure_error};
use super::{Birth, Curve, Origin};
use crate::error::FigureError;
use crate::settings::branches::Settings;

/// Push the new branches born at the branch point `bp` of curve `parent`
/// to `curves`; returns why a side gave none (one text per side).
///
/// # Errors
/// Analysis errors (cancellation among them).
pub(super) fn follow(
    make: impl Fn(f64) -> FuelSlosh + Copy + Sync,
    bp: &BifurcationPoint<4>,
    parent: usize,
    s: &Settings,
    range: (f64, f64),
    curves: &mut Vec<Curve>,
    ctl: &Control<'_>,
) -> Result<Vec<String>, FigureError> {
    let base = continuation_options(s, range, Direction::Forward);
    let dp = 1e-3 * bp.p.abs().max(1.0);
    let mut failures = Vec::new();
    let mut found: Vec<[f64; 4]> = Vec::new();
    for side in switch_branch_pair(make, bp, dp, &base) {
        let sw = match side {
            Ok(sw) => sw,
            Err(SwitchError::Analysis(e)) => return Err(e.into()),
            Err(e) => {
                failures.push(e.to_string());
                continue;
            }
        };
        // the two sides may meet one branch
        let x = sw.orbit.x();
        if found.iter().any(|y| {
            x.iter()
                .zip(y)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
                <= 1e-6 * (1.0 + x.iter().map(|a| a * a).sum::<f64>().sqrt())
        }) {
            continue;
        }
        found.push(x);
        let dir = if sw.p >= bp.p {
            Direction::Forward
        } else {
            Direction::Backward
        };
        let mut c = continuation_options(s, range, dir);
        c.orbit.period = bp.orbit.period;
        let p0 = sw.p.clamp(range.0, range.1);
        let branch = match continue_orbit_with(make, p0, x, &c, ctl) {
            Ok(b) => b,
            Err(PeriodicOrbitError::Analysis(e)) if e.is_cancelled() => {
                return Err(to_figure_error(PeriodicOrbitError::Analysis(e)))
            }
            Err(e) => {
                failures.push(format!("the new branch could not be continued: {e}"));
                continue;
            }
        };
        let mut curve = curve_of(&make, Origin::BranchPoint { value: bp.p }, branch);
        curve.born = Some(Birth {
            parent,
            at: bp.p,
            exponent: sw.collapse.exponent,
        });
        curves.push(curve);
    }
    Ok(failures)
}
