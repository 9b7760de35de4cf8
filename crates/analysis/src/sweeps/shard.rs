//! Splitting a list of `n` independent points into `N` shards that a batch
//! scheduler runs apart (a SLURM job array, HTCondor, GNU parallel), and
//! merging the shards' results back into the list.
//!
//! * [`Shard`] is `K/N` (1-based, `1 ≤ K ≤ N`): shard `K` of `N` covers the
//!   contiguous, balanced range [`Shard::range`] of the points, `⌊(K−1)n/N⌋
//!   .. ⌊Kn/N⌋`: the ranges of `1/N … N/N` tile `0..n` in order, and their
//!   lengths differ by at most one.
//! * [`merge`] takes the parts (each with its header, its shard, the range
//!   it says it covers and its points) and checks the set before it returns
//!   the points in order: every part's header equal to the first's, every
//!   part of the same `N`, no shard twice, none missing, each covering
//!   exactly its range with one point per index. Every error names the
//!   part(s) by the label the caller gave them (a file name, say).
//!
//! This module is data only: reading and writing shard files is the
//! caller's (the file format of the planes lives in the xtask).

use std::fmt;
use std::ops::Range;
use std::str::FromStr;

/// Shard `index` of `count` (1-based), written `K/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Shard {
    /// `K`, from 1.
    pub index: usize,
    /// `N`, at least 1.
    pub count: usize,
}

impl Shard {
    /// `1/1`: everything.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// `K/N`, checked: `N ≥ 1` and `1 ≤ K ≤ N`.
    ///
    /// # Errors
    /// [`ShardError::ZeroCount`] or [`ShardError::IndexOutOfRange`].
    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 {
            return Err(ShardError::ZeroCount);
        }
        if index == 0 || index > count {
            return Err(ShardError::IndexOutOfRange { index, count });
        }
        Ok(Shard { index, count })
    }

    /// Parse `K/N` (spaces around the numbers allowed).
    ///
    /// # Errors
    /// [`ShardError::Syntax`] naming the text, or the errors of
    /// [`Shard::new`].
    pub fn parse(text: &str) -> Result<Shard, ShardError> {
        let syntax = || ShardError::Syntax {
            text: text.to_string(),
        };
        let (k, n) = text.split_once('/').ok_or_else(syntax)?;
        let num = |s: &str| {
            let s = s.trim();
            if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
                return Err(syntax());
            }
            s.parse::<usize>().map_err(|_| syntax())
        };
        Shard::new(num(k)?, num(n)?)
    }

    /// The points of this shard among `n`: `⌊(K−1)n/N⌋ .. ⌊Kn/N⌋`
    /// (contiguous, balanced, in order; empty if `N > n` and this shard
    /// gets none).
    pub fn range(&self, n: usize) -> Range<usize> {
        let at = |k: usize| ((k as u128 * n as u128) / self.count as u128) as usize;
        at(self.index - 1)..at(self.index)
    }

    /// Whether this is `1/1`.
    pub fn is_whole(&self) -> bool {
        self.count == 1
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ShardError;
    fn from_str(s: &str) -> Result<Shard, ShardError> {
        Shard::parse(s)
    }
}

/// One shard's result, as [`merge`] takes it.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardPart<H, P> {
    /// How errors name this part (e.g. its file name).
    pub label: String,
    /// Everything the shards must agree on (settings, grid, revision, …).
    pub header: H,
    /// Which shard it is.
    pub shard: Shard,
    /// The indices it says it covers.
    pub range: Range<usize>,
    /// Its points, one per index of `range`, in order.
    pub points: Vec<P>,
}

/// Why a shard spec or a set of shards is refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ShardError {
    /// Not of the form `K/N` with whole numbers.
    Syntax {
        /// The text.
        text: String,
    },
    /// `N = 0`.
    ZeroCount,
    /// `K` outside `1..=N`.
    IndexOutOfRange {
        /// `K`.
        index: usize,
        /// `N`.
        count: usize,
    },
    /// No parts were given.
    NoParts,
    /// A part's header differs from the first part's.
    HeaderMismatch {
        /// The first part.
        first: String,
        /// The part that differs.
        part: String,
        /// What differs.
        difference: String,
    },
    /// Two parts of different `N`.
    CountMismatch {
        /// The first part.
        first: String,
        /// Its `N`.
        expected: usize,
        /// The part of another `N`.
        part: String,
        /// Its `N`.
        found: usize,
    },
    /// The same shard twice.
    Duplicate {
        /// The shard.
        shard: Shard,
        /// The first part that is it.
        first: String,
        /// The second.
        second: String,
    },
    /// Shards of `1/N … N/N` that no part is.
    Missing {
        /// The missing shards, in order.
        shards: Vec<Shard>,
    },
    /// A part covers another range than its shard's.
    WrongRange {
        /// The part.
        part: String,
        /// Its shard.
        shard: Shard,
        /// The shard's range.
        expected: Range<usize>,
        /// The range the part says it covers.
        found: Range<usize>,
    },
    /// A part holds another number of points than its range.
    WrongLength {
        /// The part.
        part: String,
        /// Points its range needs.
        expected: usize,
        /// Points it holds.
        found: usize,
    },
}

