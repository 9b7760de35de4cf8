//! Continuation of periodic orbits of forced systems and their
//! bifurcations: a period doubling and its cascade on the two-well Duffing
//! oscillator, the two folds of a hardening Duffing frequency response, a
//! Neimark–Sacker point of the forced van der Pol oscillator whose location
//! is known exactly, each checked against brute force where brute force
//! sees it; the Liouville check on every orbit; bad options.

use crate::common;
use crate::forced;

use std::f64::consts::TAU;

use common::sig;
use forced::{Duffing, two_well};

use analysis::{
    AnalysisError, BifurcationKind, Branch, COLLAPSE_TOL, Cancelled, CascadeOptions, CascadeStop,
    Complex, ContinuationOptions, Control, Direction, EscapeBound, Jacobian, OdeSystem,
    OrbitDiagramOptions, OrbitLabel, OrbitOptions, PeriodicOrbitError, PeriodicOrbitOptions,
    Shooting, StartPolicy, StopReason, StrobeOptions, SwitchError, continue_orbit,
    continue_orbit_with, orbit_diagram, period_doubling_cascade, period_doubling_cascade_with,
    periodic_orbit, switch_branch,
};

fn show(z: &Complex) -> String {
    if z.im == 0.0 {
        sig(z.re, 6)
    } else {
        format!(
            "{} {} {}i",
            sig(z.re, 6),
            if z.im < 0.0 { '-' } else { '+' },
            sig(z.im.abs(), 6)
        )
    }
}

/// Render a branch: its size, stop, the stability runs and the located
/// bifurcations. Asserts the Liouville check (`< 1e-8`) at every point and
/// every bifurcation.
fn check_branch<const N: usize>(b: &Branch<N>) -> String {
    for pt in &b.points {
        assert!(
            pt.orbit.liouville.rel_diff < 1e-8,
            "p = {}: {:?}",
            pt.p,
            pt.orbit.liouville
        );
    }
    let mut out = format!(
        "period {}: {} points from p = {} to p = {}, stop: {}\n",
        b.period,
        b.points.len(),
        sig(b.points[0].p, 6),
        sig(b.points.last().unwrap().p, 6),
        match &b.stop {
            StopReason::RangeEnd { p } => format!("range end {}", sig(*p, 6)),
            StopReason::Escaped(_) => "escaped".into(),
            StopReason::NewtonFailed { .. } => "Newton failed".into(),
            StopReason::StepLimit => "step limit".into(),
            StopReason::Bifurcation(k) => format!("at the first {k}"),
        }
    );
    // runs of stability along the branch
    let mut runs: Vec<(bool, usize)> = Vec::new();
    for pt in &b.points {
        match runs.last_mut() {
            Some((s, n)) if *s == pt.orbit.stable => *n += 1,
            _ => runs.push((pt.orbit.stable, 1)),
        }
    }
    let runs: Vec<String> = runs
        .iter()
        .map(|(s, n)| format!("{n} {}", if *s { "stable" } else { "unstable" }))
        .collect();
    out += &format!("  stability runs: {}\n", runs.join(", "));
    for bif in &b.bifurcations {
        assert!(
            bif.orbit.liouville.rel_diff < 1e-8,
            "{:?}",
            bif.orbit.liouville
        );
        let x: Vec<String> = bif.orbit.x().iter().map(|v| sig(*v, 6)).collect();
        out += &format!(
            "  {} at p = {}  x = ({})  critical μ = {}\n",
            bif.kind,
            sig(bif.p, 9),
            x.join(", "),
            show(&bif.critical)
        );
    }
    out
}

/// The period-1 orbit of the right well at γ = 0.2, from its orbit diagram.
const TWO_WELL_START: [f64; 2] = [0.5683889646797948, 0.4127265977520008];

fn option_of<const N: usize>(e: &PeriodicOrbitError<N>) -> &'static str {
    match e {
        PeriodicOrbitError::Analysis(AnalysisError::InvalidOption { option, .. }) => option,
        _ => "not an invalid option",
    }
}

mod bifurcations;
mod cascade;
mod failures;
mod pitchfork;
mod two_parameter;
