//! The model on SIMD lanes: every lane of an `Ensemble` / `EnsembleTangent`
//! of `FuelSloshLanes` is bit for bit the scalar run of its model (state:
//! `Rk4Stepper` checked by `EscapeBound::step`; state + vector:
//! `ScalarTangent`), for every variant, with per-lane parameters, times and
//! initial states, across many phase re-synchronisations; and the printed
//! model's escape freezes its lane while a bounded lane beside it goes on.

use analysis::{
    Ensemble, EnsembleOptions, EnsembleTangent, Escape, EscapeBound, EscapeReason, LaneSystem,
    OdeSystem, PerLane, Rk4Stepper, ScalarTangent, SplitMix64, Stepper, PHASE_RESYNC_STEPS,
};
use model::{FuelSlosh, FuelSloshLanes, InitialState, Params, Variant, ESCAPE_RADIUS};

const STEPS: u64 = 12 * PHASE_RESYNC_STEPS + 5;

fn bits<const N: usize>(x: &[f64; N]) -> [u64; N] {
    x.map(f64::to_bits)
}

fn escape_bits(e: &Escape<4>) -> (u64, u64, [u64; 4], String) {
    (
        e.t.to_bits(),
        e.last_t.to_bits(),
        bits(&e.last_state),
        format!("{:?}", e.reason),
    )
}

/// Table 1 with every parameter moved by up to ±`spread` (relative), seeded.
fn params(r: &mut SplitMix64, spread: f64) -> Params {
    let p = Params::default();
    let mut m = |v: f64| v * (1.0 + spread * (2.0 * r.next_open01() - 1.0));
    Params {
        omega_n: m(p.omega_n),
        zeta: m(p.zeta),
        alpha: m(p.alpha),
        omega_s: m(p.omega_s),
        c_s: m(p.c_s),
        beta: m(p.beta),
        k_c: m(p.k_c),
        f: m(p.f),
        omega: m(p.omega),
    }
}

fn start(r: &mut SplitMix64) -> [f64; 4] {
    let x = InitialState::PAPER.to_array();
    x.map(|c| c + 0.05 * (2.0 * r.next_open01() - 1.0))
}

fn opts() -> EnsembleOptions {
    EnsembleOptions {
        escape: EscapeBound::new(ESCAPE_RADIUS),
        ..Default::default()
    }
}

/// Lanes against scalar steppers, every step, states and escapes.
fn state_matches<S: LaneSystem<4, L>, const L: usize>(
    lanes: S,
    models: &[FuelSlosh; L],
    t0: [f64; L],
    x0: [[f64; 4]; L],
    steps: u64,
) -> Ensemble<S, 4, L> {
    let o = opts();
    let mut e = Ensemble::new(lanes, t0, x0, &o).unwrap();
    let mut st: Vec<_> = (0..L)
        .map(|l| Rk4Stepper::new(models[l], t0[l], x0[l], o.dt))
        .collect();
    let mut esc: Vec<Option<Escape<4>>> = vec![None; L];
    for n in 0..steps {
        e.step();
        for l in 0..L {
            if esc[l].is_none() {
                if let Err(x) = o.escape.step(&mut st[l]) {
                    esc[l] = Some(x);
                }
            }
            let want = match &esc[l] {
                None => *st[l].state(),
                Some(x) => x.last_state,
            };
            assert_eq!(
                bits(&e.lane_state(l).unwrap()),
                bits(&want),
                "lane {l}, step {n}"
            );
            assert_eq!(
                e.escape(l).map(escape_bits),
                esc[l].as_ref().map(escape_bits)
            );
        }
    }
    e
}

/// Lanes against `ScalarTangent`, every step: state, vector, log growth.
fn tangent_matches<const L: usize>(
    models: [FuelSlosh; L],
    t0: [f64; L],
    x0: [[f64; 4]; L],
    steps: u64,
) -> EnsembleTangent<FuelSloshLanes<L>, 4, L> {
    let o = opts();
    let v0: [[f64; 4]; L] = std::array::from_fn(|l| {
        let mut v = [0.0; 4];
        v[l % 4] = 1.0;
        v
    });
    let mut e = EnsembleTangent::new(FuelSloshLanes::new(models), t0, x0, v0, &o).unwrap();
    let mut st: Vec<_> = (0..L)
        .map(|l| ScalarTangent::new(models[l], t0[l], x0[l], v0[l], &o).unwrap())
        .collect();
    for n in 0..steps {
        e.step();
        for (l, s) in st.iter_mut().enumerate() {
            s.step();
            let v: [f64; 4] = std::array::from_fn(|i| e.vectors()[i][l]);
            assert_eq!(
                bits(&e.lane_state(l).unwrap()),
                bits(&s.state()),
                "lane {l}, step {n}"
            );
            assert_eq!(bits(&v), bits(&s.vector()), "vector of lane {l}, step {n}");
            assert_eq!(e.log_growth()[l].to_bits(), s.log_growth().to_bits());
            assert_eq!(e.escape(l).map(escape_bits), s.escape().map(escape_bits));
        }
    }
    let l1 = e.lambda1();
    for (l, s) in st.iter().enumerate() {
        assert_eq!(l1[l].map(f64::to_bits), s.lambda1().map(f64::to_bits));
    }
    e
}

