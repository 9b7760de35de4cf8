//! The audit: every claim has an evaluator, every evaluator a claim, and
//! the audit table (quick resolution) is pinned so that a change in any
//! verdict or value shows up in review.

use std::sync::atomic::AtomicBool;
use std::sync::OnceLock;

use figures::audit::{self, Audit, Context, Tally, Verdict};
use figures::ledger::Ledger;
use figures::EvidenceStore;
use figures::{Progress, Quality};
use model::{Inputs, Variant};

/// The quick audit of the paper's inputs, run once per test binary and
/// read by the tests that judge a whole audit.
fn quick_audit() -> &'static Audit {
    static AUDIT: OnceLock<Audit> = OnceLock::new();
    AUDIT.get_or_init(|| {
        let l = crate::ledger();
        let (p, cancel) = (Progress::hidden(), AtomicBool::new(false));
        let store = EvidenceStore::new();
        let ctx = Context::new(Inputs::PAPER, &l, Quality::Quick, &p, &cancel, &store);
        audit::run(&ctx).unwrap()
    })
}

#[test]
fn every_claim_has_an_evaluator_and_every_evaluator_a_claim() {
    let cov = audit::coverage(&crate::ledger());
    assert!(cov.is_complete(), "{cov:?}");
    // one evaluator per id
    let mut ids: Vec<&str> = audit::EVALUATORS.iter().map(|e| e.claim).collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(
        ids.len(),
        audit::EVALUATORS.len(),
        "an id has two evaluators"
    );
}

#[test]
fn an_unevaluated_claim_stops_the_audit_with_its_id() {
    let text = crate::CLAIMS.replacen("\"id\": \"eq.origin\"", "\"id\": \"eq.origin_renamed\"", 1);
    let l = Ledger::parse(&text).unwrap();
    let (p, cancel) = (Progress::hidden(), AtomicBool::new(false));
    let e = audit::run(&Context::new(
        Inputs::PAPER,
        &l,
        Quality::Quick,
        &p,
        &cancel,
        &EvidenceStore::new(),
    ))
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("eq.origin_renamed") && msg.contains("eq.origin"),
        "{msg}"
    );
}

/// Every variant gets a finding for every claim that is not purely about
/// the paper itself, and every finding carries a reason.
#[test]
fn findings_are_complete_and_explained() {
    let a = quick_audit();
    for r in &a.results {
        assert!(!r.findings.is_empty(), "{} has no finding", r.claim.id);
        let per_variant = r.findings.iter().filter(|f| f.variant.is_some()).count();
        assert!(
            per_variant == 0 || per_variant == Variant::ALL.len(),
            "{}: {per_variant} variant findings",
            r.claim.id
        );
        for f in &r.findings {
            assert!(
                !f.reason.is_empty() && !f.reproduced.is_empty(),
                "{}: empty finding",
                r.claim.id
            );
            assert!(
                !f.reproduced.contains("NaN") && !f.reason.contains("NaN"),
                "{}: NaN in {f:?}",
                r.claim.id
            );
        }
    }
    // the schematic figures cannot be checked; the divergence identity always holds
    let verdicts = |id: &str| {
        a.results
            .iter()
            .find(|r| r.claim.id == id)
            .unwrap()
            .findings
            .iter()
            .map(|f| f.verdict)
            .collect::<Vec<_>>()
    };
    assert_eq!(verdicts("model.schematics"), vec![Verdict::NotCheckable]);
    assert!(verdicts("div.closed_form")
        .iter()
        .all(|v| *v == Verdict::Reproduced));
    // the paper's spectrum is consistent with its divergence and its D_KY
    assert_eq!(verdicts("lyap.sum_reported"), vec![Verdict::Reproduced]);
    assert_eq!(verdicts("ky.from_reported"), vec![Verdict::Reproduced]);
    // the computed spectra pass the sum check wherever they exist; the
    // printed model has none (it escapes: not reproduced, by the one rule
    // for claims about a bounded motion under an escaping variant)
    assert_eq!(
        verdicts("lyap.sum_computed"),
        vec![
            Verdict::NotReproduced,
            Verdict::Reproduced,
            Verdict::Reproduced,
            Verdict::Reproduced
        ]
    );
    assert_eq!(verdicts("lyap.spectrum")[0], Verdict::NotReproduced);
    // the printed equations' stated condition escapes: "bounded chaos" is
    // judged on their bounded attractors at Table 1 (period 1: not
    // applicable), and the F-sweep claims carry the attractors continued in F
    assert_eq!(verdicts("div.bounded")[0], Verdict::NotApplicable);
    let printed = |id: &str| {
        let r = a.results.iter().find(|r| r.claim.id == id).unwrap();
        r.findings[0].reason.clone()
    };
    assert!(printed("div.bounded").contains("the premise, chaotic motion, is absent"));
    for id in ["fig7a.F_onset", "fig8a.dense_cloud"] {
        let why = printed(id);
        assert!(
            why.contains("on the bounded attractors continued in F") && why.contains("#0 over F"),
            "{id}: {why}"
        );
    }
    // every printed finding that rests on the escaping stated run is read
    // again from the bounded period-1 attractor, and counted by that
    // reading: the Liouville identity holds there, chaos does not
    let on_attractor = |id: &str| {
        let r = a.results.iter().find(|r| r.claim.id == id).unwrap();
        let f = &r.findings[0];
        assert!(f.start_escaped, "{id}: {f:?}");
        let g = f
            .on_attractor
            .as_deref()
            .unwrap_or_else(|| panic!("{id}: not re-read"));
        assert!(
            g.reason.starts_with("from the attractor point"),
            "{id}: {}",
            g.reason
        );
        assert!(!g.reason.contains("stated"), "{id}: {}", g.reason);
        (g.verdict, f.tally())
    };
    assert_eq!(
        on_attractor("lyap.sum_computed"),
        (Verdict::Reproduced, Tally::OnlyFromStart)
    );
    assert_eq!(
        on_attractor("lyap.positive"),
        (Verdict::NotReproduced, Tally::NotReproduced)
    );
    assert_eq!(
        on_attractor("fig6.divergence"),
        (Verdict::NotReproduced, Tally::NotReproduced)
    );
    // the claims judged on sweeps through Table 1 from the stated start are
    // read again from the attractor point too (their own sweeps from it)
    for id in audit::SWEPT {
        on_attractor(id);
    }
    for r in &a.results {
        for f in &r.findings {
            assert_eq!(
                f.start_escaped,
                f.on_attractor.is_some(),
                "{}: every escaping printed finding and only those are re-read",
                r.claim.id
            );
        }
    }
}

