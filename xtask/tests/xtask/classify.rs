//! `cargo xtask classify`: one point's certified class with its
//! certificate, and every bad value refused naming the option and the text
//! as written, before any work.

use xtask::{Report, XtaskError};

use super::shards::xtask;

fn text(args: &[&str]) -> String {
    let mut a = vec!["classify"];
    a.extend_from_slice(args);
    match xtask(&a) {
        Ok(Report::Classify(r)) => r.text,
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_slowly_contracting_point_is_certified_periodic_with_its_certificate() {
    // the hardening variant without slosh coupling: a forced hardening
    // pitch oscillator, whose periodic orbit the old rule called
    // quasi-periodic; a short transient keeps the test fast, and the
    // window is the planes' 300 s (at 100 s λ1's own error, ±0.011, is
    // half of |λ1| = 0.021, and Newton is asked only where λ1 + 3σ < 0)
    let t = text(&[
        "--variant",
        "hardening",
        "--set",
        "k_c=0",
        "--set",
        "omega_s=1.5",
        "--transient",
        "100",
        "--record",
        "300",
    ]);
    for line in [
        "class: periodic",
        "period: 1",
        "max |mu|: ",
        "newton residual: ",
        "implied lambda1: ",
    ] {
        assert!(t.contains(line), "{line:?} not in\n{t}");
    }
    // and an escape says when
    let t = text(&[
        "--variant",
        "printed",
        "--record",
        "50",
        "--transient",
        "50",
    ]);
    assert!(
        t.contains("class: escaped") && t.contains("escaped at t = "),
        "{t}"
    );
}

#[test]
fn bad_values_are_named_with_the_text_as_written() {
    let bad = |args: &[&str], fragments: &[&str]| {
        let mut a = vec!["classify"];
        a.extend_from_slice(args);
        let e = xtask(&a).unwrap_err();
        let m = e.to_string();
        for f in fragments {
            assert!(m.contains(f), "{f:?} not in {m:?}");
        }
        assert!(
            matches!(
                e,
                XtaskError::PlaneInput { .. }
                    | XtaskError::Usage(_)
                    | XtaskError::UnknownVariant(_)
            ),
            "{e:?}"
        );
    };
    bad(&["--set", "nope=1"], &["--set", "\"nope=1\"", "nope"]);
    bad(&["--set", "f"], &["--set", "name=value"]);
    bad(&["--set", "f=abc"], &["--set", "\"abc\""]);
    bad(&["--set", "zeta=-1"], &["--set", "zeta"]);
    bad(&["--record=-5"], &["--record", "-5"]);
    bad(&["--record", "0"], &["--record", "0"]);
    bad(&["--dt", "nan"], &["--dt", "NaN"]);
    bad(&["--variant", "upside-down"], &["upside-down"]);
    bad(&["--max-record", "10"], &["--max-record", "10"]);
}
