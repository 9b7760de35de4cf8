//! Ensemble stepping: every lane bit for bit the scalar stepper (state:
//! `Rk4Stepper` checked by `EscapeBound::step`; state + vector:
//! `ScalarTangent`), with the `sin`/`cos` fast path across its
//! re-synchronisations, per-lane parameters, times and initial states, and
//! per-lane escapes; on a hand-written lane system and through `PerLane`.

use analysis::{
    Ensemble, EnsembleOptions, EnsembleTangent, Escape, EscapeBound, Jacobian, LaneJacobian,
    LaneSystem, Lanes, OdeSystem, Outcome, PHASE_RESYNC_STEPS, PerLane, Rk4Stepper, ScalarTangent,
    SplitMix64, Stepper, mul_add,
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

/// Softening Duffing (`β < 0`) from a large amplitude: a finite-time
/// blow-up, beside bounded lanes.
fn blow_up(mut d: Duffing) -> Duffing {
    d.alpha = 1.0;
    d.beta = -1.0;
    d
}

/// `ẋ = a x` up to `x = 30`, `ẋ = ∞` beyond: a field that is not finite
/// where a norm escape at the bound 30 can leave the lane.
#[derive(Debug, Clone, Copy)]
struct Wall(f64);

impl Wall {
    fn field(&self, x: f64) -> f64 {
        if x > 30.0 { f64::INFINITY } else { self.0 * x }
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

mod escapes;
mod lanes;
