//! Branch switching at a period doubling onto the doubled orbit, and a
//! runner that follows a period-doubling cascade (period 1, 2, 4, … up to a
//! bound) and reports its parameter values and Feigenbaum ratios.
//!
//! # Method
//! At a period doubling of a period-`k` orbit `x*` at `p*` with critical
//! eigenvector `v` (`M v = −v`), the period-`2k` orbit is born with
//! amplitude `O(√|p − p*|)` along `v` (Kuznetsov, *Elements of Applied
//! Bifurcation Theory*, §4.4 and §10.3). [`switch_at_period_doubling`]
//! solves `P^{2k}(x) = x` by Newton at `p* ± dp` (first on the side the
//! continuation was heading) from `x* ± ε v`, `ε = (1 + |x*|)·(10⁻³, 3·10⁻³,
//! 10⁻², 3·10⁻², 10⁻¹)`, and accepts the first solution that is not a
//! fixed point of `P^k` (`|P^k(x) − x| > 10⁻⁶ (1 + |x|)`).
//!
//! That fixed-parameter Newton has a small basin when the orbit is a
//! saddle: `DP^{2k} − I` is singular along `v` at the doubling, and a
//! strongly unstable multiplier (`μ ≈ −35` on a period-2 orbit of a forced
//! 4-D system) leaves no guess along `v` alone close enough. If every
//! such run fails, the switch falls back to branch switching at the
//! pitchfork of `G₂(x, p) = P^{2k}_p(x) − x` (Keller 1977; Seydel,
//! *Practical Bifurcation and Stability Analysis*, §5.6.1): the doubled
//! branch leaves `(x*, p*)` along `(v, 0)`, so from the predictor
//! `(x* ± ε v, p*)` the bordered corrector of [`crate::periodic::continuation`](mod@crate::periodic::continuation)
//! solves `G₂ = 0` with the amplitude `v · (x − x*) = ±ε` fixed and `p`
//! free (up to `2 · corrector_max_iter` iterations), for
//! `ε = (1 + |x*|)·(10⁻³, 3·10⁻³, 10⁻², 3·10⁻²)`; the orbit is then found
//! at whichever side of `p*` it exists, at `p − p* = O(ε²)`, and is
//! accepted by the same test.
//!
//! [`period_doubling_cascade`] continues the period-1 branch to its first
//! period doubling ([`crate::periodic::continuation`](mod@crate::periodic::continuation) with `stop_at`), switches,
//! continues the period-2 branch to its doubling, and so on. The `n`-th
//! doubling is at `p_n`; `δ_n = (p_n − p_{n−1}) / (p_{n+1} − p_n)` tends to
//! Feigenbaum's `δ = 4.6692…` (Feigenbaum 1978). After two doublings the
//! switching offset and the largest step are scaled to the last interval
//! (`dp = |p_n − p_{n−1}| / 20`, `ds_max ≤ |p_n − p_{n−1}| / 4`), so the
//! shrinking intervals are resolved.

use crate::base::control::Control;
use crate::base::error::{AnalysisError, require_positive};
use crate::base::sweep::Direction;
use crate::base::vector::norm_sq;
use crate::periodic::bifurcation_points::{BifurcationKind, BifurcationPoint};
use crate::periodic::continuation::branch::{Branch, StopReason};
use crate::periodic::continuation::continue_orbit::continue_orbit_with;
use crate::periodic::continuation::corrector::{Fail, Problem};
use crate::periodic::continuation::options::ContinuationOptions;
use crate::periodic::periodic_orbit::{PeriodicOrbit, PeriodicOrbitError, newton, sub};
use crate::periodic::strobe::{StrobeGrid, strobe_map};
use crate::system::traits::Jacobian;

