//! The Python package (`python/`): `cargo test` runs its pytest suite, so the README's one test
//! command covers the bindings too. `python/run-tests` makes a venv (python/.venv) with maturin,
//! numpy, gymnasium and pytest from the Python registry, builds the extension into it and runs
//! pytest; this test fails with pytest's output when any Python test fails. The extension is
//! built in its own target directory (`target/python`): cargo holds this one's lock while the
//! tests run.

use std::process::Command;

#[test]
fn the_python_package_passes_its_pytest_suite() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new("bash")
        .arg(format!("{root}/python/run-tests"))
        .env("CARGO_TARGET_DIR", format!("{root}/target/python"))
        .env("FLOTILLA_BIN", env!("CARGO_BIN_EXE_flotilla"))
        .output()
        .expect("bash runs python/run-tests");
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "python/run-tests failed:\n{text}");
    assert!(text.contains(" passed"), "{text}");
    assert!(
        !text.contains("skipped"),
        "every Python test runs here:\n{text}"
    );
}
