//! Sizes that drive memory or time are refused before any work starts, with exit 2 and a
//! message naming the limit and the value (and how to ask for more where that makes sense):
//! every input here used to panic, abort allocating, or run for hours. A seed list stays within
//! 2^63 − 1 like world files' seeds, and an output that cannot be written is exit 1 naming it.

use std::path::{Path, PathBuf};

use crate::common::*;

const WORLD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
/// Keeps any run these tests start to a fraction of a second.
const SHORT: [&str; 4] = [
    "--set",
    "simulation.duration=1.0",
    "--set",
    "simulation.settle_time=0.5",
];

fn tmp(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("limits_{name}"));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

/// Runs the CLI and asserts exit `code`, no panic, and every needle in stderr.
fn refused(args: &[&str], code: i32, needles: &[&str]) -> String {
    let (c, out, err) = flotilla(args);
    assert_eq!(c, code, "{args:?}\nstdout: {out}\nstderr: {err}");
    assert!(!err.contains("panicked"), "panic for {args:?}: {err}");
    // miette wraps a long rule at 200 columns, where depends on the path's length
    let flat = err.replace("\n  │ ", " ");
    for n in needles {
        assert!(flat.contains(n), "`{n}` missing from:\n{err}");
    }
    err
}

#[test]
fn compare_seeds_u64_max_is_refused_not_a_capacity_overflow_panic() {
    let out = tmp("compare_max");
    let o = out.to_str().unwrap();
    refused(
        &[
            "compare",
            WORLD,
            "--seeds",
            "18446744073709551615",
            "--out",
            o,
        ],
        2,
        &["--seeds 18446744073709551615", "2^63 − 1"],
    );
}

#[test]
fn compare_seeds_past_2_63_are_refused_like_run_seed() {
    let out = tmp("compare_2_63");
    let o = out.to_str().unwrap();
    let args = [
        "compare",
        WORLD,
        "--controllers",
        "geometric",
        "--set",
        "simulation.seed=9223372036854775800",
        "--seeds",
        "9",
        "--out",
        o,
    ];
    refused(&args, 2, &["--seeds 9", "past 2^63 − 1"]);
    // what `run --seed` refuses too
    refused(
        &["run", WORLD, "--seed", "9223372036854775808", "--out", o],
        2,
        &["0..=9223372036854775807"],
    );
}

#[test]
fn compare_a_billion_seeds_is_refused_before_running_not_an_abort_after_50_s() {
    let out = tmp("compare_billion");
    let o = out.to_str().unwrap();
    refused(
        &["compare", WORLD, "--seeds", "1000000000", "--out", o],
        2,
        &["runs, more than compare's limit of 1000", "flotilla sweep"],
    );
    assert!(!out.join("compare.csv").exists());
}

#[test]
fn a_gust_rate_of_1e9_is_refused_by_check_not_an_abort_allocating_40_gb() {
    let t = format!(
        "{}\n[disturbances]\ngusts = {{ rate = 1e9, impulse_mean = 0.001, duration = 0.5 }}\n",
        paper_text()
    );
    assert_rejected(
        "bad_gust_rate",
        &t,
        line_of(&t, "gusts = {"),
        &[
            "disturbances.gusts.rate",
            "5.000e8 random gusts would act at once",
            "limit of 1000",
            "2.850e10 random gusts expected in the run",
        ],
    );
}

fn write_spec(dir: &Path, body: &str) -> PathBuf {
    let p = dir.join("spec.toml");
    std::fs::write(
        &p,
        format!("world = {WORLD:?}\ncontrollers = [\"geometric\"]\n{body}"),
    )
    .unwrap();
    p
}

