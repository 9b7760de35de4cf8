//! The certified orbit diagram: every value's run is the classified
//! diagram's bit for bit, its certified class what `certify_classified`
//! says of that run (and, for fresh starts, what `certified_orbit` says of
//! the value), the class re-reads from its facts, and the continuation
//! sweeps go on from each value's end state as the classified ones do.

use analysis::{
    CertifiedDiagramOptions, CertifyOptions, ClassifiedDiagramOptions, ClassifyOptions, Control,
    Direction, OrbitOptions, StartPolicy, certified_orbit, certified_orbit_diagram,
    classified_orbit_diagram, decide, linspace,
};

use crate::forced::two_well as duffing;

fn classify() -> ClassifyOptions {
    ClassifyOptions {
        orbit: OrbitOptions {
            dt: 0.02,
            transient: 200.0,
            record: 300.0,
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn every_value_is_the_classified_run_certified() {
    let values = linspace(0.2, 0.4, 6);
    let certify = CertifyOptions {
        classify: classify(),
        ..Default::default()
    };
    for start in [
        StartPolicy::Fresh,
        StartPolicy::Continuation(Direction::Forward),
    ] {
        let ctl = Control::default();
        let opts = CertifiedDiagramOptions {
            certify,
            start,
            continued_transient: Some(50.0),
        };
        let certified =
            certified_orbit_diagram(&values, duffing, 0.0, [1.0, 0.0], &opts, &ctl).unwrap();
        let mut keep = classify();
        keep.keep_section = true;
        let plain = ClassifiedDiagramOptions {
            classify: keep,
            start,
            continued_transient: Some(50.0),
        };
        let classified =
            classified_orbit_diagram(&values, duffing, 0.0, [1.0, 0.0], &plain, &ctl).unwrap();
        let mut names = std::collections::BTreeSet::new();
        for ((c, r), &g) in certified.iter().zip(&classified).zip(&values) {
            assert_eq!(&c.run, r, "γ = {g}");
            assert_eq!(decide(&c.run.evidence, &c.facts, &keep.rule), c.class);
            if start == StartPolicy::Fresh {
                let one = certified_orbit(&duffing(g), 0.0, [1.0, 0.0], &certify).unwrap();
                assert_eq!(one.class, c.class, "γ = {g}");
            }
            names.insert(c.class.name());
        }
        // the range crosses the period-1 orbit and chaos
        assert!(
            names.contains("periodic") && names.contains("chaotic"),
            "{names:?}"
        );
    }
}

/// With `max_record` every value of the diagram grows its window as
/// `certified_orbit` does: `ẋ = −x³ − εx` from `x = 3` is undecided on one
/// 300 s window (its transient is still non-linear) and certified period 1
/// in a later round, and each fresh value is the single run bit for bit
/// (class, rounds, time integrated). Without the growth the diagram's
/// values stay undecided.
#[test]
fn an_undecided_value_grows_its_window_as_the_single_run_does() {
    let family = |eps: f64| crate::certify::Cubic { eps };
    let values = [0.001, 0.0015];
    let certify = CertifyOptions {
        classify: ClassifyOptions {
            orbit: OrbitOptions {
                transient: 0.0,
                record: 300.0,
                ..Default::default()
            },
            ..Default::default()
        },
        max_record: Some(9600.0),
        ..Default::default()
    };
    let opts = CertifiedDiagramOptions {
        certify,
        ..Default::default()
    };
    let ctl = Control::default();
    let diagram = certified_orbit_diagram(&values, family, 0.0, [3.0], &opts, &ctl).unwrap();
    for (c, &eps) in diagram.iter().zip(&values) {
        let one = certified_orbit(&family(eps), 0.0, [3.0], &certify).unwrap();
        assert_eq!(c.class, one.class, "ε = {eps}");
        assert!(c.class.name() == "periodic", "ε = {eps}: {:?}", c.class);
        assert!(c.rounds > 1, "ε = {eps}: {} rounds", c.rounds);
        assert_eq!((c.rounds, c.integrated), (one.rounds, one.integrated));
        assert_eq!(c.run, one.run);
    }
}
