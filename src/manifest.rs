//! `manifest.json`: what a run directory was made from (world file, overrides, seed,
//! controller, plant, versions and the resolved world), enough to reproduce it.

use serde::{Deserialize, Serialize};

use crate::world::World;

/// The manifest of one run directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunManifest {
    /// Registry name of the controller.
    pub controller: String,
    /// The flotilla crate version that made the run.
    pub crate_version: String,
    /// The source revision the binary was built from (`unknown` outside a git checkout).
    pub git_revision: String,
    /// The `--set` overrides applied to the world file.
    pub overrides: Vec<String>,
    /// `rapier` or `ideal`.
    pub plant: String,
    /// The run's random seed (`simulation.seed`).
    pub seed: u64,
    /// The world as run (file plus overrides).
    pub world: World,
    /// The world file's path as given on the command line.
    pub world_file: String,
    /// The same world as TOML, ready for `flotilla run`.
    pub world_toml: String,
}

impl RunManifest {
    /// The manifest of a run of `world` read from `world_file` with `overrides`.
    pub fn new(world: &World, world_file: &str, overrides: &[String], plant: &str) -> Self {
        RunManifest {
            controller: world.controller.kind.clone(),
            crate_version: env!("CARGO_PKG_VERSION").into(),
            git_revision: option_env!("FLOTILLA_GIT_REVISION")
                .unwrap_or("unknown")
                .into(),
            overrides: overrides.to_vec(),
            plant: plant.into(),
            seed: world.simulation.seed,
            world: world.clone(),
            world_file: world_file.into(),
            world_toml: toml::to_string(world).unwrap_or_default(),
        }
    }
}

/// Pretty JSON with every object's keys sorted (serde_json's map order), newline-terminated:
/// the form of `manifest.json` and `metrics.json`, stable across field reorderings.
pub fn sorted_json<T: Serialize>(v: &T) -> String {
    let value = serde_json::to_value(v).expect("plain data serializes");
    serde_json::to_string_pretty(&value).expect("a value serializes") + "\n"
}
