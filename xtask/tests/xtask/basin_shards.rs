//! `cargo xtask basins` in 1, 3 and 7 shards merges (`cargo xtask merge`)
//! to the bytes of the unsharded map, and every bad shard set (missing,
//! duplicated, other settings, other revision, cut short, another split,
//! a whole map, not a shard file) is refused naming the file; bad input
//! fails before any work.

use std::path::{Path, PathBuf};

use xtask::{Report, XtaskError};

use super::shards::{
    any_sharding_merges_to, at_revision, merge, refuses_the_common_bad_sets, scratch, shards, xtask,
};

fn basins(out: &Path, extra: &[&str]) -> Result<Report, XtaskError> {
    let mut a = vec!["basins", "--out", out.to_str().unwrap(), "--threads", "2"];
    a.extend_from_slice(extra);
    xtask(&a)
}

#[test]
fn any_sharding_merges_to_the_bytes_of_the_unsharded_map() {
    let d = scratch("basins-bytes");
    // the printed reading (escapes and a captured period-1 orbit), the
    // double-well reading (a chaotic attractor: points matched late, by
    // their features) and the double well at F = 0.6 on 9 × 9 (two points whose
    // features match no discovered attractor: undecided)
    for (variant, n, f) in [
        ("printed", "12", None),
        ("double-well", "6", None),
        ("double-well", "9", Some("0.6")),
    ] {
        let mut args = vec!["--variant", variant, "--n", n];
        args.extend(f.iter().flat_map(|f| ["--f", *f]));
        let stem = format!("{variant}{}", f.unwrap_or(""));
        let whole = d.join(format!("{stem}.csv"));
        basins(&whole, &args).unwrap();
        let expected = std::fs::read(&whole).unwrap();
        let text = String::from_utf8(expected.clone()).unwrap();
        assert!(text.starts_with(&format!(
            "# fuel-slosh basins v3\n# variant: {variant}\n# n: {n}\n"
        )));
        let n: usize = n.parse().unwrap();
        assert!(text.contains(&format!("# shard: 1/1\n# points: 0..{}\n", n * n)));
        assert!(text.contains("\ntheta0,q0,attractor,time,undecided_because\n"));
        assert_eq!(
            text.lines().skip_while(|l| l.starts_with('#')).count(),
            1 + n * n
        );
        let undecided = text.matches(",-2,").count();
        assert_eq!(undecided, if f.is_some() { 2 } else { 0 }, "{text}");
        assert_eq!(text.matches(",no-feature-match\n").count(), undecided);
        let shard = |file: &Path, k: &str| {
            let mut a = args.to_vec();
            a.extend(["--shard", k]);
            basins(file, &a).unwrap();
        };
        any_sharding_merges_to(&d, &stem, &expected, &shard);
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn every_bad_basin_shard_set_is_refused_naming_the_file() {
    let d = scratch("basins-bad");
    let shard = |f: &Path, k: &str| {
        basins(f, &["--n", "8", "--shard", k]).unwrap();
    };
    let f = shards(&d, "s", 3, &shard);
    refuses_the_common_bad_sets(&d, &f, &shard);
    let out = d.join("m.csv");
    let err = |files: &[&Path]| merge(files, &out).unwrap_err().to_string();

    // other settings: another amplitude
    let other = d.join("other.csv");
    basins(&other, &["--n", "8", "--shard", "2/3", "--f", "0.5"]).unwrap();
    let e = err(&[&f[0], &other, &f[2]]);
    assert!(
        e.contains("other.csv does not belong with") && e.contains("its inputs is"),
        "{e}"
    );
    // another grid
    let grid = d.join("grid.csv");
    basins(&grid, &["--n", "9", "--shard", "2/3"]).unwrap();
    let e = err(&[&f[0], &grid, &f[2]]);
    assert!(e.contains("grid.csv") && e.contains("its n is `9`"), "{e}");

    // every shard of another revision than this build's
    let revs: Vec<PathBuf> = f
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let t = std::fs::read_to_string(p).unwrap();
            let r = d.join(format!("rev{k}.csv"));
            std::fs::write(&r, at_revision(&t, "0123abc")).unwrap();
            r
        })
        .collect();
    let e = err(&[&revs[0], &revs[1], &revs[2]]);
    assert!(
        e.contains("rev0.csv") && e.contains("revision 0123abc"),
        "{e}"
    );

    let text = std::fs::read_to_string(&f[1]).unwrap();
    // a garbled row
    let garbled = d.join("garbled.csv");
    std::fs::write(&garbled, text.replacen("\ne,", "\ne,x", 1)).unwrap();
    let e = err(&[&f[0], &garbled, &f[2]]);
    assert!(
        e.contains("garbled.csv") && e.contains("is not a number"),
        "{e}"
    );

    // a quoted cell holding a comma is one cell (CSV): refused naming the
    // file and the line, with the row as written
    let at = text.find("\ne,").unwrap() + 1;
    let end = at + text[at..].find('\n').unwrap();
    let line = text[..at].lines().count() + 1;
    let quoted = d.join("quoted.csv");
    std::fs::write(&quoted, format!("{}e,\"1,5\"{}", &text[..at], &text[end..])).unwrap();
    let e = err(&[&f[0], &quoted, &f[2]]);
    assert!(
        e.contains(&format!(
            "quoted.csv, line {line}: `1,5` is not a number (the row `e,\"1,5\"`)"
        )),
        "{e}"
    );
    // cut short inside its last row (a kind and a comma left)
    let last = text.trim_end().rfind('\n').unwrap() + 1;
    let cut = d.join("cut.csv");
    std::fs::write(&cut, &text[..last + 2]).unwrap();
    let e = err(&[&f[0], &cut, &f[2]]);
    let line = text[..last].lines().count() + 1;
    assert!(e.contains(&format!("cut.csv, line {line}: ")), "{e}");

    // a whole map is not a shard
    let whole = d.join("whole.csv");
    basins(&whole, &["--n", "8"]).unwrap();
    let e = err(&[&whole, &f[1], &f[2]]);
    assert!(
        e.contains("whole.csv") && e.contains("a whole basin map, not a shard"),
        "{e}"
    );
    // not a shard file among shard files
    let junk = d.join("junk.csv");
    std::fs::write(&junk, "a,b\n1,2\n").unwrap();
    let e = err(&[&f[0], &junk]);
    assert!(
        e.contains("junk.csv") && e.contains("not a basin shard file"),
        "{e}"
    );
    assert!(!out.exists(), "nothing written by a refused merge");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_basin_input_fails_before_any_work_naming_the_option() {
    let d = scratch("basins-input");
    let out = d.join("b.csv");
    let run = |args: &[&str]| basins(&out, args).unwrap_err().to_string();
    assert!(run(&["--n", "1"]).starts_with("--n: "));
    assert!(run(&["--n", "100000"]).starts_with("--n: "));
    assert!(run(&["--n", "1001"]).contains("between 2 and 1000"));
    assert!(run(&["--f", "inf"]).starts_with("--f: "));
    assert!(run(&["--shard", "0/3"]).starts_with("--shard: "));
    assert!(run(&["--n", "2", "--shard", "3/5"]).contains("more shards"));
    assert!(run(&["--variant", "nope"]).starts_with("--variant"));
    let e = xtask(&["basins", "--out", out.to_str().unwrap(), "--threads", "0"])
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("--threads"), "{e}");
    let e = xtask(&["basins", "--out", d.to_str().unwrap()])
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("--out: ") && e.contains("a directory"), "{e}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&d);
}
