//! A property test of parameter-file parsing (proptest): files built from
//! random subsets of the known fields, with values across many magnitudes
//! and of every JSON kind (and some duplicates, unknown keys and broken
//! structure), never panic, and either give an error whose message names a
//! field or the file's structure, or inputs that are all finite and valid.

use std::cell::Cell;

use model::{Inputs, FIELDS};
use proptest::prelude::*;
use proptest::sample::{select, Index};
use proptest::test_runner::{Config, RngSeed, TestRunner};

const CASES: u32 = 256;

/// A value as written: half the time an ordinary valid value, else a
/// number of random sign, mantissa and decimal exponent in [-420, 420],
/// an edge case of the f64 range, or something that is not a number.
fn value() -> impl Strategy<Value = String> {
    let sign = prop_oneof![1 => Just("-"), 2 => Just("")];
    let any_magnitude = (
        sign,
        0.0..10.0f64,
        -420..=420i32,
        0..1000u64,
        0.0..5.0f64,
        0..3u8,
    )
        .prop_map(|(sign, mantissa, exp, whole, decimal, form)| match form {
            0 => format!("{sign}{mantissa:.3}e{exp}"),
            1 => format!("{sign}{whole}"),
            _ => format!("{sign}{decimal:.6}"),
        });
    prop_oneof![
        10 => (0.01..3.0f64).prop_map(|v| format!("{v}")),
        5 => any_magnitude,
        1 => select(&["0", "-0", "-0.0", "0.0e-999", "1e-400", "-1e-400", "5e-324", "2.3e-308"][..])
            .prop_map(String::from),
        // too large, and the spellings of NaN and infinity JSON does not have
        1 => select(&["1e999", "-1e400", "1.8e308", "1.7e308", "NaN", "Infinity", "-inf", "1e99999999999"][..])
            .prop_map(String::from),
        // of the wrong JSON kind
        1 => select(&["null", "true", "\"0.5\"", "\"NaN\"", "[1.0]", "{}", "{\"v\": 1}"][..])
            .prop_map(String::from),
        // not JSON numbers
        1 => select(&["+1", "01", ".5", "1.", "0x1", "1e", "--1"][..]).prop_map(String::from),
        1 => (-3.0..3.0f64).prop_map(|v| format!("{v}")),
    ]
}

/// A parameter file: each field a third of the time, sometimes a member
/// twice or an unknown key, in any order; one in four broken (a
/// byte-order mark, cut short, trailing text, not an object, empty).
fn file() -> impl Strategy<Value = String> {
    let members: Vec<_> = FIELDS
        .iter()
        .map(|f| {
            prop::option::weighted(
                1.0 / 3.0,
                value().prop_map(move |v| format!("\"{}\": {v}", f.name)),
            )
        })
        .collect();
    let duplicate = prop::option::weighted(1.0 / 8.0, any::<Index>());
    let unknown = prop::option::weighted(0.1, select(&["gamma", "Beta", "", "omega_n "][..]));
    (members, duplicate, unknown)
        .prop_flat_map(|(members, duplicate, unknown)| {
            let mut members: Vec<String> = members.into_iter().flatten().collect();
            if let Some(i) = duplicate.filter(|_| !members.is_empty()) {
                members.push(members[i.index(members.len())].clone());
            }
            if let Some(key) = unknown {
                members.push(format!("\"{key}\": 1"));
            }
            (Just(members).prop_shuffle(), 0..20u8)
        })
        .prop_map(|(members, shape)| {
            let body = format!("{{{}}}", members.join(", "));
            match shape {
                0 => format!("\u{feff}{body}"),
                1 => body[..body.len() - 1].to_string(),
                2 => format!("{body} x"),
                3 => format!("[{body}]"),
                4 => String::new(),
                _ => body,
            }
        })
}

#[test]
fn random_parameter_files_give_valid_inputs_or_a_clear_error() {
    let started = std::time::Instant::now();
    // a fixed seed: the same files on every run, as CI needs; no
    // regression files written on a failure (proptest prints the input)
    let config = Config {
        cases: CASES,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x0051_054f_11e5),
        ..Config::default()
    };
    let (accepted, rejected) = (Cell::new(0u32), Cell::new(0u32));
    let result = TestRunner::new(config).run(&file(), |text| {
        match Inputs::from_json(&text) {
            Ok(p) => {
                accepted.set(accepted.get() + 1);
                prop_assert!(
                    FIELDS.iter().all(|f| (f.get)(&p).is_finite()),
                    "{text:?} gave {p:?}"
                );
                prop_assert_eq!(p.validate(), Ok(()), "{:?}", text);
            }
            Err(e) => {
                rejected.set(rejected.get() + 1);
                let message = e.to_string();
                let names_field = e
                    .field()
                    .is_some_and(|f| message.contains(&format!("`{f}`")));
                let names_structure = ["JSON", "object", "byte-order mark", "empty"]
                    .iter()
                    .any(|w| message.contains(w));
                prop_assert!(
                    !message.is_empty() && (names_field || names_structure),
                    "{text:?} gave the unclear {message:?}"
                );
            }
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    // both outcomes must be well represented for the test to mean anything
    let (accepted, rejected) = (accepted.get(), rejected.get());
    assert!(
        accepted > CASES / 20 && rejected > CASES / 2,
        "{accepted} accepted, {rejected} rejected"
    );
    eprintln!(
        "{CASES} files: {accepted} accepted, {rejected} rejected in {:?}",
        started.elapsed()
    );
}
