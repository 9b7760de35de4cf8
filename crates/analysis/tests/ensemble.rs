//! Ensemble stepping: every lane bit for bit the scalar stepper (state:
//! `Rk4Stepper` checked by `EscapeBound::step`; state + vector:
//! `ScalarTangent`), with the `sin`/`cos` fast path across its
//! re-synchronisations, per-lane parameters, times and initial states, and
//! per-lane escapes; on a hand-written lane system and through `PerLane`.

use analysis::{
    mul_add, Ensemble, EnsembleOptions, EnsembleTangent, Escape, EscapeBound, Jacobian,
    LaneJacobian, LaneSystem, Lanes, OdeSystem, Outcome, PerLane, Rk4Stepper, ScalarTangent,
    SplitMix64, Stepper, PHASE_RESYNC_STEPS,
};

/// Forced Duffing `x'' + δx' + αx + βx³ = γ cos ωt`, with or without the
/// `sin`/`cos` fast path.
#[derive(Debug, Clone, Copy)]
struct Duffing {
    delta: f64,
    alpha: f64,
    beta: f64,
    gamma: f64,
    omega: f64,
    fast: bool,
}

impl Duffing {
    #[inline(always)]
    fn field(&self, x: &[f64; 2], cos_wt: f64) -> [f64; 2] {
        let [u, v] = *x;
        let a = mul_add(-self.delta, v, mul_add(-self.alpha, u, self.gamma * cos_wt))
            - self.beta * u * u * u;
        [v, a]
    }
}

impl OdeSystem<2> for Duffing {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        self.field(x, (self.omega * t).cos())
    }
    fn sin_cos_omega(&self) -> Option<f64> {
        self.fast.then_some(self.omega)
    }
    fn rhs_at_phase(&self, _t: f64, sc: (f64, f64), x: &[f64; 2]) -> [f64; 2] {
        self.field(x, sc.1)
    }
}

impl Jacobian<2> for Duffing {
    fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        [
            [0.0, 1.0],
            [-self.alpha - 3.0 * self.beta * x[0] * x[0], -self.delta],
        ]
    }
}

/// The same Duffings written on lane arrays (fast path only).
#[derive(Debug, Clone)]
struct DuffingLanes<const L: usize>([Duffing; L]);

impl<const L: usize> LaneSystem<2, L> for DuffingLanes<L> {
    fn rhs_lanes(&self, t: &[f64; L], x: &Lanes<2, L>) -> Lanes<2, L> {
        let c = std::array::from_fn(|l| (self.0[l].omega * t[l]).cos());
        self.rhs_at_phase_lanes(t, &[0.0; L], &c, x)
    }
    fn sin_cos_omega_lanes(&self) -> Option<[f64; L]> {
        Some(std::array::from_fn(|l| self.0[l].omega))
    }
    fn rhs_at_phase_lanes(
        &self,
        _t: &[f64; L],
        _s: &[f64; L],
        c: &[f64; L],
        x: &Lanes<2, L>,
    ) -> Lanes<2, L> {
        let d = &self.0;
        let a = std::array::from_fn(|l| {
            let u = x[0][l];
            mul_add(
                -d[l].delta,
                x[1][l],
                mul_add(-d[l].alpha, u, d[l].gamma * c[l]),
            ) - d[l].beta * u * u * u
        });
        [x[1], a]
    }
}

impl<const L: usize> LaneJacobian<2, L> for DuffingLanes<L> {
    fn tangent_lanes(&self, t: &[f64; L], x: &Lanes<2, L>, v: &Lanes<2, L>) -> Lanes<2, L> {
        // the default tangent map (dense product with the Jacobian), per lane
        let mut out = [[0.0; L]; 2];
        for l in 0..L {
            let j = self.0[l].jacobian(t[l], &[x[0][l], x[1][l]]);
            for i in 0..2 {
                let mut s = 0.0;
                for k in 0..2 {
                    s += j[i][k] * v[k][l];
                }
                out[i][l] = s;
            }
        }
        out
    }
}

/// Lorenz with its own parameters, no fast path.
#[derive(Debug, Clone, Copy)]
struct Lorenz {
    sigma: f64,
    rho: f64,
    beta: f64,
}

impl OdeSystem<3> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
        let [x, y, z] = *x;
        [
            self.sigma * (y - x),
            x * (self.rho - z) - y,
            x * y - self.beta * z,
        ]
    }
}

