//! End to end: `flotilla run worlds/paper_tank.toml` completes with termination "completed",
//! finite metrics with every documented key, a log with one row per logged step whose header is
//! exactly `record::LogSchema`'s (read back through `runlog`) and a manifest that
//! reproduces the run.

use std::process::Command;

use flotilla::record::LogSchema;
use flotilla::runlog::RunLog;

#[test]
fn paper_tank_run_completes_with_finite_metrics() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("paper_run");
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_flotilla"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["run", "worlds/paper_tank.toml", "--out"])
        .arg(&out)
        .output()
        .expect("run");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout.contains("completed"));

    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["termination"], "completed");
    for k in [
        "tracking_rms_m",
        "tracking_max_m",
        "tracking_rms_settled_m",
        "heading_rms_rad",
        "slack_fraction",
        "slack_fraction_settled",
        "slack_events",
        "peak_tension_n",
        "mean_tension_n",
        "snap_events",
        "thrust_effort_ns",
        "saturation_fraction",
        "min_separation_m",
        "collisions",
        "steps",
        "sim_time_s",
        "wall_time_s",
        "real_time_factor",
    ] {
        let v = m[k]
            .as_f64()
            .unwrap_or_else(|| panic!("metric {k} missing or not a number: {}", m[k]));
        assert!(v.is_finite(), "{k} = {v}");
    }
    assert_eq!(m["steps"].as_u64(), Some(6840));
    // the towed load is actually towed: it ends near the end of the reference
    assert!(m["tracking_max_m"].as_f64().unwrap() < 0.5);

    // the log reads back through the one reader, with exactly the writer's schema
    let log = RunLog::read(&out.join("log.csv")).expect("log.csv reads back");
    assert_eq!((log.vehicles.len(), log.cables.len()), (2, 2));
    assert_eq!(log.len(), 6840 / 12 + 1, "20 Hz log over 28.5 s plus t = 0");
    let names: Vec<String> = log.diagnostics.iter().map(|(n, _)| n.clone()).collect();
    let mut csv = csv::Reader::from_path(out.join("log.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, LogSchema::new(2, &names).header());
    assert!(csv.records().all(|r| r.unwrap().len() == header.len()));

    let man: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(man["seed"], 1);
    assert_eq!(man["world"]["name"], "paper_tank");
    assert!(man["world_toml"].as_str().unwrap().contains("[simulation]"));
}
