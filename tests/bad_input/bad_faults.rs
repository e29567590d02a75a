//! Bad input in the robustness-lab fields: a negative deadband, a fault after the run's end, a
//! fault on a vehicle that does not exist, a blackout without duration, a gust on a missing
//! body and a belief factor ≤ 0 are each reported with field and rule (exit 2, no panic).
use crate::common::*;

fn with(extra: &str) -> String {
    format!("{}\n{extra}", paper_text())
}

#[test]
fn negative_deadband() {
    let t = replace(
        &paper_text(),
        "min = -0.02, max = 0.04, lag = 0.05 }",
        "min = -0.02, max = 0.04, lag = 0.05, deadband = -0.001 }",
    );
    assert_rejected(
        "bad_deadband",
        &t,
        line_of(&t, "deadband = -0.001"),
        &["vehicles[0].thrusters.deadband", "must be ≥ 0"],
    );
}

#[test]
fn fault_after_the_end() {
    let t = with("[[faults]]\nkind = \"cable_break\"\nt = 40.0\nvehicle = 0\n");
    assert_rejected(
        "bad_fault_time",
        &t,
        line_of(&t, "t = 40.0"),
        &["faults[0].t", "must be within the run"],
    );
}

#[test]
fn fault_on_a_missing_vehicle() {
    let t =
        with("[[faults]]\nkind = \"thruster_dead\"\nt = 4.0\nvehicle = 2\nthruster = \"left\"\n");
    assert_rejected(
        "bad_fault_vehicle",
        &t,
        line_of(&t, "vehicle = 2"),
        &["faults[0].vehicle", "no vehicle 2: the world has 2"],
    );
}

#[test]
fn blackout_without_duration_and_gust_on_a_missing_body() {
    let t = with(
        "[[disturbances.gusts_at]]\nt = 1.0\nbody = 5\nforce = [0.01, 0.0]\nduration = 1.0\n\n\
         [[faults]]\nkind = \"sensor_blackout\"\nt = 4.0\nbody = \"load\"\nduration = 0.0\n",
    );
    let err = assert_rejected(
        "bad_blackout",
        &t,
        line_of(&t, "duration = 0.0"),
        &["faults[0].duration", "must be > 0"],
    );
    assert!(err.contains("disturbances.gusts_at[0].body"), "{err}");
    assert!(err.contains(&format!("bad_blackout.toml:{}:", line_of(&t, "body = 5"))));
}

#[test]
fn non_positive_belief() {
    let t = replace(
        &paper_text(),
        "[controller.params.geometric]",
        "[controller.belief]\nload_mass_factor = 0.0\n\n[controller.params.geometric]",
    );
    assert_rejected(
        "bad_belief",
        &t,
        line_of(&t, "load_mass_factor = 0.0"),
        &["controller.belief.load_mass_factor", "must be > 0"],
    );
}

#[test]
fn a_duration_override_that_ends_the_run_before_a_fault_is_rejected() {
    // cable_break.toml breaks a cable at t = 12 s; a run cut to 10 s (by `--set` or by `run
    // --duration`) must meet the fault-time rule like the file itself, before anything runs
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/cable_break.toml");
    let text = std::fs::read_to_string(world).expect("bundled world");
    let fault_line = line_of(&text, "t = 12.0");
    for args in [
        vec!["check", world, "--set", "simulation.duration=10.0"],
        vec!["run", world, "--duration", "10", "--no-log", "--out"],
    ] {
        let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cut_before_fault");
        let mut args: Vec<String> = args.into_iter().map(String::from).collect();
        if args[0] == "run" {
            args.push(out.display().to_string());
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, stdout, err) = flotilla(&args);
        assert_eq!(code, 2, "{args:?}\nstdout: {stdout}\nstderr: {err}");
        assert!(
            err.contains(&format!("cable_break.toml:{fault_line}:"))
                && err.contains("faults[0].t")
                && err.contains("must be within the run"),
            "{args:?}: {err}"
        );
        assert!(!out.exists(), "nothing may be written for a rejected run");
    }
}
