//! Branch switching that can be checked: the new branch born at a period
//! doubling (period `2k`) or at a branch point of real multiplier `+1`
//! without a fold (period `k`, a pitchfork of a symmetric system), found
//! from the parent orbit displaced along the critical eigenvector, and
//! accepted only if it collapses onto the parent as the parameter returns
//! to the bifurcation.
//!
//! # Method
//! At a flip of the period-`k` orbit `x*_0 … x*_{k−1}` at `p*` with `M v =
//! −v` (`M` the monodromy), the period-`2k` orbit is born with amplitude
//! `a = O(√|p − p*|)` along the eigenvector carried around the orbit,
//! `v_0 = v`, `v_{j+1} = A_j v_j` (`A_j` the one-period matrices), so
//! `v_{j+k} = −v_j`; at a pitchfork (`M v = v`) the two new period-`k`
//! orbits leave the same way with `v_{j+k} = v_j` (Kuznetsov, *Elements
//! of Applied Bifurcation Theory*, §4.4, §7.4 and §10.3; Seydel,
//! *Practical Bifurcation and Stability Analysis*, §5.6). From the
//! predictor `X_j = x*_{j mod k} + ε v_j` at `p*` the bordered corrector of
//! the continuation solves the new orbit's shooting equations with the
//! amplitude along `(v_j)` fixed and the parameter free (Keller 1977), so
//! it lands on the new branch at `p − p* = O(ε²)`, whichever side it lies
//! on; both signs of `ε` are tried, for `ε = (1 + |x*|)·(10⁻², 3·10⁻³,
//! 10⁻³, 3·10⁻⁴)` in turn.
//!
//! **The check.** A converged orbit is accepted only if it is genuinely
//! new (its amplitude `a` — half the distance between `x_0` and `x_k` for
//! a doubling, the distance of `x_0` from `x*_0` for a pitchfork — exceeds
//! `10⁻⁶ (1 + |x|)`) and the same correction at `ε / 2` gives an orbit on
//! the same side of `p*` with the square-root law: the exponent
//! `ln(a(ε) / a(ε/2)) / ln(|p(ε) − p*| / |p(ε/2) − p*|)` within
//! [`COLLAPSE_TOL`] of `1/2`. Another family's orbit that a Newton run
//! happens to reach does not collapse onto the parent, and is rejected. If
//! no free-parameter correction is accepted, Newton at fixed `p* ± dp` from
//! the same guesses is tried, checked the same way against a second run at
//! `p* ± dp / 4` from the guess halved towards the parent.

use crate::base::error::{AnalysisError, require_positive};
use crate::base::sweep::Direction;
use crate::base::vector::{mat_vec, norm_sq};
use crate::periodic::bifurcation_points::{BifurcationKind, BifurcationPoint};
use crate::periodic::continuation::corrector::{Fail, Problem};
use crate::periodic::continuation::options::ContinuationOptions;
use crate::periodic::periodic_orbit::{PeriodicOrbit, PeriodicOrbitError, sub};
use crate::periodic::shooting::{newton_points, shoot};
use crate::periodic::strobe::StrobeGrid;
use crate::periodic::winding::shift_for;
use crate::system::traits::Jacobian;

/// How far the collapse exponent may be from `1/2`.
pub const COLLAPSE_TOL: f64 = 0.1;

/// The evidence that a new orbit is born at the bifurcation: two orbits of
/// the new branch and their amplitudes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collapse {
    /// `(|p − p*|, a)` of the orbit found and of the check orbit nearer the
    /// bifurcation.
    pub samples: [(f64, f64); 2],
    /// `ln(a₁ / a₂) / ln(d₁ / d₂)`: `1/2` for a branch born at the point.
    pub exponent: f64,
}

/// The orbit of the new branch next to a bifurcation, with its check.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchedOrbit<const N: usize> {
    /// The parameter of the orbit.
    pub p: f64,
    /// The orbit (period `2k` at a doubling, `k` at a branch point).
    pub orbit: PeriodicOrbit<N>,
    /// The check that it collapses onto the parent.
    pub collapse: Collapse,
}

/// Why no new branch was accepted.
#[derive(Debug, Clone, PartialEq)]
pub enum SwitchError<const N: usize> {
    /// Bad options, a point that cannot be switched at, cancellation.
    Analysis(AnalysisError),
    /// Every correction failed; the last failure.
    NotFound(PeriodicOrbitError<N>),
    /// Orbits were found but none collapses onto the parent: the exponent
    /// nearest `1/2` (NaN if none could be measured) at the parameter of
    /// its orbit.
    NotBorn {
        /// The best exponent.
        exponent: f64,
        /// The parameter of the orbit it belongs to.
        p: f64,
    },
}

impl<const N: usize> std::fmt::Display for SwitchError<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Analysis(e) => write!(f, "{e}"),
            Self::NotFound(e) => write!(f, "no new orbit found: {e}"),
            Self::NotBorn { exponent, p } if exponent.is_finite() => write!(
                f,
                "the orbit found at {p:.6} does not collapse onto the parent \
                 (amplitude exponent {exponent:.2}, expected 0.5)"
            ),
            Self::NotBorn { p, .. } => write!(
                f,
                "the orbit found at {p:.6} does not collapse onto the parent"
            ),
        }
    }
}

