//! Evaluators for the "Quantifying Chaos" section and Figure 7: the
//! spectrum at Table 1, its sum, the Kaplan–Yorke dimension, and the
//! trends of λ1 along the four parameter sweeps.
//!
//! # Significance
//! Every exponent carries a batch-means standard error σ (see
//! [`analysis::lyapunov`]). An exponent counts as *positive* when it
//! exceeds both `3σ` and the finite-time floor `10/T` (T the averaging
//! time: the O(1/T) bias of a finite-time exponent of a non-chaotic orbit,
//! which batch means do not see); it counts as *zero* when
//! `|λ| ≤ 3σ + 10/T`. A value claim printed to 3 decimals agrees when
//! `|computed − reported| ≤ tolerance + 2σ`.

use analysis::{kaplan_yorke_dimension, LyapunovOutcome, LyapunovSpectrum};
use model::{FuelSlosh, Variant};

use super::{verdict_if, Context, Finding, Verdict};
use crate::error::FigureError;
use crate::fig7_lyapunov_sweeps::{PanelResult, Point};
use crate::ledger::Claim;
use crate::text::sig;
use crate::text::value_pm;
use analysis::kaplan_yorke_with_uncertainty;

/// Significantly positive (see the module docs).
fn positive(l: f64, sigma: f64, averaging: f64) -> bool {
    l > 3.0 * sigma && l > 10.0 / averaging
}

/// Zero within the statistical and finite-time resolution.
fn zero(l: f64, sigma: f64, averaging: f64) -> bool {
    l.abs() <= 3.0 * sigma + 10.0 / averaging
}

fn spectrum_text<const N: usize>(s: &LyapunovSpectrum<N>) -> String {
    let parts: Vec<String> = s
        .exponents
        .iter()
        .zip(&s.uncertainty)
        .map(|(l, u)| value_pm(*l, *u))
        .collect();
    format!("({})", parts.join(", "))
}

/// A variant whose run from the stated initial condition escapes: the
/// claim, made of the paper's Table 1 system, is not reproduced by it.
fn escaped(v: Variant, o: &LyapunovOutcome<4>, verdict: Verdict) -> Finding {
    let what = match o {
        LyapunovOutcome::Escaped(e) => format!("escapes at t = {}", sig(e.t, 4)),
        LyapunovOutcome::TangentBreakdown { t } => {
            format!("tangent breakdown at t = {}", sig(*t, 4))
        }
        LyapunovOutcome::Completed(_) => unreachable!("only called without a spectrum"),
    };
    Finding::of(
        v,
        verdict,
        what.clone(),
        format!(
            "no attractor, no spectrum: the trajectory from the stated initial condition {what}"
        ),
    )
}

/// Per variant: the forced 4-exponent spectrum, or the escaped finding.
fn per_spectrum(
    ctx: &Context<'_>,
    if_escaped: Verdict,
    f: impl Fn(Variant, &LyapunovSpectrum<4>) -> Result<Finding, FigureError>,
) -> Result<Vec<Finding>, FigureError> {
    ctx.spectra()?
        .iter()
        .map(|r| match r.forced.spectrum() {
            Some(s) => f(r.variant, s),
            None => Ok(escaped(r.variant, &r.forced, if_escaped)),
        })
        .collect()
}

/// `lyap.spectrum`: the four exponents against the reported ones.
pub fn spectrum(ctx: &Context<'_>, claim: &Claim) -> Result<Vec<Finding>, FigureError> {
    let (reported, tol) = ctx
        .ledger
        .vector::<4>(&claim.id)
        .map_err(FigureError::Ledger)?;
    per_spectrum(ctx, Verdict::NotReproduced, |v, s| {
        let off: Vec<f64> = (0..4)
            .map(|j| (s.exponents[j] - reported[j]).abs() - tol - 2.0 * s.uncertainty[j])
            .collect();
        let worst = (0..4)
            .max_by(|&a, &b| off[a].total_cmp(&off[b]))
            .expect("four exponents");
        Ok(Finding::of(
            v,
            verdict_if(off.iter().all(|d| *d <= 0.0)),
            spectrum_text(s),
            format!(
                "largest miss λ{}: {} against {} (allowed: printed precision {} + 2σ)",
                worst + 1,
                value_pm(s.exponents[worst], s.uncertainty[worst]),
                reported[worst],
                tol
            ),
        ))
    })
}

