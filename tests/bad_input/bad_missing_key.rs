//! Bad input: a required key that is missing is an error naming the key and its table's line.
use crate::common::*;

#[test]
fn missing_load_mass() {
    let t = replace(&paper_text(), "mass = 0.10 ", "# no mass ");
    let line = line_of(&t, "[load]");
    assert_rejected("bad_missing_key", &t, line, &["missing field `mass`"]);
}

#[test]
fn missing_simulation_dt() {
    let t = replace(&paper_text(), "dt = 0.004166666666666667", "");
    let line = line_of(&t, "[simulation]");
    assert_rejected("bad_missing_dt", &t, line, &["missing field `dt`"]);
}
