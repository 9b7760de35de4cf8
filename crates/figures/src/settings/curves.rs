//! The two-parameter bifurcation curves over the planes (id `curves`, drawn
//! on the `planes` figure).

use super::Quality;

/// Resolution of the curves of one variant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The branches whose located points start the curves.
    pub branches: super::branches::Settings,
    /// The longest period of a starting point.
    pub max_period: usize,
    /// The most starting points per plane (lowest period first, then in
    /// the order the branches located them).
    pub max_starts: usize,
    /// Initial arclength step.
    pub ds: f64,
    /// Largest arclength step.
    pub ds_max: f64,
    /// Largest step in the parameter plane: at most half the planes' finer
    /// grid spacing, so a curve is resolved finer than the plane it is
    /// drawn on.
    pub max_plane_step: f64,
    /// Steps per curve and direction.
    pub max_steps: usize,
}

/// The settings at a quality. Both: the map and residual of the branches
/// (Figure 8's step grid, `1e-9`), `ds = 0.005`, `ds_max = 0.05`. Quick:
/// period-1 starts, 2 per plane, plane steps `≤ 0.05`, 60 steps.
/// Publication: periods 1 and 2, 6 per plane, plane steps `≤ 0.006` (the
/// 80 × 80 planes' spacing is 0.0127 in F and 0.019 in Kc, ω, ωs), 700
/// steps.
pub fn settings(quality: Quality) -> Settings {
    let branches = super::branches::settings(quality);
    match quality {
        Quality::Quick => Settings {
            branches,
            max_period: 1,
            max_starts: 2,
            ds: 0.005,
            ds_max: 0.05,
            max_plane_step: 0.05,
            max_steps: 60,
        },
        Quality::Publication => Settings {
            branches,
            max_period: 2,
            max_starts: 6,
            ds: 0.005,
            ds_max: 0.05,
            max_plane_step: 0.006,
            max_steps: 700,
        },
    }
}
