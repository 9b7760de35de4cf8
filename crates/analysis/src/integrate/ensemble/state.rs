//! [`Ensemble`]: `L` states stepped together by RK4.

use crate::base::error::AnalysisError;
use crate::integrate::ensemble::engine::{Hot, LaneCore, lane_accessors, run_by_clock};
use crate::integrate::ensemble::lanes::{LaneSystem, Lanes};
use crate::integrate::ensemble::options::EnsembleOptions;
use crate::integrate::outcome::{Escape, Outcome};

/// `L` trajectories of a [`LaneSystem`] advanced together by fixed-step
/// RK4, each lane bit for bit an [`Rk4Stepper`](crate::Rk4Stepper) run
/// checked by [`EscapeBound::step`](crate::EscapeBound::step) (see the [module docs](mod@crate::integrate::ensemble)).
///
/// Lane `l` starts at `(t0[l], x0[l])`; all lanes share the step `dt`.
/// A lane that escapes is frozen with its [`Escape`]; the others go on.
///
/// ```
/// use analysis::{Ensemble, EnsembleOptions, OdeSystem, PerLane};
///
/// struct Decay(f64);
/// impl OdeSystem<1> for Decay {
///     fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] { [-self.0 * x[0]] }
/// }
/// let lanes = PerLane([Decay(1.0), Decay(2.0), Decay(-100.0), Decay(0.5)]);
/// let opts = EnsembleOptions { escape: analysis::EscapeBound::new(1e3), ..Default::default() };
/// let mut e = Ensemble::new(lanes, [0.0; 4], [[1.0]; 4], &opts).unwrap();
/// e.run(100);
/// assert_eq!(e.active(), 3); // the growing lane escaped, the others went on
/// assert!((e.lane_state(0).unwrap()[0] - (-1.0f64).exp()).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct Ensemble<S, const N: usize, const L: usize> {
    pub(crate) sys: S,
    pub(crate) core: LaneCore<N, L>,
}

impl<S: LaneSystem<N, L>, const N: usize, const L: usize> Ensemble<S, N, L> {
    /// Lane `l` at `(t0[l], x0[l])`, step `opts.dt`. A lane whose initial
    /// state is already out of bounds starts frozen (its escape as
    /// [`EscapeBound::check_initial`](crate::EscapeBound::check_initial) describes it).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for bad options
    /// ([`EnsembleOptions::validate`]) or a non-finite `t0`.
    pub fn new(
        sys: S,
        t0: [f64; L],
        x0: [[f64; N]; L],
        opts: &EnsembleOptions,
    ) -> Result<Self, AnalysisError> {
        let core = LaneCore::new(sys.sin_cos_omega_lanes(), t0, &x0, opts)?;
        Ok(Self { sys, core })
    }

    /// One RK4 step of every active lane, then the escape check of every
    /// lane; returns `true` if a lane escaped at this step.
    pub fn step(&mut self) -> bool {
        self.run(1) > 0
    }

    /// `steps` steps ([`step`](Ensemble::step) after step, the states kept
    /// in registers in between), stopping early once every lane has
    /// escaped. Returns how many lanes escaped.
    #[inline(never)]
    pub fn run(&mut self, steps: u64) -> usize {
        run_by_clock!(self, steps)
    }

    #[inline(always)]
    fn run_with<const CLOCK: bool>(&mut self, steps: u64) -> usize {
        let before = self.core.n_active;
        let mut hot = self.core.hot;
        let mut left = steps;
        while left > 0 {
            let m = LaneCore::<N, L>::chunk::<CLOCK>(left, hot.n);
            for i in 0..m {
                let (_, out) = self.core.step::<S, CLOCK>(&self.sys, &mut hot);
                if out {
                    self.core.resync(&mut hot);
                    self.escaped(hot, left - i - 1);
                    return before - self.core.n_active;
                }
            }
            left -= m;
            self.core.resync(&mut hot);
        }
        self.core.hot = hot;
        if self.core.n_active < L {
            self.core.restore_frozen();
        }
        before - self.core.n_active
    }

    /// A lane went out of bounds at the step that left `hot`: freeze it,
    /// then run the `left` steps that remain. Out of the step loop, so
    /// that the loop keeps nothing for it: `self.core.hot` still holds the
    /// start of the run, from which [`LaneCore::freeze`] steps again.
    #[cold]
    #[inline(never)]
    fn escaped(&mut self, hot: Hot<N, L>, left: u64) {
        let from = self.core.hot;
        self.core.hot = hot;
        self.core.freeze(&self.sys, &from);
        if self.core.n_active > 0 && left > 0 {
            self.run(left);
        } else if self.core.n_active < L {
            self.core.restore_frozen();
        }
    }

    lane_accessors!();
}
