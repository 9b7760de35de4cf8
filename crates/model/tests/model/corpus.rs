//! A corpus of malformed parameter files (`tests/corpus/params`): each must
//! be rejected with a message containing its expected fragment (the
//! corpus format: [`corpus::assert_rejected`]).

use std::path::Path;

#[test]
fn every_malformed_parameter_file_is_rejected_with_its_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/params");
    corpus::assert_rejected(&dir, 30, model::Inputs::from_json);
}
