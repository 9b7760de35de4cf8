//! The criteria the evaluators share, each written once, and the named
//! cut-offs ([`Knobs`]) that let the audit move every threshold and see
//! which verdicts hang on it.
//!
//! # Cut-offs and fragility
//! An evaluator asks for every threshold it compares with through
//! [`Knobs::cutoff`] (a name and its nominal value) and for statistical
//! data through [`Knobs::halved`]. The audit runs each evaluator once at the
//! nominal knobs, which records the names asked for, then again with each
//! cut-off moved by −25 % and +25 % ([`MOVES`]), and — if it read statistics —
//! with the averaging windows halved. A variant whose verdict changes under
//! any of these is *fragile*; the report says which move flips it.
//!
//! # One rule per criterion
//! * **escape** ([`escaped`]): a claim about the bounded motion from the
//!   stated initial condition is *not reproduced* by a variant whose
//!   trajectory escapes — the motion the claim describes does not exist.
//! * **chaos** ([`class_rule`]): chaotic means the certified class of
//!   [`analysis::certify`](mod@analysis::certify): λ1 − zσ > c/T *and* the
//!   0-1 test K ≥ K\* (a class re-read under moved cut-offs by
//!   [`analysis::decide`]); its three cut-offs are `sigma_factor`,
//!   `resolution` and `k_chaos`.
//! * **sign of an exponent** ([`sign`]): positive above max(zσ, c/T),
//!   negative below its negative, zero between (the same `sigma_factor` and
//!   `resolution`).
//! * **switching between the wells** ([`switching`]): at least
//!   `min_switches` passages between θ > θe/2 and θ < −θe/2, with
//!   irregular intervals (coefficient of variation above `switch_cv`).
//! * **a periodic window** ([`periodic_windows`]): a run of periodic
//!   values with chaotic runs on both sides.
//! * **onset** ([`onset`]): the first chaotic run of at least a given
//!   length after a periodic run (undecided values skipped over).
//! * **a hair and one point** (`audit/hair.rs`): a share within its
//!   binomial error of its cut-off, or a sweep verdict one interior value
//!   decides, is fragile.

use std::cell::RefCell;
use std::cmp::Ordering;

use analysis::{AttractorClass, ClassRule, Escape};
use model::{Variant, ESCAPE_RADIUS};

use super::verdict::{Finding, Verdict};
use crate::text::{num, sig};

/// The moves of every cut-off in the sensitivity check: −25 % and +25 %.
pub const MOVES: [f64; 2] = [0.75, 1.25];

/// Nominal `min_switches`: passages between the wells a switching run needs.
pub const MIN_SWITCHES: usize = 10;

/// Nominal `switch_cv`: the coefficient of variation of the intervals
/// between passages above which the switching is irregular.
pub const SWITCH_CV: f64 = 0.2;

/// Nominal `min_run_share`: the share of a sweep's values a chaotic run
/// must span to be an onset (at least 2 values).
pub const MIN_RUN_SHARE: f64 = 0.05;

