//! Orbit diagrams: [`orbit`](fn@crate::orbit) at each value of a parameter, with an
//! explicit start policy.
//!
//! # Method
//! [`orbit_diagram`] runs one parameter's values with a [`StartPolicy`]:
//! `Fresh` (every value from the same initial state, in parallel on rayon
//! via [`sweep`]) or `Continuation` forward or backward (each value from the
//! previous value's end state, sequentially via [`continuation`]), so
//! hysteresis and coexisting attractors show up as differences between the
//! policies instead of depending on an accident of ordering. A diagram of
//! orbit labels is not a bifurcation diagram proper: it cannot see unstable
//! orbits nor tell a slow transient from a long period.

use crate::base::control::Control;
use crate::base::error::{AnalysisError, require_finite, require_finite_state};
use crate::base::sweep::{Direction, continuation, sweep};
use crate::orbits::grid::{OrbitOptions, orbit_grid};
use crate::orbits::orbit::{Orbit, run};
use crate::system::traits::OdeSystem;

/// Where each parameter value of an [`orbit_diagram`] starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StartPolicy {
    /// Every value from the same initial state (independent; parallel).
    Fresh,
    /// Each value from the previous value's end state, walking the values
    /// in the given direction (sequential). The first value, and any value
    /// after an escape, starts from the initial state.
    Continuation(Direction),
}

impl StartPolicy {
    /// `fresh`, `forward` or `backward`.
    pub fn name(&self) -> &'static str {
        match self {
            StartPolicy::Fresh => "fresh",
            StartPolicy::Continuation(Direction::Forward) => "forward",
            StartPolicy::Continuation(Direction::Backward) => "backward",
        }
    }

    /// The three policies: fresh, forward, backward.
    pub const ALL: [StartPolicy; 3] = [
        StartPolicy::Fresh,
        StartPolicy::Continuation(Direction::Forward),
        StartPolicy::Continuation(Direction::Backward),
    ];
}

/// Options of [`orbit_diagram`].
///
/// # Options
/// * `orbit` — per-value options. Default [`OrbitOptions::default`].
/// * `start` — the start policy. Default [`StartPolicy::Fresh`].
/// * `continued_transient` — transient for a value that starts from the
///   previous value's end state (already on, or next to, an attractor).
///   `None` (default): `orbit.transient`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitDiagramOptions {
    /// Per-value options.
    pub orbit: OrbitOptions,
    /// Where each value starts.
    pub start: StartPolicy,
    /// Transient of continued values, or the full one.
    pub continued_transient: Option<f64>,
}

impl Default for OrbitDiagramOptions {
    fn default() -> Self {
        Self {
            orbit: OrbitOptions::default(),
            start: StartPolicy::Fresh,
            continued_transient: None,
        }
    }
}

/// An orbit diagram: [`orbit`](fn@crate::orbit) at each of `values`, with the system
/// `make(value)`, starting as `opts.start` says (a fresh value from
/// `(t0, x0)`, a continued one from the previous value's end state at
/// `t0`). Results are in the order of `values` whatever the direction.
/// Results are bitwise identical for any thread count.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options (before anything runs),
/// [`AnalysisError::AtValue`] for the first value whose system rejects
/// them, [`AnalysisError::Cancelled`] if `ctl` cancelled the sweep.
pub fn orbit_diagram<S, F, const N: usize>(
    values: &[f64],
    make: F,
    t0: f64,
    x0: [f64; N],
    opts: &OrbitDiagramOptions,
    ctl: &Control<'_>,
) -> Result<Vec<Orbit<N>>, AnalysisError>
where
    S: OdeSystem<N>,
    F: Fn(f64) -> S + Sync,
{
    diagram(
        values,
        t0,
        x0,
        &opts.orbit,
        opts.start,
        opts.continued_transient,
        ctl,
        |v, x, o, continued| {
            let sys = make(v);
            run(&sys, t0, x, o, orbit_grid(&sys, o)?, continued)
        },
        |o| o.escape.is_none().then_some(o.end),
    )
}

/// The sweep behind [`orbit_diagram`] and
/// [`classified_orbit_diagram`](crate::classified_orbit_diagram): `one(v,
/// start, opts, continued)` at each value with the start policy, `end(r)`
/// the state a continuation goes on from (`None` after an escape: the next
/// value starts from `x0`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn diagram<R: Send, const N: usize>(
    values: &[f64],
    t0: f64,
    x0: [f64; N],
    fresh_opts: &OrbitOptions,
    start: StartPolicy,
    continued_transient: Option<f64>,
    ctl: &Control<'_>,
    one: impl Fn(f64, [f64; N], &OrbitOptions, bool) -> Result<R, AnalysisError> + Sync,
    end: impl Fn(&R) -> Option<[f64; N]> + Sync,
) -> Result<Vec<R>, AnalysisError> {
    fresh_opts.validate(N)?;
    require_finite("t0", t0)?;
    require_finite_state(&x0)?;
    let continued_opts = OrbitOptions {
        transient: continued_transient.unwrap_or(fresh_opts.transient),
        ..*fresh_opts
    };
    continued_opts
        .validate(N)
        .map_err(|e| e.renamed("continued_transient"))?;
    let results: Vec<Result<R, AnalysisError>> = match start {
        StartPolicy::Fresh => sweep(values, |_, v| one(v, x0, fresh_opts, false), ctl)?,
        StartPolicy::Continuation(direction) => continuation(
            values,
            None,
            direction,
            |_, v, start: Option<[f64; N]>| {
                let r = match start {
                    Some(x) => one(v, x, &continued_opts, true),
                    None => one(v, x0, fresh_opts, false),
                };
                let next = r.as_ref().ok().and_then(&end);
                (r, next)
            },
            ctl,
        )?,
    };
    results
        .into_iter()
        .enumerate()
        .map(|(index, r)| {
            r.map_err(|error| AnalysisError::AtValue {
                index,
                value: values[index].to_string(),
                source: Box::new(error),
            })
        })
        .collect()
}
