//! The discretisation error of each Feigenbaum ratio of a cascade: the
//! ladder errors of its three doublings propagated to first order.
//!
//! For `δ_n = A / B`, `A = p_n − p_{n−1}`, `B = p_{n+1} − p_n`, with
//! errors `e_i` on the doubling values (each the larger of the spread of
//! its point over the integrator ladder, [`crate::compute::point_ladders`],
//! and the tolerance it was located to, `locate_tol · |p|`), the bound is
//! `|∂δ/∂p_{n−1}| e_{n−1} + |∂δ/∂p_n| e_n + |∂δ/∂p_{n+1}| e_{n+1}` with
//! `∂δ/∂p_{n−1} = −1/B`, `∂δ/∂p_n = 1/B + A/B²`, `∂δ/∂p_{n+1} = −A/B²`
//! (the linear bound, not the quadrature sum: the three errors come from
//! the same integrator and need not be independent). A doubling without a
//! ladder leaves its ratios without an error (`None`).

use analysis::BifurcationKind;
use model::Variant;

use super::TableData;
use crate::compute::branches::{same_value, CascadeRun, PanelBranches};

/// The ladder spread of the doubling of period `k → 2k` at `p` on `pb`.
fn spread(data: &TableData, variant: Variant, pb: &PanelBranches, k: usize, p: f64) -> Option<f64> {
    let index = pb.detected.iter().position(|d| {
        d.point.kind == BifurcationKind::PeriodDoubling
            && d.point.orbit.period == k
            && same_value(d.point.p, p)
    })?;
    let l = data
        .ladders
        .iter()
        .find(|l| l.variant == variant && l.parameter == pb.name && l.index == index)?;
    let located = analysis::ContinuationOptions::default().locate_tol * p.abs();
    Some(l.study.quantities.first()?.spread?.max(located))
}

/// The error bound of each of `c`'s Feigenbaum ratios (module docs).
pub(super) fn ratio_errors(
    data: &TableData,
    variant: Variant,
    pb: &PanelBranches,
    c: &CascadeRun,
) -> Vec<Option<f64>> {
    let e: Vec<Option<f64>> = c
        .doublings
        .iter()
        .map(|&(k, p)| spread(data, variant, pb, k, p))
        .collect();
    let p: Vec<f64> = c.doublings.iter().map(|d| d.1).collect();
    bounds(&p, &e)
}

/// The bound of every ratio of the doubling values `p` with errors `e`.
fn bounds(p: &[f64], e: &[Option<f64>]) -> Vec<Option<f64>> {
    (1..p.len().saturating_sub(1))
        .map(|n| {
            let (a, b) = (p[n] - p[n - 1], p[n + 1] - p[n]);
            Some(
                (1.0 / b).abs() * e[n - 1]?
                    + (1.0 / b + a / (b * b)).abs() * e[n]?
                    + (a / (b * b)).abs() * e[n + 1]?,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::bounds;

    #[test]
    fn the_linear_bound_of_a_ratio() {
        // p = 0, 1, 1.25: δ = 4; errors 0.01 each: |−1/B| = 4,
        // |1/B + A/B²| = 20, |A/B²| = 16, so 0.4
        let b = bounds(&[0.0, 1.0, 1.25], &[Some(0.01); 3]);
        assert_eq!(b.len(), 1);
        assert!((b[0].unwrap() - 0.4).abs() < 1e-12);
        // four doublings, two ratios; a missing error leaves both of the
        // ratios it enters without a bound
        let b = bounds(
            &[0.0, 1.0, 1.25, 1.3],
            &[Some(0.0), None, Some(0.0), Some(0.0)],
        );
        assert_eq!(b, [None, None]);
        assert!(bounds(&[0.0, 1.0], &[Some(0.0); 2]).is_empty());
    }
}
