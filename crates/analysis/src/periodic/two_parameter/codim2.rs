//! Codimension-two points met on a curve of fold, period-doubling or
//! Neimark–Sacker points: their kinds, the test functions that show them,
//! and their location between two curve points.
//!
//! # Method
//! Each kind is the zero of a test function of the multipliers `μ` at the
//! curve's points (Kuznetsov, *Elements of Applied Bifurcation Theory*,
//! 3rd ed., §9.7 and §10.3.2, for fixed points of maps; the criterion of
//! MatCont's curves of periodic orbits, Kuznetsov, Govaerts, Doedel &
//! Dhooge, SIAM J. Numer. Anal. 43 (2005) 1407–1435). On a curve the
//! critical multiplier `μ_c` (fold: the one nearest `+1`; doubling: nearest
//! `−1`) or the critical pair (Neimark–Sacker: the pair whose product is
//! nearest `1`, with `κ = Re(μ_i + μ_j) / 2`, the cosine of the rotation
//! angle for a pair on the unit circle) is set aside, and:
//!
//! | on | kind | test function | meaning |
//! |---|---|---|---|
//! | fold | cusp | `⟨t_ab(s), t_ab(s′)⟩` of consecutive tangents | the curve turns back in the parameter plane |
//! | fold | 1:1 resonance | `Π_{j≠c} (μ_j − 1)` | a second multiplier at `+1` |
//! | fold | fold–flip | `Π_{j≠c} (μ_j + 1)` | a multiplier at `−1` |
//! | fold | fold–Neimark–Sacker | `Π_{i<j; i,j≠c} (μ_i μ_j − 1)`, pair complex | a pair on the unit circle |
//! | doubling | 1:2 resonance | `Π_{j≠c} (μ_j + 1)` | a second multiplier at `−1` |
//! | doubling | fold–flip | `Π_{j≠c} (μ_j − 1)` | a multiplier at `+1` |
//! | doubling | flip–Neimark–Sacker | `Π_{i<j; i,j≠c} (μ_i μ_j − 1)`, pair complex | a pair on the unit circle |
//! | Neimark–Sacker | 1:1, 1:2 resonance | `κ − 1`, `κ + 1` | the pair meets at `+1`, `−1` |
//! | Neimark–Sacker | 1:3, 1:4 resonance | `κ + 1/2`, `κ` | `e^{±2πi/3}`, `±i` |
//! | Neimark–Sacker | fold–, flip–Neimark–Sacker | `Π_{j∉pair} (μ_j ∓ 1)` | another multiplier at `±1` |
//!
//! The 1:3 and 1:4 tests count only where the pair is complex on both
//! sides (on a neutral-saddle stretch `|κ| ≥ 1`). A sign change between
//! two consecutive points brackets the point; it is placed by linear
//! interpolation of the test function in `(a, b)`, and its error bound is
//! the step between them in the continuation's weighted norm (at most
//! `ds_max`): the point lies on the arc between them, whose projection on
//! the parameter plane is no longer than the arc, while the chord can be
//! much shorter (near a cusp the chord is quadratically small). Degenerate points whose test needs normal-form
//! coefficients (generalised flip, Chenciner) are not detected.

use crate::local::eigen::Complex;
use crate::periodic::bifurcation_points::{BifurcationKind, mul};

/// The kind of a codimension-two point on a curve (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Codim2Kind {
    /// A fold curve turns back in the parameter plane.
    Cusp,
    /// Two multipliers at `+1` (strong resonance 1:1).
    Resonance1to1,
    /// Two multipliers at `−1` (strong resonance 1:2).
    Resonance1to2,
    /// A pair at `e^{±2πi/3}` (strong resonance 1:3).
    Resonance1to3,
    /// A pair at `±i` (strong resonance 1:4).
    Resonance1to4,
    /// Multipliers at `+1` and `−1`.
    FoldFlip,
    /// A multiplier at `+1` and a pair on the unit circle.
    FoldNeimarkSacker,
    /// A multiplier at `−1` and a pair on the unit circle.
    FlipNeimarkSacker,
}

