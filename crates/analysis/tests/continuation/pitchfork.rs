use super::*;

use analysis::{is_symmetric, switch_branch_pair, symmetry_distance};

/// `x' = p x − x³ + ε cos t`: odd in `x`, forced by `cos t`, which changes
/// sign half a period later, so `f(−x, t + π) = −f(x, t)`. For `p < 0` the
/// forced response near 0 is the one, symmetric, orbit; its multiplier
/// `exp ∫ (p − 3x²) dt` passes `+1` near `p = 3⟨x²⟩ ≈ 1.5 ε²`, where the
/// two asymmetric orbits near `±√p` are born: a symmetry-breaking
/// pitchfork (Kuznetsov, *Elements of Applied Bifurcation Theory*, §7.4).
struct Symmetric {
    p: f64,
}

const EPS: f64 = 0.1;

impl OdeSystem<1> for Symmetric {
    fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] {
        [self.p * x[0] - x[0].powi(3) + EPS * t.cos()]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU)
    }
    fn half_period_symmetry(&self) -> Option<[f64; 1]> {
        Some([-1.0])
    }
}

impl Jacobian<1> for Symmetric {
    fn jacobian(&self, _t: f64, x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[self.p - 3.0 * x[0] * x[0]]]
    }
}

/// The same field without the declaration.
struct Undeclared {
    p: f64,
}

impl OdeSystem<1> for Undeclared {
    fn rhs(&self, t: f64, x: &[f64; 1]) -> [f64; 1] {
        Symmetric { p: self.p }.rhs(t, x)
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU)
    }
}

impl Jacobian<1> for Undeclared {
    fn jacobian(&self, t: f64, x: &[f64; 1]) -> [[f64; 1]; 1] {
        Symmetric { p: self.p }.jacobian(t, x)
    }
}

#[test]
fn a_branch_point_of_a_symmetric_orbit_is_a_pitchfork_with_mirror_daughters() {
    let opts = ContinuationOptions::in_range(-0.5, 0.5);
    let b = continue_orbit(|p| Symmetric { p }, -0.5, [0.0], &opts).unwrap();
    assert_eq!(b.stop, StopReason::RangeEnd { p: 0.5 });
    let pf: Vec<_> = b
        .bifurcations
        .iter()
        .filter(|x| x.kind == BifurcationKind::Pitchfork)
        .collect();
    assert_eq!(
        pf.len(),
        1,
        "{:?}",
        b.bifurcations
            .iter()
            .map(|x| (x.kind, x.p))
            .collect::<Vec<_>>()
    );
    let pf = pf[0];
    // near p = 1.5 ε² (the averaged ⟨x²⟩ of the forced response, ε²/2)
    assert!((pf.p - 1.5 * EPS * EPS).abs() < 0.01, "p* = {}", pf.p);
    // the parent is its own image, the branch goes straight on (no fold)
    assert!(is_symmetric(&Symmetric { p: pf.p }, &pf.orbit));
    assert!(
        !b.bifurcations
            .iter()
            .any(|x| x.kind == BifurcationKind::Fold)
    );
    // both new branches, each born there, images of each other
    let [a, c] = switch_branch_pair(|p| Symmetric { p }, pf, 1e-2, &opts);
    let (a, c) = (a.unwrap(), c.unwrap());
    for s in [&a, &c] {
        assert!((s.collapse.exponent - 0.5).abs() <= 0.1, "{:?}", s.collapse);
        assert!(s.p > pf.p, "the asymmetric orbits exist beyond p*: {}", s.p);
        let d = symmetry_distance(&Symmetric { p: s.p }, &s.orbit).unwrap();
        assert!(d > 1e-4, "a new orbit is asymmetric: {d:e}");
    }
    assert!(
        a.orbit.x()[0] * c.orbit.x()[0] < 0.0,
        "{} {}",
        a.orbit.x()[0],
        c.orbit.x()[0]
    );
    // without the declaration the same point is a branch point
    let u = continue_orbit(|p| Undeclared { p }, -0.5, [0.0], &opts).unwrap();
    let kinds: Vec<_> = u.bifurcations.iter().map(|x| x.kind).collect();
    assert_eq!(kinds, [BifurcationKind::BranchPoint]);
}

/// The pitchfork of `Symmetric` located on long steps, with and without the
/// second, short-step location ([`ContinuationOptions::refine_branch_points`]).
fn pitchfork_on_long_steps(refine: bool) -> analysis::BifurcationPoint<1> {
    let opts = ContinuationOptions {
        ds: 0.1,
        ds_max: 0.1,
        refine_branch_points: refine,
        ..ContinuationOptions::in_range(-0.5, 0.5)
    };
    let b = continue_orbit(|p| Symmetric { p }, -0.5, [0.0], &opts).unwrap();
    b.bifurcations
        .into_iter()
        .find(|x| x.kind == BifurcationKind::Pitchfork)
        .expect("the pitchfork is found on long steps too")
}

#[test]
fn a_pitchfork_found_on_long_steps_is_located_again_on_short_ones() {
    // the reference: short steps, where the first location is already good
    let fine = ContinuationOptions {
        ds: 1e-3,
        ds_max: 1e-3,
        max_steps: 5000,
        refine_branch_points: false,
        ..ContinuationOptions::in_range(-0.5, 0.5)
    };
    let reference = continue_orbit(|p| Symmetric { p }, -0.5, [0.0], &fine)
        .unwrap()
        .bifurcations
        .into_iter()
        .find(|x| x.kind == BifurcationKind::Pitchfork)
        .unwrap();
    let off = |b: &analysis::BifurcationPoint<1>| (b.critical.re - 1.0).hypot(b.critical.im);
    let (coarse, refined) = (
        pitchfork_on_long_steps(false),
        pitchfork_on_long_steps(true),
    );
    // here both locations are near rounding, yet the second one is strictly
    // nearer the short-step reference (it is the same short-step method);
    // with the refinement off the two would be equal and this would fail
    assert!(off(&refined) <= 1e-12, "{:e}", off(&refined));
    assert!(
        (refined.p - reference.p).abs() < (coarse.p - reference.p).abs(),
        "reference {}, coarse {}, refined {}",
        reference.p,
        coarse.p,
        refined.p
    );
}
