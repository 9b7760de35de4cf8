//! What an audit found: every claim with its findings, the cut-offs its
//! rule used and whether it read statistics or discretised numbers; and the
//! counts and the ranking of the variants.

use model::Variant;

use super::verdict::{Finding, Tally, Verdict};
use crate::ledger::{Claim, ClaimKind};
use crate::settings::Quality;

/// One claim with its findings.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimResult {
    /// The claim, as in the ledger.
    pub claim: Claim,
    /// Its rule (the evaluator's).
    pub rule: &'static str,
    /// The cut-offs the rule used, with their nominal values.
    pub cutoffs: Vec<(&'static str, f64)>,
    /// Whether it read averaged statistics (and was re-run with the
    /// windows halved).
    pub statistical: bool,
    /// Whether it read integrated numbers that have a convergence ladder
    /// (and was re-run on every other rung).
    pub discretised: bool,
    /// Its findings.
    pub findings: Vec<Finding>,
}

impl ClaimResult {
    /// Whether the claim tells the bounded variants apart: their robust
    /// verdicts are not all the same. A claim every bounded variant passes,
    /// or fails, alike (an identity such as the divergence) does not rank
    /// them; neither does one that only an escaping variant fails.
    pub fn discriminates(&self, bounded: &[Variant]) -> bool {
        if self.claim.kind == ClaimKind::Finding {
            return false;
        }
        let v: Vec<(Verdict, bool)> = self
            .findings
            .iter()
            .filter(|f| f.variant.is_some_and(|v| bounded.contains(&v)))
            .map(|f| (f.verdict, f.fragile.is_none()))
            .collect();
        v.windows(2).any(|w| w[0] != w[1])
    }
}

/// A whole audit.
#[derive(Debug, Clone, PartialEq)]
pub struct Audit {
    /// Resolution of the statistical computations.
    pub quality: Quality,
    /// The parameters and initial condition (the paper's unless
    /// overridden).
    pub inputs: model::Inputs,
    /// Every claim, in ledger order.
    pub results: Vec<ClaimResult>,
    /// The variants whose long run from the stated initial condition stays
    /// bounded (the ones a claim must tell apart to rank them).
    pub bounded: Vec<Variant>,
}

impl Audit {
    /// The findings on the paper's claims (not on this reproduction's own
    /// findings, ledger kind `finding`, which are never counted).
    fn claim_findings(&self) -> impl Iterator<Item = &Finding> {
        self.results
            .iter()
            .filter(|r| r.claim.kind != ClaimKind::Finding)
            .flat_map(|r| &r.findings)
    }

    /// Number of robust findings of kind `tally` for `variant` (`None`:
    /// the variant-independent ones) on the paper's claims; fragile
    /// findings are counted apart ([`Audit::fragile`]).
    pub fn count(&self, variant: Option<Variant>, tally: Tally) -> usize {
        self.claim_findings()
            .filter(|f| f.variant == variant && f.tally() == tally && !f.is_fragile())
            .count()
    }

    /// Number of fragile findings for `variant`.
    pub fn fragile(&self, variant: Option<Variant>) -> usize {
        self.claim_findings()
            .filter(|f| f.variant == variant && f.is_fragile())
            .count()
    }

    /// The paper's statements that disagree with others of its own: each
    /// claim with its variant-independent finding whose verdict is
    /// *inconsistent*, in ledger order (the summary lists them, the
    /// executive summary links them).
    pub fn against_itself(&self) -> impl Iterator<Item = (&ClaimResult, &Finding)> {
        self.results.iter().flat_map(|r| {
            r.findings
                .iter()
                .filter(|f| f.variant.is_none() && f.verdict == Verdict::Inconsistent)
                .map(move |f| (r, f))
        })
    }

    /// The claims that tell the variants apart ([`ClaimResult::discriminates`]).
    pub fn discriminating(&self) -> impl Iterator<Item = &ClaimResult> {
        self.results
            .iter()
            .filter(|r| r.discriminates(&self.bounded))
    }

    /// Robust `reproduced` findings of `v` among the discriminating claims.
    pub fn ranked_reproduced(&self, v: Variant) -> usize {
        self.discriminating()
            .flat_map(|r| &r.findings)
            .filter(|f| {
                f.variant == Some(v) && f.verdict == Verdict::Reproduced && f.fragile.is_none()
            })
            .count()
    }

    /// The variant with the most robust `reproduced` findings among the
    /// discriminating claims (ties: the earlier in [`Variant::ALL`]) and
    /// its count.
    pub fn most_consistent(&self) -> (Variant, usize) {
        Variant::ALL
            .iter()
            .map(|&v| (v, self.ranked_reproduced(v)))
            .fold(
                (Variant::Printed, 0),
                |best, x| if x.1 > best.1 { x } else { best },
            )
    }
}
