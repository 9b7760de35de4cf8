//! Codimension-one bifurcations of periodic orbits along a continued branch
//! ([`crate::periodic::continuation`](mod@crate::periodic::continuation)): their test functions, and their location
//! between two branch points.
//!
//! # Method
//! Test functions of a fixed point of a map with multipliers `μ_i`
//! (Kuznetsov, *Elements of Applied Bifurcation Theory*, §10.3.2), each a
//! symmetric polynomial in the multipliers, so a smooth, real function of
//! the monodromy matrix:
//!
//! | bifurcation | event | test function |
//! |---|---|---|
//! | fold | a real `μ` through `+1` | `ψ_F = det(M − I) = Π (μ_i − 1)` |
//! | period doubling | a real `μ` through `−1` | `ψ_PD = det(M + I) = Π (μ_i + 1)` |
//! | Neimark–Sacker | a pair `e^{±iθ}` through `|μ| = 1` | `ψ_NS = det(M ⊙ M − I) = Π_{i<j} (μ_i μ_j − 1)` |
//!
//! (`M ⊙ M` is the bialternate product.) A sign change of `ψ` between two
//! branch points brackets the event; it is located by the Illinois variant
//! of regula falsi (Dowell & Jarratt 1971) in the arclength `s` along the
//! predictor of that step, each trial point corrected onto the branch,
//! until the bracket's parameter error bound `w (|τ_p| + w)` (`w` the width
//! in `s`, `τ_p` the tangent's parameter component; the second term covers
//! the quadratic turn of `p` at a fold) is below `locate_tol · |p|` (`|p| ≥ 10⁻¹²`; at most 100 trials).
//!
//! A zero of `ψ_F` is a fold where the branch turns back in the parameter
//! (the parameter component of the tangent changes sign across it) and a
//! *branch point* where it does not: there `[M − I | G_p]` loses rank and
//! another branch of the same period crosses (Seydel, *Practical
//! Bifurcation and Stability Analysis*, §5.4; in a system with a symmetry
//! it is the symmetry-breaking pitchfork). Its eigenvector for `+1` is
//! computed, for switching onto the crossing branch.
//!
//! `ψ_NS` also vanishes at a *neutral saddle* (two real multipliers with
//! `μ_i μ_j = 1`), which is not a bifurcation: a located zero whose
//! critical pair is real is dropped. For a period doubling the eigenvector
//! of `M` for `−1` is computed (inverse iteration), for branch switching
//! onto the doubled orbit.

use crate::base::linsolve::solve;
use crate::base::vector::norm_sq;
use crate::local::eigen::Complex;
use crate::periodic::periodic_orbit::PeriodicOrbit;

/// The kind of a codimension-one bifurcation of a periodic orbit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BifurcationKind {
    /// A real multiplier through `+1` (saddle-node of orbits).
    Fold,
    /// A real multiplier through `−1` (flip).
    PeriodDoubling,
    /// A complex pair through the unit circle (torus).
    NeimarkSacker,
    /// A real multiplier through `+1` where the branch does not turn (the
    /// parameter component of the tangent keeps its sign): a branch point,
    /// where another branch of the same period crosses (a
    /// symmetry-breaking pitchfork in a symmetric system). Told apart from
    /// a fold by the continuation, never by a test function of its own.
    BranchPoint,
    /// A branch point on the branch of a symmetric orbit of a system that
    /// declares a half-period symmetry
    /// ([`crate::periodic::symmetry`]; the located orbit is symmetric, or
    /// the branch points either side of it are): the symmetry-breaking
    /// pitchfork, whose two new branches are images of each other.
    Pitchfork,
}

impl BifurcationKind {
    /// Lower-case name, e.g. `"period doubling"`.
    pub fn name(self) -> &'static str {
        match self {
            BifurcationKind::Fold => "fold",
            BifurcationKind::PeriodDoubling => "period doubling",
            BifurcationKind::NeimarkSacker => "Neimark-Sacker",
            BifurcationKind::BranchPoint => "branch point",
            BifurcationKind::Pitchfork => "pitchfork",
        }
    }

    const ALL: [BifurcationKind; 3] = [
        BifurcationKind::Fold,
        BifurcationKind::PeriodDoubling,
        BifurcationKind::NeimarkSacker,
    ];
}

