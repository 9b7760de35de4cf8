//! No verdict on a hair or on one point: the two margin rules of the
//! audit, each stated once here and applied by every evaluator they
//! concern.
//!
//! * **A share near its cut-off** ([`all_at_least`]): a verdict that
//!   compares shares `k/n` (of a sweep's values, of a plane's points) with
//!   a cut-off `c` is *fragile* when it would differ with every share moved
//!   by its binomial error, `2·√(c(1 − c)/n)` ([`SHARE_Z`] standard errors
//!   of the share of `n` independent draws whose chance is the cut-off),
//!   toward the cut-off. Neighbouring values of a sweep are not independent
//!   draws, so this is the smallest margin a reader would ask for, not the
//!   whole error.
//! * **One value of a sweep** ([`rests_on_one`]): a verdict on a sweep
//!   that changes when any one interior value is left out rests on that
//!   value and is *fragile*, naming it. The two ends of a range are not
//!   left out: they are the values the claims name ("at F = 0", "at the
//!   largest ζ").
//!
//! Both only mark the nominal verdict fragile (with the verdict the move
//! gives); they never change it. The cut-off moves of the sensitivity pass
//! ([`super::sensitivity`]) apply on top.

use super::verdict::{verdict_if, Verdict};
use crate::text::sig;

/// Standard errors of a share that a verdict needs between the share and
/// its cut-off: 2.
pub const SHARE_Z: f64 = 2.0;

/// `hits` of `of` values or points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Share {
    /// How many meet the test.
    pub hits: usize,
    /// How many there are.
    pub of: usize,
}

impl Share {
    /// `hits` of `of`.
    pub fn new(hits: usize, of: usize) -> Self {
        Self { hits, of }
    }

    /// `hits / of` (0 when there is nothing).
    pub fn value(self) -> f64 {
        if self.of == 0 {
            0.0
        } else {
            self.hits as f64 / self.of as f64
        }
    }

    /// The binomial margin at `cutoff`: `SHARE_Z·√(c(1 − c)/n)` (0 when
    /// there is nothing to count: no share, so no hair either).
    pub fn margin(self, cutoff: f64) -> f64 {
        if self.of == 0 {
            return 0.0;
        }
        SHARE_Z * (cutoff * (1.0 - cutoff) / self.of as f64).sqrt()
    }

    fn near(self, cutoff: f64) -> bool {
        (self.value() - cutoff).abs() < self.margin(cutoff)
    }
}

/// The verdict of "every share is at least `cutoff`", and where it would
/// differ with the shares moved by their binomial margin
/// ([`Share::margin`]) the move that flips it and the verdict it gives
/// (for [`super::Finding::fragile`]); `labels` name the shares.
pub fn all_at_least(
    shares: &[(String, Share)],
    cutoff: f64,
) -> (Verdict, Option<(String, Verdict)>) {
    let with = |d: f64| {
        shares
            .iter()
            .all(|(_, s)| s.value() + d * s.margin(cutoff) >= cutoff)
    };
    let nominal = shares.iter().all(|(_, s)| s.value() >= cutoff);
    let verdict = verdict_if(nominal);
    if with(1.0) == with(-1.0) {
        return (verdict, None);
    }
    let near: Vec<String> = shares
        .iter()
        .filter(|(_, s)| s.near(cutoff))
        .map(|(label, s)| {
            format!(
                "{label}{}{} of {} ({} %)",
                if label.is_empty() { "" } else { " " },
                s.hits,
                s.of,
                sig(100.0 * s.value(), 2)
            )
        })
        .collect();
    let margins: Vec<String> = shares
        .iter()
        .filter(|(_, s)| s.near(cutoff))
        .map(|(_, s)| format!("{} %", sig(100.0 * s.margin(cutoff), 2)))
        .collect();
    (
        verdict,
        Some((
            format!(
                "moving the share {} by its binomial error 2σ = {} toward the {} % cut-off",
                near.join(", "),
                margins.join(", "),
                sig(100.0 * cutoff, 2)
            ),
            verdict_if(!nominal),
        )),
    )
}

/// The first interior index `i` of a sweep of `n` values (`1..n − 1`)
/// whose leaving out changes the verdict `nominal` (`without(i)` is the
/// verdict without value `i`), with the flipped verdict; `name(i)` says
/// which value it is ("ωs = 2.04").
///
/// # Errors
/// `without`'s.
pub fn rests_on_one<E>(
    n: usize,
    nominal: bool,
    mut without: impl FnMut(usize) -> Result<bool, E>,
    name: impl Fn(usize) -> String,
) -> Result<Option<(String, Verdict)>, E> {
    for i in 1..n.saturating_sub(1) {
        if without(i)? != nominal {
            return Ok(Some((
                format!("leaving out the one value {} of the sweep", name(i)),
                verdict_if(!nominal),
            )));
        }
    }
    Ok(None)
}

