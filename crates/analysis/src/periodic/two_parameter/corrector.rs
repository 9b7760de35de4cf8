//! The corrector of a two-parameter curve: a converged point, Newton on
//! the augmented system with the arclength condition, the tangent, and the
//! curve point (orbit, multipliers) of a converged point.

use crate::base::linsolve::solve_dyn;
use crate::periodic::arclength::{dot_w, flat, weighted_row};
use crate::periodic::bifurcation_points::BifurcationKind;
use crate::periodic::continuation::corrector::Fail;
use crate::periodic::periodic_orbit::PeriodicOrbit;
use crate::periodic::shooting::{displaced, norm};
use crate::periodic::strobe::StrobeGrid;
use crate::periodic::two_parameter::codim2::{critical_indices, is_neutral_saddle};
use crate::periodic::two_parameter::curve_point::CurvePoint;
use crate::periodic::two_parameter::defining::Border;
use crate::periodic::two_parameter::evaluate::{Eval, Family};
use crate::periodic::winding::shift_for;
use crate::system::traits::Jacobian;

/// A converged point with what the next step needs.
pub(crate) struct Point<const N: usize> {
    pub(crate) xs: Vec<[f64; N]>,
    pub(crate) a: f64,
    pub(crate) b: f64,
    pub(crate) e: Eval<N>,
    pub(crate) rows: Vec<Vec<f64>>,
    pub(crate) iterations: usize,
}

impl<F, S, const N: usize> Family<'_, F, N>
where
    F: Fn(f64, f64) -> S,
    S: Jacobian<N>,
{
    pub(crate) fn grid_at(&self, a: f64, b: f64) -> Result<StrobeGrid, Fail<N>> {
        StrobeGrid::new(&(self.make)(a, b), &self.opts.continuation.orbit.strobe)
            .map_err(Fail::Invalid)
    }

    /// Newton on `F = 0`, `⟨τ, z − z_pred⟩ = 0` (weighted) from `z_pred`.
    pub(crate) fn correct(
        &self,
        base: &StrobeGrid,
        pred: (Vec<[f64; N]>, f64, f64),
        tau: &[f64],
        border: &Border,
    ) -> Result<Point<N>, Fail<N>> {
        let o = &self.opts.continuation;
        let z_pred = flat(&pred.0, &[pred.1, pred.2]);
        let (mut xs, mut a, mut b) = pred;
        let mut small = false;
        let mut r = f64::NAN;
        for it in 0..=o.corrector_max_iter {
            let e = self.eval(base, &xs, a, b, border)?;
            let mut f = e.g.clone();
            f.push(e.test.g);
            r = norm(&f);
            let rows = self.rows(&e);
            if r <= o.orbit.residual_tol || (small && r <= 1e3 * o.orbit.residual_tol) {
                return Ok(Point {
                    xs,
                    a,
                    b,
                    e,
                    rows,
                    iterations: it,
                });
            }
            if it == o.corrector_max_iter || !r.is_finite() {
                break;
            }
            let z = flat(&xs, &[a, b]);
            let dz: Vec<f64> = z.iter().zip(&z_pred).map(|(x, y)| x - y).collect();
            let mut m = rows;
            m.push(weighted_row(tau, self.n_pts, 2));
            let mut rhs: Vec<f64> = f.iter().map(|v| -v).collect();
            rhs.push(-dot_w(tau, &dz, self.n_pts, 2));
            let d = solve_dyn(m, rhs).ok_or(Fail::Singular)?;
            let n = d.len();
            xs = displaced(&xs, &d, 1.0);
            a += d[n - 2];
            b += d[n - 1];
            let size = norm(&flat(&xs, &[a, b]));
            small = norm(&d) <= o.orbit.step_tol * (1.0 + size);
        }
        Err(Fail::NoConvergence(r))
    }

    /// The unit tangent (weighted norm) at a point, oriented along `prev`.
    pub(crate) fn tangent(&self, pt: &Point<N>, prev: &[f64]) -> Option<Vec<f64>> {
        let mut m = pt.rows.clone();
        m.push(weighted_row(prev, self.n_pts, 2));
        let mut rhs = vec![0.0; m.len()];
        rhs[m.len() - 1] = 1.0;
        let mut t = solve_dyn(m, rhs)?;
        let n = dot_w(&t, &t, self.n_pts, 2).sqrt();
        let s = if dot_w(&t, prev, self.n_pts, 2) < 0.0 {
            -1.0 / n
        } else {
            1.0 / n
        };
        t.iter_mut().for_each(|v| *v *= s);
        Some(t)
    }

    /// The curve point of a converged point.
    pub(crate) fn curve_point(&self, pt: &Point<N>) -> Result<CurvePoint<N>, Fail<N>> {
        let o = &self.opts.continuation.orbit;
        let shift = shift_for(&(self.make)(pt.a, pt.b), &o.winding).map_err(Fail::Invalid)?;
        let orbit =
            PeriodicOrbit::from_monodromy(pt.e.mono.clone(), o, &shift, pt.iterations, pt.e.grid)
                .map_err(|_| Fail::Singular)?;
        let mu = &orbit.multipliers;
        let crit = critical_indices(self.kind, mu);
        let critical = crit
            .iter()
            .map(|&i| mu[i])
            .find(|z| z.im >= 0.0)
            .unwrap_or(mu[crit[0]]);
        let neutral_saddle =
            self.kind == BifurcationKind::NeimarkSacker && is_neutral_saddle(mu, &crit);
        let others_stable = (0..mu.len())
            .filter(|i| !crit.contains(i))
            .all(|i| mu[i].abs() < 1.0);
        Ok(CurvePoint {
            a: pt.a,
            b: pt.b,
            critical,
            neutral_saddle,
            others_stable,
            orbit,
        })
    }
}