impl Codim2Kind {
    /// Lower-case name, e.g. `"1:2 resonance"`.
    pub fn name(self) -> &'static str {
        match self {
            Codim2Kind::Cusp => "cusp",
            Codim2Kind::Resonance1to1 => "1:1 resonance",
            Codim2Kind::Resonance1to2 => "1:2 resonance",
            Codim2Kind::Resonance1to3 => "1:3 resonance",
            Codim2Kind::Resonance1to4 => "1:4 resonance",
            Codim2Kind::FoldFlip => "fold-flip",
            Codim2Kind::FoldNeimarkSacker => "fold-Neimark-Sacker",
            Codim2Kind::FlipNeimarkSacker => "flip-Neimark-Sacker",
        }
    }
}

impl std::fmt::Display for Codim2Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A located codimension-two point of a curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Codim2Point {
    /// What meets there.
    pub kind: Codim2Kind,
    /// The first parameter.
    pub a: f64,
    /// The second parameter.
    pub b: f64,
    /// Its error bound in the parameter plane (the bracketing step's
    /// length, module docs).
    pub error: f64,
    /// The multipliers at the bracket's nearer end.
    pub multipliers: Vec<Complex>,
}

/// The critical multipliers of a curve point: the index of the critical
/// one (fold, doubling) or the critical pair (Neimark–Sacker).
pub(crate) fn critical_indices(kind: BifurcationKind, mu: &[Complex]) -> Vec<usize> {
    let nearest = |target: f64| {
        (0..mu.len())
            .min_by(|&i, &j| {
                let d = |z: Complex| Complex::new(z.re - target, z.im).abs();
                d(mu[i]).total_cmp(&d(mu[j]))
            })
            .into_iter()
            .collect()
    };
    match kind {
        BifurcationKind::PeriodDoubling => nearest(-1.0),
        BifurcationKind::NeimarkSacker => {
            let mut best = (f64::INFINITY, Vec::new());
            for i in 0..mu.len() {
                for j in i + 1..mu.len() {
                    let m = mul(mu[i], mu[j]);
                    let d = Complex::new(m.re - 1.0, m.im).abs();
                    if d < best.0 {
                        best = (d, vec![i, j]);
                    }
                }
            }
            best.1
        }
        _ => nearest(1.0),
    }
}

/// Whether the critical pair of a Neimark–Sacker curve point is real (a
/// neutral saddle, `μ_i μ_j = 1` with real `μ`).
pub(crate) fn is_neutral_saddle(mu: &[Complex], pair: &[usize]) -> bool {
    pair.iter()
        .all(|&i| mu[i].im.abs() <= 1e-9 * mu[i].abs().max(1.0))
}

/// The multipliers other than the critical ones.
fn others(mu: &[Complex], crit: &[usize]) -> Vec<Complex> {
    (0..mu.len())
        .filter(|i| !crit.contains(i))
        .map(|i| mu[i])
        .collect()
}

fn prod_shift(mu: &[Complex], shift: f64) -> f64 {
    mu.iter()
        .fold(Complex::new(1.0, 0.0), |a, z| {
            mul(a, Complex::new(z.re + shift, z.im))
        })
        .re
}

/// `Π_{i<j} (μ_i μ_j − 1)` over `mu`, with whether a complex pair is among
/// them.
fn pair_test(mu: &[Complex]) -> (f64, bool) {
    let mut p = Complex::new(1.0, 0.0);
    for i in 0..mu.len() {
        for j in i + 1..mu.len() {
            let m = mul(mu[i], mu[j]);
            p = mul(p, Complex::new(m.re - 1.0, m.im));
        }
    }
    let complex = mu.iter().any(|z| z.im.abs() > 1e-9 * z.abs().max(1.0));
    (p.re, complex)
}