impl Jacobian<3> for Lorenz {
    fn jacobian(&self, _t: f64, x: &[f64; 3]) -> [[f64; 3]; 3] {
        let [x, y, z] = *x;
        [
            [-self.sigma, self.sigma, 0.0],
            [self.rho - z, -1.0, -x],
            [y, x, -self.beta],
        ]
    }
}

fn bits<const N: usize>(x: &[f64; N]) -> [u64; N] {
    x.map(f64::to_bits)
}

fn escape_bits<const N: usize>(e: &Escape<N>) -> (u64, u64, [u64; N], String) {
    (
        e.t.to_bits(),
        e.last_t.to_bits(),
        bits(&e.last_state),
        format!("{:?}", e.reason),
    )
}

/// Step the ensemble and `L` scalar steppers side by side, comparing every
/// lane's state bits after every step, and the escapes.
fn state_matches<S, LS, const N: usize, const L: usize>(
    lanes: LS,
    scalars: [S; L],
    t0: [f64; L],
    x0: [[f64; N]; L],
    opts: &EnsembleOptions,
    steps: u64,
) -> [Outcome<N>; L]
where
    S: OdeSystem<N>,
    LS: LaneSystem<N, L>,
{
    let mut e = Ensemble::new(lanes, t0, x0, opts).unwrap();
    let mut st: Vec<_> = (0..L)
        .map(|l| Rk4Stepper::new(&scalars[l], t0[l], x0[l], opts.dt))
        .collect();
    let mut esc: Vec<Option<Escape<N>>> = (0..L)
        .map(|l| opts.escape.check_initial(t0[l], &x0[l]))
        .collect();
    for n in 0..steps {
        e.step();
        for l in 0..L {
            if esc[l].is_none() {
                if let Err(x) = opts.escape.step(&mut st[l]) {
                    esc[l] = Some(x);
                }
            }
            match &esc[l] {
                None => {
                    assert_eq!(
                        bits(&e.lane_state(l).unwrap()),
                        bits(st[l].state()),
                        "lane {l}, step {n}"
                    );
                    assert_eq!(e.lane_t(l).unwrap().to_bits(), st[l].t().to_bits());
                    assert!(e.escape(l).is_none(), "lane {l} escaped alone at {n}");
                }
                Some(x) => {
                    let y = e.escape(l).unwrap_or_else(|| panic!("lane {l} at {n}"));
                    assert_eq!(escape_bits(x), escape_bits(y), "lane {l}");
                    assert_eq!(bits(&e.lane_state(l).unwrap()), bits(&x.last_state));
                }
            }
        }
    }
    e.outcomes()
}

/// The same for the state and one tangent vector against `ScalarTangent`.
fn tangent_matches<S, LS, const N: usize, const L: usize>(
    lanes: LS,
    scalars: [S; L],
    t0: [f64; L],
    x0: [[f64; N]; L],
    v0: [[f64; N]; L],
    opts: &EnsembleOptions,
    steps: u64,
) -> [Option<f64>; L]
where
    S: Jacobian<N>,
    LS: LaneJacobian<N, L>,
{
    let mut e = EnsembleTangent::new(lanes, t0, x0, v0, opts).unwrap();
    let mut st: Vec<_> = (0..L)
        .map(|l| ScalarTangent::new(&scalars[l], t0[l], x0[l], v0[l], opts).unwrap())
        .collect();
    for n in 0..steps {
        e.step();
        for (l, s) in st.iter_mut().enumerate() {
            s.step();
            let v: [f64; N] = std::array::from_fn(|i| e.vectors()[i][l]);
            assert_eq!(
                bits(&e.lane_state(l).unwrap()),
                bits(&s.state()),
                "lane {l}, step {n}"
            );
            assert_eq!(bits(&v), bits(&s.vector()), "vector of lane {l}, step {n}");
            assert_eq!(e.log_growth()[l].to_bits(), s.log_growth().to_bits());
            assert_eq!(
                e.escape(l).map(escape_bits),
                s.escape().map(escape_bits),
                "lane {l}"
            );
        }
    }
    let l1 = e.lambda1();
    for (l, s) in st.iter().enumerate() {
        assert_eq!(l1[l].map(f64::to_bits), s.lambda1().map(f64::to_bits));
    }
    l1
}

/// Seeded Duffings of a chaotic family (Ueda-like), per lane different.
fn duffings<const L: usize>(seed: u64, fast: bool) -> [Duffing; L] {
    let mut r = SplitMix64::new(seed);
    std::array::from_fn(|_| Duffing {
        delta: 0.2 + 0.1 * r.next_open01(),
        alpha: -1.0 + 0.2 * r.next_open01(),
        beta: 1.0 + 0.1 * r.next_open01(),
        gamma: 0.25 + 0.2 * r.next_open01(),
        omega: 1.0 + 0.4 * r.next_open01(),
        fast,
    })
}

