//! Positive evidence of an invariant torus from a section: the points lie
//! on a closed curve that they fill as the record grows, and they rotate
//! along it with a converged rotation number that is not a rational of
//! small denominator ([`torus_evidence`]).
//!
//! # Method
//! The section points are projected on their principal plane (the two
//! leading eigenvectors of their covariance, by power iteration with
//! deflation), and written in polar coordinates `(r_j, θ_j)` about their
//! centroid. Sorted by angle, the **largest angular gap** and the **largest
//! radial jump** between neighbours (relative to the mean radius) both
//! shrink like `1/n` on a smooth closed curve star-shaped about its
//! centroid, so doubling the points roughly halves them; on a cloud (chaos)
//! the radial jumps stay of the order of its width, and on `k` clusters (a
//! periodic orbit) the gaps between clusters stay. The **rotation number**
//! is the mean angle increment per period in turns, `ρ = ⟨wrap(θ_{j+1} −
//! θ_j)⟩ / 2π` (its error is at most about `1/(2n)` for a curve star-shaped
//! about the centroid), over the first half and over all points; it is
//! rational when within `|ρ − ρ_half| + 1/(2n)` of `p/q` with `q ≤
//! max_denominator`. Rotation numbers of circle maps: Katok & Hasselblatt,
//! *Introduction to the Modern Theory of Dynamical Systems* (1995), ch. 11.
//! The gap-shrinking test is this project's, stated in
//! `docs/algorithms/certification.md`. A curve that is not star-shaped
//! about its centroid gives no evidence (a torus is never the default).

use crate::certify::options::TorusOptions;
use std::f64::consts::{PI, TAU};

/// What the section shows about an invariant curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorusEvidence {
    /// Section points used (`n`).
    pub points: usize,
    /// Largest angular gap over all points (radians).
    pub max_gap: f64,
    /// The same over the first half.
    pub max_gap_half: f64,
    /// Largest radial jump between angular neighbours, over the mean radius.
    pub radial_jump: f64,
    /// The same over the first half.
    pub radial_jump_half: f64,
    /// Rotation number over all points (turns per period, in `(−½, ½]`).
    pub rotation_number: f64,
    /// The same over the first half.
    pub rotation_half: f64,
    /// `(p, q)` when the rotation number is within its error of `p/q`.
    pub rational: Option<(i64, usize)>,
    /// Gaps and jumps shrink and the points go round.
    pub closed: bool,
    /// `closed`, the rotation number converged and not rational: a torus.
    pub torus: bool,
}

/// The torus evidence of `section` (see the module docs); `None` for fewer
/// than `opts.min_points` points or points that span less than a plane.
pub fn torus_evidence<const N: usize>(
    section: &[[f64; N]],
    opts: &TorusOptions,
) -> Option<TorusEvidence> {
    let n = section.len();
    if n < opts.min_points || N < 2 {
        return None;
    }
    let (u, w) = principal_plane(section)?;
    let c = centroid(section);
    let polar: Vec<(f64, f64)> = section
        .iter()
        .map(|p| {
            let d: [f64; N] = std::array::from_fn(|i| p[i] - c[i]);
            let (a, b) = (dot(&d, &u), dot(&d, &w));
            (b.atan2(a), a.hypot(b))
        })
        .collect();
    let (max_gap, radial_jump) = curve_stats(&polar);
    let (max_gap_half, radial_jump_half) = curve_stats(&polar[..n / 2]);
    let rotation_number = rotation(&polar);
    let rotation_half = rotation(&polar[..n / 2]);
    let err = (rotation_number - rotation_half).abs() + 0.5 / n as f64;
    let rational = (1..=opts.max_denominator).find_map(|q| {
        let p = (rotation_number * q as f64).round();
        ((rotation_number - p / q as f64).abs() <= err).then_some((p as i64, q))
    });
    let closed = max_gap <= opts.max_gap
        && max_gap <= opts.gap_ratio * max_gap_half
        && radial_jump <= opts.gap_ratio * radial_jump_half;
    let converged = (rotation_number - rotation_half).abs() <= opts.rotation_tol;
    Some(TorusEvidence {
        points: n,
        max_gap,
        max_gap_half,
        radial_jump,
        radial_jump_half,
        rotation_number,
        rotation_half,
        rational,
        closed,
        torus: closed && converged && rational.is_none(),
    })
}

