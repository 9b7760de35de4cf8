//! One run measured and classified: [`classified_orbit`], the orbit of
//! [`crate::orbits`] with λ1 ± σ and the 0-1 statistic on its own window.

use crate::base::error::{AnalysisError, require_finite, require_finite_state, require_positive};
use crate::base::random::random_orthonormal;
use crate::integrate::rk4::Rk4Stepper;
use crate::integrate::stepper::Stepper;
use crate::integrate::tangent::VectorStepper;
use crate::orbits::grid::{OrbitGrid, OrbitIntegrator, OrbitOptions, orbit_grid};
use crate::orbits::orbit::{Orbit, escaped, record_rk4};
use crate::spectrum::statistics::mean_and_error;
use crate::spectrum::zero_one::statistic::{ZeroOneOptions, zero_one_test};
use crate::system::traits::Jacobian;

use crate::classify::rule::{AttractorClass, ClassRule, Evidence, Lambda1};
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
        crate::base::error::require_non_negative("align", self.align)?;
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
            crate::base::error::require_non_negative(name, v)?;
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

/// One run on a given grid: the orbit and, unless it escaped, λ1 ± σ
/// and K on its recording window, classified by `opts.rule`; `continued`
/// for a value started from the previous one's end state.
pub(crate) fn run_classified<S: Jacobian<N> + ?Sized, const N: usize>(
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
            return_period: orbit.label.period(),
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
            .filter(|&(_, &n)| n > 0)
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
        return_period: orbit.label.period(),
        return_distance: orbit.return_distance,
        forced,
        stationary: matches!(orbit.label, crate::orbits::period::OrbitLabel::Stationary),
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
