//! `flotilla check`, `list` and `schema`: the world format and what the registry holds.

use std::path::PathBuf;

use super::{load, out, worlds_dir, CliError};
use crate::control::registry::Registry;
use crate::world::{Model, World};

#[derive(clap::Args)]
pub struct CheckArgs {
    world: PathBuf,
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

pub fn check(reg: &Registry, a: CheckArgs) -> Result<(), CliError> {
    let m = load(reg, &a.world, &a.set)?;
    let w = m.world();
    out!(
        "ok: {}: `{}`, {} vehicle(s), controller {}, {} s at dt = {} s",
        a.world.display(),
        w.name,
        w.vehicles.len(),
        w.controller.kind,
        w.simulation.duration,
        w.simulation.dt
    );
    Ok(())
}

pub fn list(reg: &Registry) -> Result<(), CliError> {
    out!("controllers:");
    for e in reg.entries() {
        out!("  {:<20} {}", e.name, e.summary);
    }
    out!("worlds ({}):", worlds_dir().display());
    let mut names: Vec<_> = std::fs::read_dir(worlds_dir())
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    for p in names {
        match Model::load(&p, &[], reg) {
            Ok(m) => out!("  {:<36} {}", p.display(), m.world().description),
            Err(_) => out!(
                "  {:<36} (does not validate: run `flotilla check`)",
                p.display()
            ),
        }
    }
    Ok(())
}

pub fn schema() -> Result<(), CliError> {
    let schema = schemars::schema_for!(World);
    out!(
        "{}",
        serde_json::to_string_pretty(&schema).expect("a schema serializes")
    );
    Ok(())
}
