//! Global stability's data: for the printed equations and the two-well
//! reading, the attractors continued in F ([`analysis::global_continuation`])
//! with their basin shares, by Monte Carlo in a 4-D box of initial states
//! around the origin and on the basin maps' (θ0, q0) slice (φ0, ψ0 as
//! stated), the same draws at every F.

use analysis::{
    basin_stability_lanes, basin_stability_shard_lanes, certified_orbit, finish_basin_stability,
    global_continuation, global_continuation_shard, BasinOutcome, CertifiedClass, CertifyOptions,
    ClassifyOptions, Control, Fraction, GlobalContinuation, MatchOptions, OrbitOptions, Shard,
    StateBox, BASIN_LANES,
};
use model::{FuelSlosh, FuelSloshLanes, Inputs, Params, Variant};

use crate::error::FigureError;
use crate::settings::stability::Settings;

/// The variants continued.
pub const VARIANTS: [Variant; 2] = [Variant::Printed, Variant::DoubleWell];

/// Which set of initial states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampled {
    /// The 4-D box.
    Box4,
    /// The (θ0, q0) slice of the box, φ0 and ψ0 as stated.
    Slice,
}

impl Sampled {
    /// A short name, for files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Sampled::Box4 => "box",
            Sampled::Slice => "slice",
        }
    }
}

/// One variant's continuations.
#[derive(Debug, Clone, PartialEq)]
pub struct Continued {
    /// The variant.
    pub variant: Variant,
    /// Its settings.
    pub settings: Settings,
    /// The values of F.
    pub f: Vec<f64>,
    /// In the 4-D box.
    pub full: GlobalContinuation<4>,
    /// On the slice.
    pub slice: GlobalContinuation<4>,
    /// The box's attractors, by global id.
    pub lives: Vec<Life>,
}

/// A global attractor of the box along F: where it is found, its certified
/// class where it is first and last found, and its largest share.
#[derive(Debug, Clone, PartialEq)]
pub struct Life {
    /// Its global id.
    pub id: usize,
    /// Index of the first F it is found at.
    pub born: usize,
    /// Index of the last F it is found at.
    pub last: usize,
    /// Its certified class at the first F (from its last section point).
    pub first_class: CertifiedClass,
    /// Its certified class at the last F.
    pub last_class: CertifiedClass,
    /// Its largest share of the box and the index of its F.
    pub peak: (usize, Fraction),
}

/// The certification of an attractor's class: the basin maps' classify
/// windows (a 200 s transient, a 300 s record), an undecided run going on
/// with its window doubled up to 16 × 300 s (a window `T` resolves only
/// `|λ1| > c/T`: the brute-force doubling checks' factor), the
/// certificate's defaults otherwise.
pub fn certify_options() -> CertifyOptions {
    CertifyOptions {
        classify: ClassifyOptions {
            orbit: OrbitOptions {
                transient: 200.0,
                record: 300.0,
                ..Default::default()
            },
            ..Default::default()
        },
        max_record: Some(16.0 * 300.0),
        ..CertifyOptions::default()
    }
}

/// The [`Life`] of every global attractor of `g` (continued for `variant`).
///
/// # Errors
/// Analysis errors.
pub fn lives(
    inputs: &Inputs,
    variant: Variant,
    g: &GlobalContinuation<4>,
) -> Result<Vec<Life>, FigureError> {
    let certify = certify_options();
    let class_at = |k: usize, id: usize| -> Result<CertifiedClass, FigureError> {
        let v = &g.values[k];
        let a = &v.stability.attractors[v.local(id).expect("alive at its own values")];
        let x = *a.sample.last().expect("an attractor has section points");
        let sys = FuelSlosh::new(
            &Params {
                f: v.value,
                ..inputs.params
            },
            variant,
        );
        Ok(certified_orbit(&sys, 0.0, x, &certify)?.class)
    };
    g.lifetimes
        .iter()
        .map(|l| {
            let peak = (l.born..=l.last)
                .filter_map(|k| {
                    let v = &g.values[k];
                    v.local(l.id)
                        .map(|i| (k, v.stability.fractions.attractors[i]))
                })
                .fold(None, |best: Option<(usize, Fraction)>, (k, f)| match best {
                    Some((_, b)) if b.count >= f.count => best,
                    _ => Some((k, f)),
                })
                .expect("alive at its first value");
            Ok(Life {
                id: l.id,
                born: l.born,
                last: l.last,
                first_class: class_at(l.born, l.id)?,
                last_class: class_at(l.last, l.id)?,
                peak,
            })
        })
        .collect()
}

