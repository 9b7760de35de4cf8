//! Curves of folds, period doublings and Neimark–Sacker points in two
//! parameters, on systems whose curves are known exactly, and on the
//! two-well Duffing oscillator against one-parameter continuations at other
//! values of the second parameter.

use super::*;

use analysis::{
    BifurcationCurve, BifurcationPoint, Codim2Kind, CurveOptions, CurveStop, LOCATE_TOL,
    continue_curve,
};

/// The first located bifurcation of `kind` of the period-1 orbit near `x`
/// of `make(·, b)`, continued in `a` from `a0` towards `range.1` (the
/// range is `range` in either order).
fn located<S: Jacobian<N>, const N: usize>(
    make: impl Fn(f64, f64) -> S,
    b: f64,
    a0: f64,
    range: (f64, f64),
    x: [f64; N],
    kind: BifurcationKind,
) -> BifurcationPoint<N> {
    let dir = if range.1 > a0 {
        Direction::Forward
    } else {
        Direction::Backward
    };
    let opts = ContinuationOptions {
        direction: dir,
        ..ContinuationOptions::in_range(range.0.min(range.1), range.0.max(range.1))
    };
    let br = continue_orbit(|a| make(a, b), a0, x, &opts).unwrap();
    br.bifurcations
        .into_iter()
        .find(|p| p.kind == kind)
        .unwrap_or_else(|| panic!("no {kind}; stop {:?}", br.stop))
}

fn kinds<const N: usize>(c: &BifurcationCurve<N>) -> Vec<Codim2Kind> {
    c.codim2.iter().map(|p| p.kind).collect()
}

fn options(a: (f64, f64), b: (f64, f64), dir: Direction) -> CurveOptions {
    let mut o = CurveOptions::in_box(a, b);
    o.continuation.direction = dir;
    o
}

/// `x' = a + b x − x³` (no forcing; the map over 2π is its flow): the
/// period-1 orbits are the equilibria, and RK4 keeps them and has
/// `DP = R(h f′)^M = 1` exactly where `f′ = b − 3x² = 0`, so the fold
/// curve of the map is the equilibria's, `27 a² = 4 b³`, with its cusp at
/// the origin.
struct Cusp {
    a: f64,
    b: f64,
}

impl OdeSystem<1> for Cusp {
    fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
        [self.a + self.b * x[0] - x[0].powi(3)]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU)
    }
}

impl Jacobian<1> for Cusp {
    fn jacobian(&self, _t: f64, x: &[f64; 1]) -> [[f64; 1]; 1] {
        [[self.b - 3.0 * x[0] * x[0]]]
    }
}

#[test]
fn the_fold_curve_of_the_cusp_normal_form_is_exact_and_its_cusp_is_found() {
    let make = |a, b| Cusp { a, b };
    let fold = located(make, 1.0, 0.0, (1.0, -1.0), [1.0], BifurcationKind::Fold);
    // the fold of x ≈ 1 at b = 1: x = 1/√3, a = −2 / (3√3)
    assert!(
        (fold.p + 2.0 / (3.0 * 3f64.sqrt())).abs() < 1e-8,
        "{}",
        fold.p
    );
    let c = continue_curve(
        make,
        &fold,
        1.0,
        &options((-1.0, 1.0), (-1.0, 2.0), Direction::Backward),
        &Control::default(),
    )
    .unwrap();
    assert_eq!(c.kind, BifurcationKind::Fold);
    for p in &c.points {
        assert!(
            (27.0 * p.a * p.a - 4.0 * p.b.powi(3)).abs() < 1e-8,
            "({}, {})",
            p.a,
            p.b
        );
        assert!((p.critical.re - 1.0).abs() < 1e-8);
    }
    // through the cusp to the other fold, off the box at a = 1
    assert_eq!(kinds(&c), [Codim2Kind::Cusp]);
    let cusp = &c.codim2[0];
    assert!(cusp.a.hypot(cusp.b) <= cusp.error + 1e-9, "{cusp:?}");
    assert!(cusp.error <= LOCATE_TOL, "{cusp:?}");
    let CurveStop::RangeEnd { a, .. } = c.stop else {
        panic!("{:?}", c.stop)
    };
    assert_eq!(a, 1.0);
}

/// The rotating frame `x = R(t/2) u`, `u' = diag(σ₁, σ₂) u`:
/// `x' = (J/2 + R(t/2) D R(t/2)ᵀ) x` is 2π-periodic with period map
/// `R(π) e^{2πD} = −diag(e^{2πσ₁}, e^{2πσ₂})`. With `σ₁ = a − b²`,
/// `σ₂ = b − 1/2` the origin doubles on `a = b²`, and at `b = 1/2` the
/// second multiplier reaches `−1` too: a 1:2 resonance at `(1/4, 1/2)`.
struct Flip {
    a: f64,
    b: f64,
}

