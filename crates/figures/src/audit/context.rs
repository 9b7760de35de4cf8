//! What evaluators share: inputs, and expensive results computed once.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

use analysis::{
    certified_orbit, find_equilibria, lyapunov_spectrum, rk4, sweep, AnalysisError, CertifiedOrbit,
    CertifyOptions, ClassifyOptions, Control, EquilibriumOptions, EscapeBound, FoundEquilibrium,
    LyapunovOptions, LyapunovOutcome, Rk4Options, Trajectory,
};
use model::{FuelSlosh, InitialState, Inputs, Params, Variant, ESCAPE_RADIUS};

use crate::compute::basin_maps::{self, BasinData};
use crate::compute::branches::{self, VariantBranches};
use crate::compute::convergence::{self, VariantConvergence};
use crate::compute::diagrams::{self, Panel};
use crate::compute::planes::{self, PlaneData};
use crate::compute::point_ladders::{self, PointLadder};
use crate::compute::spectra::{self, VariantSpectra};
use crate::compute::spots::{self, Spot, SPOTS};
use crate::compute::stability::{self, Continued};
use crate::compute::sweeps::{self, PanelResult};
use crate::compute::tangency::{self, Located};
use crate::error::FigureError;
use crate::evidence::EvidenceStore;
use crate::ledger::Ledger;
use crate::progress::Progress;
use crate::settings::{self, Quality};
use crate::table_equilibria::{equilibria_table, VariantEquilibria};

/// Inputs of an audit, and a cache of results several claims use.
pub struct Context<'a> {
    /// Parameters (Table 1 unless overridden).
    pub params: Params,
    /// The stated initial condition (unless overridden).
    pub initial: InitialState,
    /// The claims.
    pub ledger: &'a Ledger,
    /// Resolution of statistical computations.
    pub quality: Quality,
    /// Progress bars.
    pub progress: &'a Progress,
    /// Ctrl-C flag.
    pub cancel: &'a AtomicBool,
    /// The figures' data of this run (Figure 7, Figure 8, the Lyapunov
    /// table), computed here at the figures' settings where no figure of
    /// the run did.
    pub evidence: &'a EvidenceStore,
    /// The variants this context judges: every variant, or the one a
    /// reading on its attractor re-reads ([`Context::on_attractor`]).
    pub(super) judged: Vec<Variant>,
    /// Where `initial` comes from, for the reasons: `None` for the stated
    /// initial condition, else a description of the attractor point.
    pub(super) start: Option<String>,
    equilibria: OnceLock<Result<Vec<VariantEquilibria>, String>>,
    long_runs: [OnceLock<Trajectory<4>>; 4],
    classified: [OnceLock<Result<CertifiedOrbit<4>, String>>; 4],
    other_starts: OnceLock<Result<Vec<Vec<LyapunovOutcome<4>>>, String>>,
    newton: [OnceLock<Result<Vec<FoundEquilibrium<4>>, AnalysisError>>; 4],
    table1_attractors: OnceLock<Result<Vec<analysis::CertifiedClass>, String>>,
}

impl std::fmt::Debug for Context<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Context")
            .field("params", &self.params)
            .field("quality", &self.quality)
            .finish()
    }
}

impl<'a> Context<'a> {
    /// A context with an empty cache.
    pub fn new(
        inputs: Inputs,
        ledger: &'a Ledger,
        quality: Quality,
        progress: &'a Progress,
        cancel: &'a AtomicBool,
        evidence: &'a EvidenceStore,
    ) -> Self {
        Self {
            params: inputs.params,
            initial: inputs.initial,
            ledger,
            quality,
            progress,
            cancel,
            evidence,
            judged: Variant::ALL.to_vec(),
            start: None,
            equilibria: OnceLock::new(),
            long_runs: Default::default(),
            classified: Default::default(),
            other_starts: OnceLock::new(),
            newton: Default::default(),
            table1_attractors: OnceLock::new(),
        }
    }

    /// [`FigureError::Cancelled`] after Ctrl-C.
    ///
    /// # Errors
    /// As described.
    pub fn check_cancelled(&self) -> Result<(), FigureError> {
        if self.cancel.load(Ordering::Relaxed) {
            Err(FigureError::Cancelled)
        } else {
            Ok(())
        }
    }

