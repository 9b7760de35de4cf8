//! Parameter parsing and validation: every bad input names what is wrong.

use model::{InitialState, Inputs, Params, ParamsError};

fn err(json: &str) -> ParamsError {
    Inputs::from_json(json).expect_err(json)
}

#[test]
fn defaults_are_table_1_and_the_stated_initial_condition() {
    let p = Params::default();
    let table = [
        p.omega_n, p.zeta, p.alpha, p.omega_s, p.c_s, p.beta, p.k_c, p.f, p.omega,
    ];
    assert_eq!(table, [1.0, 0.02, 1.0, 1.8, 0.05, 1.2, 0.6, 0.4, 1.1]);
    assert_eq!(InitialState::default().to_array(), [0.05, 0.0, 0.02, 0.0]);
    assert_eq!(Inputs::default(), Inputs::PAPER);
}

#[test]
fn a_partial_file_overrides_only_what_it_names() {
    let p = Inputs::from_json(r#"{ "beta": 0.8, "phi0": 0.2 }"#).unwrap();
    assert_eq!(
        p,
        Inputs {
            params: Params {
                beta: 0.8,
                ..Params::default()
            },
            initial: InitialState {
                phi0: 0.2,
                ..InitialState::PAPER
            },
        }
    );
    assert_eq!(Inputs::from_json("{}").unwrap(), Inputs::PAPER);
}

#[test]
fn json_round_trips() {
    let p = Inputs {
        params: Params {
            zeta: 0.1,
            k_c: -0.25,
            ..Params::default()
        },
        initial: InitialState {
            psi0: -0.5,
            ..InitialState::PAPER
        },
    };
    assert_eq!(Inputs::from_json(&p.to_json()).unwrap(), p);
}

#[test]
fn malformed_json_reports_line_and_column() {
    match err("{\n  \"beta\": 1.2,\n  \"zeta\" 0.1\n}") {
        ParamsError::Syntax { line, column, .. } => assert_eq!((line, column), (3, 10)),
        e => panic!("wrong error {e:?}"),
    }
    // out-of-range numbers are a syntax error in JSON (there is no inf)
    assert!(matches!(
        err(r#"{"beta": 1e400}"#),
        ParamsError::Syntax { line: 1, .. }
    ));
}

#[test]
fn unknown_field_is_named_with_the_known_ones() {
    let e = err(r#"{"gamma": 1.0}"#);
    assert_eq!(
        e,
        ParamsError::UnknownField {
            field: "gamma".into()
        }
    );
    let text = e.to_string();
    assert!(
        text.contains("`gamma`") && text.contains("omega_n") && text.contains("psi0"),
        "{text}"
    );
}

#[test]
fn non_numbers_are_named() {
    assert_eq!(
        err(r#"{"zeta": "0.1"}"#),
        ParamsError::NotANumber {
            field: "zeta".into(),
            found: "\"0.1\"".into()
        }
    );
    assert_eq!(err(r#"{"f": null}"#).field(), Some("f"));
    assert!(matches!(
        err("[1, 2]"),
        ParamsError::NotAnObject { found: "an array" }
    ));
}

#[test]
fn negative_damping_is_rejected() {
    for name in ["zeta", "c_s"] {
        let e = err(&format!(r#"{{"{name}": -0.01}}"#));
        assert_eq!(
            e,
            ParamsError::NegativeDamping {
                field: name,
                value: -0.01,
                written: Some("-0.01".into()),
            },
            "{name}"
        );
        assert!(e.to_string().contains(name) && e.to_string().contains("-0.01"));
    }
    // the value as the file wrote it, not as parsed
    let e = err(r#"{"omega_s": -1.50, "zeta": 0.1}"#);
    assert_eq!(
        e.to_string(),
        "field `omega_s`: frequency must be > 0, got -1.50"
    );
    // set in code, there is no text: the number
    let p = Params {
        c_s: -2.0,
        ..Params::default()
    };
    assert_eq!(
        p.validate().unwrap_err().to_string(),
        "field `c_s`: damping must be >= 0, got -2.0"
    );
    // zero damping is allowed (Fig. 7 sweeps ζ from 0)
    assert!(Inputs::from_json(r#"{"zeta": 0, "c_s": 0}"#).is_ok());
}

#[test]
fn non_positive_frequency_is_rejected() {
    for name in ["omega_n", "omega_s", "omega"] {
        for v in ["0", "-1.5"] {
            let e = err(&format!(r#"{{"{name}": {v}}}"#));
            assert!(
                matches!(e, ParamsError::NonPositiveFrequency { field, .. } if field == name),
                "{name}={v}: {e:?}"
            );
        }
    }
}

#[test]
fn non_finite_values_are_rejected_by_validation() {
    let p = Params {
        k_c: f64::NAN,
        ..Params::default()
    };
    assert!(matches!(
        p.validate(),
        Err(ParamsError::NonFinite { field: "k_c", .. })
    ));
    let p = Inputs {
        initial: InitialState {
            theta0: f64::INFINITY,
            ..InitialState::PAPER
        },
        ..Inputs::PAPER
    };
    assert!(matches!(
        p.validate(),
        Err(ParamsError::NonFinite {
            field: "theta0",
            ..
        })
    ));
}

#[test]
fn set_by_name_validates() {
    assert_eq!(Params::default().with("k_c", 1.5).unwrap().k_c, 1.5);
    assert!(matches!(
        Params::default().with("omega_s", 0.0),
        Err(ParamsError::NonPositiveFrequency { .. })
    ));
    assert!(matches!(
        Params::default().with("nope", 0.0),
        Err(ParamsError::UnknownField { .. })
    ));
    // the initial condition is not a parameter
    assert!(matches!(
        Params::default().with("theta0", 0.1),
        Err(ParamsError::UnknownField { .. })
    ));
}

#[test]
fn duplicate_keys_are_rejected_not_last_wins() {
    let e = err(r#"{"beta": 0.8, "zeta": 0.1, "beta": 0.9}"#);
    assert_eq!(
        e,
        ParamsError::DuplicateField {
            field: "beta",
            first: "0.8".into(),
            second: "0.9".into()
        }
    );
    assert!(e.to_string().contains("`beta`") && e.to_string().contains("0.9"));
    // the same key spelled with an escape is the same key
    assert_eq!(err(r#"{"\u0062eta": 1, "beta": 2}"#).field(), Some("beta"));
}

#[test]
fn numbers_must_mean_what_is_written() {
    for (text, field) in [
        (r#"{"beta": 1e-400}"#, "beta"),
        (r#"{"zeta": 1e-310}"#, "zeta"),
        (r#"{"k_c": -4.9e-324}"#, "k_c"),
    ] {
        let e = err(text);
        assert!(
            matches!(&e, ParamsError::Underflow { field: f, .. } if *f == field),
            "{text}: {e:?}"
        );
        assert!(e.to_string().contains("underflows"), "{e}");
    }
    for v in ["-0", "-0.0", "-0e3", "-0.000E-2"] {
        let e = err(&format!(r#"{{"theta0": {v}}}"#));
        assert_eq!(
            e,
            ParamsError::NegativeZero {
                field: "theta0",
                text: v.into()
            }
        );
        assert!(e.to_string().contains(v));
    }
    // a written zero, and the smallest normal number, are fine
    assert!(Inputs::from_json(r#"{"q0": 0, "psi0": 0.0e-999, "beta": 2.3e-308}"#).is_ok());
    // out-of-range and NaN-like values name the field in the syntax error
    let e = err(r#"{"alpha": 1e999}"#).to_string();
    assert!(e.contains("`alpha`") && e.contains("1e999"), "{e}");
    let e = err(r#"{"f": NaN}"#).to_string();
    assert!(e.contains("`f`") && e.contains("NaN"), "{e}");
}

#[test]
fn a_byte_order_mark_or_an_empty_file_is_named() {
    let e = err("\u{feff}{\"beta\": 0.8}");
    assert_eq!(e, ParamsError::ByteOrderMark);
    assert!(e.to_string().contains("remove the UTF-8 byte-order mark"));
    assert_eq!(err(""), ParamsError::Empty);
    assert_eq!(err(" \n\t"), ParamsError::Empty);
}
