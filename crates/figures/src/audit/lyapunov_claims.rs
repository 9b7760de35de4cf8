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

use std::cmp::Ordering;

use analysis::{kaplan_yorke_dimension, AttractorClass, LyapunovOutcome, LyapunovSpectrum};
use model::{FuelSlosh, Variant};

use super::criteria::{self, class_rule, sign};
use super::{verdict_if, Context, Finding, Knobs, Verdict};
use crate::error::FigureError;
use crate::fig7_lyapunov_sweeps::{PanelResult, Point};
use crate::ledger::Claim;
use crate::text::sig;
use crate::text::value_pm;
use analysis::kaplan_yorke_with_uncertainty;

/// Exponent `j` of a spectrum with its σ and window: the whole averaging
/// window, or (when the knobs halve windows) the first half of its batches.
fn exponent<const N: usize>(s: &LyapunovSpectrum<N>, j: usize, k: &Knobs) -> (f64, f64, f64) {
    if k.halved() {
        s.first_half(j)
    } else {
        (s.exponents[j], s.uncertainty[j], s.averaging_time)
    }
}

/// Positive by the sign rule.
fn positive(l: f64, sigma: f64, window: f64, k: &Knobs) -> bool {
    sign(l, sigma, window, k) == Ordering::Greater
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

/// A run without a spectrum: the escape rule, or (tangent breakdown) no
/// exponent to judge.
fn no_spectrum(v: Variant, o: &LyapunovOutcome<4>) -> Finding {
    match o {
        LyapunovOutcome::Escaped(e) => criteria::escaped(v, e),
        LyapunovOutcome::TangentBreakdown { t } => Finding::of(
            v,
            Verdict::NotReproduced,
            format!("tangent breakdown at t = {}", sig(*t, 4)),
            "no exponents to judge",
        ),
        LyapunovOutcome::Completed(_) => unreachable!("only called without a spectrum"),
    }
}

/// Per variant: the forced 4-exponent spectrum, or the escape rule.
fn per_spectrum(
    ctx: &Context<'_>,
    k: &Knobs,
    f: impl Fn(Variant, &LyapunovSpectrum<4>) -> Result<Finding, FigureError>,
) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| Ok((v, ctx.forced(v, k)?)))
        .collect::<Result<Vec<_>, FigureError>>()?
        .into_iter()
        .map(|(variant, forced)| match forced.spectrum() {
            Some(s) if !finite_spectrum(s) => Ok(Finding::of(
                variant,
                Verdict::NotCheckable,
                "not finite",
                "the spectrum has a value that is not finite (an exponent, its error or the averaged divergence overflowed): nothing to compare",
            )),
            Some(s) => f(variant, s),
            None => Ok(no_spectrum(variant, forced)),
        })
        .collect()
}

/// Whether every exponent, error and the averaged divergence is finite.
fn finite_spectrum<const N: usize>(s: &LyapunovSpectrum<N>) -> bool {
    s.exponents
        .iter()
        .chain(&s.uncertainty)
        .chain(std::iter::once(&s.divergence))
        .all(|x| x.is_finite())
}

/// `lyap.spectrum`: the four exponents against the reported ones.
pub fn spectrum(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let (reported, tol) = ctx
        .ledger
        .vector::<4>(&claim.id)
        .map_err(FigureError::Ledger)?;
    let tol = k.cutoff("tolerance", tol);
    per_spectrum(ctx, k, |v, s| {
        let e: Vec<(f64, f64, f64)> = (0..4).map(|j| exponent(s, j, k)).collect();
        let off: Vec<f64> = (0..4)
            .map(|j| (e[j].0 - reported[j]).abs() - tol - 2.0 * e[j].1)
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
                value_pm(e[worst].0, e[worst].1),
                reported[worst],
                sig(tol, 2)
            ),
        ))
    })
}

