//! The continued branches over Figure 8 (`figures::compute::branches`):
//! the Liouville check on every orbit they use, their located bifurcation
//! points against the orbit diagram's label changes, the cost of the F
//! panel, and the audit's rules for doublings on made-up multipliers.

use std::sync::atomic::AtomicBool;
use std::sync::OnceLock;
use std::time::Instant;

use analysis::{
    linspace, BifurcationKind, Complex, Control, Direction, PeriodicOrbit, StartPolicy,
};
use figures::compute::branches::{self, doubling_chains, loses_stability, PanelBranches};
use figures::compute::diagrams::{self, PANELS};
use figures::compute::family::family;
use figures::settings;
use figures::Quality;
use model::{InitialState, Params, Variant};

/// The variants the committed figures are drawn for.
const FIGURE_SET: [Variant; 2] = [Variant::Printed, Variant::DoubleWell];

/// The publication F panel of a variant of the figure set, continued once
/// per test binary, and the seconds it took.
fn f_panel(v: Variant) -> &'static (PanelBranches, f64) {
    static PANELS: [OnceLock<(PanelBranches, f64)>; 2] = [OnceLock::new(), OnceLock::new()];
    let i = FIGURE_SET
        .iter()
        .position(|&w| w == v)
        .expect("a figure variant");
    PANELS[i].get_or_init(|| {
        let t = Instant::now();
        let pb = branches::compute_panel(
            Params::default(),
            InitialState::PAPER.to_array(),
            v,
            "f",
            &settings::branches::settings(Quality::Publication),
            &[],
            &AtomicBool::new(false),
        )
        .unwrap();
        (pb, t.elapsed().as_secs_f64())
    })
}

/// The Liouville tolerance of a period-`k` orbit: `1e-8`, or for long
/// orbits the growth the core documents (`O(kT h⁴)`: the truncation error
/// of the determinant adds up over the `k` periods), `2.5e-9 k`.
fn liouville_tol(k: usize) -> f64 {
    (2.5e-9 * k as f64).max(1e-8)
}

fn check_orbit(what: &str, o: &PeriodicOrbit<4>) {
    let tol = liouville_tol(o.period);
    assert!(
        o.liouville.rel_diff < tol,
        "{what}: period {} Liouville rel. diff. {:e} ≥ {tol:e} (det {}, exp ∫div {})",
        o.period,
        o.liouville.rel_diff,
        o.liouville.det,
        o.liouville.exp_div_integral
    );
}

/// Every orbit the figures use: seeds, branch points, located bifurcation
/// points and cascade doublings, of the publication F panels (the double
/// well's cascade to period 32 among them, where the tolerance grows with
/// `k`) and of the Kc panels at quick resolution (their publication
/// branches are checked by value in `cargo xtask figures --check`:
/// `branches_k_c.csv` has the `liouville_rel_diff` of every orbit). A
/// Liouville check that breaks (a wrong monodromy determinant or divergence
/// integral) fails on the first seed already.
#[test]
fn the_liouville_check_holds_on_every_orbit_the_figures_use() {
    let quick = settings::branches::settings(Quality::Quick);
    for v in FIGURE_SET {
        let k_c = branches::compute_panel(
            Params::default(),
            InitialState::PAPER.to_array(),
            v,
            "k_c",
            &quick,
            &[],
            &AtomicBool::new(false),
        )
        .unwrap();
        let mut n = 0;
        for pb in [&f_panel(v).0, &k_c] {
            for s in &pb.seeds {
                check_orbit(&format!("{} {} seed", v.name(), pb.name), &s.orbit);
                n += 1;
            }
            for c in &pb.curves {
                for pt in &c.branch.points {
                    check_orbit(&format!("{} {} at {}", v.name(), pb.name, pt.p), &pt.orbit);
                    n += 1;
                }
            }
            for d in &pb.detected {
                check_orbit(
                    &format!("{} {} {} at {}", v.name(), pb.name, d.point.kind, d.point.p),
                    &d.point.orbit,
                );
                n += 1;
            }
            for c in &pb.cascades {
                for d in &c.points {
                    check_orbit(&format!("{} {} doubling", v.name(), pb.name), &d.orbit);
                }
            }
        }
        assert!(n > 50, "{}: only {n} orbits", v.name());
    }
}

