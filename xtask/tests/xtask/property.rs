//! A property test of the command lines (proptest): `plane`, `classify`,
//! `basins` and `stability` command lines built from numbers of every
//! magnitude and spelling (NaN, inf, negative, huge, tiny, not a number),
//! parsed and planned in process — planning computes nothing, so a few
//! hundred lines take a second. Every line is accepted by the contract
//! ([`xtask::contract`]: within its steps and memory bounds) or refused
//! with a message that names the option at fault; none panics. A failure
//! shrinks to the smallest line that fails.

use clap::Parser;
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::{Config, RngSeed, TestRunner};

/// A number as a user might type it.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-3.0f64..3.0).prop_map(|v| format!("{v}")),
        (0u32..2000).prop_map(|v| v.to_string()),
        (-320i32..320).prop_map(|e| format!("1e{e}")),
        select(vec![
            "NaN", "nan", "inf", "-inf", "Infinity", "0", "-0", "1e999", "abc", "", "0x10", "1,5",
        ])
        .prop_map(String::from),
    ]
}

/// A count as a user might type it.
fn count() -> impl Strategy<Value = String> {
    prop_oneof![
        (0u64..100).prop_map(|v| v.to_string()),
        select(vec![
            "100000",
            "100001",
            "1000000000",
            "-1",
            "2.5",
            "nan",
            ""
        ])
        .prop_map(String::from),
    ]
}

/// A parameter name, mostly real ones.
fn name() -> impl Strategy<Value = String> {
    select(vec![
        "f", "omega", "zeta", "k_c", "c_s", "beta", "theta0", "nope", "",
    ])
    .prop_map(String::from)
}

/// `name:min:max:n`, sometimes malformed.
fn axis() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (name(), number(), number(), count()).prop_map(|(a, b, c, d)| format!("{a}:{b}:{c}:{d}")),
        1 => (name(), number()).prop_map(|(a, b)| format!("{a}:{b}")),
    ]
}

/// Options every integrating command may take: windows, step, shard.
fn windows() -> impl Strategy<Value = Vec<String>> {
    let opt = |flag: &'static str, v: BoxedStrategy<String>| {
        prop::option::of(v).prop_map(move |v| v.map(|v| vec![format!("--{flag}={v}")]))
    };
    (
        opt("transient", number().boxed()),
        opt("record", number().boxed()),
        opt("dt", number().boxed()),
        opt("max-record", number().boxed()),
        opt(
            "shard",
            (count(), count())
                .prop_map(|(k, n)| format!("{k}/{n}"))
                .boxed(),
        ),
    )
        .prop_map(|(a, b, c, d, e)| [a, b, c, d, e].into_iter().flatten().flatten().collect())
}

/// One command line (without the program name).
fn line() -> impl Strategy<Value = Vec<String>> {
    prop_oneof![
        (axis(), axis(), windows()).prop_map(|(x, y, w)| {
            let mut v = vec!["plane".into(), format!("--x={x}"), format!("--y={y}")];
            v.extend(w);
            v.push("--out=/tmp/xtask-property-never-written.csv".into());
            v
        }),
        (name(), number(), windows()).prop_map(|(n, v, w)| {
            let mut l = vec!["classify".into(), format!("--set={n}={v}")];
            l.extend(w.into_iter().filter(|o| !o.starts_with("--shard")));
            l
        }),
        (count(), prop::option::of(number()), windows()).prop_map(|(n, f, w)| {
            let mut l = vec!["basins".into(), format!("--n={n}")];
            l.extend(f.map(|f| format!("--f={f}")));
            l.extend(w.into_iter().filter(|o| o.starts_with("--shard")));
            l.push("--out=/tmp/xtask-property-never-written.csv".into());
            l
        }),
        (
            axis(),
            prop::option::of(count()),
            prop::option::of(number())
        )
            .prop_map(|(s, n, h)| {
                let mut l = vec!["stability".into(), format!("--sweep={s}")];
                l.extend(n.map(|n| format!("--samples={n}")));
                l.extend(h.map(|h| format!("--half-width={h}")));
                l.push("--out=/tmp/xtask-property-never-written.csv".into());
                l
            }),
    ]
}

/// Plan one line in process: `Ok` if the contract accepted it, else the
/// error's text (clap's own errors included).
fn plan(line: &[String]) -> Result<(), String> {
    let cli = xtask::Cli::try_parse_from(
        std::iter::once("cargo-xtask".to_string()).chain(line.iter().cloned()),
    )
    .map_err(|e| e.to_string())?;
    let r = match &cli.command {
        xtask::Command::Plane(a) => xtask::plane_cmd::plan(a).map(drop),
        xtask::Command::Classify(a) => xtask::classify_cmd::plan(a).map(drop),
        xtask::Command::Basins(a) => xtask::basins_cmd::plan(a).map(drop),
        xtask::Command::Stability(a) => xtask::stability_cmd::plan(a).map(drop),
        _ => unreachable!("only integrating commands are generated"),
    };
    r.map_err(|e| e.to_string())
}

#[test]
fn random_command_lines_are_planned_within_the_contract_or_refused_naming_the_option() {
    let config = Config {
        cases: 2000,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(31),
        ..Config::default()
    };
    let flags = [
        "--x",
        "--y",
        "--transient",
        "--record",
        "--dt",
        "--max-record",
        "--shard",
        "--set",
        "--n",
        "--f",
        "--sweep",
        "--samples",
        "--half-width",
        "omega",
        "plane:",
        "classify:",
        "basins:",
        "stability:",
        "unexpected argument",
        "invalid value",
    ];
    let accepted = std::cell::Cell::new(0u32);
    let result = TestRunner::new(config).run(&line(), |line| {
        xtask::contract::take_checked();
        let outcome = std::panic::catch_unwind(|| plan(&line));
        prop_assert!(outcome.is_ok(), "{line:?} panicked");
        match outcome.unwrap() {
            Ok(()) => {
                accepted.set(accepted.get() + 1);
                let cost = xtask::contract::take_checked();
                prop_assert!(cost.is_some(), "{line:?}: planned without the contract");
                let c = cost.unwrap();
                prop_assert!(
                    c.steps <= xtask::contract::MAX_STEPS && c.bytes <= xtask::contract::MAX_BYTES,
                    "{line:?}: accepted {c:?}"
                );
            }
            Err(message) => prop_assert!(
                flags.iter().any(|f| message.contains(f)),
                "{line:?} gave the unclear {message:?}"
            ),
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    assert!(!std::path::Path::new("/tmp/xtask-property-never-written.csv").exists());
    eprintln!("{} of 2000 generated lines accepted", accepted.get());
}
