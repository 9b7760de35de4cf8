//! The class of an attractor from one run: escaped, periodic (period n),
//! quasi-periodic, chaotic, or undecided, with the evidence behind it.
//!
//! A period label alone ([`OrbitLabel`](crate::OrbitLabel)) cannot tell chaos from a torus, a
//! slowly contracting periodic orbit or a period longer than the longest
//! one looked for. [`classified_orbit`] adds two independent indicators
//! measured on the *same* window as the maxima and the section: the
//! largest Lyapunov exponent λ1 (one tangent vector) with its batch-means
//! error σ, and the 0-1 test statistic K ([`crate::zero_one`]). The class
//! follows from the evidence by one rule, [`ClassRule`], written once:
//!
//! With `tol = max(z σ, c / T)` (`z` = [`ClassRule::sigma_factor`], `c` =
//! [`ClassRule::resolution`], `T` the window):
//!
//! | class | forced system (section at the forcing period) | autonomous system |
//! |---|---|---|
//! | escaped | the run left the escape bound | same |
//! | periodic, period n | the section returns after n periods **and** λ1 < −z σ (negative beyond its error) | the maxima repeat **and** \|λ1\| ≤ tol |
//! | quasi-periodic | no period, \|λ1\| ≤ tol, K < K* | same |
//! | chaotic | no period, λ1 > tol **and** K ≥ K* | same |
//! | stationary | — | fewer than two maxima and λ1 < −tol |
//! | undecided | anything else: the indicators disagree or have not converged | same |
//!
//! `K*` is [`ClassRule::k_chaos`]. An undecided run says why
//! ([`Undecided`]); it is never counted as chaos or as order.
//!
//! # Method
//! * The orbit: [`orbit`](mod@crate::orbit) (fixed-step RK4 on a grid of whole
//!   forcing periods). The state is stepped by an [`Rk4Stepper`] through
//!   the transient, then, with one tangent vector, on the same step grid, so
//!   the maxima, section and period are bit for bit those of [`orbit`]
//!   (tested).
//! * λ1: Benettin et al. (1980) with one tangent vector, started from a
//!   seeded random unit vector [`ClassifyOptions::align`] time units before
//!   the window (so that it has turned into the most unstable direction),
//!   renormalised every [`ClassifyOptions::reorth_interval`]; the sum of
//!   `ln` growth factors over the window divided by its length. σ: the
//!   standard error of the mean of [`ClassifyOptions::batches`] batch
//!   estimates, as in [`crate::lyapunov`].
//! * K: the 0-1 test (Gottwald & Melbourne 2004, 2009), on one component
//!   sampled [`ClassifyOptions::samples_per_period`] times per section
//!   period for a forced system (a regular sampling keeps a periodic orbit
//!   periodic), on the sequence of maxima for an autonomous one.
//!
//! [`orbit`]: crate::orbit()

use crate::control::Control;
use crate::error::{require_finite, require_finite_state, require_positive, AnalysisError};
use crate::lyapunov::mean_and_error;
use crate::orbit::{
    escaped, orbit_grid, record_rk4, Orbit, OrbitGrid, OrbitIntegrator, OrbitOptions,
};
use crate::orbit_diagram::{diagram, StartPolicy};
use crate::random::random_orthonormal;
use crate::rk4::Rk4Stepper;
use crate::stepper::Stepper;
use crate::system::Jacobian;
use crate::tangent::VectorStepper;
use crate::zero_one::{zero_one_test, ZeroOneOptions};

/// The rule that turns [`Evidence`] into an [`AttractorClass`] (see the
/// [module docs](mod@crate::classify) for the table).
///
/// # Options
/// * `sigma_factor` — `z`: how many standard errors make an exponent
///   non-zero. Default `3`.
/// * `resolution` — `c`: an exponent below `c / T` in magnitude is not
///   resolved by a window of length `T` whatever its σ (a finite window
///   biases λ1 by `O(1/T)`). Default `10`.
/// * `k_chaos` — `K*`: the 0-1 statistic at or above which the test says
///   "chaotic" (K is near 0 for regular motion and near 1 for chaos).
///   Default `0.5`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassRule {
    /// `z`.
    pub sigma_factor: f64,
    /// `c`.
    pub resolution: f64,
    /// `K*`.
    pub k_chaos: f64,
}

impl Default for ClassRule {
    fn default() -> Self {
        Self {
            sigma_factor: 3.0,
            resolution: 10.0,
            k_chaos: 0.5,
        }
    }
}

