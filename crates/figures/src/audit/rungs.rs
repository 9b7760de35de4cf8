//! What the knobs ask the context for: the figures' data as reported, or,
//! on a rung of the convergence ladder, that rung's: the Table 1 spectra,
//! the located bifurcation values, Figure 7's spot values, and the planes
//! at half the step.

use analysis::LyapunovOutcome;
use model::Variant;

use super::context::Context;
use super::criteria::Knobs;
use crate::compute::planes::{self, PlaneData};
use crate::compute::sweeps::PanelResult;
use crate::error::FigureError;
use crate::settings;

/// The rung of the convergence ladder on which the audit re-reads the
/// planes ([`Context::planes_as`]): its first halving, RK4 at `h/2`.
pub const PLANE_RUNG: usize = 1;

impl Context<'_> {
    /// A located bifurcation value `p` of `v` on panel `name` as the
    /// knobs ask: `p` itself, or, on a rung of the convergence ladder, the
    /// value that rung locates for the same point (`p` if that rung has
    /// none, or `p` is not a located point).
    ///
    /// # Errors
    /// As [`Context::bifurcation_ladders`].
    pub fn located(&self, v: Variant, name: &str, p: f64, k: &Knobs) -> Result<f64, FigureError> {
        let Some(i) = k.rung() else {
            return Ok(p);
        };
        let branches = self.branches(v)?;
        let Some(pb) = branches.panel(name) else {
            return Ok(p);
        };
        Ok(self
            .bifurcation_ladders()?
            .iter()
            .filter(|l| l.variant == v && l.parameter == pb.name)
            .filter_map(|l| Some((l, (pb.detected.get(l.index)?.point.p - p).abs())))
            // the same point located twice (a cascade's copy, a twin)
            // differs by the location tolerance, 1e-8 relative
            .filter(|(_, d)| *d <= 1e-7 * p.abs().max(1e-3))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .and_then(|(l, _)| l.study.quantities[0].values.get(i).copied().flatten())
            .map_or(p, |e| e.value))
    }

    /// The forced spectrum of `v` at Table 1: the reported one, or, when
    /// the knobs ask for a rung of the convergence ladder, that rung's.
    ///
    /// # Errors
    /// As [`Context::spectra`] and [`Context::convergence`].
    pub fn forced(&self, v: Variant, k: &Knobs) -> Result<&LyapunovOutcome<4>, FigureError> {
        Ok(match k.rung() {
            None => &self.spectra_of(v)?.forced,
            // a rung without a spectrum (it reached its step cap) cannot
            // move a verdict: the reported spectrum stands for it
            Some(i) => match &self
                .convergence()?
                .iter()
                .find(|c| c.variant == v)
                .ok_or_else(|| super::context::not_judged(v))?
                .spectra[i]
            {
                Ok(o) => o,
                Err(_) => &self.spectra_of(v)?.forced,
            },
        })
    }

    /// Figure 7's sweeps of `v` as the knobs ask: the reported ones, or,
    /// on a rung of the convergence ladder, the same sweeps with the spot
    /// values ([`crate::compute::spots`]: both ends and the middle of
    /// each panel) as that rung computes them
    /// ([`Spot::point_on`](crate::compute::spots::Spot::point_on)). The
    /// other values have no rung of their own: they stay as reported, so a
    /// verdict that moves on a rung moved with a spot.
    ///
    /// # Errors
    /// As [`Context::lyapunov_sweeps`] and [`Context::fig7_ladder`].
    pub fn lyapunov_sweeps_as(
        &self,
        v: Variant,
        k: &Knobs,
    ) -> Result<std::borrow::Cow<'_, [PanelResult]>, FigureError> {
        let reported = self.lyapunov_sweeps(v)?;
        let Some(i) = k.rung() else {
            return Ok(std::borrow::Cow::Borrowed(reported));
        };
        let mut panels = reported.to_vec();
        for spot in self.fig7_ladder()?.iter().filter(|x| x.variant == v) {
            let Some(p) = panels
                .iter_mut()
                .find(|p| p.panel.field == spot.panel.field)
            else {
                continue;
            };
            // the spots are points of the figure's own grid
            if let Some(j) = p.values.iter().position(|&x| x == spot.value) {
                p.points[j] = spot.point_on(i, &p.points[j]);
            }
        }
        Ok(std::borrow::Cow::Owned(panels))
    }

    /// The planes of `v` as the knobs ask: the reported ones
    /// ([`Context::planes`]), or, on the first halving of the convergence
    /// ladder ([`PLANE_RUNG`], RK4 at `h/2`), the same planes with every
    /// `RUNG_STRIDE`-th value of each axis
    /// ([`settings::planes::RUNG_STRIDE`], a quarter of the points)
    /// computed again with the RK4 step bound halved (`dt/2`:
    /// `h = T/⌈2T/dt⌉` at each point's forcing period `T`); the other
    /// points stay as reported, so a verdict that moves on this rung moved
    /// with a recomputed point. The other rungs have no planes of their own
    /// (RK4 at `h/4` would quadruple the cost, and the lane engine is RK4
    /// only): they read the reported planes.
    ///
    /// # Errors
    /// As [`Context::planes`].
    pub fn planes_as(
        &self,
        v: Variant,
        k: &Knobs,
    ) -> Result<std::borrow::Cow<'_, [PlaneData]>, FigureError> {
        let reported = self.planes(v)?;
        if k.rung() != Some(PLANE_RUNG) {
            return Ok(std::borrow::Cow::Borrowed(reported));
        }
        let stride = settings::planes::RUNG_STRIDE;
        let sub = self.planes_half_step(v)?;
        Ok(std::borrow::Cow::Owned(
            reported
                .iter()
                .zip(sub)
                .map(|(r, s)| planes::with_subgrid(r, s, stride))
                .collect(),
        ))
    }

    /// The planes of `v` on every [`settings::planes::RUNG_STRIDE`]-th
    /// value of each axis with the RK4 step bound halved: the run's, or
    /// computed here.
    ///
    /// # Errors
    /// As [`planes::compute_subgrid`].
    pub fn planes_half_step(&self, v: Variant) -> Result<&[PlaneData], FigureError> {
        self.evidence
            .planes_half_step
            .of(v)
            .or(|| {
                let mut s = settings::planes::settings(self.quality);
                s.dt /= 2.0;
                planes::compute_subgrid(
                    &self.inputs(),
                    v,
                    &s,
                    settings::planes::RUNG_STRIDE,
                    self.progress,
                    self.cancel,
                )
            })
            .map(Vec::as_slice)
    }
}
