//! The continued periodic-orbit branches of Figure 8's four panels (F, ω,
//! Kc, cs):
//! the `branches` figure draws them over the orbit-diagram cloud, the
//! `bifurcations` table lists their located points, and the audit reads
//! both.
//!
//! # Method
//! For each panel, the period-1 orbits at the seed value (the second value
//! of Figure 8's grid) are found by damped Newton on the stroboscopic map
//! ([`analysis::periodic_orbit()`]) from the end state of a run from the
//! stated initial condition after Figure 8's fresh transient, and from each
//! equilibrium of the unforced system (the forced response near it);
//! distinct orbits are the seeds (`seeds.rs`). Each seed is continued in
//! the panel's parameter over the panel's range in both directions by
//! pseudo-arclength continuation (Keller 1977;
//! [`analysis::continue_orbit_with`]; `continuation.rs`), which locates
//! folds, period doublings and Neimark–Sacker points on the way by their
//! test functions (Kuznetsov, *Elements of Applied Bifurcation Theory*,
//! §10.3). At every period doubling of a period-1 branch the doubled orbit
//! born there is found and checked ([`analysis::switch_branch`]: it must
//! collapse onto its parent with the square-root law) and the cascade
//! followed over such daughters only ([`analysis::period_doubling_cascade_from`]; `cascade.rs`) up
//! to [`Settings::max_period`] (once per doubling value: the symmetric twin
//! of an orbit of a double-well variant doubles at the same value, and its
//! cascade is the mirror image).
//!
//! The stable orbits of Figure 8's periodic windows that lie on no branch
//! yet are seeds too (`windows.rs`): those of period 1 right after the
//! seeds, so that their branch points and doublings are followed like the
//! seeds' (the printed model's ω panel has no orbit at its seed value and
//! is seeded by its period-1 window alone), the longer ones after the
//! cascades, which may already have reached them.
//!
//! Every branch point carries the local maxima of θ over its `k` periods
//! (from [`analysis::orbit()`] on the same step grid as Figure 8), so a
//! branch is drawn in the coordinates of the orbit diagram.
//!
//! `rules.rs` holds the rules the audit applies to cascades (a loss of
//! stability, chains of doublings), `course.rs` the course of a period-1
//! orbit as the parameter grows. The family uses the settings, the
//! one-parameter families of the model ([`crate::compute::family`]) and
//! Figure 8's panel ranges ([`crate::compute::diagrams::PANELS`]).

mod brute_force;
mod cascade;
mod continuation;
mod course;
mod pitchfork;
mod rules;
mod seeds;
mod windows;

pub use brute_force::{DoublingCheck, FINE_VALUES};
pub use windows::{window_seeds, WindowOutcome, WindowSeed};

pub use continuation::{continuation_options, orbit_maxima, same_value, stop_text};
pub use course::{course_text, Loss, Period1Course};
pub use rules::{doubling_chains, loses_stability, UNIT_MARGIN};

use std::sync::atomic::AtomicBool;

use analysis::{
    continue_orbit_with, linspace, BifurcationKind, BifurcationPoint, Branch, Control, Direction,
    PeriodicOrbit,
};
use model::{Params, Variant};
use rayon::prelude::*;

use crate::compute::diagrams::Panel;
use crate::compute::family::family;
use crate::error::FigureError;
use crate::settings::branches::Settings;
use continuation::{curve_of, range_of, same_point, to_figure_error};

/// The panels of Figure 8 whose branches are continued: JSON names.
pub const PANELS: [&str; 4] = ["f", "omega", "k_c", "c_s"];

/// Where a seed orbit was found from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeedSource {
    /// The end state of the run from the sweep's initial condition (the
    /// stated one, or the audit's attractor point in its second reading)
    /// after Figure 8's fresh transient.
    Initial,
    /// An equilibrium of the unforced system.
    Equilibrium(model::EquilibriumName),
}

impl SeedSource {
    /// As the caption and the table say it.
    pub fn describe(self) -> String {
        match self {
            SeedSource::Initial => "the initial condition after the transient".into(),
            SeedSource::Equilibrium(n) => format!("the equilibrium {}", n.label()),
        }
    }
}

/// A period-1 orbit at the seed value, from which branches are continued.
#[derive(Debug, Clone, PartialEq)]
pub struct Seed {
    /// The parameter value.
    pub value: f64,
    /// Where Newton started.
    pub source: SeedSource,
    /// The orbit.
    pub orbit: PeriodicOrbit<4>,
}

