//! [`ScalarTangent`]: the scalar reference of one
//! [`EnsembleTangent`](crate::EnsembleTangent) lane.

use crate::base::error::{AnalysisError, require_finite};
use crate::integrate::ensemble::options::EnsembleOptions;
use crate::integrate::ensemble::tangent::{Growth, require_finite_vectors};
use crate::integrate::escape::EscapeBound;
use crate::integrate::outcome::Escape;
use crate::integrate::rk4::{Grid, Rk4Stepper};
use crate::integrate::stepper::Stepper;
use crate::integrate::tangent::VectorStepper;
use crate::system::traits::Jacobian;

/// The scalar counterpart of one [`EnsembleTangent`](crate::EnsembleTangent) lane: the state and
/// one tangent vector advanced by RK4 (the stepper of
/// [`classified_orbit`](crate::classified_orbit)), checked by
/// [`EscapeBound::step`], renormalised on the same schedule. The reference
/// the lanes are tested against, and the engine for a single trajectory.
#[derive(Debug, Clone)]
pub struct ScalarTangent<S, const N: usize> {
    st: VectorStepper<S, N>,
    bound: EscapeBound,
    escape: Option<Escape<N>>,
    h: f64,
    renorm: u64,
    since: u64,
    growth: Growth<1>,
}

impl<S: Jacobian<N>, const N: usize> ScalarTangent<S, N> {
    /// Start at `(t0, x0)` with tangent vector `v0`, step `opts.dt`.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for bad options
    /// ([`EnsembleOptions::validate`]), a non-finite `t0` or a non-finite
    /// component of `v0`.
    pub fn new(
        sys: S,
        t0: f64,
        x0: [f64; N],
        v0: [f64; N],
        opts: &EnsembleOptions,
    ) -> Result<Self, AnalysisError> {
        opts.validate()?;
        require_finite("t0", t0)?;
        require_finite_vectors(v0.iter())?;
        let grid = Grid::new(sys.sin_cos_omega(), t0, opts.dt);
        Ok(Self {
            escape: opts.escape.check_initial(t0, &x0),
            st: VectorStepper::on_grid(sys, grid, x0, v0),
            bound: opts.escape,
            h: opts.dt,
            renorm: opts.renorm_steps(),
            since: 0,
            growth: Growth::new(),
        })
    }

    /// Go on from an [`Rk4Stepper`] with tangent vector `v0`, on its step
    /// grid and phase clock: the hand-off of
    /// [`classified_orbit`](crate::classified_orbit) (the state goes on
    /// bit for bit as the stepper's would), and the scalar counterpart of
    /// [`Ensemble::with_tangent`](crate::Ensemble::with_tangent). A state already out of `escape` is an
    /// escape at the stepper's time.
    ///
    /// # Options
    /// * `escape` — the escape bound of the steps from here.
    /// * `renorm_interval` — as [`EnsembleOptions::renorm_interval`].
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] if the stepper's `dt`, the bound or
    /// `renorm_interval` is not finite and positive, or a component of `v0`
    /// is not finite.
    pub fn from_rk4(
        st: Rk4Stepper<S, N>,
        v0: [f64; N],
        escape: EscapeBound,
        renorm_interval: f64,
    ) -> Result<Self, AnalysisError> {
        let opts = EnsembleOptions {
            dt: st.h(),
            escape,
            renorm_interval,
        };
        opts.validate()?;
        require_finite_vectors(v0.iter())?;
        let first = escape.check_initial(st.t(), st.state());
        let (sys, grid, x) = st.into_parts();
        Ok(Self {
            escape: first,
            st: VectorStepper::on_grid(sys, grid, x, v0),
            bound: escape,
            h: opts.dt,
            renorm: opts.renorm_steps(),
            since: 0,
            growth: Growth::new(),
        })
    }

    /// One step (nothing once escaped); returns `true` if it escaped at
    /// this step.
    pub fn step(&mut self) -> bool {
        if self.escape.is_some() {
            return false;
        }
        if let Err(e) = self.bound.step(&mut self.st) {
            self.escape = Some(e);
            return true;
        }
        self.since += 1;
        if self.since == self.renorm {
            self.renormalise();
        }
        false
    }

    /// Normalise the vector now; returns its length before.
    pub fn renormalise(&mut self) -> f64 {
        let r = self.st.renormalise();
        self.growth.push([r], &[true], self.since);
        self.since = 0;
        r
    }

    /// The state (the last finite one after an escape).
    pub fn state(&self) -> [f64; N] {
        match self.escape {
            Some(e) => e.last_state,
            None => *self.st.state(),
        }
    }

    /// The tangent vector.
    pub fn vector(&self) -> [f64; N] {
        self.st.v
    }

    /// The escape, if any.
    pub fn escape(&self) -> Option<&Escape<N>> {
        self.escape.as_ref()
    }

    /// The sum of `ln` growth factors.
    pub fn log_growth(&self) -> f64 {
        self.growth.folded().0[0]
    }

    /// `λ1` as [`EnsembleTangent::lambda1`](crate::EnsembleTangent::lambda1) computes it.
    pub fn lambda1(&self) -> Option<f64> {
        self.growth.lambda1(self.h)[0]
    }
}