    /// The variants this context judges ([`Variant::ALL`] but in a
    /// reading on an attractor): the evaluators give a finding for each.
    pub fn variants(&self) -> &[Variant] {
        &self.judged
    }

    /// The parameters and the initial condition together.
    pub fn inputs(&self) -> Inputs {
        Inputs {
            params: self.params,
            initial: self.initial,
        }
    }

    /// The equilibrium table of every variant (as in `tables/`).
    ///
    /// # Errors
    /// As [`equilibria_table`], as text.
    pub fn equilibria(&self) -> Result<&[VariantEquilibria], FigureError> {
        self.cached(&self.equilibria, "equilibrium table", || {
            equilibria_table(&self.params)
        })
        .map(Vec::as_slice)
    }

    /// The equilibria of one variant.
    ///
    /// # Errors
    /// As [`Context::equilibria`].
    pub fn equilibria_of(&self, v: Variant) -> Result<&VariantEquilibria, FigureError> {
        Ok(self
            .equilibria()?
            .iter()
            .find(|e| e.variant == v)
            .expect("every variant is tabulated"))
    }

    /// The equilibria of the unforced system of `v` that the generic
    /// finder locates by Newton from a grid in `[-3, 3]⁴`.
    ///
    /// # Errors
    /// The finder's.
    pub fn newton_equilibria(&self, v: Variant) -> Result<&[FoundEquilibrium<4>], FigureError> {
        let found = self.newton[Self::slot(v)].get_or_init(|| {
            find_equilibria(
                &FuelSlosh::new(&self.params.unforced(), v),
                &EquilibriumOptions::in_box([-3.0; 4], [3.0; 4]),
            )
        });
        match found {
            Ok(f) => Ok(f),
            Err(e) => Err(e.clone().into()),
        }
    }

    /// Length of the long run from the stated initial condition
    /// ([`settings::audit::long_run_time`]).
    pub fn long_run_time(&self) -> f64 {
        settings::audit::long_run_time(self.quality)
    }

    /// RK4 from the stated initial condition to [`Context::long_run_time`],
    /// sampled every 0.05, with the model's escape radius.
    pub fn long_run(&self, v: Variant) -> &Trajectory<4> {
        self.long_runs[Self::slot(v)].get_or_init(|| {
            let sys = FuelSlosh::new(&self.params, v);
            let opts = Rk4Options {
                dt: settings::audit::DT,
                duration: self.long_run_time(),
                sample_dt: 5.0 * settings::audit::DT,
                escape: EscapeBound::new(ESCAPE_RADIUS),
            };
            rk4(&sys, 0.0, self.initial.to_array(), &opts).expect("valid fixed options")
        })
    }

    pub(super) fn slot(v: Variant) -> usize {
        Variant::ALL
            .iter()
            .position(|&w| w == v)
            .expect("known variant")
    }

    /// Figure 8's settings at the audit's quality (the audit judges the
    /// figure's own data).
    pub fn bifurcation_settings(&self) -> settings::fig8::Settings {
        settings::fig8::settings(self.quality)
    }

    /// Figure 8's classified sweeps of one variant: those the figure
    /// computed in this run, else computed here with the figure's settings.
    ///
    /// # Errors
    /// Cancellation, or an invalid swept value.
    pub fn bifurcation(&self, v: Variant) -> Result<&[Panel], FigureError> {
        self.evidence
            .diagrams
            .of(v)
            .or(|| {
                diagrams::compute(
                    self.params,
                    self.initial.to_array(),
                    v,
                    self.bifurcation_settings(),
                    self.progress,
                    self.cancel,
                )
            })
            .map(Vec::as_slice)
    }

    /// The continued periodic-orbit branches of one variant (the
    /// `branches` figure's and the `bifurcations` table's): those of this
    /// run, else computed here with their function and settings.
    ///
    /// # Errors
    /// Cancellation, or an invalid swept value.
    pub fn branches(&self, v: Variant) -> Result<&VariantBranches, FigureError> {
        self.evidence.branches.of(v).or(|| {
            let diagrams = self.bifurcation(v)?;
            branches::compute(
                self.params,
                self.initial.to_array(),
                v,
                &settings::branches::settings(self.quality),
                diagrams,
                self.cancel,
            )
        })
    }