impl<const N: usize> std::error::Error for SwitchError<N> {}

impl<const N: usize> From<AnalysisError> for SwitchError<N> {
    fn from(e: AnalysisError) -> Self {
        Self::Analysis(e)
    }
}

/// The new period and whether `v` changes sign after `k` periods.
fn new_branch<const N: usize>(
    bif: &BifurcationPoint<N>,
) -> Result<(usize, f64, [f64; N]), AnalysisError> {
    let k = bif.orbit.period;
    match (bif.kind, bif.eigenvector) {
        (BifurcationKind::PeriodDoubling, Some(v)) => Ok((2 * k, -1.0, v)),
        (BifurcationKind::BranchPoint | BifurcationKind::Pitchfork, Some(v)) => Ok((k, 1.0, v)),
        _ => Err(AnalysisError::invalid(
            "bifurcation",
            bif.kind,
            "a period doubling or a branch point with its eigenvector",
        )),
    }
}

/// Switch onto the branch born at `bif` (a period doubling or a branch
/// point; see the module docs): the first checked orbit within `max_dp`
/// of `bif.p`. `opts` gives the map, the shooting and the tolerances
/// (`opts.orbit`, whose `period` and `winding` are replaced by those of
/// the new branch: a doubled running orbit winds twice) and, through `direction`,
/// the side tried first by the fixed-parameter fallback.
///
/// # Errors
/// [`SwitchError::Analysis`] for bad options, a `max_dp` that is not
/// finite and positive, or a point without an eigenvector;
/// [`SwitchError::NotBorn`] if orbits were found but none passed the
/// check; [`SwitchError::NotFound`] with the last failure otherwise.
pub fn switch_branch<F, S, const N: usize>(
    make: F,
    bif: &BifurcationPoint<N>,
    max_dp: f64,
    opts: &ContinuationOptions,
) -> Result<SwitchedOrbit<N>, SwitchError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    switch_signed(make, bif, max_dp, opts, &[1.0, -1.0])
}

/// Both new branches of a branch point: the switch of [`switch_branch`]
/// with the displacement `+ε v` and, separately, `−ε v` (at a
/// symmetry-breaking pitchfork the two asymmetric orbits, mirror images;
/// the same orbit twice where the two sides meet one branch).
///
/// # Errors
/// Per side, as [`switch_branch`].
pub fn switch_branch_pair<F, S, const N: usize>(
    make: F,
    bif: &BifurcationPoint<N>,
    max_dp: f64,
    opts: &ContinuationOptions,
) -> [Result<SwitchedOrbit<N>, SwitchError<N>>; 2]
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    [
        switch_signed(&make, bif, max_dp, opts, &[1.0]),
        switch_signed(&make, bif, max_dp, opts, &[-1.0]),
    ]
}

