//! The parameter at which the unstable manifold of a saddle first crosses:
//! the homoclinic (or heteroclinic) tangency, located by bisection.
//!
//! # Method
//! 1. **Scan.** The saddle is continued along the increasing values `scan`
//!    ([`continue_saddle`]); at each, the branch of its unstable manifold on
//!    the side of `toward` is grown and checked for a crossing
//!    ([`unstable_branch`], stopping at the first crossing). The first
//!    value that crosses and the value before it bracket the tangency.
//! 2. **Bisection.** At the bracket's midpoint the saddle is found by
//!    multiple shooting from the saddle at the bracket's lower end and its branch
//!    checked; the half that keeps "no crossing" below and "crossing"
//!    above is kept, until the bracket is narrower than `tol`.
//!
//! The result has three errors of its own, which the caller measures by
//! rerunning with each doubled: the bisection's (half the bracket), the
//! *resolution* (a crossing that needs more periods `M`, or more points on
//! the fundamental domain, to show: the tangency converges from above in
//! both) and the *discretisation* (the RK4 step of the map).

use crate::base::control::Control;
use crate::base::error::{AnalysisError, require_positive};
use crate::manifolds::saddle::{Saddle, SaddleOptions, continue_saddle, saddle_orbit};
use crate::manifolds::unstable_manifold::{Crossing, ManifoldOptions, unstable_branch};
use crate::system::traits::Jacobian;

/// Options of [`locate_tangency`].
///
/// # Options
/// * `manifold` — the branch ([`ManifoldOptions`]); its `strobe` is the
///   saddle's Newton map too. Default [`ManifoldOptions::default`].
/// * `tol` — the bisection stops when the bracket is narrower. Default
///   `1e-4`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangencyOptions {
    /// The branch.
    pub manifold: ManifoldOptions,
    /// Bracket width at which the bisection stops.
    pub tol: f64,
}

impl Default for TangencyOptions {
    fn default() -> Self {
        Self {
            manifold: ManifoldOptions::default(),
            tol: 1e-4,
        }
    }
}

/// A located tangency.
#[derive(Debug, Clone, PartialEq)]
pub struct Tangency<const N: usize> {
    /// The final bracket: no crossing at its lower end, a crossing at its
    /// upper end.
    pub bracket: (f64, f64),
    /// Its midpoint, the tangency's estimate (error: half the bracket,
    /// plus the resolution and discretisation errors the module docs name).
    pub p: f64,
    /// Branches grown: the scan's and the bisection's.
    pub evaluations: usize,
    /// The crossing at the bracket's upper end.
    pub crossing: Crossing,
    /// The saddle at the bracket's lower end.
    pub saddle: Saddle<N>,
    /// The saddle at the bracket's upper end.
    pub saddle_above: Saddle<N>,
}

/// Whether the branch crosses at each end of `t`'s bracket under other
/// options `opts` (more periods, more points, a finer step: the saddles
/// are found again on the new map, from the old ones): `(false, true)`
/// when the bracket holds, so the tangency is the same within it.
///
/// # Errors
/// As [`locate_tangency`].
pub fn crosses_at_ends<S: Jacobian<N> + Sync, const N: usize>(
    sys_of: impl Fn(f64) -> S,
    t: &Tangency<N>,
    toward: &[f64; N],
    crossed: &(dyn Fn(&[f64; N]) -> bool + Sync),
    opts: &TangencyOptions,
    ctl: &Control<'_>,
) -> Result<(bool, bool), AnalysisError> {
    opts.manifold.validate()?;
    let saddle_opts = SaddleOptions {
        strobe: opts.manifold.strobe,
        ..SaddleOptions::default()
    };
    let at = |s: &Saddle<N>| -> Result<bool, AnalysisError> {
        let sys = sys_of(s.p);
        let s = saddle_orbit(&sys, s.p, &s.points, &saddle_opts)?;
        Ok(
            unstable_branch(&sys, &s, toward, crossed, &opts.manifold, true, ctl)?
                .crossing
                .is_some(),
        )
    };
    Ok((at(&t.saddle)?, at(&t.saddle_above)?))
}

/// Locate the first crossing of the branch of `sys_of(p)`'s period-1
/// saddle (Newton from `guess` at `scan[0]`) on the side of `toward`, as
/// the [module docs](self) say; `crossed` is the predicate of
/// [`unstable_branch`].
///
/// # Errors
/// [`AnalysisError::InvalidOption`] naming `scan` when it has fewer than
/// two values, is not increasing, already crosses at its first value, or
/// never crosses (with where the saddle was lost, if it was); naming `tol`
/// when it is not positive; the branch's errors;
/// [`AnalysisError::Cancelled`].
#[allow(clippy::too_many_arguments)] // a problem, its scan, its side and its test
pub fn locate_tangency<S: Jacobian<N> + Sync, const N: usize>(
    sys_of: impl Fn(f64) -> S,
    scan: &[f64],
    guess: [f64; N],
    toward: &[f64; N],
    crossed: &(dyn Fn(&[f64; N]) -> bool + Sync),
    opts: &TangencyOptions,
    ctl: &Control<'_>,
) -> Result<Tangency<N>, AnalysisError> {
    require_positive("tol", opts.tol)?;
    opts.manifold.validate()?;
    if scan.len() < 2
        || scan
            .windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(AnalysisError::invalid(
            "scan",
            format!("{} values", scan.len()),
            "at least two values, increasing",
        ));
    }
    let orbit_opts = SaddleOptions {
        strobe: opts.manifold.strobe,
        ..SaddleOptions::default()
    };
    let (saddles, lost) = continue_saddle(&sys_of, scan, guess, &orbit_opts);
    let mut evaluations = 0;
    let mut crosses = |s: &Saddle<N>| -> Result<Option<Crossing>, AnalysisError> {
        ctl.check()?;
        evaluations += 1;
        Ok(unstable_branch(&sys_of(s.p), s, toward, crossed, &opts.manifold, true, ctl)?.crossing)
    };
    let mut below: Option<Saddle<N>> = None;
    let mut above: Option<(Saddle<N>, Crossing)> = None;
    for s in saddles {
        match crosses(&s)? {
            Some(c) => {
                above = Some((s, c));
                break;
            }
            None => below = Some(s),
        }
    }
    let (Some(mut lo), Some((mut hi, mut crossing))) = (below.clone(), above.clone()) else {
        return Err(match (below, above) {
            (None, Some(_)) => AnalysisError::invalid(
                "scan",
                scan[0],
                "a first value below the tangency (its branch already crosses)",
            ),
            _ => AnalysisError::invalid(
                "scan",
                lost.map_or(format!("up to {}", scan[scan.len() - 1]), |why| {
                    format!("saddle lost {why}")
                }),
                "a value past the tangency (no branch crossed)",
            ),
        });
    };
    while hi.p - lo.p > opts.tol {
        let mid = 0.5 * (lo.p + hi.p);
        let s = saddle_orbit(&sys_of(mid), mid, &lo.points, &orbit_opts)?;
        match crosses(&s)? {
            Some(c) => {
                hi = s;
                crossing = c;
            }
            None => lo = s,
        }
    }
    Ok(Tangency {
        bracket: (lo.p, hi.p),
        p: 0.5 * (lo.p + hi.p),
        evaluations,
        crossing,
        saddle: lo,
        saddle_above: hi,
    })
}