/// What a test on a sweep decided: the verdict's test, the computed text,
/// the reason, and a margin rule's mark ([`all_at_least`]) if one applies.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    /// Whether the test passes.
    pub ok: bool,
    /// What the code computed.
    pub reproduced: String,
    /// The reason.
    pub reason: String,
    /// A margin rule's mark: the move and the verdict it gives.
    pub hair: Option<(String, Verdict)>,
}

impl From<(bool, String, String)> for Judged {
    fn from((ok, reproduced, reason): (bool, String, String)) -> Self {
        Self {
            ok,
            reproduced,
            reason,
            hair: None,
        }
    }
}

/// `xs` without its element `i`.
pub fn without<T: Clone>(xs: &[T], i: usize) -> Vec<T> {
    xs.iter()
        .enumerate()
        .filter(|&(j, _)| j != i)
        .map(|(_, x)| x.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(hits: usize, of: usize) -> Vec<(String, Share)> {
        vec![("plane".to_string(), Share::new(hits, of))]
    }

    #[test]
    fn a_share_within_two_binomial_errors_of_its_cutoff_is_fragile() {
        // 576 points at c = 0.5: 2σ = 2·√(0.25/576) = 1/24 ≈ 4.2 %
        assert!((Share::new(0, 576).margin(0.5) - 1.0 / 24.0).abs() < 1e-15);
        // 48 % is inside, 42 % and 55 % outside
        let (v, f) = all_at_least(&one(276, 576), 0.5);
        assert_eq!(v, Verdict::NotReproduced);
        let (by, then) = f.expect("48 % of 576 is on a hair");
        assert_eq!(then, Verdict::Reproduced);
        assert_eq!(
            by,
            "moving the share plane 276 of 576 (48 %) by its binomial error 2σ = 4.2 % toward the 50 % cut-off"
        );
        assert_eq!(
            all_at_least(&one(242, 576), 0.5),
            (Verdict::NotReproduced, None)
        );
        assert_eq!(
            all_at_least(&one(317, 576), 0.5),
            (Verdict::Reproduced, None)
        );
        // the hair: 50.5 % of 200 against 50 %
        assert_eq!(
            all_at_least(&one(101, 200), 0.5).1.map(|f| f.1),
            Some(Verdict::NotReproduced)
        );
        // 63 % of 8 against 50 %: 2σ = 35 %
        assert!(all_at_least(&one(5, 8), 0.5).1.is_some());
        // 100 % of 8: clear
        assert_eq!(all_at_least(&one(8, 8), 0.5), (Verdict::Reproduced, None));
        // nothing to count: never on a hair, never reproduced
        assert_eq!(all_at_least(&one(0, 0), 0.5).0, Verdict::NotReproduced);
    }

    #[test]
    fn every_share_must_pass_and_only_the_deciding_ones_count() {
        // one clear failure decides, whatever the other's margin
        let s = vec![
            ("a".to_string(), Share::new(276, 576)),
            ("b".to_string(), Share::new(242, 576)),
        ];
        assert_eq!(all_at_least(&s, 0.5), (Verdict::NotReproduced, None));
        // both on a hair below: fragile, both named
        let s = vec![
            ("a".to_string(), Share::new(276, 576)),
            ("b".to_string(), Share::new(280, 576)),
        ];
        let by = all_at_least(&s, 0.5).1.expect("fragile").0;
        assert!(
            by.contains("a 276 of 576 (48 %), b 280 of 576 (49 %)"),
            "{by}"
        );
        // one on a hair above, the other clear above: fragile
        let s = vec![
            ("a".to_string(), Share::new(300, 576)),
            ("b".to_string(), Share::new(400, 576)),
        ];
        assert_eq!(
            all_at_least(&s, 0.5).1.map(|f| f.1),
            Some(Verdict::NotReproduced)
        );
    }

    /// "some value is positive" on `xs`, and the value one left-out
    /// interior value decides, if any.
    fn any_positive(xs: &[bool]) -> Option<(String, Verdict)> {
        let any = |v: &[bool]| v.iter().any(|&x| x);
        rests_on_one(
            xs.len(),
            any(xs),
            |i| Ok::<_, ()>(any(&without(xs, i))),
            |i| format!("x = {i}"),
        )
        .unwrap()
    }

    #[test]
    fn a_verdict_that_one_interior_value_decides_rests_on_it() {
        // the only positive value is interior index 3: leaving it out flips
        assert_eq!(
            any_positive(&[false, false, false, true, false]),
            Some((
                "leaving out the one value x = 3 of the sweep".to_string(),
                Verdict::NotReproduced
            ))
        );
        // two positive values: no one value decides
        assert_eq!(any_positive(&[false, true, false, true, false]), None);
        // the ends are never left out
        assert_eq!(any_positive(&[true, false, false]), None);
    }
}
