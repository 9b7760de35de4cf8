//! The basin maps' data: on the (θ0, q0) slice of initial states through
//! the stated condition, the attractor each point reaches or its escape,
//! for the printed equations at Table 1 and as the forcing amplitude F
//! grows (the safe-basin erosion), and for the two-well reading
//! (`double-well`) at Table 1; with the readings the table and the audit
//! share (the safe share near the stated condition, what it reaches).

use analysis::{
    basins_lanes, certified_orbit, integrity, Attractor, AttractorClass, BasinLabel, BasinMap,
    BasinOptions, BasinPoint, CertifyOptions, ClassifyOptions, Control, EscapeBound, OdeSystem,
    OrbitOptions, Slice, SliceAxis,
};
use model::{FuelSlosh, FuelSloshLanes, Inputs, Params, Variant, ESCAPE_RADIUS};

use crate::error::FigureError;
use crate::settings::BasinSettings;
use crate::text::num;

/// The slice's half-width in θ0 (rad) and q0 (rad/s).
pub const HALF_WIDTH: f64 = 1.5;

/// The basins of the two-well reading at Table 1.
#[derive(Debug, Clone, PartialEq)]
pub struct DoubleWellBasins {
    /// The map.
    pub map: BasinMap<4>,
    /// The class of each of its attractors (from its last section point).
    pub classes: Vec<AttractorClass>,
    /// What the stated initial condition reaches: an attractor of the map
    /// (matched as [`match_attractor`] does), `None` with `escaped` and
    /// `undecided` false for an attractor not on the map.
    pub stated: Option<usize>,
    /// Whether the stated initial condition escapes.
    pub stated_escapes: bool,
    /// Whether the stated initial condition's own map leaves it undecided
    /// (bounded at the end of its run, no attractor certified).
    pub stated_undecided: bool,
}

/// One mapped amplitude of the erosion curve.
#[derive(Debug, Clone, PartialEq)]
pub struct ErosionPoint {
    /// F.
    pub f: f64,
    /// The map.
    pub map: BasinMap<4>,
    /// Safe (non-escaping) fraction.
    pub safe: f64,
    /// Largest safe disc radius (rad-units of the slice).
    pub factor: Option<f64>,
}

/// The data of the basin artifact.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinData {
    /// The Table 1 map of the printed reading.
    pub table1: BasinMap<4>,
    /// The class of each of its attractors (from its last section point).
    pub classes: Vec<AttractorClass>,
    /// The erosion curve.
    pub erosion: Vec<ErosionPoint>,
    /// The stated initial condition: its escape time, if it escapes.
    pub stated_escape: Option<f64>,
    /// The double-well map (absent when `double_well_n` is 0).
    pub double_well: Option<DoubleWellBasins>,
}

/// The (θ0, q0) slice through the stated initial condition.
pub fn slice(inputs: &Inputs, n: usize) -> Slice<4> {
    let axis = |component| SliceAxis {
        component,
        min: -HALF_WIDTH,
        max: HALF_WIDTH,
        n,
    };
    Slice {
        base: inputs.initial.to_array(),
        x: axis(0),
        y: axis(1),
        t0: 0.0,
    }
}

fn map(
    params: &Params,
    inputs: &Inputs,
    n: usize,
    s: &BasinSettings,
    ctl: &Control<'_>,
) -> Result<BasinMap<4>, FigureError> {
    let sys = FuelSlosh::new(params, Variant::Printed);
    Ok(lane_basins(&sys, &slice(inputs, n), &s.options, ctl)?)
}

/// [`analysis::basins()`] of the model `sys` with the capture pass on
/// [`analysis::BASIN_LANES`] SIMD lanes ([`basins_lanes`], every lane
/// `sys`): the same map bit for bit, in about half the time (the erosion
/// curve at four lanes: 2.1×; a lane whose point is done steps on until its
/// group ends).
///
/// # Errors
/// As [`analysis::basins()`].
pub fn lane_basins(
    sys: &FuelSlosh,
    slice: &Slice<4>,
    opts: &BasinOptions,
    ctl: &Control<'_>,
) -> Result<BasinMap<4>, analysis::AnalysisError> {
    basins_lanes(
        sys,
        &FuelSloshLanes::new([*sys; analysis::BASIN_LANES]),
        slice,
        opts,
        ctl,
    )
}

/// The attractor of `map` that `a` (found by another run with the same
/// options) is: for one matched by features, the first of `map`'s feature
/// attractors within `tolerance` in every feature; for one matched by
/// cells, the first of `map`'s cell attractors that shares a cell with it.
pub fn match_attractor(map: &BasinMap<4>, a: &Attractor<4>, tolerance: f64) -> Option<usize> {
    map.attractors.iter().find_map(|b| {
        let same = match (&a.features, &b.features) {
            (Some(f), Some(g)) => {
                f.len() == g.len() && f.iter().zip(g).all(|(x, y)| (x - y).abs() <= tolerance)
            }
            (None, None) => a.cells.iter().any(|c| b.cells.binary_search(c).is_ok()),
            _ => false,
        };
        same.then_some(b.id)
    })
}