impl ClassRule {
    /// `max(z σ, c / T)`: the band around zero in which an exponent counts as
    /// zero.
    pub fn tolerance(&self, sigma: f64, window: f64) -> f64 {
        (self.sigma_factor * sigma).max(self.resolution / window)
    }

    /// The rule in one sentence, with its cut-offs.
    pub fn describe(&self) -> String {
        format!(
            "with tol = max({z}σ, {c}/T): periodic if the section returns and λ1 < −{z}σ; \
             quasi-periodic if it does not, |λ1| ≤ tol and K < {k}; chaotic if it does not, \
             λ1 > tol and K ≥ {k}; otherwise undecided",
            z = self.sigma_factor,
            c = self.resolution,
            k = self.k_chaos
        )
    }

    /// The class the evidence supports.
    pub fn classify(&self, e: &Evidence) -> AttractorClass {
        if e.escape_time.is_some() {
            return AttractorClass::Escaped;
        }
        let Some(l) = e.lambda1 else {
            return AttractorClass::Undecided(Undecided::NoExponent);
        };
        let tol = self.tolerance(e.sigma.unwrap_or(0.0), e.window);
        let positive = l > tol;
        let negative = l < -tol;
        let zero = !positive && !negative;
        let chaotic_k = e.k.is_some_and(|k| k >= self.k_chaos);
        let regular_k = e.k.is_some_and(|k| k < self.k_chaos);
        if e.forced {
            match e.period {
                Some(period) if l < -self.sigma_factor * e.sigma.unwrap_or(0.0) => {
                    AttractorClass::Periodic { period }
                }
                Some(_) => AttractorClass::Undecided(Undecided::PeriodicNotContracting),
                None if positive && chaotic_k => AttractorClass::Chaotic,
                None if positive => AttractorClass::Undecided(Undecided::ExponentWithoutZeroOne),
                None if zero && regular_k => AttractorClass::QuasiPeriodic,
                None if zero => AttractorClass::Undecided(Undecided::ZeroOneWithoutExponent),
                None => AttractorClass::Undecided(Undecided::ContractingWithoutPeriod),
            }
        } else if e.stationary {
            if negative {
                AttractorClass::Stationary
            } else {
                AttractorClass::Undecided(Undecided::PeriodicNotContracting)
            }
        } else {
            match e.period {
                Some(period) if zero => AttractorClass::Periodic { period },
                Some(_) => AttractorClass::Undecided(Undecided::PeriodicNotContracting),
                None if positive && chaotic_k => AttractorClass::Chaotic,
                None if positive => AttractorClass::Undecided(Undecided::ExponentWithoutZeroOne),
                None if zero && regular_k => AttractorClass::QuasiPeriodic,
                None if zero => AttractorClass::Undecided(Undecided::ZeroOneWithoutExponent),
                None => AttractorClass::Undecided(Undecided::ContractingWithoutPeriod),
            }
        }
    }
}

/// What one window of one run shows: the inputs of [`ClassRule::classify`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evidence {
    /// Length `T` of the window (time units).
    pub window: f64,
    /// When the run escaped, if it did.
    pub escape_time: Option<f64>,
    /// The largest exponent over the window (`None`: escaped, or the tangent
    /// vector broke down).
    pub lambda1: Option<f64>,
    /// Its batch-means standard error.
    pub sigma: Option<f64>,
    /// The 0-1 statistic (`None`: too few samples, escaped, or not needed:
    /// a forced run whose section returns is classified by λ1 alone).
    pub k: Option<f64>,
    /// The period of the section (forced) or of the maxima (autonomous).
    pub period: Option<usize>,
    /// The relative return distance behind `period` (see
    /// [`detect_period`](crate::detect_period)).
    pub return_distance: Option<f64>,
    /// True for a forced system (a section at the forcing period).
    pub forced: bool,
    /// Autonomous only: fewer than two maxima in the window.
    pub stationary: bool,
}

/// The class of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AttractorClass {
    /// Left the escape bound.
    Escaped,
    /// A periodic orbit (period in forcing periods, or in maxima per cycle
    /// for an autonomous system).
    Periodic {
        /// The period.
        period: usize,
    },
    /// A torus: no period, a zero exponent, the 0-1 test regular.
    QuasiPeriodic,
    /// No period, a positive exponent and the 0-1 test agreeing.
    Chaotic,
    /// Autonomous only: settled at an equilibrium.
    Stationary,
    /// The indicators disagree or have not converged.
    Undecided(Undecided),
}

