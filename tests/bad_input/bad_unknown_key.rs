//! Bad input: a misspelt key (unknown field) is an error naming the key, file and line.
use crate::common::*;

#[test]
fn typo_in_top_level_key() {
    let t = replace(&paper_text(), "inertia = 1.0e-4", "inertai = 1.0e-4");
    let line = line_of(&t, "inertai");
    assert_rejected("bad_unknown_key", &t, line, &["unknown field `inertai`"]);
}

#[test]
fn typo_inside_inline_table() {
    let t = replace(&paper_text(), "xu = 0.03", "xx = 0.03");
    let line = line_of(&t, "xx = 0.03");
    assert_rejected("bad_unknown_key_inline", &t, line, &["unknown field `xx`"]);
}

#[test]
fn unknown_controller_parameter() {
    let t = replace(&paper_text(), "omega_n = 1.2", "omega = 0.8");
    let line = line_of(&t, "[controller.params.formation_pd]");
    assert_rejected(
        "bad_unknown_param",
        &t,
        line,
        &["unknown field `omega`", "controller.params.formation_pd"],
    );
}
