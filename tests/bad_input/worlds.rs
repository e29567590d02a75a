//! Bundled worlds: every file in worlds/ compiles against the bundled controllers, round-trips
//! through serialize/deserialize to an equal world, starts with the schema comment, and
//! worlds/world.schema.json is current.

use flotilla::control::registry::Registry;
use flotilla::world::{load_str, Model};

fn bundled() -> Vec<std::path::PathBuf> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .expect("worlds dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    assert!(!v.is_empty());
    v
}

#[test]
fn every_bundled_world_loads_and_round_trips() {
    for p in bundled() {
        let m = Model::load(&p, &[], &Registry::builtin())
            .unwrap_or_else(|e| panic!("{}: {e:?}", p.display()));
        let w = m.world();
        let text = toml::to_string(&w).expect("serialize");
        let back = load_str(&text, "round-trip").unwrap_or_else(|e| panic!("{e:?}\n{text}"));
        assert_eq!(w, &back, "{}", p.display());
    }
}

#[test]
fn every_bundled_world_names_the_schema() {
    for p in bundled() {
        let text = std::fs::read_to_string(&p).expect("read");
        assert!(
            text.starts_with("#:schema ./world.schema.json"),
            "{} must start with the schema comment",
            p.display()
        );
    }
}

#[test]
fn committed_schema_matches_the_types() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flotilla"))
        .arg("schema")
        .output()
        .expect("run");
    assert!(out.status.success());
    let committed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/worlds/world.schema.json"
    ))
    .expect("worlds/world.schema.json");
    assert!(
        committed == String::from_utf8_lossy(&out.stdout),
        "worlds/world.schema.json is stale: run `cargo run -- schema > worlds/world.schema.json`"
    );
}
