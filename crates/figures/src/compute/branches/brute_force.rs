//! The independent check of a located period doubling where a stable orbit
//! loses stability: a brute-force certified orbit diagram on a fine grid
//! around it, walked from the parent's stable side with each value started
//! from the previous value's end state (so it follows the attractor), must
//! change its certified period from `k` to `2k` (undecided values between
//! allowed: near the doubling a multiplier near `−1` makes the transient
//! slow) across the located value, within one fine step. An undecided fine
//! value goes on with its window doubled, up to [`MAX_RECORD_FACTOR`] times
//! Figure 8's.

use analysis::{
    certified_orbit_diagram, linspace, BifurcationPoint, CertifiedClass, CertifiedDiagramOptions,
    CertifyOptions, Control, StartPolicy,
};
use model::FuelSlosh;

use crate::error::FigureError;
use crate::settings::branches::Settings;
use crate::settings::fig8::classify;

/// Values of the fine sweep around a doubling.
pub const FINE_VALUES: usize = 21;

/// The longest window of a fine value, in Figure 8's windows: an undecided
/// value goes on with its window doubled up to this many times Figure 8's
/// (near the doubling a multiplier near `−1` makes λ1 small, and a window
/// `T` resolves only `|λ1| > c / T`).
pub const MAX_RECORD_FACTOR: f64 = 16.0;

/// What the fine sweep says of one located doubling.
#[derive(Debug, Clone, PartialEq)]
pub struct DoublingCheck {
    /// The located value `p*`.
    pub value: f64,
    /// The period that doubles.
    pub period: usize,
    /// The fine sweep's step (`FINE_VALUES` values over `p* ± w`, `w` the
    /// length of the parent's stable stretch next to `p*`, at most two
    /// Figure 8 grid steps).
    pub fine_step: f64,
    /// The last fine value certified period `k` and the first certified
    /// `2k` after it (only undecided values between), walking from the
    /// stable side; `None` if the sweep shows no such change.
    pub bracket: Option<(f64, f64)>,
    /// The fine values in the order walked, and the certified period (or
    /// the class name) at each.
    pub labels: Vec<String>,
    /// The values walked, in order.
    pub values: Vec<f64>,
    /// `p*` lies within one fine step of the bracket.
    pub agrees: bool,
}

impl DoublingCheck {
    /// Why the sweep shows no change `k → 2k`, in words (`None` when it
    /// does): what it certifies past its last value of period `k` (another
    /// class or period: the doubled orbit is not what the walk is attracted
    /// to, e.g. a subcritical doubling or a crisis), only undecided values,
    /// or no value of period `k` at all.
    pub fn why_unresolved(&self) -> Option<String> {
        if self.bracket.is_some() {
            return None;
        }
        let k = self.period.to_string();
        let Some(last) = self.labels.iter().rposition(|l| *l == k) else {
            return Some(format!("no fine value is certified period {k}"));
        };
        if last + 1 == self.labels.len() {
            // the values of period k come last: the walk ran into them
            let before = self.labels[..last]
                .iter()
                .rev()
                .find(|l| l.as_str() != "undecided" && **l != k)
                .map_or("undecided", String::as_str);
            return Some(format!(
                "the walk ends on its values of period {k}; before them the sweep is {before}"
            ));
        }
        let past = self.labels[last + 1..]
            .iter()
            .find(|l| l.as_str() != "undecided");
        Some(match past {
            Some(l) if l.parse::<usize>().is_ok() => format!(
                "past its last value of period {k} the sweep is certified period {l}, not {}",
                2 * self.period
            ),
            Some(l) => format!("past its last value of period {k} the sweep is {l}"),
            None => format!(
                "past its last value of period {k} every value is undecided, with windows up to {MAX_RECORD_FACTOR} times Figure 8's"
            ),
        })
    }
}

