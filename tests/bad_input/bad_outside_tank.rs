//! Bad input: a body that starts outside the tank.
use crate::common::*;

#[test]
fn load_outside_the_tank() {
    let t = replace(
        &paper_text(),
        "start = { frame = \"reference\", lateral = 0.05, heading = 0.2618 }",
        "start = { frame = \"world\", x = 1.48, y = 0.0, heading = 0.0 }",
    );
    let line = line_of(&t, "x = 1.48");
    assert_rejected("bad_outside", &t, line, &["load.start", "outside the tank"]);
}
