//! The tangency that erodes the safe basin: for the printed equations the
//! first crossing of the inner branch of the hilltop saddle's unstable
//! manifold (θ = +1 at F = 0; its points then escape over a hilltop), for
//! the two-well reading the first crossing of the branch of the origin's
//! saddle into the right well over to the left well; located in F by
//! bisection on the coupled model and on its pitch equation alone
//! (Kc = 0), with the Melnikov threshold of that pitch equation beside
//! them, and each location's errors measured by doubling the periods
//! followed, the points on the fundamental domain and the RK4 steps.

use analysis::{
    crosses_at_ends, locate_tangency, unstable_branch, Control, EscapeBound, ManifoldBranch,
    ManifoldOptions, MelnikovDuffing, StrobeOptions, Tangency, TangencyOptions,
};
use model::{FuelSlosh, Params, Variant, ESCAPE_RADIUS};

use crate::error::FigureError;

/// The tangency options of a rung: `periods` forcing periods followed,
/// `points` on the fundamental domain before refinement and at most
/// `100 × points` after it (so the points rung doubles the resolution
/// refinement may reach too), RK4 step `dt`.
pub fn options(periods: usize, points: usize, dt: f64) -> TangencyOptions {
    TangencyOptions {
        manifold: ManifoldOptions {
            points,
            periods,
            max_gap: 0.1,
            max_points: 100 * points,
            strobe: StrobeOptions {
                dt,
                escape: EscapeBound::new(ESCAPE_RADIUS),
                ..StrobeOptions::default()
            },
            ..ManifoldOptions::default()
        },
        tol: 2e-4,
    }
}

/// The saddle at F = 0, the side of its inner branch and the crossing test
/// of `variant` (None for a variant with no saddle handled here).
#[allow(clippy::type_complexity)]
pub fn problem(variant: Variant) -> Option<([f64; 4], [f64; 4], fn(&[f64; 4]) -> bool)> {
    fn never(_: &[f64; 4]) -> bool {
        false
    }
    fn left_well(x: &[f64; 4]) -> bool {
        x[0] < -0.5
    }
    match variant {
        Variant::Printed => Some(([1.0, 0.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], never)),
        Variant::DoubleWell => Some(([0.0; 4], [1.0, 0.0, 0.0, 0.0], left_well)),
        _ => None,
    }
}

/// The tangency of `variant` at `params` (F swept) with `opts`.
///
/// # Errors
/// Analysis errors (no crossing in the scan, the saddle lost).
pub fn locate(
    params: &Params,
    variant: Variant,
    opts: &TangencyOptions,
    ctl: &Control<'_>,
) -> Result<Tangency<4>, FigureError> {
    let scan: Vec<f64> = (0..=30).map(|k| 0.01 * k as f64).collect();
    locate_on(params, variant, opts, &scan, None, ctl)
}

/// [`locate`] on the scan `scan`, the saddle at its first value from
/// `guess` (`None`: the variant's own saddle at F = 0).
///
/// # Errors
/// As [`locate`].
pub fn locate_on(
    params: &Params,
    variant: Variant,
    opts: &TangencyOptions,
    scan: &[f64],
    guess: Option<[f64; 4]>,
    ctl: &Control<'_>,
) -> Result<Tangency<4>, FigureError> {
    let (saddle0, toward, crossed) = problem(variant).expect("a variant with a saddle");
    let guess = guess.unwrap_or(saddle0);
    Ok(locate_tangency(
        |f| FuelSlosh::new(&Params { f, ..*params }, variant),
        scan,
        guess,
        &toward,
        &crossed,
        opts,
        ctl,
    )?)
}

/// The Melnikov threshold of `variant`'s pitch equation alone (Kc = 0):
/// `θ'' + 2ζωn θ' ∓ ωn²θ ± αθ³ = F sin ωt`.
///
/// # Errors
/// An analysis error for signs with no separatrix.
pub fn melnikov(params: &Params, variant: Variant) -> Result<MelnikovDuffing, FigureError> {
    let w2 = params.omega_n * params.omega_n;
    let (c1, c3) = match variant {
        Variant::Printed => (w2, -params.alpha),
        _ => (-w2, params.alpha),
    };
    let m = MelnikovDuffing {
        delta: 2.0 * params.zeta * params.omega_n,
        c1,
        c3,
        omega: params.omega,
    };
    m.separatrix()?;
    Ok(m)
}

/// The base rung at publication quality: 40 forcing periods followed, 16
/// points on the fundamental domain before refinement (refinement adds
/// the points the curve needs), RK4 step 0.01 (the orbit diagrams' grid);
/// each of the three doubled in a rung of its own.
pub const BASE: (usize, usize, f64) = (40, 16, 0.01);

/// The base at quick quality (20 periods, 8 points, step 0.02), with no
/// rungs.
pub const QUICK: (usize, usize, f64) = (20, 8, 0.02);

/// A rung of the convergence check: the base with one resolution doubled.
#[derive(Debug, Clone, PartialEq)]
pub struct Rung {
    /// What it doubles: `periods`, `points` or `steps` (the RK4 step
    /// halved).
    pub name: &'static str,
    /// Its (periods, points, dt).
    pub at: (usize, usize, f64),
    /// Whether the branch crosses at the base bracket's ends under it.
    pub ends: (bool, bool),
    /// Where it locates the tangency when the base bracket does not hold
    /// under it (`None`: it holds, the rung agrees within the bracket).
    pub relocated: Option<f64>,
}

impl Rung {
    /// Whether the base bracket holds under this rung.
    pub fn holds(&self) -> bool {
        self.ends == (false, true)
    }
}