/// How a curve was obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Origin {
    /// Continued from seed `seed` in `direction`.
    Seed {
        /// Index into [`PanelBranches::seeds`].
        seed: usize,
        /// Towards increasing (`Forward`) or decreasing parameter.
        direction: Direction,
    },
    /// A branch of cascade `cascade` ([`PanelBranches::cascades`]).
    Cascade {
        /// Index into [`PanelBranches::cascades`].
        cascade: usize,
    },
    /// A branch born at the branch point at this value (one of the two
    /// new branches of a pitchfork).
    BranchPoint {
        /// The parameter of the branch point.
        value: f64,
    },
    /// Continued from the stable period-`period` orbit of a periodic
    /// window of Figure 8 at `value` ([`WindowSeed`]).
    Window {
        /// The window's middle value.
        value: f64,
        /// The period.
        period: usize,
    },
}

/// Where a branch was born: the bifurcation of its parent it collapses
/// onto.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Birth {
    /// The parent curve (index into [`PanelBranches::curves`]).
    pub parent: usize,
    /// The parameter of the bifurcation (a period doubling).
    pub at: f64,
    /// The measured collapse exponent of the amplitude in the parameter
    /// distance (`1/2` for a branch born there; accepted within
    /// [`analysis::COLLAPSE_TOL`]).
    pub exponent: f64,
}

/// One continued branch with the maxima of θ of its orbits.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// How it was obtained.
    pub origin: Origin,
    /// The bifurcation it was born at, for a branch switched onto.
    pub born: Option<Birth>,
    /// The branch (points, bifurcations, stop).
    pub branch: Branch<4>,
    /// Per branch point, the local maxima of θ over its `k` periods, in
    /// decreasing order.
    pub maxima: Vec<Vec<f64>>,
}

/// A followed cascade from a period doubling of a period-1 branch.
#[derive(Debug, Clone, PartialEq)]
pub struct CascadeRun {
    /// The doublings, the period-1 one first: `(period that doubles, value)`.
    pub doublings: Vec<(usize, f64)>,
    /// `δ_n = (p_n − p_{n−1}) / (p_{n+1} − p_n)` over the doublings.
    pub feigenbaum: Vec<f64>,
    /// Why it stopped, as text.
    pub stop: String,
    /// Whether each doubled orbit is stable right after its doubling (on
    /// its first continued point).
    pub supercritical: Vec<bool>,
    /// The located doublings themselves (same order as `doublings`).
    pub points: Vec<BifurcationPoint<4>>,
    /// Per switch, the collapse exponent of the daughter (`1/2` expected):
    /// the daughter of `doublings[i]` collapses with `collapse_exponents[i]`.
    pub collapse_exponents: Vec<f64>,
}

/// A located bifurcation point, once (duplicates found on several curves
/// merged).
#[derive(Debug, Clone, PartialEq)]
pub struct Detected {
    /// The curve it was first found on (index into [`PanelBranches::curves`]).
    pub curve: usize,
    /// The point.
    pub point: BifurcationPoint<4>,
    /// The largest maximum of θ on its orbit (for the marker).
    pub theta_max: f64,
}

/// The branches of one panel.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelBranches {
    /// JSON name of the parameter.
    pub name: &'static str,
    /// The panel's range.
    pub range: (f64, f64),
    /// Figure 8's grid step on this panel.
    pub grid_step: f64,
    /// The seeds.
    pub seeds: Vec<Seed>,
    /// Why no seed was found from a source (text per failed source).
    pub seed_failures: Vec<String>,
    /// Why a side of a branch point gave no new branch (text per side).
    pub switch_failures: Vec<String>,
    /// The periodic windows of Figure 8 looked at, and what became of each.
    pub windows: Vec<WindowOutcome>,
    /// Every located doubling of a stable orbit, checked by a brute-force
    /// certified orbit diagram around it.
    pub doubling_checks: Vec<DoublingCheck>,
    /// Every continued branch.
    pub curves: Vec<Curve>,
    /// The cascades followed.
    pub cascades: Vec<CascadeRun>,
    /// Every located bifurcation point, in the order found.
    pub detected: Vec<Detected>,
}

impl PanelBranches {
    /// The symbol and unit of the parameter.
    pub fn symbol_unit(&self) -> (&'static str, &'static str) {
        model::field(self.name).map_or(("?", ""), |f| (f.symbol, f.unit))
    }

