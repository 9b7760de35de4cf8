//! Every artifact's settings per [`Quality`], in one place: figure modules,
//! tables and the audit read their resolutions here, never from each
//! other.

use analysis::{ClassRule, EscapeBound, InitialBasis, LyapunovOptions, TangentIntegrator};
use model::ESCAPE_RADIUS;

/// Resolution of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Quality {
    /// Low resolution, seconds in total; used by tests.
    Quick,
    /// The resolution the committed figures are made at.
    Publication,
}

impl Quality {
    /// Lower-case name, as in captions, tables and the manifest.
    pub fn name(self) -> &'static str {
        match self {
            Quality::Quick => "quick",
            Quality::Publication => "publication",
        }
    }
}

/// The Lyapunov settings of the Lyapunov table (id `lyapunov`), of
/// Figure 6's λ1 and of the audit's spectra, at a quality.
///
/// Both: RK4 `h = 0.01`, re-orthonormalisation every `Δt = 0.1`, 10
/// batches, random orthonormal initial basis (seed 1), escape at
/// `|x| > ESCAPE_RADIUS`. Quick: transient 200, averaging 2000 time units.
/// Publication: transient 1000, averaging 50 000.
pub fn lyapunov(quality: Quality) -> LyapunovOptions {
    let (transient, averaging) = match quality {
        Quality::Quick => (200.0, 2000.0),
        Quality::Publication => (1000.0, 50_000.0),
    };
    LyapunovOptions {
        dt: 0.01,
        reorth_interval: 0.1,
        transient,
        averaging,
        k: None,
        basis: InitialBasis::Random { seed: 1 },
        batches: 10,
        history_points: 100,
        escape: EscapeBound::new(ESCAPE_RADIUS),
        integrator: TangentIntegrator::Rk4,
        target: None,
    }
}

/// The settings of the convergence table: the Lyapunov table's options
/// (every rung uses them, only the integrator changes) and the ladder.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceSettings {
    /// The Lyapunov table's options (rung 0 is its setting).
    pub lyapunov: LyapunovOptions,
    /// The ladder and the rule's factor.
    pub ladder: analysis::ConvergenceOptions,
}

/// The convergence table (id `convergence`): the Lyapunov table's options
/// on every rung, and the default ladder from its step: RK4 at `h`, `h/2`,
/// `h/4`, DOPRI5 at `rtol = 1e-8, 1e-10, 1e-12` (`atol = rtol / 100`),
/// agreement within 3 combined σ. The same at both qualities but for the
/// Lyapunov windows.
pub fn convergence(quality: Quality) -> ConvergenceSettings {
    let lyapunov = lyapunov(quality);
    ConvergenceSettings {
        ladder: analysis::ConvergenceOptions {
            h: lyapunov.dt,
            ..Default::default()
        },
        lyapunov,
    }
}

/// Figure 4, time series.
pub mod fig4 {
    use super::Quality;

    /// Integration step (s).
    pub const DT: f64 = 0.01;

    /// `(t_end, keep every k-th step)` for a quality.
    pub fn horizon(quality: Quality) -> (f64, usize) {
        match quality {
            Quality::Quick => (60.0, 10),
            Quality::Publication => (300.0, 5),
        }
    }
}

/// Figure 5, phase portraits.
pub mod fig5 {
    use super::Quality;

    /// Integration step (s).
    pub const DT: f64 = 0.01;

    /// `(transient, recorded time, plot every k-th step)` for a quality.
    pub fn horizon(quality: Quality) -> (f64, f64, usize) {
        match quality {
            Quality::Quick => (50.0, 100.0, 5),
            Quality::Publication => (200.0, 300.0, 5),
        }
    }
}

/// Figure 6, sensitivity to initial conditions (its λ1 uses
/// [`lyapunov`](crate::settings::lyapunov())).
pub mod fig6 {
    use super::Quality;

    /// Integration step (s).
    pub const DT: f64 = 0.01;

    /// `(t_end, keep every k-th step)` for a quality.
    pub fn horizon(quality: Quality) -> (f64, usize) {
        match quality {
            Quality::Quick => (150.0, 10),
            Quality::Publication => (250.0, 5),
        }
    }
}

/// Figure 7, Lyapunov spectrum versus parameters.
pub mod fig7 {
    use analysis::LyapunovOptions;

    use super::Quality;

