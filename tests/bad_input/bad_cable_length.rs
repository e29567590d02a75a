//! Bad input: a cable length must be > 0.
use crate::common::*;

#[test]
fn zero_cable_length() {
    let t = replace(&paper_text(), "length = 0.30,", "length = 0.0,");
    assert_rejected(
        "bad_cable",
        &t,
        line_of(&t, "length = 0.0,"),
        &["vehicles[0].cable.length", "must be > 0"],
    );
}

#[test]
fn negative_cable_length() {
    let t = replace_nth(&paper_text(), "length = 0.30,", "length = -0.3,", 1);
    assert_rejected(
        "bad_cable_neg",
        &t,
        line_of(&t, "length = -0.3,"),
        &["vehicles[1].cable.length", "must be > 0"],
    );
}