#[test]
fn continuing_every_branch_of_the_f_panel_is_within_budget() {
    for v in FIGURE_SET {
        let (pb, secs) = f_panel(v);
        eprintln!(
            "{}: F panel, {} branches (longest period {}), {secs:.2} s",
            v.name(),
            pb.curves.len(),
            pb.curves.iter().map(|c| c.branch.period).max().unwrap_or(0)
        );
        // the budget is 10 s on 2 free cores (about 2.5 s measured with
        // the period-32 branch and its 32 → 64 doubling, load 1.2); tests
        // run side by side, so a loaded machine gets three times that
        assert!(*secs < 30.0, "{}: {secs:.1} s", v.name());
    }
}

/// The continued stable period-`k` orbit within one grid step of `p`
/// whose largest maximum of θ is the diagram's (`theta`, within 2 %):
/// `(curve, point)`.
fn followed_point(pb: &PanelBranches, k: usize, p: f64, theta: f64) -> Option<(usize, usize)> {
    let h = pb.grid_step;
    let mut best: Option<(f64, usize, usize)> = None;
    for (ci, c) in pb.curves.iter().enumerate() {
        if c.branch.period != k {
            continue;
        }
        for (pi, (pt, m)) in c.branch.points.iter().zip(&c.maxima).enumerate() {
            let Some(t) = m.first() else { continue };
            let d = (t - theta).abs();
            if pt.orbit.stable
                && (pt.p - p).abs() <= h
                && d <= 0.02 * (1.0 + theta.abs())
                && best.is_none_or(|b| d < b.0)
            {
                best = Some((d, ci, pi));
            }
        }
    }
    best.map(|(_, c, p)| (c, p))
}

/// Whether the followed orbit (curve `ci` from point `pi`) becomes
/// unstable before its parameter leaves `[lo, hi]`, walking along the
/// curve either way.
fn ceases(pb: &PanelBranches, (ci, pi): (usize, usize), lo: f64, hi: f64) -> bool {
    let pts = &pb.curves[ci].branch.points;
    let walk = |it: &mut dyn Iterator<Item = usize>| {
        for i in it {
            let pt = &pts[i];
            if pt.p < lo || pt.p > hi {
                return false;
            }
            if !pt.orbit.stable {
                return true;
            }
        }
        false
    };
    walk(&mut (pi..pts.len())) || walk(&mut (0..=pi).rev())
}

/// The losses of stability the orbit diagram sees: in a continuation
/// sweep, a value labelled period `k` on a continued stable period-`k`
/// orbit, the next value labelled otherwise, and the followed orbit
/// unstable there (not a jump to another basin, nor a slow transient
/// labelled as a period). Each such change must have a located
/// bifurcation of a period-`k` orbit within one grid step of it.
///
/// The diagram is Figure 8's forward continuation of the F panel at
/// publication resolution (500 values, a step of 0.002 in F; with the quick
/// windows of 100 s every label change is a slow transient of an orbit
/// still stable) over its first fifth, F ≤ 0.2: a forward continuation is
/// the same run value by value whatever comes after, and the one loss of
/// stability the whole publication diagrams of the figure set show (of
/// both variants, both panels, both directions) is the double well's fold
/// near F = 0.102. Without the located fold (e.g. folds not detected, or
/// located a step away) the test fails.
#[test]
fn located_points_fall_within_one_grid_step_of_the_diagrams_label_changes() {
    let s = settings::fig8::settings(Quality::Publication);
    let (_, a, b) = PANELS[0];
    let grid = linspace(a, b, s.values);
    let values = &grid[..s.values / 5 + 1];
    let mut checked = 0;
    for v in FIGURE_SET {
        let (pb, _) = f_panel(v);
        let make = family(Params::default(), v, "f").unwrap();
        let x0 = InitialState::PAPER.to_array();
        let sweep = diagrams::sweep(
            make,
            x0,
            values,
            StartPolicy::Continuation(Direction::Forward),
            &s,
            &Control::default(),
        )
        .unwrap();
        let h = pb.grid_step;
        for (i, j) in (0..values.len()).zip(1..values.len()) {
            let (oi, oj) = (&sweep[i].run.orbit, &sweep[j].run.orbit);
            let Some(k) = oi.label.period() else {
                continue;
            };
            if oj.label.period() == Some(k) {
                continue;
            }
            let Some((_, top)) = oi.maxima_range() else {
                continue;
            };
            let (lo, hi) = (values[i], values[j]);
            let Some(at) = followed_point(pb, k, lo, top) else {
                continue;
            };
            if !ceases(pb, at, lo - h, hi + h) {
                continue;
            }
            checked += 1;
            let near: Vec<String> = pb
                .detected
                .iter()
                .filter(|d| d.point.orbit.period == k && d.point.p >= lo - h && d.point.p <= hi + h)
                .map(|d| format!("{} at {}", d.point.kind, d.point.p))
                .collect();
            eprintln!(
                "{} {}: period {k} → {} between {lo} and {hi}: {near:?}",
                v.name(),
                pb.name,
                oj.label
            );
            assert!(
                !near.is_empty(),
                "{} {}: the diagram leaves the continued period-{k} orbit between {lo} and {hi} ({} next), no located bifurcation within one grid step {h}",
                v.name(),
                pb.name,
                oj.label
            );
        }
    }
    eprintln!("{checked} label changes checked");
    // the double-well F sweep leaves its period-1 orbit at the fold near
    // F = 0.102: at least that one is seen
    assert!(checked >= 1, "no label change on a followed orbit");
}

