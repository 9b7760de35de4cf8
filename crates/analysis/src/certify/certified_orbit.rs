//! One run of a forced system classified with certificates:
//! [`certified_orbit`], [`CertifiedClass`], [`Uncertain`].
//!
//! # Method
//! The run is [`classified_orbit`] (the section kept). With `z`, `c`, `K*`
//! of its rule, `T` the window, `res = c / T` the resolution and `tol =
//! max(zσ, res)`:
//!
//! | class | certificate |
//! |---|---|
//! | escaped | the escape time |
//! | chaotic | `λ1 − zσ > res` and `K ≥ K*` (checked first: such an exponent excludes a stable orbit, so Newton is not tried) |
//! | periodic k | [`certify_periodic`] passed, and the measured λ1 within `tol` of the λ1 the multipliers imply |
//! | quasi-periodic | `|λ1| ≤ tol`, `K < K*`, [`torus_evidence`] found a torus, and a two-exponent run from the end state has `λ2 + zσ₂ < 0` |
//! | undecided | one [`Uncertain`] reason |
//!
//! With [`CertifyOptions::max_record`] an undecided run goes on from its
//! end state with the window doubled (and `align` as its transient) until
//! it is certified or the window reaches the limit; [`CertifiedOrbit`]
//! says how many rounds it took and how long was integrated.

use crate::base::error::{AnalysisError, require_finite, require_finite_state};
use crate::certify::options::CertifyOptions;
use crate::certify::periodic_certificate::{NotPeriodic, PeriodicCertificate, certify_periodic};
use crate::certify::torus::{TorusEvidence, torus_evidence};
use crate::classify::classified_orbit::{ClassifiedOrbit, ClassifyOptions, classified_orbit};
use crate::orbits::grid::WindowUnit;
use crate::spectrum::lyapunov::benettin::lyapunov_spectrum;
use crate::spectrum::lyapunov::options::LyapunovOptions;
use crate::system::traits::Jacobian;

/// The certificate of chaos: λ1's lower bound above the resolution and the
/// 0-1 test agreeing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChaosCertificate {
    /// λ1.
    pub lambda1: f64,
    /// Its batch-means error σ.
    pub sigma: f64,
    /// `λ1 − zσ`.
    pub lower_bound: f64,
    /// `c / T`.
    pub resolution: f64,
    /// The 0-1 statistic.
    pub k: f64,
}

/// The certificate of a torus.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorusCertificate {
    /// λ1 (within `tol` of zero).
    pub lambda1: f64,
    /// Its error.
    pub sigma: f64,
    /// The second exponent of the two-exponent run.
    pub lambda2: f64,
    /// Its error.
    pub sigma2: f64,
    /// The 0-1 statistic.
    pub k: f64,
    /// The invariant curve on the section.
    pub curve: TorusEvidence,
}

/// Why a run is undecided: one of a fixed list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Uncertain {
    /// λ1 is negative beyond its tolerance but no stable periodic orbit is
    /// certified (the transient is still shrinking, or the period is longer
    /// than the longest proposed); why the orbit is not certified.
    TransientShrinking(NotPeriodic),
    /// λ1 is within its resolution of zero and no torus was found (the
    /// curve evidence, if there were enough points, and λ2 if it was run).
    WithinResolution {
        /// The section's curve evidence.
        curve: Option<TorusEvidence>,
        /// λ2 and its error, when a torus was found but λ2 was checked.
        lambda2: Option<(f64, f64)>,
    },
    /// The tests disagree.
    TestsDisagree(Disagreement),
    /// No exponent: the tangent vector broke down.
    NoExponent,
}

/// Which tests disagree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Disagreement {
    /// A certified orbit implies a λ1 the window's λ1 does not match.
    PeriodicExponent {
        /// Its period.
        period: usize,
        /// Measured λ1.
        measured: f64,
        /// `ln max|μ| / (kT)`.
        implied: f64,
    },
    /// λ1 positive beyond its resolution, the 0-1 test regular (or absent).
    ExponentWithoutZeroOne,
    /// λ1 within resolution of zero, the 0-1 test chaotic.
    ZeroOneWithoutExponent,
}

