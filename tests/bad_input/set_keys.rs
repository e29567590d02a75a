//! `--set` takes the keys a suite family takes, through the world loader every shell calls:
//! `vehicles.*.<field>` sets the field on every vehicle (`run --set` refused it: "`vehicles` has
//! no element `*`"), `team.size=N` makes N copies of the first vehicle on the default fan
//! (refused as an unknown field `team`), and each applies in order with the others. A team size
//! that is not a whole number from 1 to 128 is refused before any vehicle is built, and a rule a
//! starred key breaks names the override as written.

use std::path::Path;

use crate::common::*;
use flotilla::control::default_cable_angles;
use flotilla::world::{load_world, VehicleStart, MAX_TEAM};

const PAPER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");

fn load(set: &[&str]) -> Result<flotilla::world::World, flotilla::world::WorldError> {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    load_world(Path::new(PAPER), &set)
}

#[test]
fn run_set_takes_a_starred_key_on_every_vehicle() {
    let w = load(&["vehicles.*.cable.vehicle_attach=[0.0, 0.0]"]).unwrap();
    assert_eq!(w.vehicles.len(), 2);
    assert!(w
        .vehicles
        .iter()
        .all(|v| v.cable.vehicle_attach == [0.0, 0.0]));
    // the command line the same: a 0.3 s run with every vehicle's mass set
    let (code, out, err) = flotilla(&[
        "run",
        PAPER,
        "--no-log",
        "--duration",
        "0.3",
        "--out",
        concat!(env!("CARGO_TARGET_TMPDIR"), "/set_keys_run"),
        "--set",
        "simulation.settle_time=0.1",
        "--set",
        "vehicles.*.mass=0.05",
    ]);
    assert_eq!(code, 0, "{out}{err}");
}

#[test]
fn run_set_takes_a_team_size_on_the_default_fan_in_order() {
    // the starred key after the team reaches all five copies; the index key one of them
    let w = load(&[
        "team.size=5",
        "vehicles.*.mass=0.05",
        "vehicles.4.cable.length=0.4",
    ])
    .unwrap();
    assert_eq!(w.vehicles.len(), 5);
    for (i, (v, a)) in w.vehicles.iter().zip(default_cable_angles(5)).enumerate() {
        assert_eq!(v.mass, 0.05);
        assert_eq!(v.cable.length, if i == 4 { 0.4 } else { 0.30 });
        assert_eq!(
            v.cable.vehicle_attach,
            [-0.06, 0.0],
            "the first vehicle's hitch"
        );
        assert_eq!(
            v.start,
            VehicleStart::Cable {
                angle: a,
                heading: a,
                slack: 0.0
            }
        );
    }
    // a starred key before the team is overwritten by the copies of the first vehicle
    let w = load(&["vehicles.1.mass=0.07", "team.size=3"]).unwrap();
    assert!(w.vehicles.iter().all(|v| v.mass == 0.045));
    let (code, out, err) = flotilla(&["check", PAPER, "--set", "team.size=4"]);
    assert_eq!(code, 0, "{out}{err}");
}

#[test]
fn a_team_size_outside_one_to_the_cap_is_refused_before_any_vehicle_is_built() {
    for bad in [
        "0",
        "129",
        "1e9",
        "-3",
        "2.5",
        "four",
        "18446744073709551616",
    ] {
        let o = format!("team.size={bad}");
        let e = load(&[&o]).unwrap_err();
        let msg = format!("{e:?}");
        assert!(
            msg.contains("whole number from 1 to 128") && msg.contains("team.size"),
            "{bad}: {msg}"
        );
        let (code, _, err) = flotilla(&["check", PAPER, "--set", &o]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(err.contains("whole number from 1 to 128"), "{bad}: {err}");
    }
    assert_eq!(MAX_TEAM, 128);
    assert!(load(&["team.size=128"]).is_ok());
}

#[test]
fn a_rule_a_starred_key_breaks_names_the_override_as_written() {
    let (code, _, err) = flotilla(&["check", PAPER, "--set", "vehicles.*.mass=-1.0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("(--set vehicles.*.mass=-1.0)"), "{err}");
    assert!(err.contains("vehicles[1].mass"), "{err}");
    // and one the team's copies break (a hull too wide for the fan: they overlap), the team
    let (code, _, err) = flotilla(&[
        "check",
        PAPER,
        "--set",
        "team.size=8",
        "--set",
        "vehicles.*.hull.width=0.3",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("(--set team.size=8): vehicles[1].start"),
        "{err}"
    );
    assert!(err.contains("overlap"), "{err}");
}
