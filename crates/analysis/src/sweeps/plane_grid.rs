//! The grid of a two-parameter plane: two named axes ([`Axis`],
//! `name:min:max:n`) and the index order of its points ([`PlaneGrid`]).

use crate::base::error::{AnalysisError, require_finite};

/// One axis of a plane: `n` values of the parameter `name` from `min` to
/// `max`, as [`linspace`](crate::linspace) spaces them.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The parameter's name (the caller's: e.g. a parameter file's key).
    pub name: String,
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values, at least 1.
    pub n: usize,
}

impl Axis {
    /// An axis, checked: a non-empty name without `:`, finite `min` and
    /// `max`, `n ≥ 1`, `min < max` (or `min = max` with `n = 1`).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad part.
    pub fn new(name: &str, min: f64, max: f64, n: usize) -> Result<Axis, AnalysisError> {
        if name.is_empty() || name.contains(':') || name.trim() != name {
            return Err(AnalysisError::invalid(
                "axis.name",
                format!("`{name}`"),
                "a non-empty name without `:` or surrounding spaces",
            ));
        }
        require_finite("axis.min", min)?;
        require_finite("axis.max", max)?;
        if n == 0 {
            return Err(AnalysisError::invalid("axis.n", 0, ">= 1"));
        }
        if !(min < max || (min == max && n == 1)) {
            return Err(AnalysisError::invalid(
                "axis.max",
                max,
                "> axis.min (or equal to it with n = 1)",
            ));
        }
        Ok(Axis {
            name: name.to_string(),
            min,
            max,
            n,
        })
    }

    /// Parse `name:min:max:n` (e.g. `f:0:1:400`).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] (option `axis`) for text not of that
    /// form, or the errors of [`Axis::new`].
    pub fn parse(text: &str) -> Result<Axis, AnalysisError> {
        let bad = || {
            AnalysisError::invalid(
                "axis",
                format!("`{text}`"),
                "name:min:max:n, e.g. f:0:1:400",
            )
        };
        let parts: Vec<&str> = text.split(':').collect();
        let [name, min, max, n] = parts[..] else {
            return Err(bad());
        };
        let num = |s: &str| s.trim().parse::<f64>().map_err(|_| bad());
        let n = n.trim().parse::<usize>().map_err(|_| bad())?;
        Axis::new(name.trim(), num(min)?, num(max)?, n)
    }

    /// Value `i` (`i < n`): `min + (max − min) i/(n − 1)`, exactly `max`
    /// at the end, as [`linspace`](crate::linspace).
    pub fn value(&self, i: usize) -> f64 {
        if self.n == 1 || i == 0 {
            self.min
        } else if i == self.n - 1 {
            self.max
        } else {
            self.min + (self.max - self.min) * i as f64 / (self.n - 1) as f64
        }
    }

    /// Every value.
    pub fn values(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.value(i)).collect()
    }

    /// The spacing of the values (0 for one value).
    pub fn step(&self) -> f64 {
        if self.n > 1 {
            (self.max - self.min) / (self.n - 1) as f64
        } else {
            0.0
        }
    }
}

impl std::fmt::Display for Axis {
    /// `name:min:max:n`, numbers in their shortest exact form (the text
    /// [`Axis::parse`] reads back to the same axis).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{:?}:{:?}:{}", self.name, self.min, self.max, self.n)
    }
}

/// The grid of a plane: `x.n × y.n` points.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneGrid {
    /// The x axis (along a row).
    pub x: Axis,
    /// The y axis (one row per value).
    pub y: Axis,
}

impl PlaneGrid {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.n * self.y.n
    }

    /// Whether it has no points (never, for checked axes).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of point `(ix, iy)`: `iy · n_x + ix`.
    pub fn index(&self, ix: usize, iy: usize) -> usize {
        iy * self.x.n + ix
    }

    /// `(ix, iy)` of index `i`.
    pub fn coords(&self, i: usize) -> (usize, usize) {
        (i % self.x.n, i / self.x.n)
    }

    /// `(p_x, p_y)` of index `i`.
    pub fn values(&self, i: usize) -> (f64, f64) {
        let (ix, iy) = self.coords(i);
        (self.x.value(ix), self.y.value(iy))
    }
}
