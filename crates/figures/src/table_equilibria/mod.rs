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

mod paper_check;
mod render;

pub use paper_check::{
    paper_check, uncoupled_formula, DivergenceRow, EigenCompareRow, JacobianSourceRow, PaperCheck,
    PrintedPointRow, UncoupledRow,
};
pub use render::{equilibria_json, equilibria_markdown, paper_check_json, paper_check_markdown};

use std::collections::BTreeMap;

use analysis::Jacobian;
use analysis::{
    classify, divergence, eigenvalues, find_equilibria, Classification, Complex, EigenError,
    EquilibriumOptions, OdeSystem, ZERO_TOL,
};
use model::{equilibria, FuelSlosh, Params, Variant};
use serde_json::Value;

use crate::artifact::Artifact;
use crate::error::FigureError;
use crate::job::Job;
use crate::settings::Quality;
use crate::text::nan_aware_max;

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

/// Largest absolute difference of paired entries (NaN if any is NaN).
pub(crate) fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    nan_aware_max(a.iter().zip(b).map(|(x, y)| (x - y).abs()))
}

/// Euclidean distance.
pub(crate) fn dist(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Eigenvalues and classification of a matrix. A matrix with a non-finite
/// entry is an error ([`EigenError::NonFinite`]); eigenvalues that overflow
/// are kept (rendered as missing) but not classified.
pub(crate) fn spectrum(
    j: &[[f64; 4]; 4],
) -> (Result<Vec<Complex>, EigenError>, Option<Classification>) {
    let ev = eigenvalues(j);
    let c = ev
        .as_ref()
        .ok()
        .filter(|e| all_finite(e))
        .map(|e| classify(e, ZERO_TOL));
    (ev, c)
}

/// Every real and imaginary part finite.
pub(crate) fn all_finite(z: &[Complex]) -> bool {
    z.iter().all(|z| z.re.is_finite() && z.im.is_finite())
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
            let reach = nan_aware_max(exact.points.iter().flat_map(|e| e.x).map(f64::abs));
            // a closed-form point that overflowed is reported as such in its
            // row; Newton then searches the default box
            let b = match (1.5 * reach).max(3.0) {
                b if b.is_finite() => b,
                _ => 3.0,
            };
            let found = find_equilibria(&sys, &EquilibriumOptions::in_box([-b; 4], [b; 4]))?;
            let rows = exact
                .points
                .iter()
                .map(|e| {
                    let f = sys.rhs(0.0, &e.x);
                    let (ev, c) = spectrum(&sys.jacobian(0.0, &e.x));
                    EquilibriumRow {
                        label: e.name.label(),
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

/// The equilibrium tables (registry id `tables`).
#[derive(Debug, Clone, Copy)]
pub struct EquilibriumTables;

impl Artifact for EquilibriumTables {
    const REPRODUCES: &'static str =
        "Equilibrium section: equilibria, Jacobian eigenvalues, stability, divergence; the paper's printed values checked";
    /// Exact and cheap: one resolution.
    type Settings = ();
    /// The equilibria of every variant and the paper's values checked.
    type Data = (Vec<VariantEquilibria>, PaperCheck);
    /// `<variant>_equilibria`: `"<label>: <kind>"` per equilibrium.
    type Summary = BTreeMap<String, Vec<String>>;

    fn settings(_: Quality) {}

    fn compute(job: &Job<'_>, (): &()) -> Result<Self::Data, FigureError> {
        Ok((
            equilibria_table(&job.params)?,
            paper_check(&job.params, job.ledger)?,
        ))
    }

    /// The four files.
    fn render(
        job: &Job<'_>,
        (): &(),
        (table, check): &Self::Data,
    ) -> Result<(Vec<String>, Self::Summary), FigureError> {
        let pretty = |v: &Value| serde_json::to_string_pretty(v).expect("json") + "\n";
        let (params, inputs) = (&job.params, &job.inputs());
        let files = [
            ("equilibria.md", equilibria_markdown(params, table)),
            ("equilibria.json", pretty(&equilibria_json(inputs, table))),
            (
                "paper_equilibrium_check.md",
                paper_check_markdown(params, check),
            ),
            (
                "paper_equilibrium_check.json",
                pretty(&paper_check_json(inputs, check)),
            ),
        ]
        .iter()
        .map(|(name, text)| job.out.write(&format!("tables/{name}"), text.as_bytes()))
        .collect::<Result<_, _>>()?;
        let summary = table
            .iter()
            .map(|ve| {
                let kinds = ve
                    .rows
                    .iter()
                    .map(|r| {
                        let kind = r.classification.map_or("—", |c| c.kind.name());
                        format!("{}: {kind}", r.label)
                    })
                    .collect();
                (format!("{}_equilibria", ve.variant.name()), kinds)
            })
            .collect();
        Ok((files, summary))
    }
}
