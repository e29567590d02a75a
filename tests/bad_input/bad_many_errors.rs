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

#[test]
fn three_typos_and_a_broken_rule_are_all_reported_at_once() {
    // serde stops at the first unknown key; the loader drops it and reads on
    let t = replace(&paper_text(), "walls = true", "walls = true\nwals = true");
    let t = replace(&t, "[simulation]\n", "[simulation]\nsubstep = 4\n");
    let t = replace(&t, "[load]\n", "[load]\ncolour = \"red\"\n");
    let t = replace(&t, "mass = 0.10 ", "mass = -0.10");
    let err = assert_rejected(
        "bad_typos",
        &t,
        line_of(&t, "wals = true"),
        &["unknown field `wals`"],
    );
    for (needle, pat) in [
        ("unknown field `substep`", "substep = 4"),
        ("unknown field `colour`", "colour = \"red\""),
        ("load.mass: must be > 0 (got -0.1)", "mass = -0.10"),
    ] {
        assert!(err.contains(needle), "`{needle}` missing:\n{err}");
        let loc = format!("bad_typos.toml:{}:", line_of(&t, pat));
        assert!(err.contains(&loc), "`{loc}` missing:\n{err}");
    }
    assert!(err.contains("4 problem(s)"), "{err}");
}

#[test]
fn a_set_error_names_the_override_not_a_line_of_the_file() {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
    let (code, _, err) = flotilla(&[
        "check",
        world,
        "--set",
        "vehicles.0.mass=-0.05",
        "--set",
        "tank.extra=1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(
            "paper_tank.toml (--set vehicles.0.mass=-0.05): vehicles[0].mass: must be > 0"
        ),
        "{err}"
    );
    assert!(
        err.contains("paper_tank.toml (--set tank.extra=1): tank.extra: unknown field `extra`"),
        "{err}"
    );
    // a number too large for f64 is an overflow, not the string "1e400"
    let (code, _, err) = flotilla(&["check", world, "--set", "load.mass=1e400"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("load.mass: `1e400` is not a TOML number: floating-point number overflowed"),
        "{err}"
    );
}
