//! Evaluators for statements of the paper that the other audit modules do
//! not cover: where its text disagrees with its own equations (Eq. (2)
//! against Eq. (1), the "nonlinear" pendulum, ψ̇ called a rate, the
//! "dimensionless" parameters in rad/s, a "Section 3.7" that does not
//! exist), what it leaves uncheckable (mass ratio and pendulum length, a
//! "proof" of chaos), and three statements about trajectories (the
//! correlation of pitch and slosh in Fig. 5, the first cycles and the
//! growth law of Fig. 6).
//!
//! Every cut-off is a named constant below, so that the verdicts'
//! sensitivity to them can be checked.

use analysis::{OdeSystem, Outcome};
use model::{FuelSlosh, Variant};

use super::context::Context;
use super::criteria;
use super::criteria::Knobs;
use super::equilibrium_claims::{eq2_residual, eq2_solutions, PROBE_STATES};
use super::verdict::{verdict_if, Finding, Findings, Verdict};
use crate::error::FigureError;
use crate::fig6_sensitivity::{twins, Twins, D_FIT_END};
use crate::ledger::Claim;
use crate::text::{bounded, sig, value_pm};

/// An Eq. (2) or Eq. (1) residual below this counts as zero (round-off of
/// O(1) terms).
const EQ2_RESIDUAL_TOL: f64 = 1e-12;

/// A second difference of the slosh acceleration below this counts as
/// zero: the slosh equation is affine in (φ, ψ).
const AFFINE_TOL: f64 = 1e-12;

/// Step of the second differences in (φ, ψ).
const AFFINE_STEP: f64 = 0.1;

/// `|φ̇ − ψ|` below this counts as zero: ψ is the slosh rate.
const RATE_TOL: f64 = 1e-12;

/// "High correlation" of θ and φ: a Pearson |r| at least this.
const HIGH_CORRELATION: f64 = 0.5;

/// Fraction of the long run dropped as transient before the correlation.
const CORRELATION_TRANSIENT: f64 = 0.2;

/// The fitted growth rate of the twin distance agrees with λ1 when it is
/// within this fraction of λ1.
const GROWTH_REL_TOL: f64 = 0.25;

/// λ1 counts as positive when it exceeds this many standard errors.
const LAMBDA_SIGMAS: f64 = 3.0;

/// "Indistinguishable": twin pitch angles closer than this (rad).
const INDISTINGUISHABLE: f64 = 1e-3;

/// "The first few cycles": this many forcing periods 2π/ω.
const FEW_CYCLES: f64 = 3.0;

/// `label = v`, or `label < floor` at round-off level.
fn measured(label: &str, v: f64, floor: f64) -> String {
    if v.abs() < floor {
        format!("{label} < {}", sig(floor, 1))
    } else {
        format!("{label} = {}", sig(v, 3))
    }
}

/// Max |f(x)| over the components.
fn max_abs(f: &[f64; 4]) -> f64 {
    f.iter().map(|c| c.abs()).fold(0.0, f64::max)
}

/// The largest |second difference| of component `c` of `sys`'s vector field
/// in the coordinates `vars` (pure and mixed, step `h`) at the `probes`, at
/// time `t`: zero (to round-off) exactly when the component is affine in
/// those coordinates.
fn max_second_difference<S: OdeSystem<4>>(
    sys: &S,
    c: usize,
    vars: &[usize],
    probes: &[[f64; 4]],
    t: f64,
    h: f64,
) -> f64 {
    let f = |x: &[f64; 4]| sys.rhs(t, x)[c];
    let mut worst = 0.0f64;
    for x in probes {
        for (k, &i) in vars.iter().enumerate() {
            for &j in &vars[k..] {
                let (mut xi, mut xj) = (*x, *x);
                xi[i] += h;
                xj[j] += h;
                let mut xij = xi;
                xij[j] += h;
                let d = f(&xij) - f(&xi) - f(&xj) + f(x);
                worst = worst.max(d.abs());
            }
        }
    }
    worst
}

/// Pearson correlation of `x` and `y`; `None` if either has no variance or
/// they differ in length or have fewer than 2 samples.
fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 {
        return None;
    }
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// Largest |Δθ| of two trajectories sampled on one grid, over the samples
/// with `t ≤ t_end`.
fn max_theta_gap(tw: &Twins, t_end: f64) -> f64 {
    tw.t.iter()
        .zip(tw.a.x.iter().zip(&tw.b.x))
        .take_while(|(t, _)| **t <= t_end)
        .map(|(_, (a, b))| (a[0] - b[0]).abs())
        .fold(0.0, f64::max)
}

