//! Bad input: drag coefficients are damping magnitudes and must not be negative.
use crate::common::*;

#[test]
fn negative_sway_drag() {
    let t = replace(&paper_text(), "yv = 0.4, yvv = 2.0", "yv = -0.4, yvv = 2.0");
    assert_rejected(
        "bad_drag",
        &t,
        line_of(&t, "yv = -0.4"),
        &["vehicles[0].drag.yv", "must be ≥ 0"],
    );
}
