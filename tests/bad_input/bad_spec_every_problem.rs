//! Bad input: sweep specs and suite files go through the world files' one strict loader
//! (`flotilla::input::strict`), so they report *every* problem at once, each as the world
//! loader's `Problem` (file:line:col, field, rule): unknown keys, non-finite numbers and the
//! plan's own rules together, and, in a suite, every family whose base world is broken, each
//! located in that world file. Regression: a spec stopped at its first problem, so a user fixed
//! one typo per run.

use std::path::{Path, PathBuf};

use crate::common::flotilla;
use flotilla::control::registry::Registry;
use flotilla::sweep::Plan;

fn dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_spec_every_problem");
    std::fs::create_dir_all(&d).unwrap();
    d
}

const WORLD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");

#[test]
fn a_spec_with_four_problems_reports_all_four_with_their_lines() {
    let text = format!(
        "world = \"{WORLD}\"\n\
         controllers = [\"geometric\", \"nope\"]\n\
         seeds = 0\n\
         repeats = 3\n\
         [[param]]\n\
         name = \"m\"\n\
         key = \"load.mass\"\n\
         linspace = {{ start = 0.1, stop = 0.2, num = 0 }}\n"
    );
    let e = Plan::parse(&text, Path::new("four.toml"), &Registry::builtin()).unwrap_err();
    let got: Vec<(usize, usize, &str)> = e
        .problems
        .iter()
        .map(|p| (p.line, p.col, p.field.as_str()))
        .collect();
    assert_eq!(
        got,
        vec![
            (4, 1, "repeats"),
            (2, 29, "controllers[1]"),
            (3, 9, "seeds"),
            (5, 1, "param[0] (`m`)"),
        ],
        "{e}"
    );
    assert!(
        e.problems[1].rule.contains("unknown controller `nope`"),
        "{e}"
    );
    assert!(
        e.problems[3].rule.contains("linspace.num must be ≥ 1"),
        "{e}"
    );
    let msg = e.to_string();
    assert!(msg.starts_with("four.toml: 4 problems:"), "{msg}");

    // the command line prints them all, exit 2, and starts no run
    let p = dir().join("four.toml");
    std::fs::write(&p, &text).unwrap();
    let out = dir().join("four-out");
    let (code, _, err) = flotilla(&["sweep", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    for loc in [
        "four.toml:4:1: repeats",
        "four.toml:2:29: controllers[1]",
        "four.toml:3:9: seeds",
    ] {
        assert!(err.contains(loc), "`{loc}` missing from:\n{err}");
    }
    assert!(!out.join("results.csv").exists());
}

#[test]
fn every_non_finite_number_of_a_spec_is_reported() {
    let text = format!(
        "world = \"{WORLD}\"\ncontrollers = [\"geometric\"]\n\
         [success]\nsettled_rms_max = nan\npeak_tension_max = inf\n"
    );
    let e = Plan::parse(&text, Path::new("nan.toml"), &Registry::builtin()).unwrap_err();
    let fields: Vec<&str> = e.problems.iter().map(|p| p.field.as_str()).collect();
    assert_eq!(
        fields,
        ["success.settled_rms_max", "success.peak_tension_max"],
        "{e}"
    );
    assert_eq!((e.problems[1].line, e.problems[1].col), (5, 20), "{e}");
}

#[test]
fn every_family_with_a_broken_base_world_is_reported_in_its_own_file() {
    let d = dir();
    let good = std::fs::read_to_string(WORLD).unwrap();
    // a syntax error on line 3 of one world, an unknown key at the end of another (so in its
    // last table, `[simulation]`), and a good family between them
    let syntax = d.join("syntax_world.toml");
    let mut lines: Vec<&str> = good.lines().collect();
    lines.insert(2, "name = = 1");
    std::fs::write(&syntax, lines.join("\n")).unwrap();
    let typo = d.join("typo_world.toml");
    std::fs::write(&typo, format!("{good}\nbogus_key = 1\n")).unwrap();
    let suite = format!(
        "controllers = [\"geometric\"]\n\
         [[family]]\nname = \"a\"\nworld = \"{}\"\n\
         [[family]]\nname = \"b\"\nworld = \"{WORLD}\"\n\
         [[family]]\nname = \"c\"\nworld = \"{}\"\n",
        syntax.display(),
        typo.display()
    );
    let p = d.join("two_broken.toml");
    std::fs::write(&p, suite).unwrap();
    let out = d.join("two_broken-out");
    let (code, _, err) = flotilla(&["suite", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    let typo_line = good.lines().count() + 2;
    for needle in [
        "two_broken.toml:2:1: family `a`".to_string(),
        "syntax_world.toml:3:".to_string(),
        "TOML syntax error".to_string(),
        "two_broken.toml:8:1: family `c`".to_string(),
        format!("typo_world.toml:{typo_line}:1: simulation.bogus_key: unknown field"),
    ] {
        assert!(err.contains(&needle), "`{needle}` missing from:\n{err}");
    }
    assert!(!err.contains("family `b`"), "{err}");
    assert!(!out.join("results.csv").exists());
}
