//! `cargo xtask figures --quick` end to end: files, manifest, atomicity and
//! input errors, as a user would meet them.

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
        | Report::Merge(_) => {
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
            assert!(len > 100, "{} missing or tiny", path.display());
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

#[test]
fn only_and_variant_select_and_the_manifest_keeps_other_entries() {
    let out = scratch_dir("select");
    run_quick(&out, &["--variant", "hardening"]).unwrap();
    run_quick(&out, &["--only", "fig4", "--variant", "double-well-eq2"]).unwrap();
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let variants: Vec<&str> = manifest["artifacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["variant"].as_str().unwrap())
        .collect();
    assert!(
        variants.contains(&"hardening") && variants.contains(&"double-well-eq2"),
        "{variants:?}"
    );
    assert!(out.join("double-well-eq2/fig4.png").exists());
}

#[test]
fn a_partial_params_file_overrides_table_1() {
    let out = scratch_dir("params-ok");
    let file = out.join("p.json");
    std::fs::write(&file, r#"{"f": 0.0}"#).unwrap();
    let r = run_quick(
        &out,
        &["--variant", "printed", "--params", file.to_str().unwrap()],
    )
    .unwrap();
    let e = r
        .produced
        .iter()
        .find(|e| e.id == "fig4")
        .expect("fig4 produced");
    assert_eq!(e.parameters["f"], 0.0);
    assert_eq!(e.parameters["zeta"], 0.02);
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

#[test]
fn audit_command_writes_both_files_and_names_bad_input() {
    let out = scratch_dir("audit");
    // a temporary left by an interrupted run is cleaned up, as by `figures`
    std::fs::create_dir_all(out.join("evidence")).unwrap();
    std::fs::write(out.join("evidence/.tmp-1-2-fig8.csv"), "junk").unwrap();
    let r = xtask(&[
        "audit",
        "--quick",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ])
    .expect("audit runs");
    let Report::Audit(a) = r else {
        unreachable!("`audit` reports an audit")
    };
    // AUDIT.md, audit.json, the Fig. 7 / Fig. 8 disagreements, the planes
    // at half the step (the plane claim's rung), and the evidence of the
    // two variants without committed figures (four Fig. 7 panels, Fig. 8
    // and the planes' summary each)
    assert_eq!(a.files.len(), 2 + 2 + 2 * 6, "{:?}", a.files);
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
    assert!(std::fs::read_to_string(out.join("AUDIT.md"))
        .unwrap()
        .contains("## Claims at a glance"));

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

/// Files under `root` (relative) other than the manifest, the lock and
/// temporaries; and whether any temporary is present.
fn artifact_files(root: &std::path::Path) -> (std::collections::BTreeSet<String>, bool) {
    fn walk(
        dir: &std::path::Path,
        rel: &str,
        out: &mut std::collections::BTreeSet<String>,
        tmp: &mut bool,
    ) {
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let r = if rel.is_empty() {
                name.clone()
            } else {
                format!("{rel}/{name}")
            };
            if e.file_type().unwrap().is_dir() {
                walk(&e.path(), &r, out, tmp);
            } else if name.starts_with(".tmp-") {
                *tmp = true;
            } else if r != "manifest.json" && name != ".xtask-lock" {
                out.insert(r);
            }
        }
    }
    let (mut files, mut tmp) = (std::collections::BTreeSet::new(), false);
    walk(root, "", &mut files, &mut tmp);
    (files, tmp)
}

/// The longest a run may take to stop after SIGINT or SIGTERM: every long
/// computation polls the cancel flag at most ~10 ms of work apart.
const STOP_WITHIN: std::time::Duration = std::time::Duration::from_secs(1);

/// The release xtask as a user runs it (`figures --quick`), sent `signal`
/// (`INT` or `TERM`) as soon as the manifest lists artifact `after`, so
/// that the next artifact is running; returns the exit status and the time
/// from the signal to the exit. Checks that the manifest lists exactly the
/// files present, with no temporary and no lock left.
#[cfg(unix)]
fn stop_mid_run(signal: &str, after: &str) -> (std::process::ExitStatus, std::time::Duration) {
    let out = scratch_dir(&format!("sig{signal}-{after}"));
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut child = std::process::Command::new(cargo)
        .current_dir(end_to_end::workspace_root())
        .args(["run", "--quiet", "--release", "-p", "xtask", "--"])
        .args(["figures", "--quick", "--threads", "2", "--out"])
        .arg(&*out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("cargo runs");
    let manifest = out.join("manifest.json");
    let lists = |id: &str| {
        std::fs::read_to_string(&manifest)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|m| {
                m["artifacts"]
                    .as_array()
                    .map(|a| a.iter().any(|e| e["id"] == id))
            })
            .unwrap_or(false)
    };
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(1200);
    while !lists(after) {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("xtask ended before `{after}` was in the manifest: {status}");
        }
        assert!(std::time::Instant::now() < deadline, "no `{after}` in time");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // `cargo run` execs the xtask on Unix, so the child's pid is the xtask's
    let sent = std::time::Instant::now();
    let killed = std::process::Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    let took = sent.elapsed();

    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap()).unwrap();
    let artifacts = m["artifacts"].as_array().unwrap();
    assert!(
        !artifacts.iter().any(|a| a["id"] == "audit"),
        "{signal} after {after}: the run was not stopped mid-way"
    );
    let listed: std::collections::BTreeSet<String> = artifacts
        .iter()
        .flat_map(|a| a["files"].as_array().unwrap())
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    let (present, tmp) = artifact_files(&out);
    assert!(!tmp, "{signal} after {after}: a temporary was left behind");
    assert_eq!(
        listed, present,
        "{signal} after {after}: manifest and files disagree"
    );
    assert!(
        !out.join(".xtask-lock").exists(),
        "{signal} after {after}: lock left behind"
    );
    (status, took)
}

/// SIGINT and SIGTERM (what `timeout` and CI send) stop a run within
/// [`STOP_WITHIN`] in each long artifact — the convergence ladder's
/// Lyapunov runs, Figure 8's classified orbits, the continuation of the
/// bifurcation table, the audit — with exit 130 / 143, leaving a manifest
/// true to the files present.
#[cfg(unix)]
#[test]
fn sigint_and_sigterm_mid_run_stop_within_a_second_with_complete_files() {
    // (signal, the artifact after which it is sent: the next one is running)
    let cases = [
        ("INT", "tables", 130),   // convergence
        ("TERM", "fig7", 143),    // fig8
        ("INT", "branches", 130), // bifurcations
        ("TERM", "planes", 143),  // audit
    ];
    for (signal, after, code) in cases {
        let (status, took) = stop_mid_run(signal, after);
        assert_eq!(
            status.code(),
            Some(code),
            "{signal} after {after}: {status}"
        );
        assert!(
            took <= STOP_WITHIN,
            "{signal} after {after}: stopped {took:?} after the signal"
        );
    }
}
