//! What the second attack campaign found accepted with exit 0, each now refused (exit 2, field
//! and rule) or honoured, every test named after its symptom: `--set vehicles.0=5` deleted a
//! vehicle; a run shorter than a control tick "completed" having done nothing; a reference
//! leaving the tank or moving at 10^6 m/s was run; monitor bounds of 1e308 switched the
//! monitors off unsaid; sweep parameters on the seed or the controller were silently replaced;
//! success bounds no run can meet were accepted; `compare` ran a controller listed twice twice;
//! `bench` with few steps dumped a Rust debug structure.

use std::path::PathBuf;

use crate::common::*;

const WORLD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");

fn check(set: &[&str]) -> (i32, String) {
    let mut args = vec!["check", WORLD];
    for s in set {
        args.extend(["--set", s]);
    }
    let (code, out, err) = flotilla(&args);
    // miette wraps long lines (`│` at their start): one line of words to search
    let text = format!("{out}{err}");
    let words: Vec<&str> = text.split_whitespace().filter(|w| *w != "│").collect();
    (code, words.join(" "))
}

#[test]
fn set_vehicles_0_to_a_value_no_longer_deletes_the_vehicle() {
    for v in ["5", "\"x\"", "[1,2]", "{}", "{mass=0.05}"] {
        let (code, msg) = check(&[&format!("vehicles.0={v}")]);
        assert_eq!(code, 2, "vehicles.0={v}: {msg}");
        assert!(
            msg.contains("names a whole `[[vehicles]]` element"),
            "vehicles.0={v}: {msg}"
        );
    }
    // a field of it, and the whole array as a value, are still what they say
    assert_eq!(check(&["vehicles.0.mass=0.05"]).0, 0);
    let (code, msg) = check(&["vehicles=[]"]);
    assert_eq!(code, 2, "{msg}");
    assert!(msg.contains("vehicles"), "{msg}");
}

#[test]
fn a_run_shorter_than_one_control_tick_is_refused_not_completed() {
    let (code, msg) = check(&["simulation.duration=0.001", "simulation.settle_time=0"]);
    assert_eq!(code, 2, "{msg}");
    assert!(
        msg.contains("simulation.duration") && msg.contains("at least one control period"),
        "{msg}"
    );
}

#[test]
fn a_reference_leaving_the_tank_or_outrunning_every_vehicle_is_refused() {
    let (code, msg) = check(&[
        "reference={kind=\"line\",start=[0.0,0.0],heading=0.0,speed=0.5}",
        "simulation.duration=20",
    ]);
    assert_eq!(code, 2, "{msg}");
    assert!(msg.contains("the reference leaves the tank"), "{msg}");
    let (code, msg) =
        check(&["reference={kind=\"lemniscate\",center=[0.0,0.0],half_width=0.5,period=1e-9}"]);
    assert_eq!(code, 2, "{msg}");
    assert!(
        msg.contains("faster than any vehicle can go") && msg.contains("tops out at"),
        "{msg}"
    );
    // the paper's own reference is within both
    assert_eq!(check(&[]).0, 0);
}

#[test]
fn a_monitor_bound_of_1e308_is_refused_and_off_switches_it_off() {
    for (k, v) in [
        ("max_speed", "1e308"),
        ("max_stretch", "1e3"),
        ("tank_margin", "1e9"),
    ] {
        let (code, msg) = check(&[&format!("monitors.{k}={v}")]);
        assert_eq!(code, 2, "{k}: {msg}");
        assert!(
            msg.contains(&format!("monitors.{k}")) && msg.contains(&format!("off = [\"{k}\"]")),
            "{k}: {msg}"
        );
    }
    assert_eq!(check(&["monitors.off=[\"max_speed\"]"]).0, 0);
    let (code, msg) = check(&["monitors.off=[\"max_speed\",\"max_speed\"]"]);
    assert_eq!(code, 2, "{msg}");
    let (code, msg) = check(&["monitors.off=[\"speed\"]"]);
    assert_eq!(code, 2, "{msg}");
    assert!(msg.contains("unknown variant"), "{msg}");
}

fn spec(name: &str, body: &str) -> (i32, String) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("second_campaign");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(
        &p,
        format!("world = \"{WORLD}\"\ncontrollers = [\"geometric\"]\n{body}"),
    )
    .unwrap();
    let out = dir.join(format!("{name}-out"));
    let (code, _, err) = flotilla(&["sweep", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(
        !out.join("results.csv").exists(),
        "{name}: no run may start"
    );
    (code, err)
}

#[test]
fn a_sweep_parameter_on_the_seed_or_the_controller_is_refused_not_replaced() {
    let (code, err) = spec(
        "seed_param",
        "[[param]]\nname = \"s\"\nkey = \"simulation.seed\"\nvalues = [1, 2]\n",
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("seed_param.toml:3:1: param[0] (`s`)") && err.contains("use `seeds`"),
        "{err}"
    );
    let (code, err) = spec(
        "kind_param",
        "[[param]]\nname = \"c\"\nkey = \"controller.kind\"\nvalues = [\"mpc\"]\n",
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("list the controllers in `controllers`"),
        "{err}"
    );
    let (code, err) = spec("seed_set", "set = [\"simulation.seed = 4\"]\n");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("seed_set.toml:3:8: set[0]"), "{err}");
    // a grid axis on a whole vehicle is refused too, not run with one vehicle
    let (code, err) = spec(
        "vehicle_axis",
        "[[param]]\nname = \"v\"\nkey = \"vehicles.1\"\nvalues = [5]\n",
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("names a whole `[[vehicles]]` element"),
        "{err}"
    );
}

#[test]
fn success_bounds_no_run_can_meet_are_refused() {
    let (code, err) = spec(
        "unmeetable",
        "[success]\nsettled_rms_max = -1.0\npeak_tension_max = -5.0\n",
    );
    assert_eq!(code, 2, "{err}");
    for f in ["success.settled_rms_max", "success.peak_tension_max"] {
        assert!(err.contains(f), "`{f}` missing from:\n{err}");
    }
    assert!(err.contains("no run could meet -1"), "{err}");
}

#[test]
fn compare_with_a_controller_listed_twice_is_refused_not_run_twice() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("second_campaign_twice");
    let (code, _, err) = flotilla(&[
        "compare",
        WORLD,
        "--controllers",
        "geometric,geometric",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`geometric` is listed twice"), "{err}");
    assert!(!out.exists(), "no run may start");
}

#[test]
fn bench_with_few_steps_and_no_monte_carlo_runs_instead_of_dumping_a_debug_structure() {
    let (code, out, err) = flotilla(&[
        "bench",
        "--vehicles",
        "2",
        "--steps",
        "500",
        "--mc-runs",
        "0",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(!err.contains("WorldError {"), "{err}");
    assert!(out.contains("fit: needs two or more team sizes"), "{out}");
}