fn starts<const N: usize, const L: usize>(seed: u64, scale: f64) -> [[f64; N]; L] {
    let mut r = SplitMix64::new(seed);
    std::array::from_fn(|_| std::array::from_fn(|_| scale * (2.0 * r.next_open01() - 1.0)))
}

fn unit<const N: usize, const L: usize>(seed: u64) -> [[f64; N]; L] {
    starts::<N, L>(seed, 1.0).map(|v| {
        let n = v.iter().map(|c| c * c).sum::<f64>().sqrt();
        v.map(|c| c / n)
    })
}

const STEPS: u64 = 10 * PHASE_RESYNC_STEPS + 17;

#[test]
fn duffing_lanes_are_scalar_runs_bit_for_bit() {
    for seed in 0..8 {
        let d = duffings::<4>(seed, true);
        let t0 = std::array::from_fn(|l| 0.37 * l as f64 - 0.5);
        let x0 = starts::<2, 4>(seed + 100, 1.5);
        let opts = EnsembleOptions {
            dt: 0.01 + 0.005 * seed as f64,
            ..Default::default()
        };
        let out = state_matches(DuffingLanes(d), d, t0, x0, &opts, STEPS);
        assert!(out.iter().all(Outcome::is_completed));
        // the adapter, and 8 lanes
        state_matches(PerLane(d), d, t0, x0, &opts, STEPS);
        let d8 = duffings::<8>(seed, true);
        let t8 = std::array::from_fn(|l| 0.1 * l as f64);
        state_matches(DuffingLanes(d8), d8, t8, starts(seed, 1.0), &opts, STEPS);
        // 3 lanes: not a multiple of 4, so `lane_ops` takes its plain loops
        let d3 = duffings::<3>(seed, true);
        state_matches(
            DuffingLanes(d3),
            d3,
            [0.0, 0.2, 0.4],
            starts(seed, 1.0),
            &opts,
            STEPS,
        );
    }
}

#[test]
fn mixed_fast_path_lanes_through_the_adapter() {
    // lanes 1 and 3 without the fast path: `rhs` for them, as the scalar
    // stepper does, beside the rotation clock of the others
    let mut d = duffings::<4>(7, true);
    d[1].fast = false;
    d[3].fast = false;
    state_matches(
        PerLane(d),
        d,
        [0.0; 4],
        starts(3, 1.0),
        &Default::default(),
        STEPS,
    );
    let v0 = unit(5);
    tangent_matches(
        PerLane(d),
        d,
        [0.0; 4],
        starts(3, 1.0),
        v0,
        &Default::default(),
        STEPS,
    );
}

#[test]
fn lorenz_lanes_are_scalar_runs_bit_for_bit() {
    let sys: [Lorenz; 4] = std::array::from_fn(|l| Lorenz {
        sigma: 10.0,
        rho: 24.0 + 2.0 * l as f64,
        beta: 8.0 / 3.0,
    });
    let x0 = starts::<3, 4>(11, 10.0);
    let opts = EnsembleOptions {
        dt: 0.005,
        ..Default::default()
    };
    state_matches(PerLane(sys), sys, [0.0; 4], x0, &opts, 4000);
    let l1 = tangent_matches(PerLane(sys), sys, [0.0; 4], x0, unit(12), &opts, 40_000);
    // rho = 28 (lane 2) is the classic chaotic Lorenz, λ1 ≈ 0.906 (200 time
    // units: a loose check that the growth is the exponent)
    let l = l1[2].unwrap();
    assert!((0.75..1.05).contains(&l), "{l1:?}");
}

#[test]
fn duffing_tangent_lanes_are_scalar_runs_bit_for_bit() {
    for seed in 0..4 {
        let d = duffings::<4>(seed, true);
        let t0 = std::array::from_fn(|l| 0.25 * l as f64);
        let x0 = starts::<2, 4>(seed + 50, 1.0);
        let opts = EnsembleOptions {
            renorm_interval: 0.07 * (seed + 1) as f64,
            ..Default::default()
        };
        tangent_matches(DuffingLanes(d), d, t0, x0, unit(seed), &opts, STEPS);
        tangent_matches(PerLane(d), d, t0, x0, unit(seed), &opts, STEPS);
        let d8 = duffings::<8>(seed, true);
        tangent_matches(
            DuffingLanes(d8),
            d8,
            [0.0; 8],
            starts(seed, 1.0),
            unit(seed),
            &opts,
            1500,
        );
        // 3 lanes: the plain-loop path of `lane_ops`
        let d3 = duffings::<3>(seed, true);
        tangent_matches(
            DuffingLanes(d3),
            d3,
            [0.0; 3],
            starts(seed, 1.0),
            unit(seed),
            &opts,
            1500,
        );
    }
}

