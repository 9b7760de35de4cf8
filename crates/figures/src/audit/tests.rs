//! The audit's own tests: the sensitivity pass on made-up evaluators, and
//! the context's readings of the figures' data (kept by the figures, on a
//! rung of the ladder, with the step halved).

use analysis::Control;
use model::Variant;

use super::context::Context;
use super::criteria::{self, Knobs};
use super::evaluators::{evaluator, Evaluator};
use super::results::{Audit, ClaimResult};
use super::rungs::PLANE_RUNG;
use super::sensitivity::evaluate_one;
use super::verdict::{verdict_if, Finding, Findings, Tally, Verdict};
use crate::artifact::Scratch;
use crate::compute::planes;
use crate::compute::spots::{self, SPOTS};
use crate::evidence::{write_evidence, EvidenceStore};
use crate::fig7_lyapunov_sweeps::Fig7;
use crate::fig8_bifurcation::Fig8;
use crate::ledger::{Claim, ClaimKind, Ledger};
use crate::progress::Progress;
use crate::settings::{self, Quality};

/// A claim decided by a hair (0.78 against 0.8) and one by a margin
/// (0.3 against 0.8) under the same cut-off.
fn hair_and_margin(_: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let cut = k.cutoff("share", 0.8);
    Ok(vec![
        Finding::of(Variant::Printed, verdict_if(0.78 >= cut), "0.78", "hair"),
        Finding::of(Variant::DoubleWell, verdict_if(0.3 >= cut), "0.3", "margin"),
    ])
}

