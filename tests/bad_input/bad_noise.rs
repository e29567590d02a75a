//! Bad input: a negative noise standard deviation.
use crate::common::*;

#[test]
fn negative_position_noise() {
    let t = paper_text() + "\n[sensors]\nposition_noise = -0.01\n";
    assert_rejected(
        "bad_noise",
        &t,
        line_of(&t, "position_noise = -0.01"),
        &["sensors.position_noise", "standard deviation must be ≥ 0"],
    );
}