fn classes_of(
    sys: &FuelSlosh,
    m: &BasinMap<4>,
    classify: &ClassifyOptions,
) -> Result<Vec<AttractorClass>, FigureError> {
    m.attractors
        .iter()
        .map(|a| {
            let x = *a.sample.last().expect("an attractor has section points");
            let certify = CertifyOptions {
                classify: *classify,
                ..CertifyOptions::default()
            };
            Ok(certified_orbit(sys, m.slice.t0, x, &certify)?
                .class
                .attractor_class())
        })
        .collect()
}

/// The double-well map at Table 1 on `n × n` points, its classes, and the
/// stated condition's attractor: a one-point slice at the stated condition
/// mapped with the same options (its own discovery follows it), its
/// attractor then matched to the map's by [`match_attractor`].
///
/// # Errors
/// Cancellation and analysis errors.
pub fn double_well(
    inputs: &Inputs,
    n: usize,
    opts: &BasinOptions,
    classify: &ClassifyOptions,
    ctl: &Control<'_>,
) -> Result<DoubleWellBasins, FigureError> {
    let sys = FuelSlosh::new(&inputs.params, Variant::DoubleWell);
    let map = lane_basins(&sys, &slice(inputs, n), opts, ctl)?;
    let classes = classes_of(&sys, &map, classify)?;
    let x0 = inputs.initial.to_array();
    let one = |component, v| SliceAxis {
        component,
        min: v,
        max: v,
        n: 1,
    };
    let point = Slice {
        base: x0,
        x: one(0, x0[0]),
        y: one(1, x0[1]),
        t0: 0.0,
    };
    let own = lane_basins(&sys, &point, opts, ctl)?;
    let tolerance = opts.features.map_or(0.0, |f| f.tolerance);
    let (stated, stated_escapes, stated_undecided) = match own.points.first() {
        Some(BasinPoint::Attractor { id, .. }) => (
            own.attractors
                .get(*id)
                .and_then(|a| match_attractor(&map, a, tolerance)),
            false,
            false,
        ),
        Some(BasinPoint::Undecided { .. }) => (None, false, true),
        Some(BasinPoint::Escaped { .. }) | None => (None, true, false),
    };
    Ok(DoubleWellBasins {
        map,
        classes,
        stated,
        stated_escapes,
        stated_undecided,
    })
}

/// The F values of the erosion curve.
pub fn amplitudes(s: &BasinSettings) -> Vec<f64> {
    (0..s.f_count)
        .map(|k| s.f_max * k as f64 / (s.f_count - 1).max(1) as f64)
        .collect()
}

/// Compute the maps (polling `ctl`).
///
/// # Errors
/// Cancellation and analysis errors.
pub fn compute(
    inputs: &Inputs,
    s: &BasinSettings,
    ctl: &Control<'_>,
) -> Result<BasinData, FigureError> {
    compute_with(inputs, s, ctl, &|| {})
}