    /// Values per panel and the Lyapunov options at a quality.
    ///
    /// Publication: 201 values per panel, transient 500, averaging 2000 time
    /// units (σ of λ1 about 0.003 on the chaotic attractor; the audit judges
    /// these values for all four variants, and 5000 would put the paper's
    /// figures, tables and audit above their 60 s budget). Quick: 21 values,
    /// transient 50, averaging 300. Both: RK4
    /// `h = 0.01`, `Δt = 0.1`, 10 batches, random initial basis (seed 1),
    /// escape at `|x| > ESCAPE_RADIUS` (as [`super::lyapunov`]), no history.
    pub fn sweeps(quality: Quality) -> (usize, LyapunovOptions) {
        let base = super::lyapunov(quality);
        let (n, transient, averaging) = match quality {
            Quality::Quick => (21, 50.0, 300.0),
            Quality::Publication => (201, 500.0, 2000.0),
        };
        (
            n,
            LyapunovOptions {
                transient,
                averaging,
                history_points: 0,
                ..base
            },
        )
    }

    /// The settings of Figure 7's spots on the convergence ladder (id
    /// `fig7_convergence`): Figure 7's values per panel and options, and
    /// the ladder of the convergence table.
    #[derive(Debug, Clone, PartialEq)]
    pub struct Ladder {
        /// Figure 7's values per panel (the spots are points of its grid).
        pub values: usize,
        /// The ladder, with Figure 7's Lyapunov options as rung 0.
        pub ladder: super::ConvergenceSettings,
    }

    /// [`Ladder`] at a quality: Figure 7's sweeps ([`sweeps`]) on the
    /// convergence table's ladder ([`super::convergence`]).
    pub fn ladder(quality: Quality) -> Ladder {
        let (values, lyapunov) = sweeps(quality);
        let mut ladder = super::convergence(quality);
        ladder.lyapunov = lyapunov;
        Ladder { values, ladder }
    }
}

/// The rule that classifies an attractor from one run (Figure 8's values,
/// the audit's runs): [`ClassRule::default`] — `tol = max(3σ, 10/T)`,
/// `K* = 0.5`.
pub fn class_rule() -> ClassRule {
    ClassRule::default()
}

/// Figure 8, orbit (bifurcation) diagrams.
pub mod fig8 {
    use analysis::{ClassifyOptions, EscapeBound, OrbitOptions};
    use model::ESCAPE_RADIUS;

    use super::Quality;

    /// Time before the recording window during which the tangent vector of
    /// λ1 aligns (taken from the end of the transient).
    pub const ALIGN: f64 = 50.0;

    /// Samples of θ per forcing period read by the 0-1 test: a regular
    /// sampling keeps a periodic orbit periodic, and 4 per period gives the
    /// 300 s window ~200 samples (one per period gives 52, too few: the
    /// Table 1 torus of `double-well-eq2` then reads K = 0.85).
    pub const SAMPLES_PER_PERIOD: u64 = 4;

    /// The classified orbit run of one value with the transient
    /// `transient` (fresh or continued) and the recording window of `s`:
    /// maxima of θ, the section, λ1 and K over the window, the class by
    /// [`super::class_rule`].
    pub fn classify(s: &Settings) -> ClassifyOptions {
        ClassifyOptions {
            orbit: OrbitOptions {
                component: 0,
                dt: DT,
                transient: s.transient,
                record: s.record,
                escape: EscapeBound::new(ESCAPE_RADIUS),
                ..Default::default()
            },
            align: ALIGN,
            samples_per_period: SAMPLES_PER_PERIOD,
            rule: super::class_rule(),
            // nothing downstream reads the section points, and a sweep at a
            // high forcing frequency would hold one per period of every value
            keep_section: false,
            ..Default::default()
        }
    }

    /// Largest RK4 step; the step used is `T/⌈T/DT⌉` for the forcing
    /// period T. The audit's own orbits use it too.
    pub const DT: f64 = 0.01;

