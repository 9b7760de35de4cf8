//! The seeds of a panel's branches: the period-1 orbits at the seed value,
//! found by damped Newton on the stroboscopic map
//! ([`analysis::periodic_orbit()`]) from the end state of a run from the
//! stated initial condition after Figure 8's fresh transient, and from each
//! equilibrium of the unforced system; the distinct ones, and why a source
//! gave none.

use analysis::{periodic_orbit, strobe_map, PeriodicOrbitError, PeriodicOrbitOptions, StrobeGrid};
use model::{FuelSlosh, Params, Variant};

use super::continuation::strobe;
use super::{Seed, SeedSource};
use crate::error::FigureError;
use crate::settings::branches::Settings;

/// The seeds of `sys` (the parameters `p` as `variant`, at the panel's
/// seed value `value`) from `x0` and the equilibria, and a reason per
/// source that gave none.
///
/// # Errors
/// Analysis errors of the period map.
pub(super) fn seeds(
    sys: &FuelSlosh,
    p: &Params,
    variant: Variant,
    value: f64,
    x0: [f64; 4],
    s: &Settings,
) -> Result<(Vec<Seed>, Vec<String>), FigureError> {
    let orbit_opts = PeriodicOrbitOptions {
        strobe: strobe(),
        residual_tol: s.residual_tol,
        ..Default::default()
    };
    let grid = StrobeGrid::new(sys, &orbit_opts.strobe)?;
    let transient_periods = (s.diagram.transient / grid.period).ceil() as usize;
    let mut guesses: Vec<(SeedSource, Option<[f64; 4]>)> = vec![(
        SeedSource::Initial,
        strobe_map(sys, &grid, x0, transient_periods).ok(),
    )];
    for e in model::equilibria(p, variant).points {
        guesses.push((SeedSource::Equilibrium(e.name), Some(e.x)));
    }
    let mut seeds: Vec<Seed> = Vec::new();
    let mut seed_failures = Vec::new();
    for (source, guess) in guesses {
        let Some(g) = guess else {
            seed_failures.push(format!(
                "{}: the run escaped during the transient",
                source.describe()
            ));
            continue;
        };
        // an equilibrium of hostile parameters can overflow (ωn = 1e257
        // puts E± at infinity): no seed, and the reason
        if !g.iter().all(|v| v.is_finite()) {
            seed_failures.push(format!(
                "{}: not finite (the point overflows 64-bit floats)",
                source.describe()
            ));
            continue;
        }
        match periodic_orbit(sys, g, &orbit_opts) {
            Ok(o) => {
                let dup = seeds.iter().any(|sd| {
                    let d: f64 = sd
                        .orbit
                        .x()
                        .iter()
                        .zip(&o.x())
                        .map(|(a, b)| (a - b) * (a - b))
                        .sum();
                    d.sqrt() <= 1e-6
                });
                if !dup {
                    seeds.push(Seed {
                        value,
                        source,
                        orbit: o,
                    });
                }
            }
            Err(PeriodicOrbitError::Analysis(e)) => return Err(e.into()),
            Err(e) => seed_failures.push(format!("{}: {e}", source.describe())),
        }
    }
    Ok((seeds, seed_failures))
}