/// Why a run is [`AttractorClass::Undecided`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Undecided {
    /// The section returns, but the exponent is not negative beyond its
    /// error (forced), or not zero (autonomous): near a bifurcation, or a
    /// transient passing close to an orbit.
    PeriodicNotContracting,
    /// A negative exponent but no period up to the longest looked for: a
    /// slowly contracting periodic orbit, or a longer period.
    ContractingWithoutPeriod,
    /// A positive exponent but the 0-1 test regular (or not computed).
    ExponentWithoutZeroOne,
    /// A zero exponent but the 0-1 test chaotic (or not computed).
    ZeroOneWithoutExponent,
    /// No exponent (the tangent vector broke down).
    NoExponent,
}

impl AttractorClass {
    /// Short name: `escaped`, `periodic`, `quasi-periodic`, `chaotic`,
    /// `stationary`, `undecided`.
    pub fn name(&self) -> &'static str {
        match self {
            AttractorClass::Escaped => "escaped",
            AttractorClass::Periodic { .. } => "periodic",
            AttractorClass::QuasiPeriodic => "quasi-periodic",
            AttractorClass::Chaotic => "chaotic",
            AttractorClass::Stationary => "stationary",
            AttractorClass::Undecided(_) => "undecided",
        }
    }

    /// The period of a periodic class.
    pub fn period(&self) -> Option<usize> {
        match self {
            AttractorClass::Periodic { period } => Some(*period),
            _ => None,
        }
    }

    /// True for [`AttractorClass::Chaotic`].
    pub fn is_chaotic(&self) -> bool {
        matches!(self, AttractorClass::Chaotic)
    }

    /// True for [`AttractorClass::Undecided`].
    pub fn is_undecided(&self) -> bool {
        matches!(self, AttractorClass::Undecided(_))
    }
}

impl Undecided {
    /// Short name, for tables: `periodic-not-contracting`,
    /// `contracting-without-period`, `exponent-without-0-1`,
    /// `0-1-without-exponent`, `no-exponent`.
    pub fn name(&self) -> &'static str {
        match self {
            Undecided::PeriodicNotContracting => "periodic-not-contracting",
            Undecided::ContractingWithoutPeriod => "contracting-without-period",
            Undecided::ExponentWithoutZeroOne => "exponent-without-0-1",
            Undecided::ZeroOneWithoutExponent => "0-1-without-exponent",
            Undecided::NoExponent => "no-exponent",
        }
    }

    /// Why, in a few words.
    pub fn describe(&self) -> &'static str {
        match self {
            Undecided::PeriodicNotContracting => "returns, but λ1 not negative beyond its error",
            Undecided::ContractingWithoutPeriod => "λ1 < 0 but no period found",
            Undecided::ExponentWithoutZeroOne => "λ1 > 0 but the 0-1 test regular",
            Undecided::ZeroOneWithoutExponent => "λ1 ≈ 0 but the 0-1 test chaotic",
            Undecided::NoExponent => "no exponent (tangent breakdown)",
        }
    }
}

impl std::fmt::Display for AttractorClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AttractorClass::Periodic { period } => write!(f, "period {period}"),
            AttractorClass::Undecided(u) => write!(f, "undecided ({})", u.describe()),
            other => f.write_str(other.name()),
        }
    }
}

/// The largest exponent over one window.
#[derive(Debug, Clone, PartialEq)]
pub struct Lambda1 {
    /// λ1.
    pub value: f64,
    /// Its batch-means standard error.
    pub sigma: f64,
    /// The batch estimates, in time order.
    pub batch_means: Vec<f64>,
    /// The window length.
    pub window: f64,
}

impl Lambda1 {
    /// The estimate from the first half of the batches (the window halved):
    /// the mean and standard error of those batches.
    pub fn first_half(&self) -> Lambda1 {
        let b = &self.batch_means[..(self.batch_means.len() / 2).max(1)];
        let (value, sigma) = mean_and_error(b);
        Lambda1 {
            value,
            sigma,
            batch_means: b.to_vec(),
            window: self.window * b.len() as f64 / self.batch_means.len() as f64,
        }
    }
}

