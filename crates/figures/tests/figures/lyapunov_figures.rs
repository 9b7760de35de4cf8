//! Figures 6 and 7 and the Lyapunov table: what they compute and write,
//! escapes shown as escapes, cancellation, thread-count independence, and
//! the table pinned by a snapshot at the precision its uncertainties
//! support.

use std::sync::atomic::AtomicBool;

use analysis::Control;
use figures::compute::{spectra, sweeps};
use figures::{
    fig6_sensitivity, fig7_lyapunov_sweeps as fig7, table_lyapunov, FigureError, Job, Output,
    Progress, Quality,
};
use model::{InitialState, Inputs, Params, Variant};

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("figures-lyapunov-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn job<'a>(
    variant: Variant,
    out: &'a Output,
    progress: &'a Progress,
    cancel: &'a AtomicBool,
) -> Job<'a> {
    Job {
        params: Params::default(),
        initial: InitialState::PAPER,
        variant,
        variants: &[Variant::Printed, Variant::DoubleWell],
        quality: Quality::Quick,
        out,
        progress,
        ledger: &LEDGER,
        cancel,
        evidence: &EVIDENCE,
    }
}

static EVIDENCE: std::sync::LazyLock<figures::EvidenceStore> =
    std::sync::LazyLock::new(figures::EvidenceStore::new);

static LEDGER: figures::ledger::Ledger = figures::ledger::Ledger {
    paper: String::new(),
    source: String::new(),
    claims: Vec::new(),
};

/// The table: what it must contain. At the quick windows (2000 s of
/// averaging against the publication's 50 000): the printed model escapes
/// in the transient, at the same time whatever the windows, and the sum
/// check Σλ = ⟨div f⟩ holds at every window length or not at all (it is
/// the QR method's identity, broken by a wrong tangent map or
/// re-orthonormalisation). The table at publication settings (values
/// rounded to their batch-means uncertainty) is the committed
/// `figures/tables/lyapunov.md`, which `cargo xtask figures --check`
/// regenerates and compares byte for byte.
#[test]
fn lyapunov_table_lists_every_variant_with_its_sum_check() {
    let p = Params::default();
    let opts = figures::settings::lyapunov(Quality::Quick);
    let rows = spectra::compute(
        &p,
        InitialState::PAPER.to_array(),
        &opts,
        &Control::default(),
    )
    .unwrap();
    assert_eq!(
        rows.len(),
        Variant::ALL.len(),
        "every variant, not only the selected"
    );
    // the printed model escapes, in both spectra, at the same time
    let esc = rows[0].forced.escape().expect("printed escapes");
    assert!((8.0..9.0).contains(&esc.t), "{esc:?}");
    assert_eq!(rows[0].extended.escape().map(|e| e.t), Some(esc.t));
    // every completed spectrum passes the sum check
    for r in &rows[1..] {
        for s in [r.forced.spectrum(), r.extended.spectrum()] {
            let s = s.expect("bounded variants complete");
            assert!(
                s.sum_minus_divergence.unwrap().abs() < 1e-6,
                "{:?}",
                r.variant
            );
        }
    }
    let md = table_lyapunov::render_markdown(&Inputs::PAPER, Quality::Quick, &opts, &rows, None);
    assert!(md.contains("escaped") && !md.contains("NaN"), "{md}");
}