impl Flip {
    fn matrix(&self, t: f64) -> [[f64; 2]; 2] {
        let (s1, s2) = (self.a - self.b * self.b, self.b - 0.5);
        let (s, c) = (0.5 * t).sin_cos();
        [
            [s1 * c * c + s2 * s * s, -0.5 + (s1 - s2) * c * s],
            [0.5 + (s1 - s2) * c * s, s1 * s * s + s2 * c * c],
        ]
    }
}

impl OdeSystem<2> for Flip {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        let m = self.matrix(t);
        [
            m[0][0] * x[0] + m[0][1] * x[1],
            m[1][0] * x[0] + m[1][1] * x[1],
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU)
    }
}

impl Jacobian<2> for Flip {
    fn jacobian(&self, t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
        self.matrix(t)
    }
}

#[test]
fn the_flip_curve_of_a_rotating_frame_is_a_parabola_with_a_1_to_2_resonance() {
    let make = |a, b| Flip { a, b };
    let pd = located(
        make,
        0.3,
        -0.5,
        (-0.5, 0.5),
        [0.0, 0.0],
        BifurcationKind::PeriodDoubling,
    );
    assert!((pd.p - 0.09).abs() < 1e-7, "{}", pd.p);
    let c = continue_curve(
        make,
        &pd,
        0.3,
        &options((-1.0, 1.0), (0.0, 0.8), Direction::Forward),
        &Control::default(),
    )
    .unwrap();
    // RK4's error in σ₁ at h = 2π/629 is below 1e-7
    for p in &c.points {
        assert!((p.a - p.b * p.b).abs() < 1e-7, "({}, {})", p.a, p.b);
    }
    assert_eq!(kinds(&c), [Codim2Kind::Resonance1to2]);
    let r = &c.codim2[0];
    assert!(r.error <= LOCATE_TOL, "{r:?}");
    assert!((r.a - 0.25).hypot(r.b - 0.5) <= r.error + 1e-7, "{r:?}");
    assert_eq!(
        c.stop,
        CurveStop::RangeEnd {
            a: c.points.last().unwrap().a,
            b: 0.8
        }
    );
    // stable otherwise below the resonance, not above it
    assert!(c.points.iter().all(|p| p.others_stable == (p.b < 0.5)));
}

/// The Hopf normal form `z' = (σ + iβ) z − |z|² z` sampled every 2π:
/// the origin's multipliers are `e^{2π(σ ± iβ)}`. With `σ = a − b²`,
/// `β = b` it has a Neimark–Sacker point on `a = b²` with `κ = cos 2πb`:
/// the 1:4 resonance at `b = 1/4`, the 1:3 at `b = 1/3`.
struct Torus {
    a: f64,
    b: f64,
}

impl OdeSystem<2> for Torus {
    fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
        let (s, w) = (self.a - self.b * self.b, self.b);
        let r2 = x[0] * x[0] + x[1] * x[1];
        [
            s * x[0] - w * x[1] - r2 * x[0],
            w * x[0] + s * x[1] - r2 * x[1],
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU)
    }
}

impl Jacobian<2> for Torus {
    fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        let (s, w) = (self.a - self.b * self.b, self.b);
        let r2 = x[0] * x[0] + x[1] * x[1];
        [
            [s - r2 - 2.0 * x[0] * x[0], -w - 2.0 * x[0] * x[1]],
            [w - 2.0 * x[0] * x[1], s - r2 - 2.0 * x[1] * x[1]],
        ]
    }
}

#[test]
fn the_neimark_sacker_curve_of_the_hopf_normal_form_meets_the_1_to_3_and_1_to_4_resonances() {
    let make = |a, b| Torus { a, b };
    let ns = located(
        make,
        0.3,
        -0.2,
        (-0.2, 0.5),
        [0.0, 0.0],
        BifurcationKind::NeimarkSacker,
    );
    assert!((ns.p - 0.09).abs() < 1e-7, "{}", ns.p);
    let mut found = Vec::new();
    for dir in [Direction::Forward, Direction::Backward] {
        let c = continue_curve(
            make,
            &ns,
            0.3,
            &options((-1.0, 1.0), (0.2, 0.4), dir),
            &Control::default(),
        )
        .unwrap();
        for p in &c.points {
            assert!((p.a - p.b * p.b).abs() < 1e-7, "({}, {})", p.a, p.b);
            assert!(!p.neutral_saddle);
            let theta = TAU * p.b;
            assert!((p.critical.re - theta.cos()).abs() < 1e-6);
        }
        assert!(matches!(c.stop, CurveStop::RangeEnd { .. }), "{:?}", c.stop);
        found.extend(c.codim2);
    }
    let at = |k: Codim2Kind| {
        let p = found.iter().find(|p| p.kind == k).unwrap();
        (p.b, p.error)
    };
    assert_eq!(found.len(), 2, "{found:?}");
    let (b3, e3) = at(Codim2Kind::Resonance1to3);
    let (b4, e4) = at(Codim2Kind::Resonance1to4);
    assert!(e3 <= LOCATE_TOL && e4 <= LOCATE_TOL, "{found:?}");
    assert!((b3 - 1.0 / 3.0).abs() <= e3 + 1e-7 && (b4 - 0.25).abs() <= e4 + 1e-7);
}

