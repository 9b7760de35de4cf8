//! `cargo xtask classify [--variant v] [--params file.json] [--set name=value
//! ...] [--transient T --record R [--periods]] [--dt DT] [--max-record M]`: one parameter
//! set's certified class ([`analysis::certified_orbit`]) with its
//! certificate, printed; nothing is written. Parse
//! ([`crate::cli::ClassifyArgs`]) → validate and plan ([`plan`]: every value
//! checked before anything is integrated) → run ([`execute`]).
//!
//! The run is a point of the planes: Figure 8's classification
//! (step, alignment, 0-1 sampling, class rule) with the planes' windows
//! unless `--transient`/`--record` say otherwise, from the parameter set's
//! initial condition.

use analysis::{certified_orbit, CertifiedClass, CertifiedOrbit, CertifyOptions};
use figures::text::sig;
use figures::Quality;
use model::{FuelSlosh, Inputs, Variant};

use crate::cli::ClassifyArgs;
use crate::error::XtaskError;
use crate::inputs::{load_params, one_variant, windows};

/// What a classify run found: the text it prints.
#[derive(Debug, Clone)]
pub struct ClassifyReport {
    /// The class and its certificate, a line each.
    pub text: String,
}

/// A validated classify run, before any work.
#[derive(Debug)]
pub struct ClassifyPlan {
    inputs: Inputs,
    variant: Variant,
    opts: CertifyOptions,
}

/// `name=value` of `--set`, applied to `inputs`.
fn apply_set(inputs: &mut Inputs, text: &str) -> Result<(), XtaskError> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| XtaskError::input("--set", format!("{text:?}: expected name=value")))?;
    let field = model::field(name.trim()).ok_or_else(|| {
        XtaskError::input(
            "--set",
            format!(
                "{text:?}: no parameter or initial value named {:?}",
                name.trim()
            ),
        )
    })?;
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| XtaskError::input("--set", format!("{text:?}: {value:?} is not a number")))?;
    (field.set)(inputs, v);
    Ok(())
}

/// Parse and validate everything.
///
/// # Errors
/// [`XtaskError::PlaneInput`] naming the option (`--set` with the text as
/// written; `--transient`, `--record`, `--dt` as `plane`'s); parameter-file
/// and variant errors as `figures`.
pub fn plan(args: &ClassifyArgs) -> Result<ClassifyPlan, XtaskError> {
    let mut inputs = load_params(args.params.as_deref())?;
    for s in &args.set {
        apply_set(&mut inputs, s)?;
    }
    inputs
        .validate()
        .map_err(|e| XtaskError::input("--set", e))?;
    let variant = one_variant(&args.variant)?;
    let settings = windows(
        figures::settings::planes::settings(Quality::Publication),
        &args.windows,
    )?;
    let opts = figures::settings::planes::certify(&settings);
    let t = std::f64::consts::TAU / inputs.params.omega.abs();
    let w = crate::contract::PointWindows::of(&settings);
    let at = crate::contract::at_omega(
        inputs.params.omega,
        &(crate::inputs::params_source(args.params.as_deref())
            + if args.set.is_empty() {
                ""
            } else {
                " and --set"
            }),
    );
    crate::contract::check_resolved("classify", t, settings.dt, &at)?;
    crate::contract::check_zero_one("classify", &w, t)?;
    crate::contract::check(
        "classify",
        &format!("the run at {at}"),
        crate::contract::Cost::new(w.steps_at(t), w.bytes_at(t)),
        "shorter windows (--transient, --record, --max-record), a larger --dt, or a larger ω",
    )?;
    Ok(ClassifyPlan {
        inputs,
        variant,
        opts,
    })
}

/// Run a plan.
///
/// # Errors
/// [`XtaskError::PlaneInput`] if the analysis rejects the run.
pub fn execute(plan: &ClassifyPlan) -> Result<ClassifyReport, XtaskError> {
    let sys = FuelSlosh::new(&plan.inputs.params, plan.variant);
    let r = certified_orbit(&sys, 0.0, plan.inputs.initial.to_array(), &plan.opts)
        .map_err(|e| XtaskError::input("--set", e))?;
    Ok(ClassifyReport {
        text: describe(&r, plan.variant),
    })
}

/// Parse, validate, plan and run.
///
/// # Errors
/// As [`plan`] and [`execute`].
pub fn run(args: &ClassifyArgs) -> Result<ClassifyReport, XtaskError> {
    execute(&plan(args)?)
}

/// The class and its certificate, a line each.
pub fn describe(r: &CertifiedOrbit<4>, variant: Variant) -> String {
    let e = &r.run.evidence;
    let mut lines = vec![format!("variant: {}", variant.name())];
    lines.push(format!("class: {}", r.class.name()));
    match &r.class {
        CertifiedClass::Escaped { time } => lines.push(format!("escaped at t = {}", sig(*time, 4))),
        CertifiedClass::Periodic(c) => {
            lines.push(format!("period: {}", c.period));
            lines.push(format!("max |mu|: {}", sig(c.max_mu, 6)));
            lines.push(format!("newton residual: {:.1e}", c.newton_residual));
            lines.push(format!("implied lambda1: {}", sig(c.implied_lambda1, 4)));
            lines.push(format!(
                "approach: {}",
                c.approach_rate
                    .map_or("on the orbit to rounding".to_string(), |v| format!(
                        "{} per period over {} periods",
                        sig(v, 3),
                        c.approach_span
                    ))
            ));
        }
        CertifiedClass::Chaotic(c) => {
            lines.push(format!("lambda1 - z sigma: {}", sig(c.lower_bound, 3)));
            lines.push(format!("k01: {}", sig(c.k, 3)));
        }
        CertifiedClass::QuasiPeriodic(c) => {
            lines.push(format!(
                "rotation number: {}",
                sig(c.curve.rotation_number, 4)
            ));
            lines.push(format!(
                "lambda2: {} ± {}",
                sig(c.lambda2, 3),
                sig(c.sigma2, 2)
            ));
        }
        CertifiedClass::Undecided(_) => {}
    }
    if let Some(why) = r.class.undecided_because() {
        lines.push(format!("undecided because: {why}"));
    }
    if let (Some(l), Some(s)) = (e.lambda1, e.sigma) {
        lines.push(format!("lambda1: {} ± {}", sig(l, 3), sig(s, 2)));
    }
    lines.push(format!("resolution c/T: {}", sig(r.resolution, 2)));
    if let Some(k) = e.k {
        lines.push(format!("k01 (window): {}", sig(k, 3)));
    }
    lines.push(format!("window: {} s", sig(e.window, 4)));
    if r.rounds > 1 {
        lines.push(format!(
            "rounds: {} (windows doubled; {} s integrated in all)",
            r.rounds,
            sig(r.integrated, 4)
        ));
    }
    lines.join("\n")
}
