//! Measures of a basin map: how much of the slice each outcome takes, how
//! mixed the basins are, how fractal their boundary is, and how much of
//! the safe region is robust.
//!
//! A map is read as labels on a grid ([`BasinLabel`]: an attractor id,
//! an escape, or undecided; [`BasinMap::labels`]). An undecided point
//! (bounded at the end of its run, reaching no known attractor) is an
//! outcome of its own: its own fraction, neither safe nor escaped, so the
//! attractors' fractions, the escapes' and the undecided share sum to 1;
//! the entropy and the uncertainty exponent count it as one more outcome;
//! integrity counts it as unsafe when `safe` is [`BasinLabel::is_safe`].
//! The entropy and the exponent take any labels that compare (`Option<usize>`
//! for a constructed grid, say).
//!
//! # Methods
//! * **Fractions** with 95 % Wilson score intervals for a binomial
//!   proportion (Wilson 1927): each grid point a draw.
//! * **Basin entropy** `S_b` and **boundary basin entropy** `S_bb` (Daza,
//!   Wagemakers, Georgeot, Guéry-Odelin & Sanjuán 2016, *Basin entropy: a
//!   new tool to analyze uncertainty in dynamical systems*, Sci. Rep. 6,
//!   31416): the grid is cut into boxes of `box_side × box_side` points; in
//!   each box `S = −Σ p_i ln p_i` over the outcomes' shares; `S_b` is the
//!   mean over all boxes, `S_bb` over the boxes with `S > 0`. `S_bb > ln 2`
//!   is Daza et al.'s sufficient condition for a fractal boundary.
//! * **Uncertainty exponent** `α` (Grebogi, McDonald, Ott & Yorke 1983,
//!   *Final state sensitivity*, Phys. Lett. A 99, 415): the fraction
//!   `f(ε)` of points whose outcome differs from that of a neighbour `ε`
//!   away (`ε = k` grid steps along either axis, `k = 1, 2, 4, …`) scales
//!   as `ε^α`; `α` is the least-squares slope of `ln f` against `ln ε`.
//!   The boundary's box-counting dimension in the slice is `2 − α`: `α = 1`
//!   for a smooth boundary, `α < 1` for a fractal one.
//! * **Integrity** (Soliman & Thompson 1989, *Integrity measures
//!   quantifying the erosion of smooth and fractal basins of attraction*,
//!   J. Sound Vib. 135, 453; Lenci & Rega 2003): the *global integrity
//!   measure* GIM is the safe (non-escaping) area over that of a reference
//!   map (the unforced one); the *integrity factor* IF is the radius of the
//!   largest disc of safe points, and the *local integrity measure* LIM
//!   the radius of the largest safe disc centred at a given point (the
//!   attractor's position in the slice). Radii are exact Euclidean
//!   distances, in axis units, from a safe point to the nearest unsafe grid
//!   point (the squared distance transform of Felzenszwalb & Huttenlocher
//!   2012, with the axes' own spacings); the region beyond the grid counts
//!   as unknown, not unsafe.

use crate::base::error::AnalysisError;
use crate::basins::attractor::{BasinLabel, BasinMap};

/// A proportion with its 95 % Wilson score interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fraction {
    /// Points with the outcome.
    pub count: usize,
    /// Points in all.
    pub total: usize,
    /// `count / total`.
    pub value: f64,
    /// Lower end of the 95 % interval.
    pub lower: f64,
    /// Upper end of the 95 % interval.
    pub upper: f64,
}

/// `count` of `total` with its 95 % Wilson interval (`total > 0`).
pub fn fraction(count: usize, total: usize) -> Fraction {
    let n = total as f64;
    let p = count as f64 / n;
    let z = 1.959_963_984_540_054_f64;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Fraction {
        count,
        total,
        value: p,
        // exactly 0 (1) for no (every) count: the rounded formula gives ±1e-19
        lower: if count == 0 {
            0.0
        } else {
            (centre - half).max(0.0)
        },
        upper: if count >= total {
            1.0
        } else {
            (centre + half).min(1.0)
        },
    }
}

/// The fractions of a map's outcomes: they sum to 1.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinFractions {
    /// One per attractor id `0..n_attractors`.
    pub attractors: Vec<Fraction>,
    /// The escapes.
    pub escaped: Fraction,
    /// The undecided points (neither safe nor escaped).
    pub undecided: Fraction,
}

/// The fraction of each outcome: one per attractor id `0..n_attractors`,
/// the escapes, and the undecided points.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for an empty map or a label out of
/// range.
pub fn basin_fractions(
    labels: &[BasinLabel],
    n_attractors: usize,
) -> Result<BasinFractions, AnalysisError> {
    if labels.is_empty() {
        return Err(AnalysisError::invalid("labels", 0, "at least one point"));
    }
    let mut counts = vec![0usize; n_attractors];
    let (mut escaped, mut undecided) = (0, 0);
    for l in labels {
        match l {
            BasinLabel::Attractor(id) if *id < n_attractors => counts[*id] += 1,
            BasinLabel::Attractor(id) => {
                return Err(AnalysisError::invalid(
                    "labels",
                    id,
                    "an attractor id below n_attractors",
                ));
            }
            BasinLabel::Escaped => escaped += 1,
            BasinLabel::Undecided => undecided += 1,
        }
    }
    let n = labels.len();
    Ok(BasinFractions {
        attractors: counts.into_iter().map(|c| fraction(c, n)).collect(),
        escaped: fraction(escaped, n),
        undecided: fraction(undecided, n),
    })
}

