//! How an integration ends: completed, or escaped with a typed description
//! (time, reason, last finite state). The types only; the one place an
//! escape is detected is [`EscapeBound::step`](crate::EscapeBound::step).

/// Why an integration stopped early.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EscapeReason {
    /// `|x|` exceeded the bound; `norm` is the first value seen beyond it.
    NormExceeded {
        /// The first norm beyond the bound.
        norm: f64,
        /// The bound.
        bound: f64,
    },
    /// A component became NaN or infinite.
    NonFinite,
    /// An adaptive integrator needed a step below its minimum: the usual sign
    /// of a finite-time singularity.
    StepUnderflow,
    /// The process-wide [`interrupt_flag`](crate::interrupt_flag) was set:
    /// the run was stopped at this step and its result means nothing.
    Interrupted,
}

impl std::fmt::Display for EscapeReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EscapeReason::NormExceeded { bound, .. } => write!(f, "|x| exceeded {bound}"),
            EscapeReason::NonFinite => write!(f, "state became non-finite"),
            EscapeReason::StepUnderflow => {
                write!(f, "step size underflow (finite-time singularity)")
            }
            EscapeReason::Interrupted => write!(f, "interrupted"),
        }
    }
}

/// A trajectory that left the bounded region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Escape<const N: usize> {
    /// Time at which the escape was detected: the first step (or, for the
    /// adaptive integrator, the located crossing time of the bound) whose
    /// state is out of bounds or non-finite.
    pub t: f64,
    /// Time of `last_state`.
    pub last_t: f64,
    /// The last finite state seen (at `last_t`); for a norm escape this is
    /// the state just beyond the bound.
    pub last_state: [f64; N],
    /// Why.
    pub reason: EscapeReason,
}

/// How an integration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome<const N: usize> {
    /// The requested end time was reached.
    Completed,
    /// The trajectory escaped before the end time.
    Escaped(Escape<N>),
}

impl<const N: usize> Outcome<N> {
    /// True if the end time was reached.
    pub fn is_completed(&self) -> bool {
        matches!(self, Outcome::Completed)
    }

    /// The escape, if any.
    pub fn escape(&self) -> Option<&Escape<N>> {
        match self {
            Outcome::Completed => None,
            Outcome::Escaped(e) => Some(e),
        }
    }
}
