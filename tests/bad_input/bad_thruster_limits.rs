//! Bad input: a thruster's max below its min.
use crate::common::*;

#[test]
fn max_below_min() {
    let t = replace(
        &paper_text(),
        "min = -0.02, max = 0.04",
        "min = 0.05, max = 0.04",
    );
    assert_rejected(
        "bad_thruster",
        &t,
        line_of(&t, "min = 0.05"),
        &["vehicles[0].thrusters.max", "max must be ≥ min"],
    );
}
