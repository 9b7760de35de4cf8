//! The contract measured: each command at its largest accepted size in
//! what sets its memory (the most 0-1 samples a point may read, the
//! largest basin map, the most draws of a stability value), at the least
//! work that reaches it, its peak RSS (reported by the binary,
//! `XTASK_PEAK_RSS`) against the bound its contract accepted; and each
//! command's longest computation stopped by SIGINT or SIGTERM within a
//! second, exit 130 or 143, no output written. Unix only (signals, /proc).
#![cfg(unix)]

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use super::shards::scratch;

/// Run `args` (`{d}`: the scratch directory) with the peak-RSS report;
/// return the report's (peak RSS, accepted memory bound, seconds).
fn measured(d: &std::path::Path, args: &str) -> (f64, f64, f64) {
    let report = d.join("rss.json");
    let _ = std::fs::remove_file(&report);
    let dir = d.to_str().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args.split_whitespace().map(|a| a.replace("{d}", dir)))
        .env(xtask::resources::ENV, &report)
        .output()
        .expect("xtask runs");
    assert!(
        out.status.success(),
        "`{args}`: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).expect("a report")).unwrap();
    let f = |k: &str| r[k].as_f64().unwrap();
    (f("peak_rss_bytes"), f("bound_bytes"), f("seconds"))
}

/// Every command at the size that sets its memory, inside the bound its
/// contract accepted (and that bound inside the machine's).
///
/// The basin map and the stability value run at 400 × 400 points and 10⁵
/// draws here (the test budget); `XTASK_BOUNDS_FULL=1` runs them at the
/// largest accepted sizes, 1000 × 1000 and 10⁶ (90 s; `docs/contracts.md`
/// gives that run's figures).
#[test]
fn every_command_stays_inside_its_memory_bound() {
    let d = scratch("bounds");
    let full = std::env::var_os("XTASK_BOUNDS_FULL").is_some();
    let (n, draws) = if full {
        (1000, 1_000_000)
    } else {
        (400, 100_000)
    };
    let basins = format!("basins --n {n} --threads 2 --out {{d}}/b.csv");
    let stability =
        format!("stability --sweep f:0.5:0.5:1 --samples {draws} --threads 2 --out {{d}}/s.csv");
    // (command, what is largest, its command line)
    let cases = [
        (
            "plane",
            "16 points of 2e4 0-1 samples each (the most a point may read)",
            "plane --variant double-well --x f:0.1:0.11:16 --y zeta:0.1:0.1:1 --periods \
             --transient 1 --record 5000 --threads 2 --out {d}/p.csv",
        ),
        (
            "classify",
            "one point of 2e4 0-1 samples",
            "classify --variant double-well --periods --transient 1 --record 5000",
        ),
        (
            "basins",
            "the map (printed: its points escape early)",
            basins.as_str(),
        ),
        (
            "stability",
            "one value's draws (printed)",
            stability.as_str(),
        ),
        (
            "merge",
            "the two shards of a 300 × 300 basin map",
            "merge {d}/b1.csv {d}/b2.csv --out {d}/bm.csv",
        ),
    ];
    for k in 1..=2 {
        measured(
            &d,
            &format!("basins --n 300 --shard {k}/2 --threads 2 --out {{d}}/b{k}.csv"),
        );
    }
    let mut table = Vec::new();
    for (command, what, args) in cases {
        let (rss, bound, seconds) = measured(&d, args);
        table.push(format!(
            "{command}: {what}: peak {:.0} MB, bound {:.0} MB, {seconds:.1} s",
            rss / 1e6,
            bound / 1e6
        ));
        assert!(rss > 0.0, "{command}: no peak reported");
        assert!(
            bound > 0.0 && rss <= bound,
            "{command}: peak {rss} B beyond its bound {bound} B"
        );
        assert!(bound <= xtask::contract::MAX_BYTES, "{command}: {bound}");
    }
    eprintln!("measured bounds:\n  {}", table.join("\n  "));
    let _ = std::fs::remove_dir_all(&d);
}

