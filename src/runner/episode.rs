//! Setting a run up: the [`PlantKind`] that simulates a model, the [`Episode`] (seed,
//! controller, run length, plant) that varies between runs of one model, and the
//! [`SetupError`] of an episode that cannot start.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::Runner;
use crate::control::registry::Registry;
use crate::ideal::IdealPlant;
use crate::physics::RapierPlant;
use crate::plant::Plant;
use crate::world::{Model, WorldError};

/// Which plant simulates a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantKind {
    /// Rigid hulls, rope joints, drag and walls in Rapier.
    #[default]
    Rapier,
    /// The reduced model the geometric controller assumes (no sway, taut cables).
    Ideal,
}

impl PlantKind {
    /// Both plants, Rapier first.
    pub const ALL: [PlantKind; 2] = [PlantKind::Rapier, PlantKind::Ideal];

    /// The plant's name (`rapier`, `ideal`), as the world file and the command line give it.
    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Rapier => "rapier",
            PlantKind::Ideal => "ideal",
        }
    }

    /// The plant of `model`; the ideal plant refuses worlds it cannot represent.
    pub fn build(self, model: &Model) -> Result<Box<dyn Plant>, SetupError> {
        Ok(match self {
            PlantKind::Rapier => Box::new(RapierPlant::new(model)),
            PlantKind::Ideal => {
                Box::new(IdealPlant::new(model).map_err(|e| SetupError::Plant(e.to_string()))?)
            }
        })
    }
}

/// A plant name that is not `rapier` or `ideal`.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown plant `{0}` (known: rapier, ideal)")]
pub struct UnknownPlant(pub String);

impl std::str::FromStr for PlantKind {
    type Err = UnknownPlant;
    fn from_str(s: &str) -> Result<Self, UnknownPlant> {
        PlantKind::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| UnknownPlant(s.to_string()))
    }
}

/// Why an episode could not start: all of them are bad input.
#[derive(Debug, Error)]
pub enum SetupError {
    /// The world with the episode's settings breaks a rule (every problem in the message).
    #[error("{}", problems(.0))]
    World(#[from] WorldError),
    /// The controller cannot be built (unknown name, bad parameters).
    #[error("controller: {0}")]
    Controller(#[from] crate::control::registry::RegistryError),
    /// The chosen plant cannot represent the world.
    #[error("{0}")]
    Plant(String),
}

/// A world error's problems on one line, each with its file, line, field and rule.
fn problems(e: &WorldError) -> String {
    let all: Vec<String> = e.problems.iter().map(|p| p.to_string()).collect();
    all.join("; ")
}

/// What varies between runs of one model: the seed, the controller, the run length and the
/// plant. [`Episode::of`] gives the world's own choices.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    /// The run's random seed (sensor noise, the current, gusts and the controller's `reset` draw
    /// from it).
    pub seed: u64,
    /// Registry name of the controller.
    pub controller: String,
    /// Run length (s).
    pub duration: f64,
    /// The plant that simulates the run.
    pub plant: PlantKind,
}

impl Episode {
    /// The episode the world file describes (its seed, controller and duration; Rapier).
    pub fn of(model: &Model) -> Self {
        let w = model.world();
        Episode {
            seed: w.simulation.seed,
            controller: w.controller.kind.clone(),
            duration: w.simulation.duration,
            plant: PlantKind::Rapier,
        }
    }

    /// The model this episode runs: `model` itself when the episode is the world's own, else
    /// the world with the episode's seed, controller and duration compiled again, so every
    /// rule (fault times within the run, the reference long enough, ...) holds for it too.
    pub fn model(&self, model: &Model, registry: &Registry) -> Result<Model, WorldError> {
        let w = model.world();
        if w.simulation.seed == self.seed
            && w.controller.kind == self.controller
            && w.simulation.duration == self.duration
        {
            return Ok(model.clone());
        }
        let mut w = w.clone();
        w.simulation.seed = self.seed;
        w.simulation.duration = self.duration;
        w.controller.kind.clone_from(&self.controller);
        Model::compile(&w, registry)
    }

    /// A runner for this episode: the model with its settings, the plant and the controller
    /// built from the registry (with the world's parameters for it).
    pub fn runner(&self, model: &Model, registry: &Registry) -> Result<Runner, SetupError> {
        let m = self.model(model, registry)?;
        let ctrl = registry
            .build(&m.world().controller, None)
            .map_err(SetupError::Controller)?;
        let plant = self.plant.build(&m)?;
        Ok(Runner::with_plant(&m, plant, ctrl))
    }
}
