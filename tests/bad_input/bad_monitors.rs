//! Bad input: the `[monitors]` bounds must be > 0 (a zero or negative bound would end every run
//! at its first step), and the section is as strict as every other.
use crate::common::*;

#[test]
fn non_positive_monitor_bound() {
    let t = format!(
        "{}\n[monitors]\nmax_stretch = 0.05\nmax_speed = -1.0\n",
        paper_text()
    );
    assert_rejected(
        "bad_monitor_speed",
        &t,
        line_of(&t, "max_speed = -1.0"),
        &[
            "monitors.max_speed",
            "a monitor bound must be > 0 and finite",
        ],
    );
}

#[test]
fn unknown_monitor_key() {
    let t = format!("{}\n[monitors]\nmax_sped = 10.0\n", paper_text());
    assert_rejected(
        "bad_monitor_key",
        &t,
        line_of(&t, "max_sped"),
        &["max_sped"],
    );
}