/// The twin trajectories of Figure 6 (its initial condition and δ from the
/// ledger, its horizon and sampling) for `v`.
fn fig6_twins(ctx: &Context<'_>, v: Variant) -> Result<Twins, FigureError> {
    let x1 = ctx.fig6_start()?;
    let (delta, _) = ctx.ledger.scalar("fig6.divergence")?;
    let (t_end, every) = crate::settings::fig6::horizon(ctx.quality);
    twins(&FuelSlosh::new(&ctx.params, v), x1, delta, t_end, every)
}

/// `model.nonlinear_pendulum`: inconsistent if the printed model's slosh
/// acceleration ψ̇ is affine in (φ, ψ) (every second difference below
/// [`AFFINE_TOL`] at the probe states), reproduced otherwise.
pub fn nonlinear_pendulum(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let affine_tol = k.cutoff("affine_tol", AFFINE_TOL);
    let sys = FuelSlosh::new(&ctx.params, Variant::Printed);
    let d = max_second_difference(&sys, 3, &[2, 3], &PROBE_STATES, 0.7, AFFINE_STEP);
    let affine = d < affine_tol;
    Ok(vec![Finding::paper(
        if affine {
            Verdict::Inconsistent
        } else {
            Verdict::Reproduced
        },
        measured("max |Δ²ψ̇| in (φ, ψ)", d, affine_tol),
        if affine {
            format!(
                "Eq. (1)'s slosh equation is linear in (φ, ψ): every second difference of ψ̇ (step {}) at {} probe states is below {}, so the slosh \"pendulum\" is a linear oscillator (no sin φ)",
                sig(AFFINE_STEP, 1),
                PROBE_STATES.len(),
                sig(affine_tol, 1)
            )
        } else {
            format!(
                "ψ̇ is nonlinear in (φ, ψ): a second difference of {} at the probe states",
                sig(d, 3)
            )
        },
    )])
}

/// `model.mass_ratio_length`: not checkable if no field of the model
/// ([`model::FIELDS`]) is a mass ratio or a pendulum length, reproduced if
/// one is.
pub fn mass_ratio_length(_: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    let is_it = |f: &model::Field| {
        let m = f.meaning.to_lowercase();
        ["ms/mb", "ms", "mb", "l"].contains(&f.symbol) || m.contains("mass") || m.contains("length")
    };
    let found: Vec<&str> = model::FIELDS
        .iter()
        .filter(|f| is_it(f))
        .map(|f| f.symbol)
        .collect();
    let symbols: Vec<&str> = model::FIELDS.iter().map(|f| f.symbol).collect();
    Ok(vec![if found.is_empty() {
        Finding::paper(
            Verdict::NotCheckable,
            format!("no ms/mb or l among the {} inputs", symbols.len()),
            format!(
                "the model's inputs are {}: no mass ratio ms/mb and no pendulum length l, since neither Eq. (1) nor Table 1 has them; the relation by which they set the parameters cannot be checked, the quantities are never given",
                symbols.join(", ")
            ),
        )
    } else {
        Finding::paper(
            Verdict::Reproduced,
            found.join(", "),
            format!("the model has the quantities: {}", found.join(", ")),
        )
    }])
}

/// `text.dimensionless_rad_s`: inconsistent if any of Table 1's frequencies
/// (ωn, ωs, ω) has a unit other than 1 in [`model::FIELDS`].
pub fn dimensionless_rad_s(_: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    let with_units: Vec<String> = ["omega_n", "omega_s", "omega"]
        .iter()
        .filter_map(|n| model::field(n))
        .filter(|f| f.unit != "1")
        .map(|f| format!("{} in {}", f.symbol, f.unit))
        .collect();
    Ok(vec![if with_units.is_empty() {
        Finding::paper(
            Verdict::Reproduced,
            "ωn, ωs, ω dimensionless",
            "Table 1's frequencies carry no unit",
        )
    } else {
        Finding::paper(
            Verdict::Inconsistent,
            with_units.join(", "),
            format!(
                "the \"dimensionless parameters\" include {}: Table 1 gives these frequencies with units",
                with_units.join(", ")
            ),
        )
    }])
}