/// `lyap.positive`: λ1 positive from the stated initial condition and
/// from at least `min_other_starts` of the other starts
/// ([`Context::other_initial_conditions`]); starts that reach another
/// attractor or escape are listed (coexisting attractors).
pub fn positive_exponent(
    ctx: &Context<'_>,
    _: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let starts = ctx.other_initial_conditions()?;
    let needed = k.count("min_other_starts", 1);
    per_spectrum(ctx, k, |v, s| {
        let (l, u, t) = exponent(s, 0, k);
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
                        let (lr, ur, tr) = exponent(r, 0, k);
                        confirmed += usize::from(positive(lr, ur, tr, k));
                        format!("{x}: {}", value_pm(lr, ur))
                    }
                    None => format!("{x}: escapes"),
                }
            })
            .collect();
        Ok(Finding::of(
            v,
            verdict_if(positive(l, u, t, k) && confirmed >= needed),
            format!(
                "λ1 = {}; positive from {confirmed} of {} other starts",
                value_pm(l, u),
                starts.len()
            ),
            format!(
                "needed: positive from the stated start and from at least {needed} other; other starts: {}",
                parts.join("; ")
            ),
        ))
    })
}

/// `lyap.lambda2_zero`: the autonomous extension's λ2 (the spectrum in
/// which a zero exponent is expected) is zero and is the phase exponent.
pub fn lambda2_zero(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    ctx.spectra()?
        .iter()
        .map(|r| {
            let (Some(f), Some(e)) = (r.forced.spectrum(), r.extended.spectrum()) else {
                return Ok(no_spectrum(r.variant, &r.forced));
            };
            let (l2, u2, t) = exponent(e, 1, k);
            let zero = sign(l2, u2, t, k) == Ordering::Equal;
            // the rank of the extension's phase exponent: the one nearest 0
            let rank = (0..e.exponents.len())
                .min_by(|&a, &b| e.exponents[a].abs().total_cmp(&e.exponents[b].abs()))
                .expect("five exponents")
                + 1;
            Ok(Finding::of(
                r.variant,
                verdict_if(zero && rank == 2),
                format!(
                    "extension λ2 = {}; forced λ2 = {}",
                    value_pm(l2, u2),
                    value_pm(f.exponents[1], f.uncertainty[1])
                ),
                format!(
                    "the extension's phase exponent (exactly 0) is λ{rank} of 5; the forced 4-D spectrum needs no zero exponent and is not consulted"
                ),
            ))
        })
        .collect()
}

/// `lyap.sum_reported`: the paper's spectrum against its divergence.
pub fn sum_reported(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let (reported, tol) = ctx
        .ledger
        .vector::<4>("lyap.spectrum")
        .map_err(FigureError::Ledger)?;
    let tol = k.cutoff("tolerance", tol);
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
pub fn sum_computed(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let tol = k.cutoff("sum_tol", 1e-6);
    per_spectrum(ctx, k, |v, s| {
        let d = s.sum_minus_divergence.unwrap_or(f64::INFINITY);
        Ok(Finding::of(
            v,
            verdict_if(d.abs() < tol),
            format!("Σλ − ⟨∇·f⟩ = {}", crate::text::magnitude_bound(d)),
            format!(
                "Σλ = {} against ⟨∇·f⟩ = {}",
                sig(s.exponents.iter().sum::<f64>(), 6),
                sig(s.divergence, 6)
            ),
        ))
    })
}

/// `ky.from_reported`: Kaplan–Yorke of the paper's own spectrum.
pub fn ky_from_reported(
    ctx: &Context<'_>,
    claim: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let (spectrum, _) = ctx
        .ledger
        .vector::<4>("lyap.spectrum")
        .map_err(FigureError::Ledger)?;
    let (reported, tol) = ctx.ledger.scalar(&claim.id).map_err(FigureError::Ledger)?;
    let tol = k.cutoff("tolerance", tol);
    let d = kaplan_yorke_dimension(&spectrum).map_err(FigureError::Analysis)?;
    let ok = (d - reported).abs() <= tol;
    Ok(vec![Finding::paper(
        if ok { Verdict::Reproduced } else { Verdict::Inconsistent },
        format!("D_KY = {}", sig(d, 4)),
        format!(
            "Kaplan–Yorke (1979) of the reported spectrum gives {} against the reported {reported} (tolerance {})",
            sig(d, 4),
            sig(tol, 2)
        ),
    )])
}

/// `ky.dimension`.
pub fn ky_dimension(
    ctx: &Context<'_>,
    claim: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let (reported, tol) = ctx.ledger.scalar(&claim.id).map_err(FigureError::Ledger)?;
    let tol = k.cutoff("tolerance", tol);
    per_spectrum(ctx, k, |v, s| {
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
                "of the 4 forced exponents, against {reported} (allowed: {} + 2σ){}",
                sig(tol, 2),
                ext.map_or(String::new(), |(de, ue)| format!(
                    "; of the 5-exponent extension: {}",
                    value_pm(de, ue)
                ))
            ),
        ))
    })
}

