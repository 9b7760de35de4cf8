//! A run stopped by SIGINT or SIGTERM mid-way: exit 130 or 143 within a
//! second, only complete files, and a manifest listing exactly them. The
//! xtask binary (this package's, as cargo built it for its tests) runs as
//! a child process, as a user runs it. Unix only (signals).
#![cfg(unix)]

use super::shards::scratch;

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

/// `figures --quick --threads 2 --only ids --out out` as a child, its
/// output discarded.
pub fn quick_figures(ids: &str, out: &std::path::Path) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args([
            "figures",
            "--quick",
            "--threads",
            "2",
            "--only",
            ids,
            "--out",
        ])
        .arg(out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("xtask runs")
}

/// Send `signal` (`INT`, `TERM`) to `child` and wait for it: its exit
/// status and the time from the signal to the exit.
pub fn signal_and_wait(
    child: &mut std::process::Child,
    signal: &str,
) -> (std::process::ExitStatus, std::time::Duration) {
    let sent = std::time::Instant::now();
    let killed = std::process::Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    (status, sent.elapsed())
}

/// The longest a run may take to stop after SIGINT or SIGTERM: every long
/// computation polls the cancel flag at most ~10 ms of work apart.
const STOP_WITHIN: std::time::Duration = std::time::Duration::from_secs(1);

/// The xtask binary as a user runs it (`figures --quick --only ids`: the
/// artifact `after`, then the one to stop), sent `signal` (`INT` or
/// `TERM`) as soon as the manifest lists artifact `after`, so that the
/// next artifact is running; returns the exit status and the time from the
/// signal to the exit. Checks that the manifest lists exactly the files
/// present, with no temporary and no lock left.
fn stop_mid_run(
    signal: &str,
    ids: &str,
    after: &str,
) -> (std::process::ExitStatus, std::time::Duration) {
    let out = scratch(&format!("sig{signal}-{after}"));
    let mut child = quick_figures(ids, &out);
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
    let (status, took) = signal_and_wait(&mut child, signal);

    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap()).unwrap();
    let artifacts = m["artifacts"].as_array().unwrap();
    let stopped = ids.rsplit(',').next().unwrap();
    assert!(
        !artifacts.iter().any(|a| a["id"] == stopped),
        "{signal} after {after}: {stopped} was not stopped mid-way"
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
    let _ = std::fs::remove_dir_all(&out);
    (status, took)
}

/// SIGINT and SIGTERM (what `timeout` and CI send) stop a run within
/// [`STOP_WITHIN`] in each long artifact — the convergence ladder's
/// Lyapunov runs, Figure 8's classified orbits, the continuation of the
/// bifurcation table, the audit — with exit 130 / 143, leaving a manifest
/// true to the files present.
///
/// Each run is `--only` the artifact after which the signal is sent and
/// the one it stops (what a whole run has computed before them is not what
/// is tested, and took half a minute): the stopped artifact runs as in a
/// whole run (the bifurcation table continues the branches of the run,
/// Figure 8's cloud computed by `branches` itself; the audit computes what
/// no figure of the run did, polling the same flag).
#[test]
fn sigint_and_sigterm_mid_run_stop_within_a_second_with_complete_files() {
    // (signal, the run's ids, the artifact after which it is sent: the
    // next one is running, and the exit code)
    let cases = [
        ("INT", "tables,convergence", "tables", 130),
        ("TERM", "fig7,fig8", "fig7", 143),
        ("INT", "branches,bifurcations", "branches", 130),
        ("TERM", "planes,audit", "planes", 143),
    ];
    for (signal, ids, after, code) in cases {
        let (status, took) = stop_mid_run(signal, ids, after);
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
