//! Figure 7's spot values on the convergence ladder: λ1 at both ends and
//! the middle of every panel's grid (the figure's own grid points), for
//! every variant, recomputed with Figure 7's windows on the ladder of the
//! convergence table and judged by its rule; with the sign of λ1 on every
//! rung by the sign rule the audit applies to Figure 7.

use analysis::{
    convergence_study, lyapunov_spectrum_with, sweep, Agreement, AnalysisError, Control,
    ConvergenceStudy, Estimate, Integrator, LyapunovOutcome, QuantityKind,
};
use model::{FuelSlosh, Params, Variant};

use crate::budget;
use crate::compute::convergence::from_spectrum;
use crate::compute::sweeps::{Panel, Point, PANELS};
use crate::error::FigureError;
use crate::settings::fig7::Ladder;
use crate::text::num;

/// Spot values per panel.
pub const SPOTS: usize = 3;

/// The factor of the sign rule (as the audit's: `+` above `z σ`).
pub const SIGN_Z: f64 = 3.0;

/// The grid indices of the spots of a sweep of `n` values: both ends and the
/// middle (fewer when `n < SPOTS`).
pub fn spot_indices(n: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..SPOTS)
        .map(|i| (i * n.saturating_sub(1) + (SPOTS - 1) / 2) / (SPOTS - 1))
        .collect();
    v.dedup();
    v.retain(|&i| i < n);
    v
}

/// One spot on the ladder.
#[derive(Debug, Clone, PartialEq)]
pub struct Spot {
    /// The variant.
    pub variant: Variant,
    /// The panel.
    pub panel: Panel,
    /// The parameter value (a point of Figure 7's grid).
    pub value: f64,
    /// λ1 on every rung.
    pub study: ConvergenceStudy,
    /// The escape time on every rung where the run escaped.
    pub escapes: Vec<Option<f64>>,
}

impl Spot {
    /// The sign of λ1 on every rung (`None` where the rung has no value).
    pub fn signs(&self) -> Vec<Option<char>> {
        self.study.quantities[0]
            .values
            .iter()
            .map(|v| v.map(|e| sign(e.value, e.error)))
            .collect()
    }

    /// Whether the trajectory escapes on every rung (the outcome Figure 7
    /// reports there: no exponent).
    pub fn escapes_everywhere(&self) -> bool {
        self.study
            .rungs
            .iter()
            .all(|r| matches!(r, Err(why) if why.starts_with("escaped")))
    }

    /// Whether the rungs agree by the rule, or all escape.
    pub fn settled(&self) -> bool {
        self.escapes_everywhere() || self.study.quantities[0].agreement == Agreement::Agrees
    }

    /// Figure 7's point `reported` as rung `i` has it: λ1 and its σ from
    /// the rung, an escape where the rung escaped, and `reported` itself
    /// where the rung has no value for another reason (a stiff-step limit:
    /// nothing to judge by). The spots record λ1 only, and the Figure 7
    /// rules read only λ1 on a rung: λ2..λ4 and the half-window λ1 stay the
    /// reported run's, or, where the reported run has no spectrum (it
    /// escaped), are 0 and the rung's λ1. Such a point is never written out.
    pub fn point_on(&self, i: usize, reported: &Point) -> Point {
        if let Some(Some(t)) = self.escapes.get(i) {
            return Point::Escaped { t: *t };
        }
        let Some(Some(e)) = self.study.quantities[0].values.get(i) else {
            return reported.clone();
        };
        match reported {
            Point::Spectrum {
                exponents,
                uncertainty,
                lambda1_half,
            } => {
                let (mut exponents, mut uncertainty) = (*exponents, *uncertainty);
                exponents[0] = e.value;
                uncertainty[0] = e.error;
                Point::Spectrum {
                    exponents,
                    uncertainty,
                    lambda1_half: *lambda1_half,
                }
            }
            _ => Point::Spectrum {
                exponents: [e.value, 0.0, 0.0, 0.0],
                uncertainty: [e.error, 0.0, 0.0, 0.0],
                lambda1_half: [e.value, e.error],
            },
        }
    }