/// `ky.exceeds_3`.
pub fn ky_exceeds_3(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let z = class_rule(k).sigma_factor;
    per_spectrum(ctx, k, |v, s| {
        let (d, u) = kaplan_yorke_with_uncertainty(s);
        Ok(Finding::of(
            v,
            verdict_if(d - z * u > 3.0),
            format!("D_KY = {}", value_pm(d, u)),
            format!("D_KY − {}σ = {}", sig(z, 3), sig(d - z * u, 4)),
        ))
    })
}

/// The class of the long run from the stated initial condition by the
/// knobs' class rule (the halved window when asked): the one chaos
/// criterion of the claims about the attractor at Table 1.
pub(super) fn class_at_table1(
    ctx: &Context<'_>,
    v: Variant,
    k: &Knobs,
) -> Result<(AttractorClass, String), FigureError> {
    let r = ctx.classified(v)?;
    let e = if k.halved() {
        r.halved_evidence()
    } else {
        r.evidence
    };
    let class = class_rule(k).classify(&e);
    let f = |x: Option<f64>| x.map_or("—".to_string(), |x| sig(x, 3));
    let text = format!(
        "{class}: λ1 = {} ± {}, K = {}, section {} (window {} s)",
        f(e.lambda1),
        f(e.sigma),
        f(e.k),
        e.return_period
            .map_or("without period".to_string(), |p| format!("period {p}")),
        sig(e.window, 4)
    );
    Ok((class, text))
}

/// Per variant, whether the class of the long run passes `test`; an
/// escaping run by the escape rule.
fn by_class(
    ctx: &Context<'_>,
    k: &Knobs,
    test: impl Fn(&AttractorClass) -> bool,
) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            if let Some(e) = ctx.classified(v)?.orbit.escape {
                return Ok(criteria::escaped(v, &e));
            }
            let (class, text) = class_at_table1(ctx, v, k)?;
            Ok(Finding::of(
                v,
                verdict_if(test(&class)),
                class.to_string(),
                text,
            ))
        })
        .collect()
}

/// `fig4.chaotic`: the long run is chaotic by the class rule.
pub fn chaotic_time_series(
    ctx: &Context<'_>,
    _: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    by_class(ctx, k, AttractorClass::is_chaotic)
}

/// `fig5.not_periodic`: neither a limit cycle nor a torus — by the one
/// chaos criterion (undecided is neither).
pub fn not_periodic(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    by_class(ctx, k, AttractorClass::is_chaotic)
}

// ---- Figure 7 ----

/// λ1, its σ and its sign at every value of a panel (`None` where the run
/// escaped); the halved window when the knobs ask, with the window used.
fn lambda1(p: &PanelResult, averaging: f64, k: &Knobs) -> Vec<Option<(f64, f64, Ordering)>> {
    let halved = k.halved();
    let window = if halved { averaging / 2.0 } else { averaging };
    p.points
        .iter()
        .map(|pt| match pt {
            Point::Spectrum {
                exponents,
                uncertainty,
                lambda1_half,
            } => {
                let (l, u) = if halved {
                    (lambda1_half[0], lambda1_half[1])
                } else {
                    (exponents[0], uncertainty[0])
                };
                Some((l, u, sign(l, u, window, k)))
            }
            _ => None,
        })
        .collect()
}

