//! A bifurcation located between two branch points: the Illinois variant
//! of regula falsi in arclength on a test function (see
//! [`crate::periodic::bifurcation_points`]).

use crate::periodic::arclength::{dot_w, flat};
use crate::periodic::bifurcation_points::{
    BifurcationKind, BifurcationPoint, TestFunctions, flip_vector, mul,
};
use crate::periodic::continuation::corrector::{Point, Problem};
use crate::periodic::periodic_orbit::PeriodicOrbit;
use crate::periodic::shooting::displaced;
use crate::periodic::strobe::StrobeGrid;
use crate::system::traits::Jacobian;

/// The locator's corrector may take this many times `corrector_max_iter`
/// iterations: its points approach the bifurcation, where at a branch point
/// the bordered Jacobian is singular and Newton converges only linearly (a
/// pitchfork on the printed model's ω branch, at 0.8705, is not located
/// within the corrector's 8).
const LOCATE_ITER_FACTOR: usize = 4;

/// Locate a zero of the test function of `kind` on the step from `a`
/// (tangent `tau`) to `b` of arclength about `ds`; `None` if a corrector
/// failed or the zero is a neutral saddle.
pub(crate) fn locate_between<F, S, const N: usize>(
    pb: &Problem<'_, F, N>,
    base: &StrobeGrid,
    a: &Point<N>,
    tau: &[f64],
    ds: f64,
    b: &Point<N>,
    kind: BifurcationKind,
) -> Option<BifurcationPoint<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    let tol = pb.opts.locate_tol;
    // arclength of b along the predictor (ds for an ordinary step)
    let n_pts = a.xs.len();
    let (za, zb) = (flat(&a.xs, &[a.p]), flat(&b.xs, &[b.p]));
    let dz: Vec<f64> = zb.iter().zip(&za).map(|(x, y)| x - y).collect();
    let s_b = dot_w(tau, &dz, n_pts, 1);
    let dim = tau.len() - 1;
    let s_b = if s_b.is_finite() && s_b > 0.0 {
        s_b
    } else {
        ds
    };
    let at = |s: f64| -> Option<(Point<N>, PeriodicOrbit<N>, f64)> {
        let pred = (displaced(&a.xs, tau, s), a.p + s * tau[dim]);
        // near a branch point the bordered Jacobian is nearly singular and
        // Newton converges only linearly along the critical direction
        let pt = pb
            .correct_within(
                base,
                pred,
                tau,
                LOCATE_ITER_FACTOR * pb.opts.corrector_max_iter,
            )
            .ok()?;
        let orbit = pb.branch_point(&pt).ok()?.orbit;
        let psi = TestFunctions::of(&orbit.multipliers).get(kind);
        Some((pt, orbit, psi))
    };
    let mut lo = (0.0, at(0.0)?);
    let mut hi = (s_b, at(s_b)?);
    if lo.1.2 * hi.1.2 > 0.0 {
        return None;
    }
    let tau_p = tau[dim].abs();
    let mut side = 0i8;
    for _ in 0..100 {
        let w = hi.0 - lo.0;
        let p_scale = lo.1.0.p.abs().max(1e-12);
        if w * (tau_p + w) <= tol * p_scale || lo.1.2 == 0.0 || hi.1.2 == 0.0 {
            break;
        }
        let (fl, fh) = (lo.1.2, hi.1.2);
        let mut s = lo.0 - fl * w / (fh - fl);
        if !(s > lo.0 && s < hi.0) {
            s = 0.5 * (lo.0 + hi.0);
        }
        let mid = at(s)?;
        if mid.2 * fl > 0.0 {
            lo = (s, mid);
            if side == -1 {
                hi.1.2 *= 0.5;
            }
            side = -1;
        } else {
            hi = (s, mid);
            if side == 1 {
                lo.1.2 *= 0.5;
            }
            side = 1;
        }
    }
    // the end with the smaller |ψ| (re-evaluated: Illinois halves the stored ones)
    let (pt, orbit) = {
        let (pl, ol, _) = lo.1;
        let (ph, oh, _) = hi.1;
        let psi = |o: &PeriodicOrbit<N>| TestFunctions::of(&o.multipliers).get(kind).abs();
        if psi(&ol) <= psi(&oh) {
            (pl, ol)
        } else {
            (ph, oh)
        }
    };
    let mu = &orbit.multipliers;
    let nearest_real = |target: f64| {
        mu.iter()
            .copied()
            .filter(|z| z.im == 0.0)
            .min_by(|x, y| (x.re - target).abs().total_cmp(&(y.re - target).abs()))
    };
    let (critical, eigenvector) = match kind {
        BifurcationKind::Fold => (nearest_real(1.0)?, None),
        BifurcationKind::BranchPoint | BifurcationKind::Pitchfork => {
            let c = nearest_real(1.0)?;
            (c, flip_vector(&orbit.monodromy, c.re))
        }
        BifurcationKind::PeriodDoubling => {
            let c = nearest_real(-1.0)?;
            (c, flip_vector(&orbit.monodromy, c.re))
        }
        BifurcationKind::NeimarkSacker => {
            let mut best: Option<(f64, usize, usize)> = None;
            for i in 0..mu.len() {
                for j in i + 1..mu.len() {
                    let m = mul(mu[i], mu[j]);
                    let d = (m.re - 1.0).hypot(m.im);
                    if best.is_none_or(|b| d < b.0) {
                        best = Some((d, i, j));
                    }
                }
            }
            let (_, i, j) = best?;
            if mu[i].im == 0.0 || mu[j].im == 0.0 {
                return None; // a neutral saddle
            }
            (if mu[i].im > 0.0 { mu[i] } else { mu[j] }, None)
        }
    };
    Some(BifurcationPoint {
        kind,
        p: pt.p,
        critical,
        eigenvector,
        orbit,
    })
}
