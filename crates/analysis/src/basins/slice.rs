//! The slice of initial states a basin map covers: two state components
//! on a grid, the others fixed.

use crate::base::error::{AnalysisError, require_finite};

/// One axis of a slice: state component `component` over `[min, max]`,
/// cut into `n` equal cells, one value at the centre of each:
/// `min + (i + ½)(max − min)/n` (`n = 1` is the middle, `min` when
/// `min = max`).
///
/// Every value then stands for the same share `1/n` of the interval, so the
/// share of a slice's points that reach an attractor estimates the share of
/// the box's area, as uniform sampling of the box does. (A grid with both
/// ends included over-weights the edges: an attractor whose basin lies
/// inside the box comes out low by the factor `((n − 1)/n)²`, 4 % on a
/// 50 × 50 map.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceAxis {
    /// Index of the state component.
    pub component: usize,
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values.
    pub n: usize,
}

impl SliceAxis {
    /// Value `i` of the axis: the centre of cell `i`.
    pub fn value(&self, i: usize) -> f64 {
        if self.min == self.max {
            self.min
        } else {
            self.min + (self.max - self.min) * (i as f64 + 0.5) / self.n.max(1) as f64
        }
    }

    /// The width of a cell, the spacing of the values (0 when `min = max`).
    pub fn step(&self) -> f64 {
        (self.max - self.min) / self.n.max(1) as f64
    }

    /// The cell holding the value `c` (the nearest one for a value outside
    /// `[min, max]`).
    pub fn cell_of(&self, c: f64) -> usize {
        let w = self.step();
        if self.n <= 1 || w == 0.0 {
            0
        } else {
            (((c - self.min) / w).floor().max(0.0) as usize).min(self.n - 1)
        }
    }
}

/// A slice of initial states: components `x.component` and `y.component`
/// on a grid, the others as in `base`, every state started at `t0`.
/// Points are numbered row by row: point `j · x.n + i` has `x` value `i`
/// and `y` value `j`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slice<const N: usize> {
    /// The fixed components (those of the axes are overwritten).
    pub base: [f64; N],
    /// The horizontal axis.
    pub x: SliceAxis,
    /// The vertical axis.
    pub y: SliceAxis,
    /// Start time (the forcing phase).
    pub t0: f64,
}

impl<const N: usize> Slice<N> {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.n * self.y.n
    }

    /// Whether the slice has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The initial state of point `index`.
    pub fn point(&self, index: usize) -> [f64; N] {
        let (i, j) = (index % self.x.n, index / self.x.n);
        let mut p = self.base;
        p[self.x.component] = self.x.value(i);
        p[self.y.component] = self.y.value(j);
        p
    }

    /// Check the slice (components, point counts, finite bounds) as
    /// [`basins`](crate::basins()) does before any work.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the field.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        for (name, a) in [("x", &self.x), ("y", &self.y)] {
            if a.component >= N {
                return Err(AnalysisError::invalid(
                    if name == "x" {
                        "x.component"
                    } else {
                        "y.component"
                    },
                    a.component,
                    "a state component",
                ));
            }
            if a.n == 0 || a.n > 1 << 16 {
                return Err(AnalysisError::invalid(
                    if name == "x" { "x.n" } else { "y.n" },
                    a.n,
                    "between 1 and 65536",
                ));
            }
            require_finite(if name == "x" { "x.min" } else { "y.min" }, a.min)?;
            require_finite(if name == "x" { "x.max" } else { "y.max" }, a.max)?;
        }
        if self.x.component == self.y.component {
            return Err(AnalysisError::invalid(
                "y.component",
                self.y.component,
                "different from x.component",
            ));
        }
        require_finite("t0", self.t0)?;
        crate::base::error::require_finite_state(&self.base)
    }
}
