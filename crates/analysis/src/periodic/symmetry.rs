//! Symmetric periodic orbits of a system that declares a half-period
//! symmetry ([`OdeSystem::half_period_symmetry`]): whether an orbit is its
//! own image, which makes a branch point on its branch a symmetry-breaking
//! pitchfork.
//!
//! # Method
//! With `f(S x, t + T/2) = S f(x, t)`, the image of a solution `x(t)` is
//! `S x(t + T/2)`, again a solution; a period-`k` orbit is symmetric when
//! its image is the orbit itself, i.e. `S φ(t0 + T/2; t0, x_0)` is one of
//! its section points `x_j` (Swift & Wiesenfeld, "Suppression of period
//! doubling in symmetric systems", Phys. Rev. Lett. 52, 1984; Kuznetsov,
//! *Elements of Applied Bifurcation Theory*, §7.4 on bifurcations in
//! symmetric systems). The half period is integrated by RK4 in
//! `⌈M/2⌉` equal steps (`M` the orbit's steps per period), so the test
//! carries the RK4 error `O(h⁴)`; an orbit is symmetric when the smallest
//! distance is at most [`SYMMETRY_TOL`] `· (1 + |x_0|)`. Coordinates the
//! system declares angles ([`OdeSystem::angle_coordinates`]) are compared
//! modulo their periods: on a cylinder `θ` and `θ + 2π` are one point. Where the branch
//! of a symmetric orbit has a branch point, the new branches are the two
//! asymmetric orbits, images of each other: the pitchfork.

use crate::integrate::rk4::Rk4Stepper;
use crate::integrate::stepper::Stepper;
use crate::periodic::periodic_orbit::PeriodicOrbit;
use crate::periodic::winding::on_cylinder;
use crate::system::traits::OdeSystem;

/// Largest relative distance of a symmetric orbit from its image.
pub const SYMMETRY_TOL: f64 = 1e-6;

/// The smallest distance `min_j |S φ_{T/2}(x_0) − x_j|` of the orbit from
/// its image under the declared symmetry (angle coordinates modulo their
/// periods), relative to `1 + |x_0|` (angles reduced to `[−L/2, L/2]`); `None`
/// if `sys` declares no symmetry or the half period cannot be integrated.
pub fn symmetry_distance<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    orbit: &PeriodicOrbit<N>,
) -> Option<f64> {
    let signs = sys.half_period_symmetry()?;
    let g = &orbit.grid;
    let half_steps = g.steps_per_period.div_ceil(2).max(1);
    let h = 0.5 * g.period / half_steps as f64;
    let x0 = orbit.x();
    let mut st = Rk4Stepper::new(sys, g.t0, x0, h);
    while st.steps() < half_steps {
        st.step().ok()?;
    }
    let y = st.state();
    if !y.iter().all(|v| v.is_finite()) {
        return None;
    }
    let image: [f64; N] = std::array::from_fn(|i| signs[i] * y[i]);
    let angles = sys.angle_coordinates();
    // the size of x_0 on the cylinder, not of the lift Newton converged to
    let scale = 1.0
        + on_cylinder(x0, angles)
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt();
    orbit
        .points
        .iter()
        .map(|xj| {
            let d: [f64; N] = on_cylinder(std::array::from_fn(|i| image[i] - xj[i]), angles);
            d.iter().map(|v| v.powi(2)).sum::<f64>().sqrt() / scale
        })
        .min_by(f64::total_cmp)
}

/// Whether the orbit is its own image under the declared symmetry (see the
/// module docs); `false` if none is declared.
pub fn is_symmetric<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    orbit: &PeriodicOrbit<N>,
) -> bool {
    symmetry_distance(sys, orbit).is_some_and(|d| d <= SYMMETRY_TOL)
}
