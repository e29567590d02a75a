//! Bad input: a TOML syntax error is reported with file, line and rule, exit code 2, no panic.
use crate::common::*;

#[test]
fn unterminated_string_names_file_and_line() {
    let t = replace(
        &paper_text(),
        "name = \"paper_tank\"",
        "name = \"paper_tank",
    );
    let line = line_of(&t, "name = \"paper_tank");
    assert_rejected("bad_syntax", &t, line, &["TOML syntax error"]);
}

#[test]
fn missing_value_names_file_and_line() {
    let t = replace(&paper_text(), "mass = 0.10 ", "mass = ");
    let line = line_of(&t, "mass = ");
    assert_rejected("bad_syntax_value", &t, line, &["TOML syntax error"]);
}
