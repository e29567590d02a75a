//! Bad input: masses, inertias, lengths and sizes must be > 0.
use crate::common::*;

#[test]
fn zero_load_mass() {
    let t = replace(&paper_text(), "mass = 0.10 ", "mass = 0.0 ");
    assert_rejected(
        "bad_zero_mass",
        &t,
        line_of(&t, "mass = 0.0 "),
        &["load.mass", "must be > 0"],
    );
}

#[test]
fn negative_vehicle_inertia() {
    let t = replace_nth(&paper_text(), "inertia = 5.4e-5", "inertia = -5.4e-5", 1);
    assert_rejected(
        "bad_inertia",
        &t,
        line_of(&t, "-5.4e-5"),
        &["vehicles[1].inertia", "must be > 0"],
    );
}

#[test]
fn zero_hull_length() {
    let t = replace(&paper_text(), "length = 0.12,", "length = 0.0,");
    assert_rejected(
        "bad_hull",
        &t,
        line_of(&t, "length = 0.0,"),
        &["vehicles[0].hull.length", "must be > 0"],
    );
}

#[test]
fn zero_tank_size() {
    let t = replace(&paper_text(), "size = [3.0, 3.0]", "size = [0.0, 3.0]");
    assert_rejected(
        "bad_tank",
        &t,
        line_of(&t, "size = [0.0"),
        &["tank.size[0]", "must be > 0"],
    );
}
