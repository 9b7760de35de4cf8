//! The planes' data: λ1 ± σ, the 0-1 statistic, the section period, the
//! class and the escape time at every point of two-parameter grids, (F, ω)
//! and (Kc, ωs), each point one run of [`analysis::Plane::for_each`] on the
//! model's ensemble lanes with Figure 8's classification; and
//! `planes.csv`, one summary row per plane (the figure's and the evidence
//! files').

use std::ops::{ControlFlow, Range};
use std::sync::atomic::AtomicBool;

use analysis::{
    AttractorClass, Axis, CertifyOptions, Control, Plane, PlaneGrid, PlaneOptions, PlanePoint,
    LANES,
};
use model::{FieldKind, FuelSlosh, FuelSloshLanes, Inputs, Params, Variant};
use serde::Serialize;

use crate::csv::Csv;
use crate::error::FigureError;
use crate::progress::Progress;
use crate::settings::planes::{certify, Settings};

/// One plane: its id and the two parameters (JSON names) with their
/// ranges, and the figure slices that lie on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneSpec {
    /// File id, e.g. `f_omega`.
    pub id: &'static str,
    /// x parameter and range.
    pub x: (&'static str, f64, f64),
    /// y parameter and range (the lanes run along x: a parameter that
    /// changes the forcing period belongs on y).
    pub y: (&'static str, f64, f64),
    /// Slices at constant y (label): along x through the given point.
    pub along_x: &'static str,
    /// Slices at constant x (label): along y through the given point.
    pub along_y: &'static str,
}

/// The planes: (F, ω) over the ranges of Figures 7a/8a and 8b, and
/// (Kc, ωs) over those of Figures 7c/8c and 7d.
pub const PLANES: [PlaneSpec; 2] = [
    PlaneSpec {
        id: "f_omega",
        x: ("f", 0.0, 1.0),
        y: ("omega", 0.5, 2.0),
        along_x: "Fig. 7a, 8a",
        along_y: "Fig. 8b",
    },
    PlaneSpec {
        id: "kc_omegas",
        x: ("k_c", 0.0, 1.5),
        y: ("omega_s", 0.5, 3.0),
        along_x: "Fig. 7c, 8c",
        along_y: "Fig. 7d",
    },
];

/// One computed plane.
#[derive(Debug, Clone)]
pub struct PlaneData {
    /// Which plane.
    pub spec: PlaneSpec,
    /// Its grid.
    pub grid: PlaneGrid,
    /// Every point, in index order.
    pub points: Vec<PlanePoint>,
}

/// Counts of the classes on a plane, with the chaotic fraction and area.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassCounts {
    /// Points.
    pub points: usize,
    /// Chaotic points.
    pub chaotic: usize,
    /// Periodic points.
    pub periodic: usize,
    /// Quasi-periodic points.
    pub quasi_periodic: usize,
    /// Undecided points.
    pub undecided: usize,
    /// Escaped points.
    pub escaped: usize,
    /// `chaotic / points`.
    pub chaotic_fraction: f64,
    /// The chaotic fraction times the plane's area (x unit × y unit).
    pub chaotic_area: f64,
}

impl ClassCounts {
    /// Count `classes` on a plane of area `area`.
    pub fn of(classes: impl IntoIterator<Item = AttractorClass>, area: f64) -> Self {
        let mut c = ClassCounts {
            points: 0,
            chaotic: 0,
            periodic: 0,
            quasi_periodic: 0,
            undecided: 0,
            escaped: 0,
            chaotic_fraction: 0.0,
            chaotic_area: 0.0,
        };
        for k in classes {
            c.points += 1;
            match k {
                AttractorClass::Chaotic => c.chaotic += 1,
                AttractorClass::Periodic { .. } | AttractorClass::Stationary => c.periodic += 1,
                AttractorClass::QuasiPeriodic => c.quasi_periodic += 1,
                AttractorClass::Undecided(_) => c.undecided += 1,
                AttractorClass::Escaped => c.escaped += 1,
            }
        }
        if c.points > 0 {
            c.chaotic_fraction = c.chaotic as f64 / c.points as f64;
        }
        c.chaotic_area = c.chaotic_fraction * area;
        c
    }
}