/// The period-`2k` orbit next to a period doubling of a period-`k` orbit
/// (see the module docs): the parameter `p* ± dp` where it was found, and
/// the orbit. `opts` gives the map and Newton tolerances (`opts.orbit`, whose
/// `period` is replaced by `2k`) and, through `direction`, the side tried
/// first; if Newton at `p* ± dp` finds no doubled orbit, the
/// free-parameter corrector (module docs) finds it at `p* + O(ε²)`.
///
/// # Errors
/// [`PeriodicOrbitError::Analysis`] for bad options, a `dp` that is not
/// finite and positive, or a bifurcation that is not a period doubling
/// with an eigenvector; otherwise the failure of the last attempt of the
/// fallback (the free-parameter corrector: an [`Escaped`](PeriodicOrbitError::Escaped)
/// or [`Singular`](PeriodicOrbitError::Singular) with iteration `0`, or a
/// [`NoConvergence`](PeriodicOrbitError::NoConvergence) with its last
/// residual and its predictor as `x`), or of the last fixed-parameter
/// Newton run if every fallback attempt converged back to the period-`k`
/// orbit.
pub fn switch_at_period_doubling<F, S, const N: usize>(
    make: F,
    bif: &BifurcationPoint<N>,
    dp: f64,
    opts: &ContinuationOptions,
) -> Result<(f64, PeriodicOrbit<N>), PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    opts.validate()?;
    require_positive("dp", dp)?;
    let Some(v) = bif
        .eigenvector
        .filter(|_| bif.kind == BifurcationKind::PeriodDoubling)
    else {
        return Err(AnalysisError::invalid(
            "bifurcation",
            bif.kind,
            "a period doubling with its eigenvector",
        )
        .into());
    };
    let k = bif.orbit.period;
    let mut o2 = opts.orbit;
    o2.period = 2 * k;
    let x_star = bif.orbit.x();
    let scale = 1.0 + norm_sq(&x_star).sqrt();
    let first = match opts.direction {
        Direction::Forward => 1.0,
        Direction::Backward => -1.0,
    };
    let mut last = PeriodicOrbitError::NoConvergence {
        iterations: 0,
        residual: f64::NAN,
        x: x_star,
    };
    for side in [first, -first] {
        let p = bif.p + side * dp;
        let sys = make(p);
        let grid = StrobeGrid::new(&sys, &o2.strobe)?;
        for eps in [1e-3, 3e-3, 1e-2, 3e-2, 1e-1] {
            for sign in [1.0, -1.0] {
                let guess = std::array::from_fn(|i| x_star[i] + sign * eps * scale * v[i]);
                match newton(&sys, &grid, guess, &o2) {
                    Ok((x, m, it)) => {
                        let Ok(xk) = strobe_map(&sys, &grid, x, k) else {
                            continue;
                        };
                        let apart = norm_sq(&sub(&xk, &x)).sqrt();
                        if apart > 1e-6 * (1.0 + norm_sq(&x).sqrt()) {
                            let orbit = PeriodicOrbit::from_monodromy(m, x, 2 * k, it, grid)
                                .map_err(PeriodicOrbitError::Eigen)?;
                            return Ok((p, orbit));
                        }
                    }
                    Err(e) => last = e,
                }
            }
        }
    }
    // the fallback: the amplitude along v fixed, the parameter free
    let mut o = *opts;
    o.orbit.period = 2 * k;
    o.corrector_max_iter *= 2;
    let pb = Problem {
        make: &make,
        opts: &o,
    };
    let mut tau = vec![0.0; N + 1];
    tau[..N].copy_from_slice(&v);
    for eps in [1e-3, 3e-3, 1e-2, 3e-2] {
        for sign in [1.0, -1.0] {
            let pred = (
                std::array::from_fn(|i| x_star[i] + sign * eps * scale * v[i]),
                bif.p,
            );
            let found = pb
                .grid_at(bif.p)
                .and_then(|base| pb.correct(&base, pred, &tau))
                .and_then(|pt| pb.branch_point(&pt));
            match found {
                Ok(bp) => {
                    let sys = make(bp.p);
                    let x = bp.orbit.x();
                    let Ok(xk) = strobe_map(&sys, &bp.orbit.grid, x, k) else {
                        continue;
                    };
                    if norm_sq(&sub(&xk, &x)).sqrt() > 1e-6 * (1.0 + norm_sq(&x).sqrt()) {
                        return Ok((bp.p, bp.orbit));
                    }
                }
                Err(Fail::Invalid(e)) => return Err(e.into()),
                Err(Fail::Escaped(escape)) => {
                    last = PeriodicOrbitError::Escaped {
                        iteration: 0,
                        escape,
                    }
                }
                Err(Fail::Singular) => {
                    last = PeriodicOrbitError::Singular {
                        iteration: 0,
                        x: pred.0,
                    }
                }
                Err(Fail::NoConvergence(residual)) => {
                    last = PeriodicOrbitError::NoConvergence {
                        iterations: o.corrector_max_iter,
                        residual,
                        x: pred.0,
                    }
                }
            }
        }
    }
    Err(last)
}

/// Options of [`period_doubling_cascade`].
///
/// # Options
/// * `continuation` — the continuation of every branch (its `orbit.period`
///   is the period of the first branch; `stop_at` is set to period
///   doubling). Default [`ContinuationOptions::default`].
/// * `max_period` — the longest period followed: the cascade stops after
///   the doubling of the branch of period `max_period / 2`. Default `64`.
/// * `switch_dp` — the parameter offset of the first two branch switches,
///   relative to `max(1, |p*|)`. Default `1e-3`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadeOptions {
    /// Continuation of each branch.
    pub continuation: ContinuationOptions,
    /// Longest period followed.
    pub max_period: usize,
    /// Relative offset of the first switches.
    pub switch_dp: f64,
}

impl Default for CascadeOptions {
    fn default() -> Self {
        Self {
            continuation: ContinuationOptions::default(),
            max_period: 64,
            switch_dp: 1e-3,
        }
    }
}

impl CascadeOptions {
    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.continuation.validate()?;
        if self.max_period < 2 * self.continuation.orbit.period {
            return Err(AnalysisError::invalid(
                "max_period",
                self.max_period,
                ">= 2 × the period of the first branch",
            ));
        }
        require_positive("switch_dp", self.switch_dp)
    }
}

