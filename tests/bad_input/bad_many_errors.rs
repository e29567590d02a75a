//! Bad input: every semantic problem of a file is reported at once, not just the first, and
//! `--set` overrides get the same checks as the file.
use crate::common::*;

#[test]
fn three_problems_reported_together() {
    let t = replace(&paper_text(), "mass = 0.10 ", "mass = -1.0 ");
    let t = replace(&t, "min = -0.02, max = 0.04", "min = 0.05, max = 0.04");
    let t = t + "\n[sensors]\ndropout = 2.0\n";
    let err = assert_rejected(
        "bad_many",
        &t,
        line_of(&t, "mass = -1.0"),
        &["load.mass", "vehicles[0].thrusters.max", "sensors.dropout"],
    );
    assert!(
        err.contains(&format!("bad_many.toml:{}:", line_of(&t, "min = 0.05"))),
        "{err}"
    );
    assert!(
        err.contains(&format!("bad_many.toml:{}:", line_of(&t, "dropout = 2.0"))),
        "{err}"
    );
}

#[test]
fn set_override_is_validated_like_the_file() {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
    let (code, _, err) = flotilla(&["check", world, "--set", "vehicles.0.mass=-0.05"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("vehicles[0].mass") && err.contains("must be > 0"),
        "{err}"
    );
    let (code, out, err) = flotilla(&["check", world, "--set", "load.mass=0.3"]);
    assert_eq!(code, 0, "{out}{err}");
    let (code, _, err) = flotilla(&["check", world, "--set", "load.mas=0.3"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown field `mas`"), "{err}");
    let (code, _, err) = flotilla(&["check", world, "--set", "vehicles.7.mass=1"]);
    assert_eq!(code, 2);
    assert!(err.contains("vehicles.7.mass"), "{err}");
}