/// The certified class of one run.
#[derive(Debug, Clone, PartialEq)]
pub enum CertifiedClass<const N: usize> {
    /// Left the escape bound at this time.
    Escaped {
        /// Escape time.
        time: f64,
    },
    /// A stable periodic orbit, certified.
    Periodic(PeriodicCertificate<N>),
    /// Chaos, certified.
    Chaotic(ChaosCertificate),
    /// A torus, certified.
    QuasiPeriodic(TorusCertificate),
    /// No certificate, with the reason.
    Undecided(Uncertain),
}

impl<const N: usize> CertifiedClass<N> {
    /// `escaped`, `periodic`, `chaotic`, `quasi-periodic`, `undecided`.
    pub fn name(&self) -> &'static str {
        match self {
            CertifiedClass::Escaped { .. } => "escaped",
            CertifiedClass::Periodic(_) => "periodic",
            CertifiedClass::Chaotic(_) => "chaotic",
            CertifiedClass::QuasiPeriodic(_) => "quasi-periodic",
            CertifiedClass::Undecided(_) => "undecided",
        }
    }

    /// The certified period, for a periodic class.
    pub fn period(&self) -> Option<usize> {
        match self {
            CertifiedClass::Periodic(c) => Some(c.period),
            _ => None,
        }
    }

    /// The reason, for an undecided class, in words.
    pub fn undecided_because(&self) -> Option<String> {
        let CertifiedClass::Undecided(u) = self else {
            return None;
        };
        Some(match u {
            Uncertain::TransientShrinking(why) => {
                format!("transient still shrinking: {}", why.describe())
            }
            Uncertain::WithinResolution {
                lambda2: Some((l, s)),
                ..
            } => {
                format!("λ1 within resolution; a curve, but λ2 = {l:.2e} ± {s:.1e} is not negative")
            }
            Uncertain::WithinResolution { .. } => {
                "λ1 within resolution and no torus found".to_string()
            }
            Uncertain::TestsDisagree(Disagreement::PeriodicExponent {
                period,
                measured,
                implied,
            }) => format!(
                "tests disagree: the period-{period} orbit implies λ1 = {implied:.3e}, \
                 the window measured {measured:.3e}"
            ),
            Uncertain::TestsDisagree(Disagreement::ExponentWithoutZeroOne) => {
                "tests disagree: λ1 positive, the 0-1 test regular".to_string()
            }
            Uncertain::TestsDisagree(Disagreement::ZeroOneWithoutExponent) => {
                "tests disagree: the 0-1 test chaotic, λ1 within resolution".to_string()
            }
            Uncertain::NoExponent => "no exponent: the tangent vector broke down".to_string(),
        })
    }
}

/// A run with its certified class.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedOrbit<const N: usize> {
    /// The certified class.
    pub class: CertifiedClass<N>,
    /// The run and its evidence (section kept).
    pub run: ClassifiedOrbit<N>,
    /// `c / T`: the smallest |λ1| the window resolves.
    pub resolution: f64,
    /// Runs made: 1, or more when `max_record` let an undecided run go on
    /// with a doubled window.
    pub rounds: usize,
    /// Time integrated over all rounds, transients included.
    pub integrated: f64,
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
    let mut classify = opts.classify;
    classify.keep_section = true;
    let (mut t, mut x, mut integrated) = (t0, x0, 0.0);
    let longest = opts.max_record.unwrap_or(classify.orbit.record);
    for rounds in 1.. {
        let run = classified_orbit(sys, t, x, &classify)?;
        let span = run_time(&run);
        let class = certify_run(sys, t, &run, opts, &classify)?;
        integrated += span;
        let undecided = matches!(class, CertifiedClass::Undecided(_));
        if !undecided || classify.orbit.record >= longest {
            return Ok(CertifiedOrbit {
                class,
                resolution: classify.rule.resolution / run.evidence.window,
                run,
                rounds,
                integrated,
            });
        }
        // go on from the end state (a whole number of periods on), the
        // tangent vector aligned again, with the window doubled
        t += span;
        x = run.orbit.end;
        classify.orbit.record = (2.0 * classify.orbit.record).min(longest);
        classify.orbit.transient = match classify.orbit.windows {
            WindowUnit::Periods => (classify.align / run.orbit.grid.period.unwrap_or(1.0)).ceil(),
            WindowUnit::Time => classify.align,
        };
    }
    unreachable!("the loop returns")
}