/// Options of [`classified_orbit`].
///
/// # Options
/// * `orbit` — the orbit run (its integrator must be
///   [`OrbitIntegrator::Rk4`]). Default [`OrbitOptions::default`].
/// * `reorth_interval` — time between renormalisations of the tangent
///   vector, rounded to whole steps. Default `0.1`.
/// * `align` — time before the window during which the tangent vector turns
///   into the most unstable direction (taken from the end of the transient,
///   at most all of it). Default `50`.
/// * `batches` — batches of the window for σ. Default `10`.
/// * `seed` — seed of the random start vector. Default `1`.
/// * `zero_one` — options of the 0-1 test. Default [`ZeroOneOptions::default`].
/// * `zero_one_component` — the component the 0-1 test reads. Default `0`.
/// * `samples_per_period` — samples of that component per section period
///   (forced systems). Default `4`.
/// * `rule` — the class rule. Default [`ClassRule::default`].
/// * `keep_section` — keep the section points in the result's
///   [`Orbit::section`] (one per period: a sweep over many values at a
///   high forcing frequency can hold gigabytes of them); `false` drops them
///   once the label and return distance are known. Default `true`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassifyOptions {
    /// The orbit run.
    pub orbit: OrbitOptions,
    /// Renormalisation interval.
    pub reorth_interval: f64,
    /// Alignment time of the tangent vector.
    pub align: f64,
    /// Batches for σ.
    pub batches: usize,
    /// Seed of the start vector.
    pub seed: u64,
    /// The 0-1 test.
    pub zero_one: ZeroOneOptions,
    /// Component read by the 0-1 test.
    pub zero_one_component: usize,
    /// 0-1 samples per section period.
    pub samples_per_period: u64,
    /// The class rule.
    pub rule: ClassRule,
    /// Keep the section points.
    pub keep_section: bool,
}

impl Default for ClassifyOptions {
    fn default() -> Self {
        Self {
            orbit: OrbitOptions::default(),
            reorth_interval: 0.1,
            align: 50.0,
            batches: 10,
            seed: 1,
            zero_one: ZeroOneOptions::default(),
            zero_one_component: 0,
            samples_per_period: 4,
            rule: ClassRule::default(),
            keep_section: true,
        }
    }
}

impl ClassifyOptions {
    /// Check every option against a state dimension `n`.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option.
    pub fn validate(&self, n: usize) -> Result<(), AnalysisError> {
        self.orbit.validate(n)?;
        if self.orbit.integrator != OrbitIntegrator::Rk4 {
            return Err(AnalysisError::invalid(
                "orbit.integrator",
                "dopri5",
                "rk4 (the tangent vector steps on the RK4 grid)",
            ));
        }
        require_positive("reorth_interval", self.reorth_interval)?;
        crate::error::require_non_negative("align", self.align)?;
        if self.batches < 2 {
            return Err(AnalysisError::invalid("batches", self.batches, ">= 2"));
        }
        if self.zero_one_component >= n {
            return Err(AnalysisError::invalid(
                "zero_one_component",
                self.zero_one_component,
                "< the state dimension",
            ));
        }
        if self.samples_per_period == 0 {
            return Err(AnalysisError::invalid("samples_per_period", 0, ">= 1"));
        }
        for (name, v) in [
            ("rule.sigma_factor", self.rule.sigma_factor),
            ("rule.resolution", self.rule.resolution),
            ("rule.k_chaos", self.rule.k_chaos),
        ] {
            crate::error::require_non_negative(name, v)?;
        }
        Ok(())
    }
}

/// One run with its class: the [`Orbit`] and the indicators measured on
/// its recording window.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassifiedOrbit<const N: usize> {
    /// Maxima, section, period label, escape.
    pub orbit: Orbit<N>,
    /// λ1 over the window (`None`: escaped or tangent breakdown).
    pub lambda1: Option<Lambda1>,
    /// The 0-1 statistic over the window.
    pub k: Option<f64>,
    /// The 0-1 statistic over the first half of the window.
    pub k_half: Option<f64>,
    /// The evidence.
    pub evidence: Evidence,
    /// The class by the options' rule.
    pub class: AttractorClass,
}

impl<const N: usize> ClassifiedOrbit<N> {
    /// The evidence with the window halved: λ1 from the first half of the
    /// batches, K from the first half of the samples (period and return
    /// distance as found on the whole window).
    pub fn halved_evidence(&self) -> Evidence {
        let half = self.lambda1.as_ref().map(Lambda1::first_half);
        Evidence {
            window: half
                .as_ref()
                .map_or(self.evidence.window / 2.0, |h| h.window),
            lambda1: half.as_ref().map(|h| h.value),
            sigma: half.as_ref().map(|h| h.sigma),
            k: self.k_half,
            ..self.evidence
        }
    }
}

