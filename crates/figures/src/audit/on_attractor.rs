//! The second reading of a claim: a variant whose run from the stated
//! initial condition escapes at Table 1 is read again from a point of a
//! bounded attractor it has there, so a reader sees which verdicts fail
//! only because of that one initial condition.
//!
//! Only the printed equations have a Table 1 basin map
//! ([`Context::basins`]), so only they get an attractor point: the last
//! section point (t a multiple of the forcing period, so the run from it at
//! t = 0 starts on the attractor) of the map's attractor with the most
//! points among those certified bounded ([`Context::table1_attractors`]).
//! The reading has its own evidence store: every number it reads (the long
//! and classified runs, the spectra and their convergence ladder, the
//! Fig. 6 twins) is computed from that point, for that variant alone.

use model::{InitialState, Inputs, Variant};

use super::context::Context;
use crate::compute::stability;
use crate::error::FigureError;
use crate::evidence::EvidenceStore;

/// Where a claim was read from: the stated initial condition, or a point
/// of the variant's bounded attractor.
const ATTRACTOR_POINT: &str = "the attractor point";

impl<'a> Context<'a> {
    /// Whether `v`'s long run at Table 1 from this context's start (the
    /// stated initial condition, or the attractor point in a reading)
    /// escapes.
    pub fn escapes_at_table1(&self, v: Variant) -> bool {
        self.long_run(v).outcome.escape().is_some()
    }

    /// A point of `v`'s bounded Table 1 attractor, with a description of
    /// the attractor, when `v`'s run from the stated initial condition
    /// escapes; `None` if it does not, if `v` has no basin map (every
    /// variant but the printed one), if no attractor is certified bounded,
    /// or if this context already reads from an attractor.
    ///
    /// # Errors
    /// Those of the basin map and its certification.
    pub fn attractor_start(
        &self,
        v: Variant,
    ) -> Result<Option<(InitialState, String)>, FigureError> {
        if self.start.is_some() || v != Variant::Printed || !self.escapes_at_table1(v) {
            return Ok(None);
        }
        let map = &self.basins()?.table1;
        let classes = self.table1_attractors()?;
        let with_sample = map.attractors.iter().filter(|a| !a.sample.is_empty());
        let best = with_sample
            .zip(classes)
            .filter(|(_, c)| bounded_certified(c))
            .map(|(a, c)| {
                let n = map
                    .points
                    .iter()
                    .filter(|p| p.label().attractor() == Some(a.id))
                    .count();
                (n, a, c)
            })
            .max_by_key(|(n, a, _)| (*n, std::cmp::Reverse(a.id)));
        Ok(best.map(|(_, a, c)| {
            let x = *a.sample.last().expect("non-empty sample");
            (
                InitialState {
                    theta0: x[0],
                    q0: x[1],
                    phi0: x[2],
                    psi0: x[3],
                },
                format!(
                    "{ATTRACTOR_POINT} (θ, q, φ, ψ) = ({}) of the bounded attractor #{} at Table 1, {}",
                    x.map(|c| crate::text::sig(c, 4)).join(", "),
                    a.id,
                    stability::class_text(c)
                ),
            )
        }))
    }

    /// A context that judges `v` alone from [`Context::attractor_start`],
    /// with `store` as its (empty) evidence store; `None` where there is
    /// no attractor point.
    ///
    /// # Errors
    /// As [`Context::attractor_start`].
    pub fn on_attractor<'b>(
        &'b self,
        v: Variant,
        store: &'b EvidenceStore,
    ) -> Result<Option<Context<'b>>, FigureError> {
        let Some((initial, text)) = self.attractor_start(v)? else {
            return Ok(None);
        };
        let mut c = Context::new(
            Inputs {
                params: self.params,
                initial,
            },
            self.ledger,
            self.quality,
            self.progress,
            self.cancel,
            store,
        );
        c.judged = vec![v];
        c.start = Some(text);
        Ok(Some(c))
    }

    /// Whether this context reads from an attractor point, and its
    /// description.
    pub fn start_description(&self) -> Option<&str> {
        self.start.as_deref()
    }

    /// What the runs of this context start from, as a reason names it:
    /// "the stated initial condition", or on an attractor "the attractor
    /// point" (described once, at the head of the reason, by
    /// `reworded`).
    pub fn start_name(&self) -> &'static str {
        if self.start.is_some() {
            ATTRACTOR_POINT
        } else {
            "the stated initial condition"
        }
    }

    /// The start of Figure 6's twin runs: the ledger's Fig. 6 condition,
    /// or the attractor point in a reading on the attractor.
    ///
    /// # Errors
    /// [`FigureError::Ledger`] if the Fig. 6 condition is missing.
    pub fn fig6_start(&self) -> Result<[f64; 4], FigureError> {
        if self.start.is_some() {
            return Ok(self.initial.to_array());
        }
        Ok(self.ledger.vector::<4>("ic.fig6_vs_stated")?.0)
    }
}

/// Whether `c` is a bounded attractor with its certificate: periodic,
/// chaotic or quasi-periodic (not escaped, not undecided).
pub(super) fn bounded_certified(c: &analysis::CertifiedClass) -> bool {
    matches!(
        c,
        analysis::CertifiedClass::Periodic(_)
            | analysis::CertifiedClass::Chaotic(_)
            | analysis::CertifiedClass::QuasiPeriodic(_)
    )
}

/// A finding of the reading `r` on an attractor with the reason saying
/// first where its start is (the evaluators name it by
/// [`Context::start_name`]).
pub(super) fn reworded(r: &Context<'_>, mut f: super::Finding) -> super::Finding {
    if let Some(d) = r.start_description() {
        f.reason = format!("from {d}: {}", f.reason);
    }
    f
}
