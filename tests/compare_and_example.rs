//! `flotilla compare` runs every registered controller on the same world and seeds and writes
//! compare.csv, summary.md, trajectories.svg and errors.svg with a row per controller and finite
//! metrics; compare.csv quotes a field with commas (real CSV); the custom-controller example
//! compiles, registers and runs.

#[path = "../examples/custom_controller.rs"]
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
#[test]
fn compare_csv_quotes_fields_with_commas() {
    use flotilla::control::registry::Registry;
    let world = flotilla::world::load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[
            "simulation.duration=0.5".to_string(),
            "simulation.settle_time=0.2".to_string(),
        ],
    )
    .unwrap();
    let controllers = ["geometric".to_string(), "nope".to_string()];
    let runs = flotilla::compare::run_all(&world, &Registry::builtin(), &controllers, &[1]);
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compare_quoting");
    let _ = std::fs::remove_dir_all(&out);
    flotilla::compare::write_outputs(&world, &runs, &controllers, &out).unwrap();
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
