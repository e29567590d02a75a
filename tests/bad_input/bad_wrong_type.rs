//! Bad input: a value of the wrong type is an error naming the field, the line and the type.
use crate::common::*;

#[test]
fn string_where_number_expected() {
    let t = replace(&paper_text(), "mass = 0.10 ", "mass = \"heavy\" ");
    let line = line_of(&t, "\"heavy\"");
    assert_rejected("bad_wrong_type", &t, line, &["load.mass", "invalid type"]);
}

#[test]
fn negative_integer_for_substeps_is_rejected() {
    let t = replace(&paper_text(), "substeps = 4", "substeps = -4");
    let line = line_of(&t, "substeps = -4");
    assert_rejected("bad_wrong_type_u32", &t, line, &["simulation.substeps"]);
}
