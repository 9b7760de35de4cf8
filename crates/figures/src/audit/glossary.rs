//! The two sections of `AUDIT.md` a reader needs before the verdicts: the
//! glossary (what each term means) and the rules (what each verdict tests),
//! each rule stated once, with its nominal cut-offs read from where the
//! evaluators read them, so the text cannot drift from the code.

use model::{Variant, ESCAPE_RADIUS};

use super::criteria::{MIN_RUN_SHARE, MIN_SWITCHES, MOVES, SWITCH_CV};
use super::hair::SHARE_Z;
use crate::text::num;

/// `## Glossary`: the variants and every term a verdict uses (text only:
/// every number of the audit is in its tables).
pub(super) fn glossary() -> String {
    let variants: String = Variant::ALL
        .iter()
        .map(|v| format!("  * `{}`: {}\n", v.name(), v.spec().summary))
        .collect();
    format!(
        "## Glossary\n\n\
* **Variants**, the readings of the paper's equations (`docs/model.md`):\n{variants}\
* **Stated initial condition**: the paper's (θ0, q0, φ0, ψ0), given in the header; a verdict rests on it unless \
  its reason says otherwise. **Escapes**: the trajectory leaves the escape radius |x| ≤ {ESCAPE_RADIUS} (`model::ESCAPE_RADIUS`).\n\
* **Periodic**, **chaotic**, **quasi-periodic**: the certified classes (rule *Chaos*). **Undecided**: none of their \
  certificates, with the reason.\n\
* **λ1**: the largest Lyapunov exponent, ± its standard error σ over the averaging window; a value within c/T \
  of 0 is not resolved.\n\
* **Verdicts**: *reproduced* (the computation agrees within the printed tolerance, or the rule passes); *not \
  reproduced*; *inconsistent* (the paper's own statements disagree); *not applicable* (the claim's premise, e.g. \
  chaotic motion, is absent for the variant); *not checkable* (nothing to compute).\n\
* **On its attractor**: a claim judged on a run from the stated initial condition that escapes (at Table 1, or on a \
  sweep through Table 1 from it) is read again, by the same rule, from a point of a bounded attractor the variant \
  has at Table 1 (from the printed equations' basin map, `tables/basins.md`), its sweeps started from that point. Counted as *fails only from the stated initial condition* when it holds there, as *not \
  reproduced* when it fails there too; each count of the summary means one of these things only.\n\
* **Fragile**: the verdict changes under one of the moves of rule *Fragile*; counted apart from the robust \
  verdicts. **Robust**: not fragile.\n\
* **Discriminating claim**: one whose robust verdicts differ between the variants that stay bounded; only these \
  rank the variants.\n\
* **Finding** (kind): a result of this reproduction stated beside the paper's claims, not the paper's words; \
  *reproduced* there means the finding holds for the reading. Findings never rank the readings.\n\n"
    )
}

/// `## Rules`: every criterion the evaluators share, each once (a claim's
/// page gives its own rule, which uses these, with its cut-offs).
pub(super) fn rules() -> String {
    let c = crate::settings::class_rule();
    let moved = 100.0 * (MOVES[1] - 1.0);
    format!(
        "## Rules\n\n\
Each rule is stated here once; a claim's page gives the rule of that claim, which uses these, with its cut-offs \
by name.\n\n\
* **Premise first.** A claim that presupposes what a variant lacks (chaotic motion, a bounded attractor) is *not \
  applicable* to it; only where the premise holds is it reproduced or not.\n\
* **Escape.** A claim about the bounded motion from the stated initial condition is *not reproduced* by a variant \
  whose run leaves |x| ≤ {ESCAPE_RADIUS}: that motion does not exist. The claim is then read again on the variant's \
  bounded attractor (glossary: *on its attractor*).\n\
* **Chaos.** *Chaotic* only with two independent tests agreeing: λ1 − zσ > c/T over the averaging window T \
  (z = `sigma_factor` = {z}, c = `resolution` = {res}) and the 0-1 test's K ≥ K* (`k_chaos` = {k}). *Periodic* \
  only with a converged Newton orbit of the period map, all Floquet multipliers |μ| < 1, which the run approaches. \
  *Quasi-periodic* only with a torus certified by a zero exponent and a regular 0-1 test.\n\
* **Sign of an exponent.** Positive above max(zσ, c/T), negative below its negative, zero (not resolved) between.\n\
* **A printed value** is reproduced when the computed one lies within the printed precision (+ 2σ where the \
  computed value is statistical).\n\
* **Switching between the wells.** At least `min_switches` = {ms} passages between θ > θe/2 and θ < −θe/2, at \
  irregular intervals (coefficient of variation above `switch_cv` = {cv}).\n\
* **A periodic window** is a run of periodic values with chaotic runs on both sides; **an onset** is a chaotic run \
  of at least `min_run_share` = {run} % of a sweep's values (and 2) after a periodic one; undecided values are \
  skipped over, never counted as either.\n\
* **Fragile.** Every verdict is computed again with each of its cut-offs moved by −{moved} % and +{moved} %, with \
  the averaging windows halved if it reads averages, and on every other rung of the convergence ladder \
  (`tables/convergence.md`) if it reads integrated numbers; a verdict that changes under any move is fragile, with \
  the first move that changes it.\n\
* **A hair, or one point.** A verdict comparing shares k/n with a cut-off c is also fragile when it would change \
  with the shares moved by {zs} binomial standard errors, {zs}·√(c(1 − c)/n), toward c; a verdict on a sweep is \
  fragile when leaving out any one interior value changes it (the ends of a range, which the claims name, are never \
  left out).\n\
* **Ranking.** The readings are ranked only by the claims that discriminate between them (glossary), robust \
  verdicts only.\n\n",
        z = num(c.sigma_factor, 3),
        res = num(c.resolution, 3),
        k = num(c.k_chaos, 3),
        ms = MIN_SWITCHES,
        cv = num(SWITCH_CV, 2),
        run = num(100.0 * MIN_RUN_SHARE, 2),
        zs = num(SHARE_Z, 1),
    )
}
