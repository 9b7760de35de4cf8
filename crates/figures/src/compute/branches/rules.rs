//! The rules the audit and the bifurcations table apply to a cascade: when
//! a bifurcation is a loss of stability of a stable orbit, and the chains
//! of successive doublings that each are.

use analysis::{BifurcationKind, Complex};

use super::CascadeRun;

/// The nominal margin of [`loses_stability`] (the audit moves it as its
/// cut-off `unit_margin`; the table uses it as is).
pub const UNIT_MARGIN: f64 = 1e-3;

/// Whether a bifurcation with critical multiplier `critical` (and, for a
/// Neimark–Sacker point, its conjugate) is where a *stable* orbit loses
/// its stability: every other multiplier strictly inside the unit circle,
/// `|μ| ≤ 1 − margin`. A doubling of an already unstable orbit (a saddle)
/// is not.
pub fn loses_stability(
    kind: BifurcationKind,
    critical: &Complex,
    multipliers: &[Complex],
    margin: f64,
) -> bool {
    let skip = if kind == BifurcationKind::NeimarkSacker {
        2
    } else {
        1
    };
    let mut rest: Vec<&Complex> = multipliers.iter().collect();
    let d = |z: &Complex| {
        let a = (z.re - critical.re).hypot(z.im - critical.im);
        let b = (z.re - critical.re).hypot(z.im + critical.im);
        a.min(b)
    };
    rest.sort_by(|x, y| d(x).total_cmp(&d(y)));
    rest.iter().skip(skip).all(|z| z.abs() <= 1.0 - margin)
}

/// The chains of successive doublings in a cascade that are each a loss
/// of stability (`(period, value, loses)` as [`CascadeRun::judged`]), as
/// `(first period, values)`: the maximal runs of consecutive losing
/// doublings with periods `k, 2k, 4k, …`.
pub fn doubling_chains(judged: &[(usize, f64, bool)]) -> Vec<(usize, Vec<f64>)> {
    let mut chains: Vec<(usize, Vec<f64>)> = Vec::new();
    let mut last: Option<usize> = None;
    for &(k, p, loses) in judged {
        if !loses {
            last = None;
            continue;
        }
        match (last, chains.last_mut()) {
            (Some(prev), Some(ch)) if k == 2 * prev => ch.1.push(p),
            _ => chains.push((k, vec![p])),
        }
        last = Some(k);
    }
    chains
}

impl CascadeRun {
    /// Each doubling as `(period that doubles, value, whether it is a loss
    /// of stability by [`loses_stability`] with `margin`)`.
    pub fn judged(&self, margin: f64) -> Vec<(usize, f64, bool)> {
        self.points
            .iter()
            .map(|b| {
                (
                    b.orbit.period,
                    b.p,
                    loses_stability(b.kind, &b.critical, &b.orbit.multipliers, margin),
                )
            })
            .collect()
    }
}
