//! A corpus of malformed ledgers (`paper/claims.json`): each must be
//! rejected with a message containing its expected fragment
//! (`tests/corpus/ledgers/expected.txt`, checked by [`corpus::assert_rejected`]).

use std::path::Path;

#[test]
fn every_malformed_ledger_is_rejected_with_its_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/ledgers");
    corpus::assert_rejected(&dir, 10, figures::ledger::Ledger::parse);
}
