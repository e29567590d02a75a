//! Bad input: the control period must be a whole multiple of dt.
use crate::common::*;

#[test]
fn control_rate_not_a_divisor() {
    let t = replace(&paper_text(), "control_rate = 60.0", "control_rate = 70.0");
    assert_rejected(
        "bad_control",
        &t,
        line_of(&t, "control_rate = 70.0"),
        &["simulation.control_rate", "whole multiple of dt"],
    );
}

#[test]
fn control_faster_than_physics() {
    let t = replace(&paper_text(), "control_rate = 60.0", "control_rate = 480.0");
    assert_rejected(
        "bad_control_fast",
        &t,
        line_of(&t, "control_rate = 480.0"),
        &["simulation.control_rate", "whole multiple of dt"],
    );
}