#[test]
fn a_sweep_cell_with_a_gust_rate_of_1e9_is_refused_before_results_csv() {
    let dir = tmp("sweep_gust");
    let spec = write_spec(
        &dir,
        "set = [\"simulation.duration=1.0\", \"simulation.settle_time=0.5\"]\n\
         [[param]]\nname = \"rate\"\nkey = \"disturbances.gusts\"\n\
         template = \"{rate={},impulse_mean=0.001,duration=0.5}\"\nvalues = [1.0, 1e9]\n",
    );
    let out = dir.join("out");
    refused(
        &[
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        2,
        &[
            "parameter `rate` = 1000000000.0",
            "random gusts would act at once",
        ],
    );
    assert!(!out.join("results.csv").exists());
}

#[test]
fn a_sweep_of_1e12_seeds_or_a_1e8_linspace_is_refused_not_grown_to_all_memory() {
    let dir = tmp("sweep_huge");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let spec = write_spec(&dir, "seeds = 1000000000000\n");
    refused(
        &["sweep", spec.to_str().unwrap(), "--out", o],
        2,
        &[
            "seeds",
            "= 1000000000000 runs",
            "limit of 1000000",
            "split the sweep",
        ],
    );
    let spec = write_spec(
        &dir,
        "[[param]]\nname = \"m\"\nkey = \"load.mass\"\n\
         linspace = { start = 0.1, stop = 0.2, num = 100000000 }\n",
    );
    refused(
        &["sweep", spec.to_str().unwrap(), "--out", o],
        2,
        &["linspace.num is 100000000", "limit of 100000"],
    );
    // a grid product over the limit, each axis under it
    let axis = |n: &str| {
        format!("[[param]]\nname = \"{n}\"\nkey = \"load.{n}\"\nlinspace = {{ start = 0.1, stop = 0.2, num = 1000 }}\n")
    };
    let spec = write_spec(&dir, &(axis("mass") + &axis("inertia")));
    refused(
        &["sweep", spec.to_str().unwrap(), "--out", o],
        2,
        &[
            "1000000 grid cells × 1 draws = 1000000 worlds",
            "limit of 100000",
        ],
    );
    assert!(!out.exists());
}

#[test]
fn sweep_jobs_10000_is_refused_not_10000_threads() {
    let dir = tmp("sweep_jobs");
    let spec = write_spec(&dir, "");
    let out = dir.join("out");
    refused(
        &[
            "sweep",
            spec.to_str().unwrap(),
            "--jobs",
            "10000",
            "--out",
            out.to_str().unwrap(),
        ],
        2,
        &["--jobs 10000", "cores this machine reports"],
    );
}

#[test]
fn bench_vehicles_u64_max_is_refused_not_an_abort() {
    refused(
        &[
            "bench",
            "--vehicles",
            "18446744073709551615",
            "--mc-runs",
            "0",
        ],
        2,
        &["--vehicles 18446744073709551615", "limit of 1024"],
    );
    refused(
        &[
            "bench",
            "--vehicles",
            "1",
            "--steps",
            "2000000",
            "--mc-runs",
            "0",
        ],
        2,
        &["--steps 2000000", "limit of 1000000"],
    );
    refused(
        &[
            "bench",
            "--vehicles",
            "1000",
            "--steps",
            "20000",
            "--mc-runs",
            "0",
        ],
        2,
        &["20000000 vehicle-steps", "limit of 10000000"],
    );
}

#[test]
fn run_duration_1e9_is_refused_naming_the_step_limit_not_14_tb_of_log() {
    let out = tmp("run_long");
    refused(
        &[
            "run",
            WORLD,
            "--duration",
            "1e9",
            "--out",
            out.to_str().unwrap(),
        ],
        2,
        &[
            "simulation.duration",
            "2.400e11 physics steps",
            "limit of 10000000",
            "set `simulation.max_steps`",
            "simulation.log_rate",
            "2.000e10 rows",
        ],
    );
    assert!(!out.join("log.csv").exists());
}

#[test]
fn max_steps_raises_the_step_limit_but_not_the_log_row_limit() {
    // 1/2.4 MHz: 6.84e7 steps in the paper's 28.5 s, control and log periods whole
    let dt = ["--set", "simulation.dt=4.166666666666667e-7"];
    let err = refused(
        &[&["check", WORLD][..], &dt].concat(),
        2,
        &["6.840e7 physics steps"],
    );
    assert!(!err.contains("rows"), "{err}");
    let raised = ["--set", "simulation.max_steps=100000000"];
    let (code, _, err) = flotilla(&[&["check", WORLD][..], &dt, &raised].concat());
    assert_eq!(code, 0, "{err}");
    let every_step = ["--set", "simulation.log_rate=2400000.0"];
    refused(
        &[&["check", WORLD][..], &dt, &raised, &every_step].concat(),
        2,
        &["simulation.log_rate", "6.840e7 rows", "1e6; lower log_rate"],
    );
}

#[test]
fn chain_lines_of_10000_sub_steps_a_step_are_refused_not_a_minute_long_run() {
    // both of the chain world's lines (20 segments) at 10 000 sub-steps: 2.74e9 segment sub-steps
    // over the 28.5 s run, ≈ 70 s of wall time at 25 ns each; at 1 000 sub-steps it is fine
    let chain = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank_chain.toml");
    let set = |n: u32| {
        [0, 1]
            .map(|i| format!("vehicles.{i}.cable.model.substeps={n}"))
            .into_iter()
            .flat_map(|s| ["--set".to_string(), s])
            .collect::<Vec<_>>()
    };
    let args = |n: u32| {
        let mut a = vec!["check".to_string(), chain.to_string()];
        a.extend(set(n));
        a
    };
    let heavy = args(10000);
    let heavy: Vec<&str> = heavy.iter().map(String::as_str).collect();
    refused(
        &heavy,
        2,
        &[
            "simulation.duration",
            "2.736e9 segment sub-steps",
            "400000 segments × sub-steps",
            "1.369e7 physics steps",
            "limit of 10000000",
        ],
    );
    let fine = args(1000);
    let fine: Vec<&str> = fine.iter().map(String::as_str).collect();
    let (code, _, err) = flotilla(&fine);
    assert_eq!(code, 0, "{err}");
    let mut raised = heavy.clone();
    raised.extend(["--set", "simulation.max_steps=20000000"]);
    let (code, _, err) = flotilla(&raised);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn substeps_100000_is_refused_not_accepted_silently() {
    let t = replace(&paper_text(), "substeps = 4", "substeps = 100000");
    assert_rejected(
        "bad_substeps",
        &t,
        line_of(&t, "substeps = 100000"),
        &["simulation.substeps", "must be ≤ 100 (got 100000)"],
    );
}

#[test]
fn a_sensor_latency_queue_of_a_million_samples_is_refused() {
    let t = replace(
        &paper_text(),
        "[simulation]",
        "[sensors]\nlatency = 28.0\nrate = 40000.0\n\n[simulation]",
    );
    // (rate 40 kHz is no whole multiple of dt either: both rules are reported)
    assert_rejected(
        "bad_latency_queue",
        &t,
        line_of(&t, "latency = 28.0"),
        &[
            "sensors.latency",
            "1.120e6 sensor samples would be in flight",
        ],
    );
}

/// A run directory to draw from, written once per test.
fn run_dir(name: &str) -> PathBuf {
    let dir = tmp(name).join("run");
    let args = [&["run", WORLD, "--out", dir.to_str().unwrap()][..], &SHORT].concat();
    let (code, _, err) = flotilla(&args);
    assert_eq!(code, 0, "{err}");
    dir
}

#[cfg(target_os = "linux")]
#[test]
fn replay_and_plot_on_a_full_disk_are_exit_1_naming_the_output_not_exit_2() {
    let dir = run_dir("full_disk");
    let d = dir.to_str().unwrap();
    refused(
        &["replay", d, "--out", "/dev/full"],
        1,
        &["cannot write /dev/full", "No space left"],
    );
    // the output directory is a file
    let log = dir.join("log.csv").join("replay.html");
    refused(
        &["replay", d, "--out", log.to_str().unwrap()],
        1,
        &["cannot write", "log.csv"],
    );
    std::os::unix::fs::symlink("/dev/full", dir.join("fig2_speeds.svg")).unwrap();
    let err = refused(&["plot", d], 1, &["cannot write", "fig2_speeds.svg"]);
    assert!(!err.contains("log.csv"), "blames the log:\n{err}");
}

#[cfg(target_os = "linux")]
#[test]
fn mcap_on_a_full_disk_is_exit_1_naming_run_mcap_not_malformed_log() {
    let dir = tmp("mcap_full").join("run");
    std::fs::create_dir_all(&dir).unwrap();
    std::os::unix::fs::symlink("/dev/full", dir.join("run.mcap")).unwrap();
    let args = [
        &["run", WORLD, "--mcap", "--out", dir.to_str().unwrap()][..],
        &SHORT,
    ]
    .concat();
    let err = refused(&args, 1, &["cannot write", "run.mcap", "No space left"]);
    assert!(!err.contains("malformed"), "{err}");
}

#[test]
fn a_device_or_fifo_named_as_an_input_is_refused_not_read_until_memory_runs_out() {
    // `check /dev/zero` grew ~530 MB/s until killed; a FIFO blocked forever in `open`
    for cmd in ["check", "run"] {
        refused(
            &[cmd, "/dev/zero"],
            2,
            &["/dev/zero", "not a regular file (a device)"],
        );
    }
    let dir = tmp("fifo");
    let fifo = dir.join("world.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
    let fifo = fifo.to_str().unwrap();
    refused(&["check", fifo], 2, &["not a regular file (a FIFO)"]);
    // a sweep spec and a suite whose base world is the device
    let spec = dir.join("spec.toml");
    std::fs::write(
        &spec,
        "world = \"/dev/zero\"\ncontrollers = [\"geometric\"]\nseeds = 1\n",
    )
    .unwrap();
    let out = dir.join("out");
    refused(
        &[
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        2,
        &["/dev/zero", "not a regular file (a device)"],
    );
    refused(
        &["sweep", "/dev/zero", "--out", out.to_str().unwrap()],
        2,
        &["not a regular file (a device)"],
    );
}
