//! One evaluation of the augmented system of a curve at `(X, a, b)`: the
//! shooting residual `G` with `G_a`, `G_b`, the test function `g` of the
//! bordered singular matrix with its gradient, and the rows of the
//! Jacobian `F_z` of `F = (G, g)`.

use crate::periodic::bifurcation_points::BifurcationKind;
use crate::periodic::continuation::corrector::{Fail, Problem};
use crate::periodic::monodromy::{Monodromy, monodromy};
use crate::periodic::shooting::jacobian_rows;
use crate::periodic::strobe::StrobeGrid;
use crate::periodic::two_parameter::defining::{
    Border, TestValue, rank_one_derivative, test_matrix, test_value,
};
use crate::periodic::two_parameter::options::CurveOptions;
use crate::system::traits::Jacobian;

/// The curve being continued: the two-parameter family, its kind and
/// period, the options.
pub(crate) struct Family<'a, F, const N: usize> {
    pub(crate) make: &'a F,
    pub(crate) opts: &'a CurveOptions,
    pub(crate) kind: BifurcationKind,
    pub(crate) k: usize,
    pub(crate) n_pts: usize,
}

/// `F`, its parts and its Jacobian's ingredients at one `(X, a, b)`.
pub(crate) struct Eval<const N: usize> {
    pub(crate) mono: Monodromy<N>,
    pub(crate) grid: StrobeGrid,
    pub(crate) g: Vec<f64>,
    pub(crate) ga: Vec<f64>,
    pub(crate) gb: Vec<f64>,
    pub(crate) test: TestValue,
    pub(crate) tx: Vec<f64>,
    pub(crate) ta: f64,
    pub(crate) tb: f64,
}

type Mat<const N: usize> = [[f64; N]; N];

fn scaled_difference<const N: usize>(p: &[Mat<N>], m: &[Mat<N>], h: f64) -> Vec<Mat<N>> {
    p.iter()
        .zip(m)
        .map(|(x, y)| std::array::from_fn(|r| std::array::from_fn(|c| (x[r][c] - y[r][c]) / h)))
        .collect()
}

