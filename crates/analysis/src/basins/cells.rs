//! Occupancy cells of section points: the cube a point falls in, its
//! neighbours, and the rule that two samples are one attractor.

use crate::basins::attractor::Cell;
use std::collections::HashSet;

pub(crate) fn cell_of<const N: usize>(x: &[f64; N], side: f64) -> Cell<N> {
    std::array::from_fn(|i| (x[i] / side).floor() as i64)
}

/// The `3^N` cells within one cell (Chebyshev) of `c`, `c` included.
pub(crate) fn neighbours<const N: usize>(c: &Cell<N>) -> impl Iterator<Item = Cell<N>> + '_ {
    (0..3usize.pow(N as u32)).map(move |code| {
        let mut r = code;
        std::array::from_fn(|i| {
            let d = (r % 3) as i64 - 1;
            r /= 3;
            c[i] + d
        })
    })
}

/// The fraction of `a`'s cells that have a cell of `b` within one cell.
pub(crate) fn near_fraction<const N: usize>(a: &[Cell<N>], b: &HashSet<Cell<N>>) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    let near = a
        .iter()
        .filter(|c| neighbours(c).any(|n| b.contains(&n)))
        .count();
    near as f64 / a.len() as f64
}

pub(crate) fn cells_of<const N: usize>(points: &[[f64; N]], side: f64) -> Vec<Cell<N>> {
    let mut cells: Vec<Cell<N>> = points.iter().map(|p| cell_of(p, side)).collect();
    cells.sort_unstable();
    cells.dedup();
    cells
}

/// A set of cells with the number of section points that filled it.
pub(crate) struct CellSet<const N: usize> {
    pub(crate) cells: Vec<Cell<N>>,
    pub(crate) set: HashSet<Cell<N>>,
    pub(crate) points: usize,
}

impl<const N: usize> CellSet<N> {
    pub(crate) fn new(cells: Vec<Cell<N>>, points: usize) -> Self {
        let set = cells.iter().copied().collect();
        Self { cells, set, points }
    }

    /// Saturated: on average every cell was visited at least
    /// [`SATURATION`] times, so the sample covers its support (a periodic
    /// orbit's few cells); an unsaturated sample (a chaotic set seen for a
    /// while) may be a part of a larger set.
    pub(crate) fn saturated(&self) -> bool {
        self.cells.len() * SATURATION <= self.points
    }
}

/// Visits per cell above which a sample covers its support.
pub(crate) const SATURATION: usize = 4;

/// The share of one sample's cells within one cell of another's above
/// which it lies on the other (step 1's `½`).
pub(crate) const NEAR: f64 = 0.5;

/// The rule of step 1 for samples `a` and `b`: with `near(A, B)` the
/// fraction of `A`'s cells within one cell of `B`'s, they are one
/// attractor when `near(a, b) ≥ ½` or `near(b, a) ≥ ½`, and each side that
/// is saturated is also near the other (`near(a, b) ≥ ½` unless `b` is
/// unsaturated, and the other way round). Two saturated samples must
/// cover each other (two periodic orbits stay apart); an unsaturated
/// sample joins a set it lies on (parts of one chaotic set), but a
/// periodic orbit inside a chaotic region does not join it.
pub(crate) fn same_attractor<const N: usize>(a: &CellSet<N>, b: &CellSet<N>) -> bool {
    let ab = near_fraction(&a.cells, &b.set) >= NEAR;
    let ba = near_fraction(&b.cells, &a.set) >= NEAR;
    match (ab, ba) {
        (true, true) => true,
        // `a` lies on `b`, which does not cover `a`: a piece of it
        (true, false) => !a.saturated(),
        (false, true) => !b.saturated(),
        (false, false) => false,
    }
}

/// Whether a run's tail is recurrent, the certificate that it is on an
/// attractor (step 3 of the module docs of [`map`](mod@crate::basins::map)):
/// it revisits its cells (saturated: at least [`SATURATION`] points per
/// occupied cell on average) and it has settled (its last half lies on
/// its first: a share of at least [`NEAR`] of the cells of its last
/// `⌈n/2⌉` points are within one cell of those of its first `⌊n/2⌋`). A
/// slow drift may revisit its cells but moves on; a spiral still winding
/// in does not revisit them.
pub(crate) fn recurrent<const N: usize>(points: &[[f64; N]], side: f64) -> bool {
    if cells_of(points, side).len() * SATURATION > points.len() {
        return false;
    }
    let (first, last) = points.split_at(points.len() / 2);
    let first: HashSet<Cell<N>> = cells_of(first, side).into_iter().collect();
    near_fraction(&cells_of(last, side), &first) >= NEAR
}

/// The means, then the standard deviations, of each component over
/// `points` (the feature vector of [`FeatureMatching`](crate::FeatureMatching)).
pub fn features<const N: usize>(points: &[[f64; N]]) -> Vec<f64> {
    let n = points.len().max(1) as f64;
    let mean: [f64; N] = std::array::from_fn(|i| points.iter().map(|p| p[i]).sum::<f64>() / n);
    let spread =
        (0..N).map(|i| (points.iter().map(|p| (p[i] - mean[i]).powi(2)).sum::<f64>() / n).sqrt());
    mean.iter().copied().chain(spread).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` section points going round a circle of radius 1 with period
    /// `p` points, the centre drifting by `drift` per point.
    fn tail(n: usize, p: usize, drift: f64) -> Vec<[f64; 2]> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * (k % p) as f64 / p as f64;
                [a.cos() + drift * k as f64, a.sin()]
            })
            .collect()
    }

    #[test]
    fn a_periodic_tail_is_recurrent_and_a_drifting_one_is_not() {
        // a period-5 orbit: 5 cells, 40 visits each
        assert!(recurrent(&tail(200, 5, 0.0), 0.1));
        // the same drifting 2 cells over the tail: still settled
        assert!(recurrent(&tail(200, 5, 0.001), 0.1));
        // drifting 8 cells: saturated (≈ 4 visits per cell), but its
        // last half has left its first half's cells
        let drifting = tail(200, 5, 0.004);
        assert!(cells_of(&drifting, 0.1).len() * SATURATION <= drifting.len());
        assert!(!recurrent(&drifting, 0.1));
        // a quasi-periodic tail that never revisits a cell
        assert!(!recurrent(&tail(200, 200, 0.0), 0.001));
        // too short to say
        assert!(!recurrent(&tail(1, 1, 0.0), 0.1));
    }
}
