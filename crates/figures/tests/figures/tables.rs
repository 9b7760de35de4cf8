//! The equilibrium-section tables: the exact identities they rest on. The
//! rendered tables themselves are pinned by the committed
//! `figures/tables/equilibria.md` and `paper_equilibrium_check.md`, which
//! `cargo xtask figures --check` regenerates and compares byte for byte.

use analysis::Kind;
use figures::ledger::Ledger;
use figures::table_equilibria::{
    equilibria_markdown, equilibria_table, paper_check, paper_check_markdown, VariantEquilibria,
    RESIDUAL_FLOOR,
};
use model::{Params, Variant};

#[test]
fn both_tables_render_at_table_1() {
    let p = Params::default();
    let md = equilibria_markdown(&p, &equilibria_table(&p).unwrap());
    assert!(md.starts_with("# Equilibria") && md.contains("double-well-eq2"));
    let md = paper_check_markdown(&p, &paper_check(&p, &crate::ledger()).unwrap());
    assert!(!md.contains("NaN"), "{md}");
}

#[test]
fn every_row_is_an_equilibrium_found_by_both_methods() {
    for ve in equilibria_table(&Params::default()).unwrap() {
        assert!(
            ve.unmatched_newton.is_empty(),
            "{}: {:?}",
            ve.variant,
            ve.unmatched_newton
        );
        for r in &ve.rows {
            assert!(r.residual < RESIDUAL_FLOOR, "{} {}", ve.variant, r.label);
            assert!(r.newton_distance < 1e-10, "{} {}", ve.variant, r.label);
        }
    }
}

/// The paper's uncoupled formulas are correct for the variants whose linear
/// pitch stiffness is restoring (printed, hardening), and not for the
/// double-well ones, whose origin is a saddle.
#[test]
fn uncoupled_formulas_hold_for_restoring_stiffness() {
    let c = paper_check(&Params::default(), &crate::ledger()).unwrap();
    for r in &c.uncoupled {
        let restoring = matches!(r.variant, Variant::Printed | Variant::Hardening);
        assert_eq!(
            r.max_abs_diff < 1e-12,
            restoring,
            "{}: {}",
            r.variant,
            r.max_abs_diff
        );
    }
}

#[test]
fn divergence_is_the_closed_form_everywhere() {
    let c = paper_check(&Params::default(), &crate::ledger()).unwrap();
    for r in &c.divergence {
        assert!(
            r.trace_spread < 1e-15 && (r.trace - r.closed_form).abs() < 1e-15,
            "{r:?}"
        );
    }
}

/// The rows of `double-well-eq2`, the reading whose E± can vanish.
fn eq2_of(table: &[VariantEquilibria]) -> &VariantEquilibria {
    table
        .iter()
        .find(|v| v.variant == Variant::DoubleWellEq2)
        .unwrap()
}

#[test]
fn no_nontrivial_pair_is_a_row_note_not_a_failure() {
    // double-well-eq2 loses E± when Kc β / ωs² > ωn²
    let p = Params {
        k_c: 3.0,
        ..Params::default()
    };
    let table = equilibria_table(&p).unwrap();
    let eq2 = eq2_of(&table);
    assert_eq!(eq2.rows.len(), 1);
    assert!(eq2.note.as_deref().unwrap().contains("no nontrivial"));
    let md = equilibria_markdown(&p, &table);
    assert!(
        md.contains("no nontrivial equilibria") && !md.contains("NaN"),
        "{md}"
    );
}

#[test]
fn a_singular_jacobian_is_reported_as_such() {
    // Kc β / ωs² = ωn² exactly: E± merge into the origin, whose Jacobian is singular
    let p = Params {
        omega_n: 1.0,
        omega_s: 1.0,
        beta: 1.0,
        k_c: 1.0,
        ..Params::default()
    };
    let table = equilibria_table(&p).unwrap();
    let eq2 = eq2_of(&table);
    assert_eq!(eq2.rows[0].classification.unwrap().kind, Kind::Singular);
    assert!(eq2.note.as_deref().unwrap().contains("triple root"));
    let md = equilibria_markdown(&p, &table);
    assert!(md.contains("| singular |") && !md.contains("NaN"));
}

#[test]
fn a_ledger_without_a_needed_claim_is_a_named_error() {
    let text = crate::CLAIMS.replace("\"eq.J_E_plus\"", "\"eq.J_renamed\"");
    let e = paper_check(&Params::default(), &Ledger::parse(&text).unwrap()).unwrap_err();
    assert!(e.to_string().contains("eq.J_E_plus"), "{e}");
}