/// Integrate `sys` from `(t0, x0)` as [`orbit`](crate::orbit()) does, and
/// classify the recording window by λ1, the 0-1 test and the period (see
/// the [module docs](mod@crate::classify)).
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options or a non-finite
/// `t0`/`x0`. An escape is not an error: the class is
/// [`AttractorClass::Escaped`].
pub fn classified_orbit<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &ClassifyOptions,
) -> Result<ClassifiedOrbit<N>, AnalysisError> {
    opts.validate(N)?;
    require_finite("t0", t0)?;
    require_finite_state(&x0)?;
    let grid = orbit_grid(sys, &opts.orbit)?;
    run_classified(sys, t0, x0, opts, &opts.orbit, grid, false)
}

/// Options of [`classified_orbit_diagram`]: those of one value, the start
/// policy and the transient of continued values (as in
/// [`OrbitDiagramOptions`](crate::OrbitDiagramOptions)).
///
/// # Options
/// * `classify` — per-value options. Default [`ClassifyOptions::default`].
/// * `start` — the start policy. Default [`StartPolicy::Fresh`].
/// * `continued_transient` — transient of a value continued from the
///   previous value's end state; `None` (default): the full transient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassifiedDiagramOptions {
    /// Per-value options.
    pub classify: ClassifyOptions,
    /// Where each value starts.
    pub start: StartPolicy,
    /// Transient of continued values, or the full one.
    pub continued_transient: Option<f64>,
}

impl Default for ClassifiedDiagramOptions {
    fn default() -> Self {
        Self {
            classify: ClassifyOptions::default(),
            start: StartPolicy::Fresh,
            continued_transient: None,
        }
    }
}

/// [`classified_orbit`] at each of `values` with the system `make(value)`,
/// started as `opts.start` says: an orbit diagram whose every value carries
/// its class (see [`orbit_diagram`](crate::orbit_diagram())). Each value's
/// orbit is bit for bit the one [`orbit_diagram`](crate::orbit_diagram())
/// computes with the same options. Bitwise identical for any thread count.
///
/// # Errors
/// As [`orbit_diagram`](crate::orbit_diagram()), and
/// [`AnalysisError::InvalidOption`] for bad classification options.
pub fn classified_orbit_diagram<S, F, const N: usize>(
    values: &[f64],
    make: F,
    t0: f64,
    x0: [f64; N],
    opts: &ClassifiedDiagramOptions,
    ctl: &Control<'_>,
) -> Result<Vec<ClassifiedOrbit<N>>, AnalysisError>
where
    S: Jacobian<N>,
    F: Fn(f64) -> S + Sync,
{
    let c = &opts.classify;
    c.validate(N)?;
    diagram(
        values,
        t0,
        x0,
        &c.orbit,
        opts.start,
        opts.continued_transient,
        ctl,
        |v, x, o, continued| {
            let sys = make(v);
            run_classified(&sys, t0, x, c, o, orbit_grid(&sys, o)?, continued)
        },
        |r| r.orbit.escape.is_none().then_some(r.orbit.end),
    )
}

