//! Dense solve of a small linear system (Newton steps): fixed-size for the
//! `N × N` Newton systems, dynamically sized for the bordered `(N + 1) ×
//! (N + 1)` ones of continuation; one elimination behind both.

/// Solve `a x = b` by Gaussian elimination with partial pivoting.
/// `None` if `a` is singular to working precision (a pivot below
/// `1e-14 · max|a_ij|`) or has non-finite entries.
pub(crate) fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    let mut x = [0.0; N];
    eliminate(&mut a, &mut b, &mut x).then_some(x)
}

/// [`solve`] for a square system of any size given as rows.
pub(crate) fn solve_dyn(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let mut x = vec![0.0; b.len()];
    eliminate(&mut a, &mut b, &mut x).then_some(x)
}

/// Gaussian elimination with partial pivoting of `a x = b` (rows of `a`
/// and `b` permuted and reduced in place), the solution written to `x`;
/// false if singular to working precision or not finite.
fn eliminate<R: AsRef<[f64]> + AsMut<[f64]>>(a: &mut [R], b: &mut [f64], x: &mut [f64]) -> bool {
    let n = b.len();
    let scale = a
        .iter()
        .flat_map(|r| r.as_ref())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    if !scale.is_finite() || scale == 0.0 {
        return false;
    }
    for col in 0..n {
        let Some(piv) = (col..n).max_by(|&i, &j| {
            a[i].as_ref()[col]
                .abs()
                .total_cmp(&a[j].as_ref()[col].abs())
        }) else {
            return false;
        };
        if a[piv].as_ref()[col].abs() <= 1e-14 * scale {
            return false;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        let (above, below) = a.split_at_mut(col + 1);
        let pivot_row = above[col].as_ref();
        for (r, row) in below.iter_mut().enumerate() {
            let row = row.as_mut();
            let m = row[col] / pivot_row[col];
            for k in col..n {
                row[k] -= m * pivot_row[k];
            }
            b[col + 1 + r] -= m * b[col];
        }
    }
    for row in (0..n).rev() {
        let r = a[row].as_ref();
        let s: f64 = (row + 1..n).map(|k| r[k] * x[k]).sum();
        x[row] = (b[row] - s) / r[row];
    }
    x.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::{solve, solve_dyn};

    #[test]
    fn solves_a_system_needing_a_pivot() {
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        let x = solve(a, [5.0, 3.0, 6.0]).unwrap();
        for (v, e) in x.iter().zip([1.4, 1.6, 1.8]) {
            assert!((v - e).abs() < 1e-14, "{x:?}");
        }
    }

    #[test]
    fn singular_and_non_finite_are_none() {
        assert!(solve([[1.0, 2.0], [2.0, 4.0]], [1.0, 2.0]).is_none());
        assert!(solve([[f64::NAN, 0.0], [0.0, 1.0]], [1.0, 2.0]).is_none());
    }

    #[test]
    fn the_sized_and_the_dynamic_solve_are_one_elimination() {
        let a = [
            [2.0, -1.0, 0.5, 3.0],
            [1e-3, 4.0, 1.0, -2.0],
            [7.0, 0.25, -3.0, 1.0],
            [1.0, 1.0, 1.0, 1e-2],
        ];
        let b = [0.1, -2.0, 3.5, 1.0];
        let fixed = solve(a, b).unwrap();
        let dynamic = solve_dyn(a.iter().map(|r| r.to_vec()).collect(), b.to_vec()).unwrap();
        assert_eq!(fixed.to_vec(), dynamic);
        assert!(solve_dyn(vec![vec![1.0, 2.0], vec![2.0, 4.0]], vec![1.0, 2.0]).is_none());
    }
}
