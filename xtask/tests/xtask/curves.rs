//! `cargo xtask curves` on a pair of parameters no committed plane has
//! (Kc, ζ): the figure and its two CSV files and the manifest, curves that
//! start on the fixed line; and every bad input refused before any work,
//! naming the option and the text as written, with nothing written.

use xtask::Report;

use super::shards::{scratch, xtask};

fn curves(out: &str, x: &str, y: &str) -> Result<Report, xtask::XtaskError> {
    xtask(&[
        "curves",
        "--quick",
        "--variant",
        "double-well",
        "--x",
        x,
        "--y",
        y,
        "--out",
        out,
        "--threads",
        "2",
    ])
}

#[test]
fn any_pair_of_fields_gives_curves_through_the_one_parameter_points() {
    let d = scratch("curves");
    let out = d.to_str().unwrap();
    let Report::Curves(r) = curves(out, "k_c:0:1.5", "zeta:0.005:0.1").unwrap() else {
        panic!("not a curves report");
    };
    let names: Vec<String> = r
        .files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "double-well_k_c_zeta.png",
            "double-well_k_c_zeta.csv",
            "double-well_k_c_zeta_codim2.csv",
            "double-well_k_c_zeta.manifest.json",
        ]
    );
    assert!(r.curves >= 2, "{} curves", r.curves);
    let csv = std::fs::read_to_string(d.join("double-well_k_c_zeta.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("plane,curve,kind,period,direction,x,y"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    // every curve starts on the line ζ = 0.02 (Table 1), inside the box
    let mut starts = 0;
    for (i, row) in rows.iter().enumerate() {
        let (x, y): (f64, f64) = (row[5].parse().unwrap(), row[6].parse().unwrap());
        assert!(
            (0.0..=1.5).contains(&x) && (0.005..=0.1).contains(&y),
            "{row:?}"
        );
        if i == 0 || rows[i - 1][1] != row[1] {
            assert!(
                (y - 0.02).abs() < 1e-12,
                "curve {} starts at ζ = {y}",
                row[1]
            );
            starts += 1;
        }
    }
    assert_eq!(starts, r.curves);
    let manifest = std::fs::read_to_string(d.join("double-well_k_c_zeta.manifest.json")).unwrap();
    assert!(manifest.contains("\"id\": \"curves\"") && manifest.contains("\"fixed\": 0.02"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_inputs_are_refused_naming_the_option_and_the_text() {
    let d = scratch("curves-bad");
    let out = d.join("o");
    let o = out.to_str().unwrap();
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let cases: [(&str, &str, &str, &str, &[&str]); 9] = [
        (
            "f:0:x",
            "omega:0.5:2",
            o,
            "--x",
            &["\"f:0:x\"", "\"x\" is not a number"],
        ),
        (
            "f:0:1",
            "omega:0.001:2",
            o,
            "--y",
            &["omega:0.001:2", "0.001", "forcing period"],
        ),
        ("f:1:0", "omega:0.5:2", o, "--x", &["f:1:0", "below max"]),
        ("f:0", "omega:0.5:2", o, "--x", &["\"f:0\"", "name:min:max"]),
        ("nope:0:1", "omega:0.5:2", o, "--x", &["nope"]),
        ("theta0:0:1", "omega:0.5:2", o, "--x", &["theta0"]),
        ("f:0:1", "f:0:2", o, "--y", &["f"]),
        (
            "f:0:1",
            "omega:1.5:2",
            o,
            "--y",
            &["omega:1.5:2", "1.1", "outside"],
        ),
        (
            "f:0:1",
            "omega:0.5:2",
            file.to_str().unwrap(),
            "",
            &["a-file"],
        ),
    ];
    for (x, y, out_dir, option, words) in cases {
        let e = curves(out_dir, x, y).unwrap_err().to_string();
        assert!(e.contains(option), "{x} {y}: {e}");
        for w in words {
            assert!(e.contains(w), "{x} {y}: {e} lacks {w}");
        }
    }
    assert!(!out.exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&d);
}
