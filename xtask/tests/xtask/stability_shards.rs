//! `cargo xtask stability` in shards merges (`cargo xtask merge`) to the
//! bytes of the unsharded run, every bad shard set is refused naming the
//! file, and bad input fails before any work naming the option.

use std::path::Path;

use xtask::{Report, XtaskError};

use super::shards::{
    any_sharding_merges_to, merge, refuses_the_common_bad_sets, scratch, shards, xtask,
};

fn stability(out: &Path, extra: &[&str]) -> Result<Report, XtaskError> {
    let mut a = vec![
        "stability",
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
    ];
    a.extend_from_slice(extra);
    xtask(&a)
}

/// The printed reading, 3 values of F, 60 draws of the 4-D box.
const PRINTED: [&str; 4] = ["--sweep", "f:0.3:0.5:3", "--samples", "60"];

#[test]
fn any_sharding_merges_to_the_bytes_of_the_unsharded_run() {
    let d = scratch("stability-bytes");
    let whole = d.join("printed.csv");
    stability(&whole, &PRINTED).unwrap();
    let expected = std::fs::read(&whole).unwrap();
    let text = String::from_utf8(expected.clone()).unwrap();
    assert!(text.starts_with(
        "# fuel-slosh stability v1\n# variant: printed\n# sweep: f:0.3:0.5:3\n# states: box\n\
         # box: -1.5,-1.5,-1.5,-1.5..1.5,1.5,1.5,1.5\n# samples: 60\n# seed: 2013\n"
    ));
    // per value: its attractors, the escapes and the undecided, summing to the draws
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip_while(|l| *l != "value,attractor,count,share,lower,upper")
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    for f in ["0.3", "0.4", "0.5"] {
        let at: Vec<&Vec<&str>> = rows.iter().filter(|r| r[0] == f).collect();
        assert!(at.iter().any(|r| r[1] == "-1") && at.iter().any(|r| r[1] == "-2"));
        let n: usize = at.iter().map(|r| r[2].parse::<usize>().unwrap()).sum();
        assert_eq!(n, 60, "{f}");
    }
    let shard = |file: &Path, k: &str| {
        let mut a = PRINTED.to_vec();
        a.extend(["--shard", k]);
        stability(file, &a).unwrap();
    };
    any_sharding_merges_to(&d, "printed", &expected, &shard);

    // the two-well reading on the slice: chaotic draws matched by their
    // features, attractors born and dying between the two values
    let two_well = [
        "--variant",
        "double-well",
        "--sweep",
        "f:0.55:0.65:2",
        "--samples",
        "24",
        "--slice",
    ];
    let whole = d.join("two-well.csv");
    stability(&whole, &two_well).unwrap();
    let files: Vec<_> = (1..=2)
        .map(|k| {
            let f = d.join(format!("tw{k}.csv"));
            let mut a = two_well.to_vec();
            let s = format!("{k}/2");
            a.extend(["--shard", &s]);
            stability(&f, &a).unwrap();
            f
        })
        .collect();
    let shard_text = std::fs::read_to_string(&files[0]).unwrap();
    assert!(shard_text.contains("\ng,"), "a featured draw");
    let out = d.join("tw-merged.csv");
    merge(&[&files[1], &files[0]], &out).unwrap();
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&whole).unwrap());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn every_bad_stability_shard_set_is_refused_naming_the_file() {
    let d = scratch("stability-bad");
    let args = ["--sweep", "f:0.3:0.4:2", "--samples", "30"];
    let shard = |f: &Path, k: &str| {
        let mut a = args.to_vec();
        a.extend(["--shard", k]);
        stability(f, &a).unwrap();
    };
    let f = shards(&d, "s", 3, &shard);
    refuses_the_common_bad_sets(&d, &f, &shard);
    let out = d.join("m.csv");
    let err = |files: &[&Path]| merge(files, &out).unwrap_err().to_string();

    // another seed: other draws
    let other = d.join("other.csv");
    stability(
        &other,
        &[
            "--sweep",
            "f:0.3:0.4:2",
            "--samples",
            "30",
            "--seed",
            "1",
            "--shard",
            "2/3",
        ],
    )
    .unwrap();
    let e = err(&[&f[0], &other, &f[2]]);
    assert!(
        e.contains("other.csv") && e.contains("its seed is `1`"),
        "{e}"
    );

    let text = std::fs::read_to_string(&f[1]).unwrap();
    // a value's line edited: not the sweep's values
    let moved = d.join("moved.csv");
    std::fs::write(&moved, text.replace("# value 1: 0.4", "# value 1: 0.45")).unwrap();
    let e = err(&[&f[0], &moved, &f[2]]);
    assert!(
        e.contains("moved.csv") && e.contains("values are not those"),
        "{e}"
    );
    // a value missing
    let short = d.join("short.csv");
    std::fs::write(&short, &text[..text.find("# value 1:").unwrap()]).unwrap();
    let e = err(&[&f[0], &short, &f[2]]);
    assert!(e.contains("short.csv") && e.contains("its 1 values"), "{e}");
    // NaN in a row
    let nan = d.join("nan.csv");
    std::fs::write(
        &nan,
        text.replacen("\ne,", "\ne,NaN", 1).replacen("NaN", "x", 1),
    )
    .unwrap();
    let e = err(&[&f[0], &nan, &f[2]]);
    assert!(
        e.contains("nan.csv") && e.contains("is not a number"),
        "{e}"
    );
    // a whole result is not a shard; a basin shard is not a stability one
    let whole = d.join("whole.csv");
    stability(&whole, &args).unwrap();
    let e = err(&[&whole, &f[1], &f[2]]);
    assert!(
        e.contains("whole.csv") && e.contains("a whole stability result"),
        "{e}"
    );
    let basin = d.join("basin.csv");
    xtask(&[
        "basins",
        "--n",
        "4",
        "--shard",
        "1/2",
        "--out",
        basin.to_str().unwrap(),
    ])
    .unwrap();
    let e = err(&[&f[0], &basin]);
    assert!(
        e.contains("basin.csv") && e.contains("not a stability shard file"),
        "{e}"
    );
    assert!(!out.exists(), "nothing written by a refused merge");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_stability_input_fails_before_any_work_naming_the_option() {
    let d = scratch("stability-input");
    let out = d.join("s.csv");
    let run = |args: &[&str]| stability(&out, args).unwrap_err().to_string();
    for (args, says) in [
        (
            &["--samples", "0"][..],
            "--samples: 0: between 1 and 1000000",
        ),
        (&["--samples", "1000001"], "--samples: 1000001: between"),
        (
            &["--sweep", "f:0:1:1001"],
            "--sweep: 1001 values: at most 1000",
        ),
        (
            &["--sweep", "f:0:1:101", "--samples", "20000"],
            "--samples: 20000 draws × 101 values",
        ),
        (&["--sweep", "f:0:1"], "--sweep: "),
        (&["--sweep", "f:1:0:3"], "--sweep: "),
        (&["--sweep", "f:0:inf:3"], "--sweep: "),
        // outside the model's domain: a frequency must be > 0
        (&["--sweep", "omega:-1:1:3"], "--sweep: "),
        (&["--sweep", "theta0:0:1:3"], "--sweep: "),
        (&["--sweep", "nope:0:1:3"], "--sweep: "),
        (
            &["--half-width", "0"],
            "--half-width: \"0\": every half-width is 0",
        ),
        (
            &["--half-width=-1"],
            "--half-width: \"-1\": component 0 is -1",
        ),
        (
            &["--half-width", "NaN"],
            "--half-width: \"NaN\": component 0 is NaN",
        ),
        (
            &["--half-width", "1,2"],
            "--half-width: \"1,2\": one half-width, or four",
        ),
        (
            &["--half-width", "1,1,1,x"],
            "--half-width: \"1,1,1,x\": \"x\" is not a number",
        ),
        (&["--half-width", "100"], "below the escape radius"),
        (
            &["--target-half-width", "0"],
            "--target-half-width: 0: in (0, 0.5)",
        ),
        (
            &["--target-half-width", "0.0001"],
            "--target-half-width: 0.0001",
        ),
        (
            &["--samples", "5", "--shard", "6/7"],
            "--shard: 6/7: more shards than the 5 draws",
        ),
        (&["--shard", "0/3"], "--shard: "),
        (&["--variant", "nope"], "--variant"),
    ] {
        let e = run(args);
        assert!(
            e.starts_with(says) || (says.starts_with("below") && e.contains(says)),
            "{args:?}: {e}"
        );
    }
    let e = xtask(&["stability", "--samples", "1", "--target-half-width", "0.1"])
        .unwrap_err()
        .to_string();
    assert!(e.contains("cannot be used with"), "{e}");
    let e = xtask(&[
        "stability",
        "--threads",
        "0",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("--threads"), "{e}");
    let e = xtask(&["stability", "--out", d.to_str().unwrap()])
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("--out: ") && e.contains("a directory"), "{e}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&d);
}
