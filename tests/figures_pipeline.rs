//! `cargo xtask figures --quick` end to end: files, manifest, atomicity and
//! input errors, as a user would meet them. One test runs every artifact
//! (the whole pipeline, figures handing their data to the audit); the
//! others run the few artifacts what they check is about (`--only`).

use end_to_end::{scratch_dir, xtask};
use xtask::{Report, XtaskError};

fn run_quick(out: &std::path::Path, extra: &[&str]) -> Result<xtask::FiguresReport, XtaskError> {
    let mut args = vec![
        "figures",
        "--quick",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    xtask(&args).map(|r| match r {
        Report::Figures(f) => f,
        Report::Audit(_)
        | Report::Check(_)
        | Report::Plane(_)
        | Report::Basins(_)
        | Report::Stability(_)
        | Report::Merge(_)
        | Report::Classify(_)
        | Report::Curves(_) => {
            unreachable!("`figures` reports figures")
        }
    })
}

#[test]
fn quick_run_writes_every_file_and_a_manifest() {
    let out = scratch_dir("quick");
    let report = run_quick(&out, &[]).expect("quick run succeeds");

    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let artifacts = manifest["artifacts"].as_array().unwrap();
    // fig4 for the two default variants
    let ids: Vec<(String, String)> = artifacts
        .iter()
        .map(|a| {
            (
                a["id"].as_str().unwrap().to_string(),
                a["variant"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    assert!(ids.contains(&("fig4".into(), "printed".into())), "{ids:?}");
    assert!(
        ids.contains(&("fig4".into(), "double-well".into())),
        "{ids:?}"
    );
    assert!(ids.contains(&("tables".into(), "all".into())), "{ids:?}");
    // every registry entry, and the audit at the end
    for id in ["fig5", "fig6", "fig7", "fig8"] {
        for v in ["printed", "double-well"] {
            assert!(ids.contains(&(id.into(), v.into())), "{id} {v}: {ids:?}");
        }
    }
    assert!(ids.contains(&("lyapunov".into(), "all".into())), "{ids:?}");
    assert!(ids.iter().any(|(id, _)| id == "audit"), "{ids:?}");
    // the audit's evidence has its own entry, before its judging: the
    // planes at half the step and the variants without figures
    let files_of = |id: &str| -> Vec<String> {
        artifacts
            .iter()
            .find(|a| a["id"] == id)
            .unwrap_or_else(|| panic!("no {id} entry: {ids:?}"))["files"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f.as_str().unwrap().to_string())
            .collect()
    };
    let gathered = files_of("audit_evidence");
    assert!(
        gathered
            .iter()
            .any(|f| f.ends_with("evidence/planes_half_step.csv"))
            && gathered
                .iter()
                .any(|f| f.ends_with("evidence/hardening/fig8.csv"))
            && gathered
                .iter()
                .any(|f| f.ends_with("evidence/printed-on-attractor/fig7b_zeta.csv")),
        "{gathered:?}"
    );
    let judged = files_of("audit");
    assert!(
        judged.iter().any(|f| f.ends_with("AUDIT.md"))
            && judged
                .iter()
                .any(|f| f.ends_with("evidence/fig7_vs_fig8.csv"))
            && !judged.iter().any(|f| gathered.contains(f)),
        "{judged:?}"
    );
    let audit =
        std::fs::read_to_string(out.join("AUDIT.md")).expect("the audit is written to --out");
    assert!(audit.contains("`lyap.spectrum`") && audit.contains("quick resolution"));
    for t in [
        "equilibria.md",
        "equilibria.json",
        "paper_equilibrium_check.md",
        "paper_equilibrium_check.json",
        "lyapunov.md",
        "lyapunov.json",
    ] {
        assert!(out.join("tables").join(t).exists(), "tables/{t} missing");
    }
    assert_eq!(report.produced.len(), artifacts.len());

    for a in artifacts {
        for key in [
            "id",
            "variant",
            "files",
            "parameters",
            "seconds",
            "git_revision",
            "quality",
        ] {
            assert!(a.get(key).is_some(), "manifest entry lacks `{key}`: {a}");
        }
        assert_eq!(a["quality"], "quick");
        assert_eq!(a["parameters"]["beta"], 1.2);
        for f in a["files"].as_array().unwrap() {
            let path = out.join(f.as_str().unwrap());
            let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            if path.extension().is_some_and(|e| e == "csv") {
                // a table may be only its header at quick settings (e.g.
                // no quick Fig. 8 value has a certified class to compare)
                let text = std::fs::read_to_string(&path).unwrap_or_default();
                let header = text.lines().next().unwrap_or("");
                assert!(
                    header.contains(','),
                    "{} missing or headless",
                    path.display()
                );
            } else {
                assert!(len > 100, "{} missing or tiny", path.display());
            }
        }
    }

    // fig4 data: header row, finite numbers, and the printed model's escape
    for variant in ["printed", "double-well"] {
        let csv = std::fs::read_to_string(out.join(variant).join("fig4.csv")).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("t,theta,q,phi,psi"));
        for l in lines {
            assert!(
                l.split(',')
                    .all(|c| c.parse::<f64>().is_ok_and(f64::is_finite)),
                "{variant}: bad row {l}"
            );
        }
    }
    let printed = artifacts
        .iter()
        .find(|a| a["id"] == "fig4" && a["variant"] == "printed")
        .unwrap();
    assert_eq!(printed["summary"]["outcome"], "escaped");
    let t_esc = printed["summary"]["escape_time"].as_f64().unwrap();
    assert!((8.0..9.0).contains(&t_esc), "escape time {t_esc}");
    let dw = artifacts
        .iter()
        .find(|a| a["id"] == "fig4" && a["variant"] == "double-well")
        .unwrap();
    assert_eq!(dw["summary"]["outcome"], "completed");

    // no temporaries left behind
    for v in ["printed", "double-well"] {
        for e in std::fs::read_dir(out.join(v)).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.starts_with(".tmp-"), "temporary left: {name}");
        }
    }
}

/// `--only` and `--variant` select (a subset of the registry, of a
/// variant outside the default set), and a second run keeps the entries
/// of the first: what selection does is the same for two cheap ids as for
/// the whole registry.
#[test]
fn only_and_variant_select_and_the_manifest_keeps_other_entries() {
    let out = scratch_dir("select");
    run_quick(&out, &["--only", "fig4,tables", "--variant", "hardening"]).unwrap();
    run_quick(&out, &["--only", "fig4", "--variant", "double-well-eq2"]).unwrap();
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let entries: Vec<(&str, &str)> = manifest["artifacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| (a["id"].as_str().unwrap(), a["variant"].as_str().unwrap()))
        .collect();
    assert_eq!(
        entries,
        [
            ("tables", "all"),
            ("fig4", "double-well-eq2"),
            ("fig4", "hardening")
        ],
        "only the selected ids and variants, the first run's kept"
    );
    assert!(out.join("double-well-eq2/fig4.png").exists());
    assert!(out.join("hardening/fig4.png").exists());
}

/// A parameter file reaches every artifact of the run: a per-variant one
/// (fig4) and one over all variants (tables) are enough to show it.
#[test]
fn a_partial_params_file_overrides_table_1() {
    let out = scratch_dir("params-ok");
    let file = out.join("p.json");
    std::fs::write(&file, r#"{"f": 0.0}"#).unwrap();
    let r = run_quick(
        &out,
        &[
            "--only",
            "fig4,tables",
            "--variant",
            "printed",
            "--params",
            file.to_str().unwrap(),
        ],
    )
    .unwrap();
    assert_eq!(r.produced.len(), 2, "{:?}", r.produced);
    for e in &r.produced {
        assert_eq!(e.parameters["f"], 0.0, "{}", e.id);
        assert_eq!(e.parameters["zeta"], 0.02, "{}", e.id);
    }
    let e = r
        .produced
        .iter()
        .find(|e| e.id == "fig4")
        .expect("fig4 produced");
    // unforced, the printed model decays to its stable origin instead of escaping
    assert_eq!(e.summary["outcome"], "completed");
}

#[test]
fn bad_params_fail_before_anything_is_written() {
    let out = scratch_dir("params-bad");
    let sentinel = out.join("manifest.json");
    std::fs::write(&sentinel, "previous").unwrap();
    let file = out.join("bad.json");

    std::fs::write(&file, r#"{"zeta": -0.5}"#).unwrap();
    let e = run_quick(&out, &["--params", file.to_str().unwrap()]).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("bad.json") && msg.contains("zeta") && msg.contains("-0.5"),
        "{msg}"
    );
    assert_eq!(e.exit_code(), 1);

    std::fs::write(&file, "{\"beta\": 1.2,,}").unwrap();
    let msg = run_quick(&out, &["--params", file.to_str().unwrap()])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("bad.json") && msg.contains("line 1"), "{msg}");

    std::fs::write(&file, r#"{"betta": 1.0}"#).unwrap();
    let msg = run_quick(&out, &["--params", file.to_str().unwrap()])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("unknown field `betta`"), "{msg}");

    let missing = out.join("nope.json");
    let msg = run_quick(&out, &["--params", missing.to_str().unwrap()])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("nope.json"), "{msg}");

    assert_eq!(
        std::fs::read_to_string(&sentinel).unwrap(),
        "previous",
        "existing output was touched"
    );
    assert_eq!(
        std::fs::read_dir(&out).unwrap().count(),
        2,
        "nothing new may be written"
    );
}

#[test]
fn bad_selections_are_named() {
    let out = scratch_dir("bad-select");
    let msg = run_quick(&out, &["--only", "fig99"])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("fig99") && msg.contains("fig4"), "{msg}");
    let msg = run_quick(&out, &["--variant", "doublewell"])
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("doublewell") && msg.contains("double-well"),
        "{msg}"
    );
    let msg = run_quick(&out, &["--threads", "0"])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("--threads"), "{msg}");
    // bounded: an absurd count is refused at once, naming value and bound
    let start = std::time::Instant::now();
    let msg = xtask(&[
        "figures",
        "--quick",
        "--threads",
        "100000",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err()
    .to_string();
    let max = xtask::inputs::max_threads().to_string();
    assert!(
        msg.contains("--threads") && msg.contains("100000") && msg.contains(&max),
        "{msg}"
    );
    assert!(start.elapsed().as_secs() < 5, "took {:?}", start.elapsed());
    let e = xtask(&["figures", "--frobnicate"]).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), 0);
}

