//! The paper's section "Equilibrium States and Stability Analysis" and its
//! divergence paragraph as tables, for every model variant, and each value
//! the paper printed there evaluated as it stands.
//!
//! Files (registry id `tables`): `tables/equilibria.{md,json}` — one row
//! per variant × equilibrium: coordinates, residual, eigenvalues,
//! classification, index; and `tables/paper_equilibrium_check.{md,json}` —
//! the printed E±, J(E+), eigenvalues, uncoupled formulas and divergence
//! beside what the code computes, each with its numeric difference.
//!
//! The tables always cover every variant ([`Variant::ALL`]): they are cheap
//! and the comparison is the point. The paper's values come only from the
//! claims ledger (`paper/claims.json`).

use analysis::{
    classify, divergence, eigenvalues, find_equilibria, Classification, Complex, EigenError,
    EquilibriumOptions, OdeSystem, ZERO_TOL,
};
use model::{equilibria, FuelSlosh, Params, Variant};
use serde_json::{json, Value};

use crate::error::FigureError;
use crate::job::{Job, Produced};
use crate::ledger::{Ledger, LedgerError};
use crate::plot::params_caption;
use crate::text::{bounded, complex, sig};

/// Registry description.
pub const REPRODUCES: &str =
    "Equilibrium section: equilibria, Jacobian eigenvalues, stability, divergence; the paper's printed values checked";

/// Significant figures in the rendered tables.
pub const SIG: usize = 6;

/// Residuals below this are round-off and shown as a bound.
pub const RESIDUAL_FLOOR: f64 = 1e-12;

/// One equilibrium of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumRow {
    /// `O`, `E+` or `E-`.
    pub label: &'static str,
    /// The point (closed form).
    pub x: [f64; 4],
    /// `|f(x)|₂` of the unforced field there.
    pub residual: f64,
    /// Distance to the nearest point the generic Newton finder found.
    pub newton_distance: f64,
    /// Sorted eigenvalues of the Jacobian, or why not.
    pub eigenvalues: Result<Vec<Complex>, EigenError>,
    /// Kind and index.
    pub classification: Option<Classification>,
}

