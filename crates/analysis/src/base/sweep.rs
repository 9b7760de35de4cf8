//! Parameter sweeps: evaluate a computation at many parameter values, in
//! parallel when the values are independent, sequentially along a branch
//! when each value starts from the previous one's end state.
//!
//! # Determinism
//! [`sweep`] runs each value's computation independently on rayon and
//! returns results in input order, so the result is bitwise identical for
//! any thread count (provided the computation itself is deterministic,
//! which everything in this crate is). [`continuation`] is sequential by
//! nature; run several branches (directions, panels) in parallel with
//! [`rayon::join`] or [`sweep`] over branches.

use rayon::prelude::*;

use crate::base::control::{Cancelled, Control};

/// `n` evenly spaced values from `a` to `b` inclusive (`[a]` if `n == 1`,
/// empty if `n == 0`). The last value is exactly `b`.
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => vec![],
        1 => vec![a],
        _ => (0..n)
            .map(|i| {
                if i == n - 1 {
                    b
                } else {
                    a + (b - a) * i as f64 / (n - 1) as f64
                }
            })
            .collect(),
    }
}

/// Evaluate `f(i, values[i])` for every value, in parallel on the current
/// rayon pool; results in input order. The values may be of any `Copy`
/// type: parameter values, indices, pairs of them.
///
/// # Errors
/// [`Cancelled`] if the control's flag was set before every value finished.
pub fn sweep<V, T, F>(values: &[V], f: F, ctl: &Control<'_>) -> Result<Vec<T>, Cancelled>
where
    V: Copy + Sync,
    T: Send,
    F: Fn(usize, V) -> T + Sync,
{
    let out: Vec<Option<T>> = values
        .par_iter()
        .enumerate()
        .map(|(i, &v)| {
            if ctl.cancelled() {
                return None;
            }
            let r = f(i, v);
            ctl.tick();
            Some(r)
        })
        .collect();
    out.into_iter().collect::<Option<Vec<T>>>().ok_or(Cancelled)
}

/// Order in which a continuation walks the parameter values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Increasing index.
    Forward,
    /// Decreasing index.
    Backward,
}

/// Walk `values` in `direction`, each evaluation starting from the state
/// the previous one ended in: `f(i, values[i], start) -> (result, end)`.
/// The first value visited starts from `start`. Results are returned in
/// the order of `values` (not of the walk), so forward and backward sweeps
/// line up index by index.
///
/// # Errors
/// [`Cancelled`] if the control's flag was set before the walk finished.
pub fn continuation<V, T, S, F>(
    values: &[V],
    start: S,
    direction: Direction,
    mut f: F,
    ctl: &Control<'_>,
) -> Result<Vec<T>, Cancelled>
where
    V: Copy,
    F: FnMut(usize, V, S) -> (T, S),
{
    let order: Vec<usize> = match direction {
        Direction::Forward => (0..values.len()).collect(),
        Direction::Backward => (0..values.len()).rev().collect(),
    };
    let mut slots: Vec<Option<T>> = (0..values.len()).map(|_| None).collect();
    let mut state = start;
    for i in order {
        if ctl.cancelled() {
            return Err(Cancelled);
        }
        let (r, end) = f(i, values[i], state);
        slots[i] = Some(r);
        state = end;
        ctl.tick();
    }
    Ok(slots
        .into_iter()
        .map(|s| s.expect("every index visited"))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};

    #[test]
    fn linspace_hits_both_ends() {
        assert_eq!(linspace(0.0, 1.0, 5), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(linspace(0.5, 3.0, 1), vec![0.5]);
        assert!(linspace(0.0, 1.0, 0).is_empty());
        assert_eq!(*linspace(0.1, 0.3, 7).last().unwrap(), 0.3);
    }

    #[test]
    fn sweep_keeps_input_order_for_any_thread_count() {
        let values = linspace(0.0, 10.0, 257);
        let f = |i: usize, v: f64| (i, (v * 1.7).sin().powi(3));
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let four = rayon::ThreadPoolBuilder::new()
            .num_threads(4)
            .build()
            .unwrap();
        let a = one
            .install(|| sweep(&values, f, &Control::default()))
            .unwrap();
        let b = four
            .install(|| sweep(&values, f, &Control::default()))
            .unwrap();
        assert_eq!(a, b);
        assert!(a.iter().enumerate().all(|(i, r)| r.0 == i));
    }

    #[test]
    fn a_cancelled_sweep_returns_no_partial_result() {
        let flag = AtomicBool::new(true);
        let ctl = Control {
            cancel: Some(&flag),
            on_progress: None,
        };
        assert_eq!(sweep(&[1.0, 2.0], |_, v| v, &ctl), Err(Cancelled));
        assert_eq!(
            continuation(&[1.0, 2.0], 0.0, Direction::Forward, |_, v, s| (v, s), &ctl),
            Err(Cancelled)
        );
    }

    #[test]
    fn continuation_threads_state_and_returns_results_in_value_order() {
        let values = [1.0, 2.0, 3.0];
        // result = (value, state at start); state accumulates visited values
        let run = |d| {
            continuation(
                &values,
                0.0,
                d,
                |_, v, s: f64| ((v, s), s + v),
                &Control::default(),
            )
            .unwrap()
        };
        assert_eq!(
            run(Direction::Forward),
            vec![(1.0, 0.0), (2.0, 1.0), (3.0, 3.0)]
        );
        assert_eq!(
            run(Direction::Backward),
            vec![(1.0, 5.0), (2.0, 3.0), (3.0, 0.0)]
        );
    }

    #[test]
    fn progress_is_reported_once_per_value() {
        let n = std::sync::atomic::AtomicUsize::new(0);
        let tick = || {
            n.fetch_add(1, Ordering::Relaxed);
        };
        let ctl = Control {
            cancel: None,
            on_progress: Some(&tick),
        };
        sweep(&linspace(0.0, 1.0, 33), |_, v| v, &ctl).unwrap();
        assert_eq!(n.load(Ordering::Relaxed), 33);
    }
}