/// `f` on a quick audit context at the paper's inputs with an empty
/// ledger.
fn with_quick_context<R>(f: impl FnOnce(&Context<'_>) -> R) -> R {
    with_quick_context_and_store(|ctx, _| f(ctx))
}

/// As [`with_quick_context`], with the context's evidence store.
fn with_quick_context_and_store<R>(f: impl FnOnce(&Context<'_>, &EvidenceStore) -> R) -> R {
    with_context(&Ledger::default(), &Variant::ALL, f)
}

/// `f` on a quick audit context at the paper's inputs with `ledger`,
/// judging `judged`, and its (fresh) evidence store.
fn with_context<R>(
    ledger: &Ledger,
    judged: &[Variant],
    f: impl FnOnce(&Context<'_>, &EvidenceStore) -> R,
) -> R {
    let (progress, cancel) = (
        Progress::hidden(),
        std::sync::atomic::AtomicBool::new(false),
    );
    let store = EvidenceStore::new();
    let mut ctx = Context::new(
        model::Inputs::PAPER,
        ledger,
        Quality::Quick,
        &progress,
        &cancel,
        &store,
    );
    ctx.judged = judged.to_vec();
    f(&ctx, &store)
}

/// A qualitative claim `id` of no consequence.
fn test_claim(id: &str) -> Claim {
    Claim {
        id: id.into(),
        location: "here".into(),
        kind: ClaimKind::Qualitative,
        quote: "q".into(),
        reported: None,
        tolerance: None,
        note: None,
    }
}

/// A claim that holds on every rung of the ladder but the finest
/// DOPRI5 one (index 5).
fn flips_on_the_last_rung(_: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let holds = k.rung() != Some(5);
    Ok(vec![Finding::of(
        Variant::DoubleWell,
        verdict_if(holds),
        "x",
        "rung",
    )])
}

#[test]
fn a_verdict_that_moves_with_the_integrator_is_fragile() {
    with_quick_context(|ctx| {
        let claim = test_claim("test.rung");
        let ev = Evaluator {
            claim: "test.rung",
            rule: "holds",
            evaluate: flips_on_the_last_rung,
        };
        let r = evaluate_one(ctx, &claim, &ev).unwrap();
        assert!(r.discretised && !r.statistical);
        assert_eq!(r.findings[0].verdict, Verdict::Reproduced);
        assert_eq!(
            r.findings[0].fragile,
            Some((
                "integrator dopri5 rtol=1e-12".to_string(),
                Verdict::NotReproduced
            ))
        );
    });
}

#[test]
fn a_verdict_decided_by_a_hair_is_fragile_and_counted_apart() {
    with_quick_context(|ctx| {
        let claim = test_claim("test.hair");
        let ev = Evaluator {
            claim: "test.hair",
            rule: "share ≥ `share`",
            evaluate: hair_and_margin,
        };
        let r = evaluate_one(ctx, &claim, &ev).unwrap();
        assert_eq!(r.cutoffs, vec![("share", 0.8)]);
        assert!(!r.statistical);
        let (hair, margin) = (&r.findings[0], &r.findings[1]);
        assert_eq!(hair.verdict, Verdict::NotReproduced);
        assert_eq!(
            hair.fragile,
            Some(("share 0.8 → 0.6".to_string(), Verdict::Reproduced))
        );
        assert_eq!(margin.fragile, None);
        let audit = Audit {
            quality: Quality::Quick,
            inputs: model::Inputs::PAPER,
            results: vec![r],
            bounded: vec![Variant::Printed, Variant::DoubleWell],
        };
        // fragile findings are not in the robust counts
        assert_eq!(audit.count(Some(Variant::Printed), Tally::NotReproduced), 0);
        assert_eq!(audit.fragile(Some(Variant::Printed)), 1);
        assert_eq!(
            audit.count(Some(Variant::DoubleWell), Tally::NotReproduced),
            1
        );
    });
}

#[test]
fn figure_7_on_a_rung_reads_that_rungs_spot_values() {
    with_quick_context_and_store(|ctx, store| {
        let v = Variant::DoubleWell;
        // the ladder of the one variant read here (the context reads the
        // store's; every variant's would cost four times as much)
        let s = settings::fig7::ladder(Quality::Quick);
        let x0 = model::InitialState::PAPER.to_array();
        let params = model::Params::default();
        store
            .spots
            .keep(spots::compute(&params, x0, &[v], &s, &Control::default()).unwrap());
        let reported = ctx.lyapunov_sweeps(v).unwrap();
        // nominal: the reported sweeps themselves
        let nominal = ctx.lyapunov_sweeps_as(v, &Knobs::nominal()).unwrap();
        assert!(std::ptr::eq(&*nominal, reported));
        let spots: Vec<_> = ctx
            .fig7_ladder()
            .unwrap()
            .iter()
            .filter(|x| x.variant == v)
            .collect();
        assert_eq!(spots.len(), 4 * SPOTS);
        let mut moved = 0;
        for i in 1..6 {
            let on = ctx
                .lyapunov_sweeps_as(v, &Knobs::on_rung(i, format!("rung {i}")))
                .unwrap();
            for (p, q) in reported.iter().zip(on.iter()) {
                let mine: Vec<_> = spots
                    .iter()
                    .filter(|x| x.panel.field == p.panel.field)
                    .collect();
                for (j, (a, b)) in p.points.iter().zip(&q.points).enumerate() {
                    match mine.iter().find(|x| x.value == p.values[j]) {
                        // a spot: the rung's point
                        Some(x) => {
                            assert_eq!(*b, x.point_on(i, a));
                            moved += usize::from(a != b);
                        }
                        // every other value as reported
                        None => assert_eq!(a, b),
                    }
                }
            }
        }
        // the rungs' λ1 are other numbers than the reported ones
        assert!(moved > 0);
    });
}

#[test]
fn the_planes_are_re_read_with_the_step_halved_on_their_rung() {
    // the rung the planes use is the ladder's first halving
    let ladder = settings::convergence(Quality::Quick).ladder.ladder();
    match (ladder[0], ladder[PLANE_RUNG]) {
        (analysis::Integrator::Rk4 { h }, analysis::Integrator::Rk4 { h: half }) => {
            assert_eq!(half, h / 2.0)
        }
        other => panic!("not two RK4 rungs: {other:?}"),
    }
    with_quick_context_and_store(|ctx, store| {
        let v = Variant::DoubleWell;
        let reported = ctx.planes(v).unwrap();
        for i in 0..6 {
            let k = Knobs::on_rung(i, format!("rung {i}"));
            let on = ctx.planes_as(v, &k).unwrap();
            assert!(k.is_discretised());
            if i != PLANE_RUNG {
                assert!(
                    matches!(on, std::borrow::Cow::Borrowed(x) if std::ptr::eq(x, reported)),
                    "rung {i}: the reported planes"
                );
                continue;
            }
            // every second value of each axis computed again at h/2: the
            // same as `planes::compute_subgrid` with the step bound halved,
            // the other points as reported
            let stride = settings::planes::RUNG_STRIDE;
            assert_eq!(stride, 2);
            let mut s = settings::planes::settings(Quality::Quick);
            s.dt /= 2.0;
            let fresh = planes::compute_subgrid(
                &model::Inputs::PAPER,
                v,
                &s,
                stride,
                &Progress::hidden(),
                &std::sync::atomic::AtomicBool::new(false),
            )
            .unwrap();
            assert_eq!(on.len(), reported.len());
            for ((a, b), c) in on.iter().zip(reported).zip(&fresh) {
                assert_eq!(a.grid, b.grid);
                // 6 values per axis: 0, 2, 4 of each recomputed
                assert_eq!((c.grid.x.n, c.grid.y.n), (3, 3));
                let recomputed: Vec<usize> = c
                    .points
                    .iter()
                    .map(|p| {
                        let (ix, iy) = c.grid.coords(p.index);
                        a.grid.index(2 * ix, 2 * iy)
                    })
                    .collect();
                for (p, &i) in c.points.iter().zip(&recomputed) {
                    assert_eq!(a.points[i].evidence, p.evidence);
                    assert_eq!(a.points[i].index, i);
                    assert!((a.points[i].x - b.points[i].x).abs() <= 1e-12);
                }
                for (i, (p, q)) in a.points.iter().zip(&b.points).enumerate() {
                    if !recomputed.contains(&i) {
                        assert_eq!(p, q, "point {i} as reported");
                    }
                }
                // other numbers than the reported step's
                assert!(recomputed
                    .iter()
                    .any(|&i| a.points[i].evidence != b.points[i].evidence));
            }
        }
        let csv = store.planes_half_step_csv().unwrap();
        assert!(csv.starts_with("variant,plane,x,y,points,"), "{csv}");
        assert!(csv.lines().next().unwrap().ends_with(",same_class_at_h"));
        for l in csv.lines().skip(1) {
            assert!(l.starts_with("double-well,"), "{csv}");
            // of the 9 recomputed points, how many kept their class
            let same: usize = l.rsplit(',').next().unwrap().parse().unwrap();
            assert!(same <= 9, "{l}");
        }
    });
}

/// An evaluator that reads Figure 7 through the knobs is re-run on every
/// rung whatever the spot values are: the store holds none here (every
/// value reads as reported on every rung), which spares computing them.
fn without_spots<R>(f: impl FnOnce(&Context<'_>) -> R) -> R {
    with_quick_context_and_store(|ctx, store| {
        store.spots.keep(Vec::new());
        f(ctx)
    })
}

#[test]
fn the_plane_claim_is_re_run_on_the_ladder() {
    without_spots(|ctx| {
        let claim = test_claim("fig7.robust");
        let ev = evaluator("fig7.robust").unwrap();
        let r = evaluate_one(ctx, &claim, ev).unwrap();
        assert!(r.discretised);
    });
}

#[test]
fn a_figure_7_claim_is_re_run_on_the_ladder() {
    without_spots(|ctx| {
        let claim = test_claim("fig7a.F_onset");
        let ev = evaluator("fig7a.F_onset").unwrap();
        let r = evaluate_one(ctx, &claim, ev).unwrap();
        assert!(r.discretised && r.statistical);
    });
}

#[test]
fn the_audit_reads_what_the_figures_kept_and_writes_it_as_evidence() {
    let scratch = Scratch::new("evidence");
    let v = Variant::DoubleWellEq2;
    scratch.run::<Fig7>(v).unwrap();
    scratch.run::<Fig8>(v).unwrap();
    let store = &scratch.evidence;
    assert!(store.has_figures(v));
    // kept: asking again computes nothing
    let kept7 = store
        .sweeps
        .of(v)
        .or(|| panic!("Figure 7 recomputed"))
        .unwrap();
    let kept8 = store
        .diagrams
        .of(v)
        .or(|| panic!("Figure 8 recomputed"))
        .unwrap();
    // the audit's context reads the same data (same memory), not a copy
    let ledger = Ledger::default();
    let ctx = Context::new(
        model::Inputs::PAPER,
        &ledger,
        Quality::Quick,
        &scratch.progress,
        &scratch.cancel,
        store,
    );
    assert!(std::ptr::eq(
        ctx.lyapunov_sweeps(v).unwrap(),
        kept7.as_slice()
    ));
    assert!(std::ptr::eq(ctx.bifurcation(v).unwrap(), kept8.as_slice()));
    // the evidence files are the figures' own CSVs
    let files = write_evidence(&scratch.out, v, store).unwrap();
    assert_eq!(
        files,
        [
            "evidence/double-well-eq2/fig7a_f.csv",
            "evidence/double-well-eq2/fig7b_zeta.csv",
            "evidence/double-well-eq2/fig7c_k_c.csv",
            "evidence/double-well-eq2/fig7d_omega_s.csv",
            "evidence/double-well-eq2/fig8.csv",
        ]
    );
    assert_eq!(
        scratch.read("evidence/double-well-eq2/fig8.csv"),
        scratch.read("double-well-eq2/fig8.csv")
    );
    assert_eq!(
        scratch.read("evidence/double-well-eq2/fig7a_f.csv"),
        scratch.read("double-well-eq2/fig7a_f.csv")
    );
    // a variant nothing was kept for is an error naming it
    let err = write_evidence(&scratch.out, Variant::Hardening, store).unwrap_err();
    assert!(err.to_string().contains("hardening"), "{err}");
}

/// A finding judged on an escaping run counts by its reading on the
/// attractor, and each count means one thing.
#[test]
fn a_finding_on_an_escaping_run_counts_by_its_reading_on_the_attractor() {
    let v = Variant::Printed;
    let escaped = criteria::escaped_at(v, 8.55);
    assert!(escaped.start_escaped);
    let with = |verdict| {
        let mut f = escaped.clone();
        f.on_attractor = Some(Box::new(Finding::of(v, verdict, "x", "y")));
        f
    };
    assert_eq!(escaped.tally(), Tally::NotReproduced);
    assert_eq!(with(Verdict::Reproduced).tally(), Tally::OnlyFromStart);
    assert_eq!(with(Verdict::NotReproduced).tally(), Tally::NotReproduced);
    assert_eq!(with(Verdict::NotApplicable).tally(), Tally::NotApplicable);
    let mut fragile = with(Verdict::Reproduced);
    fragile.on_attractor.as_mut().unwrap().fragile = Some(("m".into(), Verdict::NotReproduced));
    assert!(fragile.is_fragile());
    let result = |findings| ClaimResult {
        claim: test_claim("test.escape"),
        rule: "r",
        cutoffs: vec![],
        statistical: false,
        discretised: false,
        findings,
    };
    let audit = Audit {
        quality: Quality::Quick,
        inputs: model::Inputs::PAPER,
        results: vec![
            result(vec![with(Verdict::Reproduced)]),
            result(vec![with(Verdict::NotReproduced)]),
            result(vec![fragile]),
            result(vec![Finding::of(v, Verdict::Reproduced, "x", "y")]),
        ],
        bounded: vec![],
    };
    let counts: Vec<usize> = Tally::ALL
        .iter()
        .map(|&t| audit.count(Some(v), t))
        .collect();
    assert_eq!(counts, vec![1, 1, 1, 0, 0, 0]);
    assert_eq!(audit.fragile(Some(v)), 1);
    let md = super::to_markdown(&audit);
    assert!(
        md.contains("| `printed` | 1 | 1 | 1 | 0 | 0 | 0 | 1 |"),
        "{md}"
    );
}

/// Every claim judged on sweeps is a claim of the ledger with an
/// evaluator (a misspelt id would never be read again), and none of them
/// is a claim the Table 1 run alone decides.
#[test]
fn the_swept_claims_are_claims_of_the_ledger() {
    for id in super::SWEPT {
        assert!(super::evaluator(id).is_some(), "{id}: no evaluator");
    }
    for id in ["fig4.chaotic", "lyap.spectrum", "finding.escape_threshold"] {
        assert!(!super::SWEPT.contains(&id), "{id}");
    }
}

/// A context that judges one variant (as a reading on an attractor does)
/// gives findings for that variant alone: an evaluator that iterated every
/// variant would compute the others' sweeps from the reading's start, and
/// throw them away (it cost the publication audit 90 s).
#[test]
fn a_context_for_one_variant_judges_that_variant_alone() {
    let ledger = Ledger::parse(include_str!("../../../../paper/claims.json")).unwrap();
    with_context(&ledger, &[Variant::Hardening], |ctx, store| {
        let mut others = Vec::new();
        for claim in &ledger.claims {
            let ev = evaluator(&claim.id).unwrap();
            let found = (ev.evaluate)(ctx, claim, &Knobs::nominal()).unwrap();
            if found
                .iter()
                .any(|f| f.variant.is_some_and(|v| v != Variant::Hardening))
            {
                others.push(claim.id.clone());
            }
        }
        assert_eq!(others, Vec::<String>::new(), "findings for other variants");
        // nothing of another variant was computed
        for v in [
            Variant::Printed,
            Variant::DoubleWell,
            Variant::DoubleWellEq2,
        ] {
            assert!(store.sweeps.of(v).get().is_none(), "{v:?}");
            assert!(store.diagrams.of(v).get().is_none(), "{v:?}");
            assert!(store.planes.of(v).get().is_none(), "{v:?}");
        }
    })
}
