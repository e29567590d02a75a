//! The packages built from this repository besides the `flotilla` binary. The Python package
//! (`python/`): `cargo test` runs its pytest suite, so the README's one test command covers the
//! bindings too. `python/run-tests` makes a venv (python/.venv) with maturin, numpy, gymnasium
//! and pytest from the Python registry, builds the extension into it and runs pytest; the test
//! fails with pytest's output when any Python test fails. Before it, the Gymnasium task's
//! reference rollout runs here in Rust (`tests/support/task_rollout.rs`) and goes to pytest as a
//! JSON file (`FLOTILLA_TASK_ROLLOUT`): the Python environment must give the same bits. An
//! embedding crate (`tests/downstream`, a workspace member with flotilla's
//! `default-features = false`): its dependency tree holds none of the shells' crates (clap,
//! indicatif, plotters, mcap, rayon, signal-hook), and its own test runs the `mpc` tick without
//! allocating (the patched solver reaches embedders). Both build into this build's own target
//! directory, so the dependencies compiled for the tests (rapier, nalgebra, ...) are reused, not
//! compiled a second time: cargo releases the directory's lock once the test binaries are built.

#[path = "support/task_rollout.rs"]
mod task_rollout;

use std::path::Path;
use std::process::{Command, Output};
use std::sync::Mutex;

/// The two builds share the target directory; one at a time keeps their output readable
/// (cargo would serialise them on the directory's lock anyway).
static TARGET: Mutex<()> = Mutex::new(());

fn root() -> &'static str {
    env!("CARGO_MANIFEST_DIR")
}

/// This build's target directory (the parent of `CARGO_TARGET_TMPDIR`).
fn target_dir() -> &'static Path {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("CARGO_TARGET_TMPDIR is <target>/tmp")
}

fn text(out: &Output) -> String {
    format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// The reference rollout of `flotilla::task` run here in Rust, written as JSON (floats as the
/// hex of their bits) for `python/tests/test_gym.py`, which replays it through
/// `flotilla.gym.TowEnv` and asserts the same bits.
fn write_task_rollout() -> std::path::PathBuf {
    let r = task_rollout::rollout(&mut task_rollout::task(), task_rollout::SEED);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    std::fs::create_dir_all(dir).expect("the target's tmp directory");
    let path = dir.join("task_rollout.json");
    std::fs::write(&path, task_rollout::to_json(&r, task_rollout::SEED)).expect("write");
    path
}

#[test]
fn the_python_package_passes_its_pytest_suite() {
    let _one = TARGET.lock().unwrap_or_else(|e| e.into_inner());
    let root = root();
    let rollout = write_task_rollout();
    let out = Command::new("bash")
        .arg(format!("{root}/python/run-tests"))
        .env("CARGO_TARGET_DIR", target_dir())
        .env("FLOTILLA_TASK_ROLLOUT", &rollout)
        .env("FLOTILLA_BIN", env!("CARGO_BIN_EXE_flotilla"))
        .output()
        .expect("bash runs python/run-tests");
    let text = text(&out);
    assert!(out.status.success(), "python/run-tests failed:\n{text}");
    assert!(text.contains(" passed"), "{text}");
    assert!(
        !text.contains("skipped"),
        "every Python test runs here:\n{text}"
    );
}

/// `cargo <args> -p flotilla-downstream`: a workspace member, built alone, so with flotilla's
/// default features off (offline: this build has fetched every crate).
fn downstream(args: &[&str]) -> Output {
    Command::new(env!("CARGO"))
        .args(args)
        .args(["--offline", "-p", "flotilla-downstream", "--manifest-path"])
        .arg(Path::new(root()).join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", target_dir())
        .output()
        .expect("cargo runs")
}

#[test]
fn the_core_alone_pulls_in_none_of_the_shells_crates() {
    let out = downstream(&[
        "tree", "-e", "normal", "--prefix", "none", "--format", "{p}",
    ]);
    let text = text(&out);
    assert!(out.status.success(), "cargo tree failed:\n{text}");
    let crates: Vec<&str> = text
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    for needed in ["flotilla", "rapier2d-f64", "clarabel", "serde"] {
        assert!(crates.contains(&needed), "{needed} missing from:\n{text}");
    }
    for shell in [
        "clap",
        "indicatif",
        "plotters",
        "mcap",
        "rayon",
        "signal-hook",
    ] {
        assert!(
            !crates.contains(&shell),
            "{shell} reaches the core:\n{text}"
        );
    }
    // the patched solver: a path dependency, so the tree names its directory
    let solver = text
        .lines()
        .find(|l| l.starts_with("clarabel "))
        .expect("clarabel in the tree");
    assert!(solver.contains("vendor/clarabel"), "{solver}");
}

#[test]
fn an_embedding_crate_runs_the_mpc_tick_without_allocating() {
    let _one = TARGET.lock().unwrap_or_else(|e| e.into_inner());
    let out = downstream(&["test", "--test", "mpc_tick"]);
    let text = text(&out);
    assert!(
        out.status.success(),
        "the downstream crate's test failed:\n{text}"
    );
    assert!(
        text.contains("test the_mpc_tick_does_not_allocate_in_an_embedding_crate ... ok"),
        "{text}"
    );
}
