//! The controller registry: names in the world file (`[controller] kind = "..."`) map to
//! constructors that read the controller's own parameter table. Bundled and user controllers
//! are chosen the same way.

use serde::de::DeserializeOwned;

use super::{formation_pd, geometric, open_loop, Controller};
use crate::world::ControllerSpec;

/// Builds a controller from its parameter table (empty table = defaults).
pub type Build = fn(&toml::Table) -> Result<Box<dyn Controller>, String>;

/// One registered controller.
pub struct Entry {
    pub name: &'static str,
    pub summary: &'static str,
    pub build: Build,
}

fn params<P: DeserializeOwned>(t: &toml::Table) -> Result<P, String> {
    P::deserialize(toml::Value::Table(t.clone())).map_err(|e| e.message().trim().to_string())
}

const ENTRIES: &[Entry] = &[
    Entry {
        name: "open_loop",
        summary: "nominal feedforward from the reference only (lower bound)",
        build: |t| Ok(Box::new(open_loop::OpenLoop::new(params(t)?)?)),
    },
    Entry {
        name: "geometric",
        summary: "the reference paper's geometric controller, corrected (backstepping + tension allocation)",
        build: |t| Ok(Box::new(geometric::Geometric::new(params(t)?)?)),
    },
    Entry {
        name: "formation_pd",
        summary: "virtual structure: PD on slots fixed to the load reference",
        build: |t| Ok(Box::new(formation_pd::FormationPd::new(params(t)?)?)),
    },
];

/// Every registered controller.
pub fn entries() -> &'static [Entry] {
    ENTRIES
}

/// Looks a controller up by name.
pub fn find(name: &str) -> Option<&'static Entry> {
    ENTRIES.iter().find(|e| e.name == name)
}

fn names() -> String {
    ENTRIES
        .iter()
        .map(|e| e.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Builds the controller `name` (default: the spec's kind) with its parameters from the spec.
pub fn build(spec: &ControllerSpec, name: Option<&str>) -> Result<Box<dyn Controller>, String> {
    let name = name.unwrap_or(&spec.kind);
    let e =
        find(name).ok_or_else(|| format!("unknown controller `{name}` (known: {})", names()))?;
    let empty = toml::Table::new();
    (e.build)(spec.params.get(name).unwrap_or(&empty)).map_err(|m| format!("{name}: {m}"))
}

/// The world-file rules of the controller section, as (path, rule) pairs.
pub fn check_spec(spec: &ControllerSpec) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if find(&spec.kind).is_none() {
        out.push((
            "controller.kind".into(),
            format!("unknown controller `{}` (known: {})", spec.kind, names()),
        ));
    }
    for (name, table) in &spec.params {
        match find(name) {
            None => out.push((
                format!("controller.params.{name}"),
                format!(
                    "parameters for an unknown controller `{name}` (known: {})",
                    names()
                ),
            )),
            Some(e) => {
                if let Err(m) = (e.build)(table) {
                    out.push((format!("controller.params.{name}"), m));
                }
            }
        }
    }
    out
}