/// The longest computation of each command, stopped `after` its start by
/// `signal`: exit 128 + the signal within a second, its output not
/// written. Returns the latency.
fn stopped(d: &std::path::Path, args: &str, signal: &str, code: i32) -> Duration {
    let dir = d.to_str().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args.split_whitespace().map(|a| a.replace("{d}", dir)))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("xtask runs");
    // each run takes many seconds unstopped (on an idle host the plane
    // of 40 × 40 points once ended inside the wait)
    std::thread::sleep(Duration::from_millis(400));
    assert!(
        child.try_wait().unwrap().is_none(),
        "`{args}` ended before the signal"
    );
    let (status, took) = super::signals::signal_and_wait(&mut child, signal);
    assert_eq!(status.code(), Some(code), "`{args}`: {status}");
    assert!(took <= Duration::from_secs(1), "`{args}`: {took:?}");
    took
}

/// SIGINT and SIGTERM stop every command's longest single computation —
/// one long orbit (classify: 10⁶ forcing periods), a plane's points, a
/// basin map, a stability value, a Newton continuation (curves), the
/// audit — within a second, leaving no output.
#[test]
fn every_command_stops_within_a_second_of_a_signal() {
    let d = scratch("stop-all");
    let cases = [
        (
            "classify --variant double-well --periods --transient 1000000 --record 100",
            "INT",
            130,
        ),
        (
            "plane --variant double-well --x f:0.05:0.2:200 --y zeta:0.1:0.3:200 --out {d}/p.csv",
            "TERM",
            143,
        ),
        (
            "basins --variant double-well --n 300 --out {d}/b.csv",
            "INT",
            130,
        ),
        (
            "stability --variant double-well --samples 20000 --out {d}/s.csv",
            "TERM",
            143,
        ),
        (
            "curves --x f:0:1 --y omega:0.5:2 --variant double-well --out {d}/c",
            "INT",
            130,
        ),
        ("audit --quick --out {d}/paper", "TERM", 143),
    ];
    let mut latencies = Vec::new();
    for (args, signal, code) in cases {
        let took = stopped(&d, args, signal, code);
        latencies.push(format!("{}: {took:?}", args.split(' ').next().unwrap()));
    }
    for f in ["p.csv", "b.csv", "s.csv"] {
        assert!(!d.join(f).exists(), "{f} written by a stopped run");
    }
    eprintln!("stopped after the signal: {}", latencies.join(", "));
    let _ = std::fs::remove_dir_all(&d);
}

/// A `kill -9` at several points of a figures run never leaves a claimed
/// file that is not the complete file of the entry claiming it: every
/// file the manifest lists has the bytes of an unstopped run, and the
/// manifest lists as not written what the run had not finished. A run
/// after it completes the directory to the unstopped run's bytes.
#[test]
fn a_kill_9_anywhere_leaves_no_truncated_or_stale_claimed_file() {
    let ids = "fig4,fig5,tables";
    let run = |out: &std::path::Path| super::signals::quick_figures(ids, out);
    let reference = scratch("kill9-ref");
    let start = Instant::now();
    assert!(run(&reference).wait().unwrap().success());
    let whole = start.elapsed();
    let manifest = |d: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("manifest.json")).unwrap()).unwrap()
    };
    // kill at 5 %, 25 %, 50 % and 80 % of the unstopped run's time
    for (i, fraction) in [0.05, 0.25, 0.5, 0.8].into_iter().enumerate() {
        let d = scratch(&format!("kill9-{i}"));
        let mut child = run(&d);
        std::thread::sleep(whole.mul_f64(fraction));
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        let Ok(text) = std::fs::read_to_string(d.join("manifest.json")) else {
            continue; // killed before the first manifest: nothing claimed
        };
        let m: serde_json::Value = serde_json::from_str(&text).expect("a whole manifest");
        for e in m["artifacts"].as_array().unwrap() {
            for f in e["files"].as_array().unwrap() {
                let f = f.as_str().unwrap();
                let got = std::fs::read(d.join(f)).unwrap_or_default();
                let want = std::fs::read(reference.join(f)).unwrap();
                assert!(
                    got == want,
                    "kill at {fraction}: {f} claimed but not complete"
                );
            }
        }
        // the next run finishes what the stopped one left
        assert!(run(&d).wait().unwrap().success());
        let (a, b) = (manifest(&d), manifest(&reference));
        assert_eq!(a["not_written"], b["not_written"], "kill at {fraction}");
        assert!(
            a.get("not_written").is_none(),
            "a finished run lists nothing as not written"
        );
        let _ = std::fs::remove_dir_all(&d);
    }
    let _ = std::fs::remove_dir_all(&reference);
}
