//! Local maxima of one component of a sampled trajectory, located between
//! the samples.
//!
//! # Method
//! A sample `x_k(t_j)` with `x_k(t_{j−1}) < x_k(t_j) ≥ x_k(t_{j+1})`
//! brackets a maximum of the component `x_k`. Its derivative
//! `ẋ_k = f_k(t, x)` (one call of [`OdeSystem::rhs`]) picks the step
//! interval where `ẋ_k` changes from `≥ 0` to `≤ 0`, and the maximum of the
//! cubic Hermite interpolant through the values and derivatives at the two
//! ends of that interval is taken (de Boor, *A Practical Guide to Splines*,
//! ch. IV; [`locate_maximum`]): error `O(h⁴)` in value. If the derivative
//! signs do not bracket (a maximum and a minimum inside one step), the
//! vertex of the parabola through the three samples is used. An adaptive
//! integrator, which has the derivative at both ends of every step, calls
//! [`locate_maximum`] directly wherever `ẋ_k` changes sign.

use crate::system::traits::OdeSystem;

/// A local maximum of the recorded component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Maximum {
    /// Its time (located between steps).
    pub t: f64,
    /// Its value.
    pub value: f64,
}

/// Locate the maximum of the cubic Hermite interpolant of a function on
/// `[t0, t0 + h]` with values `y0`, `y1` and derivatives `d0 ≥ 0 ≥ d1` at
/// the ends.
///
/// # Method
/// With `s = (t − t0)/h`, `m_i = h d_i`, `Δ = y1 − y0`, the interpolant is
/// `p(s) = y0 + m0 s + (3Δ − 2m0 − m1) s² + (m0 + m1 − 2Δ) s³`. Its critical
/// points solve the quadratic `p′(s) = 0` (numerically stable root
/// formula); the largest of `p` at the critical points in `[0, 1]` and at
/// the ends is returned. For a smooth function the value is accurate to
/// `h⁴ max|y⁗| / 384` and the location to `O(h³)`.
pub fn locate_maximum(t0: f64, h: f64, y0: f64, d0: f64, y1: f64, d1: f64) -> Maximum {
    let (m0, m1, dy) = (h * d0, h * d1, y1 - y0);
    let c2 = 3.0 * dy - 2.0 * m0 - m1;
    let c3 = m0 + m1 - 2.0 * dy;
    let p = |s: f64| y0 + s * (m0 + s * (c2 + s * c3));
    // p'(s) = a s² + b s + c
    let (a, b, c) = (3.0 * c3, 2.0 * c2, m0);
    let mut best = if y1 > y0 { (1.0, y1) } else { (0.0, y0) };
    let mut consider = |s: f64| {
        if (0.0..=1.0).contains(&s) {
            let v = p(s);
            if v > best.1 {
                best = (s, v);
            }
        }
    };
    if a == 0.0 {
        if b != 0.0 {
            consider(-c / b);
        }
    } else {
        let disc = (b * b - 4.0 * a * c).max(0.0);
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        consider(q / a);
        if q != 0.0 {
            consider(c / q);
        }
    }
    Maximum {
        t: t0 + best.0 * h,
        value: best.1,
    }
}

/// The vertex of the parabola through `(t_b − h, ya)`, `(t_b, yb)`,
/// `(t_b + h, yc)` with `ya < yb ≥ yc`.
fn parabola_maximum(tb: f64, h: f64, ya: f64, yb: f64, yc: f64) -> Maximum {
    let curv = ya - 2.0 * yb + yc;
    if curv >= 0.0 {
        return Maximum { t: tb, value: yb };
    }
    let s = ((ya - yc) / (2.0 * curv)).clamp(-1.0, 1.0);
    Maximum {
        t: tb + s * h,
        value: yb - (yc - ya) * (yc - ya) / (8.0 * curv),
    }
}

/// A sample bracketing a maximum was seen: `xa, xb, xc` at steps
/// `n − 2, n − 1, n` of the grid `t0 + j h`. Locate it between the samples.
#[cold]
#[inline(never)]
pub(crate) fn refine<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    k: usize,
    (t0, n, h): (f64, u64, f64),
    xs: (&[f64; N], &[f64; N], &[f64; N]),
) -> Maximum {
    let (xa, xb, xc) = xs;
    let t_of = |j: u64| t0 + j as f64 * h;
    let (ta, tb, tc) = (t_of(n - 2), t_of(n - 1), t_of(n));
    let db = sys.rhs(tb, xb)[k];
    if db >= 0.0 {
        let dc = sys.rhs(tc, xc)[k];
        if dc <= 0.0 && db.is_finite() && dc.is_finite() {
            return locate_maximum(tb, tc - tb, xb[k], db, xc[k], dc);
        }
    } else {
        let da = sys.rhs(ta, xa)[k];
        if da >= 0.0 && da.is_finite() && db.is_finite() {
            return locate_maximum(ta, tb - ta, xa[k], da, xb[k], db);
        }
    }
    parabola_maximum(tb, h, xa[k], xb[k], xc[k])
}
