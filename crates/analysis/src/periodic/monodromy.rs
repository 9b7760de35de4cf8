//! The derivative of the stroboscopic map, the monodromy matrix `DP^k`,
//! with `∫ div f dt` along it (see [`crate::periodic::strobe`] for the
//! method): RK4 variational equations on the stage states of each state
//! step, or DOPRI5 with its own weights.

use crate::base::vector::mul_add;
use crate::integrate::dopri5::Dopri5Tolerances;
use crate::integrate::outcome::{Escape, EscapeReason};
use crate::integrate::rk4::Grid;
use crate::integrate::stepper::Stepper;
use crate::integrate::tangent::Variational;
use crate::integrate::tangent_dopri5::Dopri5TangentStepper;
use crate::periodic::strobe::{StrobeGrid, StrobeIntegrator};
use crate::system::traits::Jacobian;

/// `P^k` at a point with its derivative: what [`monodromy`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Monodromy<const N: usize> {
    /// `P^k(x0)`.
    pub x: [f64; N],
    /// The monodromy matrix `DP^k(x0)`, row-major: the product of the `k`
    /// one-period matrices along the orbit.
    pub matrix: [[f64; N]; N],
    /// `∫ div f dt` over the `k` periods (RK4 quadrature on the stage
    /// states).
    pub div_integral: f64,
    /// `det DP^k(x0)` as the product of the `k` one-period determinants
    /// (each by Gaussian elimination): accurate to rounding even when
    /// `det` is far below the rounding level of the entries of `matrix`.
    pub det: f64,
    /// The section points `x0, P(x0), …, P^{k−1}(x0)` (`k` of them); the
    /// segment starts of a multiple-shooting shot.
    pub points: Vec<[f64; N]>,
    /// The one-period image of each of `points` (`ends[i] = P(points[i])`).
    pub ends: Vec<[f64; N]>,
    /// The one-period matrices `DP(points[i])`, whose product (last on the
    /// left) is `matrix`: what the periodic Schur iteration
    /// ([`crate::periodic::periodic_schur`]) takes.
    pub segments: Vec<[[f64; N]; N]>,
}

/// `P^k(x0)`, the monodromy matrix `DP^k(x0)` and `∫ div f dt` over the `k`
/// periods on `grid` (see the module docs for the method). `k = 0` returns
/// `x0`, the identity, `0` and no points.
///
/// # Errors
/// The [`Escape`] if the trajectory leaves the bound (or `x0` is already
/// out of it or not finite).
pub fn monodromy<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    x0: [f64; N],
    k: usize,
) -> Result<Monodromy<N>, Escape<N>> {
    if let Some(e) = grid.escape.check_initial(grid.t0, &x0) {
        return Err(e);
    }
    if let StrobeIntegrator::Dopri5(tol) = grid.integrator {
        return monodromy_dopri5(sys, grid, x0, k, tol);
    }
    let m = grid.steps_per_period;
    let mut st = MonodromyStepper::new(sys, grid, x0);
    let mut points = Vec::with_capacity(k);
    let mut ends = Vec::with_capacity(k);
    let mut segments = Vec::with_capacity(k);
    let mut matrix = identity();
    let mut det = 1.0;
    for _ in 0..k {
        points.push(st.x);
        st.v = identity();
        for _ in 0..m {
            grid.escape.step(&mut st)?;
        }
        det *= determinant(st.v);
        matrix = mat_mul(&st.v, &matrix);
        ends.push(st.x);
        segments.push(st.v);
    }
    Ok(Monodromy {
        x: st.x,
        matrix,
        div_integral: st.div,
        det,
        points,
        ends,
        segments,
    })
}

/// [`monodromy`] by DOPRI5: the state and the `N` tangent columns in one
/// error norm, the tangent matrix restarted at the identity every period
/// (so `det` is the product of the one-period determinants, as on the RK4
/// grid), `∫ div f dt` by the method's weights.
pub(crate) fn monodromy_dopri5<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    grid: &StrobeGrid,
    x0: [f64; N],
    k: usize,
    tol: Dopri5Tolerances,
) -> Result<Monodromy<N>, Escape<N>> {
    let mut st =
        Dopri5TangentStepper::<_, N, N>::new(Variational(sys), grid.t0, x0, identity(), N, tol);
    st.track_divergence();
    let mut points = Vec::with_capacity(k);
    let mut ends = Vec::with_capacity(k);
    let mut segments = Vec::with_capacity(k);
    let mut matrix = identity();
    let mut det = 1.0;
    for j in 1..=k {
        points.push(*st.state());
        st.set_vectors(identity());
        let t_end = grid.section_time(j);
        st.stop_at(t_end);
        while st.t() < t_end {
            grid.escape.step(&mut st)?;
        }
        let v = *st.vectors();
        det *= determinant(v);
        matrix = mat_mul(&v, &matrix);
        ends.push(*st.state());
        segments.push(v);
    }
    Ok(Monodromy {
        x: *st.state(),
        matrix,
        div_integral: st.divergence_integral(),
        det,
        points,
        ends,
        segments,
    })
}

/// The state, the `N × N` tangent matrix and the divergence integral
/// advanced together by RK4 on a [`Grid`]: a [`Stepper`], so that escapes
/// go through [`EscapeBound::step`].
pub(crate) struct MonodromyStepper<'a, S: ?Sized, const N: usize> {
    pub(crate) sys: &'a S,
    pub(crate) grid: Grid,
    pub(crate) x: [f64; N],
    pub(crate) v: [[f64; N]; N],
    pub(crate) div: f64,
}