impl std::fmt::Display for BifurcationKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The three test functions at one orbit (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestFunctions {
    /// `Π (μ_i − 1)`.
    pub fold: f64,
    /// `Π (μ_i + 1)`.
    pub period_doubling: f64,
    /// `Π_{i<j} (μ_i μ_j − 1)`.
    pub neimark_sacker: f64,
}

pub(crate) fn mul(a: Complex, b: Complex) -> Complex {
    Complex::new(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re)
}

impl TestFunctions {
    /// The test functions of the multipliers `mu` (real parts of the
    /// products; the imaginary parts are rounding).
    pub fn of(mu: &[Complex]) -> Self {
        let one = Complex::new(1.0, 0.0);
        let prod = |shift: f64| {
            mu.iter()
                .fold(one, |a, z| mul(a, Complex::new(z.re + shift, z.im)))
                .re
        };
        let mut ns = one;
        for i in 0..mu.len() {
            for j in i + 1..mu.len() {
                let m = mul(mu[i], mu[j]);
                ns = mul(ns, Complex::new(m.re - 1.0, m.im));
            }
        }
        Self {
            fold: prod(-1.0),
            period_doubling: prod(1.0),
            neimark_sacker: ns.re,
        }
    }

    /// The test function of `kind`.
    pub fn get(&self, kind: BifurcationKind) -> f64 {
        match kind {
            BifurcationKind::Fold => self.fold,
            BifurcationKind::PeriodDoubling => self.period_doubling,
            BifurcationKind::NeimarkSacker => self.neimark_sacker,
            BifurcationKind::BranchPoint | BifurcationKind::Pitchfork => self.fold,
        }
    }

    /// The kinds whose test function changes sign from `self` to `next`.
    pub fn changes(&self, next: &Self) -> Vec<BifurcationKind> {
        BifurcationKind::ALL
            .into_iter()
            .filter(|&k| {
                let (a, b) = (self.get(k), next.get(k));
                a * b < 0.0 || (a == 0.0) != (b == 0.0)
            })
            .collect()
    }
}

/// A located bifurcation point of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BifurcationPoint<const N: usize> {
    /// What happens there.
    pub kind: BifurcationKind,
    /// The parameter.
    pub p: f64,
    /// The critical multiplier: the real one nearest `+1` (fold) or `−1`
    /// (period doubling), or the one with positive imaginary part of the
    /// critical pair (Neimark–Sacker; its argument is the rotation number
    /// times 2π).
    pub critical: Complex,
    /// For a period doubling or a branch point, the unit eigenvector of
    /// `M` for the critical multiplier (largest component positive). `None`
    /// otherwise.
    pub eigenvector: Option<[f64; N]>,
    /// The orbit at the located point.
    pub orbit: PeriodicOrbit<N>,
}

/// The unit eigenvector of `m` for its real eigenvalue `mu` (inverse
/// iteration with a shift just off `mu`: `10⁻⁷ |μ|`, but at least `10⁻¹⁰`
/// of the largest entry, so that the shifted matrix of a strongly unstable
/// orbit stays above the solver's singularity threshold), largest
/// component positive.
pub(crate) fn flip_vector<const N: usize>(m: &[[f64; N]; N], mu: f64) -> Option<[f64; N]> {
    let big = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    let sigma = mu + (1e-7 * mu.abs()).max(1e-10 * big).copysign(mu);
    let mut a = *m;
    for (i, row) in a.iter_mut().enumerate() {
        row[i] -= sigma;
    }
    let mut v = [1.0 / (N as f64).sqrt(); N];
    for _ in 0..4 {
        let w = solve(a, v)?;
        let n = norm_sq(&w).sqrt();
        v = std::array::from_fn(|i| w[i] / n);
    }
    let big = v
        .iter()
        .copied()
        .max_by(|x, y| x.abs().total_cmp(&y.abs()))?;
    let s = big.signum();
    Some(std::array::from_fn(|i| s * v[i]))
}
