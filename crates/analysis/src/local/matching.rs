//! How well two lists of complex numbers (e.g. computed and reported
//! eigenvalues) match, whatever their order.
//!
//! # Method
//! The bottleneck assignment: the smallest, over all one-to-one pairings,
//! of the largest distance `|a_i − b_π(i)|`. Exhaustive search over
//! permutations with branch-and-bound pruning (a partial pairing already
//! worse than the best complete one is abandoned): `O(n!)` in the worst
//! case, instant for the handful of eigenvalues of a small system.

use crate::local::eigen::Complex;

/// The smallest, over all pairings, of the largest distance between paired
/// complex numbers (`∞` if the lists differ in length, `0` for two empty
/// lists).
///
/// ```
/// use analysis::{match_distance, Complex};
/// let a = [Complex::new(1.0, 0.0), Complex::new(0.0, 2.0)];
/// let b = [Complex::new(0.0, 2.1), Complex::new(1.0, 0.0)];
/// assert!((match_distance(&a, &b) - 0.1).abs() < 1e-12);
/// ```
pub fn match_distance(a: &[Complex], b: &[Complex]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    fn go(a: &[Complex], b: &mut Vec<Complex>, worst: f64, best: &mut f64) {
        if worst >= *best {
            return;
        }
        let Some((first, rest)) = a.split_first() else {
            *best = worst;
            return;
        };
        for i in 0..b.len() {
            let z = b.swap_remove(i);
            let d = Complex::new(first.re - z.re, first.im - z.im).abs();
            go(rest, b, worst.max(d), best);
            b.push(z);
            let last = b.len() - 1;
            b.swap(i, last);
        }
    }
    let mut best = f64::INFINITY;
    go(a, &mut b.to_vec(), 0.0, &mut best);
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_answers() {
        let c = |re: f64, im: f64| Complex::new(re, im);
        assert_eq!(match_distance(&[], &[]), 0.0);
        assert_eq!(match_distance(&[c(1.0, 0.0)], &[]), f64::INFINITY);
        // the greedy pairing (1 with 1.5) would give 2.5; the best gives 1
        let a = [c(1.0, 0.0), c(2.0, 0.0)];
        let b = [c(1.5, 0.0), c(3.0, 0.0)];
        assert!((match_distance(&a, &b) - 1.0).abs() < 1e-15);
        let p = [c(0.0, 1.0), c(0.0, -1.0), c(-2.0, 0.0)];
        let q = [c(-2.0, 0.0), c(0.0, -1.0), c(0.0, 1.0)];
        assert_eq!(match_distance(&p, &q), 0.0);
    }
}
