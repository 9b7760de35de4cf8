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
        }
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
