//! The time a trajectory first leaves a ball, located inside the step to
//! the integrator's order: the deterministic quantity an escape is judged
//! by on the convergence ladder ([`super::convergence`]).

use crate::base::error::{AnalysisError, require_finite, require_positive};
use crate::base::vector::norm_sq;
use crate::evidence::convergence::Integrator;
use crate::integrate::dopri5::Dopri5Stepper;
use crate::integrate::escape::{EscapeBound, bisect};
use crate::integrate::outcome::EscapeReason;
use crate::integrate::rk4::Rk4Stepper;
use crate::integrate::stepper::Stepper;
use crate::system::traits::OdeSystem;

/// Options of [`exit_time`].
///
/// # Options
/// * `radius` — the ball `|x| ≤ radius` whose boundary is timed. Default
///   `100` (the [`EscapeBound`] default).
/// * `duration` — the longest time integrated. Default `1000`.
/// * `max_steps` — the step budget. Default `10^8`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExitTimeOptions {
    /// Radius of the ball.
    pub radius: f64,
    /// Longest time integrated.
    pub duration: f64,
    /// Step budget.
    pub max_steps: u64,
}

impl Default for ExitTimeOptions {
    fn default() -> Self {
        Self {
            radius: 100.0,
            duration: 1000.0,
            max_steps: 100_000_000,
        }
    }
}

/// The first time `t > t0` at which the trajectory from `(t0, x0)` reaches
/// `|x| = radius`, located inside the step to the integrator's order: by
/// bisection on the cubic Hermite interpolant of the RK4 step (states and
/// slopes at both ends; error `O(h⁴)`, RK4's own order), or on the
/// continuous extension of DOPRI5. This is the escape time without the
/// step quantisation of [`EscapeBound::step`] for fixed steps, so that a
/// convergence study of it sees the integrator's order.
///
/// Returns `Ok(Ok(t))`, or `Ok(Err(reason))` when the trajectory stays
/// inside for `duration`, becomes non-finite before its norm crosses (the
/// crossing cannot be located), or DOPRI5's step underflows.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for a non-positive radius or duration,
/// non-finite `t0`/`x0`; [`AnalysisError::TooManySteps`] past the budget.
pub fn exit_time<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    integrator: &Integrator,
    opts: &ExitTimeOptions,
) -> Result<Result<f64, String>, AnalysisError> {
    require_positive("radius", opts.radius)?;
    require_positive("duration", opts.duration)?;
    require_finite("t0", t0)?;
    crate::base::error::require_finite_state(&x0)?;
    let r2 = opts.radius * opts.radius;
    if norm_sq(&x0) >= r2 {
        return Ok(Ok(t0));
    }
    let t_end = t0 + opts.duration;
    let stayed = || Err(format!("|x| < {} until t = {t_end}", opts.radius));
    match *integrator {
        Integrator::Rk4 { h } => {
            require_positive("h", h)?;
            let steps = crate::integrate::stepper::steps_for("duration", opts.duration, h)?;
            if steps > opts.max_steps {
                return Err(AnalysisError::TooManySteps {
                    max_steps: opts.max_steps,
                    t: t0,
                });
            }
            let mut st = Rk4Stepper::new(sys, t0, x0, h);
            for _ in 0..steps {
                let (ta, xa) = (st.t(), *st.state());
                let _ = st.step();
                let (tb, xb) = (st.t(), *st.state());
                if !xb.iter().all(|v| v.is_finite()) {
                    return Ok(Err(format!(
                        "the state became non-finite in the step [{ta}, {tb}] before |x| reached {}",
                        opts.radius
                    )));
                }
                if norm_sq(&xb) >= r2 {
                    let (fa, fb) = (sys.rhs(ta, &xa), sys.rhs(tb, &xb));
                    let dt = tb - ta;
                    let at = |s: f64| -> [f64; N] {
                        let u = (s - ta) / dt;
                        let (u2, u3) = (u * u, u * u * u);
                        let (h00, h10) = (2.0 * u3 - 3.0 * u2 + 1.0, u3 - 2.0 * u2 + u);
                        let (h01, h11) = (-2.0 * u3 + 3.0 * u2, u3 - u2);
                        std::array::from_fn(|i| {
                            h00 * xa[i] + h10 * dt * fa[i] + h01 * xb[i] + h11 * dt * fb[i]
                        })
                    };
                    return Ok(Ok(bisect(ta, tb, |s| norm_sq(&at(s)) >= r2)));
                }
            }
            Ok(stayed())
        }
        Integrator::Dopri5 { .. } => {
            let tol = integrator
                .tolerances()
                .expect("a DOPRI5 rung has tolerances");
            tol.validate()?;
            let bound = EscapeBound::new(opts.radius);
            let mut st = Dopri5Stepper::new(sys, t0, x0, tol);
            st.stop_at(t_end);
            while st.t() < t_end {
                st.within_budget(opts.max_steps)?;
                if let Err(e) = bound.step(&mut st) {
                    return Ok(match e.reason {
                        EscapeReason::NormExceeded { .. } => Ok(e.t),
                        other => Err(format!(
                            "{other} at t = {} before |x| reached {}",
                            e.t, opts.radius
                        )),
                    });
                }
            }
            Ok(stayed())
        }
    }
}
