//! flotilla: a simulator in which a team of autonomous surface vehicles tows one floating load
//! on cables that can go slack, for testing towing controllers against dynamics they do not
//! model. See `README.md` for the workflow and `docs/` for the model.
//!
//! Data flow: a world file (plus `--set` overrides) is read into a [`world::World`], the
//! editable spec; [`world::Model::compile`] checks it against every rule, the controller
//! section against a [`control::registry::Registry`] (bundled and user controllers alike), and
//! folds it into an immutable [`world::Model`]. A [`runner::Episode`] (seed, controller,
//! duration, plant) makes a [`runner::Runner`], the mutable data of one run, whose
//! [`runner::Observer`]s (the log writer, ...) see every log-rate frame;
//! [`rundir::write_run`] is the one call that writes a run directory.
//!
//! # A run in five lines
//!
//! Load a world, compile it against the bundled controllers, and run its own episode (its
//! seed, controller and duration, on Rapier):
//!
//! ```
//! use flotilla::control::registry::Registry;
//! use flotilla::runner::Episode;
//! use flotilla::world::Model;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
//! let short = ["simulation.duration=1.0".into(), "simulation.settle_time=0.5".into()];
//! let registry = Registry::builtin();
//! let model = Model::load(path.as_ref(), &short, &registry)?;
//! let metrics = Episode::of(&model)
//!     .runner(&model, &registry)?
//!     .run(None::<std::io::Sink>)?;
//! assert_eq!(metrics.termination.as_str(), "completed");
//! assert!(metrics.tracking_rms_m < 0.1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Stepping without a controller
//!
//! A caller that computes the commands itself (an RL policy, a controller in another
//! language) steps a runner that has no controller: stop at each control tick, read the
//! observation, hand over the tick's command.
//!
//! ```
//! use flotilla::control::{registry::Registry, Wrench};
//! use flotilla::runner::{PlantKind, Runner};
//! use flotilla::world::Model;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
//! let short = ["simulation.duration=0.5".into(), "simulation.settle_time=0.25".into()];
//! let model = Model::load(path.as_ref(), &short, &Registry::builtin())?;
//! let mut runner = Runner::without_controller(&model, PlantKind::Rapier.build(&model)?);
//! let mut ticks = 0;
//! while runner.advance_to_tick() {
//!     let obs = runner.observation();
//!     // pull gently towards the reference, whatever the measurements say
//!     let pull = if obs.reference.speed > 0.0 { 0.01 } else { 0.0 };
//!     let command = vec![Wrench { force: pull, torque: 0.0 }; model.vehicle_count()];
//!     ticks += 1;
//!     if !runner.apply_tick(&command) {
//!         break;
//!     }
//! }
//! assert_eq!(ticks, model.steps().div_ceil(model.control_every()));
//! assert!(runner.termination().is_none(), "the run reached its duration");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Layers, bottom first; each uses only layers below it (pinned by
//! `tests/control/controller_contract.rs`, which fails on an upward `use` or an import circle):
//!
//! 1. `input`: the one reader of user-named files (regular files only, size-limited);
//!    `geometry`, `trajectory`: the paper's objects and references; `chain`: the lumped-mass
//!    cable's integrator (pure math)
//! 2. `world`: the spec, its loader and rules, the compiled `Model` and the `PlantInfo` it gives
//!    controllers
//! 3. `plant` (the plant interface, `Wrench`), `water`, `waves`, `wind`, `hydro`, `disturbance`
//! 4. `physics` (the Rapier plant; the only module that imports rapier), `ideal`
//! 5. `control`: the controller boundary, the registry and the controllers
//! 6. `sensing`, `actuation`, `metrics`, `record` (the log schema and writer), `manifest`,
//!    `outdir`
//! 7. `runlog`: the one `log.csv` reader
//! 8. `report`: figures, replay, MCAP            (feature `report`)
//! 9. `runner`: the loop (steppable without a controller), episodes and observers
//! 10. `task`: the Gymnasium task over the controller-free runner (observation, action,
//!     reward, termination), which the Python environments wrap
//! 11. `rundir`: one run directory; `compare`, `bench`: many runs, step rates (feature `harness`)
//! 12. `sweep`: grids of runs and scenario suites with their scorecards (feature `harness`)
//! 13. `cli`: one file per command                (feature `cli`)
//!
//! # Cargo features
//!
//! The default feature `cli` builds the `flotilla` command line and everything it needs:
//! `harness` (compare, sweep, suite, bench: rayon, progress bars) and `report` (figures with
//! plotters, the HTML replay, MCAP). With `default-features = false` the crate is the simulator
//! core alone: world, model, plants, controllers, runner, metrics, the run log and run
//! directory (`rundir` then refuses plots, replay and MCAP with a typed error). The `mpc`
//! controller's patched QP solver (`vendor/clarabel`) is an ordinary path dependency, so it
//! reaches crates that depend on flotilla too.
//!
//! The Python bindings (`python/`, a workspace member built by maturin) sit on top: worlds,
//! runs, Python controllers through the [`control::Controller`] boundary, and Gymnasium
//! environments over [`task::Task`], the task on the runner's controller-free stepping
//! ([`runner::Runner::without_controller`], [`runner::Runner::advance_to_tick`]).

#[warn(missing_docs)]
pub mod actuation;
#[cfg(feature = "harness")]
pub mod bench;
#[warn(missing_docs)]
pub mod chain;
#[cfg(feature = "cli")]
pub mod cli;
#[cfg(feature = "harness")]
pub mod compare;
#[warn(missing_docs)]
pub mod control;
#[warn(missing_docs)]
pub mod disturbance;
#[warn(missing_docs)]
pub mod geometry;
#[warn(missing_docs)]
pub mod hydro;
#[warn(missing_docs)]
pub mod ideal;
#[warn(missing_docs)]
pub mod input;
#[warn(missing_docs)]
pub mod manifest;
#[warn(missing_docs)]
pub mod metrics;
#[warn(missing_docs)]
pub mod outdir;
#[warn(missing_docs)]
pub mod physics;
#[warn(missing_docs)]
pub mod plant;
#[warn(missing_docs)]
pub mod record;
#[cfg(feature = "report")]
pub mod report;
#[warn(missing_docs)]
pub mod rundir;
#[warn(missing_docs)]
pub mod runlog;
#[warn(missing_docs)]
pub mod runner;
#[warn(missing_docs)]
pub mod sensing;
#[cfg(feature = "harness")]
pub mod sweep;
#[warn(missing_docs)]
pub mod task;
#[warn(missing_docs)]
pub mod trajectory;
#[warn(missing_docs)]
pub mod water;
#[warn(missing_docs)]
pub mod waves;
#[warn(missing_docs)]
pub mod wind;
#[warn(missing_docs)]
pub mod world;
