//! The orbit diagram whose every value carries its class
//! ([`classified_orbit_diagram`]).

use crate::base::control::Control;
use crate::base::error::AnalysisError;
use crate::orbits::grid::orbit_grid;
use crate::sweeps::orbit_diagram::{StartPolicy, diagram};
use crate::system::traits::Jacobian;

use crate::classify::classified_orbit::{ClassifiedOrbit, ClassifyOptions, run_classified};
/// Options of [`classified_orbit_diagram`]: those of one value, the start
/// policy and the transient of continued values (as in
/// [`OrbitDiagramOptions`](crate::OrbitDiagramOptions)).
///
/// # Options
/// * `classify` — per-value options. Default [`ClassifyOptions::default`].
/// * `start` — the start policy. Default [`StartPolicy::Fresh`].
/// * `continued_transient` — transient of a value continued from the
///   previous value's end state; `None` (default): the full transient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassifiedDiagramOptions {
    /// Per-value options.
    pub classify: ClassifyOptions,
    /// Where each value starts.
    pub start: StartPolicy,
    /// Transient of continued values, or the full one.
    pub continued_transient: Option<f64>,
}

impl Default for ClassifiedDiagramOptions {
    fn default() -> Self {
        Self {
            classify: ClassifyOptions::default(),
            start: StartPolicy::Fresh,
            continued_transient: None,
        }
    }
}

/// [`classified_orbit`](crate::classified_orbit()) at each of `values` with the system `make(value)`,
/// started as `opts.start` says: an orbit diagram whose every value carries
/// its class (see [`orbit_diagram`](crate::orbit_diagram())). Each value's
/// orbit is bit for bit the one [`orbit_diagram`](crate::orbit_diagram())
/// computes with the same options. Bitwise identical for any thread count.
///
/// # Errors
/// As [`orbit_diagram`](crate::orbit_diagram()), and
/// [`AnalysisError::InvalidOption`] for bad classification options.
pub fn classified_orbit_diagram<S, F, const N: usize>(
    values: &[f64],
    make: F,
    t0: f64,
    x0: [f64; N],
    opts: &ClassifiedDiagramOptions,
    ctl: &Control<'_>,
) -> Result<Vec<ClassifiedOrbit<N>>, AnalysisError>
where
    S: Jacobian<N>,
    F: Fn(f64) -> S + Sync,
{
    let c = &opts.classify;
    c.validate(N)?;
    diagram(
        values,
        t0,
        x0,
        &c.orbit,
        opts.start,
        opts.continued_transient,
        ctl,
        |v, x, o, continued| {
            let sys = make(v);
            run_classified(&sys, t0, x, c, o, orbit_grid(&sys, o)?, continued)
        },
        |r| r.orbit.escape.is_none().then_some(r.orbit.end),
    )
}