/// Softening Duffing (`β < 0`) from a large amplitude: a finite-time
/// blow-up, beside bounded lanes.
fn blow_up(mut d: Duffing) -> Duffing {
    d.alpha = 1.0;
    d.beta = -1.0;
    d
}

#[test]
fn an_escaping_lane_is_frozen_and_the_others_go_on() {
    let mut d = duffings::<4>(1, true);
    d[2] = blow_up(d[2]);
    let mut x0 = starts::<2, 4>(2, 1.0);
    x0[2] = [3.0, 0.0];
    // a norm escape (the default bound) and a non-finite one (a bound the
    // arithmetic overflows before)
    for bound in [1e6, 1e300] {
        let opts = EnsembleOptions {
            escape: EscapeBound::new(bound),
            ..Default::default()
        };
        let out = state_matches(DuffingLanes(d), d, [0.0; 4], x0, &opts, 3000);
        // (above 1e154 the squared norm overflows to infinity, which a
        // bound of 1e300 lets through, so that run ends non-finite, with
        // the scalar stepper's last state, whatever it is)
        let e = out[2].escape().expect("lane 2 escapes");
        assert!(e.t < 30.0);
        assert!([0, 1, 3].iter().all(|&l| out[l].is_completed()));
        let v0 = unit(9);
        let l1 = tangent_matches(DuffingLanes(d), d, [0.0; 4], x0, v0, &opts, 3000);
        assert!(l1[0].is_some() && l1[1].is_some() && l1[3].is_some());
    }
    // reason shapes
    let opts = EnsembleOptions::default();
    let mut e = Ensemble::new(DuffingLanes(d), [0.0; 4], x0, &opts).unwrap();
    e.run(3000);
    assert_eq!(e.active(), 3);
    assert!(matches!(
        e.escape(2).unwrap().reason,
        analysis::EscapeReason::NormExceeded { .. }
    ));
}

#[test]
fn every_lane_escaping_stops_the_run_and_initial_escapes_are_frozen() {
    let d = duffings::<4>(3, true).map(blow_up);
    let mut x0 = [[3.0, 0.0]; 4];
    x0[1] = [f64::NAN, 0.0];
    x0[3] = [2e6, 0.0];
    let opts = EnsembleOptions::default();
    let out = state_matches(DuffingLanes(d), d, [0.0; 4], x0, &opts, 2000);
    assert!(out.iter().all(|o| !o.is_completed()));
    let mut e = Ensemble::new(DuffingLanes(d), [0.0; 4], x0, &opts).unwrap();
    assert_eq!(e.active(), 2);
    assert_eq!(e.escape(1).unwrap().t, 0.0);
    e.run(1_000_000);
    assert_eq!(e.active(), 0);
    assert!(e.steps() < 1_000_000);
    assert!(e.lane_state(4).is_none() && e.escape(4).is_none() && e.lane_t(4).is_none());
}

#[test]
fn bad_options_are_errors_not_panics() {
    let d = duffings::<4>(0, true);
    let x0 = [[0.0; 2]; 4];
    let bad = [
        EnsembleOptions {
            dt: 0.0,
            ..Default::default()
        },
        EnsembleOptions {
            dt: f64::NAN,
            ..Default::default()
        },
        EnsembleOptions {
            escape: EscapeBound::new(-1.0),
            ..Default::default()
        },
        EnsembleOptions {
            renorm_interval: f64::INFINITY,
            ..Default::default()
        },
    ];
    for o in bad {
        assert!(o.validate().is_err());
        assert!(Ensemble::new(DuffingLanes(d), [0.0; 4], x0, &o).is_err());
        assert!(EnsembleTangent::new(DuffingLanes(d), [0.0; 4], x0, x0, &o).is_err());
        assert!(ScalarTangent::new(d[0], 0.0, x0[0], x0[0], &o).is_err());
    }
    let ok = EnsembleOptions::default();
    let mut t0 = [0.0; 4];
    t0[3] = f64::INFINITY;
    assert!(Ensemble::new(DuffingLanes(d), t0, x0, &ok).is_err());
    let mut v0 = [[1.0, 0.0]; 4];
    v0[2][1] = f64::NAN;
    let err = EnsembleTangent::new(DuffingLanes(d), [0.0; 4], x0, v0, &ok).unwrap_err();
    assert!(err.to_string().contains("v0"), "{err}");
}

