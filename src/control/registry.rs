//! The controller registry: names in the world file (`[controller] kind = "..."`) map to
//! constructors that read the controller's own parameter table. Bundled and user controllers
//! are chosen the same way.

use super::scale::from_table;
use super::{
    formation_pd, geometric, geometric_recovery, kinematic, mpc, open_loop, params,
    tension_allocation, Controller, ParamError,
};
use crate::world::{ControllerCatalog, ControllerSpec, Model};
use std::sync::Arc;
use thiserror::Error;

/// Builds a controller from its parameter table (empty table = defaults).
pub type Build = fn(&toml::Table) -> Result<Box<dyn Controller>, ParamError>;

/// A constructor that captures state (a Python class, a closure over a model file, ...).
pub type BuildFn = dyn Fn(&toml::Table) -> Result<Box<dyn Controller>, ParamError> + Send + Sync;

/// Why the registry could not register or build a controller.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum RegistryError {
    /// No controller of that name is registered.
    #[error("unknown controller `{name}` (known: {known})")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The registered names, comma-separated.
        known: String,
    },
    /// A name must be non-empty, without spaces or commas (it is listed comma-separated).
    #[error("controller name `{0}` must be non-empty, without spaces or commas")]
    BadName(String),
    /// The name is taken.
    #[error("a controller named `{0}` is already registered")]
    Taken(String),
    /// The controller refused its parameters.
    #[error("{controller}: {source}")]
    Params {
        /// The controller's registered name.
        controller: String,
        /// What its constructor refused.
        source: ParamError,
    },
}

/// One controller written in Rust, registered by a plain constructor.
#[derive(Clone, Copy)]
pub struct Entry {
    /// The name a world file gives as `[controller] kind`.
    pub name: &'static str,
    /// One line on what the controller does, for listings.
    pub summary: &'static str,
    /// The constructor, from the controller's parameter table.
    pub build: Build,
}

/// A controller as the registry holds it: its name, summary and constructor.
#[derive(Clone)]
pub struct Registered {
    /// The name a world file gives as `[controller] kind`.
    pub name: String,
    /// One line on what the controller does, for listings.
    pub summary: String,
    build: Arc<BuildFn>,
    /// Whether compiling a world resets a built one against the model to check its
    /// parameters: for plain constructors (the bundled ones), not for closures (a Python
    /// class's `reset` is the user's code, run only when a run starts).
    checked_at_compile: bool,
}

impl Registered {
    /// A new controller from its parameter table.
    pub fn build(&self, params: &toml::Table) -> Result<Box<dyn Controller>, ParamError> {
        (self.build)(params)
    }
}

impl From<Entry> for Registered {
    fn from(e: Entry) -> Self {
        Registered {
            name: e.name.into(),
            summary: e.summary.into(),
            build: Arc::new(e.build),
            checked_at_compile: true,
        }
    }
}

const BUILTIN: &[Entry] = &[
    Entry {
        name: "geometric",
        summary: "the reference paper's geometric controller, corrected and extended (hitch, full drag, tension loop)",
        build: |t| Ok(Box::new(geometric::Geometric::new(from_table(t)?)?)),
    },
    Entry {
        name: "geometric_paper",
        summary: "the reference paper's law as published (corrected): cable at the no-sway point, linear drag, feedforward only",
        build: |t| Ok(Box::new(geometric::Geometric::new(geometric::paper_params(t)?)?)),
    },
    Entry {
        name: "geometric_recovery",
        summary: "geometric + slack recovery: re-tensions slack cables, tension-aware allocation",
        build: |t| Ok(Box::new(geometric_recovery::GeometricRecovery::from_table(t)?)),
    },
    Entry {
        name: "kinematic",
        summary: "velocity-level geometric controller (Hajieghrary et al., IROS 2017) with PI loops",
        build: |t| Ok(Box::new(kinematic::Kinematic::new(from_table(t)?)?)),
    },
    Entry {
        name: "tension_allocation",
        summary: "PD on the load, QP tension distribution, vehicles hold their cable directions",
        build: |t| Ok(Box::new(tension_allocation::TensionAllocation::new(from_table(t)?)?)),
    },
    Entry {
        name: "mpc",
        summary: "linear time-varying MPC on the reduced towing model: hard thruster and tension limits (clarabel QP)",
        build: |t| Ok(Box::new(mpc::Mpc::new(from_table(t)?)?)),
    },
    Entry {
        name: "formation_pd",
        summary: "virtual structure: PD on slots fixed to the load reference",
        build: |t| Ok(Box::new(formation_pd::FormationPd::new(from_table(t)?)?)),
    },
    Entry {
        name: "open_loop",
        summary: "nominal feedforward from the reference only (lower bound)",
        build: |t| Ok(Box::new(open_loop::OpenLoop::new(params(t)?)?)),
    },
];

/// A set of named controllers: the bundled ones, plus any a user registers.
#[derive(Clone)]
pub struct Registry {
    entries: Vec<Registered>,
}

impl Registry {
    /// The bundled controllers.
    pub fn builtin() -> Self {
        Registry {
            entries: BUILTIN.iter().map(|e| Registered::from(*e)).collect(),
        }
    }

    /// Adds a controller; its name must be new.
    pub fn register(&mut self, e: Entry) -> Result<(), RegistryError> {
        self.register_fn(e.name, e.summary, e.build)
    }