impl PlaneData {
    /// The area of the plane (x unit × y unit).
    pub fn area(&self) -> f64 {
        (self.grid.x.max - self.grid.x.min) * (self.grid.y.max - self.grid.y.min)
    }

    /// The class counts.
    pub fn counts(&self) -> ClassCounts {
        ClassCounts::of(self.points.iter().map(|p| p.class), self.area())
    }

    /// The point nearest `(x, y)`.
    pub fn nearest(&self, x: f64, y: f64) -> Option<&PlanePoint> {
        let idx = |a: &Axis, v: f64| {
            let s = a.step();
            if s > 0.0 {
                (((v - a.min) / s).round().max(0.0) as usize).min(a.n - 1)
            } else {
                0
            }
        };
        let (ix, iy) = (idx(&self.grid.x, x), idx(&self.grid.y, y));
        self.points.get(self.grid.index(ix, iy))
    }
}

/// The parameter field of an axis name (a parameter of Table 1: the
/// initial condition is not an axis).
///
/// # Errors
/// [`FigureError::Params`] with [`model::ParamsError::UnknownField`], or
/// [`FigureError::Analysis`] for a field of the initial condition.
pub fn axis_field(name: &str) -> Result<&'static model::Field, FigureError> {
    match model::field(name) {
        Some(f) if f.kind == FieldKind::Parameter => Ok(f),
        Some(_) => Err(analysis::AnalysisError::invalid(
            "axis.name",
            name,
            "a parameter of Table 1 (the initial condition is not a plane axis)",
        )
        .into()),
        None => Err(FigureError::Params(model::ParamsError::UnknownField {
            field: name.to_string(),
        })),
    }
}

/// Check one axis on `params`: a parameter of Table 1, every value valid
/// (e.g. a frequency > 0).
///
/// # Errors
/// [`FigureError::Params`] naming the field and value.
pub fn validate_axis(params: &Params, a: &Axis) -> Result<(), FigureError> {
    axis_field(&a.name)?;
    for v in a.values() {
        params.with(&a.name, v)?;
    }
    Ok(())
}

/// Check a plane's axes on `params` before any work: each as
/// [`validate_axis`], and two different parameters.
///
/// # Errors
/// As [`validate_axis`]; [`FigureError::Analysis`] (option `axis.y`) for
/// the same parameter on both axes.
pub fn validate_axes(params: &Params, grid: &PlaneGrid) -> Result<(), FigureError> {
    validate_axis(params, &grid.x)?;
    validate_axis(params, &grid.y)?;
    if grid.x.name == grid.y.name {
        return Err(analysis::AnalysisError::invalid(
            "axis.y",
            &grid.y.name,
            "a parameter other than the x axis's",
        )
        .into());
    }
    Ok(())
}

/// The points of `range` of the plane `grid` for `inputs` and `variant`,
/// handed to `sink` in index order (see [`analysis::Plane::for_each`]; the
/// model on [`LANES`] lanes).
///
/// # Errors
/// As [`validate_axes`] and [`analysis::Plane::for_each`].
#[allow(clippy::too_many_arguments)]
pub fn for_each_point(
    inputs: &Inputs,
    variant: Variant,
    grid: &PlaneGrid,
    range: Range<usize>,
    opts: &CertifyOptions,
    ctl: &Control<'_>,
    sink: impl FnMut(PlanePoint) -> ControlFlow<()>,
) -> Result<(), FigureError> {
    validate_axes(&inputs.params, grid)?;
    let (fx, fy) = (axis_field(&grid.x.name)?, axis_field(&grid.y.name)?);
    let base = *inputs;
    let make = move |x: f64, y: f64| {
        let mut q = base;
        (fx.set)(&mut q, x);
        (fy.set)(&mut q, y);
        FuelSlosh::new(&q.params, variant)
    };
    let start = PlaneOptions {
        t0: 0.0,
        x0: inputs.initial.to_array(),
        certify: *opts,
    };
    Plane::new(grid, make)
        .with_lanes(FuelSloshLanes::<LANES>::new)
        .for_each(range, &start, ctl, sink)?;
    Ok(())
}

