//! The paper's printed equilibrium-section values (E±, J(E+), its
//! eigenvalues, the uncoupled formulas, the divergence), each evaluated
//! under every variant.

use analysis::Jacobian;
use analysis::{divergence, eigenvalues, Classification, Complex, OdeSystem};
use model::{equilibria, EquilibriumName, FuelSlosh, Params, Variant};

use super::{all_finite, dist, max_abs_diff, spectrum};
use crate::error::FigureError;
use crate::ledger::Ledger;
use crate::text::nan_aware_max;
use analysis::match_distance;

/// A printed point evaluated under one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct PrintedPointRow {
    /// The variant whose vector field is evaluated.
    pub variant: Variant,
    /// `E+` or `E-` (as printed).
    pub label: &'static str,
    /// The printed point.
    pub x: [f64; 4],
    /// `|f(x)|₂` of that variant's unforced field.
    pub residual: f64,
    /// The variant's nearest actual equilibrium and its distance.
    pub nearest: (&'static str, f64),
}

/// One Jacobian formula at one point, against the printed matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct JacobianSourceRow {
    /// Whose Jacobian formula.
    pub formula: Variant,
    /// Where it is evaluated (description).
    pub at: String,
    /// The point.
    pub x: [f64; 4],
    /// `max |J_ij − J_printed,ij|`.
    pub max_abs_diff: f64,
}

/// A set of computed eigenvalues against the reported ones.
#[derive(Debug, Clone, PartialEq)]
pub struct EigenCompareRow {
    /// Where they come from.
    pub source: String,
    /// The eigenvalues.
    pub eigenvalues: Vec<Complex>,
    /// Their classification.
    pub classification: Classification,
    /// [`match_distance`] to the reported eigenvalues.
    pub max_abs_diff: f64,
}

/// The uncoupled formulas against computed eigenvalues at the origin.
#[derive(Debug, Clone, PartialEq)]
pub struct UncoupledRow {
    /// The variant.
    pub variant: Variant,
    /// The paper's formulas evaluated (a part may be NaN: see
    /// `not_finite`).
    pub formula: Vec<Complex>,
    /// Eigenvalues of the variant's Jacobian at the origin, Kc = β = 0
    /// (empty if they could not be computed: see `not_finite`).
    pub computed: Vec<Complex>,
    /// [`match_distance`]; NaN when `not_finite` is set.
    pub max_abs_diff: f64,
    /// Why the comparison cannot be made, if it cannot: the formula or the
    /// computed eigenvalues are not finite.
    pub not_finite: Option<String>,
}

/// The divergence of one variant against the paper's value.
#[derive(Debug, Clone, PartialEq)]
pub struct DivergenceRow {
    /// The variant.
    pub variant: Variant,
    /// `tr J` at the origin.
    pub trace: f64,
    /// Largest `|tr J(x) − tr J(0)|` over the equilibria and a set of
    /// states (zero if the divergence is constant).
    pub trace_spread: f64,
    /// `−2ζωn − cs`.
    pub closed_form: f64,
    /// The reported value.
    pub reported: f64,
}

/// Every printed value of the equilibrium section, evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperCheck {
    /// Printed E± under each variant.
    pub points: Vec<PrintedPointRow>,
    /// Tolerance of the printed E±.
    pub points_tolerance: f64,
    /// The printed J(E+).
    pub printed_j: [[f64; 4]; 4],
    /// Tolerance of its entries.
    pub j_tolerance: f64,
    /// Which formula at which point reproduces the printed J(E+).
    pub j_sources: Vec<JacobianSourceRow>,
    /// The reported eigenvalues.
    pub reported_eigenvalues: Vec<Complex>,
    /// Their tolerance.
    pub eigen_tolerance: f64,
    /// Computed eigenvalues (of the printed matrix; at each variant's E+).
    pub eigen_compare: Vec<EigenCompareRow>,
    /// The uncoupled case.
    pub uncoupled: Vec<UncoupledRow>,
    /// The divergence.
    pub divergence: Vec<DivergenceRow>,
    /// Tolerance of the reported divergence.
    pub divergence_tolerance: f64,
}

/// The paper's uncoupled formulas λ1,2 = −ζωn ± iωn√(1−ζ²),
/// λ3,4 = −cs/2 ± i√(ωs² − cs²/4) evaluated as printed, sorted; and why
/// they are not finite, if a part is not (the square root of a negative
/// number for an overdamped mode, or an overflow).
pub fn uncoupled_formula(q: &Params) -> (Vec<Complex>, Option<String>) {
    let (z, wn, cs, ws) = (q.zeta, q.omega_n, q.c_s, q.omega_s);
    let (r1, r2) = (1.0 - z * z, ws * ws - cs * cs / 4.0);
    let a = wn * r1.sqrt();
    let b = r2.sqrt();
    let mut formula = vec![
        Complex::new(-z * wn, a),
        Complex::new(-z * wn, -a),
        Complex::new(-cs / 2.0, b),
        Complex::new(-cs / 2.0, -b),
    ];
    formula.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    let problem = if all_finite(&formula) {
        None
    } else if r1 < 0.0 {
        Some("the uncoupled formula takes sqrt of a negative number (1 − ζ² < 0: the pitch mode is overdamped)".to_string())
    } else if r2 < 0.0 {
        Some("the uncoupled formula takes sqrt of a negative number (ωs² − cs²/4 < 0: the slosh mode is overdamped)".to_string())
    } else {
        Some("the uncoupled formula overflows".to_string())
    };
    (formula, problem)
}