/// `lyap.positive`: λ1 positive from the stated initial condition and
/// from at least one of the other starts
/// ([`Context::other_initial_conditions`]); starts that reach another
/// attractor or escape are listed (coexisting attractors).
pub fn positive_exponent(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    let t = ctx.spectrum_options().averaging;
    let starts = ctx.other_initial_conditions()?;
    per_spectrum(ctx, Verdict::NotReproduced, |v, s| {
        let (l, u) = (s.exponents[0], s.uncertainty[0]);
        let others = ctx.spectra_from_other_starts(v)?;
        let mut confirmed = 0;
        let parts: Vec<String> = starts
            .iter()
            .zip(others)
            .map(|(x, o)| {
                let x = format!(
                    "({})",
                    x.iter().map(|c| sig(*c, 2)).collect::<Vec<_>>().join(", ")
                );
                match o.spectrum() {
                    Some(r) => {
                        confirmed += usize::from(positive(r.exponents[0], r.uncertainty[0], t));
                        format!("{x}: {}", value_pm(r.exponents[0], r.uncertainty[0]))
                    }
                    None => format!("{x}: escapes"),
                }
            })
            .collect();
        Ok(Finding::of(
            v,
            verdict_if(positive(l, u, t) && confirmed >= 1),
            format!("λ1 = {}; positive from {confirmed} of {} other starts", value_pm(l, u), starts.len()),
            format!(
                "positive means λ1 > 3σ and > 10/T = {}, from the stated start and at least one other; other starts: {}",
                sig(10.0 / t, 2),
                parts.join("; ")
            ),
        ))
    })
}

/// `lyap.lambda2_zero`: the forced λ2, and the extension's zero exponent.
pub fn lambda2_zero(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    let t = ctx.spectrum_options().averaging;
    ctx.spectra()?
        .iter()
        .map(|r| {
            let (Some(f), Some(e)) = (r.forced.spectrum(), r.extended.spectrum()) else {
                return Ok(escaped(r.variant, &r.forced, Verdict::NotApplicable));
            };
            let forced_zero = zero(f.exponents[1], f.uncertainty[1], t);
            let ext_zero = zero(e.exponents[1], e.uncertainty[1], t);
            // the rank of the extension's phase exponent: the one nearest 0
            let rank = (0..e.exponents.len())
                .min_by(|&a, &b| e.exponents[a].abs().total_cmp(&e.exponents[b].abs()))
                .expect("five exponents")
                + 1;
            Ok(Finding::of(
                r.variant,
                verdict_if(forced_zero || ext_zero),
                format!("forced λ2 = {}; extension λ2 = {}", value_pm(f.exponents[1], f.uncertainty[1]), value_pm(e.exponents[1], e.uncertainty[1])),
                format!(
                    "the forced 4-D spectrum needs no zero exponent; the extension's phase exponent (exactly 0) is λ{rank} of 5{}",
                    if rank == 2 { ", as the claim says" } else { ", not λ2" }
                ),
            ))
        })
        .collect()
}

/// `lyap.sum_reported`: the paper's spectrum against its divergence.
pub fn sum_reported(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    let (reported, tol) = ctx
        .ledger
        .vector::<4>("lyap.spectrum")
        .map_err(FigureError::Ledger)?;
    let sum: f64 = reported.iter().sum();
    let div = analysis::divergence(
        &FuelSlosh::new(&ctx.params, Variant::Printed),
        0.0,
        &ctx.initial.to_array(),
    );
    let allowed = 4.0 * tol;
    let ok = (sum - div).abs() <= allowed;
    Ok(vec![Finding::paper(
        if ok { Verdict::Reproduced } else { Verdict::Inconsistent },
        format!("Σλ (reported) = {}", sig(sum, 4)),
        format!(
            "the reported exponents sum to {} and ∇·f = −2ζωn − cs = {} (computed); allowed: 4 × printed precision = {}",
            sig(sum, 4),
            sig(div, 4),
            sig(allowed, 2)
        ),
    )])
}

