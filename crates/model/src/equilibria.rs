//! The model's equilibria in closed form, for every variant.
//!
//! With the forcing removed (F = 0, as in the paper's equilibrium section),
//! `θ̇ = φ̇ = 0` give `q* = ψ* = 0`. The slosh equation then fixes φ*:
//!
//! * acceleration drive: `0 = −ωs² φ* − β q̇` with `q̇ = 0`, so `φ* = 0`;
//! * displacement drive: `0 = −ωs² φ* − β θ*`, so `φ* = −β θ*/ωs²`.
//!
//! Substituting into `q̇ = 0` leaves an odd cubic in θ*:
//!
//! ```text
//! c1 θ + c3 θ³ = 0,   c3 = s_cub α,
//! c1 = s_lin ωn²                 (acceleration drive)
//! c1 = s_lin ωn² − Kc β / ωs²    (displacement drive)
//! ```
//!
//! whose roots are the origin and, when `−c1/c3 > 0`, the symmetric pair
//! `θ* = ±√(−c1/c3)`.

use crate::params::Params;
use crate::variant::{SloshDrive, Variant};

/// Which equilibrium: the origin or one of the symmetric pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum EquilibriumName {
    /// `O`, the origin.
    Origin,
    /// `E+`, the pair member with θ* > 0.
    Plus,
    /// `E-`, the pair member with θ* < 0.
    Minus,
}

impl EquilibriumName {
    /// The paper's label: `O`, `E+` or `E-`.
    pub fn label(self) -> &'static str {
        match self {
            EquilibriumName::Origin => "O",
            EquilibriumName::Plus => "E+",
            EquilibriumName::Minus => "E-",
        }
    }
}

impl std::fmt::Display for EquilibriumName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

/// One equilibrium with its name: `O` (origin), `E+` (θ* > 0), `E-`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// Origin, `E+` or `E-`.
    pub name: EquilibriumName,
    /// `[θ*, q*, φ*, ψ*]`.
    pub x: [f64; 4],
}

/// All equilibria of the unforced system, from the exact solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibria {
    /// The coefficients `(c1, c3)` of `c1 θ + c3 θ³ = 0`.
    pub cubic: (f64, f64),
    /// The isolated equilibria: O always, then E+ and E- when they exist.
    pub points: Vec<Equilibrium>,
    /// Why there is no nontrivial pair, if there is none (e.g.
    /// "−c1/c3 = −0.5 < 0"), or a note on a degenerate case.
    pub note: Option<String>,
}

/// The equilibria of `variant` at `params` with F = 0, exactly.
///
/// Degenerate cases are reported in [`Equilibria::note`], never as NaN:
/// `c3 = 0` (no cubic: only the origin, or a line of equilibria if also
/// `c1 = 0`), and `−c1/c3 ≤ 0` (no nontrivial pair).
pub fn equilibria(params: &Params, variant: Variant) -> Equilibria {
    let spec = variant.spec();
    let p = params;
    let ws2 = p.omega_s * p.omega_s;
    let c3 = spec.cubic_sign * p.alpha;
    let (c1, phi_per_theta) = match spec.slosh_drive {
        SloshDrive::PitchAcceleration => (spec.linear_sign * p.omega_n * p.omega_n, 0.0),
        SloshDrive::PitchDisplacement => (
            spec.linear_sign * p.omega_n * p.omega_n - p.k_c * p.beta / ws2,
            -p.beta / ws2,
        ),
    };
    let mut points = vec![Equilibrium {
        name: EquilibriumName::Origin,
        x: [0.0; 4],
    }];
    let note = if c3 == 0.0 {
        Some(if c1 == 0.0 {
            "c1 = c3 = 0: every θ* is an equilibrium (a line); only the origin is listed"
                .to_string()
        } else {
            "c3 = 0 (no cubic term): the origin is the only equilibrium".to_string()
        })
    } else {
        let r = -c1 / c3;
        if r > 0.0 {
            let th = r.sqrt();
            points.push(Equilibrium {
                name: EquilibriumName::Plus,
                x: [th, 0.0, phi_per_theta * th, 0.0],
            });
            points.push(Equilibrium {
                name: EquilibriumName::Minus,
                x: [-th, 0.0, -phi_per_theta * th, 0.0],
            });
            None
        } else if r == 0.0 {
            Some("−c1/c3 = 0: the nontrivial pair merges with the origin (triple root)".to_string())
        } else if r.is_nan() {
            // never write the value: it would print as "NaN"
            Some(
                "−c1/c3 is undefined (c1 or c3 overflows): no nontrivial equilibria computed"
                    .to_string(),
            )
        } else if r.is_infinite() {
            Some("−c1/c3 overflows to −∞ < 0: no nontrivial equilibria".to_string())
        } else {
            Some(format!("−c1/c3 = {r} < 0: no nontrivial equilibria"))
        }
    };
    Equilibria {
        cubic: (c1, c3),
        points,
        note,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use analysis::OdeSystem;

    #[test]
    fn every_listed_point_is_a_zero_of_the_unforced_field() {
        let p = Params::default();
        for v in Variant::ALL {
            let sys = crate::system::FuelSlosh::new(&p.unforced(), v);
            for e in equilibria(&p, v).points {
                let f = sys.rhs(0.0, &e.x);
                assert!(
                    f.iter().all(|c| c.abs() < 1e-14),
                    "{v} {}: f = {f:?}",
                    e.name
                );
            }
        }
    }

    #[test]
    fn pairs_exist_where_the_cubic_allows() {
        let p = Params::default();
        let count = |v| equilibria(&p, v).points.len();
        assert_eq!(count(Variant::Printed), 3);
        assert_eq!(count(Variant::Hardening), 1);
        assert_eq!(count(Variant::DoubleWell), 3);
        assert_eq!(count(Variant::DoubleWellEq2), 3);
        // strong coupling removes the double-well-eq2 pair: Kc β / ωs² > ωn²
        let strong = Params { k_c: 3.0, ..p };
        let e = equilibria(&strong, Variant::DoubleWellEq2);
        assert_eq!(e.points.len(), 1);
        assert!(e.note.unwrap().contains("no nontrivial"));
    }
}