fn check_grid<L>(labels: &[L], nx: usize, ny: usize) -> Result<(), AnalysisError> {
    if nx == 0 || ny == 0 || labels.len() != nx * ny {
        return Err(AnalysisError::invalid(
            "labels",
            labels.len(),
            "nx × ny points",
        ));
    }
    Ok(())
}

/// Basin entropy `S_b` and boundary basin entropy `S_bb` over boxes of
/// `box_side × box_side` grid points (incomplete boxes at the edges are
/// left out); `S_bb` is 0 when no box is mixed. Escapes, and undecided
/// points, are outcomes of their own.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] if the grid does not match the labels
/// or no whole box fits.
pub fn basin_entropy<L: Copy + PartialEq>(
    labels: &[L],
    nx: usize,
    ny: usize,
    box_side: usize,
) -> Result<(f64, f64), AnalysisError> {
    check_grid(labels, nx, ny)?;
    if box_side == 0 || box_side > nx || box_side > ny {
        return Err(AnalysisError::invalid(
            "box_side",
            box_side,
            "between 1 and the grid's sides",
        ));
    }
    let (bx, by) = (nx / box_side, ny / box_side);
    let (mut sum, mut boundary_sum, mut boundary) = (0.0, 0.0, 0usize);
    let mut shares: Vec<(L, usize)> = Vec::new();
    for j in 0..by {
        for i in 0..bx {
            shares.clear();
            for dj in 0..box_side {
                for di in 0..box_side {
                    let l = labels[(j * box_side + dj) * nx + i * box_side + di];
                    match shares.iter_mut().find(|(k, _)| *k == l) {
                        Some((_, c)) => *c += 1,
                        None => shares.push((l, 1)),
                    }
                }
            }
            let n = (box_side * box_side) as f64;
            let s: f64 = shares
                .iter()
                .map(|&(_, c)| {
                    let p = c as f64 / n;
                    -p * p.ln()
                })
                .sum();
            sum += s;
            if shares.len() > 1 {
                boundary_sum += s;
                boundary += 1;
            }
        }
    }
    let boxes = (bx * by) as f64;
    let sbb = if boundary == 0 {
        0.0
    } else {
        boundary_sum / boundary as f64
    };
    Ok((sum / boxes, sbb))
}

/// The uncertainty exponent of a map and the curve it is fitted to.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    /// `α`, `None` when fewer than two `ε` have `f > 0` (no boundary).
    pub alpha: Option<f64>,
    /// `(ε in grid steps, f(ε))`.
    pub curve: Vec<(usize, f64)>,
}