    /// Adds a controller whose constructor captures state (the Python bindings register
    /// Python classes this way); its name must be new and not empty. The constructor's error
    /// is anything that converts into a [`ParamError`] (a `String` does).
    pub fn register_fn<E: Into<ParamError>>(
        &mut self,
        name: &str,
        summary: &str,
        build: impl Fn(&toml::Table) -> Result<Box<dyn Controller>, E> + Send + Sync + 'static,
    ) -> Result<(), RegistryError> {
        if name.is_empty() || name.contains(|c: char| c.is_whitespace() || c == ',') {
            return Err(RegistryError::BadName(name.into()));
        }
        if self.find(name).is_some() {
            return Err(RegistryError::Taken(name.into()));
        }
        self.entries.push(Registered {
            name: name.into(),
            summary: summary.into(),
            build: Arc::new(move |t: &toml::Table| build(t).map_err(Into::into)),
            checked_at_compile: false,
        });
        Ok(())
    }

    /// Every registered controller, in registration order.
    pub fn entries(&self) -> &[Registered] {
        &self.entries
    }

    /// The controller registered as `name`, `None` if there is none.
    pub fn find(&self, name: &str) -> Option<&Registered> {
        self.entries.iter().find(|e| e.name == name)
    }

    /// The registered names, comma-separated, in registration order.
    pub fn names(&self) -> String {
        self.entries
            .iter()
            .map(|e| e.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Builds controller `name` (default: the spec's kind) with its parameters from the spec.
    ///
    /// ```
    /// use flotilla::control::registry::{Registry, RegistryError};
    /// use flotilla::world::ControllerSpec;
    ///
    /// let registry = Registry::builtin();
    /// let mut spec = ControllerSpec {
    ///     kind: "formation_pd".into(),
    ///     params: Default::default(),
    ///     belief: Default::default(),
    /// };
    /// assert!(registry.build(&spec, Some("formation_pd")).is_ok());
    /// let e = registry.build(&spec, Some("nope")).err().unwrap();
    /// assert!(matches!(e, RegistryError::Unknown { .. }));
    /// // parameters are checked by the controller's constructor, and named
    /// spec.params.insert("formation_pd".into(), toml::toml! { omega_n = -1.0 });
    /// let e = registry.build(&spec, Some("formation_pd")).err().unwrap();
    /// assert!(e.to_string().starts_with("formation_pd: omega_n"), "{e}");
    /// ```
    pub fn build(
        &self,
        spec: &ControllerSpec,
        name: Option<&str>,
    ) -> Result<Box<dyn Controller>, RegistryError> {
        let name = name.unwrap_or(&spec.kind);
        let e = self.find(name).ok_or_else(|| RegistryError::Unknown {
            name: name.into(),
            known: self.names(),
        })?;
        let empty = toml::Table::new();
        e.build(spec.params.get(name).unwrap_or(&empty))
            .map_err(|source| RegistryError::Params {
                controller: name.into(),
                source,
            })
    }
}

/// A world's controller section is judged against the registry it is run with, so a world may
/// name a controller that user code registered.
impl ControllerCatalog for Registry {
    fn check(&self, spec: &ControllerSpec) -> Vec<(String, String)> {
        let mut out = Vec::new();
        if self.find(&spec.kind).is_none() {
            out.push((
                "controller.kind".into(),
                format!(
                    "unknown controller `{}` (known: {})",
                    spec.kind,
                    self.names()
                ),
            ));
        }
        for (name, table) in &spec.params {
            match self.find(name) {
                None => out.push((
                    format!("controller.params.{name}"),
                    format!(
                        "parameters for an unknown controller `{name}` (known: {})",
                        self.names()
                    ),
                )),
                Some(e) => {
                    if let Err(m) = e.build(table) {
                        out.push((format!("controller.params.{name}"), m.0));
                    }
                }
            }
        }
        out
    }

    /// The world's controller, and every controller with a parameter table, built and reset
    /// against the model. The world's own controller refusing the world is a broken rule (the
    /// run would end `controller_failed` at its first tick); another controller only when its
    /// table is what it refuses (it accepts the world at its defaults): `cable_angles = [0.1]`
    /// for two vehicles, not a world that controller cannot tow at all (a comparison or a
    /// suite records that as a failed run).
    fn check_model(&self, model: &Model) -> Vec<(String, String)> {
        let spec = &model.world().controller;
        let empty = toml::Table::new();
        let refusal = |name: &str, table: &toml::Table| -> Option<String> {
            let e = self.find(name).filter(|e| e.checked_at_compile)?;
            let mut c = e.build(table).ok()?; // a table it cannot build from: `check`'s
            c.reset(model.plant_info(), model.world().simulation.seed)
                .err()
                .map(|m| m.0)
        };
        let mut out = Vec::new();
        let field = |name: &str| format!("controller.params.{name}");
        let own = spec.params.get(&spec.kind);
        if let Some(m) = refusal(&spec.kind, own.unwrap_or(&empty)) {
            let at = if own.is_some() {
                field(&spec.kind)
            } else {
                "controller.kind".to_string()
            };
            out.push((at, format!("`{}` refuses this world: {m}", spec.kind)));
        }
        for (name, table) in spec.params.iter().filter(|(n, _)| **n != spec.kind) {
            if let Some(m) = refusal(name, table) {
                if refusal(name, &empty).is_none() {
                    out.push((
                        field(name),
                        format!("`{name}` refuses these parameters: {m}"),
                    ));
                }
            }
        }
        out
    }
}

/// The bundled controllers.
pub fn entries() -> &'static [Entry] {
    BUILTIN
}

/// Builds a bundled controller (see [`Registry::build`]); a user's registry builds its own.
pub fn build(
    spec: &ControllerSpec,
    name: Option<&str>,
) -> Result<Box<dyn Controller>, RegistryError> {
    Registry::builtin().build(spec, name)
}
