//! Eigenvalue matching: how far apart two lists of complex numbers are
//! under the best pairing. Generic (no model types), so it can move to
//! `analysis`.

use analysis::Complex;

/// The smallest, over all pairings, of the largest distance between paired
/// complex numbers (`∞` if the lists differ in length).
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