    /// The period-1 curves continued from the seed of `source` (forward
    /// first).
    pub fn seed_curves(&self, source: SeedSource) -> Vec<&Curve> {
        let Some(i) = self.seeds.iter().position(|s| s.source == source) else {
            return Vec::new();
        };
        let mut c: Vec<&Curve> = self
            .curves
            .iter()
            .filter(|c| matches!(c.origin, Origin::Seed { seed, .. } if seed == i))
            .collect();
        c.sort_by_key(|c| match c.origin {
            Origin::Seed {
                direction: Direction::Forward,
                ..
            } => 0,
            _ => 1,
        });
        c
    }
}

/// Every branch of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantBranches {
    /// The variant.
    pub variant: Variant,
    /// One per [`PANELS`] entry.
    pub panels: Vec<PanelBranches>,
}

impl VariantBranches {
    /// The panel of `name`.
    pub fn panel(&self, name: &str) -> Option<&PanelBranches> {
        self.panels.iter().find(|p| p.name == name)
    }
}

/// The branches of both panels of `variant` (in parallel on the rayon pool).
///
/// # Errors
/// As [`compute_panel`].
pub fn compute(
    p: Params,
    x0: [f64; 4],
    variant: Variant,
    s: &Settings,
    diagrams: &[Panel],
    cancel: &AtomicBool,
) -> Result<VariantBranches, FigureError> {
    let panels = PANELS
        .par_iter()
        .map(|&name| {
            let windows = diagrams
                .iter()
                .find(|d| d.name == name)
                .map_or_else(Vec::new, window_seeds);
            compute_panel(p, x0, variant, name, s, &windows, cancel)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(VariantBranches { variant, panels })
}

/// The branches of one panel of `variant` at `p` (see the module docs),
/// over Figure 8's range of `name`.
///
/// # Errors
/// An invalid parameter value, cancellation.
pub fn compute_panel(
    p: Params,
    x0: [f64; 4],
    variant: Variant,
    name: &'static str,
    s: &Settings,
    window_list: &[WindowSeed],
    cancel: &AtomicBool,
) -> Result<PanelBranches, FigureError> {
    compute_panel_over(p, x0, variant, name, range_of(name), s, window_list, cancel)
}

/// The branches of the parameter field `name` of `variant` at `p` over
/// `range` (any field: Figure 8's panels use [`compute_panel`]), seeded as
/// the module docs say at the second of `s.diagram.values` values of the
/// range.
///
/// # Errors
/// An unknown field, an invalid parameter value, cancellation.
#[allow(clippy::too_many_arguments)]
pub fn compute_panel_over(
    p: Params,
    x0: [f64; 4],
    variant: Variant,
    name: &'static str,
    range: (f64, f64),
    s: &Settings,
    window_list: &[WindowSeed],
    cancel: &AtomicBool,
) -> Result<PanelBranches, FigureError> {
    let values = linspace(range.0, range.1, s.diagram.values);
    for &v in &values {
        p.with(name, v)?;
    }
    let grid_step = values.get(1).map_or(range.1 - range.0, |v| v - values[0]);
    let make = family(p, variant, name)?;
    let ctl = Control {
        cancel: Some(cancel),
        on_progress: None,
    };
    // seeds at the second grid value
    let value = values.get(1).copied().unwrap_or(range.0);
    let (seeds, seed_failures) =
        seeds::seeds(&make(value), &p.with(name, value)?, variant, value, x0, s)?;
    // both directions from every seed
    let tasks: Vec<(usize, Direction)> = (0..seeds.len())
        .flat_map(|i| [(i, Direction::Forward), (i, Direction::Backward)])
        .collect();
    // independent: continued in parallel, kept in task order
    let mut curves = tasks
        .par_iter()
        .map(|&(i, dir)| {
            let c = continuation_options(s, range, dir);
            let b = continue_orbit_with(make, value, seeds[i].orbit.x(), &c, &ctl)
                .map_err(to_figure_error)?;
            Ok(curve_of(
                &make,
                Origin::Seed {
                    seed: i,
                    direction: dir,
                },
                b,
            ))
        })
        .collect::<Result<Vec<_>, FigureError>>()?;
    // the stable period-1 orbits of Figure 8's windows not on a branch yet,
    // before the switches, so that their branch points and doublings are
    // followed too (the longer windows after the cascades, which may have
    // reached them)
    let mut budget = s.max_window_seeds;
    let (period_1, longer): (Vec<WindowSeed>, Vec<WindowSeed>) =
        window_list.iter().partition(|w| w.period == 1);
    let mut windows = windows::follow(make, &period_1, &mut budget, s, range, &mut curves, &ctl)?;
    let mut detected: Vec<Detected> = Vec::new();
    let note = |detected: &mut Vec<Detected>, curves: &[Curve]| {
        for (ci, c) in curves.iter().enumerate() {
            for b in &c.branch.bifurcations {
                if !detected.iter().any(|d| same_point(&d.point, b)) {
                    let theta_max = orbit_maxima(&make(b.p), &b.orbit)
                        .first()
                        .copied()
                        .unwrap_or(b.orbit.x()[0]);
                    detected.push(Detected {
                        curve: ci,
                        point: b.clone(),
                        theta_max,
                    });
                }
            }
        }
    };
    note(&mut detected, &curves);
    // the new branches of the branch points of the period-1 branches (the
    // symmetric twin of a point, at the same value, once)
    let branch_points: Vec<(usize, BifurcationPoint<4>)> = detected
        .iter()
        .filter(|d| {
            matches!(
                d.point.kind,
                BifurcationKind::BranchPoint | BifurcationKind::Pitchfork
            ) && d.point.orbit.period == 1
        })
        .map(|d| (d.curve, d.point.clone()))
        .collect();
    let mut switched: Vec<f64> = Vec::new();
    let mut switch_failures = Vec::new();
    for (parent, bp) in branch_points {
        if switched.iter().any(|&q| same_value(q, bp.p)) {
            continue;
        }
        switched.push(bp.p);
        for why in pitchfork::follow(make, &bp, parent, s, range, &mut curves, &ctl)? {
            switch_failures.push(format!("branch point at {}: {why}", bp.p));
        }
    }
    note(&mut detected, &curves);
    // cascades from the period doublings of the period-1 branches
    let doublings: Vec<(usize, BifurcationPoint<4>)> = detected
        .iter()
        .filter(|d| d.point.kind == BifurcationKind::PeriodDoubling && d.point.orbit.period == 1)
        .map(|d| (d.curve, d.point.clone()))
        .collect();
    let mut starts: Vec<(usize, BifurcationPoint<4>, Direction)> = Vec::new();
    for (parent, pd) in doublings {
        // a symmetric twin (double-well variants: θ → −θ half a period
        // later) doubles at the same value with the same cascade; it is
        // followed once
        if starts.iter().any(|(_, q, _)| same_value(q.p, pd.p)) {
            continue;
        }
        let heading = cascade::heading_at(&curves[parent].branch, &pd);
        starts.push((parent, pd, heading));
    }
    // the cascades are independent: followed in parallel, joined in order
    let followed = starts
        .par_iter()
        .enumerate()
        .map(|(index, (_, pd, heading))| cascade::follow(make, pd, *heading, s, range, index, &ctl))
        .collect::<Result<Vec<_>, _>>()?;
    let cascades: Vec<CascadeRun> = followed
        .into_iter()
        .zip(&starts)
        .map(|(f, (parent, _, _))| cascade::join(f, *parent, &mut curves))
        .collect();
    // the stable orbits of Figure 8's longer windows not on a branch yet
    windows.extend(windows::follow(
        make,
        &longer,
        &mut budget,
        s,
        range,
        &mut curves,
        &ctl,
    )?);
    note(&mut detected, &curves);
    // the located doublings of stable orbits against a brute-force sweep
    let mut doubling_checks: Vec<DoublingCheck> = Vec::new();
    for d in &detected {
        let b = &d.point;
        if b.kind != BifurcationKind::PeriodDoubling
            || !loses_stability(b.kind, &b.critical, &b.orbit.multipliers, UNIT_MARGIN)
            || doubling_checks
                .iter()
                .any(|c| c.period == b.orbit.period && same_value(c.value, b.p))
        {
            continue;
        }
        let parent = &curves[d.curve].branch;
        doubling_checks.push(brute_force::check_doubling(
            make, b, parent, grid_step, range, s, &ctl,
        )?);
    }
    Ok(PanelBranches {
        name,
        range,
        grid_step,
        seeds,
        seed_failures,
        switch_failures,
        windows,
        doubling_checks,
        curves,
        cascades,
        detected,
    })
}