/// The grid of `spec` at resolution `s`.
///
/// # Errors
/// [`FigureError::Analysis`] for a bad resolution.
pub fn grid_of(spec: &PlaneSpec, s: &Settings) -> Result<PlaneGrid, FigureError> {
    Ok(PlaneGrid {
        x: Axis::new(spec.x.0, spec.x.1, spec.x.2, s.nx)?,
        y: Axis::new(spec.y.0, spec.y.1, spec.y.2, s.ny)?,
    })
}

/// Both planes of `variant` at resolution `s`, on the current rayon pool.
/// The audit reads these same planes.
///
/// # Errors
/// Invalid axis values for these parameters, or cancellation.
pub fn compute(
    inputs: &Inputs,
    variant: Variant,
    s: &Settings,
    progress: &Progress,
    cancel: &AtomicBool,
) -> Result<Vec<PlaneData>, FigureError> {
    let grids: Vec<PlaneGrid> = PLANES
        .iter()
        .map(|spec| grid_of(spec, s))
        .collect::<Result<_, _>>()?;
    compute_on(inputs, variant, grids, s, progress, cancel)
}

/// Both planes of `variant` on every `stride`-th value of each axis of the
/// grids at resolution `s` ([`subgrid`]): the audit's planes at half the
/// step, a point of which is a point of the reported planes.
///
/// # Errors
/// As [`compute`]; [`FigureError::Analysis`] for a zero stride.
pub fn compute_subgrid(
    inputs: &Inputs,
    variant: Variant,
    s: &Settings,
    stride: usize,
    progress: &Progress,
    cancel: &AtomicBool,
) -> Result<Vec<PlaneData>, FigureError> {
    let grids: Vec<PlaneGrid> = PLANES
        .iter()
        .map(|spec| subgrid(&grid_of(spec, s)?, stride))
        .collect::<Result<_, _>>()?;
    compute_on(inputs, variant, grids, s, progress, cancel)
}

/// The planes [`PLANES`] on `grids` (one per plane, in order).
fn compute_on(
    inputs: &Inputs,
    variant: Variant,
    grids: Vec<PlaneGrid>,
    s: &Settings,
    progress: &Progress,
    cancel: &AtomicBool,
) -> Result<Vec<PlaneData>, FigureError> {
    for g in &grids {
        validate_axes(&inputs.params, g)?;
    }
    let total: usize = grids.iter().map(PlaneGrid::len).sum();
    let label = format!("planes {}", variant.name());
    let opts = certify(s);
    progress.run(total as u64, &label, cancel, |ctl| {
        let mut out = Vec::new();
        for (spec, grid) in PLANES.iter().zip(grids) {
            let mut points = Vec::with_capacity(grid.len());
            for_each_point(inputs, variant, &grid, 0..grid.len(), &opts, ctl, |p| {
                points.push(p);
                ControlFlow::Continue(())
            })?;
            out.push(PlaneData {
                spec: *spec,
                grid,
                points,
            });
        }
        Ok(out)
    })
}

/// Every `stride`-th value of each axis of `grid`, from its first: point
/// `(i, j)` of the subgrid is point `(stride·i, stride·j)` of `grid` (its
/// values equal up to the rounding of the last digit).
///
/// # Errors
/// [`FigureError::Analysis`] (option `stride`) for a zero stride.
pub fn subgrid(grid: &PlaneGrid, stride: usize) -> Result<PlaneGrid, FigureError> {
    if stride == 0 {
        return Err(analysis::AnalysisError::invalid("stride", 0, ">= 1").into());
    }
    let every = |a: &Axis| {
        let n = (a.n - 1) / stride + 1;
        Axis::new(&a.name, a.min, a.value((n - 1) * stride), n)
    };
    Ok(PlaneGrid {
        x: every(&grid.x)?,
        y: every(&grid.y)?,
    })
}