/// `cargo xtask audit` writes its files (every claim judged, the evidence
/// of the variants without figures), cleans up and releases its lock.
///
/// What is checked is the command's, not the dynamics': under a slosh
/// damping so large that every run escapes at its first step the audit
/// writes the same files in under a second (at Table 1, 13 s). The audit
/// at Table 1 runs in `quick_run_writes_every_file_and_a_manifest` (on the
/// figures' data) and in the figures crate's tests (on its own).
#[test]
fn audit_command_writes_both_files_and_names_bad_input() {
    let out = scratch_dir("audit");
    // a temporary left by an interrupted run is cleaned up, as by `figures`
    std::fs::create_dir_all(out.join("evidence")).unwrap();
    std::fs::write(out.join("evidence/.tmp-1-2-fig8.csv"), "junk").unwrap();
    let escaping = out.join("escaping.json");
    std::fs::write(&escaping, r#"{"c_s": 1e300}"#).unwrap();
    let r = xtask(&[
        "audit",
        "--quick",
        "--threads",
        "2",
        "--params",
        escaping.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .expect("audit runs");
    let Report::Audit(a) = r else {
        unreachable!("`audit` reports an audit")
    };
    // AUDIT.md, audit.json, the verdict picture (PNG, SVG), a page per
    // claim, the Fig. 7 / Fig. 8
    // disagreements, the planes at half the step (the plane claim's rung),
    // and the evidence of the two variants without committed figures (four
    // Fig. 7 panels, Fig. 8 and the planes' summary each); no second
    // reading's evidence, as these parameters leave no bounded attractor
    // at Table 1 (the quick run at Table 1 has it)
    let claims = a.audit.results.len();
    assert_eq!(a.files.len(), 2 + 2 + claims + 2 + 2 * 6, "{:?}", a.files);
    assert!(!out.join("evidence/printed-on-attractor").exists());
    assert!(out.join("verdicts.png").is_file() && out.join("verdicts.svg").is_file());
    let pages = std::fs::read_dir(out.join("claims")).unwrap().count();
    assert_eq!(pages, claims, "one page per claim");
    let page = std::fs::read_to_string(out.join("claims/div.bounded.md")).unwrap();
    assert!(
        page.starts_with("# `div.bounded` (qualitative)\n\n[The audit](../AUDIT.md)")
            && page.contains("\nRule: ")
            && page.contains("| `printed` |"),
        "{page}"
    );
    assert!(out.join("evidence/hardening/planes.csv").is_file());
    let half = std::fs::read_to_string(out.join("evidence/planes_half_step.csv")).unwrap();
    // a header, then both planes of every variant
    assert_eq!(half.lines().count(), 1 + 4 * 2, "{half}");
    let off = std::fs::read_to_string(out.join("evidence/fig7_vs_fig8.csv")).unwrap();
    assert_eq!(
        off.lines().next(),
        Some("variant,parameter,value,lambda1,lambda1_sigma,fig8_class")
    );
    assert!(out.join("evidence/hardening/fig8.csv").is_file());
    assert!(
        !out.join("evidence/.tmp-1-2-fig8.csv").exists(),
        "stale temporary kept"
    );
    assert!(!out.join(".xtask-lock").exists(), "lock left behind");
    assert!(out.join("evidence/double-well-eq2/fig7a_f.csv").is_file());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("audit.json")).unwrap()).unwrap();
    assert!(
        json.to_string().contains("lyap.spectrum"),
        "audit.json lacks the claims"
    );
    let md = std::fs::read_to_string(out.join("AUDIT.md")).unwrap();
    assert!(md.contains("## Claims\n") && md.contains("## Glossary"));
    assert!(
        md.contains("| [`div.bounded`](claims/div.bounded.md) |"),
        "{md}"
    );

    let bad = scratch_dir("audit-bad");
    let file = bad.join("p.json");
    std::fs::write(&file, r#"{"omega": 0}"#).unwrap();
    let msg = xtask(&[
        "audit",
        "--quick",
        "--out",
        bad.to_str().unwrap(),
        "--params",
        file.to_str().unwrap(),
    ])
    .unwrap_err()
    .to_string();
    assert!(msg.contains("p.json") && msg.contains("omega"), "{msg}");
    assert_eq!(
        std::fs::read_dir(&bad).unwrap().count(),
        1,
        "nothing but the parameter file"
    );
}

#[test]
fn check_refuses_options_that_change_the_run_before_any_work() {
    let out = scratch_dir("check-usage");
    let dir = out.to_str().unwrap().to_string();
    let params = format!("{dir}/p.json");
    for extra in [
        vec!["--quick"],
        vec!["--only", "fig4"],
        vec!["--variant", "printed"],
        vec!["--out", dir.as_str()],
        vec!["--params", params.as_str()],
    ] {
        let mut args = vec!["figures", "--check"];
        args.extend_from_slice(&extra);
        let e = xtask(&args).unwrap_err();
        let msg = e.to_string();
        assert_eq!(e.exit_code(), 2, "{extra:?}: {msg}");
        assert!(
            matches!(e, XtaskError::Usage(_)) && msg.contains("--check") && msg.contains(extra[0]),
            "{extra:?}: {msg}"
        );
    }
    assert_eq!(
        std::fs::read_dir(&out).unwrap().count(),
        0,
        "nothing written"
    );
}

#[test]
fn an_out_that_is_a_file_fails_first_and_before_any_work() {
    let dir = scratch_dir("out-file");
    let file = dir.join("not-a-dir");
    std::fs::write(&file, "mine").unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"zeta": -0.5}"#).unwrap();
    for out in [file.clone(), file.join("sub")] {
        let start = std::time::Instant::now();
        let e = run_quick(&out, &["--params", bad.to_str().unwrap()]).unwrap_err();
        let msg = e.to_string();
        // the output directory is checked before the parameters
        assert!(
            msg.contains("--out") && msg.contains("not-a-dir") && !msg.contains("zeta"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 1);
        assert!(start.elapsed().as_secs() < 5, "computed first");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    let e = xtask(&["audit", "--quick", "--out", file.to_str().unwrap()]).unwrap_err();
    assert!(e.to_string().contains("not-a-dir"), "{e}");
}

#[test]
fn a_second_run_on_a_locked_directory_fails_at_once_and_a_stale_lock_is_taken_over() {
    let out = scratch_dir("locked");
    let lock = out.join(".xtask-lock");
    // held by a live process (this one)
    let me = std::process::id().to_string();
    std::fs::write(&lock, format!("{me}\n")).unwrap();
    std::fs::write(out.join(".tmp-9-9-inflight.png"), "in flight").unwrap();
    let msg = run_quick(&out, &["--only", "tables"])
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains(&out.display().to_string()) && msg.contains(&me),
        "{msg}"
    );
    assert!(
        out.join(".tmp-9-9-inflight.png").exists(),
        "the other run's in-flight file was deleted"
    );
    assert_eq!(std::fs::read_to_string(&lock).unwrap().trim(), me);
    let msg = xtask(&["audit", "--quick", "--out", out.to_str().unwrap()])
        .unwrap_err()
        .to_string();
    assert!(msg.contains(&me), "{msg}");

    // left by a process that no longer exists (pid_max is at most 2^22);
    // `--only` trims like `--variant`
    std::fs::write(&lock, "4999999\n").unwrap();
    let r = run_quick(
        &out,
        &["--only", " tables", "--variant", "printed, printed"],
    )
    .expect("stale lock taken over");
    assert_eq!(r.produced.len(), 1, "{:?}", r.produced);
    assert!(!lock.exists(), "lock not released");
    assert!(!out.join(".tmp-9-9-inflight.png").exists());
}

#[test]
fn repeated_variants_run_once() {
    let out = scratch_dir("dedupe");
    let r = run_quick(&out, &["--only", "fig4", "--variant", "printed,printed"]).unwrap();
    let ids: Vec<_> = r.produced.iter().map(|e| (&e.id, &e.variant)).collect();
    assert_eq!(ids.len(), 1, "{ids:?}");
}