impl fmt::Display for ShardError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShardError::Syntax { text } => write!(
                f,
                "shard `{text}`: expected K/N with whole numbers, e.g. 3/8"
            ),
            ShardError::ZeroCount => write!(f, "shard K/N: N must be at least 1"),
            ShardError::IndexOutOfRange { index, count } => {
                write!(f, "shard {index}/{count}: K must be in 1..={count}")
            }
            ShardError::NoParts => write!(f, "no shards to merge"),
            ShardError::HeaderMismatch {
                first,
                part,
                difference,
            } => write!(f, "{part} does not belong with {first}: {difference}"),
            ShardError::CountMismatch {
                first,
                expected,
                part,
                found,
            } => write!(
                f,
                "{part} is a shard of {found}, {first} of {expected}: shards of one split only"
            ),
            ShardError::Duplicate {
                shard,
                first,
                second,
            } => write!(f, "shard {shard} given twice: {first} and {second}"),
            ShardError::Missing { shards } => {
                let list: Vec<String> = shards.iter().map(Shard::to_string).collect();
                write!(f, "missing shard(s): {}", list.join(", "))
            }
            ShardError::WrongRange {
                part,
                shard,
                expected,
                found,
            } => write!(
                f,
                "{part}: shard {shard} covers points {}..{}, the part says {}..{} (overlapping or \
                 cut from another split)",
                expected.start, expected.end, found.start, found.end
            ),
            ShardError::WrongLength {
                part,
                expected,
                found,
            } => write!(
                f,
                "{part}: {found} points where its range has {expected} (truncated or padded)"
            ),
        }
    }
}

impl std::error::Error for ShardError {}

/// Check the set of `parts` over `n` points and return the common header
/// and the points in order (see the [module docs](self)). Headers are
/// compared by `difference(first, other)`: `None` if they agree, else what
/// differs (named in [`ShardError::HeaderMismatch`]).
///
/// # Errors
/// The first problem found, in this order: [`ShardError::NoParts`], a
/// header differing from the first part's, an `N` differing from the
/// first's, a duplicated shard, missing shards, a part whose range is not
/// its shard's, a part whose number of points is not its range's.
pub fn merge_with<H, P>(
    parts: Vec<ShardPart<H, P>>,
    n: usize,
    difference: impl Fn(&H, &H) -> Option<String>,
) -> Result<(H, Vec<P>), ShardError> {
    let Some(first) = parts.first() else {
        return Err(ShardError::NoParts);
    };
    for p in &parts[1..] {
        if let Some(d) = difference(&first.header, &p.header) {
            return Err(ShardError::HeaderMismatch {
                first: first.label.clone(),
                part: p.label.clone(),
                difference: d,
            });
        }
    }
    let count = first.shard.count;
    for p in &parts[1..] {
        if p.shard.count != count {
            return Err(ShardError::CountMismatch {
                first: first.label.clone(),
                expected: count,
                part: p.label.clone(),
                found: p.shard.count,
            });
        }
    }
    let mut by_index: Vec<Option<usize>> = vec![None; count];
    for (i, p) in parts.iter().enumerate() {
        let slot = &mut by_index[p.shard.index - 1];
        if let Some(j) = *slot {
            return Err(ShardError::Duplicate {
                shard: p.shard,
                first: parts[j].label.clone(),
                second: p.label.clone(),
            });
        }
        *slot = Some(i);
    }
    let missing: Vec<Shard> = (1..=count)
        .filter(|k| by_index[k - 1].is_none())
        .map(|index| Shard { index, count })
        .collect();
    if !missing.is_empty() {
        return Err(ShardError::Missing { shards: missing });
    }
    for p in &parts {
        let expected = p.shard.range(n);
        if p.range != expected {
            return Err(ShardError::WrongRange {
                part: p.label.clone(),
                shard: p.shard,
                expected,
                found: p.range.clone(),
            });
        }
        if p.points.len() != expected.len() {
            return Err(ShardError::WrongLength {
                part: p.label.clone(),
                expected: expected.len(),
                found: p.points.len(),
            });
        }
    }
    let mut slots: Vec<Option<ShardPart<H, P>>> = parts.into_iter().map(Some).collect();
    let mut header = None;
    let mut points = Vec::with_capacity(n);
    for i in by_index.into_iter().flatten() {
        let part = slots[i].take().expect("each part once");
        header.get_or_insert(part.header);
        points.extend(part.points);
    }
    Ok((header.expect("at least one part"), points))
}

/// [`merge_with`] comparing headers by `==` (the difference reported as
/// "the headers differ").
///
/// # Errors
/// As [`merge_with`].
pub fn merge<H: PartialEq, P>(
    parts: Vec<ShardPart<H, P>>,
    n: usize,
) -> Result<(H, Vec<P>), ShardError> {
    merge_with(parts, n, |a, b| {
        (a != b).then(|| "the headers differ".into())
    })
}