/// The index in `grid` of point `index` of `sub`, a [`subgrid`] of `grid`
/// with `stride`.
fn coincident(grid: &PlaneGrid, sub: &PlaneGrid, stride: usize, index: usize) -> usize {
    let (ix, iy) = sub.coords(index);
    grid.index(ix * stride, iy * stride)
}

/// `reported` with each point of `sub` (a [`subgrid`] of its grid with
/// `stride`) put in place of the point it coincides with: the plane a
/// rung reads when it recomputed only the subgrid.
pub fn with_subgrid(reported: &PlaneData, sub: &PlaneData, stride: usize) -> PlaneData {
    let mut out = reported.clone();
    for p in &sub.points {
        let i = coincident(&reported.grid, &sub.grid, stride, p.index);
        if let Some(q) = out.points.get_mut(i) {
            *q = PlanePoint { index: i, ..*p };
        }
    }
    out
}

/// Of the points of `sub` (a [`subgrid`] of `reported`'s grid with
/// `stride`), how many have the class of the point of `reported` they
/// coincide with.
pub fn same_class(reported: &PlaneData, sub: &PlaneData, stride: usize) -> usize {
    sub.points
        .iter()
        .filter(|p| {
            reported
                .points
                .get(coincident(&reported.grid, &sub.grid, stride, p.index))
                .is_some_and(|q| q.class == p.class)
        })
        .count()
}

/// `planes.csv`: one row per plane — its axes, the class counts, the
/// chaotic fraction and area, and `period:count` for every period found.
pub fn summary_csv(data: &[PlaneData]) -> String {
    let mut csv = Csv::new(&[
        "plane",
        "x",
        "y",
        "points",
        "chaotic",
        "periodic",
        "quasi_periodic",
        "undecided",
        "escaped",
        "chaotic_fraction",
        "chaotic_area",
        "periods",
    ]);
    for d in data {
        let c = d.counts();
        csv.row_cells(&[
            d.spec.id.to_string(),
            d.grid.x.to_string(),
            d.grid.y.to_string(),
            c.points.to_string(),
            c.chaotic.to_string(),
            c.periodic.to_string(),
            c.quasi_periodic.to_string(),
            c.undecided.to_string(),
            c.escaped.to_string(),
            format!("{:?}", c.chaotic_fraction),
            format!("{:?}", c.chaotic_area),
            period_counts(d),
        ]);
    }
    csv.into_string()
}

/// `period:count` for every period found, by period.
fn period_counts(d: &PlaneData) -> String {
    let mut m = std::collections::BTreeMap::new();
    for p in &d.points {
        if let Some(n) = p.class_period() {
            *m.entry(n).or_insert(0usize) += 1;
        }
    }
    m.iter()
        .map(|(n, c)| format!("{n}:{c}"))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(nx: usize, ny: usize) -> PlaneGrid {
        PlaneGrid {
            x: Axis::new("f", 0.0, 1.0, nx).unwrap(),
            y: Axis::new("omega", 0.5, 2.0, ny).unwrap(),
        }
    }

    #[test]
    fn a_subgrid_takes_every_stride_th_value_from_the_first() {
        // 80 values: 0, 2, …, 78 (the last, 1.0, is not on the subgrid)
        let g = grid(80, 6);
        let s = subgrid(&g, 2).unwrap();
        assert_eq!((s.x.n, s.y.n), (40, 3));
        for i in 0..40 {
            assert!((s.x.value(i) - g.x.value(2 * i)).abs() <= 1e-15);
        }
        for j in 0..3 {
            assert!((s.y.value(j) - g.y.value(2 * j)).abs() <= 1e-15);
        }
        assert_eq!(s.x.max, g.x.value(78));
        // stride 1 is the grid; one value stays one value
        assert_eq!(subgrid(&g, 1).unwrap(), g);
        assert_eq!(subgrid(&grid(1, 1), 3).unwrap().len(), 1);
        assert!(subgrid(&g, 0).is_err());
    }
}