impl<F, S, const N: usize> Family<'_, F, N>
where
    F: Fn(f64, f64) -> S,
    S: Jacobian<N>,
{
    /// Periods per segment: `k` for single shooting, one for multiple.
    fn periods(&self) -> usize {
        if self.n_pts == 1 { self.k } else { 1 }
    }

    /// The segment matrices of a shot.
    pub(crate) fn segments_of(&self, m: &Monodromy<N>) -> Vec<Mat<N>> {
        if self.n_pts == 1 {
            vec![m.matrix]
        } else {
            m.segments.clone()
        }
    }

    fn segment(&self, sys: &S, grid: &StrobeGrid, x: [f64; N]) -> Result<Mat<N>, Fail<N>> {
        monodromy(sys, grid, x, self.periods())
            .map(|m| m.matrix)
            .map_err(Fail::Escaped)
    }

    fn segments_at(
        &self,
        base: &StrobeGrid,
        xs: &[[f64; N]],
        a: f64,
        b: f64,
    ) -> Result<Vec<Mat<N>>, Fail<N>> {
        let sys = (self.make)(a, b);
        let grid = base.for_system(&sys).map_err(Fail::Invalid)?;
        xs.iter().map(|x| self.segment(&sys, &grid, *x)).collect()
    }

    /// The test function of segment matrices under `border`.
    pub(crate) fn test(&self, segs: &[Mat<N>], border: &Border) -> Result<TestValue, Fail<N>> {
        test_value(&test_matrix(self.kind, segs), border).ok_or(Fail::Singular)
    }

    /// Everything at `(xs, a, b)` with the steps per period of `base`.
    pub(crate) fn eval(
        &self,
        base: &StrobeGrid,
        xs: &[[f64; N]],
        a: f64,
        b: f64,
        border: &Border,
    ) -> Result<Eval<N>, Fail<N>> {
        let c = &self.opts.continuation;
        let in_a = |q: f64| (self.make)(q, b);
        let e = Problem {
            make: &in_a,
            opts: c,
        }
        .eval(base, xs, a)?;
        let segs = self.segments_of(&e.mono);
        let frob = |m: &Mat<N>| m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
        let scale = 1.0 + segs.iter().map(frob).fold(0.0, f64::max);
        let in_b = |q: f64| (self.make)(a, q);
        let gb = Problem {
            make: &in_b,
            opts: c,
        }
        .g_p(base, xs, b, scale)?;
        let test = self.test(&segs, border)?;
        let (tx, ta, tb) = self.gradient(base, xs, a, b, &segs, &test, border)?;
        Ok(Eval {
            mono: e.mono,
            grid: e.grid,
            g: e.g,
            ga: e.gp,
            gb,
            test,
            tx,
            ta,
            tb,
        })
    }

    /// `(g_X, g_a, g_b)`: for a fold or doubling by the rank-one formula
    /// `−wᵀ J_z v` with central differences of segment matrices along
    /// `v_i` (one per segment), for a Neimark–Sacker point by central
    /// differences of `g` itself in every unknown (module docs of
    /// `defining`).
    #[allow(clippy::too_many_arguments)]
    fn gradient(
        &self,
        base: &StrobeGrid,
        xs: &[[f64; N]],
        a: f64,
        b: f64,
        segs: &[Mat<N>],
        t: &TestValue,
        border: &Border,
    ) -> Result<(Vec<f64>, f64, f64), Fail<N>> {
        let h = self.opts.hessian_step;
        let (da, db) = (h * a.abs().max(1.0), h * b.abs().max(1.0));
        let sys = (self.make)(a, b);
        let grid = base.for_system(&sys).map_err(Fail::Invalid)?;
        let mut tx = vec![0.0; xs.len() * N];
        let size = |x: &[f64; N]| 1.0 + x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if self.kind == BifurcationKind::NeimarkSacker {
            let g_with = |i: usize, m: Mat<N>| -> Result<f64, Fail<N>> {
                let mut s = segs.to_vec();
                s[i] = m;
                Ok(self.test(&s, border)?.g)
            };
            for (i, x) in xs.iter().enumerate() {
                let step = h * size(x);
                for j in 0..N {
                    let mut xp = *x;
                    let mut xm = *x;
                    xp[j] += step;
                    xm[j] -= step;
                    let gp = g_with(i, self.segment(&sys, &grid, xp)?)?;
                    let gm = g_with(i, self.segment(&sys, &grid, xm)?)?;
                    tx[i * N + j] = (gp - gm) / (2.0 * step);
                }
            }
            let g_at = |a: f64, b: f64| -> Result<f64, Fail<N>> {
                Ok(self.test(&self.segments_at(base, xs, a, b)?, border)?.g)
            };
            let ta = (g_at(a + da, b)? - g_at(a - da, b)?) / (2.0 * da);
            let tb = (g_at(a, b + db)? - g_at(a, b - db)?) / (2.0 * db);
            return Ok((tx, ta, tb));
        }
        for (i, x) in xs.iter().enumerate() {
            let v = &t.v[i * N..(i + 1) * N];
            let w = &t.w[i * N..(i + 1) * N];
            let nv = v.iter().map(|c| c * c).sum::<f64>().sqrt();
            if nv == 0.0 {
                continue;
            }
            let eps = h * size(x) / nv;
            let xp: [f64; N] = std::array::from_fn(|c| x[c] + eps * v[c]);
            let xm: [f64; N] = std::array::from_fn(|c| x[c] - eps * v[c]);
            let (ap, am) = (
                self.segment(&sys, &grid, xp)?,
                self.segment(&sys, &grid, xm)?,
            );
            for j in 0..N {
                let hj: f64 = (0..N)
                    .map(|r| w[r] * (ap[r][j] - am[r][j]) / (2.0 * eps))
                    .sum();
                tx[i * N + j] = -hj;
            }
        }
        let along = |p: (f64, f64), m: (f64, f64), d: f64| -> Result<f64, Fail<N>> {
            let sp = self.segments_at(base, xs, p.0, p.1)?;
            let sm = self.segments_at(base, xs, m.0, m.1)?;
            Ok(rank_one_derivative(
                t,
                &scaled_difference(&sp, &sm, 2.0 * d),
            ))
        };
        let ta = along((a + da, b), (a - da, b), da)?;
        let tb = along((a, b + db), (a, b - db), db)?;
        Ok((tx, ta, tb))
    }

    /// The `nN + 1` rows of `F_z = [[G_X, G_a, G_b], [g_X, g_a, g_b]]`.
    pub(crate) fn rows(&self, e: &Eval<N>) -> Vec<Vec<f64>> {
        let mut rows = jacobian_rows(&e.mono, self.n_pts);
        for ((row, ga), gb) in rows.iter_mut().zip(&e.ga).zip(&e.gb) {
            row.push(*ga);
            row.push(*gb);
        }
        let mut last = e.tx.clone();
        last.push(e.ta);
        last.push(e.tb);
        rows.push(last);
        rows
    }
}
