//! Manifolds of saddles and the tangency where they first cross, against
//! the Melnikov threshold (exact to first order in the damping), and the
//! Melnikov closed forms against their integrals.

use analysis::{
    Control, EscapeBound, Jacobian, ManifoldOptions, MelnikovDuffing, OdeSystem, StrobeOptions,
    TangencyOptions, continue_saddle, locate_tangency, unstable_branch,
};

/// `x'' + δx' + c1 x + c3 x³ = F sin ωt`.
#[derive(Clone, Copy)]
struct Duffing {
    delta: f64,
    c1: f64,
    c3: f64,
    f: f64,
    omega: f64,
}

impl OdeSystem<2> for Duffing {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        [
            x[1],
            -self.delta * x[1] - self.c1 * x[0] - self.c3 * x[0].powi(3)
                + self.f * (self.omega * t).sin(),
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU / self.omega)
    }
}

impl Jacobian<2> for Duffing {
    fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        [
            [0.0, 1.0],
            [-self.c1 - 3.0 * self.c3 * x[0] * x[0], -self.delta],
        ]
    }
}

#[test]
fn the_jacobian_is_the_field_s_derivative() {
    let sys = Duffing {
        delta: 0.02,
        c1: 1.0,
        c3: -1.0,
        f: 0.1,
        omega: 1.0,
    };
    let (x, h) = ([0.3, -0.7], 1e-6);
    let j = sys.jacobian(0.4, &x);
    for c in 0..2 {
        let (mut up, mut dn) = (x, x);
        up[c] += h;
        dn[c] -= h;
        let (fu, fd) = (sys.rhs(0.4, &up), sys.rhs(0.4, &dn));
        for r in 0..2 {
            assert!(((fu[r] - fd[r]) / (2.0 * h) - j[r][c]).abs() < 1e-8);
        }
    }
}

#[test]
fn melnikov_closed_forms_are_their_integrals() {
    for (c1, c3, omega) in [
        (1.0, -1.0, 1.0),
        (1.0, -1.0, 0.85),
        (2.0, -0.5, 1.3),
        (-1.0, 1.0, 1.0),
        (-1.0, 1.0, 1.1),
        (-0.5, 2.0, 0.7),
    ] {
        let m = MelnikovDuffing {
            delta: 0.04,
            c1,
            c3,
            omega,
        };
        let (closed, quad) = (
            m.threshold().unwrap(),
            m.threshold_by_quadrature(40_000).unwrap(),
        );
        assert!(
            ((closed - quad) / closed).abs() < 1e-10,
            "{c1} {c3} {omega}: {closed} against {quad}"
        );
    }
    // Guckenheimer & Holmes (1983, §4.5): x'' − x + x³ = ε(γ cos ωt − δ x')
    // has transverse homoclinic orbits for γ/δ > 4 cosh(πω/2) / (3√2 πω)
    let pi = std::f64::consts::PI;
    let m = MelnikovDuffing {
        delta: 0.1,
        c1: -1.0,
        c3: 1.0,
        omega: 1.0,
    };
    let gh = 0.1 * 4.0 * (pi / 2.0).cosh() / (3.0 * 2f64.sqrt() * pi);
    assert!((m.threshold().unwrap() - gh).abs() < 1e-15);
    // a hardening single well has no saddle, so no threshold
    let hardening = MelnikovDuffing {
        c3: 1.0,
        c1: 1.0,
        ..m
    };
    assert!(
        hardening
            .threshold()
            .unwrap_err()
            .to_string()
            .contains("c3")
    );
}

fn options(periods: usize) -> TangencyOptions {
    TangencyOptions {
        manifold: ManifoldOptions {
            points: 48,
            periods,
            max_gap: 0.05,
            max_points: 6000,
            strobe: StrobeOptions {
                dt: 0.02,
                escape: EscapeBound::new(10.0),
                ..StrobeOptions::default()
            },
            ..ManifoldOptions::default()
        },
        tol: 2e-4,
    }
}

/// The tangency of `base` in F, scanned on `scan`, from the saddle at
/// `guess`, on the side of `toward`, crossing by `crossed` (or escape).
fn tangency(
    base: Duffing,
    guess: [f64; 2],
    toward: [f64; 2],
    crossed: &(dyn Fn(&[f64; 2]) -> bool + Sync),
    periods: usize,
) -> f64 {
    let scan: Vec<f64> = (0..=12).map(|k| 0.005 * k as f64).collect();
    let t = locate_tangency(
        |f| Duffing { f, ..base },
        &scan,
        guess,
        &toward,
        crossed,
        &options(periods),
        &Control::default(),
    )
    .unwrap();
    assert!(t.bracket.1 - t.bracket.0 <= 2e-4);
    t.p
}

