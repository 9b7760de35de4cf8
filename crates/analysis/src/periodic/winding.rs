//! Periodic orbits on a cylinder: the whole turns a running (rotating)
//! orbit makes in the angle coordinates a system declares
//! ([`OdeSystem::angle_coordinates`]), and the constant shift they put on
//! the shooting residual.
//!
//! # Method
//! If coordinate `i` is an angle of period `L_i` (`f(t, x + L_i e_i) =
//! f(t, x)`), the state space is a cylinder and a period-`k` orbit may
//! close only modulo `L_i`: `P^k(x) = x + Σ_i m_i L_i e_i` with integer
//! windings `m_i` (a pendulum driven over the top `m` times in `k`
//! periods). The shooting residual subtracts the shift `s = Σ m_i L_i e_i`:
//! `P^k(x_0) − x_0 − s` for single shooting, and for multiple shooting the
//! whole shift on the wrap-around residual, `r_{k−1} = P(x_{k−1}) − x_0 −
//! s`, the other residuals unchanged, so the section points are those of
//! one lift of the orbit to the covering space. As `s` does not depend on
//! the unknowns, the Jacobian, the monodromy matrix and the multipliers
//! are those of the orbit without the shift; `m = 0` (the default,
//! librating orbits) subtracts nothing and changes nothing, bit for bit.
//! At a period doubling of an orbit of winding `m` the new period-`2k`
//! orbit winds `2m` times.

use crate::base::error::AnalysisError;
use crate::system::traits::OdeSystem;

/// The whole turns of angle coordinates over the `k` periods of a
/// running orbit: at most [`Winding::CAPACITY`] coordinates with nonzero
/// turns, kept sorted by coordinate (so equal windings compare equal).
/// Default: none, a librating orbit.
///
/// ```
/// use analysis::Winding;
///
/// let w = Winding::turns(0, 1);
/// assert_eq!(w.iter().collect::<Vec<_>>(), [(0, 1)]);
/// assert_eq!(w.times(2), Winding::turns(0, 2));
/// assert!(Winding::NONE.is_none() && Winding::turns(0, 0).is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Winding {
    entries: [(usize, i32); Winding::CAPACITY],
    len: usize,
}

impl Winding {
    /// The most coordinates that can wind at once.
    pub const CAPACITY: usize = 4;

    /// No turns: a librating orbit.
    pub const NONE: Winding = Winding {
        entries: [(0, 0); Winding::CAPACITY],
        len: 0,
    };

    /// `m` turns of coordinate `coordinate`.
    pub fn turns(coordinate: usize, m: i32) -> Self {
        Self::NONE.and(coordinate, m)
    }

    /// This winding with `m` more turns of coordinate `coordinate`.
    ///
    /// # Panics
    /// If more than [`Winding::CAPACITY`] coordinates would wind.
    pub fn and(mut self, coordinate: usize, m: i32) -> Self {
        let at = self.entries[..self.len].partition_point(|e| e.0 < coordinate);
        if at < self.len && self.entries[at].0 == coordinate {
            self.entries[at].1 += m;
            if self.entries[at].1 == 0 {
                self.entries.copy_within(at + 1..self.len, at);
                self.len -= 1;
                self.entries[self.len] = (0, 0);
            }
        } else if m != 0 {
            assert!(
                self.len < Self::CAPACITY,
                "at most {} coordinates can wind",
                Self::CAPACITY
            );
            self.entries.copy_within(at..self.len, at + 1);
            self.entries[at] = (coordinate, m);
            self.len += 1;
        }
        self
    }

    /// Every turn count multiplied by `factor` (the winding of the orbit
    /// traversed `factor` times: `2` at a period doubling).
    pub fn times(self, factor: i32) -> Self {
        self.iter()
            .fold(Self::NONE, |w, (i, m)| w.and(i, m * factor))
    }

    /// No coordinate winds.
    pub fn is_none(&self) -> bool {
        self.len == 0
    }

    /// The `(coordinate, turns)` pairs, by coordinate, turns nonzero.
    pub fn iter(&self) -> impl Iterator<Item = (usize, i32)> + '_ {
        self.entries[..self.len].iter().copied()
    }

    /// The shift `s = Σ m_i L_i e_i` of the residual (module docs), with
    /// `L_i` the periods of the angles of `angles`
    /// ([`OdeSystem::angle_coordinates`]).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] (`winding`) if a winding
    /// coordinate is not declared an angle (or is not below `N`).
    pub fn shift<const N: usize>(
        &self,
        angles: &[(usize, f64)],
    ) -> Result<[f64; N], AnalysisError> {
        let mut s = [0.0; N];
        for (i, m) in self.iter() {
            let period = angles
                .iter()
                .find(|a| a.0 == i && i < N)
                .map(|a| a.1)
                .ok_or_else(|| {
                    AnalysisError::invalid(
                        "winding",
                        format!("{m} turn(s) of coordinate {i}"),
                        "turns of coordinates the system declares angles \
                         (OdeSystem::angle_coordinates)",
                    )
                })?;
            s[i] = f64::from(m) * period;
        }
        Ok(s)
    }
}

/// The shift of `winding` for `sys` ([`Winding::shift`]).
///
/// # Errors
/// As [`Winding::shift`].
pub(crate) fn shift_for<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    winding: &Winding,
) -> Result<[f64; N], AnalysisError> {
    if winding.is_none() {
        return Ok([0.0; N]);
    }
    winding.shift(sys.angle_coordinates())
}

/// `d` with its angle coordinates reduced modulo their periods to
/// `[−L/2, L/2]`: the difference of two points of the cylinder.
pub(crate) fn on_cylinder<const N: usize>(mut d: [f64; N], angles: &[(usize, f64)]) -> [f64; N] {
    for &(i, period) in angles {
        if i < N && period > 0.0 {
            d[i] -= period * (d[i] / period).round();
        }
    }
    d
}