/// `eq.eq2_vs_eq1`: inconsistent if Eq. (2) has a residual of at least
/// [`EQ2_RESIDUAL_TOL`] at an equilibrium of Eq. (1) as printed (variant
/// printed), or Eq. (1) at a solution of Eq. (2); reproduced otherwise.
pub fn eq2_vs_eq1(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let eq2_residual_tol = k.cutoff("eq2_residual_tol", EQ2_RESIDUAL_TOL);
    let p = ctx.params;
    let ve = ctx.equilibria_of(Variant::Printed)?;
    let (mut worst, mut at) = (0.0f64, None);
    for r in &ve.rows {
        let res = eq2_residual(&p, r.x[0], r.x[2]);
        if res > worst {
            (worst, at) = (res, Some(r));
        }
    }
    let sys = FuelSlosh::new(&p.unforced(), Variant::Printed);
    let sols = eq2_solutions(&p);
    let back = sols
        .iter()
        .map(|x| max_abs(&sys.rhs(0.0, x)))
        .fold(0.0, f64::max);
    let differ = worst >= eq2_residual_tol || back >= eq2_residual_tol;
    let reproduced = format!(
        "Eq. (2) residual at Eq. (1)'s equilibria {}; |f| of Eq. (1) at Eq. (2)'s solutions {}",
        bounded(worst, eq2_residual_tol, 3),
        bounded(back, eq2_residual_tol, 3)
    );
    Ok(vec![if differ {
        let where_ = at.map_or(String::new(), |r| {
            format!(
                " (at {} = (θ*, φ*) = ({}, {}))",
                r.label,
                sig(r.x[0], 4),
                sig(r.x[2], 4)
            )
        });
        Finding::paper(
            Verdict::Inconsistent,
            reproduced,
            format!(
                "setting the derivatives of Eq. (1) as printed to zero does not give Eq. (2): Eq. (2)'s residual at Eq. (1)'s {} equilibria is up to {}{where_}, and Eq. (1)'s |f| at Eq. (2)'s {} solutions up to {}",
                ve.rows.len(),
                sig(worst, 3),
                sols.len(),
                sig(back, 3)
            ),
        )
    } else {
        Finding::paper(
            Verdict::Reproduced,
            reproduced,
            "Eq. (2) holds at every equilibrium of Eq. (1), and its solutions are equilibria of Eq. (1)",
        )
    }])
}

/// `text.psi_dot_rate`: inconsistent if φ̇ = ψ (|φ̇ − ψ| below
/// [`RATE_TOL`] at the probe states in every variant), so that ψ, not ψ̇,
/// is the slosh rate.
pub fn psi_dot_rate(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let rate_tol = k.cutoff("rate_tol", RATE_TOL);
    let d = Variant::ALL
        .iter()
        .flat_map(|&v| {
            let sys = FuelSlosh::new(&ctx.params, v);
            PROBE_STATES
                .iter()
                .map(move |x| (sys.rhs(0.7, x)[2] - x[3]).abs())
        })
        .fold(0.0, f64::max);
    let rate = d < rate_tol;
    Ok(vec![Finding::paper(
        if rate {
            Verdict::Inconsistent
        } else {
            Verdict::Reproduced
        },
        measured("max |φ̇ − ψ|", d, rate_tol),
        if rate {
            format!(
                "φ̇ = ψ at {} probe states in all {} variants ({}): ψ is the slosh rate and ψ̇ = φ̈ the slosh acceleration, not \"its rate\"",
                PROBE_STATES.len(),
                Variant::ALL.len(),
                measured("max |φ̇ − ψ|", d, rate_tol)
            )
        } else {
            format!("φ̇ differs from ψ by up to {}", sig(d, 3))
        },
    )])
}

/// `fig5.correlation`: reproduced if the Pearson correlation of θ and φ
/// over the long run (after a transient of [`CORRELATION_TRANSIENT`] of it)
/// has |r| ≥ [`HIGH_CORRELATION`].
pub fn correlation(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    correlation_of(ctx, k, (0, 2))
}

/// `fig5.correlation_q_psi`: [`correlation`] of the rates q and ψ (Fig. 5f).
pub fn correlation_q_psi(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    correlation_of(ctx, k, (1, 3))
}

