//! The period of a sequence of section points (or of maxima), and runs of
//! equal labels along a sweep.
//!
//! # Method
//! [`detect_period`]: the smallest `n ≤ max_period` (with at least `n`
//! comparisons available) such that every point returns within
//! `tol · max(1, max_j |P_j|)` after `n` steps of the sequence, over the
//! whole sequence (a sup-norm test of `P_{j+n} = P_j`), and the label it
//! gives a run ([`OrbitLabel`]).

/// The cheap classification of one parameter value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OrbitLabel {
    /// The run left the escape bound (when and how: [`Orbit::escape`](crate::Orbit::escape)).
    Escaped,
    /// The section (or, for an autonomous system, the maxima sequence)
    /// repeats after `period` periods (maxima) within the tolerance.
    Periodic {
        /// The smallest period found.
        period: usize,
    },
    /// No period up to `max_period` within the tolerance: chaotic,
    /// quasi-periodic, of a longer period, or not yet converged.
    Aperiodic,
    /// Autonomous systems only: fewer than two maxima in the recording
    /// window (the component settled, e.g. at an equilibrium).
    Stationary,
}

impl OrbitLabel {
    /// The period, for a periodic label.
    pub fn period(&self) -> Option<usize> {
        match self {
            OrbitLabel::Periodic { period } => Some(*period),
            _ => None,
        }
    }

    /// True for [`OrbitLabel::Escaped`].
    pub fn is_escaped(&self) -> bool {
        matches!(self, OrbitLabel::Escaped)
    }

    /// Short name: `escaped`, `periodic`, `aperiodic`, `stationary`.
    pub fn name(&self) -> &'static str {
        match self {
            OrbitLabel::Escaped => "escaped",
            OrbitLabel::Periodic { .. } => "periodic",
            OrbitLabel::Aperiodic => "aperiodic",
            OrbitLabel::Stationary => "stationary",
        }
    }
}

impl std::fmt::Display for OrbitLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OrbitLabel::Periodic { period } => write!(f, "period {period}"),
            other => f.write_str(other.name()),
        }
    }
}

/// Smallest period of a sequence of points, and the return distance behind
/// the answer.
///
/// For `n = 1, 2, …, max_period` with `2n ≤ len` (at least `n`
/// comparisons), the relative return distance is
/// `d_n = max_j |P_{j+n} − P_j| / max(1, max_j |P_j|)` (Euclidean norm,
/// over the whole sequence). Returns `(Some(n), Some(d_n))` for the first
/// `n` with `d_n ≤ tol`, else `(None, Some(min_n d_n))`, or `(None, None)`
/// if the sequence is too short to compare anything.
pub fn detect_period<const M: usize>(
    points: &[[f64; M]],
    max_period: usize,
    tol: f64,
) -> (Option<usize>, Option<f64>) {
    let norm = |v: &[f64; M]| v.iter().map(|c| c * c).sum::<f64>().sqrt();
    let scale = points.iter().map(norm).fold(1.0, f64::max);
    let mut closest: Option<f64> = None;
    for n in 1..=max_period.min(points.len() / 2) {
        let d = (0..points.len() - n)
            .map(|j| {
                let (a, b) = (&points[j + n], &points[j]);
                (0..M)
                    .map(|i| (a[i] - b[i]) * (a[i] - b[i]))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0, f64::max)
            / scale;
        if d <= tol {
            return (Some(n), Some(d));
        }
        closest = Some(closest.map_or(d, |c: f64| c.min(d)));
    }
    (None, closest)
}

/// A maximal run of consecutive values with the same kind of label (and,
/// for periodic labels, the same period).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelRun {
    /// Index of the first value of the run.
    pub first: usize,
    /// Index of the last value of the run (inclusive).
    pub last: usize,
    /// The label.
    pub label: OrbitLabel,
}

/// Compress per-value labels into runs, e.g. to read off a period-doubling
/// sequence `period 1 → period 2 → period 4` along a sweep. Escape times
/// are ignored when comparing labels.
pub fn label_runs<'a>(labels: impl IntoIterator<Item = &'a OrbitLabel>) -> Vec<LabelRun> {
    let same = |a: &OrbitLabel, b: &OrbitLabel| a == b;
    let mut runs: Vec<LabelRun> = Vec::new();
    for (i, l) in labels.into_iter().enumerate() {
        match runs.last_mut() {
            Some(r) if same(&r.label, l) => r.last = i,
            _ => runs.push(LabelRun {
                first: i,
                last: i,
                label: *l,
            }),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn label_runs_compress() {
        use OrbitLabel::*;
        let labels = [
            Periodic { period: 1 },
            Periodic { period: 1 },
            Periodic { period: 2 },
            Escaped,
            Escaped,
            Aperiodic,
        ];
        let runs = label_runs(&labels);
        let spans: Vec<(usize, usize, &str)> = runs
            .iter()
            .map(|r| (r.first, r.last, r.label.name()))
            .collect();
        assert_eq!(
            spans,
            vec![
                (0, 1, "periodic"),
                (2, 2, "periodic"),
                (3, 4, "escaped"),
                (5, 5, "aperiodic")
            ]
        );
    }
}
