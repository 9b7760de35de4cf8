//! The options of certification ([`CertifyOptions`]) and of its two tests
//! ([`PeriodicCertifyOptions`], [`TorusOptions`]).

use crate::base::error::{AnalysisError, require_positive};
use crate::classify::classified_orbit::ClassifyOptions;

/// Options of [`certify_periodic`](crate::certify_periodic).
///
/// # Options
/// * `max_period` — the longest period `k` proposed (forcing periods).
///   Default `64`.
/// * `recurrence_tol` — a period `k` is proposed when the latest section
///   point returns within `recurrence_tol · max(1, max_j |P_j|)` of the
///   point `k` periods earlier: loose on purpose, since Newton decides
///   (a transient still visible at a tenth of the attractor's size must
///   not hide its orbit). Default `0.25`.
/// * `candidates` — how many proposed periods Newton tries, closest return
///   first. Default `2`.
/// * `residual_tol` — Newton converged when `|P^k(x) − x|₂ ≤ residual_tol ·
///   max(1, |x|₂)`. Default `1e-10` (rounding level of the RK4 map over
///   tens of periods).
/// * `max_iter` — Newton iterations. Default `6`: from a point of the
///   trajectory near a stable orbit Newton converges quadratically in a
///   handful.
/// * `min_damping` — each iteration's line search halves the step at most
///   down to this fraction. Default `1/4` (two halvings): near a stable
///   orbit the full step is taken, and a candidate that needs more damping
///   is not the orbit the trajectory is at. A failing candidate costs at
///   most `max_iter · (1 + log2(1/min_damping)) · k` periods with tangents
///   (`6 · 3 · k`; measured on a 40 × 40 double-well-eq2 plane, 12 iterations, 3 candidates and 1/8 cost 2.3 times as much for one changed label).
/// * `minimal_tol` — `k` is minimal when no proper divisor `d` has
///   `|P^d(x*) − x*| ≤ minimal_tol · max(1, |x*|)`. Default `1e-6`.
/// * `approach_periods` — how many periods `k` back the trajectory's
///   approach to the orbit is measured over (fewer if the section is
///   shorter): long, so that the slack of the fit is small against a slow
///   rate. Default `256`.
/// * `rate_tol` — the measured contraction per forcing period, `ρ`, agrees
///   with the leading multiplier's `ln max|μ| / k` when it is at least
///   `(1 − rate_tol)` of it and at most the smallest multiplier's rate
///   (each with the slack `ln 2 / (J k)` of a `J k`-period fit). Default
///   `0.5`.
/// * `floor` — a trajectory within `floor · max(1, |x*|)` of the orbit is on
///   it to rounding, and its approach is not measured. Default `1e-9`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicCertifyOptions {
    /// Longest proposed period.
    pub max_period: usize,
    /// Loose recurrence tolerance that proposes a period.
    pub recurrence_tol: f64,
    /// Proposed periods Newton tries.
    pub candidates: usize,
    /// Newton residual tolerance (relative).
    pub residual_tol: f64,
    /// Newton iterations.
    pub max_iter: usize,
    /// Smallest line-search damping.
    pub min_damping: f64,
    /// Minimality tolerance (relative).
    pub minimal_tol: f64,
    /// Periods `k` of the approach fit.
    pub approach_periods: usize,
    /// Relative tolerance of the approach rate.
    pub rate_tol: f64,
    /// Distance (relative) below which the trajectory is on the orbit.
    pub floor: f64,
}

impl Default for PeriodicCertifyOptions {
    fn default() -> Self {
        Self {
            max_period: 64,
            recurrence_tol: 0.25,
            candidates: 2,
            residual_tol: 1e-10,
            max_iter: 6,
            min_damping: 0.25,
            minimal_tol: 1e-6,
            approach_periods: 256,
            rate_tol: 0.5,
            floor: 1e-9,
        }
    }
}

impl PeriodicCertifyOptions {
    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option and its
    /// value.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        if !(1..=4096).contains(&self.max_period) {
            return Err(AnalysisError::invalid(
                "max_period",
                self.max_period,
                "a period from 1 to 4096",
            ));
        }
        require_positive("recurrence_tol", self.recurrence_tol)?;
        if self.candidates == 0 {
            return Err(AnalysisError::invalid("candidates", 0, "at least 1"));
        }
        require_positive("residual_tol", self.residual_tol)?;
        if self.max_iter == 0 {
            return Err(AnalysisError::invalid("max_iter", 0, "at least 1"));
        }
        if !(self.min_damping > 0.0 && self.min_damping <= 1.0) {
            return Err(AnalysisError::invalid(
                "min_damping",
                self.min_damping,
                "in (0, 1]",
            ));
        }
        require_positive("minimal_tol", self.minimal_tol)?;
        if self.approach_periods == 0 {
            return Err(AnalysisError::invalid("approach_periods", 0, "at least 1"));
        }
        if !(self.rate_tol > 0.0 && self.rate_tol < 1.0) {
            return Err(AnalysisError::invalid(
                "rate_tol",
                self.rate_tol,
                "a fraction in (0, 1)",
            ));
        }
        require_positive("floor", self.floor)
    }
}