/// Why a cascade stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum CascadeStop<const N: usize> {
    /// The branch of period `max_period / 2` doubled.
    MaxPeriod,
    /// The branch of this period ended without a period doubling (its
    /// [`Branch::stop`] says why).
    NoDoubling {
        /// The period of that branch.
        period: usize,
    },
    /// No doubled orbit was found next to a doubling.
    SwitchFailed {
        /// The period of the orbit that doubled.
        period: usize,
        /// The Newton failure.
        error: PeriodicOrbitError<N>,
    },
}

/// A followed period-doubling cascade.
#[derive(Debug, Clone, PartialEq)]
pub struct Cascade<const N: usize> {
    /// The doublings in order: period `k → 2k` at `p_n`.
    pub doublings: Vec<BifurcationPoint<N>>,
    /// `δ_n = (p_n − p_{n−1}) / (p_{n+1} − p_n)`, one per three
    /// consecutive doublings.
    pub feigenbaum: Vec<f64>,
    /// Every branch continued, in order (periods `k, 2k, 4k, …`).
    pub branches: Vec<Branch<N>>,
    /// Why it stopped.
    pub stop: CascadeStop<N>,
}

/// Follow the period-doubling cascade of the family `make(p)` from the
/// orbit near `guess` at `p0` (see the module docs).
///
/// # Errors
/// [`PeriodicOrbitError::Analysis`] for bad options; any failure of the
/// first branch's start ([`continue_orbit`](crate::continue_orbit)). Later failures end the
/// cascade with a [`CascadeStop`].
pub fn period_doubling_cascade<F, S, const N: usize>(
    make: F,
    p0: f64,
    guess: [f64; N],
    opts: &CascadeOptions,
) -> Result<Cascade<N>, PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    period_doubling_cascade_with(make, p0, guess, opts, &Control::default())
}

/// [`period_doubling_cascade`] under a [`Control`] (polled and ticked by
/// every continuation step, as in
/// [`continue_orbit_with`]).
///
/// # Errors
/// As [`period_doubling_cascade`], and [`PeriodicOrbitError::Analysis`]
/// with [`AnalysisError::Cancelled`] once the flag is set.
pub fn period_doubling_cascade_with<F, S, const N: usize>(
    make: F,
    p0: f64,
    guess: [f64; N],
    opts: &CascadeOptions,
    ctl: &Control<'_>,
) -> Result<Cascade<N>, PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    opts.validate()?;
    let mut c = opts.continuation;
    c.stop_at = Some(BifurcationKind::PeriodDoubling);
    let mut doublings: Vec<BifurcationPoint<N>> = Vec::new();
    let mut branches = Vec::new();
    let (mut p, mut x) = (p0, guess);
    let stop = loop {
        let period = c.orbit.period;
        let branch = match continue_orbit_with(&make, p, x, &c, ctl) {
            Ok(b) => b,
            Err(PeriodicOrbitError::Analysis(e)) if e.is_cancelled() => return Err(e.into()),
            Err(error) if !branches.is_empty() => {
                break CascadeStop::SwitchFailed {
                    period: period / 2,
                    error,
                };
            }
            Err(e) => return Err(e),
        };
        let found = matches!(
            branch.stop,
            StopReason::Bifurcation(BifurcationKind::PeriodDoubling)
        );
        let bif = branch.bifurcations.last().cloned();
        branches.push(branch);
        let Some(bif) = bif.filter(|_| found) else {
            break CascadeStop::NoDoubling { period };
        };
        // the side of the doubling the branch went on to
        let heading = match branches.last().and_then(|b| b.points.last()) {
            Some(pt) if pt.p < bif.p => Direction::Backward,
            _ => Direction::Forward,
        };
        let interval = doublings.last().map(|d| (bif.p - d.p).abs());
        doublings.push(bif.clone());
        if 2 * period >= opts.max_period {
            break CascadeStop::MaxPeriod;
        }
        let dp = match interval {
            Some(w) if w > 0.0 => {
                c.ds_max = c.ds_max.min(w / 4.0);
                c.ds = c.ds.min(c.ds_max);
                c.ds_min = c.ds_min.min(c.ds / 100.0);
                w / 20.0
            }
            _ => opts.switch_dp * bif.p.abs().max(1.0),
        };
        c.direction = heading;
        match switch_at_period_doubling(&make, &bif, dp, &c) {
            Ok((p1, orbit)) => {
                p = p1;
                x = orbit.x();
                c.orbit.period = 2 * period;
                c.direction = if p1 >= bif.p {
                    Direction::Forward
                } else {
                    Direction::Backward
                };
            }
            Err(error) => break CascadeStop::SwitchFailed { period, error },
        }
    };
    let feigenbaum = doublings
        .windows(3)
        .map(|w| (w[1].p - w[0].p) / (w[2].p - w[1].p))
        .collect();
    Ok(Cascade {
        doublings,
        feigenbaum,
        branches,
        stop,
    })
}
