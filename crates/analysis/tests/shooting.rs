//! Single against multiple shooting, and the periodic Schur multipliers
//! against the explicit product, on orbits where both are well
//! conditioned (the two-well Duffing oscillator's period-1 and period-2
//! orbits). Liouville's identity on the multipliers of the long orbits of
//! its cascade, where the explicit product loses the small ones, is checked
//! by the cascade test (`continuation::cascade`).

use crate::forced::two_well;

use analysis::{PeriodicOrbitOptions, Shooting, floquet_multipliers, periodic_orbit};

#[test]
fn single_and_multiple_shooting_find_the_same_orbit_and_multipliers() {
    for (gamma, period, guess) in [(0.2, 1, [1.0, 0.0]), (0.28, 2, [0.59, 0.38])] {
        let sys = two_well(gamma);
        let multiple = PeriodicOrbitOptions {
            period,
            ..Default::default()
        };
        assert_eq!(multiple.shooting, Shooting::Multiple);
        let single = PeriodicOrbitOptions {
            shooting: Shooting::Single,
            ..multiple
        };
        let a = periodic_orbit(&sys, guess, &multiple).unwrap();
        let b = periodic_orbit(&sys, guess, &single).unwrap();
        assert_eq!(a.points.len(), period);
        for (pa, pb) in a.points.iter().zip(&b.points) {
            for (x, y) in pa.iter().zip(pb) {
                assert!((x - y).abs() < 1e-10, "γ = {gamma}: {pa:?} vs {pb:?}");
            }
        }
        // the periodic Schur multipliers and those of the explicit product
        let explicit = floquet_multipliers(&a.monodromy).unwrap();
        for (m, e) in a.multipliers.iter().zip(&explicit) {
            assert!(
                (m.re - e.re).abs() < 1e-12 && (m.im - e.im).abs() < 1e-12,
                "γ = {gamma}: {:?} vs {explicit:?}",
                a.multipliers
            );
        }
        for (m, e) in a.multipliers.iter().zip(&b.multipliers) {
            assert!((m.re - e.re).abs() < 1e-9 && (m.im - e.im).abs() < 1e-9);
        }
        assert!(a.residual <= 1e-10 && a.liouville.rel_diff < 1e-8);
    }
}