#[test]
fn run_is_step_after_step() {
    // `run(n)` keeps the lanes in locals between steps (frozen lanes step
    // by zero, and an escape steps again for the states before it); it
    // must be `n` calls of `step`, escapes included: two at different
    // steps of one run, and with a bound of 1e300 a lane whose field
    // overflows where it is frozen
    let mut d = duffings::<4>(4, true);
    d[1] = blow_up(d[1]);
    d[2] = blow_up(d[2]);
    let mut x0 = starts::<2, 4>(6, 1.0);
    x0[1] = [3.0, 0.0];
    x0[2] = [2.5, 0.0];
    for bound in [1e6, 1e300] {
        let opts = EnsembleOptions {
            escape: EscapeBound::new(bound),
            ..Default::default()
        };
        let mut a = Ensemble::new(DuffingLanes(d), [0.0; 4], x0, &opts).unwrap();
        let mut b = a.clone();
        assert_eq!(a.run(STEPS), 2);
        for _ in 0..STEPS {
            b.step();
        }
        assert_eq!(a.steps(), b.steps());
        let (t1, t2) = (a.escape(1).unwrap().t, a.escape(2).unwrap().t);
        assert!(t1 != t2, "two escapes at different steps");
        for l in 0..4 {
            assert_eq!(
                bits(&a.lane_state(l).unwrap()),
                bits(&b.lane_state(l).unwrap())
            );
            assert_eq!(a.escape(l).map(escape_bits), b.escape(l).map(escape_bits));
        }
        assert_eq!(
            a.states().map(|c| c.map(f64::to_bits)),
            b.states().map(|c| c.map(f64::to_bits))
        );
        let v0 = unit(2);
        let mut a = EnsembleTangent::new(DuffingLanes(d), [0.0; 4], x0, v0, &opts).unwrap();
        let mut b = a.clone();
        a.run(STEPS);
        for _ in 0..STEPS {
            b.step();
        }
        for l in 0..4 {
            assert_eq!(
                bits(&a.lane_state(l).unwrap()),
                bits(&b.lane_state(l).unwrap())
            );
            assert_eq!(a.escape(l).map(escape_bits), b.escape(l).map(escape_bits));
            assert_eq!(a.log_growth()[l].to_bits(), b.log_growth()[l].to_bits());
        }
        assert_eq!(
            a.vectors().map(|c| c.map(f64::to_bits)),
            b.vectors().map(|c| c.map(f64::to_bits))
        );
    }
    let opts = EnsembleOptions::default();
    let v0 = unit(2);
    let mut a = EnsembleTangent::new(DuffingLanes(d), [0.0; 4], x0, v0, &opts).unwrap();
    a.run(STEPS);
    // and an explicit renormalisation agrees with the scalar one
    let mut s = ScalarTangent::new(d[0], 0.0, x0[0], v0[0], &opts).unwrap();
    for _ in 0..STEPS {
        s.step();
    }
    assert_eq!(a.renormalise()[0].to_bits(), s.renormalise().to_bits());
    assert_eq!(a.log_growth()[0].to_bits(), s.log_growth().to_bits());
    a.reset_growth();
    assert_eq!(a.log_growth(), [0.0; 4]);
    assert_eq!(a.lambda1(), [None; 4]);
}