/// Largest angular gap and largest relative radial jump of `(θ, r)` points
/// sorted by angle (circularly).
fn curve_stats(polar: &[(f64, f64)]) -> (f64, f64) {
    let mut sorted = polar.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mean_r = sorted.iter().map(|p| p.1).sum::<f64>() / sorted.len() as f64;
    let n = sorted.len();
    let mut gap = 0.0f64;
    let mut jump = 0.0f64;
    for i in 0..n {
        let (a, b) = (sorted[i], sorted[(i + 1) % n]);
        let dtheta = if i + 1 == n {
            b.0 + TAU - a.0
        } else {
            b.0 - a.0
        };
        gap = gap.max(dtheta);
        jump = jump.max((b.1 - a.1).abs());
    }
    (
        gap,
        if mean_r > 0.0 {
            jump / mean_r
        } else {
            f64::INFINITY
        },
    )
}

/// Mean wrapped angle increment in turns.
fn rotation(polar: &[(f64, f64)]) -> f64 {
    let steps = polar.len().saturating_sub(1).max(1);
    let total: f64 = polar
        .windows(2)
        .map(|p| {
            let d = p[1].0 - p[0].0;
            d - TAU * ((d + PI) / TAU).floor()
        })
        .sum();
    total / steps as f64 / TAU
}

fn centroid<const N: usize>(points: &[[f64; N]]) -> [f64; N] {
    let n = points.len() as f64;
    std::array::from_fn(|i| points.iter().map(|p| p[i]).sum::<f64>() / n)
}

fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The two leading principal directions of the points (power iteration on
/// their covariance, the second deflated against the first); `None` if the
/// points span less than a plane (second variance below `1e-24` of the
/// first).
fn principal_plane<const N: usize>(points: &[[f64; N]]) -> Option<([f64; N], [f64; N])> {
    let c = centroid(points);
    let mut cov = [[0.0; N]; N];
    for p in points {
        for i in 0..N {
            for j in 0..N {
                cov[i][j] += (p[i] - c[i]) * (p[j] - c[j]);
            }
        }
    }
    let apply = |v: &[f64; N]| -> [f64; N] { std::array::from_fn(|i| dot(&cov[i], v)) };
    let normalise = |v: [f64; N]| -> Option<[f64; N]> {
        let n = dot(&v, &v).sqrt();
        (n > 0.0 && n.is_finite()).then(|| std::array::from_fn(|i| v[i] / n))
    };
    // start from the coordinate axes of largest variance
    let mut order: Vec<usize> = (0..N).collect();
    order.sort_by(|&a, &b| cov[b][b].total_cmp(&cov[a][a]));
    let axis = |i: usize| -> [f64; N] { std::array::from_fn(|j| if j == i { 1.0 } else { 0.0 }) };
    let mut u = axis(order[0]);
    for _ in 0..200 {
        u = normalise(apply(&u))?;
    }
    let deflate = |v: [f64; N], u: &[f64; N]| -> [f64; N] {
        let a = dot(&v, u);
        std::array::from_fn(|i| v[i] - a * u[i])
    };
    let mut w = normalise(deflate(axis(order[1]), &u))
        .or_else(|| (0..N).find_map(|i| normalise(deflate(axis(i), &u))))?;
    for _ in 0..200 {
        w = normalise(deflate(apply(&w), &u))?;
    }
    let (l1, l2) = (dot(&u, &apply(&u)), dot(&w, &apply(&w)));
    (l2 > 1e-24 * l1).then_some((u, w))
}