#[test]
fn fig6_fits_the_growth_phase_and_reports_the_printed_escape() {
    let root = scratch("fig6");
    let out = Output::new(&root);
    let (progress, cancel) = (Progress::hidden(), AtomicBool::new(false));

    let dw =
        figures::run::<fig6_sensitivity::Fig6>(&job(Variant::DoubleWell, &out, &progress, &cancel))
            .unwrap();
    let rate = dw.summary["fitted_growth_rate"].as_f64().unwrap();
    let window = dw.summary["fit_window"].as_array().unwrap();
    let lambda1 = dw.summary["lambda1"].as_f64().unwrap();
    // a short horizon of a chaotic pair: pinned at three figures
    insta::assert_snapshot!(
        format!(
            "double-well: fitted rate {} 1/s over t in [{}, {}] s; lambda1 (quick) {:.2}",
            figures::text::num(rate, 3),
            window[0],
            window[1],
            lambda1
        ),
        @"double-well: fitted rate 0.0761 1/s over t in [0.0, 74.5] s; lambda1 (quick) 0.15"
    );
    assert!(rate > 0.0 && lambda1 > 0.0);
    let csv = std::fs::read_to_string(root.join("double-well/fig6.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("t,theta1,q1,phi1,psi1,theta2,q2,phi2,psi2,distance,log10_distance")
    );
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    // x1(0) is the Fig. 6 condition (φ0 = 0.2), x2(0) differs by 1e-6 in θ
    assert_eq!(&first[1..5], &[0.05, 0.0, 0.2, 0.0]);
    assert_eq!(first[5], 0.05 + 1e-6);
    assert!((first[9] - 1e-6).abs() < 1e-15);

    let pr =
        figures::run::<fig6_sensitivity::Fig6>(&job(Variant::Printed, &out, &progress, &cancel))
            .unwrap();
    assert_eq!(pr.summary["outcome"], "escaped");
    let t = pr.summary["escape_time"].as_f64().unwrap();
    assert!((8.0..9.0).contains(&t), "{t}");
    assert!(pr.summary.get("fitted_growth_rate").is_none());
    assert!(pr.summary.get("lambda1").is_none());
    let csv = std::fs::read_to_string(root.join("printed/fig6.csv")).unwrap();
    for l in csv.lines().skip(1) {
        assert!(
            l.split(',')
                .all(|c| c.parse::<f64>().is_ok_and(f64::is_finite)),
            "bad row {l}"
        );
    }
    std::fs::remove_dir_all(root).unwrap();
}

#[test]
fn fig7_marks_escapes_and_never_writes_them_as_numbers() {
    let root = scratch("fig7");
    let out = Output::new(&root);
    let (progress, cancel) = (Progress::hidden(), AtomicBool::new(false));
    let made =
        figures::run::<fig7::Fig7>(&job(Variant::Printed, &out, &progress, &cancel)).unwrap();
    assert_eq!(made.files.len(), 6);
    let (n, _) = figures::settings::fig7::sweeps(Quality::Quick);
    let mut escaped = 0;
    for panel in sweeps::PANELS {
        let name = format!("printed/fig7{}_{}.csv", panel.letter, panel.field);
        let csv = std::fs::read_to_string(root.join(name)).unwrap();
        let rows: Vec<&str> = csv.lines().skip(1).collect();
        assert_eq!(rows.len(), n);
        for r in rows {
            let cells: Vec<&str> = r.split(',').collect();
            match cells[1] {
                "completed" => assert!(cells[3..]
                    .iter()
                    .all(|c| c.parse::<f64>().is_ok_and(f64::is_finite))),
                "escaped" => {
                    escaped += 1;
                    assert!(cells[2].parse::<f64>().unwrap() > 0.0);
                    assert!(cells[3..].iter().all(|c| c.is_empty()), "{r}");
                }
                other => panic!("unexpected outcome {other}"),
            }
        }
    }
    // the printed model escapes at Table 1, so each panel has escapes
    assert!(escaped >= 4, "{escaped}");
    std::fs::remove_dir_all(root).unwrap();
}

#[test]
fn fig7_sweep_is_bitwise_identical_for_any_thread_count() {
    let (_, opts) = figures::settings::fig7::sweeps(Quality::Quick);
    let opts = analysis::LyapunovOptions {
        transient: 20.0,
        averaging: 100.0,
        ..opts
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                sweeps::compute(
                    &Params::default(),
                    InitialState::PAPER.to_array(),
                    Variant::DoubleWell,
                    6,
                    &opts,
                    &Control::default(),
                )
                .unwrap()
            })
    };
    assert_eq!(run(1), run(3));
}

#[test]
fn cancelled_runs_write_nothing() {
    let root = scratch("cancel");
    let out = Output::new(&root);
    let (progress, cancel) = (Progress::hidden(), AtomicBool::new(true));
    let j = job(Variant::DoubleWell, &out, &progress, &cancel);
    assert!(matches!(
        figures::run::<fig7::Fig7>(&j),
        Err(FigureError::Cancelled)
    ));
    assert!(matches!(
        figures::run::<table_lyapunov::LyapunovTable>(&j),
        Err(FigureError::Cancelled)
    ));
    assert!(matches!(
        figures::run::<fig6_sensitivity::Fig6>(&j),
        Err(FigureError::Cancelled)
    ));
    assert!(!root.exists(), "nothing may be written");
}
