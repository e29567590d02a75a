//! Bad input: an unknown controller or trajectory name is an error listing the known ones.
use crate::common::*;

#[test]
fn unknown_controller() {
    let t = replace(
        &paper_text(),
        "kind = \"geometric\"",
        "kind = \"pid_magic\"",
    );
    let line = line_of(&t, "pid_magic");
    assert_rejected(
        "bad_unknown_controller",
        &t,
        line,
        &[
            "controller.kind",
            "unknown controller `pid_magic`",
            "formation_pd",
        ],
    );
}

#[test]
fn unknown_trajectory() {
    let t = replace(&paper_text(), "kind = \"paper_tan\"", "kind = \"spiral\"");
    let line = line_of(&t, "spiral");
    assert_rejected(
        "bad_unknown_trajectory",
        &t,
        line,
        &["unknown variant `spiral`", "paper_tan"],
    );
}

#[test]
fn unknown_controller_on_the_command_line_is_bad_input() {
    let (code, _, err) = flotilla(&[
        "run",
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml"),
        "--controller",
        "nope",
        "--out",
        concat!(env!("CARGO_TARGET_TMPDIR"), "/never"),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown controller `nope`"), "{err}");
}
