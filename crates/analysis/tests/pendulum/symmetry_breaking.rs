//! The symmetric librating period-1 orbit of the classic pendulum (`γ =
//! 0.5`, `ω = 2/3`) loses its symmetry at a pitchfork, and its two mirror
//! daughters, asymmetric, period-double at a larger forcing amplitude: the
//! route to chaos that the orbit diagram shows as period 1 (`A = 1.0`),
//! period 1 again but off centre (`A = 1.05`), period 2 (`A = 1.07`).

use super::*;

use analysis::{
    BifurcationKind, BifurcationPoint, ContinuationOptions, Direction, PeriodicOrbitOptions,
    StopReason, continue_orbit, is_symmetric, periodic_orbit, switch_branch_pair,
    symmetry_distance,
};

/// The pitchfork and the daughters' doubling, as this continuation
/// locates them (to `locate_tol = 1e-8` relative) on the grids of `dt =
/// 0.02`, `0.01` (the default, pinned here) and `0.005`: the three agree to
/// 2e-10, so the RK4 error is far below the location tolerance, which sets
/// the tolerance here. The amplitudes usually quoted, `A ≈ 1.07` and `1.08`
/// (Baker & Gollub), are where the orbit diagram shows period 2 and the
/// band of period 4; the bifurcations themselves come earlier.
const PITCHFORK: f64 = 1.004_319_486_3;
const DAUGHTER_DOUBLING: f64 = 1.066_372_863_0;
/// How far a located value may be from its pin: a few `locate_tol`.
const PINNED: f64 = 3e-8;

/// A section point of the symmetric orbit at `A = 0.98` (rounded, from a
/// trajectory from rest after 200 periods).
const SYMMETRIC_START: [f64; 2] = [-0.94, 1.92];

fn range() -> ContinuationOptions {
    ContinuationOptions::in_range(0.98, 1.1)
}

/// The first bifurcation of `kind` on a branch, if it stopped there.
fn stop_at(b: &analysis::Branch<2>, kind: BifurcationKind) -> &BifurcationPoint<2> {
    assert_eq!(
        b.stop,
        StopReason::Bifurcation(kind),
        "{:?}",
        b.bifurcations
    );
    b.bifurcations.last().unwrap()
}

#[test]
fn the_symmetric_orbit_breaks_symmetry_before_its_daughters_double() {
    let opts = ContinuationOptions {
        stop_at: Some(BifurcationKind::Pitchfork),
        ..range()
    };
    let b = continue_orbit(classic, 0.98, SYMMETRIC_START, &opts).unwrap();
    // symmetric all the way, and no fold before the pitchfork
    for pt in &b.points {
        assert!(is_symmetric(&classic(pt.p), &pt.orbit), "p = {}", pt.p);
    }
    let pf = stop_at(&b, BifurcationKind::Pitchfork);
    assert_eq!(b.bifurcations.len(), 1, "{:?}", b.bifurcations);
    assert!((pf.p - PITCHFORK).abs() < PINNED, "{}", pf.p);
    // the multipliers: +1 and e^{−γT}
    let mu = &pf.orbit.multipliers;
    let det = classic(pf.p).det(1);
    assert!(
        (mu[0].re - 1.0).abs() < 1e-6 && (mu[1].re - det).abs() < 1e-6,
        "{mu:?}"
    );
    // the two daughters, each born there, asymmetric, mirror images
    let daughters = switch_branch_pair(classic, pf, 1e-2, &opts).map(|s| s.unwrap());
    let mut doublings = Vec::new();
    for s in &daughters {
        assert!(
            s.p > pf.p,
            "the daughters exist beyond the pitchfork: {}",
            s.p
        );
        let d = symmetry_distance(&classic(s.p), &s.orbit).unwrap();
        assert!(d > 1e-3, "{d:e}");
        let o = ContinuationOptions {
            stop_at: Some(BifurcationKind::PeriodDoubling),
            direction: Direction::Forward,
            ..range()
        };
        let branch = continue_orbit(classic, s.p, s.orbit.x(), &o).unwrap();
        let pd = stop_at(&branch, BifurcationKind::PeriodDoubling);
        for pt in &branch.points {
            assert!(!is_symmetric(&classic(pt.p), &pt.orbit), "p = {}", pt.p);
        }
        let mu = &pd.orbit.multipliers;
        let other = -classic(pd.p).det(1);
        assert!(
            (mu[0].re + 1.0).abs() < 1e-6 && (mu[1].re - other).abs() < 1e-6,
            "{mu:?}"
        );
        doublings.push(pd.p);
    }
    // the daughters mirror each other: one doubling value (to the location
    // tolerance), after the pitchfork
    assert!(
        (doublings[0] - doublings[1]).abs() < PINNED,
        "{doublings:?}"
    );
    assert!(
        (doublings[0] - DAUGHTER_DOUBLING).abs() < PINNED,
        "{doublings:?}"
    );
    assert!(doublings[0] > pf.p + 0.05);
}

#[test]
fn the_symmetry_test_compares_the_angle_modulo_its_period() {
    // the symmetric orbit and the same orbit one turn on: one orbit of the
    // cylinder, symmetric both times
    let p = classic(0.98);
    let opts = PeriodicOrbitOptions::default();
    let o = periodic_orbit(&p, SYMMETRIC_START, &opts).unwrap();
    let turned = periodic_orbit(&p, [o.x()[0] + TAU, o.x()[1]], &opts).unwrap();
    assert!((turned.x()[0] - o.x()[0] - TAU).abs() < 1e-9);
    for orbit in [&o, &turned] {
        let d = symmetry_distance(&p, orbit).unwrap();
        assert!(d < 1e-9, "{d:e}");
    }
}
