//! Bad input: hulls that overlap at t = 0.
use crate::common::*;

#[test]
fn two_vehicles_on_top_of_each_other() {
    let t = replace_nth(
        &paper_text(),
        "angle = -0.5236, heading = -0.5236",
        "angle = 0.55, heading = 0.5236",
        0,
    );
    let line = line_of(&t, "angle = 0.55");
    assert_rejected(
        "bad_overlap",
        &t,
        line,
        &["vehicles[1].start", "overlap at t = 0"],
    );
}