/// `lyap.sum_computed`: the computed spectrum against the computed
/// time-averaged divergence.
pub fn sum_computed(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    per_spectrum(ctx, Verdict::NotApplicable, |v, s| {
        let d = s.sum_minus_divergence.unwrap_or(f64::INFINITY);
        Ok(Finding::of(
            v,
            verdict_if(d.abs() < 1e-6),
            format!("Σλ − ⟨∇·f⟩ = {}", crate::text::magnitude_bound(d)),
            format!(
                "Σλ = {} against ⟨∇·f⟩ = {}; agreement means |Σλ − ⟨∇·f⟩| < 1e-6",
                sig(s.exponents.iter().sum::<f64>(), 6),
                sig(s.divergence, 6)
            ),
        ))
    })
}

/// `ky.from_reported`: Kaplan–Yorke of the paper's own spectrum.
pub fn ky_from_reported(ctx: &Context<'_>, claim: &Claim) -> Result<Vec<Finding>, FigureError> {
    let (spectrum, _) = ctx
        .ledger
        .vector::<4>("lyap.spectrum")
        .map_err(FigureError::Ledger)?;
    let (reported, tol) = ctx.ledger.scalar(&claim.id).map_err(FigureError::Ledger)?;
    let d = kaplan_yorke_dimension(&spectrum).map_err(FigureError::Analysis)?;
    let ok = (d - reported).abs() <= tol;
    Ok(vec![Finding::paper(
        if ok { Verdict::Reproduced } else { Verdict::Inconsistent },
        format!("D_KY = {}", sig(d, 4)),
        format!("Kaplan–Yorke (1979) of the reported spectrum gives {} against the reported {reported} (tolerance {tol})", sig(d, 4)),
    )])
}

/// `ky.dimension`.
pub fn ky_dimension(ctx: &Context<'_>, claim: &Claim) -> Result<Vec<Finding>, FigureError> {
    let (reported, tol) = ctx.ledger.scalar(&claim.id).map_err(FigureError::Ledger)?;
    per_spectrum(ctx, Verdict::NotReproduced, |v, s| {
        let (d, u) = kaplan_yorke_with_uncertainty(s);
        let ext = ctx
            .spectra_of(v)?
            .extended
            .spectrum()
            .map(kaplan_yorke_with_uncertainty);
        Ok(Finding::of(
            v,
            verdict_if((d - reported).abs() <= tol + 2.0 * u),
            format!("D_KY = {}", value_pm(d, u)),
            format!(
                "of the 4 forced exponents, against {reported} (allowed: {tol} + 2σ){}",
                ext.map_or(String::new(), |(de, ue)| format!(
                    "; of the 5-exponent extension: {}",
                    value_pm(de, ue)
                ))
            ),
        ))
    })
}

/// `ky.exceeds_3`.
pub fn ky_exceeds_3(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    per_spectrum(ctx, Verdict::NotReproduced, |v, s| {
        let (d, u) = kaplan_yorke_with_uncertainty(s);
        Ok(Finding::of(
            v,
            verdict_if(d - 3.0 * u > 3.0),
            format!("D_KY = {}", value_pm(d, u)),
            "exceeds 3 means D_KY − 3σ > 3 (4 forced exponents)",
        ))
    })
}

/// `fig4.chaotic`: irregular (no period of the stroboscopic section) and
/// a positive λ1.
pub fn chaotic_time_series(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    not_regular(ctx, "irregular, non-repeating means: no period ≤ {max} of the stroboscopic section and λ1 positive")
}