/// The settled share of `g` at value `k`: the states of every attractor
/// together, with its 95 % interval.
pub fn settled(g: &GlobalContinuation<4>, k: usize) -> Fraction {
    let fr = &g.values[k].stability.fractions;
    analysis::fraction(
        fr.attractors.iter().map(|f| f.count).sum(),
        fr.escaped.total,
    )
}

/// The last value of `g` at which some state settles (`None`: none does).
pub fn last_settled(g: &GlobalContinuation<4>) -> Option<usize> {
    (0..g.values.len()).rev().find(|&k| settled(g, k).count > 0)
}

/// The 95 % half-width of a share.
pub fn half_width(f: &Fraction) -> f64 {
    (f.upper - f.lower) / 2.0
}

/// The F values.
pub fn amplitudes(s: &Settings) -> Vec<f64> {
    (0..s.f_count)
        .map(|k| s.f_min + (s.f_max - s.f_min) * k as f64 / (s.f_count - 1).max(1) as f64)
        .collect()
}

/// The initial states: the box, or its slice through the stated φ0, ψ0.
pub fn states(inputs: &Inputs, s: &Settings, sampled: Sampled) -> StateBox<4> {
    let mut min = s.half_width.map(|h| -h);
    let mut max = s.half_width;
    if sampled == Sampled::Slice {
        let x0 = inputs.initial.to_array();
        for c in [2, 3] {
            (min[c], max[c]) = (x0[c], x0[c]);
        }
    }
    StateBox {
        min,
        max,
        samples: s.samples,
        seed: s.seed,
        t0: 0.0,
    }
}

/// One variant's continuation over `f` on `sampled`, calling `tick` once
/// per value.
///
/// # Errors
/// Cancellation and analysis errors.
pub fn continue_in_f(
    inputs: &Inputs,
    variant: Variant,
    s: &Settings,
    sampled: Sampled,
    ctl: &Control<'_>,
    tick: &dyn Fn(),
) -> Result<GlobalContinuation<4>, FigureError> {
    let sweep = Sweep {
        inputs,
        variant,
        field: "f",
        states: states(inputs, s, sampled),
    };
    sweep.run(&amplitudes(s), ctl, tick)
}

/// A global continuation of one variant in one parameter field over a set
/// of initial states: the computation of [`continue_in_f`] for any field
/// and set, whole ([`Sweep::run`]) or as one shard of the states
/// ([`Sweep::shard`], finished by [`Sweep::merge`]: the whole run's result
/// bit for bit).
#[derive(Debug, Clone)]
pub struct Sweep<'a> {
    /// Parameters and initial condition (every field but `field` fixed).
    pub inputs: &'a Inputs,
    /// The variant.
    pub variant: Variant,
    /// The parameter swept (a parameter file's key).
    pub field: &'a str,
    /// The initial states (the same draws at every value).
    pub states: StateBox<4>,
}

