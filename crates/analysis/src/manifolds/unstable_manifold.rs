//! One branch of the one-dimensional unstable manifold of a saddle of the
//! stroboscopic map, and whether it crosses to where the saddle's stable
//! manifold bounds.
//!
//! # Method
//! The branch is grown from a *fundamental domain* (Krauskopf & Osinga
//! 1998, *Growing 1D and quasi-2D unstable manifolds of maps*, J. Comput.
//! Phys. 146, 404; Guckenheimer & Holmes 1983, §5.1): near the saddle
//! point `x*` the branch is the segment `x* + s·v`, `v` the unstable
//! direction, and the segment from `s = σ·δ` to `s = σ·δ·μ` (`δ` the
//! offset, `σ = ±1` the side, `μ` the unstable multiplier) is mapped by `P`
//! onto its continuation; its `k`-th images, `k = 1 … M`, are the branch
//! out to `δ μ^{M+1}` in the linear scale. The domain is parametrised by
//! `u ∈ [0, 1]`, `s = σ δ μ^u` (equal steps in `u` are equal steps in
//! the linear flow's time), and the images of its points are followed
//! period by period.
//!
//! **Refinement.** Wherever two neighbouring points' `k`-th images are more
//! than `max_gap` apart (in the state's Euclidean norm), the midpoint in
//! `u` is inserted and followed; repeated until every image curve is
//! resolved to `max_gap` or `max_points` points are used (then the
//! result says it was capped). The curve stays resolved where the branch
//! stretches, as Krauskopf & Osinga's arclength criterion keeps it,
//! without computing any point twice.
//!
//! **Crossing.** A point *crosses* when one of its images escapes (the
//! strobe's [`EscapeBound`](crate::EscapeBound)) or satisfies the caller's
//! predicate (e.g. "in the other well"). Before the first homoclinic or
//! heteroclinic tangency the inner branch stays on its side of the stable
//! manifold of the saddle (it falls to an attractor there); past it the
//! branch crosses the stable manifold transversally and the lobes beyond
//! it leave (Thompson 1989, *Chaotic phenomena triggering the escape from a
//! potential well*, Proc. R. Soc. Lond. A 421, 195). A crossing that takes
//! more than `M` periods to show, or that lies in a lobe thinner than the
//! refinement resolves, is missed: the tangency found converges from above
//! in `M` and in the points.

use crate::base::control::Control;
use crate::base::error::{AnalysisError, require_positive};
use crate::base::sweep::sweep;
use crate::manifolds::saddle::Saddle;
use crate::periodic::strobe::{StrobeGrid, StrobeOptions, strobe_map};
use crate::system::traits::OdeSystem;

/// Options of [`unstable_branch`].
///
/// # Options
/// * `offset` — `δ`, the distance of the fundamental domain from the
///   saddle point (state units). Default `1e-5`: the linear
///   approximation's error is `O(δ²)`.
/// * `points` — points on the fundamental domain before refinement (at
///   least 2). Default `64`.
/// * `periods` — `M`, the periods each point is followed. Default `20`.
/// * `max_gap` — the largest distance of neighbouring images before a
///   midpoint is inserted. Default `0.05`.
/// * `max_points` — the most points refinement may use. Default `20 000`.
/// * `strobe` — the stroboscopic map (phase, step, escape bound). Default
///   [`StrobeOptions::default`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManifoldOptions {
    /// Distance of the fundamental domain from the saddle point.
    pub offset: f64,
    /// Initial points on the fundamental domain.
    pub points: usize,
    /// Periods followed.
    pub periods: usize,
    /// Largest gap of neighbouring images.
    pub max_gap: f64,
    /// Most points.
    pub max_points: usize,
    /// The stroboscopic map.
    pub strobe: StrobeOptions,
}

impl Default for ManifoldOptions {
    fn default() -> Self {
        Self {
            offset: 1e-5,
            points: 64,
            periods: 20,
            max_gap: 0.05,
            max_points: 20_000,
            strobe: StrobeOptions::default(),
        }
    }
}

impl ManifoldOptions {
    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad one.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        require_positive("offset", self.offset)?;
        require_positive("max_gap", self.max_gap)?;
        if self.points < 2 {
            return Err(AnalysisError::invalid("points", self.points, ">= 2"));
        }
        if self.periods == 0 {
            return Err(AnalysisError::invalid("periods", 0, ">= 1"));
        }
        if self.max_points < self.points {
            return Err(AnalysisError::invalid(
                "max_points",
                self.max_points,
                ">= points",
            ));
        }
        self.strobe.validate()
    }
}

/// Where a branch first crosses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// The period of the first image that crossed.
    pub period: usize,
    /// The fundamental-domain parameter of the point.
    pub u: f64,
    /// Whether it escaped (else the predicate held).
    pub escaped: bool,
}

