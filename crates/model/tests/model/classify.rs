//! The model's own variants at Table 1, classified from one run (the
//! audit's chaos criterion): the printed equations escape, the hardening
//! pitch contracts slowly without a short period (not resolved from a
//! torus in this window), the two-well pitch is
//! chaotic, and its Eq. (2) reading moves on a torus. Only `double-well` is
//! chaotic: a torus, a slow contraction and an escape are never counted as
//! chaos.

use analysis::{classified_orbit, AttractorClass, ClassifyOptions, EscapeBound, OrbitOptions};
use model::{FuelSlosh, InitialState, Params, Variant, ESCAPE_RADIUS};

fn class(v: Variant) -> AttractorClass {
    let opts = ClassifyOptions {
        orbit: OrbitOptions {
            transient: 1000.0,
            record: 1500.0,
            escape: EscapeBound::new(ESCAPE_RADIUS),
            ..Default::default()
        },
        ..Default::default()
    };
    let sys = FuelSlosh::new(&Params::default(), v);
    classified_orbit(&sys, 0.0, InitialState::PAPER.to_array(), &opts)
        .unwrap()
        .class
}

#[test]
fn only_the_two_well_pitch_is_chaotic_at_table_1() {
    assert_eq!(class(Variant::Printed), AttractorClass::Escaped);
    assert_eq!(class(Variant::DoubleWell), AttractorClass::Chaotic);
    assert_eq!(class(Variant::DoubleWellEq2), AttractorClass::QuasiPeriodic);
    // λ1 ≈ −0.009 over 50 000 s (tables/lyapunov.md): a slow contraction
    // without a period ≤ 16; a 1500 s window cannot tell it from a torus
    // (|λ1| below 10/T), and either way it is not chaos
    let h = class(Variant::Hardening);
    assert!(!h.is_chaotic(), "{h}");
}
