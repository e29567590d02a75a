//! A run a monitor ends is not a success: `flotilla run` exits 3 with every output written and
//! the termination and its detail in `metrics.json`; `compare` counts it as unphysical.
use crate::common::flotilla;
use crate::support::scratch;

const WORLD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");

/// `flotilla COMMAND paper_tank --set monitors.max_speed=0.1 EXTRA.. --out DIR`: its exit code,
/// stdout and stderr, and DIR.
fn slow_bound(command: &str, extra: &[&str]) -> (i32, String, String, std::path::PathBuf) {
    let out = scratch(&format!("stopped_{command}"));
    let mut args = vec![command, WORLD, "--set", "monitors.max_speed=0.1"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", out.to_str().unwrap()]);
    let (code, stdout, err) = flotilla(&args);
    (code, stdout, err, out)
}

#[test]
fn speed_exceeded_run_exits_3_with_its_outputs() {
    let (code, stdout, err, out) = slow_bound("run", &[]);
    assert_eq!(code, 3, "{stdout}\n{err}");
    assert!(stdout.contains("speed_exceeded after"), "{stdout}");
    // measured: the load passes 0.1 m/s at 0.70 s
    assert!(stdout.contains("ended by: the load at t = 0.7"), "{stdout}");
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["termination"], "speed_exceeded");
    let detail = m["termination_detail"].as_str().unwrap();
    assert!(detail.contains("bound max_speed = 0.1 m/s"), "{detail}");
    assert!(out.join("log.csv").is_file() && out.join("manifest.json").is_file());
}

#[test]
fn compare_counts_a_stopped_run_as_unphysical() {
    let (code, stdout, err, _) = slow_bound("compare", &["--controllers", "geometric"]);
    assert_eq!(code, 0, "{stdout}\n{err}");
    assert!(
        stdout.contains("| diverged | unphysical | failed |"),
        "{stdout}"
    );
    assert!(
        stdout.contains("| geometric | 1 | 0 | 0 | 1 | 0 |"),
        "{stdout}"
    );
    assert!(
        stdout.contains("geometric seed 1: speed_exceeded: "),
        "{stdout}"
    );
}
