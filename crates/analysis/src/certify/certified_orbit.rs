//! One run of a forced system classified with certificates:
//! [`certified_orbit`], [`CertifiedOrbit`], and the fact gathering the
//! planes share, [`certify_record`].
//!
//! # Method
//! The run is [`classified_orbit`] (the section kept); its class is
//! [`decide`] on the run's evidence and the [`Facts`] the run's own rule
//! asks for, computed as it asks: Newton on the proposed periods
//! ([`certify_periodic`]), the section's curve ([`torus_evidence`]), and a
//! two-exponent run from the end state for λ2.
//!
//! With [`CertifyOptions::max_record`] an undecided run goes on from its
//! end state with the window doubled (and `align` as its transient) until
//! it is certified or the window reaches the limit ([`round_options`]);
//! [`CertifiedOrbit`] says how many rounds it took and how long was
//! integrated.

use crate::base::error::{AnalysisError, require_finite, require_finite_state};
use crate::certify::certified_class::{CertifiedClass, Check, Uncertain};
use crate::certify::decide::{Facts, decide};
use crate::certify::options::CertifyOptions;
use crate::certify::periodic_certificate::{PeriodicCertificate, certify_periodic};
use crate::certify::torus::torus_evidence;
use crate::classify::classified_orbit::{ClassifiedOrbit, ClassifyOptions, classified_orbit};
use crate::classify::rule::Evidence;
use crate::orbits::grid::WindowUnit;
use crate::spectrum::lyapunov::benettin::lyapunov_spectrum;
use crate::spectrum::lyapunov::options::LyapunovOptions;
use crate::system::traits::Jacobian;

/// A run with its certified class.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedOrbit<const N: usize> {
    /// The certified class.
    pub class: CertifiedClass,
    /// What certification established (the class is
    /// [`decide`]`(&run.evidence, &facts, &rule)`).
    pub facts: Facts,
    /// The full periodic certificate (orbit point and multipliers) when
    /// Newton certified one.
    pub periodic: Option<PeriodicCertificate<N>>,
    /// The last round's run and its evidence (section kept).
    pub run: ClassifiedOrbit<N>,
    /// `c / T`: the smallest |λ1| the window resolves.
    pub resolution: f64,
    /// Runs made: 1, or more when `max_record` let an undecided run go on
    /// with a doubled window.
    pub rounds: usize,
    /// Time integrated over all rounds, transients included.
    pub integrated: f64,
}

/// One finished run, as certification reads it.
#[derive(Debug, Clone, Copy)]
pub struct RunRecord<'a, const N: usize> {
    /// Its start time (the forcing phase of the section points).
    pub t0: f64,
    /// The time of its end state.
    pub t_end: f64,
    /// Its end state.
    pub end: [f64; N],
    /// The section points over the window.
    pub section: &'a [[f64; N]],
    /// The window's evidence.
    pub evidence: &'a Evidence,
    /// The step.
    pub h: f64,
}

/// The certified class of `run` under `classify.rule`, with the facts
/// gathered on the way (see the [module docs](self)) and Newton's full
/// certificate where it certified one.
///
/// # Errors
/// Only bad options (an orbit Newton cannot converge to is a fact).
pub fn certify_record<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    run: &RunRecord<'_, N>,
    opts: &CertifyOptions,
    classify: &ClassifyOptions,
) -> Result<(CertifiedClass, Facts, Option<PeriodicCertificate<N>>), AnalysisError> {
    let mut facts = Facts::default();
    let mut full = None;
    loop {
        match decide(run.evidence, &facts, &classify.rule) {
            CertifiedClass::Undecided(Uncertain::Unchecked(Check::Periodic)) => {
                let o = &classify.orbit;
                let p = certify_periodic(sys, run.t0, o.dt, o.escape, run.section, &opts.periodic)?;
                facts.periodic = Some(p.as_ref().map(|c| c.facts).map_err(|e| *e));
                full = p.ok();
            }
            CertifiedClass::Undecided(Uncertain::Unchecked(Check::Curve)) => {
                facts.curve = Some(torus_evidence(run.section, &opts.torus));
            }
            CertifiedClass::Undecided(Uncertain::Unchecked(Check::SecondExponent)) => {
                let lyap = LyapunovOptions {
                    dt: run.h,
                    // the vectors turn into the leading directions first
                    transient: classify.align,
                    averaging: opts.second_exponent_window,
                    k: Some(2),
                    escape: classify.orbit.escape,
                    history_points: 0,
                    ..LyapunovOptions::default()
                };
                let spectrum = lyapunov_spectrum(sys, run.t_end, run.end, &lyap)?;
                facts.lambda2 = Some(
                    spectrum
                        .spectrum()
                        .map(|s| (s.exponents[1], s.uncertainty[1])),
                );
            }
            class => {
                let full = full.filter(|_| matches!(class, CertifiedClass::Periodic(_)));
                return Ok((class, facts, full));
            }
        }
    }
}

