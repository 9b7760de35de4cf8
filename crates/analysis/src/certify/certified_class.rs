//! The certified classes and their certificates: [`CertifiedClass`],
//! [`ChaosCertificate`], [`TorusCertificate`], and why a run is undecided,
//! [`Uncertain`] (a fixed list).

use crate::certify::periodic_certificate::NotPeriodic;
use crate::certify::periodic_certificate::PeriodicFacts;
use crate::certify::torus::TorusEvidence;
use crate::classify::rule::{AttractorClass, Undecided};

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
    /// The rule needs a certificate that was not computed (a class re-read
    /// under another rule than the run's, see [`decide`](crate::decide)).
    Unchecked(Check),
}

/// A certificate [`decide`](crate::decide) may need.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Check {
    /// Newton on the proposed periods.
    Periodic,
    /// The section's curve.
    Curve,
    /// The two-exponent run.
    SecondExponent,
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
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CertifiedClass {
    /// Left the escape bound at this time.
    Escaped {
        /// Escape time.
        time: f64,
    },
    /// A stable periodic orbit, certified (the orbit's state and
    /// multipliers are in [`CertifiedOrbit::periodic`](crate::CertifiedOrbit::periodic)).
    Periodic(PeriodicFacts),
    /// Chaos, certified.
    Chaotic(ChaosCertificate),
    /// A torus, certified.
    QuasiPeriodic(TorusCertificate),
    /// No certificate, with the reason.
    Undecided(Uncertain),
}

impl CertifiedClass {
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
            Uncertain::Unchecked(c) => format!("not checked under this rule: {}", c.name()),
        })
    }

    /// The reason, for an undecided class, as a code for CSV cells:
    /// `transient-shrinking:<why>` (`why` one of `no-recurrence`,
    /// `newton-failed`, `not-minimal`, `unstable`, `not-approaching`),
    /// `within-resolution-no-torus`, `within-resolution-lambda2`,
    /// `disagree-implied-exponent`, `disagree-exponent-without-0-1`,
    /// `disagree-0-1-without-exponent`, `no-exponent`, `unchecked:<check>`.
    pub fn undecided_code(&self) -> Option<String> {
        let CertifiedClass::Undecided(u) = self else {
            return None;
        };
        Some(match u {
            Uncertain::TransientShrinking(why) => format!("transient-shrinking:{}", why.code()),
            Uncertain::WithinResolution {
                lambda2: Some(_), ..
            } => "within-resolution-lambda2".to_string(),
            Uncertain::WithinResolution { .. } => "within-resolution-no-torus".to_string(),
            Uncertain::TestsDisagree(Disagreement::PeriodicExponent { .. }) => {
                "disagree-implied-exponent".to_string()
            }
            Uncertain::TestsDisagree(Disagreement::ExponentWithoutZeroOne) => {
                "disagree-exponent-without-0-1".to_string()
            }
            Uncertain::TestsDisagree(Disagreement::ZeroOneWithoutExponent) => {
                "disagree-0-1-without-exponent".to_string()
            }
            Uncertain::NoExponent => "no-exponent".to_string(),
            Uncertain::Unchecked(c) => format!("unchecked:{}", c.name()),
        })
    }

    /// The class as an [`AttractorClass`], for the producers that count,
    /// colour and compare classes (the certificate dropped; undecided
    /// reasons mapped onto [`Undecided`]).
    pub fn attractor_class(&self) -> AttractorClass {
        match self {
            CertifiedClass::Escaped { .. } => AttractorClass::Escaped,
            CertifiedClass::Periodic(p) => AttractorClass::Periodic { period: p.period },
            CertifiedClass::Chaotic(_) => AttractorClass::Chaotic,
            CertifiedClass::QuasiPeriodic(_) => AttractorClass::QuasiPeriodic,
            CertifiedClass::Undecided(u) => AttractorClass::Undecided(match u {
                Uncertain::TransientShrinking(_) => Undecided::ContractingWithoutPeriod,
                Uncertain::WithinResolution { .. } => Undecided::NoTorus,
                Uncertain::TestsDisagree(Disagreement::PeriodicExponent { .. }) => {
                    Undecided::ImpliedExponentDisagrees
                }
                Uncertain::TestsDisagree(Disagreement::ExponentWithoutZeroOne) => {
                    Undecided::ExponentWithoutZeroOne
                }
                Uncertain::TestsDisagree(Disagreement::ZeroOneWithoutExponent) => {
                    Undecided::ZeroOneWithoutExponent
                }
                Uncertain::NoExponent => Undecided::NoExponent,
                Uncertain::Unchecked(_) => Undecided::NotChecked,
            }),
        }
    }
}

impl Check {
    /// `periodic`, `curve`, `second-exponent`.
    pub fn name(&self) -> &'static str {
        match self {
            Check::Periodic => "periodic",
            Check::Curve => "curve",
            Check::SecondExponent => "second-exponent",
        }
    }
}
