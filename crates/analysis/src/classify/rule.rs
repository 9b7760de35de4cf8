//! The evidence of one run ([`Evidence`], [`Lambda1`]), the one rule
//! ([`ClassRule`]) and the classes it gives ([`AttractorClass`],
//! [`Undecided`]).

use crate::spectrum::statistics::mean_and_error;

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
            match e.return_period {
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
            match e.return_period {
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
    /// The period after which the section (forced) or the sequence of maxima
    /// (autonomous) returns within the tolerance, whatever the class: a
    /// periodic *class* ([`AttractorClass::period`]) also needs λ1 to agree.
    pub return_period: Option<usize>,
    /// The relative return distance behind `return_period` (see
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
    /// Certified classes only: λ1 within its resolution of zero and no
    /// torus certified.
    NoTorus,
    /// Certified classes only: a certified stable orbit implies a λ1 the
    /// window's λ1 does not match.
    ImpliedExponentDisagrees,
    /// Certified classes only: a certificate the rule needs was not
    /// computed (a class re-read under another rule).
    NotChecked,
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
            Undecided::NoTorus => "no-torus",
            Undecided::ImpliedExponentDisagrees => "implied-exponent-disagrees",
            Undecided::NotChecked => "not-checked",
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
            Undecided::NoTorus => "λ1 within resolution, no torus certified",
            Undecided::ImpliedExponentDisagrees => "the certified orbit's λ1 disagrees",
            Undecided::NotChecked => "a certificate was not computed",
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
