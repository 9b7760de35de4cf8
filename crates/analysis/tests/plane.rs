//! Two-parameter planes: a point's evidence is what `classified_orbit`
//! says of it (period, return distance and K exactly; λ1 and σ to
//! rounding), its class what `certified_orbit` says (rounds and time
//! integrated included, when undecided points go on with a doubled
//! window), and a point's result never depends on the packing into lanes,
//! the block, the range or shard it is computed in, or the thread count.

use std::f64::consts::TAU;

use analysis::{
    AttractorClass, Axis, CertifyOptions, ClassifyOptions, Control, EscapeBound, Jacobian,
    OdeSystem, OrbitOptions, PerLane, Plane, PlaneGrid, PlaneOptions, PlanePoint, Shard,
    certified_orbit, classified_orbit, decide,
};

/// Forced Duffing `x'' + δx' + αx + βx³ = γ cos ωt`.
#[derive(Debug, Clone, Copy)]
struct Duffing {
    delta: f64,
    alpha: f64,
    beta: f64,
    gamma: f64,
    omega: f64,
}

impl OdeSystem<2> for Duffing {
    fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
        let [u, v] = *x;
        [
            v,
            -self.delta * v - self.alpha * u - self.beta * u * u * u
                + self.gamma * (self.omega * t).cos(),
        ]
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU / self.omega)
    }
}

impl Jacobian<2> for Duffing {
    fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
        [
            [0.0, 1.0],
            [-self.alpha - 3.0 * self.beta * x[0] * x[0], -self.delta],
        ]
    }
}

fn duffing(gamma: f64, omega: f64) -> Duffing {
    Duffing {
        delta: 0.3,
        alpha: -1.0,
        beta: 1.0,
        gamma,
        omega,
    }
}

fn opts(escape: f64) -> ClassifyOptions {
    ClassifyOptions {
        orbit: OrbitOptions {
            dt: 0.02,
            transient: 60.0,
            record: 80.0,
            escape: EscapeBound::new(escape),
            ..Default::default()
        },
        align: 20.0,
        samples_per_period: 4,
        keep_section: false,
        ..Default::default()
    }
}

fn grid() -> PlaneGrid {
    PlaneGrid {
        x: Axis::parse("gamma:0.1:0.6:7").unwrap(),
        y: Axis::parse("omega:1.0:1.4:3").unwrap(),
    }
}

const X0: [f64; 2] = [0.5, 0.0];

/// One window, or windows doubling up to four times the first.
fn certify(o: &ClassifyOptions, grow: bool) -> CertifyOptions {
    CertifyOptions {
        classify: *o,
        max_record: grow.then_some(4.0 * o.orbit.record),
        ..Default::default()
    }
}

fn plane_options(o: &ClassifyOptions) -> PlaneOptions<2> {
    PlaneOptions {
        t0: 0.0,
        x0: X0,
        certify: certify(o, true),
    }
}

/// The points of `range` at the default lane count ([`analysis::LANES`]).
fn run(g: &PlaneGrid, range: std::ops::Range<usize>, o: &ClassifyOptions) -> Vec<PlanePoint> {
    Plane::new(g, duffing)
        .points(range, &plane_options(o), &Control::default())
        .unwrap()
}

/// The same at four lanes.
fn run_at_four(
    g: &PlaneGrid,
    range: std::ops::Range<usize>,
    o: &ClassifyOptions,
) -> Vec<PlanePoint> {
    Plane::new(g, duffing)
        .with_lanes(PerLane::<_, 4>)
        .points(range, &plane_options(o), &Control::default())
        .unwrap()
}

fn bits(p: &[PlanePoint]) -> Vec<String> {
    // Debug of f64 is exact (shortest round trip), so equal strings are
    // equal bits
    p.iter().map(|p| format!("{p:?}")).collect()
}

#[test]
fn a_point_is_what_classified_orbit_says_of_it() {
    let g = grid();
    let o = opts(1e3);
    let one_window = |range| {
        Plane::new(&g, duffing)
            .points(
                range,
                &PlaneOptions {
                    t0: 0.0,
                    x0: X0,
                    certify: certify(&o, false),
                },
                &Control::default(),
            )
            .unwrap()
    };
    let points = one_window(0..g.len());
    assert_eq!(points.len(), g.len());
    let mut classes = std::collections::BTreeSet::new();
    for p in &points {
        let (x, y) = g.values(p.index);
        assert_eq!((p.x, p.y), (x, y));
        let c = classified_orbit(&duffing(x, y), 0.0, X0, &o).unwrap();
        let (e, f) = (&p.evidence, &c.evidence);
        assert_eq!(e.return_period, f.return_period, "{p:?}");
        assert_eq!(e.return_distance, f.return_distance, "{p:?}");
        assert_eq!(e.k, f.k, "{p:?}");
        assert_eq!(p.halved.k, c.k_half, "{p:?}");
        assert_eq!(e.window, f.window);
        assert_eq!(e.escape_time, f.escape_time);
        let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            (a, b) => a == b,
        };
        assert!(close(e.lambda1, f.lambda1), "{e:?} {f:?}");
        assert!(close(e.sigma, f.sigma), "{e:?} {f:?}");
        let h = c.halved_evidence();
        assert!(close(p.halved.lambda1, h.lambda1) && close(p.halved.sigma, h.sigma));
        assert_eq!(p.halved.window, h.window);
        classes.insert(p.class.name());
    }
    // 80 s resolve |λ1| ≥ 0.125 only: the chaotic points are not
    // certified in one window
    assert!(
        classes.contains("periodic") && !classes.contains("chaotic"),
        "{classes:?}"
    );
}

