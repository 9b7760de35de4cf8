//! The verdict on one claim under one reading, and a finding: the verdict
//! with what the code computed and the reason in one line.

use model::Variant;

/// The outcome of checking one claim under one reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Verdict {
    /// Agrees within tolerance, or the qualitative test passes.
    Reproduced,
    /// Does not.
    NotReproduced,
    /// The paper's own statements disagree.
    Inconsistent,
    /// The claim presupposes what the variant lacks.
    NotApplicable,
    /// Nothing to compute.
    NotCheckable,
}

impl Verdict {
    /// Every verdict, in report order.
    pub const ALL: [Verdict; 5] = [
        Verdict::Reproduced,
        Verdict::NotReproduced,
        Verdict::Inconsistent,
        Verdict::NotApplicable,
        Verdict::NotCheckable,
    ];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "not reproduced",
            Verdict::Inconsistent => "inconsistent",
            Verdict::NotApplicable => "not applicable",
            Verdict::NotCheckable => "not checkable",
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One verdict with its evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// The variant, or `None` for a statement of the paper about itself.
    pub variant: Option<Variant>,
    /// What the code computes, as text (with uncertainty where statistical).
    pub reproduced: String,
    /// The verdict.
    pub verdict: Verdict,
    /// One line built from the computed numbers.
    pub reason: String,
    /// The first move of a cut-off (or of the window) that changes the
    /// verdict, and the verdict it gives then; `None`: robust.
    pub fragile: Option<(String, Verdict)>,
    /// Whether the verdict rests on the variant's run from the stated
    /// initial condition at Table 1 escaping (set by
    /// [`super::criteria::escaped`]): the claim is then read a second time
    /// on the variant's bounded attractor, if it has one.
    pub start_escaped: bool,
    /// The same claim read from a point of the variant's bounded Table 1
    /// attractor ([`super::Context::attractor_start`]), where
    /// [`Finding::start_escaped`].
    pub on_attractor: Option<Box<Finding>>,
}

impl Finding {
    /// A finding for `variant`.
    pub fn of(
        variant: Variant,
        verdict: Verdict,
        reproduced: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            variant: Some(variant),
            reproduced: reproduced.into(),
            verdict,
            reason: reason.into(),
            fragile: None,
            start_escaped: false,
            on_attractor: None,
        }
    }

    /// This finding marked fragile by `by` (a margin rule of
    /// `audit/hair.rs`: the move and the verdict it gives), if any.
    #[must_use]
    pub fn fragile_by(mut self, by: Option<(String, Verdict)>) -> Self {
        if self.fragile.is_none() {
            self.fragile = by;
        }
        self
    }

    /// A variant-independent finding.
    pub fn paper(
        verdict: Verdict,
        reproduced: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            variant: None,
            reproduced: reproduced.into(),
            verdict,
            reason: reason.into(),
            fragile: None,
            start_escaped: false,
            on_attractor: None,
        }
    }
}

/// What an evaluator returns: its findings, or the error of a
/// computation it needed.
pub type Findings = Result<Vec<Finding>, crate::error::FigureError>;

/// `Reproduced` if `ok`, else `NotReproduced`.
pub fn verdict_if(ok: bool) -> Verdict {
    if ok {
        Verdict::Reproduced
    } else {
        Verdict::NotReproduced
    }
}

/// What a finding counts as in the audit's summary, each kind one thing:
/// a finding whose run from the stated initial condition escapes counts by
/// its verdict on the variant's attractor ([`Finding::on_attractor`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Tally {
    /// Reproduced, from the stated initial condition.
    Reproduced,
    /// Not reproduced where the variant's motion exists: from the stated
    /// initial condition when its run stays bounded, else on the attractor
    /// as well (or the variant has no bounded attractor).
    NotReproduced,
    /// Not reproduced from the stated initial condition, which escapes,
    /// but reproduced on the variant's bounded attractor.
    OnlyFromStart,
    /// The paper's own statements disagree.
    Inconsistent,
    /// The claim's premise is absent.
    NotApplicable,
    /// Nothing to compute.
    NotCheckable,
}

impl Tally {
    /// Every kind, in report order.
    pub const ALL: [Tally; 6] = [
        Tally::Reproduced,
        Tally::NotReproduced,
        Tally::OnlyFromStart,
        Tally::Inconsistent,
        Tally::NotApplicable,
        Tally::NotCheckable,
    ];

    /// Lower-case name, as in the summary's columns.
    pub fn name(self) -> &'static str {
        match self {
            Tally::Reproduced => "reproduced",
            Tally::NotReproduced => "not reproduced",
            Tally::OnlyFromStart => "fails only from the stated initial condition",
            Tally::Inconsistent => "inconsistent",
            Tally::NotApplicable => "not applicable",
            Tally::NotCheckable => "not checkable",
        }
    }

    fn of(v: Verdict) -> Tally {
        match v {
            Verdict::Reproduced => Tally::Reproduced,
            Verdict::NotReproduced => Tally::NotReproduced,
            Verdict::Inconsistent => Tally::Inconsistent,
            Verdict::NotApplicable => Tally::NotApplicable,
            Verdict::NotCheckable => Tally::NotCheckable,
        }
    }
}

impl Finding {
    /// What this finding counts as ([`Tally`]).
    pub fn tally(&self) -> Tally {
        match &self.on_attractor {
            Some(g) if g.verdict == Verdict::Reproduced => Tally::OnlyFromStart,
            Some(g) => Tally::of(g.verdict),
            None => Tally::of(self.verdict),
        }
    }

    /// Whether this finding, or its reading on the attractor, is fragile.
    pub fn is_fragile(&self) -> bool {
        self.fragile.is_some()
            || self
                .on_attractor
                .as_ref()
                .is_some_and(|g| g.fragile.is_some())
    }
}