/// Options of [`torus_evidence`](crate::torus_evidence).
///
/// # Options
/// * `min_points` — fewer section points give no evidence. Default `64`.
/// * `gap_ratio` — the curve is closed when the largest angular gap and the
///   largest radial jump between neighbours in angle, over all the points,
///   are at most `gap_ratio` times those over the first half (on a smooth
///   closed curve both halve when the points double; on a cloud or a set
///   of `k` clusters they do not). Default `0.8`.
/// * `max_gap` — and the largest angular gap is at most this (radians: the
///   points go round). Default `0.5`.
/// * `rotation_tol` — the rotation number has converged when its values
///   over the first half and over all the points differ by at most this
///   (turns). Default `0.01`.
/// * `max_denominator` — a rotation number within the convergence error of
///   `p/q` with `q ≤ max_denominator` is rational (phase locked: a periodic
///   orbit, not a torus). Default `12`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorusOptions {
    /// Fewest section points.
    pub min_points: usize,
    /// Shrink ratio of gaps and jumps.
    pub gap_ratio: f64,
    /// Largest angular gap (radians).
    pub max_gap: f64,
    /// Rotation-number convergence (turns).
    pub rotation_tol: f64,
    /// Largest small denominator.
    pub max_denominator: usize,
}

impl Default for TorusOptions {
    fn default() -> Self {
        Self {
            min_points: 64,
            gap_ratio: 0.8,
            max_gap: 0.5,
            rotation_tol: 0.01,
            max_denominator: 12,
        }
    }
}

impl TorusOptions {
    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option and its
    /// value.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        if self.min_points < 8 {
            return Err(AnalysisError::invalid(
                "min_points",
                self.min_points,
                "at least 8",
            ));
        }
        if !(self.gap_ratio > 0.0 && self.gap_ratio < 1.0) {
            return Err(AnalysisError::invalid(
                "gap_ratio",
                self.gap_ratio,
                "a fraction in (0, 1)",
            ));
        }
        require_positive("max_gap", self.max_gap)?;
        require_positive("rotation_tol", self.rotation_tol)?;
        if self.max_denominator == 0 {
            return Err(AnalysisError::invalid("max_denominator", 0, "at least 1"));
        }
        Ok(())
    }
}

/// Options of [`certified_orbit`](crate::certified_orbit).
///
/// # Options
/// * `classify` — the run and its evidence (λ1 ± σ, the 0-1 test, the
///   rule's `z`, `c` and `K*`). Its section is always kept. Default
///   [`ClassifyOptions::default`].
/// * `periodic` — the periodic certificate. Default
///   [`PeriodicCertifyOptions::default`].
/// * `torus` — the torus evidence. Default [`TorusOptions::default`].
/// * `second_exponent_window` — averaging time of the two-exponent run that
///   checks λ2 < 0 for a torus candidate (from the run's end state).
///   Default `1000`.
/// * `max_record` — `None`: one window, `classify.orbit.record`. `Some(R)`:
///   while the class is undecided, the run goes on from its end state with
///   the window doubled (and `align` as its transient), up to a window of
///   `R` (the unit of `record`); the window a class needed is then a result,
///   not a cost. Default `None`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifyOptions {
    /// The run and its evidence.
    pub classify: ClassifyOptions,
    /// The periodic certificate.
    pub periodic: PeriodicCertifyOptions,
    /// The torus evidence.
    pub torus: TorusOptions,
    /// Window of the λ2 run.
    pub second_exponent_window: f64,
    /// Longest window of the growing runs.
    pub max_record: Option<f64>,
}

impl Default for CertifyOptions {
    fn default() -> Self {
        Self {
            classify: ClassifyOptions::default(),
            periodic: PeriodicCertifyOptions::default(),
            torus: TorusOptions::default(),
            second_exponent_window: 1000.0,
            max_record: None,
        }
    }
}

impl CertifyOptions {
    /// The certified classification in one sentence, with its cut-offs, for
    /// captions and reports.
    pub fn describe(&self) -> String {
        let r = &self.classify.rule;
        let (z, c, k) = (r.sigma_factor, r.resolution, r.k_chaos);
        format!(
            "certified classes (tol = max({z}σ, {c}/T), T the window, {c}/T its resolution): \
             periodic k if Newton on P^k − id converged (residual ≤ {res:e}), k is minimal, every \
             |μ| < 1, the trajectory approaches the orbit at the rate max|μ| predicts and the λ1 \
             it implies is within tol of the measured one; chaotic if λ1 − {z}σ > {c}/T and \
             K ≥ {k}; quasi-periodic if |λ1| ≤ tol, K < {k}, the section lies on a closed curve \
             with an irrational rotation number and λ2 + {z}σ₂ < 0; otherwise undecided, with \
             its reason",
            res = self.periodic.residual_tol,
        )
    }

    /// Check every option for a system of dimension `n`.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option and its
    /// value.
    pub fn validate(&self, n: usize) -> Result<(), AnalysisError> {
        self.classify.validate(n)?;
        self.periodic.validate()?;
        self.torus.validate()?;
        require_positive("second_exponent_window", self.second_exponent_window)?;
        match self.max_record {
            Some(r) if !(r.is_finite() && r >= self.classify.orbit.record) => Err(
                AnalysisError::invalid("max_record", r, "finite and at least the record window"),
            ),
            _ => Ok(()),
        }
    }
}