/// All equilibria of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantEquilibria {
    /// The variant.
    pub variant: Variant,
    /// `(c1, c3)` of the equilibrium condition `c1 θ + c3 θ³ = 0`.
    pub cubic: (f64, f64),
    /// Why there is no nontrivial pair, if there is none.
    pub note: Option<String>,
    /// The equilibria.
    pub rows: Vec<EquilibriumRow>,
    /// Points the Newton finder found that the closed form does not list
    /// (should be empty; shown if not).
    pub unmatched_newton: Vec<[f64; 4]>,
    /// The divergence `tr J`, the same at every state.
    pub divergence: f64,
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn dist(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Eigenvalues and classification of a matrix.
fn spectrum(j: &[[f64; 4]; 4]) -> (Result<Vec<Complex>, EigenError>, Option<Classification>) {
    let ev = eigenvalues(j);
    let c = ev.as_ref().ok().map(|e| classify(e, ZERO_TOL));
    (ev, c)
}

/// Equilibria of every variant at `params` with F = 0.
///
/// # Errors
/// [`FigureError::Analysis`] if the finder rejects its options (a bug).
pub fn equilibria_table(params: &Params) -> Result<Vec<VariantEquilibria>, FigureError> {
    let p = params.unforced();
    Variant::ALL
        .iter()
        .map(|&v| {
            let sys = FuelSlosh::new(&p, v);
            let exact = equilibria(&p, v);
            let reach = exact
                .points
                .iter()
                .flat_map(|e| e.x)
                .fold(0.0f64, |m, c| m.max(c.abs()));
            let b = (1.5 * reach).max(3.0);
            let found = find_equilibria(&sys, &EquilibriumOptions::in_box([-b; 4], [b; 4]))?;
            let rows = exact
                .points
                .iter()
                .map(|e| {
                    let f = sys.rhs(0.0, &e.x);
                    let (ev, c) = spectrum(&sys.jacobian(0.0, &e.x));
                    EquilibriumRow {
                        label: e.label,
                        x: e.x,
                        residual: f.iter().map(|v| v * v).sum::<f64>().sqrt(),
                        newton_distance: found
                            .iter()
                            .map(|n| dist(&n.x, &e.x))
                            .fold(f64::INFINITY, f64::min),
                        eigenvalues: ev,
                        classification: c,
                    }
                })
                .collect();
            let unmatched_newton = found
                .iter()
                .filter(|n| exact.points.iter().all(|e| dist(&n.x, &e.x) > 1e-8))
                .map(|n| n.x)
                .collect();
            Ok(VariantEquilibria {
                variant: v,
                cubic: exact.cubic,
                note: exact.note,
                rows,
                unmatched_newton,
                divergence: divergence(&sys, 0.0, &[0.0; 4]),
            })
        })
        .collect()
}

/// The smallest, over all pairings, of the largest distance between paired
/// complex numbers (`∞` if the lists differ in length).
pub fn match_distance(a: &[Complex], b: &[Complex]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    fn go(a: &[Complex], b: &mut Vec<Complex>, worst: f64, best: &mut f64) {
        if worst >= *best {
            return;
        }
        let Some((first, rest)) = a.split_first() else {
            *best = worst;
            return;
        };
        for i in 0..b.len() {
            let z = b.swap_remove(i);
            let d = Complex::new(first.re - z.re, first.im - z.im).abs();
            go(rest, b, worst.max(d), best);
            b.push(z);
            let last = b.len() - 1;
            b.swap(i, last);
        }
    }
    let mut best = f64::INFINITY;
    go(a, &mut b.to_vec(), 0.0, &mut best);
    best
}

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
    /// The paper's formulas evaluated.
    pub formula: Vec<Complex>,
    /// Eigenvalues of the variant's Jacobian at the origin, Kc = β = 0.
    pub computed: Vec<Complex>,
    /// [`match_distance`].
    pub max_abs_diff: f64,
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

fn ledger_err(e: LedgerError) -> FigureError {
    FigureError::Ledger(e)
}

/// Evaluate the paper's printed equilibrium-section values.
///
/// # Errors
/// [`FigureError::Ledger`] if a needed claim is missing or malformed.
pub fn paper_check(params: &Params, ledger: &Ledger) -> Result<PaperCheck, FigureError> {
    let p = params.unforced();
    let (e_plus, points_tolerance) = ledger.vector::<4>("eq.E_pm").map_err(ledger_err)?;
    let e_minus = e_plus.map(|c| -c);
    let (printed_j, j_tolerance) = ledger.matrix::<4>("eq.J_E_plus").map_err(ledger_err)?;
    let (reported_eigenvalues, eigen_tolerance) = ledger
        .complex("eq.eigenvalues_E_plus")
        .map_err(ledger_err)?;
    ledger
        .claim("eq.uncoupled_eigenvalues")
        .map_err(ledger_err)?;
    let (reported_div, divergence_tolerance) = ledger.scalar("div.value").map_err(ledger_err)?;

    let mut points = Vec::new();
    let mut j_sources = Vec::new();
    let mut eigen_compare = Vec::new();
    let flat = |m: &[[f64; 4]; 4]| m.iter().flatten().copied().collect::<Vec<f64>>();

    // points at which the Jacobian formulas are tried: the printed E+, then
    // every variant's own E+
    let mut probe: Vec<(String, [f64; 4])> = vec![("printed E+".into(), e_plus)];
    for v in Variant::ALL {
        if let Some(e) = equilibria(&p, v).points.iter().find(|e| e.label == "E+") {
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
                .map(|e| (e.label, dist(&e.x, &x)))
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
        if let Some(e) = eqs.points.iter().find(|e| e.label == "E+") {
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
        .filter_map(|&v| {
            let q = Params {
                k_c: 0.0,
                beta: 0.0,
                ..p
            };
            let (z, wn, cs, ws) = (q.zeta, q.omega_n, q.c_s, q.omega_s);
            let a = wn * (1.0 - z * z).sqrt();
            let b = (ws * ws - cs * cs / 4.0).sqrt();
            let mut formula = vec![
                Complex::new(-z * wn, a),
                Complex::new(-z * wn, -a),
                Complex::new(-cs / 2.0, b),
                Complex::new(-cs / 2.0, -b),
            ];
            formula.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
            let computed = eigenvalues(&FuelSlosh::new(&q, v).jacobian(0.0, &[0.0; 4])).ok()?;
            let d = match_distance(&formula, &computed);
            Some(UncoupledRow {
                variant: v,
                formula,
                computed,
                max_abs_diff: d,
            })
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
            let spread = equilibria(&p, v)
                .points
                .iter()
                .map(|e| e.x)
                .chain(states)
                .map(|x| (divergence(&sys, 0.0, &x) - t0).abs())
                .fold(0.0, f64::max);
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

fn vec4(x: &[f64; 4]) -> String {
    format!(
        "({})",
        x.iter()
            .map(|v| sig(*v, SIG))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

fn eig_list(ev: &[Complex]) -> String {
    ev.iter()
        .map(|z| complex(z, SIG))
        .collect::<Vec<_>>()
        .join("; ")
}

fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// `tables/equilibria.md`.
pub fn equilibria_markdown(params: &Params, table: &[VariantEquilibria]) -> String {
    let mut s = String::new();
    s += "# Equilibria, Jacobian eigenvalues and stability\n\n";
    s += "Generated by `cargo xtask figures` (id `tables`). The autonomous system (F = 0), as in the paper's ";
    s += "equilibrium section, for every model variant.\n\n";
    s += &format!(
        "Parameters: {} (F set to 0).\n\n",
        params_caption(&params.unforced())
    );
    s += &format!(
        "Numbers to {SIG} significant figures. Residuals `|f(x*)|` below {} are round-off and shown as a bound. ",
        sig(RESIDUAL_FLOOR, 1)
    );
    s += "Coordinates are the closed-form solution of `c1 θ + c3 θ³ = 0` (`model::equilibria`); the Newton column is ";
    s += "the distance to the nearest point found by the generic finder (`analysis::find_equilibria`). ";
    s += &format!(
        "Kinds follow `analysis::classify` with zero tolerance {}.\n",
        sig(ZERO_TOL, 1)
    );
    for ve in table {
        let spec = ve.variant.spec();
        s += &format!("\n## `{}`\n\n{}\n\n", spec.name, spec.summary);
        s += &format!(
            "Equilibrium condition: c1 θ + c3 θ³ = 0 with c1 = {}, c3 = {}. Divergence tr J = {} at every state.\n\n",
            sig(ve.cubic.0, SIG),
            sig(ve.cubic.1, SIG),
            sig(ve.divergence, SIG)
        );
        if let Some(n) = &ve.note {
            s += &format!("Note: {n}.\n\n");
        }
        s += "| eq. | θ* | q* | φ* | ψ* | residual | Newton | eigenvalues | kind | index |\n";
        s += "|---|---|---|---|---|---|---|---|---|---|\n";
        for r in &ve.rows {
            let (ev, kind, index) = match (&r.eigenvalues, &r.classification) {
                (Ok(ev), Some(c)) => (eig_list(ev), c.kind.name().to_string(), c.index.to_string()),
                (Err(e), _) => (format!("not computed: {e}"), "—".into(), "—".into()),
                (Ok(ev), None) => (eig_list(ev), "—".into(), "—".into()),
            };
            s += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                r.label,
                sig(r.x[0], SIG),
                sig(r.x[1], SIG),
                sig(r.x[2], SIG),
                sig(r.x[3], SIG),
                bounded(r.residual, RESIDUAL_FLOOR, 3),
                bounded(r.newton_distance, 1e-10, 3),
                ev,
                kind,
                index
            );
        }
        for x in &ve.unmatched_newton {
            s += &format!(
                "\nNewton also found {} (not in the closed form).\n",
                vec4(x)
            );
        }
    }
    s
}

/// `tables/paper_equilibrium_check.md`.
pub fn paper_check_markdown(params: &Params, c: &PaperCheck) -> String {
    let mut s = String::new();
    s += "# The paper's equilibrium-section values, evaluated\n\n";
    s += "Generated by `cargo xtask figures` (id `tables`). Each value the paper prints in \"Equilibrium States and ";
    s += "Stability Analysis\" (read from `paper/claims.json`) beside what the code computes under every variant, with ";
    s += "the numeric difference. \"≤ tol\" compares that difference with the tolerance the printed digits imply.\n\n";
    s += &format!(
        "Parameters: {} (F set to 0).\n",
        params_caption(&params.unforced())
    );

    s += &format!(
        "\n## E± (claim `eq.E_pm`): is the printed point an equilibrium?\n\nPrinted E+ = {}, E- its mirror; tolerance {}.\n\n",
        vec4(&c.points.first().map_or([0.0; 4], |r| r.x)),
        sig(c.points_tolerance, 1)
    );
    s += "| variant | point | residual \\|f(point)\\| | nearest equilibrium of the variant | distance | ≤ tol |\n";
    s += "|---|---|---|---|---|---|\n";
    for r in &c.points {
        s += &format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            r.variant.name(),
            r.label,
            bounded(r.residual, RESIDUAL_FLOOR, SIG),
            r.nearest.0,
            bounded(r.nearest.1, RESIDUAL_FLOOR, SIG),
            yes_no(r.nearest.1 <= c.points_tolerance)
        );
    }

    s += &format!(
        "\n## J(E+) as printed (claim `eq.J_E_plus`)\n\nTolerance {}. Printed matrix rows: ",
        sig(c.j_tolerance, 1)
    );
    s += &c
        .printed_j
        .iter()
        .map(|r| {
            format!(
                "[{}]",
                r.iter().map(|v| sig(*v, 5)).collect::<Vec<_>>().join(", ")
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    s += ".\n\nWhich variant's Jacobian formula, at which point, gives the printed entries:\n\n";
    s += "| Jacobian of | evaluated at | point | max \\|ΔJ\\| | ≤ tol |\n|---|---|---|---|---|\n";
    for r in &c.j_sources {
        s += &format!(
            "| `{}` | {} | {} | {} | {} |\n",
            r.formula.name(),
            r.at,
            vec4(&r.x),
            bounded(r.max_abs_diff, RESIDUAL_FLOOR, SIG),
            yes_no(r.max_abs_diff <= c.j_tolerance)
        );
    }

    s += &format!(
        "\n## Eigenvalues at E+ (claim `eq.eigenvalues_E_plus`)\n\nReported: {}; tolerance {}.\n\n",
        eig_list(&c.reported_eigenvalues),
        sig(c.eigen_tolerance, 1)
    );
    s += "| computed from | eigenvalues | kind (index) | max \\|Δλ\\| vs reported | ≤ tol |\n|---|---|---|---|---|\n";
    for r in &c.eigen_compare {
        s += &format!(
            "| {} | {} | {} ({}) | {} | {} |\n",
            r.source,
            eig_list(&r.eigenvalues),
            r.classification.kind,
            r.classification.index,
            sig(r.max_abs_diff, SIG),
            yes_no(r.max_abs_diff <= c.eigen_tolerance)
        );
    }

    s += "\n## Uncoupled case (claim `eq.uncoupled_eigenvalues`)\n\n";
    s += "The paper's formulas λ1,2 = −ζωn ± iωn√(1−ζ²), λ3,4 = −cs/2 ± i√(ωs² − cs²/4), against the eigenvalues at the ";
    s += "origin with Kc = β = 0.\n\n";
    s += "| variant | formulas | computed | max \\|Δλ\\| |\n|---|---|---|---|\n";
    for r in &c.uncoupled {
        s += &format!(
            "| `{}` | {} | {} | {} |\n",
            r.variant.name(),
            eig_list(&r.formula),
            eig_list(&r.computed),
            bounded(r.max_abs_diff, RESIDUAL_FLOOR, SIG)
        );
    }

    s += &format!(
        "\n## Divergence (claim `div.value`)\n\nReported ∇·f = {}; tolerance {}. The trace is evaluated at the origin, at every \
         equilibrium and at four other states; the spread column is its largest deviation from the origin's value.\n\n",
        sig(c.divergence.first().map_or(f64::NAN, |r| r.reported), SIG),
        sig(c.divergence_tolerance, 1)
    );
    s += "| variant | tr J | spread over states | −2ζωn − cs | reported − computed | ≤ tol |\n|---|---|---|---|---|---|\n";
    for r in &c.divergence {
        s += &format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            r.variant.name(),
            sig(r.trace, SIG),
            bounded(r.trace_spread, RESIDUAL_FLOOR, 3),
            sig(r.closed_form, SIG),
            bounded(r.reported - r.trace, RESIDUAL_FLOOR, SIG),
            yes_no((r.reported - r.trace).abs() <= c.divergence_tolerance)
        );
    }
    s
}

fn cjson(z: &[Complex]) -> Value {
    Value::Array(z.iter().map(|z| json!([z.re, z.im])).collect())
}

fn class_json(c: &Option<Classification>) -> Value {
    c.map_or(
        Value::Null,
        |c| json!({"kind": c.kind.name(), "index": c.index}),
    )
}

/// `tables/equilibria.json` (full precision).
pub fn equilibria_json(params: &Params, table: &[VariantEquilibria]) -> Value {
    json!({
        "parameters": params.unforced(),
        "variants": table.iter().map(|ve| json!({
            "variant": ve.variant.name(),
            "cubic": {"c1": ve.cubic.0, "c3": ve.cubic.1},
            "note": ve.note,
            "divergence": ve.divergence,
            "equilibria": ve.rows.iter().map(|r| json!({
                "label": r.label,
                "x": r.x,
                "residual": r.residual,
                "newton_distance": r.newton_distance,
                "eigenvalues": match &r.eigenvalues { Ok(e) => cjson(e), Err(e) => json!({"error": e.to_string()}) },
                "classification": class_json(&r.classification),
            })).collect::<Vec<_>>(),
            "unmatched_newton": ve.unmatched_newton,
        })).collect::<Vec<_>>(),
    })
}

/// `tables/paper_equilibrium_check.json` (full precision).
pub fn paper_check_json(params: &Params, c: &PaperCheck) -> Value {
    json!({
        "parameters": params.unforced(),
        "E_pm": {"tolerance": c.points_tolerance, "rows": c.points.iter().map(|r| json!({
            "variant": r.variant.name(), "point": r.label, "x": r.x, "residual": r.residual,
            "nearest_equilibrium": r.nearest.0, "distance": r.nearest.1,
        })).collect::<Vec<_>>()},
        "J_E_plus": {"printed": c.printed_j, "tolerance": c.j_tolerance, "sources": c.j_sources.iter().map(|r| json!({
            "formula": r.formula.name(), "at": r.at, "x": r.x, "max_abs_diff": r.max_abs_diff,
        })).collect::<Vec<_>>()},
        "eigenvalues_E_plus": {"reported": cjson(&c.reported_eigenvalues), "tolerance": c.eigen_tolerance,
            "computed": c.eigen_compare.iter().map(|r| json!({
                "source": r.source, "eigenvalues": cjson(&r.eigenvalues),
                "classification": class_json(&Some(r.classification)), "max_abs_diff": r.max_abs_diff,
            })).collect::<Vec<_>>()},
        "uncoupled": c.uncoupled.iter().map(|r| json!({
            "variant": r.variant.name(), "formula": cjson(&r.formula), "computed": cjson(&r.computed),
            "max_abs_diff": r.max_abs_diff,
        })).collect::<Vec<_>>(),
        "divergence": {"tolerance": c.divergence_tolerance, "rows": c.divergence.iter().map(|r| json!({
            "variant": r.variant.name(), "trace": r.trace, "trace_spread": r.trace_spread,
            "closed_form": r.closed_form, "reported": r.reported,
        })).collect::<Vec<_>>()},
    })
}

/// Compute and write the four files.
///
/// # Errors
/// Ledger, analysis and file errors.
pub fn run(job: &Job<'_>) -> Result<Produced, FigureError> {
    let table = equilibria_table(&job.params)?;
    let check = paper_check(&job.params, job.ledger)?;
    let pretty = |v: &Value| serde_json::to_string_pretty(v).expect("json") + "\n";
    let files = vec![
        job.out.write(
            "tables/equilibria.md",
            equilibria_markdown(&job.params, &table).as_bytes(),
        )?,
        job.out.write(
            "tables/equilibria.json",
            pretty(&equilibria_json(&job.params, &table)).as_bytes(),
        )?,
        job.out.write(
            "tables/paper_equilibrium_check.md",
            paper_check_markdown(&job.params, &check).as_bytes(),
        )?,
        job.out.write(
            "tables/paper_equilibrium_check.json",
            pretty(&paper_check_json(&job.params, &check)).as_bytes(),
        )?,
    ];
    let mut summary = serde_json::Map::new();
    for ve in &table {
        summary.insert(
            format!("{}_equilibria", ve.variant.name()),
            Value::Array(
                ve.rows
                    .iter()
                    .map(|r| {
                        json!(format!(
                            "{}: {}",
                            r.label,
                            r.classification.map_or("—", |c| c.kind.name())
                        ))
                    })
                    .collect(),
            ),
        );
    }
    Ok(Produced { files, summary })
}
