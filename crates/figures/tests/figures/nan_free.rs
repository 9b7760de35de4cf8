//! Hostile but accepted parameters never put NaN, inf or a null number in
//! the equilibrium tables, the paper check or the audit's equilibrium
//! findings: a value that cannot be computed is a missing value with its
//! reason, and the verdict that needed it is `not checkable`, never
//! `reproduced`.

use std::sync::atomic::AtomicBool;

use analysis::SplitMix64;
use figures::audit::{self, Context, Verdict};
use figures::ledger::Ledger;
use figures::table_equilibria::{
    equilibria_json, equilibria_markdown, paper_check, paper_check_json, paper_check_markdown,
    uncoupled_formula,
};
use figures::EvidenceStore;
use figures::{Progress, Quality};
use model::{InitialState, Inputs, Params};
use serde_json::Value;

/// The claims whose evaluators read only the equilibrium section (cheap).
const EQ_CLAIMS: &[&str] = &[
    "model.jacobian_formula",
    "eq.q_psi_zero",
    "eq.origin",
    "eq.eq2_conditions",
    "eq.two_symmetric",
    "eq.phi_opposite_sign",
    "eq.E_pm",
    "eq.J_E_plus",
    "eq.eigenvalues_E_plus",
    "eq.J_vs_eigenvalues",
    "eq.stable_foci",
    "eq.uncoupled_eigenvalues",
    "div.closed_form",
    "div.value",
];

/// Parameter names of Eq. (1) and whether their sign is free.
const FIELDS: &[(&str, bool)] = &[
    ("omega_n", false),
    ("zeta", false),
    ("alpha", true),
    ("omega_s", false),
    ("c_s", false),
    ("beta", true),
    ("k_c", true),
    ("f", true),
    ("omega", false),
];

/// The words `NaN`, `inf`, `Infinity` or `null` anywhere in `text`.
fn bad_token(text: &str) -> Option<&str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .find(|t| matches!(*t, "NaN" | "nan" | "inf" | "Infinity" | "null"))
}

/// A `null` in `v` anywhere but under a key that is legitimately optional.
fn null_path(v: &Value, path: &str) -> Option<String> {
    const OPTIONAL: &[&str] = &[
        "note",
        "variant",
        "fragile",
        "classification",
        "on_attractor",
    ];
    match v {
        Value::Null if !OPTIONAL.iter().any(|k| path.ends_with(&format!(".{k}"))) => {
            Some(path.to_string())
        }
        Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| null_path(x, &format!("{path}[{i}]"))),
        Value::Object(o) => o
            .iter()
            .find_map(|(k, x)| null_path(x, &format!("{path}.{k}"))),
        _ => None,
    }
}

fn check(label: &str, inputs: Inputs, l: &Ledger, claims: &[figures::ledger::Claim]) {
    let p = inputs.params;
    let (progress, cancel) = (Progress::hidden(), AtomicBool::new(false));
    let store = EvidenceStore::new();
    let ctx = Context::new(inputs, l, Quality::Quick, &progress, &cancel, &store);
    // the table the audit reads (`equilibria_table`, computed once)
    let table = ctx.equilibria().unwrap_or_else(|e| panic!("{label}: {e}"));
    let pc = paper_check(&p, l).unwrap_or_else(|e| panic!("{label}: {e}"));
    let texts = [
        ("equilibria.md", equilibria_markdown(&p, table)),
        ("paper_equilibrium_check.md", paper_check_markdown(&p, &pc)),
    ];
    for (name, md) in &texts {
        assert!(
            bad_token(md).is_none(),
            "{label}: {name}: {:?}\n{md}",
            bad_token(md)
        );
    }
    for (name, js) in [
        ("equilibria.json", equilibria_json(&inputs, table)),
        (
            "paper_equilibrium_check.json",
            paper_check_json(&inputs, &pc),
        ),
    ] {
        assert_eq!(null_path(&js, "$"), None, "{label}: {name}");
        // serde_json writes a non-finite f64 as null, caught above; a
        // string may still carry the tokens
        let text = serde_json::to_string(&js).unwrap().replace("null", "");
        assert!(bad_token(&text).is_none(), "{label}: {name}: {text}");
    }

    let a = audit::evaluate(&ctx, claims).unwrap_or_else(|e| panic!("{label}: {e}"));
    let md = audit::to_markdown(&a);
    assert!(
        bad_token(&md).is_none(),
        "{label}: AUDIT.md: {:?}",
        bad_token(&md)
    );
    for r in &a.results {
        let page = audit::claim_page(r);
        assert!(
            bad_token(&page).is_none(),
            "{label}: claims/{}.md: {:?}",
            r.claim.id,
            bad_token(&page)
        );
    }
    let js = audit::to_json(&a);
    assert_eq!(null_path(&js, "$"), None, "{label}: audit.json");
    let text = serde_json::to_string(&js).unwrap().replace("null", "");
    assert!(bad_token(&text).is_none(), "{label}: audit.json: {text}");

    let q = Params {
        k_c: 0.0,
        beta: 0.0,
        ..p.unforced()
    };
    if let (_, Some(why)) = uncoupled_formula(&q) {
        let r = a
            .results
            .iter()
            .find(|r| r.claim.id == "eq.uncoupled_eigenvalues")
            .unwrap();
        for f in &r.findings {
            assert_eq!(f.verdict, Verdict::NotCheckable, "{label}: {f:?}");
            assert!(f.reason.contains(&why), "{label}: {f:?}");
            assert!(f.fragile.is_none(), "{label}: {f:?}");
        }
        assert!(texts[1].1.contains(&why), "{label}");
    }
}

