//! The orbit diagram whose every value carries its certified class
//! ([`certified_orbit_diagram`]).

use crate::base::control::Control;
use crate::base::error::AnalysisError;
use crate::certify::certified_orbit::{CertifiedOrbit, certify_classified, go_on};
use crate::certify::options::CertifyOptions;
use crate::classify::classified_orbit::run_classified;
use crate::orbits::grid::orbit_grid;
use crate::sweeps::orbit_diagram::{StartPolicy, diagram};
use crate::system::traits::Jacobian;

/// Options of [`certified_orbit_diagram`]: those of one value, the start
/// policy and the transient of continued values (as in
/// [`OrbitDiagramOptions`](crate::OrbitDiagramOptions)).
///
/// # Options
/// * `certify` — per-value options. With `max_record` an undecided value
///   goes on with its window doubled as [`certified_orbit`]'s run does
///   (`rounds` and `integrated` say how far), and a continued value starts
///   where the previous value's last round ended. Default
///   [`CertifyOptions::default`].
///
/// [`certified_orbit`]: crate::certified_orbit
/// * `start` — the start policy. Default [`StartPolicy::Fresh`].
/// * `continued_transient` — transient of a value continued from the
///   previous value's end state; `None` (default): the full transient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifiedDiagramOptions {
    /// Per-value options.
    pub certify: CertifyOptions,
    /// Where each value starts.
    pub start: StartPolicy,
    /// Transient of continued values, or the full one.
    pub continued_transient: Option<f64>,
}

impl Default for CertifiedDiagramOptions {
    fn default() -> Self {
        Self {
            certify: CertifyOptions::default(),
            start: StartPolicy::Fresh,
            continued_transient: None,
        }
    }
}

/// [`classified_orbit_diagram`](crate::classified_orbit_diagram) with every
/// value certified ([`certify_classified`]): each value's run, evidence
/// and window rule's class are bit for bit the classified diagram's, and
/// its certified class is what [`certified_orbit`](crate::certified_orbit)
/// says of that run. Bitwise identical for any thread count.
///
/// # Errors
/// As [`classified_orbit_diagram`](crate::classified_orbit_diagram), and
/// [`AnalysisError::InvalidOption`] for bad certification options.
pub fn certified_orbit_diagram<S, F, const N: usize>(
    values: &[f64],
    make: F,
    t0: f64,
    x0: [f64; N],
    opts: &CertifiedDiagramOptions,
    ctl: &Control<'_>,
) -> Result<Vec<CertifiedOrbit<N>>, AnalysisError>
where
    S: Jacobian<N>,
    F: Fn(f64) -> S + Sync,
{
    let c = &opts.certify;
    c.validate(N)?;
    let mut classify = c.classify;
    classify.keep_section = true;
    diagram(
        values,
        t0,
        x0,
        &classify.orbit,
        opts.start,
        opts.continued_transient,
        ctl,
        |v, x, o, continued| {
            let sys = make(v);
            let run = run_classified(&sys, t0, x, &classify, o, orbit_grid(&sys, o)?, continued)?;
            let mut round = classify;
            round.orbit = *o;
            let first = certify_classified(&sys, t0, run, c, &round)?;
            go_on(&sys, t0, first, c, &round)
        },
        |r| r.run.orbit.escape.is_none().then_some(r.run.orbit.end),
    )
}
