//! How a seed's period-1 orbit changes as the parameter grows (where it
//! first loses stability, how its forward branch ends), and whether some
//! continued orbit is stable at a value: the readings the bifurcations
//! table and the audit share, with their sentences.

use analysis::{BifurcationKind, Complex, Direction, StopReason};

use super::continuation::stop_text;
use super::{Origin, PanelBranches, SeedSource};
use crate::text::{complex, sig};

/// How the period-1 orbit of a seed changes as the parameter grows: where
/// (and by which bifurcation) it first stops being stable along the
/// forward continuation, and how that branch ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Period1Course {
    /// Where Newton started.
    pub source: SeedSource,
    /// The seed value.
    pub seed_value: f64,
    /// Whether the orbit is stable at the seed.
    pub stable_at_seed: bool,
    /// The first loss of stability along the forward continuation: the
    /// located point (kind, value, critical multiplier), if located; the
    /// parameter of the first unstable branch point otherwise.
    pub lost: Option<Loss>,
    /// The largest parameter the forward branch reaches.
    pub p_max: f64,
    /// Why the forward branch stopped.
    pub stop: StopReason<4>,
}

/// A loss of stability of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Loss {
    /// The bifurcation located there, if one was.
    pub kind: Option<BifurcationKind>,
    /// The parameter.
    pub p: f64,
    /// The critical multiplier, if located.
    pub critical: Option<Complex>,
}

impl Loss {
    /// "a period doubling at F = 0.273 (μ = −1)".
    pub fn describe(&self, sym: &str) -> String {
        match (self.kind, self.critical) {
            (Some(k), Some(mu)) => format!(
                "a {k} at {sym} = {} (critical multiplier {})",
                sig(self.p, 5),
                complex(&mu, 4)
            ),
            _ => format!(
                "between branch points, first unstable at {sym} = {} (not located)",
                sig(self.p, 5)
            ),
        }
    }
}

impl PanelBranches {
    /// The course of the period-1 orbit of the seed from `source` (the
    /// first seed if `None`) along its forward continuation.
    pub fn period1_course(&self, source: Option<SeedSource>) -> Option<Period1Course> {
        let seed_index = match source {
            Some(src) => self.seeds.iter().position(|s| s.source == src)?,
            None => (!self.seeds.is_empty()).then_some(0)?,
        };
        let seed = &self.seeds[seed_index];
        let ci = self.curves.iter().position(|c| {
            c.origin
                == Origin::Seed {
                    seed: seed_index,
                    direction: Direction::Forward,
                }
        })?;
        let c = &self.curves[ci];
        let pts = &c.branch.points;
        let lost = pts.windows(2).find_map(|w| {
            (w[0].orbit.stable && !w[1].orbit.stable).then(|| {
                let (a, b) = (w[0].p.min(w[1].p), w[0].p.max(w[1].p));
                // a fold lies beyond both points of its step (the parameter
                // turns there): the nearest located point within a few
                // step widths
                let slack = 10.0 * (b - a) + 1e-4 * a.abs().max(1.0);
                let dist = |q: f64| (a - q).max(q - b).max(0.0);
                let located = c
                    .branch
                    .bifurcations
                    .iter()
                    .filter(|bf| dist(bf.p) <= slack)
                    .min_by(|x, y| dist(x.p).total_cmp(&dist(y.p)));
                match located {
                    Some(bf) => Loss {
                        kind: Some(bf.kind),
                        p: bf.p,
                        critical: Some(bf.critical),
                    },
                    None => Loss {
                        kind: None,
                        p: w[1].p,
                        critical: None,
                    },
                }
            })
        });
        Some(Period1Course {
            source: seed.source,
            seed_value: seed.value,
            stable_at_seed: seed.orbit.stable,
            lost,
            p_max: pts.iter().map(|p| p.p).fold(f64::NEG_INFINITY, f64::max),
            stop: c.branch.stop.clone(),
        })
    }

    /// Whether some continued period-`k` orbit is stable at `p`: two
    /// consecutive stable points of a branch bracket `p`.
    pub fn stable_orbit_near(&self, p: f64, k: usize) -> bool {
        self.curves
            .iter()
            .filter(|c| c.branch.period == k)
            .any(|c| {
                c.branch.points.windows(2).any(|w| {
                    w[0].orbit.stable
                        && w[1].orbit.stable
                        && w[0].p.min(w[1].p) <= p
                        && p <= w[0].p.max(w[1].p)
                })
            })
    }
}

/// How the forward branch of a seed ended, as text.
fn branch_end(c: &Period1Course, s: &str) -> String {
    match &c.stop {
        StopReason::RangeEnd { p } => format!(
            "continues to the range end {s} = {} (no escape of the branch)",
            sig(*p, 4)
        ),
        StopReason::Escaped(_) => format!(
            "ends where the corrector's trajectory escapes (after {s} = {})",
            sig(c.p_max, 5)
        ),
        other => format!(
            "ends ({}) with {s} at most {}",
            stop_text(other),
            sig(c.p_max, 5)
        ),
    }
}

/// The course of a period-1 orbit, in one sentence.
pub fn course_text(c: &Period1Course, s: &str) -> String {
    let start = format!(
        "the period-1 orbit from {} ({}stable at {s} = {})",
        c.source.describe(),
        if c.stable_at_seed { "" } else { "un" },
        sig(c.seed_value, 4)
    );
    match (&c.lost, c.stable_at_seed) {
        (_, false) => format!("{start} {}", branch_end(c, s)),
        (Some(l), true) => format!(
            "{start} loses stability at {}; beyond it the branch {}",
            l.describe(s),
            branch_end(c, s)
        ),
        (None, true) => format!("{start} stays stable; the branch {}", branch_end(c, s)),
    }
}
