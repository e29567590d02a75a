//! Bad input: a vehicle placed farther from the load than its cable allows.
use crate::common::*;

#[test]
fn vehicle_beyond_its_cable() {
    // put vehicle 0 at an absolute pose 1 m away from the load
    let t = replace(
        &paper_text(),
        "start = { frame = \"cable\", angle = 0.5236, heading = 0.5236 }",
        "start = { frame = \"world\", x = 0.2, y = -0.2, heading = 0.0 }",
    );
    let line = line_of(&t, "x = 0.2, y = -0.2");
    assert_rejected(
        "bad_cable_long",
        &t,
        line,
        &[
            "vehicles[0].start",
            "the cable starts longer than its length",
        ],
    );
}