/// [`compute`], calling `tick` once per map (the Table 1 map, each of the
/// erosion curve's `f_count`, then the double-well map).
///
/// # Errors
/// As [`compute`].
pub fn compute_with(
    inputs: &Inputs,
    s: &BasinSettings,
    ctl: &Control<'_>,
    tick: &dyn Fn(),
) -> Result<BasinData, FigureError> {
    let table1 = map(&inputs.params, inputs, s.n, s, ctl)?;
    tick();
    let sys = FuelSlosh::new(&inputs.params, Variant::Printed);
    let classify = ClassifyOptions {
        orbit: OrbitOptions {
            transient: 200.0,
            record: 300.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let classes = classes_of(&sys, &table1, &classify)?;
    let mut erosion = Vec::new();
    for f in amplitudes(s) {
        ctl.check()?;
        let params = Params { f, ..inputs.params };
        let m = map(&params, inputs, s.erosion_n, s, ctl)?;
        let i = integrity(&m, BasinLabel::is_safe, None, None)?;
        tick();
        erosion.push(ErosionPoint {
            f,
            safe: i.safe_fraction,
            factor: i.factor,
            map: m,
        });
    }
    let stated_escape = analysis::rk4(
        &sys,
        0.0,
        inputs.initial.to_array(),
        &analysis::Rk4Options {
            dt: s.options.dt,
            duration: s.options.max_periods as f64 * sys.forcing_period().unwrap_or(1.0),
            sample_dt: 1.0,
            escape: EscapeBound::new(ESCAPE_RADIUS),
        },
    )?
    .outcome
    .escape()
    .map(|e| e.t);
    let double_well = if s.double_well_n > 0 {
        let d = double_well(
            inputs,
            s.double_well_n,
            &s.double_well_options,
            &classify,
            ctl,
        )?;
        tick();
        Some(d)
    } else {
        None
    };
    Ok(BasinData {
        table1,
        classes,
        erosion,
        stated_escape,
        double_well,
    })
}

/// The safe share (reaching an attractor: not escaped, not undecided) of
/// the Table 1 map's points within `radius` (slice units) of the stated
/// condition `(θ0, q0)`, and how many points that is.
pub fn safe_near(d: &BasinData, centre: (f64, f64), radius: f64) -> (f64, usize) {
    safe_near_map(&d.table1, centre, radius)
}

/// [`safe_near`] on any map of the slice.
pub fn safe_near_map(m: &BasinMap<4>, centre: (f64, f64), radius: f64) -> (f64, usize) {
    let near: Vec<&BasinPoint> = m
        .points
        .iter()
        .enumerate()
        .filter(|(k, _)| {
            let x = m.slice.point(*k);
            (x[0] - centre.0).hypot(x[1] - centre.1) <= radius
        })
        .map(|(_, p)| p)
        .collect();
    let safe = near.iter().filter(|p| p.label().is_safe()).count();
    (safe as f64 / near.len().max(1) as f64, near.len())
}

/// The undecided share of `m` in words, for a sentence that goes on
/// (empty when no point is undecided).
pub fn undecided_text(m: &BasinMap<4>) -> String {
    let n = m
        .points
        .iter()
        .filter(|p| p.label() == BasinLabel::Undecided)
        .count();
    if n == 0 {
        String::new()
    } else {
        format!(
            " ({} of the slice undecided: bounded at the end of its run, no attractor reached or certified)",
            crate::text::sig(n as f64 / m.points.len().max(1) as f64, 2)
        )
    }
}

/// The radius of the neighbourhood of the stated condition the audit
/// reads (rad and rad/s on the slice).
pub const NEIGHBOURHOOD: f64 = 0.25;

/// The share of the double-well map that reaches an attractor (not
/// escaped, not undecided), the neighbourhood share of the stated
/// condition and the number of its grid points.
pub fn double_well_safety(inputs: &Inputs, dw: &DoubleWellBasins) -> (f64, f64, usize) {
    let m = &dw.map;
    let safe = m.points.iter().filter(|p| p.label().is_safe()).count() as f64
        / m.points.len().max(1) as f64;
    let (near, n) = safe_near_map(m, (inputs.initial.theta0, inputs.initial.q0), NEIGHBOURHOOD);
    (safe, near, n)
}

/// The neighbourhood share in words (a grid too coarse to have a point in
/// the disc said so).
pub fn neighbourhood_text(share: f64, points: usize) -> String {
    if points == 0 {
        format!("no grid point lies within {NEIGHBOURHOOD} of it (the grid is coarser)")
    } else {
        format!(
            "of the {points} grid points within {NEIGHBOURHOOD} of it, a share {} reaches an attractor",
            num(share, 3)
        )
    }
}

/// What the stated condition reaches on the double-well map, in words.
pub fn double_well_stated(dw: &DoubleWellBasins) -> String {
    match (dw.stated, dw.stated_escapes, dw.stated_undecided) {
        (Some(id), _, _) => format!(
            "reaches attractor #{id} ({})",
            dw.classes
                .get(id)
                .map_or("unclassified".to_string(), |c| c.to_string())
        ),
        (None, true, _) => "escapes".to_string(),
        (None, false, true) => {
            "is undecided (bounded, no attractor certified in its run)".to_string()
        }
        (None, false, false) => "reaches a bounded attractor not among the map's".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The model's own lane type (the `sin`/`cos` fast path) gives the
    /// scalar map bit for bit: the printed equations at F = 0.6 (a small
    /// safe basin, refined seeds, escapes) and the two-well reading at
    /// Table 1 (the chaotic attractor, feature matching).
    #[test]
    fn the_lane_map_is_the_scalar_map() {
        let inputs = Inputs::PAPER;
        for (variant, f, n) in [
            (Variant::Printed, 0.6, 14),
            (Variant::DoubleWell, inputs.params.f, 6),
        ] {
            let params = Params { f, ..inputs.params };
            let sys = FuelSlosh::new(&params, variant);
            let opts = crate::settings::basin_options(variant);
            let ctl = Control::default();
            let scalar = analysis::basins(&sys, &slice(&inputs, n), &opts, &ctl).unwrap();
            let lanes = lane_basins(&sys, &slice(&inputs, n), &opts, &ctl).unwrap();
            assert_eq!(scalar, lanes, "{}", variant.name());
        }
    }

    #[test]
    fn the_neighbourhood_share_counts_grid_points_in_the_disc() {
        let inputs = Inputs::PAPER;
        let sl = slice(&inputs, 3); // cells centred at −1, 0, 1
        let points = (0..9)
            .map(|k| {
                if k == 4 {
                    BasinPoint::Attractor { id: 0, t: 1.0 }
                } else {
                    BasinPoint::Escaped { t: 1.0 }
                }
            })
            .collect();
        let d = BasinData {
            table1: BasinMap {
                slice: sl,
                period: 1.0,
                steps_per_period: 1,
                attractors: Vec::new(),
                points,
            },
            classes: Vec::new(),
            erosion: Vec::new(),
            stated_escape: None,
            double_well: None,
        };
        assert_eq!(safe_near(&d, (0.0, 0.0), 0.1), (1.0, 1));
        // the centre and its four neighbours at distance 1, not the corners
        // at √2
        let (share, n) = safe_near(&d, (0.0, 0.0), 1.2);
        assert_eq!((share, n), (0.2, 5));
    }
}