type Lambdas = [Option<(f64, f64, Ordering)>];

fn sweep_panel<'p>(panels: &'p [PanelResult], field: &str) -> &'p PanelResult {
    panels
        .iter()
        .find(|p| p.panel.field == field)
        .expect("every Fig. 7 parameter is swept")
}

/// Per variant, a test on one Fig. 7 panel; a panel whose every value
/// escapes by the escape rule.
fn per_panel(
    ctx: &Context<'_>,
    field: &str,
    k: &Knobs,
    f: impl Fn(Variant, &PanelResult, &Lambdas) -> Result<(bool, String, String), FigureError>,
) -> Result<Vec<Finding>, FigureError> {
    let t = ctx.sweep_settings().1.averaging;
    Variant::ALL
        .iter()
        .map(|&v| {
            let sweeps = ctx.lyapunov_sweeps_as(v, k)?;
            let p = sweep_panel(&sweeps, field);
            let l = lambda1(p, t, k);
            if l.iter().all(Option::is_none) {
                return Ok(criteria::all_escape(v, l.len(), p.panel.symbol));
            }
            let (ok, reproduced, reason) = f(v, p, &l)?;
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
fn argmax(l: &Lambdas) -> Option<(usize, f64, f64)> {
    l.iter()
        .enumerate()
        .filter_map(|(i, x)| x.map(|(a, u, _)| (i, a, u)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

fn sign_at(l: &Lambdas, i: usize) -> Option<Ordering> {
    l[i].map(|(_, _, s)| s)
}

fn positive_at(l: &Lambdas, i: usize) -> bool {
    sign_at(l, i) == Some(Ordering::Greater)
}

fn fraction(l: &[Option<(f64, f64, Ordering)>], s: Ordering) -> f64 {
    l.iter().filter(|x| x.is_some_and(|x| x.2 == s)).count() as f64 / l.len().max(1) as f64
}

fn at(x: Option<(f64, f64, Ordering)>) -> String {
    x.map_or("escaped".into(), |(a, u, _)| value_pm(a, u))
}

/// `fig7a.F_onset`: not chaotic at F = 0, chaotic for some larger F.
pub fn f_onset(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    per_panel(ctx, "f", k, |_, p, l| {
        let onset = (0..l.len()).find(|&i| positive_at(l, i));
        let ok = !positive_at(l, 0) && l[0].is_some() && onset.is_some();
        Ok((
            ok,
            match onset {
                Some(i) => format!("λ1 > 0 first at F = {}", sig(p.values[i], 3)),
                None => "λ1 never positive".into(),
            },
            format!(
                "λ1(F = 0) = {}; λ1 positive at {:.0} % of the values",
                at(l[0]),
                100.0 * fraction(l, Ordering::Greater)
            ),
        ))
    })
}

/// `fig7b.zeta_collapse`: chaotic at some ζ, not at the largest ζ.
pub fn zeta_collapse(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    per_panel(ctx, "zeta", k, |_, p, l| {
        let last_pos = (0..l.len()).rev().find(|&i| positive_at(l, i));
        let end = l.len() - 1;
        let ok = last_pos.is_some_and(|i| i < end) && l[end].is_some() && !positive_at(l, end);
        Ok((
            ok,
            match last_pos {
                Some(i) => format!("λ1 > 0 up to ζ = {}", sig(p.values[i], 3)),
                None => "λ1 never positive".into(),
            },
            format!("λ1(ζ = {}) = {}", sig(p.values[end], 3), at(l[end])),
        ))
    })
}

/// `fig4.low_damping`: at Table 1 the long run is not periodic, and the
/// largest ζ of Fig. 7b settles onto a periodic orbit (λ1 negative).
pub fn low_damping(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    per_panel(ctx, "zeta", k, |v, p, l| {
        let (class, text) = class_at_table1(ctx, v, k)?;
        let unsettled = matches!(
            class,
            AttractorClass::Chaotic | AttractorClass::QuasiPeriodic
        );
        let end = l.len() - 1;
        let settles = sign_at(l, end) == Some(Ordering::Less);
        Ok((
            unsettled && settles,
            format!(
                "at Table 1 {class}; λ1(ζ = {}) = {}",
                sig(p.values[end], 3),
                at(l[end])
            ),
            format!("long run at ζ = {}: {text}", sig(ctx.params.zeta, 3)),
        ))
    })
}

/// `fig7c.Kc_rise_fall`: λ1 largest at an interior Kc, clearly below that
/// at both ends.
pub fn kc_rise_fall(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let z = class_rule(k).sigma_factor;
    per_panel(ctx, "k_c", k, |_, p, l| {
        let Some((i, m, u)) = argmax(l) else {
            return Ok((false, "no exponents".into(), String::new()));
        };
        let end = l.len() - 1;
        let below =
            |x: Option<(f64, f64, Ordering)>| x.is_none_or(|(a, ua, _)| a < m - z * (u + ua));
        let ok = positive_at(l, i) && i > 0 && i < end && below(l[0]) && below(l[end]);
        Ok((
            ok,
            format!(
                "max λ1 = {} at Kc = {}",
                value_pm(m, u),
                sig(p.values[i], 3)
            ),
            format!(
                "λ1(Kc = 0) = {}, λ1(Kc = {}) = {}",
                at(l[0]),
                sig(p.values[end], 3),
                at(l[end])
            ),
        ))
    })
}

/// `fig7c.excessive_coupling`: λ1 negative over most of the top of the
/// Kc range, where the Fig. 8c maxima are larger than at Table 1's Kc.
pub fn excessive_coupling(
    ctx: &Context<'_>,
    _: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let top = k.cutoff("top_share", 0.2);
    let share = k.cutoff("min_share", 0.5);
    let kc0 = ctx.params.k_c;
    per_panel(ctx, "k_c", k, |v, p, l| {
        let (lo, hi) = p.panel.range;
        let from = hi - top * (hi - lo);
        let idx: Vec<usize> = (0..l.len()).filter(|&i| p.values[i] >= from).collect();
        let neg = idx
            .iter()
            .filter(|&&i| sign_at(l, i) == Some(Ordering::Less))
            .count() as f64
            / idx.len().max(1) as f64;
        let b = ctx
            .bifurcation(v)?
            .iter()
            .find(|b| b.name == "k_c")
            .expect("Fig. 8 sweeps Kc");
        let top_of = |pred: &dyn Fn(f64) -> bool| {
            b.values
                .iter()
                .zip(&b.sweeps[0])
                .filter(|(x, _)| pred(**x))
                .filter_map(|(_, c)| c.orbit.maxima_range().map(|r| r.1))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let high = top_of(&|x| x >= from);
        let step = b.values.get(1).map_or(0.0, |x1| x1 - b.values[0]);
        let at_table = top_of(&|x| (x - kc0).abs() <= step);
        // the comparison needs a bounded orbit at Table 1's Kc
        let ok = neg >= share && at_table.is_finite() && high > at_table;
        Ok((
            ok,
            format!("λ1 < 0 at {:.0} % of Kc ≥ {}", 100.0 * neg, sig(from, 3)),
            format!(
                "needed ≥ {:.0} % negative; Fig. 8c (fresh) max θ there {}, at Kc = {} {}",
                100.0 * share,
                if high.is_finite() {
                    sig(high, 3)
                } else {
                    "—".into()
                },
                sig(kc0, 3),
                if at_table.is_finite() {
                    sig(at_table, 3)
                } else {
                    "—".into()
                }
            ),
        ))
    })
}

/// `fig7d.omega_s_competition`: the largest λ1 away from ωs = ω and
/// ωs = ωn.
pub fn omega_s_competition(
    ctx: &Context<'_>,
    _: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let (w, wn) = (ctx.params.omega, ctx.params.omega_n);
    per_panel(ctx, "omega_s", k, |_, p, l| {
        let Some((i, m, u)) = argmax(l) else {
            return Ok((false, "no exponents".into(), String::new()));
        };
        let step = p.values[1] - p.values[0];
        let at_peak = p.values[i];
        let away = (at_peak - w).abs() > 2.0 * step && (at_peak - wn).abs() > 2.0 * step;
        let ok = positive_at(l, i) && away;
        Ok((
            ok,
            format!("max λ1 = {} at ωs = {}", value_pm(m, u), sig(at_peak, 3)),
            format!(
                "two grid steps = {}; ωs = ω = {}, ωs = ωn = {}",
                sig(2.0 * step, 2),
                sig(w, 3),
                sig(wn, 3)
            ),
        ))
    })
}

/// `fig7.robust`: in every panel, λ1 positive at `positive_share` of the
/// values or more (periodic windows inside a chaotic range are allowed: the
/// paper itself reports them); the longest run of consecutive positive
/// values is shown beside.
pub fn robust(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let t = ctx.sweep_settings().1.averaging;
    let share = k.cutoff("positive_share", 0.5);
    Variant::ALL
        .iter()
        .map(|&v| {
            let panels = ctx.lyapunov_sweeps_as(v, k)?;
            let mut all = true;
            let (mut fractions, mut runs) = (Vec::new(), Vec::new());
            for p in panels.iter() {
                let l = lambda1(p, t, k);
                let (mut best, mut cur) = (0usize, 0usize);
                for x in &l {
                    cur = if x.is_some_and(|x| x.2 == Ordering::Greater) { cur + 1 } else { 0 };
                    best = best.max(cur);
                }
                let span = if best > 0 { (best - 1) as f64 / (l.len() - 1) as f64 } else { 0.0 };
                let frac = fraction(&l, Ordering::Greater);
                all &= frac >= share;
                fractions.push(format!("{} {:.0} %", p.panel.symbol, 100.0 * frac));
                runs.push(format!("{} {:.0} %", p.panel.symbol, 100.0 * span));
            }
            Ok(Finding::of(
                v,
                verdict_if(all),
                format!("λ1 positive at: {}", fractions.join(", ")),
                format!(
                    "needed ≥ {:.0} % in every panel; longest run of consecutive positive values, as a share of the range: {}",
                    100.0 * share,
                    runs.join(", ")
                ),
            ))
        })
        .collect()
}

/// One value where Figure 7 and Figure 8 disagree.
#[derive(Debug, Clone, PartialEq)]
pub struct Disagreement {
    /// The swept parameter (JSON name).
    pub parameter: &'static str,
    /// Its value in Figure 7.
    pub value: f64,
    /// λ1 ± σ in Figure 7.
    pub lambda1: (f64, f64),
    /// The class in Figure 8 at the nearest value (fresh start).
    pub class: AttractorClass,
}

/// Figure 7's λ1 sign against Figure 8's class (fresh, nearest value) on
/// the parameters both sweep.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Comparison {
    /// Values where the two agree.
    pub agree: usize,
    /// Of those, values positive in Figure 7 and chaotic in Figure 8.
    pub chaotic: usize,
    /// Values compared (decided and bounded in both).
    pub total: usize,
    /// Where they disagree.
    pub disagreements: Vec<Disagreement>,
}

/// Figure 7's λ1 sign against Figure 8's class (fresh, nearest value) on
/// the parameters both sweep; values escaping or undecided in either are
/// not compared.
pub fn fig7_vs_fig8(ctx: &Context<'_>, v: Variant, k: &Knobs) -> Result<Comparison, FigureError> {
    let t = ctx.sweep_settings().1.averaging;
    let sweeps = ctx.lyapunov_sweeps_as(v, k)?;
    let orbits = ctx.bifurcation(v)?;
    let rule = class_rule(k);
    let mut cmp = Comparison::default();
    for field in ["f", "k_c"] {
        let s = sweep_panel(&sweeps, field);
        let Some(b) = orbits.iter().find(|p| p.name == field) else {
            continue;
        };
        for (x, l) in s.values.iter().zip(lambda1(s, t, k)) {
            let Some((lv, lu, sg)) = l else { continue };
            let j = b
                .values
                .iter()
                .enumerate()
                .min_by(|a, c| (a.1 - x).abs().total_cmp(&(c.1 - x).abs()))
                .map(|(j, _)| j)
                .expect("values");
            let c = &b.sweeps[0][j];
            let class = rule.classify(&if k.halved() {
                c.halved_evidence()
            } else {
                c.evidence
            });
            let expected = match class {
                AttractorClass::Chaotic => Ordering::Greater,
                AttractorClass::Periodic { .. } => Ordering::Less,
                AttractorClass::QuasiPeriodic => Ordering::Equal,
                _ => continue,
            };
            if sg == Ordering::Equal && expected != Ordering::Equal {
                // λ1 not resolved in Fig. 7: not decided there
                continue;
            }
            cmp.total += 1;
            if sg == expected {
                cmp.agree += 1;
                cmp.chaotic += usize::from(expected == Ordering::Greater);
            } else {
                cmp.disagreements.push(Disagreement {
                    parameter: field,
                    value: *x,
                    lambda1: (lv, lu),
                    class,
                });
            }
        }
    }
    Ok(cmp)
}

/// `fig8.matches_lyapunov`: on the parameters both figures sweep (F, Kc),
/// the sign of λ1 in Figure 7 and the class in Figure 8 agree.
pub fn matches_lyapunov(
    ctx: &Context<'_>,
    _: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let needed = k.cutoff("agree_fraction", 0.8);
    Variant::ALL
        .iter()
        .map(|&v| {
            let cmp = fig7_vs_fig8(ctx, v, k)?;
            let (agree, total, off) = (cmp.agree, cmp.total, &cmp.disagreements);
            if total == 0 {
                return Ok(Finding::of(
                    v,
                    Verdict::NotReproduced,
                    "nothing to compare",
                    "no value of F or Kc is decided in both figures (escaped or undecided)",
                ));
            }
            let frac = agree as f64 / total as f64;
            let listed: Vec<String> = off
                .iter()
                .take(8)
                .map(|d| {
                    let sym = model::field(d.parameter).map_or(d.parameter, |f| f.symbol);
                    format!(
                        "{sym} = {}: λ1 {} vs {}",
                        sig(d.value, 3),
                        value_pm(d.lambda1.0, d.lambda1.1),
                        d.class
                    )
                })
                .collect();
            Ok(Finding::of(
                v,
                verdict_if(frac >= needed && cmp.chaotic > 0),
                format!("agree at {agree} of {total} values ({:.0} %)", 100.0 * frac),
                format!(
                    "needed ≥ {:.0} % and chaos somewhere (λ1 positive and chaotic together at {} values); {} disagreements{}{}",
                    100.0 * needed,
                    cmp.chaotic,
                    off.len(),
                    if listed.is_empty() {
                        String::new()
                    } else {
                        format!(": {}", listed.join("; "))
                    },
                    if off.len() > listed.len() { " …" } else { "" }
                ),
            ))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectrum(divergence: f64) -> LyapunovSpectrum<4> {
        LyapunovSpectrum {
            exponents: vec![0.1, 0.0, -0.1, -0.2],
            uncertainty: vec![0.01; 4],
            batch_means: vec![vec![0.1, 0.0, -0.1, -0.2]; 2],
            divergence,
            sum_minus_divergence: Some(0.0),
            history: Vec::new(),
            transient_time: 1.0,
            averaging_time: 10.0,
            interval: 0.1,
            end_time: 11.0,
            end_state: [0.0; 4],
            stop: analysis::WindowStop::Fixed,
        }
    }

    #[test]
    fn a_spectrum_with_a_non_finite_value_is_not_judged() {
        assert!(finite_spectrum(&spectrum(-0.2)));
        assert!(!finite_spectrum(&spectrum(f64::INFINITY)));
        assert!(!finite_spectrum(&spectrum(f64::NAN)));
    }
}
