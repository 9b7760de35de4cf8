//! What the plane and the basin tests share: a scratch directory, the
//! xtask run in process, `merge`, and the checks every kind of shard set
//! must pass (any sharding merges to the bytes of the unsharded run; the
//! bad sets both kinds refuse alike).

use std::path::{Path, PathBuf};

use xtask::{Report, XtaskError};

/// A fresh, empty directory for test `name` (this process's).
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("xtask-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `cargo xtask <args>`, in process.
pub fn xtask(args: &[&str]) -> Result<Report, XtaskError> {
    let mut all = vec!["cargo-xtask"];
    all.extend_from_slice(args);
    xtask::run(all)
}

/// `cargo xtask merge <files> --out <out>`.
pub fn merge(files: &[&Path], out: &Path) -> Result<Report, XtaskError> {
    let mut a = vec!["merge"];
    a.extend(files.iter().map(|f| f.to_str().unwrap()));
    a.extend(["--out", out.to_str().unwrap()]);
    xtask(&a)
}

/// Write shards `1/count … count/count` of one run with `shard(file,
/// "K/N")` as `d/{stem}{k}of{count}.csv`.
pub fn shards(d: &Path, stem: &str, count: usize, shard: &impl Fn(&Path, &str)) -> Vec<PathBuf> {
    (1..=count)
        .map(|k| {
            let f = d.join(format!("{stem}{k}of{count}.csv"));
            shard(&f, &format!("{k}/{count}"));
            f
        })
        .collect()
}

/// In 1, 3 and 7 shards (even and uneven ranges), merged in reverse
/// order, the run is the bytes `whole` of the unsharded one.
pub fn any_sharding_merges_to(d: &Path, stem: &str, whole: &[u8], shard: &impl Fn(&Path, &str)) {
    for count in [1usize, 3, 7] {
        let files = shards(d, stem, count, shard);
        let mut refs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
        refs.reverse(); // any order
        let out = d.join(format!("{stem}-merged{count}.csv"));
        merge(&refs, &out).unwrap();
        assert_eq!(
            std::fs::read(&out).unwrap(),
            whole,
            "{stem}, {count} shards"
        );
    }
}

/// `text` with its `# git_revision:` line saying `rev`.
pub fn at_revision(text: &str, rev: &str) -> String {
    let line = text
        .lines()
        .find(|l| l.starts_with("# git_revision: "))
        .unwrap();
    text.replace(line, &format!("# git_revision: {rev}"))
}

/// The refusals both kinds of shard set share, on `f`, shards 1/3, 2/3
/// and 3/3 of one run in `d` (`shard` writes another shard of it): a
/// missing shard, one given twice, one of another revision, one cut
/// short, one of another split; nothing is written.
pub fn refuses_the_common_bad_sets(d: &Path, f: &[PathBuf], shard: &impl Fn(&Path, &str)) {
    let out = d.join("m.csv");
    let err = |files: &[&Path]| merge(files, &out).unwrap_err().to_string();

    assert_eq!(err(&[&f[0], &f[2]]), "merge: missing shard(s): 2/3");
    assert!(err(&[&f[0], &f[1], &f[1], &f[2]]).contains("shard 2/3 given twice"));

    // another revision
    let text = std::fs::read_to_string(&f[1]).unwrap();
    let rev = d.join("rev.csv");
    std::fs::write(&rev, at_revision(&text, "0123abc")).unwrap();
    let e = err(&[&f[0], &rev, &f[2]]);
    assert!(
        e.contains("rev.csv") && e.contains("its git_revision is `0123abc`"),
        "{e}"
    );

    // cut short
    let cut = d.join("cut.csv");
    let mut lines: Vec<&str> = text.lines().collect();
    lines.pop();
    std::fs::write(&cut, lines.join("\n") + "\n").unwrap();
    let e = err(&[&f[0], &cut, &f[2]]);
    assert!(
        e.contains("cut.csv") && e.contains("points where its range has"),
        "{e}"
    );

    // a shard of another split
    let four = d.join("four.csv");
    shard(&four, "2/4");
    let e = err(&[&f[0], &four, &f[2]]);
    assert!(e.contains("four.csv is a shard of 4"), "{e}");
    assert!(!out.exists(), "nothing written by a refused merge");
}