/// The Hopf normal form with `σ = a² + b² − 1/25` and `β = 0.3`: the
/// Neimark–Sacker curve is the circle of radius 1/5, a closed curve (no
/// resonance on it: `κ = cos 0.6π` throughout).
struct Ring {
    a: f64,
    b: f64,
}

impl Ring {
    fn torus(&self) -> Torus {
        // Torus has σ = a − b², β = b: choose its (a, b) to give these
        Torus {
            a: self.a * self.a + self.b * self.b - 0.04 + 0.09,
            b: 0.3,
        }
    }
}

impl OdeSystem<2> for Ring {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        self.torus().rhs(t, x)
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU)
    }
}

impl Jacobian<2> for Ring {
    fn jacobian(&self, t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        self.torus().jacobian(t, x)
    }
}

#[test]
fn a_closed_neimark_sacker_curve_stops_when_it_closes() {
    let make = |a, b| Ring { a, b };
    let ns = located(
        make,
        0.0,
        -0.5,
        (-0.5, 0.0),
        [0.0, 0.0],
        BifurcationKind::NeimarkSacker,
    );
    assert!((ns.p + 0.2).abs() < 1e-7, "{}", ns.p);
    let mut o = options((-1.0, 1.0), (-1.0, 1.0), Direction::Forward);
    o.continuation.ds_max = 0.02;
    let c = continue_curve(make, &ns, 0.0, &o, &Control::default()).unwrap();
    assert_eq!(c.stop, CurveStop::Closed { shift: 0 });
    assert!(c.codim2.is_empty(), "{:?}", c.codim2);
    for p in &c.points {
        assert!((p.a.hypot(p.b) - 0.2).abs() < 1e-7, "({}, {})", p.a, p.b);
    }
    // once round: 2π · 0.2 in steps of at most 0.02
    assert!(
        c.points.len() >= 60 && c.points.len() < 120,
        "{}",
        c.points.len()
    );
}

/// The two-well Duffing oscillator's first doubling continued in (γ, ω):
/// at a point of the curve away from ω = 1.2, a one-parameter
/// continuation in γ at that ω locates the doubling at the curve's γ (an
/// independent method: the one-parameter test function, not the augmented
/// system).
#[test]
fn a_duffing_doubling_curve_passes_through_the_one_parameter_doublings() {
    let make = |g: f64, w: f64| Duffing {
        omega: w,
        ..two_well(g)
    };
    let pd = located(
        make,
        1.2,
        0.2,
        (0.2, 0.3),
        TWO_WELL_START,
        BifurcationKind::PeriodDoubling,
    );
    let mut o = options((0.1, 0.5), (1.15, 1.25), Direction::Forward);
    o.continuation.max_steps = 40;
    let c = continue_curve(make, &pd, 1.2, &o, &Control::default()).unwrap();
    assert!(c.points.len() > 3, "{:?}", c.stop);
    let p = &c.points[c.points.len() / 2];
    assert!((p.b - 1.2).abs() > 0.005, "{}", p.b);
    let again = located(
        make,
        p.b,
        p.a - 0.02,
        (p.a - 0.02, p.a + 0.02),
        p.orbit.x(),
        BifurcationKind::PeriodDoubling,
    );
    assert!((again.p - p.a).abs() < 1e-6 * p.a, "{} vs {}", again.p, p.a);
}

#[test]
fn a_branch_point_is_not_a_curve_start() {
    let make = |a, b| Cusp { a, b };
    let mut fold = located(make, 1.0, 0.0, (1.0, -1.0), [1.0], BifurcationKind::Fold);
    fold.kind = BifurcationKind::BranchPoint;
    let e = continue_curve(
        make,
        &fold,
        1.0,
        &CurveOptions::in_box((-1.0, 1.0), (-1.0, 2.0)),
        &Control::default(),
    )
    .unwrap_err();
    assert_eq!(option_of(&e), "kind");
    let e = continue_curve(
        make,
        &fold,
        3.0,
        &CurveOptions::in_box((-1.0, 1.0), (-1.0, 2.0)),
        &Control::default(),
    )
    .unwrap_err();
    assert_eq!(option_of(&e), "kind");
}