/// The correlation rule on the components `(i, j)` of the long run.
fn correlation_of(ctx: &Context<'_>, k: &Knobs, (i, j): (usize, usize)) -> Findings {
    const NAMES: [&str; 4] = ["θ", "q", "φ", "ψ"];
    let (a, b) = (NAMES[i], NAMES[j]);
    let high_correlation = k.cutoff("high_correlation", HIGH_CORRELATION);
    let t_end = ctx.long_run_time();
    let t0 = CORRELATION_TRANSIENT * t_end;
    Ok(ctx.variants()
        .iter()
        .map(|&v| {
            let run = ctx.long_run(v);
            if let Outcome::Escaped(e) = run.outcome {
                return criteria::escaped_at(v, e.t);
            }
            let (th, ph): (Vec<f64>, Vec<f64>) = run
                .t
                .iter()
                .zip(&run.x)
                .filter(|(t, _)| **t >= t0)
                .map(|(_, x)| (x[i], x[j]))
                .unzip();
            match pearson(&th, &ph) {
                None => Finding::of(
                    v,
                    Verdict::NotReproduced,
                    "no variance",
                    format!(
                        "{a} or {b} is constant over t ∈ [{}, {}]: no correlation to measure",
                        sig(t0, 3),
                        sig(t_end, 3)
                    ),
                ),
                Some(r) => Finding::of(
                    v,
                    verdict_if(r.abs() >= high_correlation),
                    format!("r({a}, {b}) = {}", sig(r, 3)),
                    format!(
                        "Pearson correlation of {a} and {b} over t ∈ [{}, {}] ({} samples); high means |r| ≥ {}",
                        sig(t0, 3),
                        sig(t_end, 3),
                        th.len(),
                        high_correlation
                    ),
                ),
            }
        })
        .collect())
}

/// `fig6.growth_law`: reproduced if λ1 of the Lyapunov table exceeds
/// [`LAMBDA_SIGMAS`] standard errors and the fitted growth rate of the
/// Fig. 6 twin distance is within [`GROWTH_REL_TOL`]·λ1 of it.
pub fn growth_law(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let growth_rel_tol = k.cutoff("growth_rel_tol", GROWTH_REL_TOL);
    let lambda_sigmas = k.cutoff("lambda_sigmas", LAMBDA_SIGMAS);
    ctx.variants()
        .iter()
        .map(|&v| {
            let tw = fig6_twins(ctx, v)?;
            if let Some(e) = tw.escaped {
                return Ok(criteria::escaped_at(v, e.t));
            }
            let forced = ctx.forced(v, k)?;
            let Some(s) = forced.spectrum() else {
                let t = match forced {
                    analysis::LyapunovOutcome::Escaped(e) => e.t,
                    analysis::LyapunovOutcome::TangentBreakdown { t } => *t,
                    analysis::LyapunovOutcome::Completed(_) => unreachable!("no spectrum"),
                };
                return Ok(criteria::escaped_at(v, t));
            };
            let (l, u) = (s.exponents[0], s.uncertainty[0]);
            let positive = l > lambda_sigmas * u;
            let lambda = value_pm(l, u);
            let no_growth = || {
                format!(
                    "the twin distance never reaches {} by t = {}",
                    sig(D_FIT_END, 1),
                    sig(tw.t.last().copied().unwrap_or(0.0), 3)
                )
            };
            Ok(match (tw.fit, positive) {
                (fit, false) => Finding::of(
                    v,
                    Verdict::NotReproduced,
                    format!(
                        "λ1 = {lambda}; {}",
                        fit.map_or("no growth phase".to_string(), |f| format!("rate {} 1/s", sig(f.rate, 3)))
                    ),
                    format!(
                        "λ1 is not positive beyond {}σ, so there is no exponential growth law; {}",
                        lambda_sigmas,
                        fit.map_or_else(no_growth, |f| format!("the fitted rate is {} 1/s", sig(f.rate, 3)))
                    ),
                ),
                (None, true) => Finding::of(
                    v,
                    Verdict::NotReproduced,
                    format!("λ1 = {lambda}; no growth phase"),
                    format!("λ1 is positive but {}: no exponential growth to fit", no_growth()),
                ),
                (Some(fit), true) => {
                    let off = (fit.rate - l).abs();
                    Finding::of(
                        v,
                        verdict_if(off <= growth_rel_tol * l),
                        format!("rate {} 1/s; λ1 = {lambda}", sig(fit.rate, 3)),
                        format!(
                            "least-squares rate of ln d over t ∈ [{}, {}] (until d reaches {}): |rate − λ1| = {} = {}% of λ1 (allowed {}%)",
                            sig(fit.t_start, 3),
                            sig(fit.t_end, 3),
                            sig(D_FIT_END, 1),
                            sig(off, 2),
                            sig(100.0 * off / l, 2),
                            sig(100.0 * growth_rel_tol, 2)
                        ),
                    )
                }
            })
        })
        .collect()
}