/// `fig5.not_periodic`: neither a limit cycle (a period of the section)
/// nor a torus (λ1 = 0).
pub fn not_periodic(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    not_regular(ctx, "not a limit cycle: no period ≤ {max} of the stroboscopic section; not a torus: λ1 positive, not zero")
}

/// `test` with `{max}` standing for the longest period looked for.
fn not_regular(ctx: &Context<'_>, test: &str) -> Result<Vec<Finding>, FigureError> {
    let t = ctx.spectrum_options().averaging;
    let max = ctx.orbit_options().max_period;
    let test = test.replace("{max}", &max.to_string());
    per_spectrum(ctx, Verdict::NotReproduced, |v, s| {
        let o = ctx.orbit(v);
        let label = super::bifurcation_claims::label_text(&o.label);
        let (l, u) = (s.exponents[0], s.uncertainty[0]);
        let aperiodic = matches!(o.label, analysis::OrbitLabel::Aperiodic);
        let ok = aperiodic && positive(l, u, t);
        let limit = if aperiodic && zero(l, u, t) {
            "; the section has no short period but λ1 = 0: a torus (quasi-periodic)"
        } else if aperiodic && l < 0.0 {
            &format!("; the section has no period ≤ {max} yet λ1 < 0: a slowly attracting or long-period cycle, not chaos (the section test alone cannot tell)")
        } else {
            ""
        };
        Ok(Finding::of(
            v,
            verdict_if(ok),
            format!("section {label}; λ1 = {}", value_pm(l, u)),
            format!("{test}{limit}"),
        ))
    })
}

// ---- Figure 7 ----

/// λ1, its σ and whether it is positive, at every value of a panel
/// (`None` where the run escaped).
fn lambda1(p: &PanelResult, averaging: f64) -> Vec<Option<(f64, f64, bool)>> {
    p.points
        .iter()
        .map(|pt| match pt {
            Point::Spectrum {
                exponents,
                uncertainty,
            } => Some((
                exponents[0],
                uncertainty[0],
                positive(exponents[0], uncertainty[0], averaging),
            )),
            _ => None,
        })
        .collect()
}

fn sweep_panel<'p>(panels: &'p [PanelResult], field: &str) -> &'p PanelResult {
    panels
        .iter()
        .find(|p| p.panel.field == field)
        .expect("every Fig. 7 parameter is swept")
}

/// Per variant, a test on one Fig. 7 panel; not applicable where every
/// value escapes.
fn per_panel(
    ctx: &Context<'_>,
    field: &str,
    f: impl Fn(&PanelResult, &[Option<(f64, f64, bool)>]) -> (bool, String, String),
) -> Result<Vec<Finding>, FigureError> {
    let t = ctx.sweep_settings().1.averaging;
    Variant::ALL
        .iter()
        .map(|&v| {
            let p = sweep_panel(ctx.lyapunov_sweeps(v)?, field);
            let l = lambda1(p, t);
            if l.iter().all(Option::is_none) {
                return Ok(Finding::of(
                    v,
                    Verdict::NotApplicable,
                    "every value escapes",
                    format!(
                        "all {} values of {} escape from the stated initial condition",
                        l.len(),
                        p.panel.symbol
                    ),
                ));
            }
            let (ok, reproduced, reason) = f(p, &l);
            let escapes = l.iter().filter(|x| x.is_none()).count();
            let reason = if escapes > 0 {
                format!("{reason} ({escapes} of {} values escape)", l.len())
            } else {
                reason
            };
            Ok(Finding::of(v, verdict_if(ok), reproduced, reason))
        })
        .collect()
}

