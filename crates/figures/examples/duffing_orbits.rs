//! The README's periodic-orbit example (on a system outside the paper),
//! compiled so that it keeps up with the API:
//! `cargo run --release -p fuel-slosh-figures --example duffing_orbits`.

use analysis::{
    continue_orbit, periodic_orbit, ContinuationOptions, Jacobian, OdeSystem, PeriodicOrbitOptions,
};

/// x'' + δ x' − x + x³ = γ cos ωt: the two-well forced Duffing oscillator.
struct Duffing {
    delta: f64,
    gamma: f64,
    omega: f64,
}

impl OdeSystem<2> for Duffing {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        [
            x[1],
            -self.delta * x[1] + x[0] - x[0].powi(3) + self.gamma * (self.omega * t).cos(),
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU / self.omega)
    }
}

impl Jacobian<2> for Duffing {
    fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0, 1.0], [1.0 - 3.0 * x[0] * x[0], -self.delta]]
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let duffing = |gamma| Duffing {
        delta: 0.3,
        gamma,
        omega: 1.2,
    };
    // the period-1 orbit in the right-hand well at γ = 0.2, by Newton on the period map
    let orbit = periodic_orbit(&duffing(0.2), [1.0, 0.0], &PeriodicOrbitOptions::default())?;
    println!(
        "μ = {:?}, stable: {}, Liouville {:.1e}",
        orbit.multipliers, orbit.stable, orbit.liouville.rel_diff
    );
    // follow it in γ ∈ [0, 0.4]; folds, period doublings and torus points are located
    let branch = continue_orbit(
        duffing,
        0.2,
        orbit.x(),
        &ContinuationOptions::in_range(0.0, 0.4),
    )?;
    for b in &branch.bifurcations {
        println!(
            "{} of the period-{} orbit at γ = {:.6}",
            b.kind, b.orbit.period, b.p
        );
    }
    Ok(())
}