/// `fig6.first_cycles`: reproduced if the Fig. 6 twin pitch angles differ
/// by less than [`INDISTINGUISHABLE`] rad over the first [`FEW_CYCLES`]
/// forcing periods 2π/ω.
pub fn first_cycles(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let indistinguishable = k.cutoff("indistinguishable", INDISTINGUISHABLE);
    let few_cycles = k.cutoff("few_cycles", FEW_CYCLES);
    ctx.variants()
        .iter()
        .map(|&v| {
            let period = FuelSlosh::new(&ctx.params, v)
                .forcing_period()
                .expect("the model is forced");
            let window = few_cycles * period;
            let tw = fig6_twins(ctx, v)?;
            if let Some(e) = tw.escaped.filter(|e| e.t <= window) {
                return Ok(criteria::escaped_at(v, e.t));
            }
            let gap = max_theta_gap(&tw, window);
            Ok(Finding::of(
                v,
                verdict_if(gap < indistinguishable),
                format!("max |Δθ| = {} rad", sig(gap, 3)),
                format!(
                    "over the first {} forcing periods (t ≤ {}); indistinguishable means |Δθ| < {} rad",
                    few_cycles,
                    sig(window, 3),
                    sig(indistinguishable, 1)
                ),
            ))
        })
        .collect()
}

/// `concl.definitive_proof`: not checkable — numerical Lyapunov exponents
/// are evidence, and the paper gives no computer-assisted proof to verify.
pub fn definitive_proof(_: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    Ok(vec![Finding::paper(
        Verdict::NotCheckable,
        "—",
        "numerical indicators are evidence, not proof; no computer-assisted proof (rigorous enclosure) is given",
    )])
}

/// `text.section_3_7`: inconsistent — the paper refers to a "Section 3.7"
/// while its sections are unnumbered (the evidence is the ledger's quote
/// and note).
pub fn section_3_7(_: &Context<'_>, claim: &Claim, _k: &Knobs) -> Findings {
    let refs = claim.quote.matches("Section 3.7").count();
    Ok(vec![Finding::paper(
        Verdict::Inconsistent,
        "no Section 3.7",
        format!(
            "{refs} reference{} to \"Section 3.7\" in a paper whose sections are unnumbered; the evidence is in the ledger: the quote, and the note listing the actual headings",
            if refs == 1 { "" } else { "s" }
        ),
    )])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped pendulum in the slosh coordinates: ψ̇ = −sin φ − 0.1 ψ.
    struct Pendulum;
    impl OdeSystem<4> for Pendulum {
        fn rhs(&self, _: f64, x: &[f64; 4]) -> [f64; 4] {
            [x[1], -x[0], x[3], -x[2].sin() - 0.1 * x[3]]
        }
    }

    #[test]
    fn second_differences_vanish_exactly_for_an_affine_component() {
        let sys = FuelSlosh::new(&model::Params::default(), Variant::Printed);
        let d = max_second_difference(&sys, 3, &[2, 3], &PROBE_STATES, 0.7, AFFINE_STEP);
        assert!(d < AFFINE_TOL, "{d}");
        // the pitch acceleration is cubic in θ: not affine in θ
        let d = max_second_difference(&sys, 1, &[0], &PROBE_STATES, 0.7, AFFINE_STEP);
        assert!(d > 1e-3, "{d}");
        let d = max_second_difference(&Pendulum, 3, &[2, 3], &PROBE_STATES, 0.0, AFFINE_STEP);
        // sin φ: |Δ²| ≈ h² |sin φ| at φ = 1.0
        assert!(d > 1e-3, "{d}");
    }

    #[test]
    fn pearson_of_known_series() {
        let x: Vec<f64> = (0..100).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| -3.0 * v + 2.0).collect();
        assert!((pearson(&x, &y).unwrap() + 1.0).abs() < 1e-12);
        // sin and cos over whole periods are uncorrelated
        let t: Vec<f64> = (0..1000)
            .map(|i| i as f64 * std::f64::consts::TAU / 1000.0)
            .collect();
        let (s, c): (Vec<f64>, Vec<f64>) = t.iter().map(|t| (t.sin(), t.cos())).unzip();
        assert!(pearson(&s, &c).unwrap().abs() < 1e-12);
        assert_eq!(pearson(&x, &vec![1.0; 100]), None);
        assert_eq!(pearson(&x[..3], &x[..2]), None);
    }

    #[test]
    fn theta_gap_stops_at_the_window() {
        let sys = FuelSlosh::new(&model::Params::default(), Variant::DoubleWell);
        let tw = twins(&sys, [0.05, 0.0, 0.2, 0.0], 1e-6, 5.0, 1).unwrap();
        let short = max_theta_gap(&tw, 0.0);
        assert!((short - 1e-6).abs() < 1e-15, "{short}");
        let whole = max_theta_gap(&tw, 5.0);
        assert!(whole >= short && whole < 1e-3, "{whole}");
    }
}
