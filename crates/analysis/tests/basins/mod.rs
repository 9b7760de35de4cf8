//! Basins of attraction and their measures: exact answers where they
//! exist (symmetry, constructed label grids, brute-force distances),
//! thread independence, escapes everywhere.

use crate::common;

use analysis::{
    BASIN_LANES, BasinLabel, BasinMap, BasinOptions, BasinOutcome, BasinPoint, Control,
    FeatureMatching, OdeSystem, PerLane, Shard, Slice, SliceAxis, SplitMix64, basin_entropy,
    basin_fractions, basin_shard, basin_shard_lanes, basins, basins_lanes, distance_to_unsafe,
    finish_basins, fraction, integrity, uncertainty_exponent,
};

/// The unforced damped double well `x'' + 0.5 x' − x + x³ = 0`: stable
/// foci at (±1, 0), a saddle at the origin; the field is odd, so the two
/// basins are mirror images.
struct DoubleWell;
impl OdeSystem<2> for DoubleWell {
    fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
        [x[1], -0.5 * x[1] + x[0] - x[0] * x[0] * x[0]]
    }
}

/// The forced two-well Duffing `x'' + 0.25 x' − x + x³ = γ cos t`.
#[derive(Clone, Copy)]
struct Duffing {
    gamma: f64,
}
impl OdeSystem<2> for Duffing {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        [
            x[1],
            -0.25 * x[1] + x[0] - x[0] * x[0] * x[0] + self.gamma * t.cos(),
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU)
    }
}

/// `ẋ = x + 2` in both components (its equilibrium lies outside the slice): everything escapes.
#[derive(Clone, Copy)]
struct Runaway;
impl OdeSystem<2> for Runaway {
    fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
        [x[0] + 2.0, x[1] + 2.0]
    }
}

fn square(n: usize, half: f64) -> Slice<2> {
    Slice {
        base: [0.0; 2],
        x: SliceAxis {
            component: 0,
            min: -half,
            max: half,
            n,
        },
        y: SliceAxis {
            component: 1,
            min: -half,
            max: half,
            n,
        },
        t0: 0.0,
    }
}

fn autonomous() -> BasinOptions {
    BasinOptions {
        dt: 0.05,
        period: Some(1.0),
        cell: 0.07,
        seeds_per_axis: 4,
        discovery_periods: 200,
        record_periods: 50,
        capture: 10,
        max_periods: 300,
        ..Default::default()
    }
}

/// The basin options of the forced two-well Duffing maps.
fn duffing_options() -> BasinOptions {
    BasinOptions {
        cell: 0.05,
        seeds_per_axis: 4,
        discovery_periods: 300,
        record_periods: 60,
        capture: 20,
        max_periods: 300,
        ..Default::default()
    }
}

fn forced_map(threads: usize) -> BasinMap<2> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let opts = duffing_options();
    pool.install(|| {
        basins(
            &Duffing { gamma: 0.1 },
            &square(16, 2.0),
            &opts,
            &Control::default(),
        )
    })
    .unwrap()
}

fn grid(nx: usize, ny: usize, f: impl Fn(usize, usize) -> Option<usize>) -> Vec<Option<usize>> {
    (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .map(|(i, j)| f(i, j))
        .collect()
}

/// The escape equation `x'' + 0.1 x' + x − x² = F sin(0.85 t)` (Thompson
/// 1989): a softening single well, hilltop at `x = 1`.
#[derive(Clone, Copy)]
struct Escape {
    f: f64,
}
impl OdeSystem<2> for Escape {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        [
            x[1],
            -0.1 * x[1] - x[0] + x[0] * x[0] + self.f * (0.85 * t).sin(),
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU / 0.85)
    }
}

