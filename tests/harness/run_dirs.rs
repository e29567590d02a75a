//! Output directories hold one run's outputs at a time: a second `run` or `sweep` into a
//! directory another process is writing is refused (exit 2) instead of tearing log.csv lines
//! under another run's manifest; a rerun clears what an earlier run left there (stale
//! log.csv, figures, replay, MCAP) and nothing else; and a run stopped by SIGTERM ends as
//! `interrupted`, exit 3, with its metrics.json written.

use std::process::Command;
use std::time::{Duration, Instant};

use crate::common::flotilla;
use crate::support::scratch;

const PAPER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");

#[test]
fn a_second_writer_into_a_directory_in_use_is_refused() {
    let dir = scratch("run_dir_busy");
    let held = flotilla::outdir::hold(&dir).expect("lock");
    let d = dir.to_str().unwrap();
    let (code, _, err) = flotilla(&["run", PAPER, "--no-log", "--out", d]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("in use by another flotilla process"), "{err}");
    assert!(!dir.join("manifest.json").exists(), "nothing written");
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/smoke.toml");
    let (code, _, err) = flotilla(&["sweep", spec, "--out", d]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("in use by another flotilla process"), "{err}");
    drop(held);
    let (code, _, err) = flotilla(&[
        "run",
        PAPER,
        "--no-log",
        "--out",
        d,
        "--set",
        "simulation.duration=1.0",
        "--set",
        "simulation.settle_time=0.5",
    ]);
    assert_eq!(code, 0, "free again: {err}");
}

#[test]
fn a_rerun_clears_the_stale_outputs_of_the_earlier_run_only() {
    let dir = scratch("run_dir_stale");
    for f in [
        "log.csv",
        "replay.html",
        "run.mcap",
        "fig2_speeds.svg",
        "notes.txt",
    ] {
        std::fs::write(dir.join(f), "stale").unwrap();
    }
    let (code, _, err) = flotilla(&[
        "run",
        PAPER,
        "--no-log",
        "--out",
        dir.to_str().unwrap(),
        "--set",
        "simulation.duration=1.0",
        "--set",
        "simulation.settle_time=0.5",
    ]);
    assert_eq!(code, 0, "{err}");
    for f in ["log.csv", "replay.html", "run.mcap", "fig2_speeds.svg"] {
        assert!(!dir.join(f).exists(), "stale {f} left beside the new run");
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "stale"
    );
    assert!(dir.join("metrics.json").exists() && dir.join("manifest.json").exists());
}

#[test]
fn a_run_stopped_by_sigterm_ends_as_interrupted_with_its_metrics() {
    let dir = scratch("run_dir_interrupted");
    // a long tow round a circle that stays in the bench world's tank (its line reference has
    // no end, but leaves the 20 m tank after ~190 s, and such a world is refused)
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/bench_star.toml");
    let circle = "reference={kind=\"circle\",center=[-2.0,0.0],radius=2.0,speed=0.05}";
    let mut child = Command::new(env!("CARGO_BIN_EXE_flotilla"))
        .args([
            "run",
            world,
            "--no-log",
            "--duration",
            "20000",
            "--set",
            circle,
        ])
        .arg("--out")
        .arg(&dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("start flotilla");
    let start = Instant::now();
    while !dir.join("manifest.json").exists() && start.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(killed.success());
    let deadline = Instant::now() + Duration::from_secs(30);
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("the run did not stop within 30 s of SIGTERM");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(status.code(), Some(3));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["termination"], "interrupted", "{m}");
    let t = m["sim_time_s"].as_f64().unwrap();
    assert!(t > 0.0 && t < 20000.0, "stopped part-way: {t} s");
}
