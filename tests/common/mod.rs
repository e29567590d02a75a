//! Shared helpers for the bad-input tests: mutate the bundled paper-tank world, run
//! `flotilla check` on it, and assert the diagnostic names the file, the line and the rule.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

pub fn paper_text() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/worlds/paper_tank.toml"
    ))
    .expect("bundled world")
}

/// `text` with the first occurrence of `from` replaced (the pattern must exist).
pub fn replace(text: &str, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "test bug: `{from}` not in the world file"
    );
    text.replacen(from, to, 1)
}

/// `text` with the `n`-th (0-based) occurrence of `from` replaced.
pub fn replace_nth(text: &str, from: &str, to: &str, n: usize) -> String {
    let (idx, _) = text
        .match_indices(from)
        .nth(n)
        .unwrap_or_else(|| panic!("test bug: occurrence {n} of `{from}` missing"));
    format!("{}{}{}", &text[..idx], to, &text[idx + from.len()..])
}

/// 1-based line of the first line containing `pat`.
pub fn line_of(text: &str, pat: &str) -> usize {
    text.lines()
        .position(|l| l.contains(pat))
        .unwrap_or_else(|| panic!("test bug: `{pat}` not found"))
        + 1
}

pub fn write_world(name: &str, text: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.toml"));
    std::fs::write(&p, text).expect("write temp world");
    p
}

/// Runs the CLI; returns (exit code, stdout, stderr).
pub fn flotilla(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_flotilla"))
        .args(args)
        .env("NO_COLOR", "1")
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("run flotilla");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Checks a world text and asserts: exit code 2, no panic, and a diagnostic naming
/// `<name>.toml:<line>:` and containing every needle (field and rule).
pub fn assert_rejected(name: &str, text: &str, line: usize, needles: &[&str]) -> String {
    let p = write_world(name, text);
    let (code, out, err) = flotilla(&["check", p.to_str().unwrap()]);
    assert_eq!(
        code, 2,
        "exit code for {name}\nstdout: {out}\nstderr: {err}"
    );
    assert!(!err.contains("panicked"), "panic for {name}: {err}");
    let loc = format!("{name}.toml:{line}:");
    assert!(err.contains(&loc), "`{loc}` missing from:\n{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from:\n{err}");
    }
    err
}