/// One branch of the unstable manifold.
#[derive(Debug, Clone, PartialEq)]
pub struct ManifoldBranch<const N: usize> {
    /// The side `σ` (the sign of the unstable direction taken).
    pub side: f64,
    /// The points' fundamental-domain parameters, increasing.
    pub u: Vec<f64>,
    /// Each point's images: the point itself, then one section point per
    /// period, up to `periods` or its crossing (the crossing image is the
    /// last; an escaped point ends with its last image inside the bound).
    pub paths: Vec<Vec<[f64; N]>>,
    /// The first crossing: the earliest period, then the smallest `u`.
    pub crossing: Option<Crossing>,
    /// Whether refinement stopped at `max_points` with gaps left.
    pub capped: bool,
}

impl<const N: usize> ManifoldBranch<N> {
    /// The branch's `k`-th image curve: the `k`-th image of every point
    /// that has one, in `u` order (`k = 0`: the fundamental domain).
    pub fn image(&self, k: usize) -> Vec<[f64; N]> {
        self.paths
            .iter()
            .filter_map(|p| p.get(k).copied())
            .collect()
    }
}

fn dist<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The branch of the unstable manifold of `saddle` (a saddle of `sys`'s
/// stroboscopic map) on the side of `toward` (the branch whose initial
/// direction has a positive dot product with `toward`), grown and checked
/// for a crossing as the [module docs](self) say. With `stop_at_crossing`
/// refinement stops once a crossing is found (enough to decide it);
/// else the whole branch is resolved (for drawing).
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options or a `toward`
/// orthogonal to the unstable direction; [`AnalysisError::Cancelled`].
pub fn unstable_branch<S: OdeSystem<N> + Sync + ?Sized, const N: usize>(
    sys: &S,
    saddle: &Saddle<N>,
    toward: &[f64; N],
    crossed: &(dyn Fn(&[f64; N]) -> bool + Sync),
    opts: &ManifoldOptions,
    stop_at_crossing: bool,
    ctl: &Control<'_>,
) -> Result<ManifoldBranch<N>, AnalysisError> {
    opts.validate()?;
    let grid = StrobeGrid::new(sys, &opts.strobe)?;
    let dot: f64 = saddle
        .direction
        .iter()
        .zip(toward)
        .map(|(a, b)| a * b)
        .sum();
    if dot.is_nan() || dot == 0.0 {
        return Err(AnalysisError::invalid(
            "toward",
            format!("{toward:?}"),
            "not orthogonal to the unstable direction",
        ));
    }
    let side = dot.signum();
    let x_star = saddle.x;
    let start = |u: f64| -> [f64; N] {
        let s = side * opts.offset * saddle.mu.powf(u);
        std::array::from_fn(|i| x_star[i] + s * saddle.direction[i])
    };
    // a point's path, and its crossing (period, escaped)
    let follow = |u: f64| -> (Vec<[f64; N]>, Option<(usize, bool)>) {
        let mut x = start(u);
        let mut path = vec![x];
        for k in 1..=opts.periods {
            match strobe_map(sys, &grid, x, 1) {
                Ok(y) => {
                    path.push(y);
                    if crossed(&y) {
                        return (path, Some((k, false)));
                    }
                    x = y;
                }
                Err(_) => return (path, Some((k, true))),
            }
        }
        (path, None)
    };
    let quiet = Control {
        cancel: ctl.cancel,
        on_progress: None,
    };
    let mut u: Vec<f64> = (0..opts.points)
        .map(|i| i as f64 / (opts.points - 1) as f64)
        .collect();
    let mut runs = sweep(&u, |_, u| follow(u), &quiet)?;
    let mut capped = false;
    loop {
        let found = first_crossing(&u, &runs);
        if found.is_some() && stop_at_crossing {
            break;
        }
        let mut inserts: Vec<(usize, f64)> = Vec::new();
        for i in 0..u.len() - 1 {
            let (a, b) = (&runs[i].0, &runs[i + 1].0);
            let common = a.len().min(b.len());
            if (1..common).any(|k| dist(&a[k], &b[k]) > opts.max_gap) {
                inserts.push((i + 1, 0.5 * (u[i] + u[i + 1])));
            }
        }
        if inserts.is_empty() {
            break;
        }
        if u.len() + inserts.len() > opts.max_points {
            capped = true;
            break;
        }
        let new_u: Vec<f64> = inserts.iter().map(|(_, v)| *v).collect();
        let new_runs = sweep(&new_u, |_, u| follow(u), &quiet)?;
        // insert from the back so the earlier indices stay valid
        for ((at, v), r) in inserts.into_iter().zip(new_runs).rev() {
            u.insert(at, v);
            runs.insert(at, r);
        }
    }
    let crossing = first_crossing(&u, &runs);
    Ok(ManifoldBranch {
        side,
        u,
        paths: runs.into_iter().map(|(p, _)| p).collect(),
        crossing,
        capped,
    })
}

type Run<const N: usize> = (Vec<[f64; N]>, Option<(usize, bool)>);

fn first_crossing<const N: usize>(u: &[f64], runs: &[Run<N>]) -> Option<Crossing> {
    runs.iter()
        .zip(u)
        .filter_map(|((_, c), &u)| c.map(|(period, escaped)| Crossing { period, u, escaped }))
        .min_by(|a, b| a.period.cmp(&b.period).then(a.u.total_cmp(&b.u)))
}
