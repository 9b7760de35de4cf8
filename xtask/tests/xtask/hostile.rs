//! The hostile corpus: every command and every file it reads (parameter
//! files, shard files, the output path) under crafted bad input —
//! boundaries and just past them, huge and tiny values, NaN and infinity
//! spellings, wrong types, duplicates, truncated files, directories where
//! files belong, unwritable outputs, past the work and memory contract.
//! The xtask binary runs as a child, as a user runs it. Each case asserts
//! a clear error naming the option, file or field and the text as written
//! (or a correct result), exit 1 or 2, never a panic (101), no NaN or
//! infinity in any file written, and the existing output untouched.

use std::path::Path;
use std::process::Command;

use super::shards::scratch;

/// What a case must end with.
enum Expect {
    /// Exit 1 or 2, stderr holding every one of these.
    Err(&'static [&'static str]),
    /// Exit 0.
    Ok,
}

/// One case: the command line (`{d}` is the scratch directory) and what it
/// must end with.
struct Case {
    args: &'static str,
    expect: Expect,
}

const fn err(args: &'static str, says: &'static [&'static str]) -> Case {
    Case {
        args,
        expect: Expect::Err(says),
    }
}

const fn ok(args: &'static str) -> Case {
    Case {
        args,
        expect: Expect::Ok,
    }
}

/// Files of the corpus, written into the scratch directory.
const FILES: &[(&str, &str)] = &[
    ("nan.json", r#"{"f": NaN}"#),
    ("snan.json", r#"{"f": "nan"}"#),
    ("inf.json", r#"{"f": Infinity}"#),
    ("big.json", r#"{"f": 1e999}"#),
    ("type.json", r#"{"f": true}"#),
    ("dup.json", r#"{"f": 0.1, "f": 0.2}"#),
    ("trunc.json", r#"{"f": 0."#),
    ("unknown.json", r#"{"g": 1}"#),
    ("empty.json", ""),
    ("neg.json", r#"{"omega": -0.0}"#),
    ("tiny.json", r#"{"omega": 1e-300}"#),
    ("huge.json", r#"{"omega": 1e300}"#),
    ("array.json", r#"[0.1]"#),
    ("ok.json", r#"{"f": 0.1}"#),
    // shard files for merge
    ("junk.csv", "\u{0}\u{1}not a shard\n"),
    ("empty.csv", ""),
    (
        "plane_head.csv",
        "# fuel-slosh plane v2\n# variant: printed\n",
    ),
];

/// The cases of every command (see the module docs), by command.
fn corpus() -> Vec<(&'static str, Vec<Case>)> {
    // the parameter-file cases every command that reads one shares
    let params = |cmd: &'static str| -> Vec<Case> {
        let c = |file: &str, says: &'static [&'static str]| {
            let args: &'static str =
                Box::leak(format!("{cmd} --params {{d}}/{file}").into_boxed_str());
            err(args, says)
        };
        let mut v = vec![
            c("nan.json", &["nan.json", "`f`", "NaN"]),
            c("snan.json", &["snan.json", "`f`", "\"nan\""]),
            c("inf.json", &["inf.json", "`f`", "Infinity"]),
            c("big.json", &["big.json", "`f`", "1e999"]),
            c("type.json", &["type.json", "`f`", "true"]),
            c("dup.json", &["dup.json", "`f`", "more than once"]),
            c("trunc.json", &["trunc.json", "line 1"]),
            c("unknown.json", &["unknown.json", "`g`"]),
            c("empty.json", &["empty.json", "empty"]),
            c("array.json", &["array.json"]),
            c("neg.json", &["neg.json", "omega"]),
            c("dir.json", &["dir.json", "directory"]),
            c("missing.json", &["missing.json", "No such file"]),
        ];
        // ω at the edges of the double: every command that integrates
        // whole forcing periods refuses them, naming the file
        if !cmd.starts_with("figures") {
            v.push(c("tiny.json", &["tiny.json", "1e-300"]));
            v.push(c("huge.json", &["huge.json", "1e300"]));
        }
        v
    };
    let with = |mut v: Vec<Case>, more: Vec<Case>| {
        v.extend(more);
        v
    };
    vec![
        (
            "figures",
            with(
                params("figures --quick --only fig4 --out {d}/fig"),
                vec![
                    // fig4 integrates a fixed window at a fixed step: any
                    // finite ω is a run it can make (no NaN written)
                    ok("figures --quick --only fig4 --params {d}/tiny.json --out {d}/fig1"),
                    ok("figures --quick --only fig4 --params {d}/huge.json --out {d}/fig2"),
                    err("figures --quick --only fig8 --params {d}/tiny.json --out {d}/fig", &["tiny.json", "omega"]),
                    err("figures --quick --only fig8 --params {d}/huge.json --out {d}/fig", &["huge.json", "omega"]),
                    err("figures --quick --only nosuch --out {d}/fig", &["nosuch"]),
                    err("figures --quick --only fig4 --variant nope --out {d}/fig", &["nope"]),
                    err("figures --quick --only fig4 --threads 0 --out {d}/fig", &["--threads"]),
                    err("figures --quick --only fig4 --threads 99999 --out {d}/fig", &["99999"]),
                    err("figures --quick --only fig4 --out {d}/out.csv", &["out.csv"]),
                    err("figures --quick --only fig4 --out /proc/xtask-no", &["/proc/xtask-no"]),
                    err("figures --check --quick", &["--quick"]),
                ],
            ),
        ),
        (
            "audit",
            with(
                params("audit --quick --out {d}/paper"),
                vec![
                    err("audit --quick --out {d}/out.csv", &["out.csv"]),
                    err("audit --quick --threads 0 --out {d}/paper", &["--threads"]),
                ],
            ),
        ),
        (
            "plane",
            with(
                params("plane --x f:0:1:2 --y zeta:0.1:0.2:2 --out {d}/out.csv"),
                vec![
                    err("plane --x f:0:1 --y zeta:0:1:2 --out {d}/out.csv", &["--x", "f:0:1"]),
                    err("plane --x f:0:1:0 --y zeta:0:1:2 --out {d}/out.csv", &["--x"]),
                    err("plane --x f:NaN:1:2 --y zeta:0:1:2 --out {d}/out.csv", &["--x", "NaN"]),
                    err("plane --x f:0:inf:2 --y zeta:0:1:2 --out {d}/out.csv", &["--x", "inf"]),
                    err("plane --x g:0:1:2 --y zeta:0:1:2 --out {d}/out.csv", &["--x", "g"]),
                    err("plane --x f:0:1:2 --y f:0:1:2 --out {d}/out.csv", &["--y"]),
                    err("plane --x f:0:1:100001 --y zeta:0:1:2 --out {d}/out.csv", &["--x", "100001", "100000"]),
                    err("plane --x f:0:1:1000 --y omega:0.5:2:1000 --out {d}/out.csv", &["1000 × 1000", "--shard"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --dt 1e-9 --out {d}/out.csv", &["RK4 steps", "--dt"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --dt 2 --out {d}/out.csv", &["--dt", "2"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --dt=-0.01 --out {d}/out.csv", &["--dt"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --record 1e9 --out {d}/out.csv", &["0-1 test", "--record"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --transient nan --out {d}/out.csv", &["--transient"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --periods --transient 1.5 --record 2 --out {d}/out.csv", &["--transient", "1.5"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --shard 5/4 --out {d}/out.csv", &["--shard", "5/4"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --shard 1/5 --out {d}/out.csv", &["--shard", "1/5"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --shard x --out {d}/out.csv", &["--shard", "x"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --out {d}/dir.json", &["dir.json"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --out /proc/xtask-no.csv", &["/proc"]),
                    err("plane --x f:0:1:2 --y zeta:0:1:2 --variant nope --out {d}/out.csv", &["nope"]),
                    err("plane --x omega:0:1:2 --y zeta:0:1:2 --out {d}/out.csv", &["--x"]),
                    ok("plane --x f:0:1:2 --y zeta:0.1:0.2:2 --quick --out {d}/new.csv"),
                    ok("plane --x f:0:1:1 --y zeta:0.1:0.1:1 --quick --params {d}/ok.json --out {d}/one.csv"),
                ],
            ),
        ),
        (
            "classify",
            with(
                params("classify"),
                vec![
                    err("classify --set f", &["--set", "\"f\""]),
                    err("classify --set f=abc", &["--set", "abc"]),
                    err("classify --set g=1", &["--set", "g"]),
                    err("classify --set f=NaN", &["--set"]),
                    err("classify --set omega=0", &["omega"]),
                    err("classify --set omega=1e-9", &["ω = 1e-9", "--set"]),
                    err("classify --record 1e9", &["0-1 test", "--record"]),
                    err("classify --dt 1e-12", &["RK4 steps", "--dt"]),
                    err("classify --max-record soon", &["--max-record", "soon"]),
                    err("classify --periods --record 10", &["--transient"]),
                    ok("classify --transient 20 --record 40 --variant double-well"),
                ],
            ),
        ),
        (
            "basins",
            with(
                params("basins --n 4 --out {d}/out.csv"),
                vec![
                    err("basins --n 1 --out {d}/out.csv", &["--n", "1"]),
                    err("basins --n 1001 --out {d}/out.csv", &["--n", "1001"]),
                    err("basins --n -3 --out {d}/out.csv", &["-3"]),
                    err("basins --f nan --out {d}/out.csv", &["--f"]),
                    err("basins --f inf --out {d}/out.csv", &["--f"]),
                    err("basins --n 4 --shard 17/16 --out {d}/out.csv", &["--shard"]),
                    err("basins --n 4 --shard 1/17 --out {d}/out.csv", &["--shard", "1/17"]),
                    err("basins --n 4 --out {d}/dir.json", &["dir.json"]),
                    err("basins --n 4 --out /proc/xtask-no.csv", &["/proc"]),
                    ok("basins --n 3 --out {d}/b.csv"),
                ],
            ),
        ),
        (
            "stability",
            with(
                params("stability --samples 2 --sweep f:0:1:2 --out {d}/out.csv"),
                vec![
                    err("stability --sweep f:0:1:1001 --out {d}/out.csv", &["--sweep", "1001"]),
                    err("stability --sweep f:0:1 --out {d}/out.csv", &["--sweep"]),
                    err("stability --samples 0 --out {d}/out.csv", &["--samples", "0"]),
                    err("stability --target-half-width 0.7 --out {d}/out.csv", &["--target-half-width", "0.7"]),
                    err("stability --half-width 1,2 --out {d}/out.csv", &["--half-width"]),
                    err("stability --half-width nan --out {d}/out.csv", &["--half-width"]),
                    err("stability --half-width 1e9 --out {d}/out.csv", &["--half-width"]),
                    err("stability --half-width 0 --out {d}/out.csv", &["--half-width"]),
                    err("stability --samples 2 --sweep f:0:1:2 --shard 3/3 --out {d}/out.csv", &["--shard"]),
                    err("stability --samples 2 --sweep f:0:1:2 --out {d}/dir.json", &["dir.json"]),
                    ok("stability --samples 2 --sweep f:0.2:0.3:2 --out {d}/s.csv"),
                ],
            ),
        ),
        (
            "curves",
            with(
                params("curves --x f:0:1 --y omega:0.5:2 --quick --out {d}/cur"),
                vec![
                    err("curves --x f:0:1:3 --y omega:0.5:2 --quick --out {d}/cur", &["--x"]),
                    err("curves --x f:1:0 --y omega:0.5:2 --quick --out {d}/cur", &["--x", "below"]),
                    err("curves --x f:0:1 --y omega:2:3 --quick --out {d}/cur", &["--y"]),
                    err("curves --x f:0:1 --y f:0:1 --quick --out {d}/cur", &["--y"]),
                    err("curves --x f:0:nan --y omega:0.5:2 --quick --out {d}/cur", &["--x"]),
                    err("curves --x f:0:1 --y omega:0.5:2 --quick --out {d}/out.csv", &["out.csv"]),
                ],
            ),
        ),
        (
            "merge",
            vec![
                err("merge {d}/missing.csv --out {d}/m.csv", &["missing.csv"]),
                err("merge {d}/dir.json --out {d}/m.csv", &["dir.json", "directory"]),
                err("merge {d}/junk.csv --out {d}/m.csv", &["junk.csv"]),
                err("merge {d}/empty.csv --out {d}/m.csv", &["empty.csv"]),
                err("merge {d}/plane_head.csv --out {d}/m.csv", &["plane_head.csv"]),
                err("merge {d}/out.csv --out {d}/out.csv", &["--out", "also an input"]),
                err("merge {d}/junk.csv --out {d}/dir.json", &["dir.json"]),
            ],
        ),
    ]
}

/// Every file under `d` that holds `nan` or `inf` as a value (a `,nan`
/// cell, a JSON `NaN`), by name.
fn non_finite_files(d: &Path) -> Vec<String> {
    let mut bad = Vec::new();
    for e in walk(d) {
        let Ok(text) = std::fs::read_to_string(&e) else {
            continue;
        };
        let name = e.file_name().unwrap().to_string_lossy().into_owned();
        // the corpus's own hostile inputs hold them on purpose
        if FILES.iter().any(|(f, _)| *f == name) {
            continue;
        }
        let lower = text.to_ascii_lowercase();
        if [",nan", ",inf", ",-inf", ": nan", ": inf", "nan,", "inf,"]
            .iter()
            .any(|p| lower.contains(p))
        {
            bad.push(e.display().to_string());
        }
    }
    bad
}

fn walk(d: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(d).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// Every case of [`corpus`]: the error it must give or a result, no panic,
/// no non-finite value written, the sentinel output untouched. Prints the
/// number of cases per command (the closing note's table).
#[test]
fn every_command_refuses_hostile_input_naming_what_is_wrong() {
    let d = scratch("hostile");
    for (name, text) in FILES {
        std::fs::write(d.join(name), text).unwrap();
    }
    std::fs::create_dir_all(d.join("dir.json")).unwrap();
    let sentinel = "SENTINEL, not to be touched\n";
    std::fs::write(d.join("out.csv"), sentinel).unwrap();
    let dir = d.to_str().unwrap();
    let mut failures = Vec::new();
    let mut counts = Vec::new();
    for (command, cases) in corpus() {
        counts.push(format!("{command} {}", cases.len()));
        for case in cases {
            let args: Vec<String> = case
                .args
                .split_whitespace()
                .map(|a| a.replace("{d}", dir))
                .collect();
            let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
                .args(&args)
                .current_dir(&d)
                .output()
                .expect("xtask runs");
            let stderr = String::from_utf8_lossy(&out.stderr);
            let code = out.status.code();
            let mut why = Vec::new();
            if stderr.contains("panicked") || code == Some(101) {
                why.push("panicked".to_string());
            }
            match &case.expect {
                Expect::Err(says) => {
                    if !matches!(code, Some(1 | 2)) {
                        why.push(format!("exit {code:?}, not 1 or 2"));
                    }
                    for s in *says {
                        if !stderr.contains(s) {
                            why.push(format!("no {s:?} in the error"));
                        }
                    }
                }
                Expect::Ok => {
                    if code != Some(0) {
                        why.push(format!("exit {code:?}"));
                    }
                }
            }
            if std::fs::read_to_string(d.join("out.csv")).ok().as_deref() != Some(sentinel) {
                why.push("the existing output was touched".into());
                std::fs::write(d.join("out.csv"), sentinel).unwrap();
            }
            if !why.is_empty() {
                failures.push(format!(
                    "`{}`: {} — stderr: {stderr}",
                    case.args,
                    why.join("; ")
                ));
            }
        }
    }
    eprintln!("hostile cases per command: {}", counts.join(", "));
    let bad = non_finite_files(&d);
    assert!(bad.is_empty(), "non-finite values written: {bad:?}");
    assert!(
        failures.is_empty(),
        "{} case(s) failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Every command's `--help` states its contract: what it accepts and the
/// bounds that refuse a run before work.
#[test]
fn every_command_help_states_its_contract() {
    use clap::CommandFactory;
    let mut cli = xtask::Cli::command();
    for sub in cli.get_subcommands_mut() {
        let help = sub.render_help().to_string();
        assert!(
            help.contains("Accepts:") && help.contains("Contract:"),
            "{}: {help}",
            sub.get_name()
        );
    }
}

/// Two runs on one output file at once: each writes atomically, so the
/// file that stays is one run's whole file (the bytes of a run alone),
/// never a mix or a truncation; and figures runs on one directory refuse
/// the second while the first holds it (`lock`).
#[test]
fn two_runs_on_one_output_leave_one_whole_file() {
    let d = scratch("two-runs");
    let args = |out: &str| {
        vec![
            "plane".to_string(),
            "--x=f:0:1:4".into(),
            "--y=zeta:0.1:0.2:4".into(),
            "--quick".into(),
            format!("--out={}", d.join(out).display()),
        ]
    };
    let spawn = |out: &str| {
        Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(args(out))
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("xtask runs")
    };
    assert!(spawn("alone.csv").wait().unwrap().success());
    let (mut a, mut b) = (spawn("both.csv"), spawn("both.csv"));
    assert!(a.wait().unwrap().success() && b.wait().unwrap().success());
    assert_eq!(
        std::fs::read(d.join("both.csv")).unwrap(),
        std::fs::read(d.join("alone.csv")).unwrap()
    );
    let stray: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(".tmp-"))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");
    let _ = std::fs::remove_dir_all(&d);
}

/// The claims ledger (`paper/claims.json`, which the audit and every
/// figures run read before any work) mangled the ways a hand edit mangles
/// it: each is refused naming the file and what is wrong, as the audit
/// reads it (`load_ledger_from`, then the coverage of its evaluators).
#[test]
fn a_hostile_claims_ledger_is_refused_naming_the_file_and_the_claim() {
    let d = scratch("ledger");
    let real = std::fs::read_to_string(xtask::paths::claims()).unwrap();
    let first_claim = {
        let a = real.find("    {").unwrap();
        let b = a + real[a..].find("    },\n").unwrap() + "    },\n".len();
        real[a..b].to_string()
    };
    let tolerance = "\"tolerance\": 0.005";
    assert!(real.contains(tolerance));
    let cases: Vec<(&str, String, &[&str])> = vec![
        ("empty", String::new(), &["line 1"]),
        ("truncated", real[..real.len() / 2].to_string(), &["line"]),
        ("not an object", "[1, 2]".into(), &["line 1"]),
        (
            "claims of a wrong type",
            r#"{"paper": "p", "source": "s", "claims": 3}"#.into(),
            &["claims"],
        ),
        (
            "a duplicate id",
            real.replacen(&first_claim, &format!("{first_claim}{first_claim}"), 1),
            &["model.schematics"],
        ),
        (
            "a NaN tolerance",
            real.replacen(tolerance, "\"tolerance\": NaN", 1),
            &["line"],
        ),
        (
            "an overflowing tolerance",
            real.replacen(tolerance, "\"tolerance\": 1e999", 1),
            &["1e999"],
        ),
        (
            "a negative tolerance",
            real.replacen(tolerance, "\"tolerance\": -0.005", 1),
            &["-0.005"],
        ),
        (
            "a claim removed",
            real.replacen(&first_claim, "", 1),
            &["model.schematics"],
        ),
        (
            "an unknown claim",
            real.replacen(
                &first_claim,
                &format!(
                    "{first_claim}{}",
                    first_claim.replace("model.schematics", "model.invented")
                ),
                1,
            ),
            &["model.invented"],
        ),
    ];
    let n = cases.len();
    for (what, text, says) in cases {
        let path = d.join(format!("{}.json", what.replace(' ', "-")));
        std::fs::write(&path, &text).unwrap();
        let e = xtask::inputs::load_ledger_from(&path)
            .and_then(|l| xtask::inputs::check_ledger_coverage(&path, &l))
            .expect_err(what)
            .to_string();
        assert!(e.contains(&*path.to_string_lossy()), "{what}: {e}");
        for s in says {
            assert!(e.contains(s), "{what}: no {s:?} in {e}");
        }
    }
    for missing in [d.join("none.json"), d.clone()] {
        let e = xtask::inputs::load_ledger_from(&missing)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&*missing.to_string_lossy()), "{e}");
    }
    eprintln!("hostile ledgers: {}", n + 2);
    let _ = std::fs::remove_dir_all(&d);
}