    /// Resolution of one set of orbit diagrams.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Settings {
        /// Parameter values per panel.
        pub values: usize,
        /// Transient of a value started from the initial condition (s).
        pub transient: f64,
        /// Transient of a value continued from the previous value's end
        /// state.
        pub continued_transient: f64,
        /// Recording window (s).
        pub record: f64,
    }

    /// Figure 8's settings at a quality.
    pub fn settings(quality: Quality) -> Settings {
        match quality {
            Quality::Quick => Settings {
                values: 80,
                ..windows(quality)
            },
            // 500 values: every value also carries λ1 and the 0-1 test, and
            // the audit judges these sweeps for all four variants within
            // the 60 s budget
            Quality::Publication => Settings {
                values: 500,
                ..windows(quality)
            },
        }
    }

    /// The transient and recording windows of a quality (Figure 8 and the
    /// audit share them); `values` is 0 here.
    fn windows(quality: Quality) -> Settings {
        match quality {
            Quality::Quick => Settings {
                values: 0,
                transient: 300.0,
                continued_transient: 100.0,
                record: 100.0,
            },
            Quality::Publication => Settings {
                values: 0,
                transient: 1000.0,
                continued_transient: 200.0,
                record: 300.0,
            },
        }
    }
}

/// The audit's own runs (it judges the figures' data otherwise: Figure 7,
/// Figure 8 and the Lyapunov table at their own settings).
pub mod audit {
    use super::Quality;

    /// Step of the audit's own integrations.
    pub const DT: f64 = 0.01;

    /// Length of the long run from the stated initial condition.
    pub fn long_run_time(quality: Quality) -> f64 {
        match quality {
            Quality::Quick => 400.0,
            Quality::Publication => 3000.0,
        }
    }

    /// Transient of the classified long run (s).
    pub const CLASSIFIED_TRANSIENT: f64 = 1000.0;

    /// The classified long run from the stated initial condition: Figure
    /// 8's classification (λ1 from one tangent vector, the 0-1 test, the
    /// section period, [`super::class_rule`]) on a recording window of
    /// [`long_run_time`] after a transient of [`CLASSIFIED_TRANSIENT`].
    pub fn classified_run(quality: Quality) -> analysis::ClassifyOptions {
        let windows = super::fig8::Settings {
            values: 0,
            transient: CLASSIFIED_TRANSIENT,
            continued_transient: 0.0,
            record: long_run_time(quality),
        };
        super::fig8::classify(&windows)
    }
}

/// Settings of the basin maps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasinSettings {
    /// Points per axis of the Table 1 map.
    pub n: usize,
    /// Points per axis of each erosion map.
    pub erosion_n: usize,
    /// Forcing amplitudes of the erosion curve, evenly from 0 to this.
    pub f_max: f64,
    /// Number of amplitudes (the figure's safe-basin panels are among them).
    pub f_count: usize,
    /// The basin options (printed reading).
    pub options: analysis::BasinOptions,
    /// Points per axis of the double-well map at Table 1 (0: not mapped).
    pub double_well_n: usize,
    /// Its basin options (feature matching on).
    pub double_well_options: analysis::BasinOptions,
}

/// The basin maps (id `basins`): the printed equations' Table 1 map and
/// the erosion curve's maps on the (θ0, q0) slice, and the two-well
/// (`double-well`) map at Table 1, each with [`basin_options`] of its
/// variant. Publication: 100 × 100 at Table 1, 21 amplitudes F = 0, 0.05,
/// …, 1 on 50 × 50, the double well on 40 × 40 (its chaotic points run
/// every period: about 7 ms each). Quick: 20 × 20, six amplitudes on
/// 12 × 12, the double well on 8 × 8.
pub fn basins(quality: Quality) -> BasinSettings {
    let (n, erosion_n, f_count, double_well_n) = match quality {
        Quality::Quick => (20, 12, 6, 8),
        Quality::Publication => (100, 50, 21, 40),
    };
    BasinSettings {
        n,
        erosion_n,
        f_max: 1.0,
        f_count,
        options: basin_options(model::Variant::Printed),
        double_well_n,
        double_well_options: basin_options(model::Variant::DoubleWell),
    }
}

/// The feature tolerance of the two-well readings' basins (state units:
/// rad, rad/s).
///
/// The features are the means and standard deviations of θ, q, φ, ψ over
/// a point's last 200 section points (`record_periods`). At Table 1 the
/// two-well attractor is chaotic and its section points are strongly
/// correlated from period to period through the lightly damped slosh
/// mode (cs = 0.05: decay time 2/cs = 40, seven forcing periods), so
/// 200-point samples of the one attractor scatter widely: a first run with
/// tolerance 0.25 (three standard errors of independent points) split the
/// 40 × 40 map's single bounded, never-escaping chaotic set into 54
/// "attractors", whose features spread over 0.8 in the mean of θ and 2.6
/// in the standard deviation of ψ. The scale of those features is the
/// system's: ψ = φ̇ oscillates at ωs = 1.8 with |φ| up to ≈ 1.7, so
/// ωs·|φ| ≈ 3. A tolerance of 3 groups the samples of the chaotic set;
/// it cannot tell apart two chaotic sets whose statistics differ by less
/// (the limit stated in [`analysis::basins`](mod@analysis::basins)), while
/// periodic orbits, which revisit their cells, are still matched by cells.
pub const TWO_WELL_FEATURE_TOLERANCE: f64 = 3.0;