fn run_classified<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &ClassifyOptions,
    orbit_opts: &OrbitOptions,
    grid: OrbitGrid,
    continued: bool,
) -> Result<ClassifiedOrbit<N>, AnalysisError> {
    let forced = grid.period.is_some();
    let window = grid.record_time();
    let no_exponent = |orbit: Orbit<N>| {
        let evidence = Evidence {
            window,
            escape_time: orbit.escape_time(),
            lambda1: None,
            sigma: None,
            k: None,
            period: orbit.label.period(),
            return_distance: orbit.return_distance,
            forced,
            stationary: false,
        };
        ClassifiedOrbit {
            class: opts.rule.classify(&evidence),
            orbit,
            lambda1: None,
            k: None,
            k_half: None,
            evidence,
        }
    };
    if let Some(e) = orbit_opts.escape.check_initial(t0, &x0) {
        return Ok(no_exponent(escaped(grid, continued, e)));
    }
    let h = grid.h;
    let bound = orbit_opts.escape;
    let reorth = ((opts.reorth_interval / h).round() as u64).max(1);
    let align_steps = ((opts.align / h).round() as u64).min(grid.transient_steps);

    let mut st = Rk4Stepper::new(sys, t0, x0, h);
    for _ in 0..grid.transient_steps - align_steps {
        if let Err(e) = bound.step(&mut st) {
            return Ok(no_exponent(escaped(grid, continued, e)));
        }
    }
    let (s, g, x) = st.into_parts();
    let basis = random_orthonormal::<N>(opts.seed);
    let mut ts = VectorStepper::on_grid(s, g, x, std::array::from_fn(|i| basis[i][0]));
    let mut broke = false;
    for i in 1..=align_steps {
        if let Err(e) = bound.step(&mut ts) {
            return Ok(no_exponent(escaped(grid, continued, e)));
        }
        if i % reorth == 0 {
            broke |= !growth_ok(ts.renormalise());
        }
    }
    broke |= !growth_ok(ts.renormalise());

    // the window: ln growth per batch, 0-1 samples
    let batches = opts.batches as u64;
    let record = grid.record_steps;
    let mut logs = vec![0.0; opts.batches];
    let mut batch_steps = vec![0u64; opts.batches];
    // 0-1 samples every `spacing` steps (forced systems; u64::MAX: none)
    let spacing = grid
        .steps_per_period
        .map_or(u64::MAX, |m| (m / opts.samples_per_period).max(1));
    let mut samples = Vec::with_capacity((record / spacing.max(1)) as usize + 1);
    let c = opts.zero_one_component;
    // countdowns instead of divisions in the per-step path
    let (mut since, mut to_sample, mut done) = (0u64, spacing, 0u64);
    let orbit = record_rk4(&mut ts, sys, t0, orbit_opts, grid, continued, |ts| {
        done += 1;
        since += 1;
        if since == reorth || done == record {
            let r = ts.renormalise();
            broke |= !growth_ok(r);
            // the batch this interval ends in
            let b = (((done - 1) * batches) / record) as usize;
            logs[b] += r.ln();
            batch_steps[b] += since;
            since = 0;
        }
        to_sample -= 1;
        if to_sample == 0 {
            samples.push(ts.state()[c]);
            to_sample = spacing;
        }
    });
    if orbit.escape.is_some() {
        return Ok(no_exponent(orbit));
    }
    let lambda1 = (!broke).then(|| {
        let means: Vec<f64> = logs
            .iter()
            .zip(&batch_steps)
            .filter(|(_, &n)| n > 0)
            .map(|(l, &n)| l / (n as f64 * h))
            .collect();
        let (_, sigma) = mean_and_error(&means);
        Lambda1 {
            value: logs.iter().sum::<f64>() / window,
            sigma,
            batch_means: means,
            window,
        }
    });
    if !forced {
        samples = orbit.maxima.iter().map(|m| m.value).collect();
    }
    // K decides only between chaotic, quasi-periodic and undecided: a forced
    // run whose section returns is classified by λ1 alone, so its K is not
    // computed
    let needed = !forced || orbit.label.period().is_none();
    let k_of = |s: &[f64]| {
        needed
            .then(|| zero_one_test(s, &opts.zero_one).ok().map(|z| z.k))
            .flatten()
    };
    let k = k_of(&samples);
    let k_half = k_of(&samples[..samples.len() / 2]);
    let mut orbit = orbit;
    if !opts.keep_section {
        orbit.section = Vec::new();
    }
    let evidence = Evidence {
        window,
        escape_time: None,
        lambda1: lambda1.as_ref().map(|l| l.value),
        sigma: lambda1.as_ref().map(|l| l.sigma),
        k,
        period: orbit.label.period(),
        return_distance: orbit.return_distance,
        forced,
        stationary: matches!(orbit.label, crate::orbit::OrbitLabel::Stationary),
    };
    Ok(ClassifiedOrbit {
        class: opts.rule.classify(&evidence),
        orbit,
        lambda1,
        k,
        k_half,
        evidence,
    })
}

/// A growth factor a logarithm can be taken of.
fn growth_ok(r: f64) -> bool {
    r > 0.0 && r.is_finite()
}

/// Classify a Lyapunov estimate with no orbit behind it (e.g. a point of a
/// spectrum sweep): the evidence of a window `T` with λ1 ± σ, for
/// comparisons with a classified run.
pub fn exponent_sign(l: f64, sigma: f64, window: f64, rule: &ClassRule) -> std::cmp::Ordering {
    let tol = rule.tolerance(sigma, window);
    if l > tol {
        std::cmp::Ordering::Greater
    } else if l < -tol {
        std::cmp::Ordering::Less
    } else {
        std::cmp::Ordering::Equal
    }
}