/// Transient and window of a run: the time from its start to its end state.
fn run_time<const N: usize>(run: &ClassifiedOrbit<N>) -> f64 {
    let grid = run.orbit.grid;
    (grid.transient_steps + grid.record_steps) as f64 * grid.h
}

/// The certified class of `run`, which started at `t0` (see the module
/// docs).
fn certify_run<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    run: &ClassifiedOrbit<N>,
    opts: &CertifyOptions,
    classify: &ClassifyOptions,
) -> Result<CertifiedClass<N>, AnalysisError> {
    let rule = classify.rule;
    let window = run.evidence.window;
    let resolution = rule.resolution / window;
    if let Some(time) = run.evidence.escape_time {
        return Ok(CertifiedClass::Escaped { time });
    }
    let (Some(l1), Some(sigma)) = (run.evidence.lambda1, run.evidence.sigma) else {
        return Ok(CertifiedClass::Undecided(Uncertain::NoExponent));
    };
    let tol = rule.tolerance(sigma, window);
    let z = rule.sigma_factor;
    // a positive exponent beyond its resolution excludes a stable periodic
    // orbit (whose λ1 is negative), so Newton is not tried
    let k = run.k;
    let chaotic_k = k.is_some_and(|k| k >= rule.k_chaos);
    if l1 - z * sigma > resolution {
        let class = match k {
            Some(k) if chaotic_k => CertifiedClass::Chaotic(ChaosCertificate {
                lambda1: l1,
                sigma,
                lower_bound: l1 - z * sigma,
                resolution,
                k,
            }),
            _ => CertifiedClass::Undecided(Uncertain::TestsDisagree(
                Disagreement::ExponentWithoutZeroOne,
            )),
        };
        return Ok(class);
    }
    let orbit_opts = &classify.orbit;
    let periodic = certify_periodic(
        sys,
        t0,
        orbit_opts.dt,
        orbit_opts.escape,
        &run.orbit.section,
        &opts.periodic,
    )?;
    let not_periodic = match periodic {
        Ok(cert) => {
            if (l1 - cert.implied_lambda1).abs() <= tol {
                return Ok(CertifiedClass::Periodic(cert));
            }
            let d = Disagreement::PeriodicExponent {
                period: cert.period,
                measured: l1,
                implied: cert.implied_lambda1,
            };
            return Ok(CertifiedClass::Undecided(Uncertain::TestsDisagree(d)));
        }
        Err(why) => why,
    };
    if l1 < -tol {
        return Ok(CertifiedClass::Undecided(Uncertain::TransientShrinking(
            not_periodic,
        )));
    }
    // within resolution of zero
    if chaotic_k {
        return Ok(CertifiedClass::Undecided(Uncertain::TestsDisagree(
            Disagreement::ZeroOneWithoutExponent,
        )));
    }
    let curve = torus_evidence(&run.orbit.section, &opts.torus);
    let (Some(c), Some(kv)) = (curve.filter(|c| c.torus), k) else {
        return Ok(CertifiedClass::Undecided(Uncertain::WithinResolution {
            curve,
            lambda2: None,
        }));
    };
    let lyap = LyapunovOptions {
        dt: run.orbit.grid.h,
        // the vectors turn into the leading directions first
        transient: classify.align,
        averaging: opts.second_exponent_window,
        k: Some(2),
        escape: orbit_opts.escape,
        history_points: 0,
        ..LyapunovOptions::default()
    };
    let spectrum = lyapunov_spectrum(sys, t0 + run_time(run), run.orbit.end, &lyap)?;
    let Some(s) = spectrum.spectrum() else {
        return Ok(CertifiedClass::Undecided(Uncertain::WithinResolution {
            curve,
            lambda2: None,
        }));
    };
    let (l2, s2) = (s.exponents[1], s.uncertainty[1]);
    if l2 + z * s2 < 0.0 {
        Ok(CertifiedClass::QuasiPeriodic(TorusCertificate {
            lambda1: l1,
            sigma,
            lambda2: l2,
            sigma2: s2,
            k: kv,
            curve: c,
        }))
    } else {
        Ok(CertifiedClass::Undecided(Uncertain::WithinResolution {
            curve,
            lambda2: Some((l2, s2)),
        }))
    }
}