/// One variant's tangency: coupled (Table 1) with its rungs, the pitch
/// equation alone (Kc = 0), and Melnikov's threshold of that equation.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantTangency {
    /// The variant.
    pub variant: Variant,
    /// The coupled model's tangency at the base rung.
    pub coupled: Tangency<4>,
    /// Its convergence rungs.
    pub rungs: Vec<Rung>,
    /// The pitch equation alone (Kc = 0), at the base rung.
    pub uncoupled: Tangency<4>,
    /// Melnikov's threshold of the pitch equation, closed form.
    pub melnikov: f64,
    /// The same by quadrature.
    pub melnikov_quadrature: f64,
    /// The inner branch at Table 1's F, resolved (not stopped at its
    /// crossing), over [`MANIFOLD_PERIODS`] periods: the manifold figure's.
    pub branch: Option<ManifoldBranch<4>>,
    /// The section point of the drawn branch's saddle.
    pub branch_saddle: Option<[f64; 4]>,
}

impl VariantTangency {
    /// The tangency's error: half the base bracket, or the largest move
    /// of a rung that relocated it, whichever is larger.
    pub fn error(&self) -> f64 {
        let (lo, hi) = self.coupled.bracket;
        self.rungs
            .iter()
            .filter_map(|r| r.relocated)
            .map(|p| (p - self.coupled.p).abs())
            .fold((hi - lo) / 2.0, f64::max)
    }
}

/// The periods the drawn branch is followed.
pub const MANIFOLD_PERIODS: usize = 6;

/// What the `stability` artifact and the audit keep: the tangency, or why
/// it was not located (no crossing in the scan, the saddle lost: a finding
/// of the parameters, not a failed run).
pub type Located = Result<VariantTangency, String>;

/// [`compute`] with an analysis failure kept as its text; a cancellation
/// stays an error.
///
/// # Errors
/// [`FigureError::Cancelled`].
pub fn compute_or_reason(
    params: &Params,
    variant: Variant,
    quality: crate::settings::Quality,
    ctl: &Control<'_>,
) -> Result<Located, FigureError> {
    match compute(params, variant, quality, ctl) {
        Ok(t) => Ok(Ok(t)),
        Err(FigureError::Cancelled) => Err(FigureError::Cancelled),
        Err(e) => Ok(Err(e.to_string())),
    }
}

/// The tangency of `variant` (see the module docs), its rungs and the
/// branch at `params.f` (when past the tangency).
///
/// # Errors
/// Analysis errors.
pub fn compute(
    params: &Params,
    variant: Variant,
    quality: crate::settings::Quality,
    ctl: &Control<'_>,
) -> Result<VariantTangency, FigureError> {
    let publication = quality == crate::settings::Quality::Publication;
    let (periods, points, dt) = if publication { BASE } else { QUICK };
    let base = options(periods, points, dt);
    let coupled = locate(params, variant, &base, ctl)?;
    let (_, toward, crossed) = problem(variant).expect("a variant with a saddle");
    let sys_of = |f| FuelSlosh::new(&Params { f, ..*params }, variant);
    let mut rungs = Vec::new();
    let ladder = [
        ("periods", (2 * periods, points, dt)),
        ("points", (periods, 2 * points, dt)),
        ("steps", (periods, points, dt / 2.0)),
    ];
    for (name, at) in ladder.into_iter().filter(|_| publication) {
        let o = options(at.0, at.1, at.2);
        let mut rung = Rung {
            name,
            at,
            ends: crosses_at_ends(sys_of, &coupled, &toward, &crossed, &o, ctl)?,
            relocated: None,
        };
        // a rung that moves the tangency moves it down (a crossing that
        // shows later, a thinner lobe resolved): located again from a
        // short scan below the base bracket
        if !rung.holds() {
            let (lo, hi) = coupled.bracket;
            let mut scan = vec![(lo - 0.002).max(0.0), (lo - 0.001).max(0.0), lo, hi];
            scan.dedup();
            rung.relocated =
                Some(locate_on(params, variant, &o, &scan, Some(coupled.saddle.x), ctl)?.p);
        }
        rungs.push(rung);
    }
    let uncoupled = locate(
        &Params {
            k_c: 0.0,
            ..*params
        },
        variant,
        &base,
        ctl,
    )?;
    let m = melnikov(params, variant)?;
    let mut branch_saddle = None;
    let branch = if params.f > coupled.bracket.1 {
        let sys = sys_of(params.f);
        let saddle_opts = analysis::SaddleOptions {
            strobe: base.manifold.strobe,
            ..Default::default()
        };
        let (saddles, _) = analysis::continue_saddle(
            sys_of,
            &analysis::linspace(coupled.saddle_above.p, params.f, 41),
            coupled.saddle_above.x,
            &saddle_opts,
        );
        match saddles.last() {
            Some(s) if (s.p - params.f).abs() < 1e-12 => {
                let drawn = ManifoldOptions {
                    periods: MANIFOLD_PERIODS,
                    max_gap: 0.05,
                    max_points: if publication { 3000 } else { 400 },
                    ..base.manifold
                };
                branch_saddle = Some(s.x);
                Some(unstable_branch(
                    &sys, s, &toward, &crossed, &drawn, false, ctl,
                )?)
            }
            _ => None,
        }
    } else {
        None
    };
    Ok(VariantTangency {
        variant,
        coupled,
        rungs,
        uncoupled,
        melnikov: m.threshold()?,
        melnikov_quadrature: m.threshold_by_quadrature(20_000)?,
        branch,
        branch_saddle,
    })
}