#[test]
fn a_point_is_certified_as_certified_orbit_certifies_it() {
    let g = grid();
    let o = opts(1e3);
    let points = run(&g, 0..g.len(), &o);
    let mut rounds = std::collections::BTreeSet::new();
    let mut classes = std::collections::BTreeSet::new();
    for p in &points {
        let c = certified_orbit(&duffing(p.x, p.y), 0.0, X0, &certify(&o, true)).unwrap();
        assert_eq!(p.certified.name(), c.class.name(), "{p:?}\n{c:?}");
        assert_eq!(p.class, c.class.attractor_class(), "{p:?}");
        assert_eq!(p.class.period(), c.class.period());
        assert_eq!((p.rounds, p.integrated), (c.rounds, c.integrated));
        assert_eq!(p.evidence.window, c.run.evidence.window);
        assert_eq!(p.resolution, c.resolution);
        // the class is the decision on the facts kept
        assert_eq!(decide(&p.evidence, &p.facts, &o.rule), p.certified);
        rounds.insert(p.rounds);
        classes.insert(p.class.name());
    }
    // the grid crosses periodic and chaotic motion
    assert!(
        classes.contains("periodic") && classes.contains("chaotic"),
        "{classes:?}"
    );
    // some points needed a longer window than the first
    assert!(rounds.len() > 1, "{rounds:?}");
}

#[test]
fn packing_ranges_shards_and_threads_never_change_a_point() {
    let g = grid();
    let o = opts(1e3);
    let whole = bits(&run(&g, 0..g.len(), &o));
    assert_eq!(bits(&run_at_four(&g, 0..g.len(), &o)), whole, "four lanes");
    // one point at a time: each padded to a group of lanes with copies of itself
    let single: Vec<String> = (0..g.len())
        .flat_map(|i| bits(&run(&g, i..i + 1, &o)))
        .collect();
    assert_eq!(single, whole);
    for count in [1, 3, 7] {
        let merged: Vec<String> = (1..=count)
            .flat_map(|k| bits(&run(&g, Shard::new(k, count).unwrap().range(g.len()), &o)))
            .collect();
        assert_eq!(merged, whole, "{count} shards");
    }
    for threads in [1, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let p = pool.install(|| bits(&run(&g, 0..g.len(), &o)));
        assert_eq!(p, whole, "{threads} threads");
    }
}

#[test]
fn escapes_are_per_point_with_their_time() {
    let g = grid();
    // a bound the large orbits cross, the small ones not
    let o = opts(1.3);
    let points = run(&g, 0..g.len(), &o);
    let escaped: Vec<&PlanePoint> = points
        .iter()
        .filter(|p| p.class == AttractorClass::Escaped)
        .collect();
    assert!(!escaped.is_empty() && escaped.len() < points.len());
    for p in &points {
        let c = classified_orbit(&duffing(p.x, p.y), 0.0, X0, &o).unwrap();
        assert_eq!(p.escape_time(), c.evidence.escape_time);
        assert_eq!(
            p.class == AttractorClass::Escaped,
            p.escape_time().is_some()
        );
        if p.escape_time().is_some() {
            assert_eq!(p.lambda1(), None);
        }
    }
}

#[test]
fn bad_inputs_are_refused_before_any_work() {
    for bad in [
        "gamma:0:1",
        "gamma:a:1:3",
        ":0:1:3",
        "gamma:1:0:3",
        "gamma:0:1:0",
        "gamma:0:1:-2",
    ] {
        assert!(Axis::parse(bad).is_err(), "{bad}");
    }
    let a = Axis::parse("f:0:1:5").unwrap();
    assert_eq!(a.to_string(), "f:0.0:1.0:5");
    assert_eq!(Axis::parse(&a.to_string()).unwrap(), a);
    assert_eq!(a.values(), analysis::linspace(0.0, 1.0, 5));

    let g = grid();
    let e = Plane::new(&g, duffing)
        .points(
            0..g.len() + 1,
            &plane_options(&opts(1e3)),
            &Control::default(),
        )
        .unwrap_err();
    assert!(e.to_string().contains("range"), "{e}");

    /// An autonomous system has no section.
    #[derive(Clone, Copy)]
    struct Free;
    impl OdeSystem<2> for Free {
        fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] {
            [x[1], -x[0]]
        }
    }
    impl Jacobian<2> for Free {
        fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] {
            [[0.0, 1.0], [-1.0, 0.0]]
        }
    }
    let e = Plane::new(&g, |_, _| Free)
        .points(0..3, &plane_options(&opts(1e3)), &Control::default())
        .unwrap_err();
    assert!(e.to_string().contains("forcing_period"), "{e}");
}
