//! One point of a two-parameter curve: the parameters, the orbit with its
//! multipliers, and what the multipliers say there.

use crate::local::eigen::Complex;
use crate::periodic::periodic_orbit::PeriodicOrbit;

/// One point of a curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePoint<const N: usize> {
    /// The first parameter.
    pub a: f64,
    /// The second parameter.
    pub b: f64,
    /// The orbit there, with its multipliers.
    pub orbit: PeriodicOrbit<N>,
    /// The critical multiplier: the one nearest `+1` (fold) or `−1`
    /// (doubling), or of the critical pair the one with `im ≥ 0`.
    pub critical: Complex,
    /// On a Neimark–Sacker curve: the critical pair is real (`μ, 1/μ`), a
    /// neutral saddle, not a bifurcation. False on the other curves.
    pub neutral_saddle: bool,
    /// Every multiplier but the critical ones is inside the unit circle:
    /// here a stable orbit bifurcates (a change the orbit diagrams see).
    pub others_stable: bool,
}