#[test]
fn every_variant_lane_is_the_scalar_run_bit_for_bit() {
    for (k, variant) in Variant::ALL.into_iter().enumerate() {
        let mut r = SplitMix64::new(k as u64);
        let models: [FuelSlosh; 4] =
            std::array::from_fn(|_| FuelSlosh::new(&params(&mut r, 0.2), variant));
        let x0: [[f64; 4]; 4] = std::array::from_fn(|_| start(&mut r));
        let t0 = [0.0, 0.3, -1.25, 7.0];
        state_matches(FuelSloshLanes::new(models), &models, t0, x0, STEPS);
        tangent_matches(models, t0, x0, STEPS);
        // the generic adapter agrees too
        state_matches(PerLane(models), &models, t0, x0, 600);
        // 8 lanes
        let m8: [FuelSlosh; 8] =
            std::array::from_fn(|_| FuelSlosh::new(&params(&mut r, 0.3), variant));
        let x8: [[f64; 4]; 8] = std::array::from_fn(|_| start(&mut r));
        state_matches(FuelSloshLanes::new(m8), &m8, [0.0; 8], x8, STEPS);
        tangent_matches(m8, [0.0; 8], x8, STEPS);
    }
}

#[test]
fn lanes_may_mix_variants_and_every_parameter() {
    // one lane per variant, and each parameter moved alone in its own lane
    let p = Params::default();
    let mut models: Vec<FuelSlosh> = Variant::ALL
        .iter()
        .map(|&v| FuelSlosh::new(&p, v))
        .collect();
    let moves: [fn(&mut Params); 9] = [
        |p| p.omega_n *= 1.1,
        |p| p.zeta *= 1.3,
        |p| p.alpha *= 0.7,
        |p| p.omega_s *= 0.9,
        |p| p.c_s *= 1.5,
        |p| p.beta *= 0.8,
        |p| p.k_c *= 1.2,
        |p| p.f *= 1.7,
        |p| p.omega *= 0.6,
    ];
    for (i, mv) in moves.iter().enumerate() {
        let mut q = p;
        mv(&mut q);
        models.push(FuelSlosh::new(&q, Variant::ALL[(i + 2) % 4]));
    }
    models.truncate(12);
    let m: [FuelSlosh; 12] = models.try_into().unwrap();
    for chunk in [&m[0..4], &m[4..8], &m[8..12]] {
        let c: [FuelSlosh; 4] = chunk.try_into().unwrap();
        let x0 = [InitialState::PAPER.to_array(); 4];
        state_matches(FuelSloshLanes::new(c), &c, [0.0; 4], x0, STEPS);
        tangent_matches(c, [0.0; 4], x0, STEPS);
    }
    // the last parameter move, in 8 lanes with the first seven
    let c8: [FuelSlosh; 8] = m[4..12].try_into().unwrap();
    tangent_matches(c8, [0.0; 8], [InitialState::PAPER.to_array(); 8], STEPS);
}

#[test]
fn the_printed_lane_escapes_and_the_double_well_lane_goes_on() {
    let p = Params::default();
    let models = [
        FuelSlosh::new(&p, Variant::Printed),
        FuelSlosh::new(&p, Variant::DoubleWell),
        FuelSlosh::new(&p, Variant::Printed),
        FuelSlosh::new(&p, Variant::DoubleWellEq2),
    ];
    let x0 = [InitialState::PAPER.to_array(); 4];
    // lane 2 starts one time unit later: another trajectory of the same
    // model (escaped or not, it is the scalar run, checked step by step)
    let t0 = [0.0, 0.0, 1.0, 0.0];
    let steps = 3000; // t = 30
    let e = state_matches(FuelSloshLanes::new(models), &models, t0, x0, steps);
    let esc = e.escape(0).expect("the printed model escapes");
    assert!(matches!(esc.reason, EscapeReason::NormExceeded { .. }));
    assert!(esc.t > 5.0 && esc.t < 15.0, "{esc:?}");
    assert!(e.escape(1).is_none() && e.escape(3).is_none());
    assert!(e.lane_t(1).unwrap() > 29.99 && e.lane_t(0).unwrap() < 15.0);
    let t = tangent_matches(models, t0, x0, steps);
    let l1 = t.lambda1();
    assert!(l1[1].is_some() && l1[3].is_some());
    // the escaped lanes keep the growth up to their escape
    assert!(t.escape(0).is_some());
    // and the escape time is the scalar `rk4`'s
    let run = analysis::rk4(
        &models[0],
        0.0,
        x0[0],
        &analysis::Rk4Options {
            duration: 30.0,
            escape: opts().escape,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(run.outcome.escape().unwrap().t.to_bits(), esc.t.to_bits());
}

#[test]
fn lane_rhs_without_the_fast_path_is_the_scalar_rhs() {
    let mut r = SplitMix64::new(42);
    for variant in Variant::ALL {
        let models: [FuelSlosh; 4] =
            std::array::from_fn(|_| FuelSlosh::new(&params(&mut r, 0.5), variant));
        let lanes = FuelSloshLanes::new(models);
        for _ in 0..200 {
            let t: [f64; 4] = std::array::from_fn(|_| 100.0 * r.next_open01());
            let xs: [[f64; 4]; 4] = std::array::from_fn(|_| start(&mut r).map(|c| 3.0 * c));
            let f = lanes.rhs_lanes(&t, &analysis::to_lanes(&xs));
            for l in 0..4 {
                let g = models[l].rhs(t[l], &xs[l]);
                let fl: [f64; 4] = std::array::from_fn(|i| f[i][l]);
                assert_eq!(bits(&fl), bits(&g));
            }
        }
    }
}