/// Evaluate the paper's printed equilibrium-section values.
///
/// # Errors
/// [`FigureError::Ledger`] if a needed claim is missing or malformed.
pub fn paper_check(params: &Params, ledger: &Ledger) -> Result<PaperCheck, FigureError> {
    let p = params.unforced();
    let (e_plus, points_tolerance) = ledger.vector::<4>("eq.E_pm")?;
    let e_minus = e_plus.map(|c| -c);
    let (printed_j, j_tolerance) = ledger.matrix::<4>("eq.J_E_plus")?;
    let (reported_eigenvalues, eigen_tolerance) = ledger.complex("eq.eigenvalues_E_plus")?;
    ledger.claim("eq.uncoupled_eigenvalues")?;
    let (reported_div, divergence_tolerance) = ledger.scalar("div.value")?;

    let mut points = Vec::new();
    let mut j_sources = Vec::new();
    let mut eigen_compare = Vec::new();
    let flat = |m: &[[f64; 4]; 4]| m.iter().flatten().copied().collect::<Vec<f64>>();

    // points at which the Jacobian formulas are tried: the printed E+, then
    // every variant's own E+
    let mut probe: Vec<(String, [f64; 4])> = vec![("printed E+".into(), e_plus)];
    for v in Variant::ALL {
        if let Some(e) = equilibria(&p, v)
            .points
            .iter()
            .find(|e| e.name == EquilibriumName::Plus)
        {
            probe.push((format!("E+ of {}", v.name()), e.x));
        }
    }

    let (ev, c) = spectrum(&printed_j);
    if let (Ok(ev), Some(c)) = (ev, c) {
        let d = match_distance(&ev, &reported_eigenvalues);
        eigen_compare.push(EigenCompareRow {
            source: "the printed J(E+) matrix".into(),
            eigenvalues: ev,
            classification: c,
            max_abs_diff: d,
        });
    }

    for v in Variant::ALL {
        let sys = FuelSlosh::new(&p, v);
        let eqs = equilibria(&p, v);
        for (label, x) in [("E+", e_plus), ("E-", e_minus)] {
            let f = sys.rhs(0.0, &x);
            let nearest = eqs
                .points
                .iter()
                .map(|e| (e.name.label(), dist(&e.x, &x)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or(("O", dist(&[0.0; 4], &x)));
            points.push(PrintedPointRow {
                variant: v,
                label,
                x,
                residual: f.iter().map(|c| c * c).sum::<f64>().sqrt(),
                nearest,
            });
        }
        for (at, x) in &probe {
            j_sources.push(JacobianSourceRow {
                formula: v,
                at: at.clone(),
                x: *x,
                max_abs_diff: max_abs_diff(&flat(&sys.jacobian(0.0, x)), &flat(&printed_j)),
            });
        }
        if let Some(e) = eqs.points.iter().find(|e| e.name == EquilibriumName::Plus) {
            if let (Ok(ev), Some(c)) = spectrum(&sys.jacobian(0.0, &e.x)) {
                let d = match_distance(&ev, &reported_eigenvalues);
                eigen_compare.push(EigenCompareRow {
                    source: format!("J of {} at its E+", v.name()),
                    eigenvalues: ev,
                    classification: c,
                    max_abs_diff: d,
                });
            }
        }
    }

    let uncoupled = Variant::ALL
        .iter()
        .map(|&v| {
            let q = Params {
                k_c: 0.0,
                beta: 0.0,
                ..p
            };
            let (formula, formula_problem) = uncoupled_formula(&q);
            let (computed, computed_problem) =
                match eigenvalues(&FuelSlosh::new(&q, v).jacobian(0.0, &[0.0; 4])) {
                    Ok(ev) if all_finite(&ev) => (ev, None),
                    Ok(_) => (
                        Vec::new(),
                        Some("the eigenvalues at the origin overflow".to_string()),
                    ),
                    Err(e) => (
                        Vec::new(),
                        Some(format!("no eigenvalues at the origin: {e}")),
                    ),
                };
            let not_finite = formula_problem.or(computed_problem);
            let d = if not_finite.is_some() {
                f64::NAN
            } else {
                match_distance(&formula, &computed)
            };
            UncoupledRow {
                variant: v,
                formula,
                computed,
                max_abs_diff: d,
                not_finite,
            }
        })
        .collect();

    let states: [[f64; 4]; 4] = [
        [0.0; 4],
        [0.5, -0.3, 0.2, 0.1],
        [-1.7, 1.1, -0.6, 2.0],
        [2.5, 0.0, -1.0, -1.5],
    ];
    let divergence_rows = Variant::ALL
        .iter()
        .map(|&v| {
            let sys = FuelSlosh::new(&p, v);
            let t0 = divergence(&sys, 0.0, &[0.0; 4]);
            let eqs = equilibria(&p, v);
            let spread = eqs
                .points
                .iter()
                .map(|e| e.x)
                .chain(states)
                .map(|x| (divergence(&sys, 0.0, &x) - t0).abs());
            let spread = nan_aware_max(spread);
            DivergenceRow {
                variant: v,
                trace: t0,
                trace_spread: spread,
                closed_form: -2.0 * p.zeta * p.omega_n - p.c_s,
                reported: reported_div,
            }
        })
        .collect();

    Ok(PaperCheck {
        points,
        points_tolerance,
        printed_j,
        j_tolerance,
        j_sources,
        reported_eigenvalues,
        eigen_tolerance,
        eigen_compare,
        uncoupled,
        divergence: divergence_rows,
        divergence_tolerance,
    })
}
