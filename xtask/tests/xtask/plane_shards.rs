//! `cargo xtask plane` in 1, 3 and 7 shards merges to the bytes of the
//! unsharded run, and every bad shard set (missing, duplicated, other
//! settings, other revision, cut short, not a plane file) is refused
//! naming the file.

use std::path::{Path, PathBuf};

use xtask::{Report, XtaskError};

use super::shards::{
    any_sharding_merges_to, merge, refuses_the_common_bad_sets, scratch, shards, xtask,
};

const AXES: [&str; 4] = ["--x", "f:0.2:0.8:7", "--y", "omega:0.9:1.3:5"];

fn plane(out: &Path, extra: &[&str]) -> Result<Report, XtaskError> {
    let o = out.to_str().unwrap();
    let mut a = vec![
        "plane",
        "--quick",
        "--variant",
        "double-well",
        "--out",
        o,
        "--threads",
        "2",
    ];
    a.extend_from_slice(&AXES);
    a.extend_from_slice(extra);
    xtask(&a)
}

/// Shard `k/n` of the test plane into `out`.
fn plane_shard(out: &Path, shard: &str) {
    plane(out, &["--shard", shard]).unwrap();
}

#[test]
fn any_sharding_merges_to_the_bytes_of_the_unsharded_run() {
    let d = scratch("plane-bytes");
    let whole = d.join("whole.csv");
    plane(&whole, &[]).unwrap();
    let expected = std::fs::read(&whole).unwrap();
    let text = String::from_utf8(expected.clone()).unwrap();
    assert!(text.starts_with("# fuel-slosh plane v2\n# variant: double-well\n"));
    assert!(text.contains("# shard: 1/1\n# points: 0..35\n"));
    assert_eq!(text.lines().count(), 10 + 35);
    any_sharding_merges_to(&d, "s", &expected, &plane_shard);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn every_bad_shard_set_is_refused_naming_the_file() {
    let d = scratch("plane-bad");
    let f = shards(&d, "s", 3, &plane_shard);
    refuses_the_common_bad_sets(&d, &f, &plane_shard);
    let out = d.join("m.csv");
    let err = |files: &[&Path]| merge(files, &out).unwrap_err().to_string();

    // other settings: another parameter file
    let params = d.join("p.json");
    std::fs::write(&params, r#"{"zeta": 0.03}"#).unwrap();
    let other = d.join("other.csv");
    plane(
        &other,
        &["--shard", "2/3", "--params", params.to_str().unwrap()],
    )
    .unwrap();
    let e = err(&[&f[0], &other, &f[2]]);
    assert!(
        e.contains("other.csv does not belong with") && e.contains("its inputs is"),
        "{e}"
    );

    // not a plane file
    let junk = d.join("junk.csv");
    std::fs::write(&junk, "a,b\n1,2\n").unwrap();
    let e = err(&[&f[0], &junk]);
    assert!(
        e.starts_with("plane file") && e.contains("junk.csv") && e.contains("not a plane file"),
        "{e}"
    );
    assert!(!out.exists(), "nothing written by a refused merge");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_plane_input_fails_before_any_work_naming_the_option() {
    let d = scratch("plane-input");
    let out = d.join("p.csv");
    let o = out.to_str().unwrap();
    let run = |args: &[&str]| {
        let mut a = vec!["plane", "--quick", "--out", o];
        a.extend_from_slice(args);
        xtask(&a).unwrap_err().to_string()
    };
    assert!(run(&["--x", "f:0:1", "--y", "omega:1:2:3"]).starts_with("--x: "));
    assert!(run(&["--x", "f:0:1:3", "--y", "omega:-1:2:3"]).starts_with("--y: "));
    assert!(run(&["--x", "theta0:0:1:3", "--y", "omega:1:2:3"]).contains("initial condition"));
    assert!(run(&["--x", "f:0:1:3", "--y", "f:1:2:3"]).starts_with("--y: "));
    assert!(
        run(&["--x", "f:0:1:3", "--y", "omega:1:2:3", "--shard", "0/3"]).starts_with("--shard: ")
    );
    assert!(
        run(&["--x", "f:0:1:2", "--y", "omega:1:2:1", "--shard", "3/3"]).contains("more shards")
    );
    assert!(
        run(&["--x", "f:0:1:3", "--y", "omega:1:2:3", "--variant", "nope"])
            .starts_with("--variant")
    );
    // a forcing frequency whose period exceeds the recording window, on
    // the axis or in the parameter file: refused with the cost, naming it
    let e = run(&["--x", "f:0:1:4", "--y", "omega:1e-6:1e-5:4"]);
    assert!(
        e.contains("omega = 1e-6 in --y omega:") && e.contains("forcing period"),
        "{e}"
    );
    let slow = d.join("slow.json");
    std::fs::write(&slow, r#"{"omega": 1e-15}"#).unwrap();
    let e = run(&[
        "--x",
        "f:0:1:3",
        "--y",
        "k_c:0:1:3",
        "--params",
        slow.to_str().unwrap(),
    ]);
    assert!(
        e.contains("omega = 1e-15 in ") && e.contains("slow.json"),
        "{e}"
    );
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_plane_in_forcing_periods_says_so_and_records_its_time_in_a_manifest() {
    let d = scratch("plane-periods");
    let out = d.join("periods.csv");
    let Report::Plane(r) = plane(
        &out,
        &[
            "--periods",
            "--transient",
            "8",
            "--record",
            "12",
            "--dt",
            "0.02",
        ],
    )
    .unwrap() else {
        panic!("a plane report")
    };
    let text = std::fs::read_to_string(&out).unwrap();
    let settings = text
        .lines()
        .find_map(|l| l.strip_prefix("# settings: "))
        .unwrap();
    assert!(
        settings.contains("dt=0.02 windows=periods transient=8.0 record=12.0"),
        "{settings}"
    );
    // the manifest beside it: the entry format of figures/manifest.json
    assert_eq!(r.manifest, d.join("periods.manifest.json"));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&r.manifest).unwrap()).unwrap();
    assert_eq!(m["id"], "plane");
    assert_eq!(m["variant"], "double-well");
    assert_eq!(m["files"], serde_json::json!(["periods.csv"]));
    assert_eq!(m["summary"]["settings"], settings);
    assert_eq!(m["summary"]["threads"], 2);
    assert_eq!(m["summary"]["points"], "0..35");
    assert!(m["seconds"].as_f64().unwrap() > 0.0);
    assert_eq!(m["seconds"].as_f64().unwrap(), r.seconds);

    // a plane in seconds says so too
    let secs = d.join("seconds.csv");
    plane(&secs, &[]).unwrap();
    let t = std::fs::read_to_string(&secs).unwrap();
    assert!(
        t.contains(" dt=0.01 windows=time transient=40.0 record=60.0 "),
        "{t}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_windows_and_steps_are_refused_naming_the_option() {
    let d = scratch("plane-windows");
    let out = d.join("w.csv");
    let err = |extra: &[&str]| plane(&out, extra).unwrap_err().to_string();
    let e = err(&["--periods", "--transient", "2.5", "--record", "3"]);
    assert!(
        e.starts_with("--transient: 2.5: must be a whole number"),
        "{e}"
    );
    let e = err(&["--periods", "--transient", "2", "--record", "0.5"]);
    assert!(
        e.starts_with("--record: 0.5: must be a whole number"),
        "{e}"
    );
    let e = err(&["--periods", "--transient", "2", "--record", "0"]);
    assert!(e.starts_with("--record: 0: must be"), "{e}");
    let e = err(&["--transient=-1"]);
    assert!(e.starts_with("--transient: -1: must be"), "{e}");
    // periods need both windows stated
    let e = err(&["--periods", "--transient", "2"]);
    assert!(e.contains("--record"), "{e}");
    for dt in ["0", "-0.01", "nan", "2"] {
        let e = err(&[&format!("--dt={dt}")]);
        assert!(e.starts_with("--dt: "), "{e}");
    }
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_merged_plane_gets_a_manifest_with_the_shard_times_summed() {
    let d = scratch("plane-merged-manifest");
    let files = shards(&d, "part", 3, &plane_shard);
    let read = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let shard_seconds: Vec<f64> = files
        .iter()
        .map(|f| {
            read(&f.with_extension("manifest.json"))["seconds"]
                .as_f64()
                .unwrap()
        })
        .collect();
    let out = d.join("merged.csv");
    let refs: Vec<&Path> = files.iter().rev().map(PathBuf::as_path).collect();
    let Report::Merge(r) = merge(&refs, &out).unwrap() else {
        panic!("a merge report")
    };
    assert_eq!(
        r.manifest.as_ref().unwrap(),
        &d.join("merged.manifest.json")
    );
    let m = read(&d.join("merged.manifest.json"));
    assert_eq!(m["files"], serde_json::json!(["merged.csv"]));
    assert_eq!(m["summary"]["shard"], "1/1");
    assert_eq!(m["summary"]["points"], "0..35");
    let total: f64 = shard_seconds.iter().sum();
    assert!((m["seconds"].as_f64().unwrap() - total).abs() <= 1e-12 * total);
    let listed: Vec<&str> = m["summary"]["shards"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["shard"].as_str().unwrap())
        .collect();
    assert_eq!(listed, ["1/3", "2/3", "3/3"], "in shard order");

    // a shard without its manifest: the plane is merged, its time unknown
    std::fs::remove_file(files[1].with_extension("manifest.json")).unwrap();
    let out2 = d.join("merged2.csv");
    let Report::Merge(r) = merge(&refs, &out2).unwrap() else {
        panic!("a merge report")
    };
    let why = r.manifest.unwrap_err();
    assert!(
        why.contains("part2of3.csv") && !why.contains("part1of3.csv"),
        "{why}"
    );
    assert!(!d.join("merged2.manifest.json").exists());
    assert_eq!(std::fs::read(&out2).unwrap(), std::fs::read(&out).unwrap());
    let _ = std::fs::remove_dir_all(&d);
}