impl Sweep<'_> {
    /// The system at `value` of the field.
    ///
    /// # Errors
    /// [`FigureError::Params`] for a value the field does not take.
    pub fn system(&self, value: f64) -> Result<FuelSlosh, FigureError> {
        Ok(FuelSlosh::new(
            &self.inputs.params.with(self.field, value)?,
            self.variant,
        ))
    }

    /// The whole continuation over `values`, calling `tick` once per
    /// value.
    ///
    /// # Errors
    /// Parameter, cancellation and analysis errors.
    pub fn run(
        &self,
        values: &[f64],
        ctl: &Control<'_>,
        tick: &dyn Fn(),
    ) -> Result<GlobalContinuation<4>, FigureError> {
        let opts = crate::settings::basin_options(self.variant);
        let mut bad: Option<FigureError> = None;
        let r = global_continuation(values, &MatchOptions::default(), ctl, |v, seeds| {
            let sys = self.system(v).map_err(|e| hold(&mut bad, e))?;
            let lanes = FuelSloshLanes::new([sys; BASIN_LANES]);
            let r = basin_stability_lanes(&sys, &lanes, &self.states, seeds, &opts, ctl);
            tick();
            r
        });
        settle(r, bad)
    }

    /// Shard `shard` of [`run`](Sweep::run): its states' outcomes at each
    /// value, handed to `emit(k, outcomes)` as soon as they are computed.
    ///
    /// # Errors
    /// As [`run`](Sweep::run); `emit`'s.
    pub fn shard(
        &self,
        values: &[f64],
        shard: Shard,
        ctl: &Control<'_>,
        mut emit: impl FnMut(usize, Vec<BasinOutcome<4>>) -> Result<(), FigureError>,
    ) -> Result<(), FigureError> {
        let opts = crate::settings::basin_options(self.variant);
        let bad = std::cell::RefCell::new(None::<FigureError>);
        let keep = |e: FigureError| hold(&mut bad.borrow_mut(), e);
        let r = global_continuation_shard(
            values,
            ctl,
            |v, seeds| {
                let sys = self.system(v).map_err(keep)?;
                let lanes = FuelSloshLanes::new([sys; BASIN_LANES]);
                basin_stability_shard_lanes(&sys, &lanes, &self.states, seeds, &opts, shard, ctl)
            },
            |k, o| emit(k, o).map_err(keep),
        );
        settle(r, bad.into_inner())
    }

    /// The whole continuation from the outcomes of every shard, per value
    /// and concatenated in shard order: discovery runs again at each value,
    /// the capture is read.
    ///
    /// # Errors
    /// As [`run`](Sweep::run); [`analysis::AnalysisError::InvalidOption`]
    /// naming `outcomes` when they are not one per state and value.
    pub fn merge(
        &self,
        values: &[f64],
        outcomes: Vec<Vec<BasinOutcome<4>>>,
        ctl: &Control<'_>,
    ) -> Result<GlobalContinuation<4>, FigureError> {
        if outcomes.len() != values.len() {
            return Err(analysis::AnalysisError::invalid(
                "outcomes",
                format!("{} lists for {} values", outcomes.len(), values.len()),
                "one list of outcomes per value",
            )
            .into());
        }
        let opts = crate::settings::basin_options(self.variant);
        let mut bad: Option<FigureError> = None;
        let mut each = outcomes.into_iter();
        let r = global_continuation(values, &MatchOptions::default(), ctl, |v, seeds| {
            let sys = self.system(v).map_err(|e| hold(&mut bad, e))?;
            let o = each.next().unwrap_or_default();
            finish_basin_stability(&sys, &self.states, seeds, &opts, o, ctl)
        });
        settle(r, bad)
    }
}

/// Keep a figure error raised inside an analysis callback, handing the
/// analysis a placeholder that stops it.
fn hold(slot: &mut Option<FigureError>, e: FigureError) -> analysis::AnalysisError {
    let text = e.to_string();
    *slot = Some(e);
    analysis::AnalysisError::invalid("value", text, "a valid parameter value")
}

/// The held error if there is one, else the analysis result.
fn settle<T>(
    r: Result<T, analysis::AnalysisError>,
    held: Option<FigureError>,
) -> Result<T, FigureError> {
    match (r, held) {
        (Err(_), Some(e)) => Err(e),
        (r, _) => Ok(r?),
    }
}

/// Compute `variant`'s continuations and its attractors' lives (polling
/// `ctl`, calling `tick` once per value and set).
///
/// # Errors
/// Cancellation and analysis errors.
pub fn compute_with(
    inputs: &Inputs,
    variant: Variant,
    s: &Settings,
    ctl: &Control<'_>,
    tick: &dyn Fn(),
) -> Result<Continued, FigureError> {
    let full = continue_in_f(inputs, variant, s, Sampled::Box4, ctl, tick)?;
    let slice = continue_in_f(inputs, variant, s, Sampled::Slice, ctl, tick)?;
    ctl.check()?;
    Ok(Continued {
        variant,
        settings: *s,
        f: amplitudes(s),
        lives: lives(inputs, variant, &full)?,
        full,
        slice,
    })
}

/// A certified class in words, with its certificate's number: `period 1
/// (max |μ| = 0.97)`, `chaotic (λ1 = 0.15 ± 0.01)`.
pub fn class_text(c: &CertifiedClass) -> String {
    match c {
        CertifiedClass::Periodic(p) => {
            format!(
                "period {} (max |μ| = {})",
                p.period,
                crate::text::num(p.max_mu, 2)
            )
        }
        CertifiedClass::Chaotic(x) => {
            format!(
                "chaotic (λ1 = {})",
                crate::text::value_pm(x.lambda1, x.sigma)
            )
        }
        CertifiedClass::QuasiPeriodic(_) => "quasi-periodic".to_string(),
        CertifiedClass::Escaped { .. } => "escapes when followed".to_string(),
        CertifiedClass::Undecided(_) => {
            format!("undecided ({})", c.undecided_because().unwrap_or_default())
        }
    }
}