/// `x'' + 0.02x' + c1 x + c3 x³ = F sin t` at F = 0 (F is swept).
fn unforced(c1: f64, c3: f64) -> Duffing {
    Duffing {
        delta: 0.02,
        c1,
        c3,
        f: 0.0,
        omega: 1.0,
    }
}

/// Melnikov's threshold of the oscillator `d`.
fn melnikov_of(d: Duffing) -> f64 {
    MelnikovDuffing {
        delta: d.delta,
        c1: d.c1,
        c3: d.c3,
        omega: d.omega,
    }
    .threshold()
    .unwrap()
}

/// The softening Duffing `x'' + 0.02x' + x − x³ = F sin t`: its hilltop
/// saddles' inner branches first cross (escape) within a few percent of
/// Melnikov's first-order threshold, and no later as the periods grow.
#[test]
fn the_escape_tangency_of_the_softening_duffing_is_melnikov_s() {
    let base = unforced(1.0, -1.0);
    let melnikov = melnikov_of(base);
    let never = |_: &[f64; 2]| false;
    let short = tangency(base, [1.0, 0.0], [-1.0, 0.0], &never, 12);
    let long = tangency(base, [1.0, 0.0], [-1.0, 0.0], &never, 24);
    assert!(long <= short + 2e-4, "{long} after {short}");
    // measured: 0.01930 against 0.01934 (0.2 %); first order in δ = 0.02
    assert!(
        ((long - melnikov) / melnikov).abs() < 0.02,
        "{long} against {melnikov}"
    );
}

/// The double well `x'' + 0.02x' − x + x³ = F sin t`: the branch of the
/// origin's unstable manifold into the right well first reaches the left
/// well near Melnikov's homoclinic threshold.
#[test]
fn the_homoclinic_tangency_of_the_double_well_is_melnikov_s() {
    let base = unforced(-1.0, 1.0);
    let melnikov = melnikov_of(base);
    let left = |x: &[f64; 2]| x[0] < -0.5;
    let at = tangency(base, [0.0, 0.0], [1.0, 0.0], &left, 24);
    // measured: 0.01508 against 0.01506 (0.1 %)
    assert!(
        ((at - melnikov) / melnikov).abs() < 0.02,
        "{at} against {melnikov}"
    );
}

#[test]
fn a_saddle_is_continued_and_its_branch_resolved() {
    let base = unforced(1.0, -1.0);
    let opts = options(10);
    let orbit_opts = analysis::SaddleOptions {
        strobe: opts.manifold.strobe,
        ..Default::default()
    };
    let (saddles, lost) = continue_saddle(
        |f| Duffing { f, ..base },
        &[0.0, 0.005],
        [1.0, 0.0],
        &orbit_opts,
    );
    assert!(lost.is_none(), "{lost:?}");
    // no guess at all is refused, not indexed
    let e = analysis::saddle_orbit(&base, 0.0, &[], &orbit_opts).unwrap_err();
    assert!(e.to_string().contains("guess"), "{e}");
    // unforced: the hilltop (1, 0), μ = e^{λT} with λ the positive root of
    // λ² + 0.02λ − 2 = 0
    let lambda = (-0.02 + (0.02f64 * 0.02 + 8.0).sqrt()) / 2.0;
    let mu = (lambda * std::f64::consts::TAU).exp();
    assert!((saddles[0].x[0] - 1.0).abs() < 1e-9);
    assert!(
        ((saddles[0].mu - mu) / mu).abs() < 1e-4,
        "{} against {mu}",
        saddles[0].mu
    );
    // below the tangency the inner branch falls to the well's focus: no
    // crossing, every image gap resolved, the last image near the origin
    let never = |_: &[f64; 2]| false;
    let b = unstable_branch(
        &Duffing { f: 0.005, ..base },
        &saddles[1],
        &[-1.0, 0.0],
        &never,
        &opts.manifold,
        false,
        &Control::default(),
    )
    .unwrap();
    assert!(b.crossing.is_none() && !b.capped);
    assert!(b.u.len() >= 48 && b.u.windows(2).all(|w| w[0] < w[1]));
    for k in 1..=10 {
        let image = b.image(k);
        assert!(
            image
                .windows(2)
                .all(|w| (w[0][0] - w[1][0]).hypot(w[0][1] - w[1][1]) <= 0.05)
        );
    }
    assert!(b.image(10).iter().all(|p| p[0].hypot(p[1]) < 1.0));
}
