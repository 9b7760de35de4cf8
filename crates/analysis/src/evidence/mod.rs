//! Evidence that a number is converged: any quantity recomputed on a
//! ladder of integrators (RK4 at h, h/2, h/4; DOPRI5 at three tolerances)
//! and judged by one rule, with observed orders and Richardson errors for
//! deterministic quantities ([`convergence`]), and exit times located to
//! the integrator's order ([`exit_time`]).
//!
//! **May use:** every family below it.

pub mod convergence;
pub mod exit_time;
