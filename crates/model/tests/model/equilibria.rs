//! The generic Newton finder and the closed-form solution agree, for every
//! variant, at Table 1 and at perturbed parameters.

use analysis::{find_equilibria, EquilibriumOptions};
use model::{equilibria, FuelSlosh, Params, Variant};

fn agree(p: &Params, v: Variant) {
    let exact = equilibria(p, v);
    let sys = FuelSlosh::new(&p.unforced(), v);
    // an even grid (6) that misses the origin's Newton basin: the box centre
    // start must still find it
    let mut opts = EquilibriumOptions::in_box([-3.0, -2.0, -3.0, -2.0], [3.0, 2.0, 3.0, 2.0]);
    opts.grid = 6;
    let found = find_equilibria(&sys, &opts).unwrap();
    let inside: Vec<_> = exact
        .points
        .iter()
        .filter(|e| e.x.iter().all(|c| c.abs() <= 2.0))
        .collect();
    assert_eq!(
        found.len(),
        inside.len(),
        "{v} at {p:?}: Newton found {found:?}, exact {:?}",
        exact.points
    );
    for e in inside {
        let best = found
            .iter()
            .map(|f| {
                f.x.iter()
                    .zip(&e.x)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-10,
            "{v} {}: nearest Newton point is {best} away",
            e.name
        );
    }
}

#[test]
fn finder_matches_the_exact_solution_for_every_variant() {
    for v in Variant::ALL {
        agree(&Params::default(), v);
    }
}

#[test]
fn finder_matches_the_exact_solution_at_other_parameters() {
    let cases = [
        Params {
            alpha: 2.5,
            k_c: 0.1,
            ..Params::default()
        },
        Params {
            omega_n: 1.4,
            beta: -0.7,
            omega_s: 1.1,
            ..Params::default()
        },
        Params {
            k_c: 1.5,
            beta: 1.2,
            omega_s: 0.9,
            ..Params::default()
        },
    ];
    for p in cases {
        for v in Variant::ALL {
            agree(&p, v);
        }
    }
}
