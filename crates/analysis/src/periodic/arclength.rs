//! The weighted arclength of a continuation's unknowns, shared by the
//! one-parameter branches ([`crate::periodic::continuation`]) and the
//! two-parameter curves ([`crate::periodic::two_parameter`]).
//!
//! The unknowns `z = (X, p₁, …, p_m)` hold `n_pts` section points of `N`
//! coordinates each, then the `m` free parameters. The inner product
//! weighs every section coordinate `1 / n_pts` and every parameter `1`,
//!
//! ```text
//! ⟨a, b⟩_w = (1 / n_pts) Σ_{i < n_pts·N} aᵢ bᵢ + Σ_{i ≥ n_pts·N} aᵢ bᵢ,
//! ```
//!
//! so that a step `ds` moves a multiple-shooting branch (`n_pts = k`) as far
//! as a single-shooting one (`n_pts = 1`).

/// `(X, p₁, …, p_m)` flattened.
pub(crate) fn flat<const N: usize>(xs: &[[f64; N]], params: &[f64]) -> Vec<f64> {
    let mut z: Vec<f64> = xs.iter().flatten().copied().collect();
    z.extend_from_slice(params);
    z
}

/// The row `⟨τ, ·⟩_w` of the arclength condition: each section coordinate
/// of `tau` times `1 / n_pts`, the last `n_params` entries as they are.
pub(crate) fn weighted_row(tau: &[f64], n_pts: usize, n_params: usize) -> Vec<f64> {
    let n = tau.len() - n_params;
    let w = 1.0 / n_pts as f64;
    tau.iter()
        .enumerate()
        .map(|(i, v)| if i < n { w * v } else { *v })
        .collect()
}

/// The weighted inner product `⟨a, b⟩_w` (module docs).
pub(crate) fn dot_w(a: &[f64], b: &[f64], n_pts: usize, n_params: usize) -> f64 {
    let n = a.len() - n_params;
    let w = 1.0 / n_pts as f64;
    w * (0..n).map(|i| a[i] * b[i]).sum::<f64>() + (n..a.len()).map(|i| a[i] * b[i]).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_the_section_points_by_their_number() {
        let xs = [[1.0, 2.0], [3.0, 4.0]];
        let z = flat(&xs, &[5.0, 6.0]);
        assert_eq!(z, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(weighted_row(&z, 2, 2), vec![0.5, 1.0, 1.5, 2.0, 5.0, 6.0]);
        // (1 + 4 + 9 + 16) / 2 + 25 + 36
        assert_eq!(dot_w(&z, &z, 2, 2), 76.0);
        // one parameter: (1 + 4 + 9 + 16 + 25) / 2 + 36
        assert_eq!(dot_w(&z, &z, 2, 1), 63.5);
    }
}
