//! A codimension-two point refined inside the continuation step that
//! brackets it.
//!
//! # Method
//! The step from a converged point `z` along its tangent `τ` to arclength
//! `h` brackets a sign change of a test function `ψ` (a secondary test of
//! [`codim2`](crate::periodic::two_parameter::codim2), or for a cusp the
//! component `⟨t_ab(σ), t_ab(z)⟩` of the tangent's parameter part along
//! the step's first one). It is located by the Illinois variant of regula
//! falsi (Dowell & Jarratt 1971) in `σ ∈ [0, h]`, each trial the corrected
//! point of the predictor `z + σ τ` (the corrector of the step, same
//! border), until the bracket is at most [`LOCATE_TOL`] wide (at most 40
//! trials). The bracket's width in arclength bounds the point's error in
//! the parameter plane (the plane's share of the arclength is at most all
//! of it), also near a cusp, where the plane's chord is quadratically
//! shorter than the arc.

use crate::periodic::shooting::displaced;
use crate::periodic::strobe::StrobeGrid;
use crate::periodic::two_parameter::corrector::Point;
use crate::periodic::two_parameter::curve_point::CurvePoint;
use crate::periodic::two_parameter::defining::Border;
use crate::periodic::two_parameter::evaluate::Family;
use crate::system::traits::Jacobian;

/// The width in arclength a bracket is refined to.
pub const LOCATE_TOL: f64 = 1e-5;

/// The test `ψ` of a trial: `None` if it cannot be evaluated there.
pub(crate) type Test<'t, const N: usize> = dyn Fn(&Point<N>, &CurvePoint<N>) -> Option<f64> + 't;

/// The located point and its error bound (module docs): the step from
/// `cur` along `tau` of length `h`, `psi = (ψ(0), ψ(h))` of opposite
/// signs. `None` if a trial fails to converge.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine<F, S, const N: usize>(
    fam: &Family<'_, F, N>,
    base: &StrobeGrid,
    cur: &Point<N>,
    tau: &[f64],
    h: f64,
    border: &Border,
    psi: (f64, f64),
    test: &Test<'_, N>,
) -> Option<(CurvePoint<N>, f64)>
where
    F: Fn(f64, f64) -> S,
    S: Jacobian<N>,
{
    let n = tau.len();
    let (mut lo, mut hi) = (0.0, h);
    let (mut flo, mut fhi) = psi;
    let mut last: Option<CurvePoint<N>> = None;
    // which end moved last: the Illinois halving of the other end's value
    let mut side = 0i8;
    for _ in 0..40 {
        if hi - lo <= LOCATE_TOL {
            break;
        }
        let w = hi - lo;
        let sigma = ((lo * fhi - hi * flo) / (fhi - flo)).clamp(lo + 0.01 * w, hi - 0.01 * w);
        let pred = (
            displaced(&cur.xs, tau, sigma),
            cur.a + sigma * tau[n - 2],
            cur.b + sigma * tau[n - 1],
        );
        let pt = fam.correct(base, pred, tau, border).ok()?;
        let cp = fam.curve_point(&pt).ok()?;
        let f = test(&pt, &cp)?;
        if f == 0.0 {
            return Some((cp, 0.0));
        }
        if f * flo > 0.0 {
            lo = sigma;
            flo = f;
            if side == 1 {
                fhi *= 0.5;
            }
            side = 1;
        } else {
            hi = sigma;
            fhi = f;
            if side == -1 {
                flo *= 0.5;
            }
            side = -1;
        }
        last = Some(cp);
    }
    last.map(|cp| (cp, hi - lo))
}