/// The escape equation's (x0, v0) slice, `n × n` points, started at `t0`.
fn escape_slice(n: usize, t0: f64) -> Slice<2> {
    Slice {
        base: [0.0; 2],
        x: SliceAxis {
            component: 0,
            min: -0.8,
            max: 1.2,
            n,
        },
        y: SliceAxis {
            component: 1,
            min: -0.8,
            max: 0.8,
            n,
        },
        t0,
    }
}

/// The basin options of the escape-equation maps.
fn escape_options() -> BasinOptions {
    BasinOptions {
        escape: analysis::EscapeBound::new(20.0),
        cell: 0.02,
        seeds_per_axis: 4,
        discovery_periods: 200,
        record_periods: 40,
        capture: 15,
        max_periods: 200,
        ..Default::default()
    }
}

fn escape_safe_fraction(f: f64) -> f64 {
    let (slice, opts) = (escape_slice(28, 0.0), escape_options());
    let map = basins(&Escape { f }, &slice, &opts, &Control::default()).unwrap();
    integrity(&map, BasinLabel::is_safe, None, None)
        .unwrap()
        .safe_fraction
}

/// The chaotic forced double well (Holmes 1979; Guckenheimer & Holmes
/// 1983, §2.2): `x'' + 0.25 x' − x + x³ = 0.3 cos t`. Its strange
/// attractor, seen on cells of side 0.003, does not revisit them within
/// 200 periods.
fn chaotic_options(features: Option<FeatureMatching>) -> BasinOptions {
    BasinOptions {
        cell: 0.003,
        seeds_per_axis: 3,
        discovery_periods: 300,
        record_periods: 200,
        capture: 20,
        max_periods: 300,
        features,
        ..Default::default()
    }
}

/// The chaotic double well again, on windows long enough that cells split
/// the strange attractor into many late attractors (none revisits its
/// cells) and features have samples to compare, but no longer: the shard
/// and lane tests below compare maps bit for bit, which any window
/// exercises; the capture of a chaotic attractor as one is tested above
/// at full length.
fn chaotic_options_short(features: Option<FeatureMatching>) -> BasinOptions {
    BasinOptions {
        seeds_per_axis: 2,
        discovery_periods: 60,
        record_periods: 40,
        max_periods: 60,
        ..chaotic_options(features)
    }
}

/// Every shard's outcomes, concatenated, finished.
fn sharded<S: OdeSystem<2> + Sync>(
    sys: &S,
    slice: &Slice<2>,
    opts: &BasinOptions,
    count: usize,
) -> BasinMap<2> {
    let outcomes: Vec<BasinOutcome<2>> = (1..=count)
        .flat_map(|k| {
            basin_shard(
                sys,
                slice,
                opts,
                Shard::new(k, count).unwrap(),
                &Control::default(),
            )
            .unwrap()
        })
        .collect();
    finish_basins(sys, slice, opts, outcomes, &Control::default()).unwrap()
}

/// The escape equation `x'' + 0.1 x' + x − x² = 0` (Thompson 1989,
/// unforced): a well around the origin, escape over the hilltop at x = 1.
struct EscapeWell;
impl OdeSystem<2> for EscapeWell {
    fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
        [x[1], -0.1 * x[1] - x[0] + x[0] * x[0]]
    }
}

/// The lane map of `sys` (four copies of it on [`PerLane`]) and the
/// scalar map, on one and two threads: all equal with `==`.
fn lanes_match_scalar<S: OdeSystem<2> + Sync + Copy>(
    sys: S,
    slice: &Slice<2>,
    opts: &BasinOptions,
) -> BasinMap<2> {
    let lanes = PerLane([sys; BASIN_LANES]);
    let scalar = basins(&sys, slice, opts, &Control::default()).unwrap();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let lane = pool
            .install(|| basins_lanes(&sys, &lanes, slice, opts, &Control::default()))
            .unwrap();
        assert_eq!(lane, scalar, "{threads} threads");
    }
    scalar
}

mod lanes;
mod maps;
mod measures;
mod shards;
mod stability;