/// The cut-offs and windows an evaluation runs with, and a record of what
/// it asked for.
#[derive(Debug, Default)]
pub struct Knobs {
    /// `(name, factor)`: the one cut-off moved, by this factor.
    moved: Option<(&'static str, f64)>,
    /// Statistics from half of the averaging window.
    halved: bool,
    /// Every cut-off asked for, with its nominal value, in order.
    used: RefCell<Vec<(&'static str, f64)>>,
    /// Whether statistics were asked for.
    statistical: RefCell<bool>,
    /// The cut-offs that are counts (shown rounded).
    counts: RefCell<Vec<&'static str>>,
    /// Spectra from this rung of the convergence ladder (index, name)
    /// instead of the reported setting.
    rung: Option<(usize, String)>,
    /// Whether integrated data that has a ladder was asked for.
    discretised: RefCell<bool>,
}

impl Knobs {
    /// Every cut-off at its nominal value, full windows.
    pub fn nominal() -> Self {
        Self::default()
    }

    /// Cut-off `name` moved by `factor`.
    pub fn moved(name: &'static str, factor: f64) -> Self {
        Self {
            moved: Some((name, factor)),
            ..Self::default()
        }
    }

    /// Nominal cut-offs, halved windows.
    pub fn halved_windows() -> Self {
        Self {
            halved: true,
            ..Self::default()
        }
    }

    /// Nominal cut-offs, the spectra of rung `index` (named `name`) of the
    /// convergence ladder.
    pub fn on_rung(index: usize, name: String) -> Self {
        Self {
            rung: Some((index, name)),
            ..Self::default()
        }
    }

    /// The rung of the convergence ladder to read spectra from (`None`:
    /// the reported setting); asking marks the evaluation as depending on
    /// the discretisation.
    pub fn rung(&self) -> Option<usize> {
        *self.discretised.borrow_mut() = true;
        self.rung.as_ref().map(|(i, _)| *i)
    }

    /// Whether data with a convergence ladder was asked for.
    pub fn is_discretised(&self) -> bool {
        *self.discretised.borrow()
    }

    /// Whether every cut-off, window and rung is the nominal one.
    pub fn is_nominal(&self) -> bool {
        self.moved.is_none() && !self.halved && self.rung.is_none()
    }

    /// The value of the cut-off `name` (nominally `nominal`).
    pub fn cutoff(&self, name: &'static str, nominal: f64) -> f64 {
        let mut used = self.used.borrow_mut();
        if !used.iter().any(|(n, _)| *n == name) {
            used.push((name, nominal));
        }
        match self.moved {
            Some((n, f)) if n == name => nominal * f,
            _ => nominal,
        }
    }

    /// An integer cut-off (a count), moved and rounded to the nearest
    /// whole number (at least 1).
    pub fn count(&self, name: &'static str, nominal: usize) -> usize {
        self.counts.borrow_mut().push(name);
        Self::round(self.cutoff(name, nominal as f64))
    }

    fn round(x: f64) -> usize {
        (x.round() as usize).max(1)
    }

    /// Whether statistics are to be taken from half of the window; asking
    /// marks the evaluation as statistical.
    pub fn halved(&self) -> bool {
        *self.statistical.borrow_mut() = true;
        self.halved
    }

    /// The cut-offs asked for so far, with their nominal values.
    pub fn used(&self) -> Vec<(&'static str, f64)> {
        self.used.borrow().clone()
    }

    /// Whether statistics were asked for.
    pub fn is_statistical(&self) -> bool {
        *self.statistical.borrow()
    }

    /// A description of the move, e.g. `k_chaos 0.5 → 0.375`.
    pub fn describe_move(&self) -> String {
        match self.moved {
            Some((n, f)) => {
                let nominal = self
                    .used
                    .borrow()
                    .iter()
                    .find(|(m, _)| *m == n)
                    .map_or(f64::NAN, |(_, v)| *v);
                if self.counts.borrow().contains(&n) {
                    format!(
                        "{n} {} → {}",
                        Self::round(nominal),
                        Self::round(nominal * f)
                    )
                } else {
                    format!("{n} {} → {}", num(nominal, 3), num(nominal * f, 3))
                }
            }
            None if self.halved => "averaging windows halved".into(),
            None if self.rung.is_some() => {
                format!(
                    "integrator {}",
                    self.rung.as_ref().map_or("", |(_, n)| n.as_str())
                )
            }
            None => "nominal".into(),
        }
    }
}

/// The attractor-class rule with its three cut-offs asked for by name.
pub fn class_rule(k: &Knobs) -> ClassRule {
    let d = crate::settings::class_rule();
    ClassRule {
        sigma_factor: k.cutoff("sigma_factor", d.sigma_factor),
        resolution: k.cutoff("resolution", d.resolution),
        k_chaos: k.cutoff("k_chaos", d.k_chaos),
    }
}

/// The sign of an exponent `l ± σ` averaged over `window`: positive above
/// `max(zσ, c/T)`, negative below its negative, zero between (the class
/// rule's `sigma_factor` and `resolution`).
pub fn sign(l: f64, sigma: f64, window: f64, k: &Knobs) -> Ordering {
    analysis::exponent_sign(l, sigma, window, &class_rule(k))
}

/// The escape rule: the claim is not reproduced by a variant whose
/// trajectory from the stated initial condition escapes.
pub fn escaped(v: Variant, e: &Escape<4>) -> Finding {
    escaped_at(v, e.t)
}

/// [`escaped`] from the escape time alone.
pub fn escaped_at(v: Variant, t: f64) -> Finding {
    let mut f = Finding::of(
        v,
        Verdict::NotReproduced,
        format!("escapes at t = {}", sig(t, 4)),
        format!(
            "the trajectory from the stated initial condition leaves |x| ≤ {ESCAPE_RADIUS} at t = {}: the bounded motion the claim describes does not exist",
            sig(t, 4)
        ),
    );
    f.start_escaped = true;
    f
}

/// Passages between `θ > θe/2` and `θ < −θe/2` (hysteresis, so noise near
/// 0 is not a switch) of a sampled run after `from`: their times.
pub fn switch_times(t: &[f64], theta: impl Iterator<Item = f64>, th_e: f64, from: f64) -> Vec<f64> {
    let mut side = 0i8;
    let mut times = Vec::new();
    for (t, th) in t.iter().zip(theta).filter(|(t, _)| **t >= from) {
        let s = if th > 0.5 * th_e {
            1
        } else if th < -0.5 * th_e {
            -1
        } else {
            0
        };
        if s != 0 && s != side {
            if side != 0 {
                times.push(*t);
            }
            side = s;
        }
    }
    times
}

/// The escape rule for a sweep whose every one of `n` values escapes
/// from `start` (e.g. "the stated initial condition").
pub fn all_escape(v: Variant, n: usize, what: &str, start: &str) -> Finding {
    Finding::of(
        v,
        Verdict::NotReproduced,
        "every value escapes",
        format!(
            "all {n} values of {what} escape from {start}: the bounded motion the claim describes does not exist"
        ),
    )
}

/// The switching criterion on passage times: `(ok, number of switches,
/// coefficient of variation of the intervals)`.
pub fn switching(times: &[f64], k: &Knobs) -> (bool, usize, f64) {
    let intervals: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let n = intervals.len().max(1) as f64;
    let mean = intervals.iter().sum::<f64>() / n;
    let cv =
        (intervals.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt() / mean.max(1e-300);
    let ok = times.len() >= k.count("min_switches", MIN_SWITCHES)
        && cv > k.cutoff("switch_cv", SWITCH_CV);
    (ok, times.len(), cv)
}

/// A maximal run of consecutive values of one class (periodic runs of any
/// period together).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassRun {
    /// The class name ([`AttractorClass::name`]).
    pub class: &'static str,
    /// First index.
    pub first: usize,
    /// Last index.
    pub last: usize,
}

impl ClassRun {
    /// Number of values it spans (never 0).
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.last - self.first + 1
    }
}

/// The runs of equal class names along a sweep.
pub fn class_runs(classes: &[AttractorClass]) -> Vec<ClassRun> {
    runs_of(classes, false)
}

/// The runs of equal classes among the decided values: undecided values
/// are skipped over (they neither break a run nor count in it), so a run
/// spans from its first to its last value of that class.
pub fn decided_runs(classes: &[AttractorClass]) -> Vec<ClassRun> {
    runs_of(classes, true)
}

fn runs_of(classes: &[AttractorClass], skip_undecided: bool) -> Vec<ClassRun> {
    let mut runs: Vec<ClassRun> = Vec::new();
    for (i, c) in classes.iter().enumerate() {
        if skip_undecided && c.is_undecided() {
            continue;
        }
        match runs.last_mut() {
            Some(r) if r.class == c.name() => r.last = i,
            _ => runs.push(ClassRun {
                class: c.name(),
                first: i,
                last: i,
            }),
        }
    }
    runs
}

/// Periodic windows: runs of periodic values with chaotic runs on both
/// sides (undecided values between are skipped over, never counted as
/// either).
pub fn periodic_windows(classes: &[AttractorClass]) -> Vec<ClassRun> {
    let runs = decided_runs(classes);
    runs.windows(3)
        .filter(|w| w[0].class == "chaotic" && w[1].class == "periodic" && w[2].class == "chaotic")
        .map(|w| w[1])
        .collect()
}

/// Onset: the first chaotic run (among the decided values) spanning at
/// least `min_len` values that follows a periodic run: the run (`None` if
/// there is none).
pub fn onset(classes: &[AttractorClass], min_len: usize) -> Option<ClassRun> {
    let runs = decided_runs(classes);
    runs.iter().enumerate().find_map(|(i, r)| {
        (r.class == "chaotic"
            && r.len() >= min_len
            && runs[..i].iter().any(|p| p.class == "periodic"))
        .then_some(*r)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_moved_cutoff_moves_and_is_recorded() {
        let k = Knobs::moved("k_chaos", 0.75);
        assert_eq!(k.cutoff("k_chaos", 0.5), 0.375);
        assert_eq!(k.cutoff("sigma_factor", 3.0), 3.0);
        assert_eq!(k.count("min_switches", 10), 10);
        assert_eq!(
            Knobs::moved("min_switches", 0.75).count("min_switches", 10),
            8
        );
        assert_eq!(
            k.used(),
            vec![
                ("k_chaos", 0.5),
                ("sigma_factor", 3.0),
                ("min_switches", 10.0)
            ]
        );
        assert_eq!(k.describe_move(), "k_chaos 0.5 → 0.375");
        assert!(!k.is_statistical());
        let h = Knobs::halved_windows();
        assert!(h.halved() && h.is_statistical());
    }

    #[test]
    fn windows_onsets_and_runs() {
        use AttractorClass::*;
        let p = Periodic { period: 1 };
        let u = Undecided(analysis::Undecided::ExponentWithoutZeroOne);
        let c = [p, p, u, Chaotic, Chaotic, p, p, u, Chaotic, QuasiPeriodic];
        assert_eq!(onset(&c, 2).map(|r| (r.first, r.last)), Some((3, 4)));
        assert_eq!(onset(&c, 3), None);
        assert_eq!(onset(&[u, Chaotic], 1), None);
        assert_eq!(onset(&[Chaotic, p], 1), None);
        // an undecided value inside a chaotic run does not break it
        assert_eq!(onset(&[p, Chaotic, u, Chaotic], 4), None);
        assert_eq!(
            onset(&[p, Chaotic, u, Chaotic], 3).map(|r| (r.first, r.last)),
            Some((1, 3))
        );
        let w = periodic_windows(&c);
        assert_eq!(w.len(), 1);
        assert_eq!((w[0].first, w[0].last), (5, 6));
        assert_eq!(class_runs(&c).len(), 7);
    }

    #[test]
    fn switching_needs_enough_irregular_passages() {
        let regular: Vec<f64> = (0..20).map(|i| i as f64).collect();
        assert!(!switching(&regular, &Knobs::nominal()).0);
        let irregular: Vec<f64> = (0..20).map(|i| (i * i) as f64 * 0.1 + i as f64).collect();
        assert!(switching(&irregular, &Knobs::nominal()).0);
        let th = [0.0, 1.0, -1.0, 0.1, 1.0, -1.0];
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(
            switch_times(&t, th.into_iter(), 1.0, 0.0),
            vec![2.0, 4.0, 5.0]
        );
    }
}