fn switch_signed<F, S, const N: usize>(
    make: F,
    bif: &BifurcationPoint<N>,
    max_dp: f64,
    opts: &ContinuationOptions,
    signs: &[f64],
) -> Result<SwitchedOrbit<N>, SwitchError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    opts.validate()?;
    require_positive("dp", max_dp)?;
    let (period, flip, v) = new_branch(bif)?;
    let k = bif.orbit.period;
    let mut o = *opts;
    o.orbit.period = period;
    // a doubled running orbit goes round twice
    o.orbit.winding = bif.orbit.winding.times(if flip < 0.0 { 2 } else { 1 });
    o.corrector_max_iter *= 2;
    let pb = Problem {
        make: &make,
        opts: &o,
    };
    let p_star = bif.p;
    let parent = &bif.orbit.points;
    let scale = 1.0 + norm_sq(&parent[0]).sqrt();
    // the eigenvector carried around the parent orbit, `period` of them
    let sys = make(p_star);
    let grid = StrobeGrid::new(&sys, &o.orbit.strobe)?;
    // the parent's shift: the lift of its section point `j` is
    // `x*_{j mod k} + ⌊j / k⌋ s`
    let s = shift_for(&sys, &bif.orbit.winding)?;
    let lift = |j: usize, i: usize| parent[j % k][i] + (j / k) as f64 * s[i];
    let shot = shoot(&sys, &grid, parent, 1)
        .map_err(|e| SwitchError::NotFound(Fail::Escaped(e).into_error(parent[0], 0)))?;
    let mut vs = vec![v];
    for j in 1..period {
        let prev = vs[j - 1];
        let next = if j % k == 0 {
            // once round the orbit: exactly ±v
            std::array::from_fn(|i| flip * vs[j - k][i])
        } else {
            mat_vec(&shot.segments[(j - 1) % k], &prev)
        };
        vs.push(next);
    }
    let amplitude = |orbit: &PeriodicOrbit<N>| -> f64 {
        if flip < 0.0 {
            let once_round: [f64; N] = std::array::from_fn(|i| orbit.points[0][i] + s[i]);
            0.5 * norm_sq(&sub(&once_round, &orbit.points[k])).sqrt()
        } else {
            norm_sq(&sub(&orbit.points[0], &parent[0])).sqrt()
        }
    };
    let genuine = |orbit: &PeriodicOrbit<N>| amplitude(orbit) > 1e-6 * scale;
    let n_pts = o.orbit.shooting.points(period);
    let guess = |eps: f64| -> Vec<[f64; N]> {
        (0..n_pts)
            .map(|j| std::array::from_fn(|i| lift(j, i) + eps * vs[j][i]))
            .collect()
    };
    let mut tau: Vec<f64> = vs[..n_pts].iter().flatten().copied().collect();
    tau.push(0.0);
    let corrected = |eps: f64| -> Result<(f64, PeriodicOrbit<N>), Fail<N>> {
        let base = pb.grid_at(p_star)?;
        let pt = pb.correct(&base, (guess(eps), p_star), &tau)?;
        let bp = pb.branch_point(&pt)?;
        Ok((bp.p, bp.orbit))
    };
    let mut last = PeriodicOrbitError::NoConvergence {
        iterations: 0,
        residual: f64::NAN,
        x: parent[0],
    };
    let mut best: Option<(f64, f64)> = None; // (|exponent − ½|, p)
    let note = |e: f64, p: f64, best: &mut Option<(f64, f64)>| {
        if best.is_none_or(|b| (e - 0.5).abs() < (b.0 - 0.5).abs() || b.0.is_nan()) {
            *best = Some((e, p));
        }
    };
    for rel in [1e-2, 3e-3, 1e-3, 3e-4] {
        for &sign in signs {
            let eps = sign * rel * scale;
            let (p1, o1) = match corrected(eps) {
                Ok(r) => r,
                Err(Fail::Invalid(e)) => return Err(e.into()),
                Err(f) => {
                    last = f.into_error(parent[0], o.corrector_max_iter);
                    continue;
                }
            };
            if !genuine(&o1) || (p1 - p_star).abs() > max_dp {
                continue;
            }
            let Ok((p2, o2)) = corrected(0.5 * eps) else {
                continue;
            };
            let (d1, d2) = ((p1 - p_star).abs(), (p2 - p_star).abs());
            let same_side = (p1 - p_star) * (p2 - p_star) > 0.0;
            let exponent = (amplitude(&o1) / amplitude(&o2)).ln() / (d1 / d2).ln();
            note(if same_side { exponent } else { f64::NAN }, p1, &mut best);
            if same_side && genuine(&o2) && (exponent - 0.5).abs() <= COLLAPSE_TOL {
                let samples = [(d1, amplitude(&o1)), (d2, amplitude(&o2))];
                return Ok(SwitchedOrbit {
                    p: p1,
                    orbit: o1,
                    collapse: Collapse { samples, exponent },
                });
            }
        }
    }
    // the fallback: Newton at fixed p* ± dp, checked at p* ± dp / 4
    let first = match opts.direction {
        Direction::Forward => 1.0,
        Direction::Backward => -1.0,
    };
    let at = |p: f64, xs: Vec<[f64; N]>| -> Result<PeriodicOrbit<N>, PeriodicOrbitError<N>> {
        let sys = make(p);
        let grid = StrobeGrid::new(&sys, &o.orbit.strobe)?;
        let shift = shift_for(&sys, &o.orbit.winding)?;
        let (_, m, it) = newton_points(&sys, &grid, xs, &o.orbit)?;
        PeriodicOrbit::from_monodromy(m, &o.orbit, &shift, it, grid)
            .map_err(PeriodicOrbitError::Eigen)
    };
    for side in [first, -first] {
        let p1 = p_star + side * max_dp;
        for rel in [1e-3, 1e-2, 1e-1] {
            for &sign in signs {
                let o1 = match at(p1, guess(sign * rel * scale)) {
                    Ok(o1) => o1,
                    Err(PeriodicOrbitError::Analysis(e)) => return Err(e.into()),
                    Err(e) => {
                        last = e;
                        continue;
                    }
                };
                if !genuine(&o1) {
                    continue;
                }
                let half: Vec<[f64; N]> = (0..n_pts)
                    .map(|j| {
                        std::array::from_fn(|i| {
                            let x = o1.points[j][i];
                            x - 0.5 * (x - lift(j, i))
                        })
                    })
                    .collect();
                let p2 = p_star + side * max_dp / 4.0;
                let Ok(o2) = at(p2, half) else {
                    continue;
                };
                let exponent = (amplitude(&o1) / amplitude(&o2)).ln() / 4f64.ln();
                note(exponent, p1, &mut best);
                if genuine(&o2) && (exponent - 0.5).abs() <= COLLAPSE_TOL {
                    let samples = [(max_dp, amplitude(&o1)), (max_dp / 4.0, amplitude(&o2))];
                    return Ok(SwitchedOrbit {
                        p: p1,
                        orbit: o1,
                        collapse: Collapse { samples, exponent },
                    });
                }
            }
        }
    }
    Err(match best {
        Some((exponent, p)) => SwitchError::NotBorn { exponent, p },
        None => SwitchError::NotFound(last),
    })
}