/// The options of round `round` (1, 2, …) of a growing run that starts
/// with `first`: round 1 is `first`; each later round doubles the window,
/// at most to `longest`, with `align` as its transient (the last window is
/// the new transient; in forcing periods of `period` when the windows are
/// counted in periods). `None` after the round whose window reached
/// `longest`: the run stops there.
pub fn round_options(
    first: &ClassifyOptions,
    round: usize,
    period: Option<f64>,
    longest: f64,
) -> Option<ClassifyOptions> {
    let mut o = *first;
    let mut record = first.orbit.record;
    for _ in 1..round {
        if record >= longest {
            return None;
        }
        record = (2.0 * record).min(longest);
    }
    if round > 1 {
        o.orbit.record = record;
        o.orbit.transient = match o.orbit.windows {
            WindowUnit::Periods => (o.align / period.unwrap_or(1.0)).ceil(),
            WindowUnit::Time => o.align,
        };
    }
    Some(o)
}

/// Certify one finished run `run` of `sys`, started at `t0` with the
/// options `classify` (its section kept): one round, its `integrated` the
/// run's transient and window.
///
/// # Errors
/// Only bad options.
pub fn certify_classified<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    run: ClassifiedOrbit<N>,
    opts: &CertifyOptions,
    classify: &ClassifyOptions,
) -> Result<CertifiedOrbit<N>, AnalysisError> {
    let grid = run.orbit.grid;
    let span = grid.run_time();
    let record = RunRecord {
        t0,
        t_end: t0 + span,
        end: run.orbit.end,
        section: &run.orbit.section,
        evidence: &run.evidence,
        h: grid.h,
    };
    let (class, facts, periodic) = certify_record(sys, &record, opts, classify)?;
    Ok(CertifiedOrbit {
        class,
        facts,
        periodic,
        resolution: classify.rule.resolution / run.evidence.window,
        run,
        rounds: 1,
        integrated: span,
    })
}

/// Run `sys` from `t0`/`x0` and certify its class (see the module docs).
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options, a non-finite start, or
/// a system without a forcing period (`forcing_period`). An escape, or an
/// orbit Newton cannot converge to, is not an error: it is a class.
pub fn certified_orbit<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &CertifyOptions,
) -> Result<CertifiedOrbit<N>, AnalysisError> {
    opts.validate(N)?;
    require_finite("t0", t0)?;
    require_finite_state(&x0)?;
    if sys.forcing_period().is_none() {
        return Err(AnalysisError::invalid(
            "forcing_period",
            "none",
            "a forced system (certification works on the stroboscopic map)",
        ));
    }
    let mut first = opts.classify;
    first.keep_section = true;
    let run = classified_orbit(sys, t0, x0, &first)?;
    let c = certify_classified(sys, t0, run, opts, &first)?;
    go_on(sys, t0, c, opts, &first)
}

/// Rounds 2, 3, … of a growing run (see the module docs) after `c`, the
/// certified first round started at `t0` with the options `first` (its
/// section kept): while the class is undecided and
/// [`CertifyOptions::max_record`] allows a longer window, the run goes on
/// from the last round's end state (a whole number of periods on), the
/// tangent vector aligned again, with the window doubled
/// ([`round_options`]). The last round's result, with the rounds counted
/// and the time integrated over all of them.
///
/// # Errors
/// Only bad options.
pub(crate) fn go_on<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    mut c: CertifiedOrbit<N>,
    opts: &CertifyOptions,
    first: &ClassifyOptions,
) -> Result<CertifiedOrbit<N>, AnalysisError> {
    let longest = opts.max_record.unwrap_or(first.orbit.record);
    let period = sys.forcing_period();
    let (mut t, mut integrated) = (t0, c.integrated);
    for rounds in 2.. {
        let next = round_options(first, rounds, period, longest);
        let Some(classify) = next.filter(|_| matches!(c.class, CertifiedClass::Undecided(_)))
        else {
            c.rounds = rounds - 1;
            c.integrated = integrated;
            return Ok(c);
        };
        t += c.integrated;
        let x = c.run.orbit.end;
        let run = classified_orbit(sys, t, x, &classify)?;
        c = certify_classified(sys, t, run, opts, &classify)?;
        integrated += c.integrated;
    }
    unreachable!("the loop returns")
}
