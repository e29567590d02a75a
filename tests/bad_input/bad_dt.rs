//! Bad input: dt ≤ 0, or too large for the stiffest time constant (which one is named).
use crate::common::*;

#[test]
fn zero_dt() {
    let t = replace(&paper_text(), "dt = 0.004166666666666667", "dt = 0.0");
    assert_rejected(
        "bad_dt_zero",
        &t,
        line_of(&t, "dt = 0.0"),
        &["simulation.dt", "must be > 0"],
    );
}

#[test]
fn dt_too_large_names_the_time_constant() {
    let t = replace(&paper_text(), "dt = 0.004166666666666667", "dt = 0.02");
    let t = replace(&t, "control_rate = 60.0", "control_rate = 50.0");
    let t = replace(&t, "log_rate = 20.0", "log_rate = 10.0");
    assert_rejected(
        "bad_dt_large",
        &t,
        line_of(&t, "dt = 0.02"),
        &[
            "simulation.dt",
            "too large for the stiffest time constant",
            "vehicles[0] sway drag",
        ],
    );
}