fn c(re: f64, im: f64) -> Complex {
    Complex::new(re, im)
}

#[test]
fn a_doubling_is_a_loss_of_stability_only_if_every_other_multiplier_is_inside() {
    let pd = BifurcationKind::PeriodDoubling;
    // a stable orbit reaching −1
    assert!(loses_stability(
        pd,
        &c(-1.0, 0.0),
        &[c(-1.0, 0.0), c(0.3, 0.5), c(0.3, -0.5), c(0.1, 0.0)],
        1e-3
    ));
    // a saddle (one multiplier 1.06 outside) doubling: not a loss
    assert!(!loses_stability(
        pd,
        &c(-1.0, 0.0),
        &[c(1.06, 0.0), c(-1.0, 0.0), c(-0.8, 0.0), c(0.7, 0.0)],
        1e-3
    ));
    // within the margin of the unit circle: not a loss either
    assert!(!loses_stability(
        pd,
        &c(-1.0, 0.0),
        &[c(-1.0, 0.0), c(0.9995, 0.0)],
        1e-3
    ));
    // a Neimark–Sacker point skips the whole critical pair
    assert!(loses_stability(
        BifurcationKind::NeimarkSacker,
        &c(0.6, 0.8),
        &[c(0.6, 0.8), c(0.6, -0.8), c(0.2, 0.0), c(-0.1, 0.0)],
        1e-3
    ));
}

#[test]
fn doubling_chains_are_runs_of_stability_losing_doublings_k_2k_4k() {
    // the double-well pattern: a saddle doubling, then 2 → 4 → 8 losing,
    // then a saddle doubling of period 8
    let judged = [
        (1, 0.058, false),
        (2, 0.076, true),
        (4, 0.077, true),
        (8, 0.079, false),
        (16, 0.080, true),
    ];
    assert_eq!(
        doubling_chains(&judged),
        vec![(2, vec![0.076, 0.077]), (16, vec![0.080])]
    );
    // a classic cascade from period 1
    let classic = [(1, 0.25, true), (2, 0.30, true), (4, 0.31, true)];
    assert_eq!(doubling_chains(&classic), vec![(1, vec![0.25, 0.30, 0.31])]);
    // periods that do not double are separate chains
    assert_eq!(
        doubling_chains(&[(1, 0.1, true), (4, 0.2, true)]),
        vec![(1, vec![0.1]), (4, vec![0.2])]
    );
    assert!(doubling_chains(&[]).is_empty());
}

