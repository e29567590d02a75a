//! Bad input: suite files are strict like worlds. An unknown key, a suite without families, an
//! empty axis, an unknown controller, a bad team size, a `*` that is not a vehicle index, two
//! families of one name, a family world that cannot be read, a scenario whose vehicles start
//! outside the tank, a reference that leaves the tank, and more runs than the sweep limit are
//! each exit 2 naming `file.toml:LINE:` and the rule, before any run (no results.csv), never a
//! panic.
use std::path::PathBuf;

use crate::common::{flotilla, line_of};

const HEAD: &str = "controllers = [\"geometric\", \"formation_pd\"]\nseeds = 1\n";

fn family(body: &str) -> String {
    format!(
        "[[family]]\nname = \"a\"\nworld = \"{}/worlds/paper_tank.toml\"\n{body}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Writes `<name>.toml`, runs `flotilla suite` on it and asserts exit 2, `<name>.toml:LINE:`
/// and every needle in the message, and that no run started.
fn assert_suite_rejected(name: &str, text: &str, line: usize, needles: &[&str]) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_suite");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    let out = dir.join(format!("{name}-out"));
    let _ = std::fs::remove_dir_all(&out);
    let (code, stdout, err) =
        flotilla(&["suite", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{name}: {stdout}{err}");
    assert!(!err.contains("panicked"), "{name}: {err}");
    let loc = format!("{name}.toml:{line}:");
    for n in needles.iter().chain(&[loc.as_str()]) {
        assert!(err.contains(n), "{name}: `{n}` missing from:\n{err}");
    }
    assert!(
        !out.join("results.csv").exists(),
        "{name}: no run may start"
    );
}

#[test]
fn unknown_key_in_a_family() {
    let t = format!("{HEAD}{}", family("sett = []\n"));
    assert_suite_rejected(
        "suite_unknown_key",
        &t,
        line_of(&t, "sett"),
        &["unknown field `sett`"],
    );
}

#[test]
fn unknown_top_level_key() {
    let t = format!("{HEAD}repeats = 3\n{}", family(""));
    assert_suite_rejected(
        "suite_unknown_top",
        &t,
        line_of(&t, "repeats"),
        &["unknown field `repeats`"],
    );
}

#[test]
fn suite_without_families() {
    assert_suite_rejected("suite_no_family", HEAD, 1, &["no [[family]]"]);
}

#[test]
fn empty_axis() {
    let t = format!(
        "{HEAD}{}",
        family("[[family.param]]\nname = \"m\"\nkey = \"load.mass\"\nvalues = []\n")
    );
    assert_suite_rejected(
        "suite_empty_axis",
        &t,
        line_of(&t, "[[family.param]]"),
        &["family[0] (`a`).param[0] (`m`)", "values is empty"],
    );
}

#[test]
fn unknown_controller() {
    let t = format!("{}{}", HEAD.replace("formation_pd", "nope"), family(""));
    assert_suite_rejected(
        "suite_unknown_controller",
        &t,
        1,
        &["controllers[1]", "unknown controller `nope`"],
    );
}

#[test]
fn team_size_zero() {
    let t = format!(
        "{HEAD}{}",
        family("[[family.param]]\nname = \"n\"\nkey = \"team.size\"\nvalues = [2, 0]\n")
    );
    assert_suite_rejected(
        "suite_team_zero",
        &t,
        line_of(&t, "[[family.param]]"),
        &["team.size", "whole numbers from 1"],
    );
}

#[test]
fn star_that_is_not_a_vehicle_index() {
    let t = format!(
        "{HEAD}{}",
        family("[[family.param]]\nname = \"m\"\nkey = \"load.*\"\nvalues = [0.1]\n")
    );
    assert_suite_rejected(
        "suite_bad_star",
        &t,
        line_of(&t, "[[family.param]]"),
        &["`*` stands only for the vehicle index"],
    );
}

#[test]
fn scenario_that_starts_outside_the_tank() {
    let t = format!(
        "{HEAD}{}",
        family(
            "[[family.param]]\nname = \"tank\"\nkey = \"tank.size\"\ntemplate = \"[{}, {}]\"\nvalues = [3.0, 0.5]\n"
        )
    );
    assert_suite_rejected(
        "suite_outside_tank",
        &t,
        line_of(&t, "[[family.param]]"),
        &[
            "parameter `tank` = 0.5",
            "cell 1",
            "starts outside the tank",
        ],
    );
}

#[test]
fn reference_that_leaves_the_tank() {
    let t = format!(
        "{HEAD}{}",
        family(
            "set = [\"reference={kind=\\\"circle\\\",center=[0.0,0.0],radius=0.8,speed=0.06}\"]\n\
             [[family.param]]\nname = \"radius\"\nkey = \"reference.radius\"\nvalues = [0.8, 1.3]\n"
        )
    );
    assert_suite_rejected(
        "suite_reference_leaves",
        &t,
        line_of(&t, "[[family.param]]"),
        &[
            "parameter `radius` = 1.3",
            "invalid world",
            "the reference leaves the tank",
        ],
    );
}

#[test]
fn too_many_runs() {
    let t = format!(
        "{}{}",
        HEAD.replace("seeds = 1", "seeds = 1000000"),
        family("")
    );
    assert_suite_rejected(
        "suite_too_many_runs",
        &t,
        line_of(&t, "seeds"),
        &["2000000 runs", "more than the limit"],
    );
}

#[test]
fn two_families_with_one_name() {
    let t = format!("{HEAD}{}{}", family(""), family(""));
    let second = t.match_indices("name = \"a\"").nth(1).unwrap().0;
    let line = t[..second].matches('\n').count() + 1;
    assert_suite_rejected(
        "suite_duplicate_family",
        &t,
        line,
        &["family[1] (`a`)", "already named `a`"],
    );
}

#[test]
fn family_world_that_cannot_be_read() {
    let t = format!("{HEAD}{}", family("")).replace("paper_tank.toml", "no_such_world.toml");
    assert_suite_rejected(
        "suite_missing_world",
        &t,
        line_of(&t, "[[family]]"),
        &["family `a`", "cannot read", "no_such_world.toml"],
    );
}

#[test]
fn a_family_base_world_that_does_not_parse_is_reported_at_its_own_file_and_line() {
    // it was reported at the family alone, with neither the world's path nor its line
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_suite");
    std::fs::create_dir_all(&dir).unwrap();
    let world = dir.join("unparsable_world.toml");
    std::fs::write(&world, "[load]\nmass = = 1\n").unwrap();
    let t = format!(
        "{HEAD}[[family]]\nname = \"a\"\nworld = \"{}\"\n",
        world.display()
    );
    assert_suite_rejected(
        "suite_unparsable_world",
        &t,
        line_of(&t, "[[family]]"),
        &[
            "the base world does not parse",
            &format!("{}:2:8: -: TOML syntax error", world.display()),
        ],
    );
}