/// The test functions of the codimension-two points of a curve of `kind`
/// at multipliers `mu` (module docs; the cusp's is the tangent's and is
/// not among them): `(kind, value, counts)`, `counts` false where the
/// value's sign change would not be that point (a real pair for a
/// Neimark–Sacker test).
pub(crate) fn secondary(kind: BifurcationKind, mu: &[Complex]) -> Vec<(Codim2Kind, f64, bool)> {
    let crit = critical_indices(kind, mu);
    let rest = others(mu, &crit);
    let (ns, complex) = pair_test(&rest);
    match kind {
        BifurcationKind::PeriodDoubling => vec![
            (Codim2Kind::Resonance1to2, prod_shift(&rest, 1.0), true),
            (Codim2Kind::FoldFlip, prod_shift(&rest, -1.0), true),
            (Codim2Kind::FlipNeimarkSacker, ns, complex),
        ],
        BifurcationKind::NeimarkSacker => {
            let kappa = crit.iter().map(|&i| mu[i].re).sum::<f64>() / 2.0;
            let on_circle = !is_neutral_saddle(mu, &crit);
            vec![
                (Codim2Kind::Resonance1to1, kappa - 1.0, true),
                (Codim2Kind::Resonance1to2, kappa + 1.0, true),
                (Codim2Kind::Resonance1to3, kappa + 0.5, on_circle),
                (Codim2Kind::Resonance1to4, kappa, on_circle),
                (Codim2Kind::FoldNeimarkSacker, prod_shift(&rest, -1.0), true),
                (Codim2Kind::FlipNeimarkSacker, prod_shift(&rest, 1.0), true),
            ]
        }
        _ => vec![
            (Codim2Kind::Resonance1to1, prod_shift(&rest, -1.0), true),
            (Codim2Kind::FoldFlip, prod_shift(&rest, 1.0), true),
            (Codim2Kind::FoldNeimarkSacker, ns, complex),
        ],
    }
}

/// The codimension-two points between two consecutive curve points `(a,
/// b)` with multipliers `mu`, `span` apart along the curve (module docs):
/// every test that changes sign and counts at both ends, placed by linear
/// interpolation.
pub(crate) fn between(
    kind: BifurcationKind,
    from: (f64, f64, &[Complex]),
    to: (f64, f64, &[Complex]),
    span: f64,
) -> Vec<Codim2Point> {
    let (s0, s1) = (secondary(kind, from.2), secondary(kind, to.2));
    s0.iter()
        .zip(&s1)
        .filter(|(x, y)| x.2 && y.2 && x.1 * y.1 < 0.0)
        .map(|(x, y)| {
            let w = x.1 / (x.1 - y.1);
            Codim2Point {
                kind: x.0,
                a: from.0 + w * (to.0 - from.0),
                b: from.1 + w * (to.1 - from.1),
                error: span,
                multipliers: if w <= 0.5 { from.2 } else { to.2 }.to_vec(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex {
        Complex::new(re, im)
    }

    #[test]
    fn a_second_multiplier_through_minus_one_on_a_doubling_curve_is_a_1_to_2_resonance() {
        let before = [c(-1.0, 0.0), c(-0.9, 0.0), c(0.3, 0.0)];
        let after = [c(-1.0, 0.0), c(-1.1, 0.0), c(0.3, 0.0)];
        let pts = between(
            BifurcationKind::PeriodDoubling,
            (0.0, 0.0, &before),
            (1.0, 0.0, &after),
            1.0,
        );
        assert_eq!(pts.len(), 1);
        assert_eq!(pts[0].kind, Codim2Kind::Resonance1to2);
        assert!((pts[0].a - 0.5).abs() < 1e-12 && pts[0].error == 1.0);
    }

    #[test]
    fn a_neimark_sacker_pair_through_the_imaginary_axis_is_a_1_to_4_resonance() {
        let on = |t: f64| [c(t.cos(), t.sin()), c(t.cos(), -t.sin()), c(0.2, 0.0)];
        let (x, y) = (on(1.5), on(1.7));
        let pts = between(
            BifurcationKind::NeimarkSacker,
            (0.0, 0.0, &x),
            (0.0, 1.0, &y),
            1.0,
        );
        assert_eq!(
            pts.iter().map(|p| p.kind).collect::<Vec<_>>(),
            [Codim2Kind::Resonance1to4]
        );
        // κ = cos θ is linear enough: zero at θ = π/2
        let w = 1.5f64.cos() / (1.5f64.cos() - 1.7f64.cos());
        assert!((pts[0].b - w).abs() < 1e-12);
    }

    #[test]
    fn a_real_pair_is_a_neutral_saddle() {
        let mu = [c(2.0, 0.0), c(0.5, 0.0), c(0.1, 0.0)];
        let pair = critical_indices(BifurcationKind::NeimarkSacker, &mu);
        assert_eq!(pair, [0, 1]);
        assert!(is_neutral_saddle(&mu, &pair));
    }
}
