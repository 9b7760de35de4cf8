use super::*;

/// The first period doubling of the two-well Duffing oscillator.
///
/// I found no published value of this doubling precise enough to test
/// against (Guckenheimer & Holmes show the cascade only in figures), so the
/// value is the code's own: located on the continued branch to 1e-8
/// relative, and checked against brute force: the orbit diagram (forward
/// continuation, γ step 0.002) changes its label from period 1 to period 2
/// within one grid step of it.
#[test]
fn duffing_period_doubling_matches_the_orbit_diagram() {
    let opts = ContinuationOptions::in_range(0.2, 0.3);
    let b = continue_orbit(two_well, 0.2, TWO_WELL_START, &opts).unwrap();
    let pd: Vec<_> = b
        .bifurcations
        .iter()
        .filter(|x| x.kind == BifurcationKind::PeriodDoubling)
        .collect();
    assert_eq!(pd.len(), 1, "{:?}", b.bifurcations);
    let p_pd = pd[0].p;
    assert!((pd[0].critical.re + 1.0).abs() < 1e-6, "{}", pd[0].critical);
    // located to 1e-8 relative: 2e-8 to either side, the multiplier is on
    // either side of −1
    let near = |p: f64| {
        let o = periodic_orbit(
            &two_well(p),
            pd[0].orbit.x(),
            &PeriodicOrbitOptions::default(),
        )
        .unwrap();
        o.multipliers
            .iter()
            .map(|z| z.re)
            .fold(f64::INFINITY, f64::min)
    };
    let (below, above) = (near(p_pd * (1.0 - 2e-8)), near(p_pd * (1.0 + 2e-8)));
    assert!(below > -1.0 && above < -1.0, "{below} {above}");
    // brute force: labels of the forward orbit diagram
    let step = 0.002;
    let gammas: Vec<f64> = (0..=20).map(|i| 0.25 + step * i as f64).collect();
    let diagram = orbit_diagram(
        &gammas,
        two_well,
        0.0,
        TWO_WELL_START,
        &OrbitDiagramOptions {
            orbit: OrbitOptions {
                transient: 2000.0,
                record: 200.0,
                ..Default::default()
            },
            start: StartPolicy::Continuation(Direction::Forward),
            continued_transient: Some(1000.0),
        },
        &Control::default(),
    )
    .unwrap();
    let change = diagram
        .iter()
        .position(|o| o.label == OrbitLabel::Periodic { period: 2 })
        .unwrap();
    assert!(change > 0 && diagram[change - 1].label == OrbitLabel::Periodic { period: 1 });
    let (lo, hi) = (gammas[change - 1], gammas[change]);
    assert!(
        p_pd > lo - step && p_pd < hi + step,
        "PD at {p_pd}, label change between {lo} and {hi}"
    );
    insta::assert_snapshot!(
        "duffing_period_doubling",
        format!(
            "{}orbit diagram: period 1 at γ = {}, period 2 at γ = {}\n",
            check_branch(&b),
            sig(lo, 4),
            sig(hi, 4)
        )
    );
}