fn eq_claims(l: &Ledger) -> Vec<figures::ledger::Claim> {
    EQ_CLAIMS
        .iter()
        .map(|id| l.claim(id).expect("claim in the ledger").clone())
        .collect()
}

fn inputs(json: &str) -> Inputs {
    let i = Inputs::from_json(json).expect("accepted");
    i.validate().expect("valid");
    i
}

#[test]
fn the_reported_inputs() {
    let l = crate::ledger();
    let claims = eq_claims(&l);
    for json in [
        r#"{"zeta": 1.5, "c_s": 4}"#,
        r#"{"zeta": 5}"#,
        r#"{"beta": 1e308}"#,
        r#"{"alpha": 1e300}"#,
        r#"{"k_c": 1.8e254}"#,
        r#"{"c_s": 1e300}"#,
        r#"{"omega_s": 1e-296}"#,
    ] {
        check(json, inputs(json), &l, &claims);
    }
    // the overdamped pitch mode: the formula is not finite, and the table says why
    let p = inputs(r#"{"zeta": 1.5, "c_s": 4}"#).params;
    let md = paper_check_markdown(&p, &paper_check(&p, &l).unwrap());
    assert!(
        md.contains("— (not finite: the uncoupled formula takes sqrt of a negative number"),
        "{md}"
    );
    assert!(!md.contains("< 1e-12 |\n\n## Divergence"), "{md}");
}

/// A value across 600 orders of magnitude, of either sign if allowed.
fn hostile(rng: &mut SplitMix64, signed: bool) -> f64 {
    let v = 10f64.powf(rng.uniform(-300.0, 300.0));
    if signed && rng.next_u64() % 2 == 0 {
        -v
    } else {
        v
    }
}

#[test]
fn seeded_random_parameters() {
    let l = crate::ledger();
    let claims = eq_claims(&l);
    let mut rng = SplitMix64::new(20_240_611);
    let mut n = 0;
    while n < 1000 {
        let mut p = Params::default();
        for (name, signed) in FIELDS {
            // each field: Table 1, a moderate value or a hostile one
            match rng.next_u64() % 3 {
                0 => {}
                1 => {
                    let v = 10f64.powf(rng.uniform(-6.0, 6.0));
                    let v = if *signed && rng.next_u64() % 2 == 0 {
                        -v
                    } else {
                        v
                    };
                    p = p.with(name, v).unwrap_or(p);
                }
                _ => {
                    let v = hostile(&mut rng, *signed);
                    p = p.with(name, v).unwrap_or(p);
                }
            }
        }
        let i = Inputs {
            params: p,
            initial: InitialState::PAPER,
        };
        if i.validate().is_err() {
            continue;
        }
        n += 1;
        check(&format!("{p:?}"), i, &l, &claims);
    }
}

/// A stiff but accepted system (slosh damping `c_s = 1e6`: DOPRI5 needs
/// about a million steps per second) on the convergence ladder: every
/// DOPRI5 rung stops at its attempt cap
/// ([`figures::budget::dopri5_attempts`]) and is a missing value with that
/// reason, never a run of hours; the table says so and holds no NaN or
/// inf. Short windows keep the cap (and the test) small.
#[test]
fn a_stiff_system_gives_missing_dopri5_rungs_not_a_hang() {
    use figures::compute::convergence::compute;
    use figures::table_convergence::{render_json, render_markdown};
    let inputs = inputs(r#"{"c_s": 1e6, "zeta": 3}"#);
    let mut s = figures::settings::convergence(Quality::Quick);
    s.lyapunov.transient = 2.0;
    s.lyapunov.averaging = 8.0;
    let cap = figures::budget::dopri5_attempts(&s.lyapunov);
    assert_eq!(cap, 10_000);
    let rows = compute(
        &inputs.params,
        inputs.initial.to_array(),
        &model::Variant::ALL,
        &s,
        &analysis::Control::default(),
    )
    .expect("no error: a capped rung is a missing value");
    let md = render_markdown(&inputs, Quality::Quick, &s, &rows);
    let js = render_json(&inputs, Quality::Quick, &s, &rows).to_string();
    let capped = format!("more than {cap} DOPRI5 steps");
    for r in &rows {
        let dopri5 = &r.spectra[3..];
        assert!(
            dopri5
                .iter()
                .all(|o| o.as_ref().is_err_and(|e| e.contains(&capped))),
            "{:?}: {:?}",
            r.variant,
            dopri5.iter().map(|o| o.as_ref().err()).collect::<Vec<_>>()
        );
    }
    assert!(md.contains(&capped) && js.contains(&capped), "{md}");
    assert_eq!(bad_token(&md), None, "{md}");
    assert_eq!(bad_token(&js.replace("null", "")), None, "{js}");
}