    /// Whether the sign is the same on every rung that has a value.
    pub fn sign_stable(&self) -> bool {
        let s: Vec<char> = self.signs().into_iter().flatten().collect();
        s.windows(2).all(|w| w[0] == w[1])
    }
}

/// `+`, `−` or `0`: λ1 above `SIGN_Z σ`, below `−SIGN_Z σ`, or between.
pub fn sign(value: f64, sigma: f64) -> char {
    if value > SIGN_Z * sigma {
        '+'
    } else if value < -SIGN_Z * sigma {
        '−'
    } else {
        '0'
    }
}

/// λ1 of one run as an estimate, or why there is none.
fn lambda1(o: &LyapunovOutcome<4>) -> Result<Vec<Estimate>, String> {
    from_spectrum(o, |sp| {
        vec![Estimate {
            value: sp.exponents[0],
            error: sp.uncertainty[0],
        }]
    })
}

/// Every spot of each of `variants` on the ladder (in parallel over spots
/// and rungs; results in order: variant, panel, spot).
///
/// # Errors
/// [`FigureError::Params`] for a swept value the model rejects,
/// cancellation, analysis errors for bad options.
pub fn compute(
    params: &Params,
    x0: [f64; 4],
    variants: &[Variant],
    s: &Ladder,
    ctl: &Control<'_>,
) -> Result<Vec<Spot>, FigureError> {
    let mut jobs = Vec::new();
    for &v in variants {
        for panel in PANELS {
            let grid = analysis::linspace(panel.range.0, panel.range.1, s.values);
            for i in spot_indices(grid.len()) {
                // validated before any work
                let p = params.with(panel.field, grid[i])?;
                jobs.push((v, panel, grid[i], p));
            }
        }
    }
    let inner = Control {
        cancel: ctl.cancel,
        on_progress: None,
    };
    let rungs = s.ladder.ladder.ladder();
    let studies = sweep(
        &jobs.iter().collect::<Vec<_>>(),
        |_, (v, _, _, p)| {
            let sys = FuelSlosh::new(p, *v);
            // the escape time of each rung that escapes, beside its reason
            let escapes = std::sync::Mutex::new(vec![None; rungs.len()]);
            let study = convergence_study(
                &s.ladder.ladder,
                &[QuantityKind::Average],
                |rung: &Integrator| {
                    // a stiff input makes DOPRI5's step shrink without bound: capped
                    let opts = budget::rung_options(rung, &s.ladder.lyapunov);
                    match lyapunov_spectrum_with(&sys, 0.0, x0, &opts, &inner) {
                        Ok(o) => {
                            if let LyapunovOutcome::Escaped(e) = &o {
                                let i = rungs.iter().position(|r| r == rung).expect("a rung");
                                escapes.lock().expect("not poisoned")[i] = Some(e.t);
                            }
                            Ok(lambda1(&o))
                        }
                        Err(AnalysisError::TooManySteps { max_steps, t }) => Ok(Err(format!(
                            "more than {max_steps} DOPRI5 steps by t = {} s (the system is stiff)",
                            num(t, 3)
                        ))),
                        Err(e) => Err(e),
                    }
                },
                &inner,
            );
            (study, escapes.into_inner().expect("not poisoned"))
        },
        ctl,
    )
    .map_err(|_| FigureError::Cancelled)?;
    jobs.iter()
        .zip(studies)
        .map(|((v, panel, value, _), (study, escapes))| {
            Ok(Spot {
                variant: *v,
                panel: *panel,
                value: *value,
                study: study?,
                escapes,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spots_are_the_ends_and_the_middle() {
        assert_eq!(spot_indices(201), [0, 100, 200]);
        assert_eq!(spot_indices(21), [0, 10, 20]);
        assert_eq!(spot_indices(3), [0, 1, 2]);
        assert_eq!(spot_indices(2), [0, 1]);
        assert_eq!(spot_indices(1), [0]);
        assert!(spot_indices(0).is_empty());
    }

    #[test]
    fn the_sign_rule_has_a_zero_band() {
        assert_eq!(sign(0.1, 0.01), '+');
        assert_eq!(sign(-0.1, 0.01), '−');
        assert_eq!(sign(0.02, 0.01), '0');
        assert_eq!(sign(0.0, 0.0), '0');
    }
}
