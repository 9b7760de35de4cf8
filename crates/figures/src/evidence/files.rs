//! The evidence files of a variant without committed figures:
//! `evidence/<variant>/` with Figure 7's and Figure 8's data in the
//! figures' own CSV formats, and the planes' summary; the same for the
//! audit's second reading of a variant from its attractor point
//! (`evidence/<variant>-on-attractor/`); and the summary of the planes
//! the audit computed with the step halved.

use model::Variant;

use super::EvidenceStore;
use crate::compute::{diagrams, planes, sweeps};
use crate::error::FigureError;
use crate::output::Output;

/// Directory (under the audit's output) of the evidence files.
pub const EVIDENCE_DIR: &str = "evidence";

/// Write the Figure 7 and Figure 8 data of `v` (kept in `store`) as
/// `evidence/<variant>/fig7*.csv` and `evidence/<variant>/fig8.csv` under
/// `out`, in the figures' own CSV formats, and the planes' summary
/// `evidence/<variant>/planes.csv` if planes of `v` were kept; returns the
/// files written.
///
/// # Errors
/// [`FigureError::Io`] naming the file; [`FigureError::Audit`] if the store
/// lacks the data.
pub fn write_evidence(
    out: &Output,
    v: Variant,
    store: &EvidenceStore,
) -> Result<Vec<String>, FigureError> {
    write_evidence_in(out, v.name(), v, store)
}

/// The directory name of the evidence of `v`'s second reading, from a
/// point of its bounded Table 1 attractor: `<variant>-on-attractor`.
pub fn on_attractor_dir(v: Variant) -> String {
    format!("{}-on-attractor", v.name())
}

/// As [`write_evidence`], into `evidence/<name>/`: e.g. the data of `v`'s
/// second reading (kept in [`EvidenceStore::on_attractor_of`]) into
/// [`on_attractor_dir`].
///
/// # Errors
/// As [`write_evidence`].
pub fn write_evidence_in(
    out: &Output,
    name: &str,
    v: Variant,
    store: &EvidenceStore,
) -> Result<Vec<String>, FigureError> {
    let missing = |what: &str| FigureError::Audit {
        what: what.into(),
        message: format!("no data kept for `{}`", v.name()),
    };
    let dir = format!("{EVIDENCE_DIR}/{name}");
    let mut files = Vec::new();
    let fig7 = store
        .sweeps
        .of(v)
        .get()
        .ok_or_else(|| missing("Figure 7 evidence"))?;
    for (name, text) in sweeps::panel_csvs(fig7) {
        files.push(out.write(&format!("{dir}/{name}"), text.as_bytes())?);
    }
    let panels = store
        .diagrams
        .of(v)
        .get()
        .ok_or_else(|| missing("Figure 8 evidence"))?;
    files.push(out.write(
        &format!("{dir}/fig8.csv"),
        diagrams::summary_csv(panels).as_bytes(),
    )?);
    // the planes' summary, where the audit computed them
    if let Some(kept) = store.planes.of(v).get() {
        files.push(out.write(
            &format!("{dir}/planes.csv"),
            planes::summary_csv(kept).as_bytes(),
        )?);
    }
    Ok(files)
}

impl EvidenceStore {
    /// `planes_half_step.csv`: the summary of every plane computed with the
    /// step bound halved on its subgrid (the columns of
    /// [`planes::summary_csv`] after a `variant` column), and
    /// `same_class_at_h`: how many of those points have the class of the
    /// same point of the reported plane (empty if that plane was not
    /// computed); or `None` if no plane was computed at half the step.
    pub fn planes_half_step_csv(&self) -> Option<String> {
        let stride = crate::settings::planes::RUNG_STRIDE;
        let mut out = String::new();
        for v in Variant::ALL {
            if let Some(data) = self.planes_half_step.of(v).get() {
                let text = planes::summary_csv(data);
                let mut lines = text.lines();
                let head = lines.next().unwrap_or_default();
                if out.is_empty() {
                    out = format!("variant,{head},same_class_at_h\n");
                }
                let reported = self.planes.of(v).get();
                for (l, sub) in lines.zip(data) {
                    let same = reported
                        .and_then(|r| r.iter().find(|r| r.spec.id == sub.spec.id))
                        .map_or(String::new(), |r| {
                            planes::same_class(r, sub, stride).to_string()
                        });
                    out += &format!("{},{l},{same}\n", v.name());
                }
            }
        }
        (!out.is_empty()).then_some(out)
    }
}