impl<'a, S: Jacobian<N> + ?Sized, const N: usize> MonodromyStepper<'a, S, N> {
    pub(crate) fn new(sys: &'a S, g: &StrobeGrid, x0: [f64; N]) -> Self {
        Self {
            sys,
            grid: Grid::new(sys.sin_cos_omega(), g.t0, g.h),
            x: x0,
            v: identity(),
            div: 0.0,
        }
    }
}

pub(crate) fn identity<const N: usize>() -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
}

/// `a b`.
pub(crate) fn mat_mul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..N).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `det a` by Gaussian elimination with partial pivoting.
pub(crate) fn determinant<const N: usize>(mut a: [[f64; N]; N]) -> f64 {
    let mut det = 1.0;
    for col in 0..N {
        let piv = (col..N)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        if a[piv][col] == 0.0 {
            return 0.0;
        }
        if piv != col {
            a.swap(col, piv);
            det = -det;
        }
        det *= a[col][col];
        for row in col + 1..N {
            let m = a[row][col] / a[col][col];
            #[allow(clippy::needless_range_loop)] // two rows indexed in step
            for k in col..N {
                a[row][k] -= m * a[col][k];
            }
        }
    }
    det
}

/// `J V` and `tr J` at `(t, x)`.
#[inline(always)]
pub(crate) fn stage<S: Jacobian<N> + ?Sized, const N: usize>(
    s: &S,
    t: f64,
    x: &[f64; N],
    v: &[[f64; N]; N],
) -> ([[f64; N]; N], f64) {
    let j = s.jacobian(t, x);
    let mut a = [[0.0; N]; N];
    for i in 0..N {
        for k in 0..N {
            let jik = j[i][k];
            for c in 0..N {
                a[i][c] = mul_add(jik, v[k][c], a[i][c]);
            }
        }
    }
    (a, (0..N).map(|i| j[i][i]).sum())
}

impl<S: Jacobian<N> + ?Sized, const N: usize> Stepper<N> for MonodromyStepper<'_, S, N> {
    fn t(&self) -> f64 {
        self.grid.t()
    }

    fn state(&self) -> &[f64; N] {
        &self.x
    }

    fn steps(&self) -> u64 {
        self.grid.steps()
    }

    fn t_prev(&self) -> f64 {
        self.grid.t_prev()
    }

    fn step(&mut self) -> Result<(), EscapeReason> {
        let (x, ts, xs) = self.grid.step(self.sys, &self.x);
        let (h, h2, h6) = self.grid.steps_sizes();
        let v = self.v;
        let lin = |a: &[[f64; N]; N], c: f64, b: &[[f64; N]; N]| -> [[f64; N]; N] {
            std::array::from_fn(|i| std::array::from_fn(|j| mul_add(c, b[i][j], a[i][j])))
        };
        let (a1, d1) = stage(self.sys, ts[0], &xs[0], &v);
        let (a2, d2) = stage(self.sys, ts[1], &xs[1], &lin(&v, h2, &a1));
        let (a3, d3) = stage(self.sys, ts[2], &xs[2], &lin(&v, h2, &a2));
        let (a4, d4) = stage(self.sys, ts[3], &xs[3], &lin(&v, h, &a3));
        let acc = lin(&lin(&lin(&a1, 2.0, &a2), 2.0, &a3), 1.0, &a4);
        self.v = lin(&v, h6, &acc);
        self.div += h6 * (d1 + 2.0 * (d2 + d3) + d4);
        self.x = x;
        Ok(())
    }

    fn reset(&mut self, t0: f64, x0: [f64; N]) {
        self.grid.restart(self.sys.sin_cos_omega(), t0);
        self.x = x0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::error::AnalysisError;
    use crate::periodic::strobe::{StrobeOptions, strobe_map};
    use crate::system::traits::OdeSystem;

    /// `x'' + x = cos t`-free linear decay `x' = −x`, "forced" with period 1.
    struct Decay;
    impl OdeSystem<1> for Decay {
        fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
            [-x[0]]
        }
        fn forcing_period(&self) -> Option<f64> {
            Some(1.0)
        }
    }
    impl Jacobian<1> for Decay {
        fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] {
            [[-1.0]]
        }
    }

    #[test]
    fn state_matches_the_state_only_map_bit_for_bit() {
        let g = StrobeGrid::new(&Decay, &StrobeOptions::default()).unwrap();
        assert_eq!(g.steps_per_period, 100);
        let m = monodromy(&Decay, &g, [2.0], 3).unwrap();
        assert_eq!(m.x, strobe_map(&Decay, &g, [2.0], 3).unwrap());
        // RK4 stability function R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, z = −h
        let z: f64 = -0.01;
        let r = 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
        assert!((m.matrix[0][0] - r.powi(300)).abs() < 1e-14);
        assert!((m.div_integral + 3.0).abs() < 1e-12);
        assert!((m.det - r.powi(300)).abs() < 1e-14);
        assert_eq!(determinant([[0.0, 2.0], [3.0, 1.0]]), -6.0);
        assert_eq!(m.points.len(), 3);
    }

    #[test]
    fn an_unforced_system_is_an_invalid_option() {
        struct Free;
        impl OdeSystem<1> for Free {
            fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
                *x
            }
        }
        let e = StrobeGrid::new(&Free, &StrobeOptions::default()).unwrap_err();
        assert!(matches!(
            e,
            AnalysisError::InvalidOption {
                option: "forcing_period",
                ..
            }
        ));
    }
}
