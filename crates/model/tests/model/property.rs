//! A seeded property test of parameter-file parsing: random files built
//! from random subsets of the known fields, with values across many
//! magnitudes and of every JSON kind (and some duplicates, unknown keys
//! and broken structure), never panic, and either give an error whose
//! message names a field or the file's structure, or inputs that are all
//! finite and valid.

use analysis::SplitMix64;
use model::{Inputs, FIELDS};

const CASES: usize = 2000;

fn pick<'a>(rng: &mut SplitMix64, items: &[&'a str]) -> &'a str {
    items[(rng.next_u64() % items.len() as u64) as usize]
}

/// A value as written: half the time an ordinary valid value, else a
/// number of random sign, mantissa and decimal exponent in [-420, 420],
/// an edge case of the f64 range, or something that is not a number.
fn value(rng: &mut SplitMix64) -> String {
    match rng.next_u64() % 20 {
        0..=9 => format!("{}", rng.uniform(0.01, 3.0)),
        10..=14 => {
            let sign = if rng.next_u64() % 3 == 0 { "-" } else { "" };
            let mantissa = rng.uniform(0.0, 10.0);
            let exp = (rng.next_u64() % 841) as i64 - 420;
            match rng.next_u64() % 3 {
                0 => format!("{sign}{mantissa:.3}e{exp}"),
                1 => format!("{sign}{}", rng.next_u64() % 1000),
                _ => format!("{sign}{:.6}", rng.uniform(0.0, 5.0)),
            }
        }
        15 => pick(
            rng,
            &[
                "0", "-0", "-0.0", "0.0e-999", "1e-400", "-1e-400", "5e-324", "2.3e-308",
            ],
        )
        .into(),
        16 => pick(
            rng,
            &[
                "1e999",
                "-1e400",
                "1.8e308",
                "1.7e308",
                "NaN",
                "Infinity",
                "-inf",
                "1e99999999999",
            ],
        )
        .into(),
        17 => pick(
            rng,
            &[
                "null",
                "true",
                "\"0.5\"",
                "\"NaN\"",
                "[1.0]",
                "{}",
                "{\"v\": 1}",
            ],
        )
        .into(),
        18 => pick(rng, &["+1", "01", ".5", "1.", "0x1", "1e", "--1"]).into(),
        _ => format!("{}", rng.uniform(-3.0, 3.0)),
    }
}

fn file(rng: &mut SplitMix64) -> String {
    let mut members = Vec::new();
    for f in FIELDS {
        if rng.next_u64() % 3 == 0 {
            members.push(format!("\"{}\": {}", f.name, value(rng)));
        }
    }
    if !members.is_empty() && rng.next_u64() % 8 == 0 {
        let dup = members[(rng.next_u64() % members.len() as u64) as usize].clone();
        members.push(dup);
    }
    if rng.next_u64() % 10 == 0 {
        members.push(format!(
            "\"{}\": 1",
            pick(rng, &["gamma", "Beta", "", "omega_n "])
        ));
    }
    // shuffle
    for i in (1..members.len()).rev() {
        members.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
    }
    let body = format!("{{{}}}", members.join(", "));
    match rng.next_u64() % 20 {
        0 => format!("\u{feff}{body}"),
        1 => body[..body.len() - 1].to_string(),
        2 => format!("{body} x"),
        3 => format!("[{body}]"),
        4 => String::new(),
        _ => body,
    }
}

#[test]
fn random_parameter_files_give_valid_inputs_or_a_clear_error() {
    let started = std::time::Instant::now();
    let mut rng = SplitMix64::new(0x0051_054f_11e5);
    let (mut accepted, mut rejected) = (0, 0);
    for case in 0..CASES {
        let text = file(&mut rng);
        let result = std::panic::catch_unwind(|| Inputs::from_json(&text))
            .unwrap_or_else(|_| panic!("case {case}: panicked on {text:?}"));
        match result {
            Ok(p) => {
                accepted += 1;
                assert!(
                    FIELDS.iter().all(|f| (f.get)(&p).is_finite()),
                    "case {case}: {text:?} gave {p:?}"
                );
                assert_eq!(p.validate(), Ok(()), "case {case}: {text:?}");
            }
            Err(e) => {
                rejected += 1;
                let message = e.to_string();
                let names_field = e
                    .field()
                    .is_some_and(|f| message.contains(&format!("`{f}`")));
                let names_structure = ["JSON", "object", "byte-order mark", "empty"]
                    .iter()
                    .any(|w| message.contains(w));
                assert!(
                    !message.is_empty() && (names_field || names_structure),
                    "case {case}: {text:?} gave the unclear {message:?}"
                );
            }
        }
    }
    // both outcomes must be well represented for the test to mean anything
    assert!(
        accepted > CASES / 20 && rejected > CASES / 2,
        "{accepted} accepted, {rejected} rejected"
    );
    eprintln!(
        "{CASES} files: {accepted} accepted, {rejected} rejected in {:?}",
        started.elapsed()
    );
}