/// `x'' + 0.2x' + x + x³ = 0.3 cos ωt`, a hardening Duffing oscillator: its
/// frequency response bends to the right, with two folds bounding a
/// stretch of three orbits (the middle one unstable). Brute force sees the
/// folds as the jumps of the amplitude in orbit diagrams swept up (at the
/// upper fold) and down (at the lower one) in ω, with step 0.005.
#[test]
fn hardening_duffing_frequency_response_has_two_folds() {
    let hardening = |omega| Duffing {
        delta: 0.2,
        alpha: 1.0,
        beta: 1.0,
        gamma: 0.3,
        omega,
    };
    let opts = ContinuationOptions {
        ds_max: 0.05,
        ..ContinuationOptions::in_range(0.5, 2.5)
    };
    let b = continue_orbit(hardening, 0.5, [0.36, 0.022], &opts).unwrap();
    assert_eq!(b.stop, StopReason::RangeEnd { p: 2.5 });
    assert_eq!(b.points.last().unwrap().p, 2.5);
    let folds: Vec<f64> = b
        .bifurcations
        .iter()
        .filter(|x| x.kind == BifurcationKind::Fold)
        .map(|x| x.p)
        .collect();
    assert_eq!(folds.len(), 2, "{:?}", b.bifurcations);
    let (upper, lower) = (folds[0], folds[1]);
    assert!(upper > lower);
    // brute force: where the amplitude (largest maximum of x) jumps
    let step = 0.005;
    let omegas: Vec<f64> = (0..=40).map(|i| 1.25 + step * i as f64).collect();
    let amplitude = |direction| -> Vec<f64> {
        orbit_diagram(
            &omegas,
            hardening,
            0.0,
            [0.5, 1.0],
            &OrbitDiagramOptions {
                orbit: OrbitOptions {
                    transient: 600.0,
                    record: 60.0,
                    ..Default::default()
                },
                start: StartPolicy::Continuation(direction),
                continued_transient: Some(300.0),
            },
            &Control::default(),
        )
        .unwrap()
        .iter()
        .map(|o| {
            o.maxima
                .iter()
                .map(|m| m.value)
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect()
    };
    let jump = |a: &[f64]| -> usize {
        (1..a.len())
            .max_by(|&i, &j| (a[i] - a[i - 1]).abs().total_cmp(&(a[j] - a[j - 1]).abs()))
            .unwrap()
    };
    let up = amplitude(Direction::Forward);
    let down = amplitude(Direction::Backward);
    let (ju, jd) = (jump(&up), jump(&down));
    // in the order of ω both drop: the backward sweep jumps up as ω falls
    assert!(
        up[ju] < up[ju - 1] && down[jd] < down[jd - 1],
        "{up:?} {down:?}"
    );
    let within = |p: f64, j: usize| p > omegas[j - 1] - step && p < omegas[j] + step;
    assert!(
        within(upper, ju),
        "upper fold {upper}, jump at {}",
        omegas[ju]
    );
    assert!(
        within(lower, jd),
        "lower fold {lower}, jump at {}",
        omegas[jd]
    );
    insta::assert_snapshot!(
        "hardening_duffing_folds",
        format!(
            "{}jump down sweeping up between ω = {} and {}\njump up sweeping down between ω = {} and {}\n",
            check_branch(&b),
            sig(omegas[ju - 1], 4),
            sig(omegas[ju], 4),
            sig(omegas[jd - 1], 4),
            sig(omegas[jd], 4)
        )
    );
}

/// The forced van der Pol oscillator `x'' − μ(1 − x²)x' + x = 0.5 cos 2.5t`
/// continued in μ. Its divergence is `μ(1 − x²)`, so by Liouville's
/// formula `|μ_F|² = det M = exp(μ ∫(1 − x²) dt)` for a complex pair of
/// multipliers `μ_F`: the small forced orbit (`|x| < 1`) loses stability
/// through a Neimark–Sacker point at exactly μ = 0 (up to the RK4 map's own
/// dissipation, `O(h⁵)` per step).
#[test]
fn forced_van_der_pol_has_a_neimark_sacker_point_at_zero() {
    #[derive(Clone, Copy)]
    struct ForcedVdP {
        mu: f64,
    }
    impl OdeSystem<2> for ForcedVdP {
        fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
            [
                x[1],
                self.mu * (1.0 - x[0] * x[0]) * x[1] - x[0] + 0.5 * (2.5 * t).cos(),
            ]
        }
        fn forcing_period(&self) -> Option<f64> {
            Some(TAU / 2.5)
        }
    }
    impl Jacobian<2> for ForcedVdP {
        fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
            [
                [0.0, 1.0],
                [
                    -2.0 * self.mu * x[0] * x[1] - 1.0,
                    self.mu * (1.0 - x[0] * x[0]),
                ],
            ]
        }
    }
    let opts = ContinuationOptions::in_range(-0.5, 0.5);
    let b = continue_orbit(|mu| ForcedVdP { mu }, -0.5, [-0.1, 0.0], &opts).unwrap();
    assert_eq!(b.bifurcations.len(), 1, "{:?}", b.bifurcations);
    let ns = &b.bifurcations[0];
    assert_eq!(ns.kind, BifurcationKind::NeimarkSacker);
    assert!(ns.p.abs() < 1e-9, "{}", ns.p);
    assert!((ns.critical.abs() - 1.0).abs() < 1e-8 && ns.critical.im > 0.0);
    insta::assert_snapshot!(
        "van_der_pol_neimark_sacker",
        format!(
            "{}|p_NS| < 1e-9: true\nrotation angle arg μ = {}\n",
            check_branch(&b)
                .lines()
                .filter(|l| !l.contains("Neimark"))
                .collect::<Vec<_>>()
                .join("\n")
                + "\n",
            sig(ns.critical.im.atan2(ns.critical.re), 6)
        )
    );
}

