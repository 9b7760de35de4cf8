//! The figures' integration tests, one binary (each file in `tests/` would
//! be a binary of its own, compiled and linked separately): one module per
//! subject.

mod audit;
mod branches;
mod ledger_corpus;
mod lyapunov_figures;
mod nan_free;
mod planes;
mod tables;

use figures::ledger::Ledger;

/// The paper's claims ledger as committed.
const CLAIMS: &str = include_str!("../../../../paper/claims.json");

/// [`CLAIMS`] parsed.
fn ledger() -> Ledger {
    Ledger::parse(CLAIMS).expect("ledger parses")
}
