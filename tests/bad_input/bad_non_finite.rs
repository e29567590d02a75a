//! Bad input: TOML accepts `nan` and `inf`; flotilla rejects them anywhere, naming the field.
use crate::common::*;

#[test]
fn nan_mass() {
    let t = replace(&paper_text(), "mass = 0.10 ", "mass = nan ");
    let line = line_of(&t, "mass = nan");
    assert_rejected("bad_nan", &t, line, &["load.mass", "finite"]);
}

#[test]
fn inf_in_an_array() {
    let t = replace(&paper_text(), "size = [3.0, 3.0]", "size = [3.0, inf]");
    let line = line_of(&t, "inf]");
    assert_rejected("bad_inf_array", &t, line, &["tank.size[1]", "finite"]);
}

#[test]
fn negative_inf_in_inline_table() {
    let t = replace(&paper_text(), "yvv = 1.6", "yvv = -inf");
    let line = line_of(&t, "-inf");
    assert_rejected("bad_inf_inline", &t, line, &["load.drag.yvv", "finite"]);
}

#[test]
fn nan_in_controller_params() {
    let t = replace(&paper_text(), "omega_n = 1.2", "omega_n = nan");
    let line = line_of(&t, "omega_n = nan");
    assert_rejected(
        "bad_nan_param",
        &t,
        line,
        &["controller.params.formation_pd.omega_n", "finite"],
    );
}