/// The basin options of a variant's maps (the `basins` artifact and
/// `cargo xtask basins`). Every variant: occupancy cells of side 0.05, 4²
/// discovery seeds run 600 periods, refined up to three times (7², 13²,
/// 25²) while every seed escapes, capture after 30 periods in an
/// attractor's cells; escape at `|x| > ESCAPE_RADIUS`. The refinement is
/// for the erosion curve: from F ≈ 0.5 the printed safe basin is a few
/// percent of the slice, the 4² seeds all escape, and each of its points
/// ran 600 periods to be merged late (200 × 200 at 40 amplitudes: 12.8 →
/// 8.2 s of CPU on 50 × 50, the same labels).
///
/// * `printed`, `hardening` (periodic attractors, matched by cells): the
///   last 200 discovery periods define an attractor, at most 600 periods
///   per point, no feature matching.
/// * `double-well`, `double-well-eq2` (a chaotic attractor of
///   Kaplan–Yorke dimension ≈ 3.5 that does not revisit its cells):
///   feature matching with [`TWO_WELL_FEATURE_TOLERANCE`] on the last 200
///   section points; a point not captured by cells runs 300 periods (100
///   periods of transient before its 200-period tail), which bounds the
///   cost of the points that features match (every one runs to the end).
pub fn basin_options(variant: model::Variant) -> analysis::BasinOptions {
    let cells = analysis::BasinOptions {
        escape: EscapeBound::new(ESCAPE_RADIUS),
        cell: 0.05,
        seeds_per_axis: 4,
        discovery_rounds: 3,
        discovery_periods: 600,
        record_periods: 200,
        capture: 30,
        max_periods: 600,
        ..Default::default()
    };
    match variant {
        model::Variant::Printed | model::Variant::Hardening => cells,
        model::Variant::DoubleWell | model::Variant::DoubleWellEq2 => analysis::BasinOptions {
            max_periods: 300,
            features: Some(analysis::FeatureMatching {
                tolerance: TWO_WELL_FEATURE_TOLERANCE,
            }),
            ..cells
        },
    }
}

pub mod curves;
pub mod stability;

/// The continued branches over Figure 8 (id `branches`) and the table of
/// their bifurcation points (id `bifurcations`).
pub mod branches {
    use super::Quality;

    /// Resolution of the continuation of one variant's branches.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Settings {
        /// The orbit diagrams the branches are drawn over, and whose grid
        /// the seeds are taken on (Figure 8's own settings).
        pub diagram: super::fig8::Settings,
        /// The longest period a cascade is followed to.
        pub max_period: usize,
        /// Initial arclength step.
        pub ds: f64,
        /// Largest arclength step.
        pub ds_max: f64,
        /// Continuation steps per branch and direction.
        pub max_steps: usize,
        /// Newton / corrector residual tolerance `|P^k(x) − x|₂`.
        pub residual_tol: f64,
        /// Vertical bins per value of the drawn orbit-diagram cloud (its
        /// points merged into runs of occupied bins, which keeps the SVG
        /// small).
        pub cloud_bins: usize,
        /// The most periodic windows of Figure 8 (any period; period 1
        /// first, then the others, widest first) continued per panel,
        /// besides those already on a branch.
        pub max_window_seeds: usize,
    }

    /// Largest RK4 step of the period map (Figure 8's).
    pub const DT: f64 = super::fig8::DT;

    /// The settings at a quality. Both: the map on Figure 8's step grid,
    /// `ds = 0.01`, residual `1e-9`. Quick: cascades to period 4, 150
    /// steps, `ds_max = 0.05`, 2 window seeds, Figure 8's quick diagrams.
    /// Publication: cascades to period 64, 600 steps, `ds_max = 0.02`, 8
    /// window seeds, Figure 8's publication diagrams.
    pub fn settings(quality: Quality) -> Settings {
        let diagram = super::fig8::settings(quality);
        match quality {
            Quality::Quick => Settings {
                diagram,
                max_period: 4,
                ds: 0.01,
                ds_max: 0.05,
                max_steps: 150,
                residual_tol: 1e-9,
                cloud_bins: 150,
                max_window_seeds: 2,
            },
            Quality::Publication => Settings {
                diagram,
                max_period: 64,
                ds: 0.01,
                ds_max: 0.02,
                max_steps: 600,
                residual_tol: 1e-9,
                cloud_bins: 300,
                max_window_seeds: 8,
            },
        }
    }
}