/// The fine sweep around `pd` (a doubling of a stable period-`k` orbit of
/// the family `make`), every value run fresh from the parent orbit's
/// section point with Figure 8's classification and certified.
///
/// # Errors
/// Cancellation, or an invalid value.
pub(super) fn check_doubling(
    make: impl Fn(f64) -> FuelSlosh + Sync,
    pd: &BifurcationPoint<4>,
    parent: &analysis::Branch<4>,
    grid_step: f64,
    range: (f64, f64),
    s: &Settings,
    ctl: &Control<'_>,
) -> Result<DoublingCheck, FigureError> {
    let k = pd.orbit.period;
    // the parent's stable stretch next to p* (the branch's stable points
    // on one side, contiguous along the branch, within two grid steps):
    // the walk starts at its far end
    let pts = &parent.points;
    let near = (0..pts.len())
        .filter(|&i| pts[i].orbit.stable && pts[i].p != pd.p)
        .min_by(|&a, &b| (pts[a].p - pd.p).abs().total_cmp(&(pts[b].p - pd.p).abs()))
        .filter(|&i| (pts[i].p - pd.p).abs() <= 2.0 * grid_step);
    let (w, side, x0) = match near {
        Some(i) => {
            let side = (pts[i].p - pd.p).signum();
            let away = |j: usize| (pts[j].p - pd.p) * side;
            let step: isize = if i + 1 < pts.len() && away(i + 1) > away(i) {
                1
            } else {
                -1
            };
            let mut far = i;
            let mut j = i as isize + step;
            while j >= 0 && (j as usize) < pts.len() {
                let q = &pts[j as usize];
                if !q.orbit.stable || (q.p - pd.p).abs() > 2.0 * grid_step {
                    break;
                }
                far = j as usize;
                j += step;
            }
            ((pts[far].p - pd.p).abs(), side, pts[far].orbit.x())
        }
        None => (2.0 * grid_step, -1.0, pd.orbit.x()),
    };
    let start = (pd.p + side * w).clamp(range.0, range.1);
    let end = (pd.p - side * w).clamp(range.0, range.1);
    let fine_step = (end - start).abs() / (FINE_VALUES - 1) as f64;
    let opts = CertifiedDiagramOptions {
        certify: CertifyOptions {
            classify: classify(&s.diagram),
            max_record: Some(MAX_RECORD_FACTOR * s.diagram.record),
            ..CertifyOptions::default()
        },
        // the diagram takes ascending values and walks them in its direction
        start: StartPolicy::Continuation(if end >= start {
            analysis::Direction::Forward
        } else {
            analysis::Direction::Backward
        }),
        continued_transient: Some(s.diagram.continued_transient),
    };
    let mut sorted = linspace(start, end, FINE_VALUES);
    sorted.sort_by(f64::total_cmp);
    let runs = certified_orbit_diagram(&sorted, make, 0.0, x0, &opts, ctl)?;
    // (value, certified period) in walking order
    let mut walk: Vec<(f64, Option<usize>, &str)> = sorted
        .iter()
        .zip(&runs)
        .map(|(&v, r)| match r.class {
            CertifiedClass::Periodic(f) => (v, Some(f.period), ""),
            c => (v, None, c.name()),
        })
        .collect();
    if end < start {
        walk.reverse();
    }
    let labels = walk
        .iter()
        .map(|(_, p, name)| p.map_or_else(|| name.to_string(), |p| p.to_string()))
        .collect();
    let mut bracket = None;
    let mut last_k: Option<f64> = None;
    for &(v, p, _) in &walk {
        match p {
            Some(p) if p == k => last_k = Some(v),
            Some(p) if p == 2 * k => {
                if let Some(a) = last_k {
                    bracket = Some((a, v));
                    break;
                }
            }
            Some(_) => last_k = None,
            None => {}
        }
    }
    let agrees = bracket.is_some_and(|(a, b)| {
        let (lo, hi) = (a.min(b), a.max(b));
        pd.p >= lo - fine_step && pd.p <= hi + fine_step
    });
    Ok(DoublingCheck {
        value: pd.p,
        period: k,
        fine_step,
        bracket,
        labels,
        values: walk.iter().map(|w| w.0).collect(),
        agrees,
    })
}
