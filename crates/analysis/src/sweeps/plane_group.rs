//! One group of `L` plane points on SIMD lanes: the transient, the
//! alignment of the tangent vectors, the recording window, and the
//! evidence of every lane read from that lane alone.

use crate::base::random::random_orthonormal;
use crate::classify::classified_orbit::ClassifyOptions;
use crate::classify::rule::Evidence;
use crate::integrate::ensemble::lanes::LaneJacobian;
use crate::integrate::ensemble::options::EnsembleOptions;
use crate::integrate::ensemble::state::Ensemble;
use crate::orbits::grid::OrbitGrid;
use crate::orbits::period::detect_period;
use crate::spectrum::statistics::mean_and_error;
use crate::spectrum::zero_one::statistic::zero_one_test;

/// What one lane of a group ran to.
pub(crate) struct LaneRun<const N: usize> {
    /// The evidence over the window.
    pub evidence: Evidence,
    /// The evidence with the window halved.
    pub halved: Evidence,
    /// The section points over the window.
    pub section: Vec<[f64; N]>,
    /// The end state (the start state if the lane escaped).
    pub end: [f64; N],
}

/// One group of `L` lanes on the common grid `g`, lane `l` from
/// `(t0[l], x0[l])`: the evidence (whole window, halved window), section
/// and end state of every lane, each from its own lane only.
pub(crate) fn run_group<LS: LaneJacobian<N, L>, const N: usize, const L: usize>(
    sys: LS,
    g: OrbitGrid,
    t0: [f64; L],
    x0: [[f64; N]; L],
    opts: &ClassifyOptions,
) -> [LaneRun<N>; L] {
    let h = g.h;
    let m = g.steps_per_period.expect("a forced grid");
    let window = g.record_time();
    let eo = EnsembleOptions {
        dt: h,
        escape: opts.orbit.escape,
        renorm_interval: opts.reorth_interval,
    };
    let reorth = eo.renorm_steps();
    let align = ((opts.align / h).round() as u64).min(g.transient_steps);
    // options and inputs were validated: these cannot fail
    let mut e = Ensemble::new(sys, t0, x0, &eo).expect("validated options");
    e.run(g.transient_steps - align);
    let basis = random_orthonormal::<N>(opts.seed);
    let v0: [f64; N] = std::array::from_fn(|i| basis[i][0]);
    let mut et = e
        .with_tangent([v0; L], opts.reorth_interval)
        .expect("validated options");
    et.run(align);
    et.renormalise();
    // a breakdown while aligning counts, as in `classified_orbit`
    let broke_align: [bool; L] = {
        let l1 = et.lambda1();
        std::array::from_fn(|l| align > 0 && et.escape(l).is_none() && l1[l].is_none())
    };
    et.reset_growth();

    let record = g.record_steps;
    let batches = opts.batches as u64;
    // the step of the last renormalisation of each batch (the batch of a
    // renormalisation at step d is ⌊(d − 1) B / record⌋, as in
    // `classified_orbit`)
    let mut ends: Vec<u64> = Vec::with_capacity(opts.batches);
    let mut last_batch = u64::MAX;
    let mut d = reorth.min(record);
    loop {
        let b = ((d - 1) * batches) / record;
        if b == last_batch {
            *ends.last_mut().expect("a batch") = d;
        } else {
            ends.push(d);
            last_batch = b;
        }
        if d == record {
            break;
        }
        d = (d + reorth).min(record);
    }
    let spacing = (m / opts.samples_per_period).max(1);
    let c = opts.zero_one_component;

    let mut sections: [Vec<[f64; N]>; L] = std::array::from_fn(|l| {
        let mut s = Vec::with_capacity((record / m) as usize + 1);
        if let Some(x) = et.lane_state(l) {
            s.push(x);
        }
        s
    });
    let mut samples: [Vec<f64>; L] =
        std::array::from_fn(|_| Vec::with_capacity((record / spacing) as usize + 1));
    let mut means: [Vec<f64>; L] = std::array::from_fn(|_| Vec::with_capacity(opts.batches));
    let (mut prev_log, mut prev_end) = ([0.0; L], 0u64);
    let (mut next_sec, mut next_smp, mut bi) = (m, spacing, 0usize);
    let mut done = 0u64;
    while done < record && et.active() > 0 {
        let next = next_sec.min(next_smp).min(ends[bi]).min(record);
        et.run(next - done);
        done = next;
        if done == record && record % reorth != 0 {
            et.renormalise();
        }
        if done == next_sec {
            for (l, s) in sections.iter_mut().enumerate() {
                if et.escape(l).is_none() {
                    s.push(et.lane_state(l).expect("a lane"));
                }
            }
            next_sec += m;
        }
        if done == next_smp {
            let x = et.states();
            for (l, s) in samples.iter_mut().enumerate() {
                s.push(x[c][l]);
            }
            next_smp += spacing;
        }
        if done == ends[bi] {
            let lg = et.log_growth();
            let n = (done - prev_end) as f64 * h;
            for (l, mb) in means.iter_mut().enumerate() {
                mb.push((lg[l] - prev_log[l]) / n);
            }
            prev_log = lg;
            prev_end = done;
            bi = (bi + 1).min(ends.len() - 1);
        }
    }
    let total = et.log_growth();
    let l1 = et.lambda1();
    let mut sections = sections.map(Some);
    std::array::from_fn(|l| {
        let section = sections[l].take().expect("each lane once");
        let end = et.lane_state(l).unwrap_or(x0[l]);
        if let Some(esc) = et.escape(l) {
            let ev = Evidence {
                window,
                escape_time: Some(esc.t),
                lambda1: None,
                sigma: None,
                k: None,
                return_period: None,
                return_distance: None,
                forced: true,
                stationary: false,
            };
            return LaneRun {
                evidence: ev,
                halved: Evidence {
                    window: window / 2.0,
                    ..ev
                },
                section,
                end,
            };
        }
        let broke = broke_align[l] || l1[l].is_none();
        let (period, return_distance) =
            detect_period(&section, opts.orbit.max_period, opts.orbit.period_tol);
        let k_of = |s: &[f64]| {
            period
                .is_none()
                .then(|| zero_one_test(s, &opts.zero_one).ok().map(|z| z.k))
                .flatten()
        };
        let s = &samples[l];
        let (k, k_half) = (k_of(s), k_of(&s[..s.len() / 2]));
        let b = &means[l];
        let (lambda1, sigma) = if broke {
            (None, None)
        } else {
            (Some(total[l] / window), Some(mean_and_error(b).1))
        };
        let ev = Evidence {
            window,
            escape_time: None,
            lambda1,
            sigma,
            k,
            return_period: period,
            return_distance,
            forced: true,
            stationary: false,
        };
        let half = &b[..(b.len() / 2).max(1)];
        let (hv, hs) = mean_and_error(half);
        let halved = Evidence {
            window: if lambda1.is_some() {
                window * half.len() as f64 / b.len() as f64
            } else {
                window / 2.0
            },
            lambda1: lambda1.map(|_| hv),
            sigma: sigma.map(|_| hs),
            k: k_half,
            ..ev
        };
        LaneRun {
            evidence: ev,
            halved,
            section,
            end,
        }
    })
}
