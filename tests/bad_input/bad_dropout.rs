//! Bad input: a dropout probability outside [0, 1].
use crate::common::*;

#[test]
fn dropout_above_one() {
    let t = paper_text() + "\n[sensors]\ndropout = 1.5\n";
    assert_rejected(
        "bad_dropout",
        &t,
        line_of(&t, "dropout = 1.5"),
        &["sensors.dropout", "probability must be in [0, 1]"],
    );
}

#[test]
fn negative_dropout() {
    let t = paper_text() + "\n[sensors]\ndropout = -0.1\n";
    assert_rejected(
        "bad_dropout_neg",
        &t,
        line_of(&t, "dropout = -0.1"),
        &["sensors.dropout", "probability must be in [0, 1]"],
    );
}