/// The uncertainty exponent `α` from `f(ε)` at `ε = 1, 2, 4, …` grid
/// steps while `ε < min(nx, ny) / 4`.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] if the grid does not match the labels
/// or is smaller than 8 × 8.
pub fn uncertainty_exponent<L: Copy + PartialEq>(
    labels: &[L],
    nx: usize,
    ny: usize,
) -> Result<Uncertainty, AnalysisError> {
    check_grid(labels, nx, ny)?;
    if nx < 8 || ny < 8 {
        return Err(AnalysisError::invalid(
            "labels",
            format!("{nx} × {ny}"),
            "a grid of at least 8 × 8",
        ));
    }
    let mut curve = Vec::new();
    let mut eps = 1usize;
    while eps < nx.min(ny) / 4 {
        let (mut uncertain, mut total) = (0usize, 0usize);
        for j in 0..ny {
            for i in 0..nx {
                let l = labels[j * nx + i];
                let mut any = false;
                let mut seen = false;
                for (di, dj) in [
                    (eps as isize, 0isize),
                    (-(eps as isize), 0),
                    (0, eps as isize),
                    (0, -(eps as isize)),
                ] {
                    let (a, b) = (i as isize + di, j as isize + dj);
                    if a < 0 || b < 0 || a >= nx as isize || b >= ny as isize {
                        continue;
                    }
                    seen = true;
                    any |= labels[b as usize * nx + a as usize] != l;
                }
                if seen {
                    total += 1;
                    uncertain += any as usize;
                }
            }
        }
        curve.push((eps, uncertain as f64 / total as f64));
        eps *= 2;
    }
    let pts: Vec<(f64, f64)> = curve
        .iter()
        .filter(|(_, f)| *f > 0.0)
        .map(|&(e, f)| ((e as f64).ln(), f.ln()))
        .collect();
    if pts.len() < 2 {
        return Ok(Uncertainty { alpha: None, curve });
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Ok(Uncertainty {
        alpha: Some(sxy / sxx),
        curve,
    })
}

/// Squared distance transform along one line: `d[i] = min_q (pos_i −
/// pos_q)² + f[q]` (lower envelope of parabolas, Felzenszwalb &
/// Huttenlocher 2012), positions `i · step`.
fn edt_line(f: &[f64], step: f64) -> Vec<f64> {
    let n = f.len();
    let pos = |i: usize| i as f64 * step;
    let mut d = vec![f64::INFINITY; n];
    let finite: Vec<usize> = (0..n).filter(|&i| f[i].is_finite()).collect();
    if finite.is_empty() {
        return d;
    }
    let mut v: Vec<usize> = Vec::with_capacity(n);
    let mut z: Vec<f64> = Vec::with_capacity(n + 1);
    for &q in &finite {
        loop {
            match v.last() {
                None => {
                    v.push(q);
                    z.clear();
                    z.push(f64::NEG_INFINITY);
                    break;
                }
                Some(&p) => {
                    let s = ((f[q] + pos(q) * pos(q)) - (f[p] + pos(p) * pos(p)))
                        / (2.0 * (pos(q) - pos(p)));
                    if s <= *z.last().expect("z follows v") {
                        v.pop();
                        z.pop();
                        if v.is_empty() {
                            continue;
                        }
                    } else {
                        v.push(q);
                        z.push(s);
                        break;
                    }
                }
            }
        }
    }
    let mut k = 0;
    for (i, di) in d.iter_mut().enumerate() {
        let x = pos(i);
        while k + 1 < v.len() && z[k + 1] < x {
            k += 1;
        }
        let q = v[k];
        *di = (x - pos(q)).powi(2) + f[q];
    }
    d
}

/// For each grid point, the Euclidean distance (in axis units, spacings
/// `dx`, `dy`) to the nearest point where `unsafe_[k]` holds (infinite if
/// there is none); 0 at unsafe points.
pub fn distance_to_unsafe(unsafe_: &[bool], nx: usize, ny: usize, dx: f64, dy: f64) -> Vec<f64> {
    let mut g: Vec<f64> = unsafe_
        .iter()
        .map(|&u| if u { 0.0 } else { f64::INFINITY })
        .collect();
    // rows, then columns
    for j in 0..ny {
        let row = edt_line(&g[j * nx..(j + 1) * nx], dx);
        g[j * nx..(j + 1) * nx].copy_from_slice(&row);
    }
    for i in 0..nx {
        let col: Vec<f64> = (0..ny).map(|j| g[j * nx + i]).collect();
        let d = edt_line(&col, dy);
        for j in 0..ny {
            g[j * nx + i] = d[j];
        }
    }
    g.into_iter().map(f64::sqrt).collect()
}

/// Integrity of a safe region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integrity {
    /// Safe points over all points.
    pub safe_fraction: f64,
    /// GIM: the safe fraction over the reference's (`None` without one).
    pub global: Option<f64>,
    /// IF: the radius of the largest safe disc (`None` if nothing is
    /// unsafe: unbounded within the grid).
    pub factor: Option<f64>,
    /// LIM: the radius of the largest safe disc centred at the grid point
    /// of the cell holding `centre` (0 if that point is unsafe; `None`
    /// without a centre or with nothing unsafe).
    pub local: Option<f64>,
}

/// The integrity of the points labelled as safe by `safe(label)` (usually
/// [`BasinLabel::is_safe`]: reaching an attractor; an undecided point is
/// then unsafe, since nothing says it stays), against a reference safe fraction (the unforced map's)
/// and around `centre` (slice coordinates `(x, y)`, e.g. the attractor's
/// position).
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for an empty map.
pub fn integrity<const N: usize>(
    map: &BasinMap<N>,
    safe: impl Fn(BasinLabel) -> bool,
    reference_safe_fraction: Option<f64>,
    centre: Option<(f64, f64)>,
) -> Result<Integrity, AnalysisError> {
    let (nx, ny) = (map.slice.x.n, map.slice.y.n);
    let labels = map.labels();
    check_grid(&labels, nx, ny)?;
    let unsafe_: Vec<bool> = labels.iter().map(|&l| !safe(l)).collect();
    let n_safe = unsafe_.iter().filter(|u| !**u).count();
    let safe_fraction = n_safe as f64 / labels.len() as f64;
    let global = reference_safe_fraction
        .filter(|r| *r > 0.0)
        .map(|r| safe_fraction / r);
    let any_unsafe = unsafe_.iter().any(|u| *u);
    let (dx, dy) = (map.slice.x.step(), map.slice.y.step());
    let dist = distance_to_unsafe(&unsafe_, nx, ny, dx, dy);
    let factor = any_unsafe.then(|| dist.iter().copied().fold(0.0, f64::max));
    let local = match (centre, any_unsafe) {
        (Some((cx, cy)), true) => {
            let (i, j) = (map.slice.x.cell_of(cx), map.slice.y.cell_of(cy));
            Some(dist[j * nx + i])
        }
        _ => None,
    };
    Ok(Integrity {
        safe_fraction,
        global,
        factor,
        local,
    })
}
