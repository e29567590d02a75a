//! Input that used to pass silently is rejected with its field and rule (exit 2): fixed-size
//! arrays with extra elements (`tank.size = [3, 3, 3]` was read as `[3, 3]`), a `--set` whose
//! value holds a newline (everything after it was dropped), a world name that is no safe
//! directory name (it becomes `runs/<name>-…`: `../..`, `/abs`, NUL escaped or broke it), and
//! a world the ideal plant would misrepresent (a varying current, elastic cables: it ignored them), and
//! a world without vehicles (`vehicles = []` ran to `completed`, "tracking" a load at rest).

use crate::common::*;

#[test]
fn an_array_with_extra_elements_is_rejected_not_truncated() {
    let t = replace(&paper_text(), "size = [3.0, 3.0]", "size = [3.0, 3.0, 3.0]");
    assert_rejected(
        "bad_array_length",
        &t,
        line_of(&t, "size = [3.0, 3.0, 3.0]"),
        &[
            "tank.size",
            "invalid length 3, expected an array of length 2",
        ],
    );
    let t = replace(
        &paper_text(),
        "tow_point = [0.05, 0.0]",
        "tow_point = [0.05, 0.0, 7.0]",
    );
    assert_rejected(
        "bad_tow_point_length",
        &t,
        line_of(&t, "tow_point = [0.05, 0.0, 7.0]"),
        &["load.tow_point", "invalid length 3"],
    );
}

#[test]
fn a_set_value_with_a_newline_is_rejected_not_cut_at_it() {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
    let (code, _, err) = flotilla(&["check", world, "--set", "load.mass=0.3\nload.inertia=-1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("one line without control characters"), "{err}");
}

#[test]
fn a_world_name_that_is_no_safe_directory_name_is_rejected() {
    for (name, shown) in [
        ("../../escape", "\"../../escape\""),
        ("/abs/path", "\"/abs/path\""),
        ("nul\\u0000byte", "\"nul\\0byte\""),
        ("tab\\there", "\"tab\\there\""),
    ] {
        let t = replace(
            &paper_text(),
            "name = \"paper_tank\"",
            &format!("name = \"{name}\""),
        );
        assert_rejected(
            "bad_name",
            &t,
            line_of(&t, "name = \""),
            &["name", "names the run directory", shown],
        );
    }
}

#[test]
fn the_ideal_plant_refuses_a_varying_current_elastic_cables_and_a_lateral_hitch_it_would_ignore() {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
    let out = concat!(env!("CARGO_TARGET_TMPDIR"), "/ideal_refuses");
    for (set, needle) in [
        (
            "water.current={kind=\"gauss_markov\",mean=[0.01,0.0],sigma=0.005,tau=10.0}",
            "only a uniform, constant current",
        ),
        (
            "vehicles.1.cable.model={kind=\"elastic\",stiffness=50.0,damping=0.1}",
            "vehicles[1].cable is elastic",
        ),
        (
            "vehicles.0.cable.vehicle_attach=[-0.06,0.01]",
            "the hitch must lie on the vehicle's axis (vehicles[0].cable.vehicle_attach[1] = 0.01)",
        ),
    ] {
        // formation_pd takes a lateral hitch (geometric's hitch model refuses one at check)
        let (code, _, err) = flotilla(&[
            "run",
            world,
            "--plant",
            "ideal",
            "--controller",
            "formation_pd",
            "--no-log",
            "--out",
            out,
            "--set",
            set,
        ]);
        assert_eq!(code, 2, "{set}: {err}");
        assert!(
            err.contains("the ideal plant cannot represent this world") && err.contains(needle),
            "{err}"
        );
    }
}

#[test]
fn a_world_without_vehicles_is_rejected_not_run_to_completed() {
    let t = paper_text();
    let (a, b) = (
        t.find("[[vehicles]]").unwrap(),
        t.find("[reference]").unwrap(),
    );
    let t = replace(
        &format!("{}{}", &t[..a], &t[b..]),
        "[tank]",
        "vehicles = []\n\n[tank]",
    );
    assert_rejected(
        "bad_no_vehicles",
        &t,
        line_of(&t, "vehicles = []"),
        &["vehicles", "at least one vehicle"],
    );
}
