//! The minimally augmented test functions of fold, period-doubling and
//! Neimark–Sacker points of a period-`k` orbit: the singular matrix of
//! each, its bordering and the test function `g` with its two null
//! vectors (pure linear algebra; the segment matrices come from the
//! caller).
//!
//! # Method
//! Minimally augmented systems (Govaerts, *Numerical Methods for
//! Bifurcations of Dynamical Equilibria*, SIAM 2000, §4.3; Kuznetsov,
//! *Elements of Applied Bifurcation Theory*, 3rd ed., §10.3.2 for maps):
//! the bifurcation is the singularity of a matrix `J` built from the
//! segment matrices `A_0, …, A_{n−1}` of the shooting unknowns:
//!
//! | kind | `J` | singular when |
//! |---|---|---|
//! | fold | the shooting Jacobian, `A_i` on the block diagonal, `−I` on the cyclic superdiagonal | `det(M − I) = 0` |
//! | period doubling | the same with `+I` in the wrap-around block (row `n − 1`, column `0`) | `det(M + I) = 0` |
//! | Neimark–Sacker | `C₂(M) − I`, `C₂` the second compound of `M = A_{n−1} ⋯ A_0` | `μ_i μ_j = 1` for a pair |
//!
//! (`J v = 0` with the wrap `∓I` chains `v_{i+1} = A_i v_i` to `M v_0 =
//! ±v_0`; the eigenvalues of `C₂(M)` are the products `μ_i μ_j`, `i < j`.)
//! With bordering vectors `b` (near the left null vector of `J`) and `c`
//! (near the right one) the bordered matrix `K = [[J, b], [cᵀ, 0]]` is
//! regular at the bifurcation, and `g` is defined by `K [v; g] = [0; 1]`:
//! a smooth function that vanishes exactly where `J` is singular, with
//! `v` the right null vector there. Its derivative in any quantity `z`
//! that `J` depends on is `g_z = −wᵀ J_z v` with `Kᵀ [w; h] = [0; 1]`, so
//! for the fold and the doubling `g_{x_i} = −H_iᵀ w_i` with `H_i =
//! ∂A_i/∂x_i · v_i` (one directional derivative of a segment matrix per
//! segment).

use crate::base::linsolve::solve_dyn;
use crate::periodic::bifurcation_points::BifurcationKind;
use crate::periodic::monodromy::{identity, mat_mul};

/// The bordering vectors of `K`: `b` the last column, `c` the last row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Border {
    pub(crate) b: Vec<f64>,
    pub(crate) c: Vec<f64>,
}

/// `g` with the right (`v`) and left (`w`) vectors of the bordered solves.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TestValue {
    pub(crate) g: f64,
    pub(crate) v: Vec<f64>,
    pub(crate) w: Vec<f64>,
}

/// `A_{n−1} ⋯ A_0`.
pub(crate) fn product<const N: usize>(segs: &[[[f64; N]; N]]) -> [[f64; N]; N] {
    segs.iter().fold(identity(), |m, a| mat_mul(a, &m))
}

/// The second compound matrix `C₂(m)`: rows and columns indexed by the
/// pairs `p < q` in lexicographic order, entries the 2 × 2 minors.
pub(crate) fn second_compound<const N: usize>(m: &[[f64; N]; N]) -> Vec<Vec<f64>> {
    let pairs: Vec<(usize, usize)> = (0..N)
        .flat_map(|p| (p + 1..N).map(move |q| (p, q)))
        .collect();
    pairs
        .iter()
        .map(|&(p, q)| {
            pairs
                .iter()
                .map(|&(r, s)| m[p][r] * m[q][s] - m[p][s] * m[q][r])
                .collect()
        })
        .collect()
}

/// The singular matrix `J` of `kind` (module docs) from the segment
/// matrices (one, the `k`-period matrix, for single shooting).
///
/// # Panics
/// Never for the three kinds of a curve; a branch point or pitchfork is
/// treated as a fold.
pub(crate) fn test_matrix<const N: usize>(
    kind: BifurcationKind,
    segs: &[[[f64; N]; N]],
) -> Vec<Vec<f64>> {
    if kind == BifurcationKind::NeimarkSacker {
        let mut c = second_compound(&product(segs));
        for (i, row) in c.iter_mut().enumerate() {
            row[i] -= 1.0;
        }
        return c;
    }
    let wrap = if kind == BifurcationKind::PeriodDoubling {
        1.0
    } else {
        -1.0
    };
    let n = segs.len();
    let mut rows = vec![vec![0.0; n * N]; n * N];
    for (s, a) in segs.iter().enumerate() {
        let next = (s + 1) % n;
        let unit = if next == 0 { wrap } else { -1.0 };
        for i in 0..N {
            let row = &mut rows[s * N + i];
            row[s * N..s * N + N].copy_from_slice(&a[i]);
            row[next * N + i] += unit;
        }
    }
    rows
}

/// `g`, `v` and `w` of `J` bordered by `border` (module docs); `None` if
/// `K` is singular.
pub(crate) fn test_value(j: &[Vec<f64>], border: &Border) -> Option<TestValue> {
    let d = j.len();
    let mut k: Vec<Vec<f64>> = j
        .iter()
        .zip(&border.b)
        .map(|(row, b)| {
            let mut r = row.clone();
            r.push(*b);
            r
        })
        .collect();
    let mut last = border.c.clone();
    last.push(0.0);
    k.push(last);
    let kt: Vec<Vec<f64>> = (0..=d).map(|c| k.iter().map(|r| r[c]).collect()).collect();
    let mut e = vec![0.0; d + 1];
    e[d] = 1.0;
    let x = solve_dyn(k, e.clone())?;
    let y = solve_dyn(kt, e)?;
    Some(TestValue {
        g: x[d],
        v: x[..d].to_vec(),
        w: y[..d].to_vec(),
    })
}