/// The two-parameter planes (id `planes`): λ1 ± σ, class and period, escape
/// time on a grid of two parameters, by [`analysis::Plane::for_each`] with
/// Figure 8's classification ([`fig8::classify`]: the same step,
/// alignment, 0-1 sampling and [`class_rule`]) on shorter windows.
pub mod planes {
    use analysis::{CertifyOptions, ClassifyOptions, WindowUnit};

    use super::Quality;

    /// Resolution of the planes.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Settings {
        /// Values along x.
        pub nx: usize,
        /// Values along y.
        pub ny: usize,
        /// Transient (s), rounded up to whole forcing periods; or whole
        /// forcing periods if `windows` is [`WindowUnit::Periods`].
        pub transient: f64,
        /// Recording window (s), rounded up to whole forcing periods: λ1,
        /// its batches, the section and the 0-1 samples; or whole forcing
        /// periods.
        pub record: f64,
        /// The unit of `transient` and `record`.
        pub windows: WindowUnit,
        /// Largest RK4 step: `h = T/⌈T/dt⌉` (Figure 8's [`super::fig8::DT`]).
        pub dt: f64,
        /// The longest window of a point whose class is undecided
        /// ([`CertifyOptions::max_record`]; the unit of `record`).
        pub max_record: Option<f64>,
    }

    /// The audit's planes at half the step (the rung of `fig7.robust` on
    /// the convergence ladder) are computed on every `RUNG_STRIDE`-th
    /// value of each axis, a quarter of the points, each of which is a
    /// point of the reported planes: the rung reads the reported planes
    /// with those points recomputed. On every point the four variants'
    /// planes at h/2 took about 40 s of the publication run's 82 s audit
    /// (2026-12-25); a quarter of them samples how the class moves with
    /// the step, point by point against the same point at h.
    pub const RUNG_STRIDE: usize = 2;

    /// The planes' settings at a quality.
    ///
    /// Publication: 80 × 80 points per plane, transient 300 s, window
    /// 300 s: the four planes of the default variants take about 30 s on
    /// the project's shared 2-core machine, and the audit's planes of the
    /// two other variants about as much again, inside the 2 minutes the
    /// planes may add to a publication run (96 × 96 took 43 s for the
    /// four). `cargo xtask plane` makes a finer one. Quick: 6 × 6,
    /// transient 40 s, window 60 s. One window per point (`max_record`
    /// `None`): growing windows certify more points (on the 80 × 80
    /// double-well (F, ω) plane, 150 s growing to 600 s leaves 225 of 6400
    /// undecided against 861 on one 300 s window, for a third more time),
    /// but the audit's sixteen planes would then take CI past its budget;
    /// `cargo xtask plane --max-record` grows them.
    pub fn settings(quality: Quality) -> Settings {
        match quality {
            Quality::Quick => Settings {
                nx: 6,
                ny: 6,
                transient: 40.0,
                record: 60.0,
                windows: WindowUnit::Time,
                dt: super::fig8::DT,
                max_record: None,
            },
            Quality::Publication => Settings {
                nx: 80,
                ny: 80,
                transient: 300.0,
                record: 300.0,
                windows: WindowUnit::Time,
                dt: super::fig8::DT,
                max_record: None,
            },
        }
    }

    /// The certification of one point: [`classify`]'s run, the default
    /// certificates, and `max_record`.
    pub fn certify(s: &Settings) -> CertifyOptions {
        CertifyOptions {
            classify: classify(s),
            max_record: s.max_record,
            ..CertifyOptions::default()
        }
    }

    /// The classification of one point: Figure 8's with these windows (no
    /// section points kept).
    pub fn classify(s: &Settings) -> ClassifyOptions {
        let mut o = super::fig8::classify(&super::fig8::Settings {
            values: 0,
            transient: s.transient,
            continued_transient: 0.0,
            record: s.record,
        });
        o.orbit.windows = s.windows;
        o.orbit.dt = s.dt;
        o
    }
}