/// Seeds from Figure 8's windows: a window whose orbit is already on a
/// continued branch (here a point of the quick double-well F panel's own
/// period-2 cascade branch, at a value between two of its points) is
/// recognised and not continued again; a seed whose Newton run fails (a
/// period-2 "window" at a point that is no orbit) is recorded with its
/// reason and does not abort the panel.
#[test]
fn window_seeds_count_a_family_once_and_a_bad_seed_never_aborts() {
    let quick = settings::branches::settings(Quality::Quick);
    let run = |windows: &[branches::WindowSeed]| {
        branches::compute_panel(
            Params::default(),
            InitialState::PAPER.to_array(),
            Variant::DoubleWell,
            "f",
            &quick,
            windows,
            &AtomicBool::new(false),
        )
        .unwrap()
    };
    let plain = run(&[]);
    let c2 = plain
        .curves
        .iter()
        .position(|c| c.branch.period == 2 && c.branch.points.len() >= 3)
        .expect("a period-2 branch");
    let pts = &plain.curves[c2].branch.points;
    let (a, b) = (&pts[1], &pts[2]);
    let mid = 0.5 * (a.p + b.p);
    let x: [f64; 4] = std::array::from_fn(|i| 0.5 * (a.orbit.points[1][i] + b.orbit.points[1][i]));
    let on = branches::WindowSeed {
        value: mid,
        period: 2,
        x,
        width: 1,
    };
    let bad = branches::WindowSeed {
        value: 0.9,
        period: 2,
        x: [40.0, -40.0, 40.0, -40.0],
        width: 1,
    };
    let pb = run(&[on, bad]);
    assert_eq!(pb.windows.len(), 2, "{:?}", pb.windows);
    assert!(
        pb.windows[0].outcome.starts_with("on curve"),
        "{}",
        pb.windows[0].outcome
    );
    assert!(
        !pb.windows[1].outcome.starts_with("continued"),
        "{}",
        pb.windows[1].outcome
    );
    // nothing was added for either
    assert_eq!(pb.curves.len(), plain.curves.len());
}

/// A window of period 1 is a seed (Figure 8's ω panel of the printed model
/// has no orbit at its seed value, ω ≈ 0.503, where the stated initial
/// condition escapes, and is seeded only from its wide period-1 window), and
/// the symmetric period-1 orbit of the printed model loses its symmetry at a
/// pitchfork at ω = 0.87054 as ω falls: the locator's corrector, which
/// needs more iterations than a step's near the singular bordered Jacobian,
/// finds it; without them the point is missing. Both asymmetric branches
/// born there are followed.
#[test]
fn a_period_one_window_seeds_the_omega_panel_and_its_pitchfork_is_located() {
    // publication steps, no cascades (the daughters' doublings are not
    // what this checks)
    let publication = settings::branches::Settings {
        max_period: 1,
        ..settings::branches::settings(Quality::Publication)
    };
    let window = branches::WindowSeed {
        value: 1.0,
        period: 1,
        x: [0.0; 4],
        width: 1,
    };
    let pb = branches::compute_panel(
        Params::default(),
        InitialState::PAPER.to_array(),
        Variant::Printed,
        "omega",
        &publication,
        &[window],
        &AtomicBool::new(false),
    )
    .unwrap();
    assert!(pb.seeds.is_empty(), "{:?}", pb.seed_failures);
    assert!(
        pb.windows[0].outcome.starts_with("continued as curves"),
        "{}",
        pb.windows[0].outcome
    );
    let pitchfork = pb
        .detected
        .iter()
        .find(|d| d.point.kind == BifurcationKind::Pitchfork && d.point.p > 0.8)
        .unwrap_or_else(|| {
            panic!(
                "no pitchfork below ω = 1: {:?}",
                pb.detected
                    .iter()
                    .map(|d| (d.point.kind, d.point.p))
                    .collect::<Vec<_>>()
            )
        });
    assert!(
        (pitchfork.point.p - 0.87054).abs() < 1e-4,
        "{}",
        pitchfork.point.p
    );
    let born = pb
        .curves
        .iter()
        .filter(|c| matches!(c.origin, branches::Origin::BranchPoint { value } if (value - pitchfork.point.p).abs() < 1e-9))
        .count();
    assert_eq!(born, 2, "both asymmetric branches");
}

/// The brute-force check of item 6 resolves: on the publication double-well
/// F panel the doublings 2 → 4 at F = 0.07619 and 4 → 8 at 0.07743 of the
/// low-F cascade change the certified period across the located value
/// within one fine step (the fine values near a doubling are undecided on
/// Figure 8's window and are certified only with grown windows), and no
/// resolved check disagrees.
#[test]
fn the_brute_force_sweep_changes_period_where_the_doublings_were_located() {
    let (pb, _) = f_panel(Variant::DoubleWell);
    for c in &pb.doubling_checks {
        assert!(
            c.bracket.is_none() || c.agrees,
            "{} at {}: {:?} {:?}",
            c.period,
            c.value,
            c.bracket,
            c.labels
        );
    }
    for (k, value) in [(2, 0.07619), (4, 0.07743)] {
        let c = pb
            .doubling_checks
            .iter()
            .find(|c| c.period == k && (c.value - value).abs() < 1e-4)
            .unwrap_or_else(|| panic!("no check of the doubling {k} at {value}"));
        assert!(c.agrees, "{k} at {}: {:?}", c.value, c.why_unresolved());
    }
}