    /// Every located bifurcation point of every judged variant on the
    /// discretisation ladder (the `bifurcations` table's), else computed
    /// here from the branches.
    ///
    /// # Errors
    /// Cancellation, or an invalid swept value.
    pub fn bifurcation_ladders(&self) -> Result<&[PointLadder], FigureError> {
        self.evidence
            .point_ladders
            .or(|| {
                let variants = (self.judged.iter())
                    .map(|&v| self.branches(v).cloned())
                    .collect::<Result<Vec<_>, _>>()?;
                let ctl = analysis::Control {
                    cancel: Some(self.cancel),
                    on_progress: None,
                };
                point_ladders::ladders(
                    self.params,
                    &variants,
                    &settings::branches::settings(self.quality),
                    &ctl,
                )
            })
            .map(Vec::as_slice)
    }

    /// A result computed once (the error kept as text, so the cache can be
    /// shared); after Ctrl-C any error reads as [`FigureError::Cancelled`].
    fn cached<'s, T>(
        &self,
        cell: &'s OnceLock<Result<T, String>>,
        what: &str,
        f: impl FnOnce() -> Result<T, FigureError>,
    ) -> Result<&'s T, FigureError> {
        match cell.get_or_init(|| f().map_err(|e| e.to_string())) {
            Ok(x) => Ok(x),
            Err(_) if self.cancel.load(Ordering::Relaxed) => Err(FigureError::Cancelled),
            Err(e) => Err(FigureError::Audit {
                what: what.into(),
                message: e.clone(),
            }),
        }
    }

    fn control<'s>(&'s self, tick: &'s (dyn Fn() + Sync)) -> Control<'s> {
        Control {
            cancel: Some(self.cancel),
            on_progress: Some(tick),
        }
    }

    /// Lyapunov settings of the audit's spectra at Table 1: those of the
    /// Lyapunov table ([`settings::lyapunov`]), so the audit's numbers
    /// are the table's.
    pub fn spectrum_options(&self) -> LyapunovOptions {
        settings::lyapunov(self.quality)
    }

    /// The forced and extended spectra of every variant at
    /// [`Context::spectrum_options`]: the Lyapunov table's of this run, else
    /// computed here with the table's settings.
    ///
    /// # Errors
    /// Cancellation, or an analysis error.
    pub fn spectra(&self) -> Result<&[VariantSpectra], FigureError> {
        let n = 2 * self.judged.len() as u64;
        let x0 = self.initial.to_array();
        self.evidence
            .spectra
            .or(|| {
                self.progress.run(n, "audit: spectra", self.cancel, |ctl| {
                    spectra::compute_for(
                        &self.params,
                        x0,
                        &self.judged,
                        &self.spectrum_options(),
                        ctl,
                    )
                })
            })
            .map(Vec::as_slice)
    }

    /// The convergence ladders of every variant: the convergence table's
    /// of this run, else computed here with its settings.
    ///
    /// # Errors
    /// Cancellation, or an analysis error.
    pub fn convergence(&self) -> Result<&[VariantConvergence], FigureError> {
        let x0 = self.initial.to_array();
        self.evidence
            .convergence
            .or(|| {
                convergence::compute_at(
                    &self.params,
                    x0,
                    &self.judged,
                    self.quality,
                    self.progress,
                    "audit: convergence",
                    self.cancel,
                )
            })
            .map(Vec::as_slice)
    }

    /// The basin maps of the printed equations: the basin artifact's of
    /// this run, else computed here with its settings.
    ///
    /// # Errors
    /// Cancellation, or an analysis error.
    pub fn basins(&self) -> Result<&BasinData, FigureError> {
        self.evidence.basin_maps.or(|| {
            basin_maps::compute(
                &self.inputs(),
                &settings::basins(self.quality),
                &Control {
                    cancel: Some(self.cancel),
                    on_progress: None,
                },
            )
        })
    }

    /// The certified class of each attractor of the printed equations'
    /// Table 1 basin map ([`Context::basins`]), from its last section point
    /// at the global-stability certification's windows
    /// ([`stability::certify_options`]).
    ///
    /// # Errors
    /// Those of the basin maps; a certification error.
    pub fn table1_attractors(&self) -> Result<&[analysis::CertifiedClass], FigureError> {
        let map = &self.basins()?.table1;
        self.cached(&self.table1_attractors, "Table 1 attractors", || {
            let sys = FuelSlosh::new(&self.params, Variant::Printed);
            map.attractors
                .iter()
                .filter_map(|a| a.sample.last())
                .map(|x| {
                    Ok(
                        analysis::certified_orbit(&sys, 0.0, *x, &stability::certify_options())?
                            .class,
                    )
                })
                .collect()
        })
        .map(Vec::as_slice)
    }

    /// The attractors of `v` continued in F with their basin shares (the
    /// `stability` artifact's, computed here with its settings when no
    /// figure of the run did).
    ///
    /// # Errors
    /// Cancellation, or an analysis error.
    pub fn stability(&self, v: Variant) -> Result<&Continued, FigureError> {
        self.evidence.stability.of(v).or(|| {
            let ctl = Control {
                cancel: Some(self.cancel),
                on_progress: None,
            };
            let s = settings::stability::settings(self.quality, v);
            stability::compute_with(&self.inputs(), v, &s, &ctl, &|| {})
        })
    }

    /// The tangency of `v`'s saddle manifolds (the `stability` artifact's).
    ///
    /// # Errors
    /// Cancellation, or an analysis error.
    pub fn tangency(&self, v: Variant) -> Result<&Located, FigureError> {
        self.evidence.tangency.of(v).or(|| {
            let ctl = Control {
                cancel: Some(self.cancel),
                on_progress: None,
            };
            tangency::compute_or_reason(&self.params, v, self.quality, &ctl)
        })
    }

    /// The spectra of one variant.
    ///
    /// # Errors
    /// As [`Context::spectra`].
    pub fn spectra_of(&self, v: Variant) -> Result<&VariantSpectra, FigureError> {
        self.spectra()?
            .iter()
            .find(|s| s.variant == v)
            .ok_or_else(|| not_judged(v))
    }

    /// Options of [`Context::classified`]
    /// ([`settings::audit::classified_run`]).
    pub fn classify_options(&self) -> ClassifyOptions {
        settings::audit::classified_run(self.quality)
    }

    /// The long run from the stated initial condition at the parameters,
    /// certified on its recording window (λ1, the 0-1 test, Newton on the
    /// section, the curve test): the evidence of every claim about the
    /// attractor at Table 1.
    ///
    /// # Errors
    /// An invalid option (as text).
    pub fn classified(&self, v: Variant) -> Result<&CertifiedOrbit<4>, FigureError> {
        self.cached(
            &self.classified[Self::slot(v)],
            "classified long run",
            || {
                let certify = CertifyOptions {
                    classify: self.classify_options(),
                    ..CertifyOptions::default()
                };
                Ok(certified_orbit(
                    &FuelSlosh::new(&self.params, v),
                    0.0,
                    self.initial.to_array(),
                    &certify,
                )?)
            },
        )
    }

    /// Figure 7's settings at the audit's quality: values per panel and
    /// Lyapunov options.
    pub fn sweep_settings(&self) -> (usize, LyapunovOptions) {
        settings::fig7::sweeps(self.quality)
    }

    /// Figure 7's sweeps of one variant: those the figure computed in this
    /// run, else computed here with the figure's settings.
    ///
    /// # Errors
    /// Cancellation, or an invalid swept value.
    pub fn lyapunov_sweeps(&self, v: Variant) -> Result<&[PanelResult], FigureError> {
        let (n, opts) = self.sweep_settings();
        let x0 = self.initial.to_array();
        let label = format!("audit: fig7 {}", v.name());
        self.evidence
            .sweeps
            .of(v)
            .or(|| {
                let len = (sweeps::PANELS.len() * n) as u64;
                self.progress.run(len, &label, self.cancel, |ctl| {
                    sweeps::compute(&self.params, x0, v, n, &opts, ctl)
                })
            })
            .map(Vec::as_slice)
    }

    /// Figure 7's spot values on the convergence ladder, every variant:
    /// those the `fig7_convergence` table computed in this run, else
    /// computed here with its settings.
    ///
    /// # Errors
    /// Cancellation, or an invalid swept value.
    pub fn fig7_ladder(&self) -> Result<&[Spot], FigureError> {
        let s = settings::fig7::ladder(self.quality);
        let n = (self.judged.len() * sweeps::PANELS.len() * SPOTS) as u64;
        let x0 = self.initial.to_array();
        self.evidence
            .spots
            .or(|| {
                self.progress
                    .run(n, "audit: fig7 ladder", self.cancel, |ctl| {
                        spots::compute(&self.params, x0, &self.judged, &s, ctl)
                    })
            })
            .map(Vec::as_slice)
    }

    /// The two-parameter planes of `v` ([`crate::compute::planes`], at the
    /// figure's settings for the audit's quality): the run's, or computed
    /// here with the same function and settings.
    ///
    /// # Errors
    /// As [`planes::compute`].
    pub fn planes(&self, v: Variant) -> Result<&[PlaneData], FigureError> {
        self.evidence
            .planes
            .of(v)
            .or(|| {
                let s = settings::planes::settings(self.quality);
                planes::compute(&self.inputs(), v, &s, self.progress, self.cancel)
            })
            .map(Vec::as_slice)
    }

    /// Initial conditions besides the stated one, for chaos verdicts that
    /// must not rest on one start: the Fig. 6 condition (from the ledger),
    /// the mirror image of the stated one (the model is odd-symmetric),
    /// and a larger pitch start `(0.5, 0, −0.1, 0)`.
    ///
    /// # Errors
    /// [`FigureError::Ledger`] if the Fig. 6 condition is missing.
    pub fn other_initial_conditions(&self) -> Result<Vec<[f64; 4]>, FigureError> {
        let (fig6, _) = self.ledger.vector::<4>("ic.fig6_vs_stated")?;
        let x0 = self.initial.to_array();
        Ok(vec![fig6, x0.map(|c| -c), [0.5, 0.0, -0.1, 0.0]])
    }

    /// The forced spectrum of one variant from each of
    /// [`Context::other_initial_conditions`], at
    /// [`Context::spectrum_options`].
    ///
    /// # Errors
    /// Cancellation, a missing ledger entry, or an analysis error.
    pub fn spectra_from_other_starts(
        &self,
        v: Variant,
    ) -> Result<&[LyapunovOutcome<4>], FigureError> {
        let starts = self.other_initial_conditions()?;
        let all = self.cached(
            &self.other_starts,
            "spectra from other initial conditions",
            || {
                let n = starts.len();
                let jobs: Vec<(Variant, [f64; 4])> = self
                    .judged
                    .iter()
                    .flat_map(|&v| starts.iter().map(move |&x0| (v, x0)))
                    .collect();
                let bar = self.progress.bar(jobs.len() as u64, "audit: other starts");
                let tick = || bar.inc(1);
                let opts = self.spectrum_options();
                let runs = sweep(
                    &jobs,
                    |_, (v, x0)| {
                        lyapunov_spectrum(&FuelSlosh::new(&self.params, v), 0.0, x0, &opts)
                    },
                    &self.control(&tick),
                )
                .map_err(|_| FigureError::Cancelled)?;
                bar.finish_and_clear();
                let runs: Vec<LyapunovOutcome<4>> = runs.into_iter().collect::<Result<_, _>>()?;
                Ok(runs.chunks(n).map(<[_]>::to_vec).collect())
            },
        )?;
        let i = self
            .judged
            .iter()
            .position(|&w| w == v)
            .ok_or_else(|| not_judged(v))?;
        Ok(&all[i])
    }
}

/// The error of asking a context for a variant it does not judge.
pub(super) fn not_judged(v: Variant) -> FigureError {
    FigureError::Audit {
        what: "variant".into(),
        message: format!("{} is not judged by this reading", v.name()),
    }
}