/// The verdict of every claim under every variant at quick resolution,
/// pinned: a change of any verdict, or of the glossary's and the rules'
/// words, shows in the snapshot diff. The claim pages' longer reasons are
/// not pinned here: they include finite-time averages over chaotic
/// trajectories, pinned at their uncertainty by the Lyapunov table's own
/// snapshot, and committed at publication resolution in `paper/AUDIT.md`.
#[test]
fn audit_table_quick() {
    let a = quick_audit();
    let md = audit::to_markdown(a);
    assert!(md.lines().count() <= 300, "{} lines", md.lines().count());
    assert_eq!(digits_beyond_their_error(&md), Vec::<String>::new());
    // the rules are stated once, before the verdicts that use them
    let at = |h: &str| md.find(h).unwrap_or_else(|| panic!("no {h}"));
    assert!(at("## Glossary") < at("## Rules") && at("## Rules") < at("## Claims"));
    insta::assert_snapshot!("audit_quick", md);
}

/// The numbers of `text` printed with more digits than their error allows:
/// every `x ± e` whose error has more than two significant digits or whose
/// value has more decimals than its error, and every decimal number with
/// seven or more significant digits (machine text).
fn digits_beyond_their_error(text: &str) -> Vec<String> {
    fn decimals(s: &str) -> i32 {
        let s = s.trim_start_matches('-');
        let (m, e) = s
            .split_once('e')
            .map_or((s, 0), |(m, e)| (m, e.parse().unwrap_or(0)));
        m.split_once('.').map_or(0, |(_, f)| f.len() as i32) - e
    }
    fn significant(s: &str) -> usize {
        let m = s.trim_start_matches('-').split('e').next().unwrap_or("");
        m.replace('.', "").trim_start_matches('0').len()
    }
    let is_num = |c: char| c.is_ascii_digit() || c == '.' || c == '-' || c == 'e';
    let mut bad = Vec::new();
    let tokens: Vec<&str> = text
        .split(|c: char| c.is_whitespace() || "(),;:=|[]`*".contains(c))
        .filter(|t| !t.is_empty())
        .collect();
    for (i, t) in tokens.iter().enumerate() {
        let numeric = t.chars().all(is_num) && t.chars().any(|c| c.is_ascii_digit());
        if !numeric {
            continue;
        }
        if t.contains('.') && !t.contains('e') && significant(t) >= 7 {
            bad.push(format!("{t}: seven or more significant digits"));
        }
        if tokens.get(i + 1) == Some(&"±") {
            let Some(e) = tokens.get(i + 2) else { continue };
            if !(e.chars().all(is_num) && e.chars().any(|c| c.is_ascii_digit())) {
                continue; // a bound (`< 1e-6`) or a complex part (`2.04i`)
            }
            if significant(e) > 2 || decimals(t) > decimals(e) {
                bad.push(format!("{t} ± {e}: more digits than the error allows"));
            }
        }
    }
    bad
}

#[test]
fn the_digit_rule_finds_machine_text_and_excess_digits() {
    assert_eq!(
        digits_beyond_their_error("λ1 = 0.160 ± 0.002, D = 3.545 ± 0.004; t = 8.550"),
        Vec::<String>::new()
    );
    assert_eq!(
        digits_beyond_their_error("z = 0.0125 ± 2.043i, ± <1e-6").len(),
        0
    );
    assert_eq!(
        digits_beyond_their_error(
            "λ1 = -0.0163 ± 0.00134 and 0.1601 ± 0.002 and t = 2.7161894525633303"
        )
        .len(),
        3
    );
}

/// The committed audit: within its line budget, a row for every claim of
/// the ledger, and no number with more digits than its error allows.
#[test]
fn the_committed_audit_fits_its_budget_covers_the_ledger_and_keeps_its_digits() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let md = std::fs::read_to_string(root.join("paper/AUDIT.md")).unwrap();
    let ledger =
        Ledger::parse(&std::fs::read_to_string(root.join("paper/claims.json")).unwrap()).unwrap();
    assert!(md.lines().count() <= 300, "{} lines", md.lines().count());
    for c in &ledger.claims {
        let row = format!("| [`{}`](claims/{}.md) |", c.id, c.id);
        assert!(md.contains(&row), "no row for {}", c.id);
    }
    assert_eq!(digits_beyond_their_error(&md), Vec::<String>::new());
}