/// Bordering vectors for a nearly singular `J`: its approximate right and
/// left null vectors by three steps of inverse iteration (shifted by
/// `10⁻⁹` of its largest entry so that an exactly singular `J` is
/// solvable), unit length.
pub(crate) fn initial_border(j: &[Vec<f64>]) -> Option<Border> {
    let d = j.len();
    let big = j.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let sigma = 1e-9 * big.max(1e-300);
    let shifted = |t: bool| -> Vec<Vec<f64>> {
        (0..d)
            .map(|r| {
                (0..d)
                    .map(|c| {
                        let v = if t { j[c][r] } else { j[r][c] };
                        if r == c { v + sigma } else { v }
                    })
                    .collect()
            })
            .collect()
    };
    let null = |t: bool| -> Option<Vec<f64>> {
        let mut v: Vec<f64> = (0..d).map(|i| 1.0 + 0.1 * i as f64).collect();
        for _ in 0..3 {
            let x = solve_dyn(shifted(t), v)?;
            let n = x.iter().map(|a| a * a).sum::<f64>().sqrt();
            if !(n.is_finite() && n > 0.0) {
                return None;
            }
            v = x.iter().map(|a| a / n).collect();
        }
        Some(v)
    };
    Some(Border {
        c: null(false)?,
        b: null(true)?,
    })
}

/// The bordering of the next step: `b = w / |w|`, `c = v / |v|` (the
/// null vectors at the converged point keep `K` well conditioned as the
/// curve moves).
pub(crate) fn updated_border(t: &TestValue) -> Option<Border> {
    let unit = |x: &[f64]| -> Option<Vec<f64>> {
        let n = x.iter().map(|a| a * a).sum::<f64>().sqrt();
        (n.is_finite() && n > 0.0).then(|| x.iter().map(|a| a / n).collect())
    };
    Some(Border {
        b: unit(&t.w)?,
        c: unit(&t.v)?,
    })
}

/// `−wᵀ (ΔJ) v` for a change `ΔJ` of the segment matrices only: the
/// directional derivative of `g` of a fold or doubling, `deltas[i]` the
/// change of `A_i` (module docs).
pub(crate) fn rank_one_derivative<const N: usize>(t: &TestValue, deltas: &[[[f64; N]; N]]) -> f64 {
    let mut s = 0.0;
    for (i, d) in deltas.iter().enumerate() {
        let (w, v) = (&t.w[i * N..(i + 1) * N], &t.v[i * N..(i + 1) * N]);
        for (wr, row) in w.iter().zip(d) {
            s += wr * row.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
        }
    }
    -s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_compound_has_the_pair_products_as_eigenvalues() {
        // diagonal: C₂ is diagonal with the products
        let m = [[2.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 5.0]];
        let c = second_compound(&m);
        assert_eq!(
            c,
            vec![
                vec![6.0, 0.0, 0.0],
                vec![0.0, 10.0, 0.0],
                vec![0.0, 0.0, 15.0]
            ]
        );
    }

    #[test]
    fn block_test_matrices_are_singular_exactly_at_plus_and_minus_one() {
        // M = A1 A0 with eigenvalues 1 and 0.25: fold matrix singular,
        // doubling matrix not
        let a0 = [[2.0, 0.0], [0.0, 0.5]];
        let a1 = [[0.5, 0.0], [0.0, 0.5]];
        let segs = [a0, a1];
        let det = |j: &[Vec<f64>]| {
            let border = Border {
                b: vec![1.0, 0.0, 1.0, 0.0],
                c: vec![1.0, 0.0, 0.0, 0.0],
            };
            test_value(j, &border).unwrap().g
        };
        assert!(det(&test_matrix(BifurcationKind::Fold, &segs)).abs() < 1e-15);
        assert!(det(&test_matrix(BifurcationKind::PeriodDoubling, &segs)).abs() > 0.1);
        let flip = [[[-1.0, 0.0], [0.0, 0.3]]];
        assert!(det(&test_matrix(BifurcationKind::PeriodDoubling, &flip)[..]).abs() < 1e-15);
    }

    #[test]
    fn the_gradient_formula_matches_a_difference_of_g() {
        let a = [[0.9, 0.2], [-0.1, 0.7]];
        let border = initial_border(&test_matrix(BifurcationKind::Fold, &[a])).unwrap();
        let g = |m: [[f64; 2]; 2]| {
            test_value(&test_matrix(BifurcationKind::Fold, &[m]), &border).unwrap()
        };
        let t = g(a);
        let d = [[0.3, -0.2], [0.5, 0.1]];
        let h = 1e-6;
        let plus = std::array::from_fn(|r| std::array::from_fn(|c| a[r][c] + h * d[r][c]));
        let minus = std::array::from_fn(|r| std::array::from_fn(|c| a[r][c] - h * d[r][c]));
        let fd = (g(plus).g - g(minus).g) / (2.0 * h);
        assert!((rank_one_derivative(&t, &[d]) - fd).abs() < 1e-8 * fd.abs().max(1.0));
    }
}