#[test]
fn a_transient_then_the_tangent_is_the_scalar_hand_off() {
    // state only through a transient, then one vector per lane on the same
    // grid: lane by lane the `Rk4Stepper` -> one-vector stepper hand-off
    let d = duffings::<4>(9, true);
    let t0 = [0.0, 0.1, 0.2, 0.3];
    let x0 = starts::<2, 4>(10, 1.0);
    let opts = EnsembleOptions::default();
    let transient = 3 * PHASE_RESYNC_STEPS + 77;
    let mut e = Ensemble::new(DuffingLanes(d), t0, x0, &opts).unwrap();
    e.run(transient);
    let v0 = unit(11);
    let mut t = e.with_tangent(v0, 0.05).unwrap();
    let mut st: Vec<_> = (0..4)
        .map(|l| {
            let mut s = Rk4Stepper::new(&d[l], t0[l], x0[l], opts.dt);
            for _ in 0..transient {
                opts.escape.step(&mut s).unwrap();
            }
            ScalarTangent::from_rk4(s, v0[l], opts.escape, 0.05).unwrap()
        })
        .collect();
    for n in 0..STEPS {
        t.step();
        for (l, s) in st.iter_mut().enumerate() {
            s.step();
            let v: [f64; 2] = std::array::from_fn(|i| t.vectors()[i][l]);
            assert_eq!(bits(&t.lane_state(l).unwrap()), bits(&s.state()), "{l} {n}");
            assert_eq!(bits(&v), bits(&s.vector()), "{l} {n}");
            assert_eq!(t.log_growth()[l].to_bits(), s.log_growth().to_bits());
        }
    }
    assert_eq!(t.steps(), transient + STEPS);
    // bad hand-off options are errors
    let e = Ensemble::new(DuffingLanes(d), t0, x0, &opts).unwrap();
    assert!(e.clone().with_tangent(v0, 0.0).is_err());
    assert!(e.with_tangent([[f64::NAN, 0.0]; 4], 0.1).is_err());
    let s = Rk4Stepper::new(d[0], 0.0, x0[0], 0.01);
    assert!(ScalarTangent::from_rk4(s.clone(), v0[0], EscapeBound::new(0.0), 0.1).is_err());
    assert!(ScalarTangent::from_rk4(s, v0[0], opts.escape, -1.0).is_err());
}

/// `ẋ = a x` up to `x = 30`, `ẋ = ∞` beyond: a field that is not finite
/// where a norm escape at the bound 30 can leave the lane.
#[derive(Debug, Clone, Copy)]
struct Wall(f64);

impl Wall {
    fn field(&self, x: f64) -> f64 {
        if x > 30.0 {
            f64::INFINITY
        } else {
            self.0 * x
        }
    }
}

impl OdeSystem<1> for Wall {
    fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
        [self.field(x[0])]
    }
}

impl Jacobian<1> for Wall {
    fn jacobian(&self, _t: f64, x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[if x[0] > 30.0 { f64::INFINITY } else { self.0 }]]
    }
}

#[test]
fn a_lane_frozen_where_its_field_is_not_finite_stays_frozen() {
    // lane 0 grows by R(ah) = R(4) = 34.3 a step (its stages reach 29 x),
    // so its third step goes from about 1 to 34.3, past the bound and the
    // wall at 30, where its field is infinite: stepping it by zero is then
    // not standing still (`x + 0·∞` is NaN). The run must still be step
    // after step, the lane's entries the escape's last state, the other
    // lanes unaffected.
    let sys = [Wall(400.0), Wall(1.0), Wall(-0.5), Wall(2.0)];
    let x0 = [[1.0 / (34.333 * 34.333)], [1.0], [2.0], [0.5]];
    let opts = EnsembleOptions {
        escape: EscapeBound::new(30.0),
        ..Default::default()
    };
    let out = state_matches(PerLane(sys), sys, [0.0; 4], x0, &opts, 200);
    let e = out[0].escape().expect("lane 0 escapes");
    let last = e.last_state[0];
    assert!(
        last.is_finite() && !sys[0].field(last).is_finite(),
        "{last}"
    );
    assert!(out[1..].iter().all(Outcome::is_completed));
    let mut a = Ensemble::new(PerLane(sys), [0.0; 4], x0, &opts).unwrap();
    let mut b = a.clone();
    a.run(200);
    for _ in 0..200 {
        b.step();
    }
    let bits_of = |x: &Lanes<1, 4>| x.map(|c| c.map(f64::to_bits));
    assert_eq!(bits_of(a.states()), bits_of(b.states()));
    assert_eq!(a.states()[0][0].to_bits(), last.to_bits());
    let v0 = [[1.0]; 4];
    let mut a = EnsembleTangent::new(PerLane(sys), [0.0; 4], x0, v0, &opts).unwrap();
    let mut b = a.clone();
    a.run(200);
    for _ in 0..200 {
        b.step();
    }
    assert_eq!(bits_of(a.states()), bits_of(b.states()));
    assert_eq!(bits_of(a.vectors()), bits_of(b.vectors()));
    assert_eq!(
        a.log_growth().map(f64::to_bits),
        b.log_growth().map(f64::to_bits)
    );
    tangent_matches(PerLane(sys), sys, [0.0; 4], x0, v0, &opts, 200);
}
