//! What the second attack campaign found accepted with exit 0, each now refused (exit 2, field
//! and rule) or honoured, every test named after its symptom: `--set vehicles.0=5` deleted a
//! vehicle; a run shorter than a control tick "completed" having done nothing; a reference
//! leaving the tank or moving at 10^6 m/s was run; monitor bounds of 1e308 switched the
//! monitors off unsaid; sweep parameters on the seed or the controller were silently replaced;
//! success bounds no run can meet were accepted; `compare` ran a controller listed twice twice;
//! `bench` with few steps dumped a Rust debug structure; a controller parameter of the wrong
//! shape passed `check` and failed every run; a chain's added-mass coefficient had no bound; a
//! log whose time runs backwards replayed, a killed run's without a word; `--out` naming a file
//! said "cannot lock"; a huge suite grid was located at 1:1 and worded for sweeps.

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

#[test]
fn a_cable_angle_list_of_the_wrong_length_is_refused_by_check_not_at_the_first_reset() {
    for c in [
        "geometric",
        "geometric_recovery",
        "mpc",
        "formation_pd",
        "kinematic",
        "tension_allocation",
    ] {
        let (code, msg) = check(&[&format!("controller.params.{c}={{cable_angles=[0.1]}}")]);
        assert_eq!(code, 2, "{c}: {msg}");
        assert!(
            msg.contains(&format!("controller.params.{c}"))
                && msg.contains("cable_angles has 1 entries for 2 vehicles"),
            "{c}: {msg}"
        );
    }
}

#[test]
fn a_chain_added_mass_coefficient_of_1e12_is_refused_not_run_to_speed_exceeded() {
    let chain = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank_chain.toml");
    let (code, out, err) = flotilla(&[
        "check",
        chain,
        "--set",
        "vehicles.0.cable.model.added_mass_n=1e12",
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("added_mass_n must be at most 4"), "{err}");
}

#[test]
fn a_log_whose_time_runs_backwards_is_refused_and_a_killed_run_is_said() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("second_campaign_replay");
    let _ = std::fs::remove_dir_all(&dir);
    let (code, _, err) = flotilla(&[
        "run",
        WORLD,
        "--set",
        "simulation.duration=1.0",
        "--set",
        "simulation.settle_time=0.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    // a killed run: no metrics.json, the log cut at a line end
    std::fs::remove_file(dir.join("metrics.json")).unwrap();
    let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
    let lines: Vec<&str> = log.lines().collect();
    std::fs::write(dir.join("log.csv"), lines[..10].join("\n") + "\n").unwrap();
    let (code, _, err) = flotilla(&["replay", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("no metrics.json, the run did not finish"),
        "{err}"
    );
    // rows 4 and 5 swapped: time goes back at line 5
    let mut swapped: Vec<&str> = lines[..10].to_vec();
    swapped.swap(3, 4);
    std::fs::write(dir.join("log.csv"), swapped.join("\n") + "\n").unwrap();
    let (code, _, err) = flotilla(&["replay", dir.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("line 5: time") && err.contains("does not come after"),
        "{err}"
    );
}

#[test]
fn an_out_that_is_a_file_says_not_a_directory() {
    let file = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("second_campaign_out_file");
    std::fs::write(&file, "x").unwrap();
    let (code, _, err) = flotilla(&["run", WORLD, "--out", file.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a directory"), "{err}");
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/smoke.toml");
    let (code, _, err) = flotilla(&["sweep", spec, "--out", file.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a directory"), "{err}");
    let (code, _, err) = flotilla(&["compare", WORLD, "--out", file.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a directory"), "{err}");
}

#[test]
fn a_huge_suite_grid_is_located_at_its_family_and_worded_for_suites() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("second_campaign");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("huge_suite.toml");
    std::fs::write(
        &p,
        format!(
            "controllers = [\"geometric\"]\n[[family]]\nname = \"a\"\nworld = \"{WORLD}\"\n\
             [[family.param]]\nname = \"m\"\nkey = \"load.mass\"\n\
             linspace = {{ start = 0.1, stop = 0.2, num = 1000 }}\n\
             [[family.param]]\nname = \"i\"\nkey = \"load.inertia\"\n\
             linspace = {{ start = 0.001, stop = 0.002, num = 1000 }}\n"
        ),
    )
    .unwrap();
    let out = dir.join("huge_suite-out");
    let (code, _, err) = flotilla(&["suite", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("huge_suite.toml:2:1: family[0] (`a`)")
            && err.contains("split the suite into several files"),
        "{err}"
    );
}

#[test]
fn a_shard_mismatch_names_both_shards_not_the_same_hash_twice() {
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/smoke.toml");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("second_campaign_shard");
    let _ = std::fs::remove_dir_all(&out);
    let o = out.to_str().unwrap();
    let (code, _, err) = flotilla(&["sweep", spec, "--out", o, "--shard", "0/2"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = flotilla(&["sweep", spec, "--out", o, "--shard", "1/2"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("written by a different shard (--shard 1/2 here, 0/2 there)"),
        "{err}"
    );
}