/// The two-well period doubling and the first hardening fold relocated on
/// the convergence ladder (`relocate_bifurcation`): on a coarse grid (20
/// steps per period, so that the value's discretisation error stands far
/// above the location tolerance) RK4 at h, h/2, h/4 has an observed order of
/// at least the method's 4, and the DOPRI5 value at rtol 1e-10 lies where
/// the Richardson estimate of the finest RK4 rung's error puts the limit
/// (exactly so where the period does not move with the parameter).
#[test]
fn bifurcation_values_converge_with_the_order_of_the_map() {
    use analysis::{Dopri5Tolerances, StrobeIntegrator, observed_order, relocate_bifurcation};
    let hardening = |omega| Duffing {
        delta: 0.2,
        alpha: 1.0,
        beta: 1.0,
        gamma: 0.3,
        omega,
    };
    let pd_branch = continue_orbit(
        two_well,
        0.2,
        TWO_WELL_START,
        &ContinuationOptions::in_range(0.2, 0.3),
    )
    .unwrap();
    let fold_branch = continue_orbit(
        hardening,
        0.5,
        [0.36, 0.022],
        &ContinuationOptions {
            ds_max: 0.05,
            ..ContinuationOptions::in_range(0.5, 2.5)
        },
    )
    .unwrap();
    let on = |strobe: StrobeOptions, residual_tol: f64, fd_step: f64| ContinuationOptions {
        orbit: PeriodicOrbitOptions {
            strobe,
            residual_tol,
            ..Default::default()
        },
        fd_step,
        locate_tol: 1e-12,
        ..Default::default()
    };
    let mut out = String::new();
    for (name, branch, kind, make, fixed_period) in [
        (
            "two-well period doubling (γ)",
            &pd_branch,
            BifurcationKind::PeriodDoubling,
            &two_well as &dyn Fn(f64) -> Duffing,
            true,
        ),
        (
            "hardening upper fold (ω)",
            &fold_branch,
            BifurcationKind::Fold,
            &hardening as &dyn Fn(f64) -> Duffing,
            false,
        ),
    ] {
        let point = branch.bifurcations.iter().find(|b| b.kind == kind).unwrap();
        let h = point.orbit.grid.period / 20.0;
        let rk4: Vec<f64> = (0..3)
            .map(|i| {
                let dt = h / f64::from(1 << i);
                let o = on(
                    StrobeOptions {
                        dt,
                        ..Default::default()
                    },
                    1e-10,
                    1e-6,
                );
                relocate_bifurcation(make, branch, point, &o, &Control::default())
                    .unwrap()
                    .p
            })
            .collect();
        let (p, err) = observed_order([h, h / 2.0, h / 4.0], [rk4[0], rk4[1], rk4[2]])
            .unwrap_or_else(|| panic!("{name}: no order from {rk4:?}"));
        // at least the method's order 4 (the snapshot records the value)
        assert!(p > 3.7 && p < 5.5, "{name}: order {p}");
        let limit = rk4[2] - (rk4[1] - rk4[2]) / (2f64.powf(p) - 1.0);
        let tol = Dopri5Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        };
        let o = on(
            StrobeOptions {
                integrator: StrobeIntegrator::Dopri5(tol),
                ..Default::default()
            },
            1e-8,
            1e-5,
        );
        let dp = relocate_bifurcation(make, branch, point, &o, &Control::default())
            .unwrap()
            .p;
        // the finest RK4 rung is as far from the DOPRI5 value as its
        // Richardson error says, and the extrapolated value much nearer
        let rich = (rk4[1] - rk4[2]).abs() / (2f64.powf(p) - 1.0);
        let off = (dp - rk4[2]).abs();
        assert!(
            off > 0.5 * rich && off < 2.0 * rich,
            "{name}: DOPRI5 {dp} vs h/4 {}, Richardson error {rich}",
            rk4[2]
        );
        // the extrapolation is exact only where the grid is: in ω the
        // period moves with the parameter and the continuation keeps the
        // steps per period of its start, so the RK4 maps of two rungs are
        // not exact halvings away from the start
        if fixed_period {
            assert!(
                (dp - limit).abs() < 0.1 * rich,
                "{name}: DOPRI5 {dp} vs extrapolated {limit} (Richardson error {rich})"
            );
        }
        out += &format!(
            "{name}: h {} → {}, h/2 → {}, h/4 → {}; order {}; Richardson error of h {}; \
             DOPRI5 rtol 1e-10 → {}\n",
            sig(h, 4),
            sig(rk4[0], 9),
            sig(rk4[1], 9),
            sig(rk4[2], 9),
            sig(p, 2),
            sig(err, 1),
            sig(dp, 9)
        );
    }
    insta::assert_snapshot!("bifurcation_convergence", out);
}
