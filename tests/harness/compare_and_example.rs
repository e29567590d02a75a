//! `flotilla compare` runs every registered controller on the same world and seeds and writes
//! compare.csv, summary.md, trajectories.svg and errors.svg with a row per controller and finite
//! metrics; compare.csv quotes a field with commas (real CSV); the custom-controller example
//! compiles, registers and runs; and a controller that
//! user code registers, named in a world file (`examples/custom_controller.toml`), is accepted
//! by `check`, by a run through the library, by `run`, `compare` and `sweep` over the user's
//! registry, while the bundled registry still rejects the name (exit 2, file, line, known names).

#[path = "../../examples/custom_controller.rs"]
mod custom_controller;

use std::process::Command;

#[test]
fn compare_writes_a_table_with_every_controller() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compare");
    let _ = std::fs::remove_dir_all(&out);
    let bad = Command::new(env!("CARGO_BIN_EXE_flotilla"))
        .args(["compare", "worlds/paper_tank.toml", "--controllers", "nope"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run");
    assert_eq!(bad.status.code(), Some(2));

    let o = Command::new(env!("CARGO_BIN_EXE_flotilla"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "compare",
            "worlds/paper_tank.toml",
            "--seeds",
            "2",
            "--set",
            "simulation.duration=8.0",
            "--set",
            "simulation.settle_time=4.0",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("run");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let names = flotilla::control::registry::entries()
        .iter()
        .map(|e| e.name)
        .collect::<Vec<_>>();
    assert!(names.len() >= 5);
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    for n in &names {
        assert!(
            stdout.contains(&format!("| {n} |")),
            "{n} missing from the printed table"
        );
        assert!(
            summary.contains(&format!("| {n} | 2 |")),
            "{n} missing from summary.md"
        );
    }
    let mut csv = csv::Reader::from_path(out.join("compare.csv")).unwrap();
    let header_record = csv.headers().unwrap().clone();
    let header: Vec<&str> = header_record.iter().collect();
    let records: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    let rows: Vec<Vec<&str>> = records.iter().map(|r| r.iter().collect()).collect();
    assert_eq!(rows.len(), names.len() * 2);
    for key in [
        "tracking_rms_settled_m",
        "tracking_max_m",
        "slack_fraction",
        "peak_tension_n",
        "thrust_effort_ns",
    ] {
        let c = header
            .iter()
            .position(|h| *h == key)
            .unwrap_or_else(|| panic!("{key} column"));
        for r in &rows {
            let v: f64 = r[c].parse().unwrap_or(f64::NAN);
            assert!(v.is_finite(), "{key} = {} for {}", r[c], r[0]);
        }
    }
    for f in ["trajectories.svg", "errors.svg"] {
        let svg = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(svg.contains("</svg>") && svg.contains("geometric"), "{f}");
    }
}

#[test]
fn custom_controller_example_registers_and_runs() {
    let rms = custom_controller::run().expect("example runs");
    assert!(rms.is_finite() && rms < 0.5, "settled rms {rms}");
}

/// compare.csv is real CSV: a field with commas (an unbuildable controller's message lists the
/// known ones) is quoted, and every row reads back with the header's width and that message.
/// Half a second of the paper tank with `geometric` and an unknown controller `nope`.
fn geometric_and_nope() -> (
    flotilla::world::Model,
    Vec<String>,
    Vec<flotilla::compare::CompareRun>,
) {
    use flotilla::control::registry::Registry;
    let registry = Registry::builtin();
    let model = flotilla::world::Model::load(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[
            "simulation.duration=0.5".to_string(),
            "simulation.settle_time=0.2".to_string(),
        ],
        &registry,
    )
    .unwrap();
    let controllers = vec!["geometric".to_string(), "nope".to_string()];
    let runs = flotilla::compare::run_all(&model, &registry, &controllers, &[1]);
    (model, controllers, runs)
}

#[test]
fn a_run_that_did_not_complete_shows_no_figures_instead_of_zero_error() {
    let (_, controllers, runs) = geometric_and_nope();
    let s = flotilla::compare::summary(&runs, &controllers);
    let nope = s
        .lines()
        .find(|l| l.starts_with("| nope |"))
        .expect("nope's row");
    // runs, completed, diverged, unphysical, failed, then the figures
    assert!(
        nope.starts_with("| nope | 1 | 0 | 0 | 0 | 1 | — / — |"),
        "{nope}"
    );
    assert!(!nope.contains("0.000e0"), "{nope}");
    assert!(s.contains("over the completed runs only"), "{s}");
    let geo = s.lines().find(|l| l.starts_with("| geometric |")).unwrap();
    assert!(!geo.contains('—'), "{geo}");
}

#[test]
fn compare_csv_quotes_fields_with_commas() {
    let (model, controllers, runs) = geometric_and_nope();
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compare_quoting");
    let _ = std::fs::remove_dir_all(&out);
    flotilla::compare::write_outputs(model.world(), &runs, &controllers, &out).unwrap();
    let mut csv = csv::Reader::from_path(out.join("compare.csv")).unwrap();
    let header = csv.headers().unwrap().clone();
    let detail = header
        .iter()
        .position(|h| h == "termination_detail")
        .expect("a termination_detail column");
    let rows: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 2);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let message = &rows[1][detail];
    assert!(
        message.contains("unknown controller `nope`") && message.contains(", "),
        "{message}"
    );
}

fn tmp(name: &str) -> std::path::PathBuf {
    let p = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&p);
    p
}

/// The command line over the example's registry (bundled controllers + `pursuit`).
fn user_cli(args: &[&str]) -> Result<(), flotilla::cli::CliError> {
    let reg = custom_controller::registry();
    flotilla::cli::run_with(
        &reg,
        std::iter::once("flotilla").chain(args.iter().copied()),
    )
}

#[test]
fn a_user_controller_named_in_a_world_file_is_accepted_by_check_run_compare_and_sweep() {
    let world = custom_controller::WORLD;
    user_cli(&["check", world]).expect("check accepts `pursuit`");

    let run = tmp("user_run");
    let short = [
        "--set",
        "simulation.duration=6.0",
        "--set",
        "simulation.settle_time=3.0",
    ];
    let mut args = vec!["run", world, "--out", run.to_str().unwrap()];
    args.extend(short);
    user_cli(&args).expect("run");
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["termination"], "completed", "{m}");
    let manifest = std::fs::read_to_string(run.join("manifest.json")).unwrap();
    assert!(
        manifest.contains("\"controller\": \"pursuit\""),
        "{manifest}"
    );
    let header = std::fs::read_to_string(run.join("log.csv")).unwrap();
    assert!(
        header.lines().next().unwrap().contains("d_aim_0"),
        "pursuit's diagnostics logged"
    );

    let cmp = tmp("user_compare");
    let mut args = vec![
        "compare",
        world,
        "--controllers",
        "pursuit,geometric",
        "--out",
    ];
    args.push(cmp.to_str().unwrap());
    args.extend(short);
    user_cli(&args).expect("compare");
    let summary = std::fs::read_to_string(cmp.join("summary.md")).unwrap();
    assert!(
        summary.contains("| pursuit | 1 |") && summary.contains("| geometric | 1 |"),
        "{summary}"
    );

    let dir = tmp("user_sweep");
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("spec.toml");
    std::fs::write(
        &spec,
        format!(
            "world = {world:?}\nset = [\"simulation.duration=4.0\", \"simulation.settle_time=2.0\"]\n\
             controllers = [\"pursuit\"]\nseeds = 1\nseed = 1\n[success]\nsettled_rms_max = 1.0\n\
             [[param]]\nname = \"gain\"\nkey = \"controller.params.pursuit.gain\"\nvalues = [0.03, 0.05]\n"
        ),
    )
    .unwrap();
    let out = dir.join("out");
    user_cli(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .expect("sweep");
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows: Vec<&str> = results.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{results}");
    assert!(
        rows.iter()
            .all(|r| r.contains(",pursuit,") && r.contains(",completed,")),
        "{results}"
    );
}

#[test]
fn the_bundled_registry_rejects_the_user_controller_with_file_line_and_known_names() {
    let world = custom_controller::WORLD;
    let text = std::fs::read_to_string(world).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("kind = \"pursuit\""))
        .unwrap()
        + 1;
    let o = Command::new(env!("CARGO_BIN_EXE_flotilla"))
        .args(["check", world])
        .env("NO_COLOR", "1")
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!("custom_controller.toml:{line}:")),
        "{err}"
    );
    assert!(
        err.contains("unknown controller `pursuit`") && err.contains("geometric_recovery"),
        "{err}"
    );
    // the same through the library: a bundled-only compile fails, the user's registry compiles
    let bundled = flotilla::control::registry::Registry::builtin();
    assert!(flotilla::world::Model::load(world.as_ref(), &[], &bundled).is_err());
    let user = custom_controller::registry();
    assert!(flotilla::world::Model::load(world.as_ref(), &[], &user).is_ok());
}