/// Index and value of the largest λ1.
fn argmax(l: &[Option<(f64, f64, bool)>]) -> Option<(usize, f64, f64)> {
    l.iter()
        .enumerate()
        .filter_map(|(i, x)| x.map(|(a, u, _)| (i, a, u)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

fn positive_at(l: &[Option<(f64, f64, bool)>], i: usize) -> bool {
    matches!(l[i], Some((_, _, true)))
}

fn fraction_positive(l: &[Option<(f64, f64, bool)>]) -> f64 {
    l.iter().filter(|x| matches!(x, Some((_, _, true)))).count() as f64 / l.len() as f64
}

/// `fig7a.F_onset`: not chaotic at F = 0, chaotic for some larger F.
pub fn f_onset(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    per_panel(ctx, "f", |p, l| {
        let onset = (0..l.len()).find(|&i| positive_at(l, i));
        let ok = !positive_at(l, 0) && l[0].is_some() && onset.is_some();
        (
            ok,
            match onset {
                Some(i) => format!("λ1 > 0 first at F = {}", sig(p.values[i], 3)),
                None => "λ1 never positive".into(),
            },
            format!(
                "λ1(F = 0) = {}; λ1 positive at {:.0} % of the values",
                l[0].map_or("escaped".into(), |(a, u, _)| value_pm(a, u)),
                100.0 * fraction_positive(l)
            ),
        )
    })
}

/// `fig7b.zeta_collapse`: chaotic at some ζ, not at the largest ζ.
pub fn zeta_collapse(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    per_panel(ctx, "zeta", |p, l| {
        let last_pos = (0..l.len()).rev().find(|&i| positive_at(l, i));
        let end = l.len() - 1;
        let ok = last_pos.is_some_and(|i| i < end) && l[end].is_some() && !positive_at(l, end);
        (
            ok,
            match last_pos {
                Some(i) => format!("λ1 > 0 up to ζ = {}", sig(p.values[i], 3)),
                None => "λ1 never positive".into(),
            },
            format!(
                "collapse means λ1 positive at some ζ and not at ζ = {}, where λ1 = {}",
                sig(p.values[end], 3),
                l[end].map_or("escaped".into(), |(a, u, _)| value_pm(a, u))
            ),
        )
    })
}

/// `fig7c.Kc_rise_fall`: λ1 largest at an interior Kc, clearly below that
/// at both ends.
pub fn kc_rise_fall(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    per_panel(ctx, "k_c", |p, l| {
        let Some((i, m, u)) = argmax(l) else {
            return (false, "no exponents".into(), String::new());
        };
        let end = l.len() - 1;
        let below = |x: Option<(f64, f64, bool)>| x.is_none_or(|(a, ua, _)| a < m - 3.0 * (u + ua));
        let ok = positive_at(l, i) && i > 0 && i < end && below(l[0]) && below(l[end]);
        let at =
            |x: Option<(f64, f64, bool)>| x.map_or("escaped".into(), |(a, ua, _)| value_pm(a, ua));
        (
            ok,
            format!("max λ1 = {} at Kc = {}", value_pm(m, u), sig(p.values[i], 3)),
            format!(
                "rise and fall means the maximum positive, inside the range, above λ1(Kc = 0) = {} and λ1(Kc = {}) = {} by 3σ",
                at(l[0]),
                sig(p.values[end], 3),
                at(l[end])
            ),
        )
    })
}

/// `fig7d.omega_s_competition`: the largest λ1 away from ωs = ω and
/// ωs = ωn.
pub fn omega_s_competition(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    let (w, wn) = (ctx.params.omega, ctx.params.omega_n);
    per_panel(ctx, "omega_s", |p, l| {
        let Some((i, m, u)) = argmax(l) else {
            return (false, "no exponents".into(), String::new());
        };
        let step = p.values[1] - p.values[0];
        let at_peak = p.values[i];
        let away = (at_peak - w).abs() > 2.0 * step && (at_peak - wn).abs() > 2.0 * step;
        let ok = positive_at(l, i) && away;
        (
            ok,
            format!("max λ1 = {} at ωs = {}", value_pm(m, u), sig(at_peak, 3)),
            format!(
                "maximised away from resonance means a positive maximum more than two grid steps ({}) from ωs = ω = {} and ωs = ωn = {}",
                sig(2.0 * step, 2),
                sig(w, 3),
                sig(wn, 3)
            ),
        )
    })
}

/// `fig7.robust`: in every panel, λ1 positive at half of the values or
/// more (periodic windows inside a chaotic range are allowed: the paper
/// itself reports them); the longest run of consecutive positive values
/// is shown beside.
pub fn robust(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    let t = ctx.sweep_settings().1.averaging;
    Variant::ALL
        .iter()
        .map(|&v| {
            let panels = ctx.lyapunov_sweeps(v)?;
            let mut all = true;
            let (mut fractions, mut runs) = (Vec::new(), Vec::new());
            for p in panels {
                let l = lambda1(p, t);
                let (mut best, mut cur) = (0usize, 0usize);
                for x in &l {
                    cur = if matches!(x, Some((_, _, true))) { cur + 1 } else { 0 };
                    best = best.max(cur);
                }
                let span = if best > 0 { (best - 1) as f64 / (l.len() - 1) as f64 } else { 0.0 };
                let frac = fraction_positive(&l);
                all &= frac >= 0.5;
                fractions.push(format!("{} {:.0} %", p.panel.symbol, 100.0 * frac));
                runs.push(format!("{} {:.0} %", p.panel.symbol, 100.0 * span));
            }
            Ok(Finding::of(
                v,
                verdict_if(all),
                format!("λ1 positive at: {}", fractions.join(", ")),
                format!(
                    "wide ranges means λ1 positive at ≥ 50 % of the values of each of the four panels; longest run of consecutive positive values, as a share of the range: {}",
                    runs.join(", ")
                ),
            ))
        })
        .collect()
}

/// `fig8.matches_lyapunov`: on the parameters both figures sweep (F, Kc),
/// the Fig. 8 label at the nearest value is aperiodic exactly where λ1 is
/// positive.
pub fn matches_lyapunov(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    let t = ctx.sweep_settings().1.averaging;
    Variant::ALL
        .iter()
        .map(|&v| {
            let sweeps = ctx.lyapunov_sweeps(v)?;
            let orbits = ctx.bifurcation(v)?;
            let (mut agree, mut total, mut chaotic) = (0usize, 0usize, 0usize);
            let (mut periodic_but_positive, mut aperiodic_not_positive) = (0usize, 0usize);
            for field in ["f", "k_c"] {
                let s = sweep_panel(sweeps, field);
                let Some(b) = orbits.iter().find(|p| p.name == field) else { continue };
                let aperiodic = super::bifurcation_claims::aperiodic_labels(b);
                for (x, l) in s.values.iter().zip(lambda1(s, t)) {
                    let Some((_, _, pos)) = l else { continue };
                    let j = b
                        .values
                        .iter()
                        .enumerate()
                        .min_by(|a, c| (a.1 - x).abs().total_cmp(&(c.1 - x).abs()))
                        .map(|(j, _)| j)
                        .expect("values");
                    if b.sweeps[0][j].orbit.label.is_escaped() {
                        continue;
                    }
                    total += 1;
                    chaotic += usize::from(pos);
                    agree += usize::from(pos == aperiodic[j]);
                    periodic_but_positive += usize::from(pos && !aperiodic[j]);
                    aperiodic_not_positive += usize::from(!pos && aperiodic[j]);
                }
            }
            if total == 0 {
                return Ok(Finding::of(v, Verdict::NotApplicable, "every value escapes", "no value of F or Kc is bounded in both figures"));
            }
            let frac = agree as f64 / total as f64;
            Ok(Finding::of(
                v,
                verdict_if(frac >= 0.8 && chaotic > 0),
                format!("agree at {agree} of {total} values ({:.0} %)", 100.0 * frac),
                format!(
                    "of the {total} F and Kc values bounded in both figures, λ1 is positive at {chaotic}; disagreements: {periodic_but_positive} periodic in Fig. 8 with λ1 positive, {aperiodic_not_positive} aperiodic with λ1 not positive (slow transients, tori); consistent means agreement at ≥ 80 % and λ1 positive somewhere"
                ),
            ))
        })
        .collect()
}
