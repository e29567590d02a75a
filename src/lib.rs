//! flotilla: a simulator in which a team of autonomous surface vehicles tows one floating load
//! on cables that can go slack, for testing towing controllers against dynamics they do not
//! model. See `README.md` for the workflow and `docs/` for the model.
//!
//! Layers, each using only those below it: `cli` → `runner` → (`physics`, `sensing`,
//! `actuation`, `control`, `metrics`, `record`) → (`plant`, `hydro`, `trajectory`) → `world`.

pub mod actuation;
pub mod bench;
pub mod cli;
pub mod compare;
pub mod control;
pub mod disturbance;
pub mod geometry;
pub mod hydro;
pub mod ideal;
pub mod metrics;
pub mod physics;
pub mod plant;
pub mod record;
pub mod report;
pub mod runner;
pub mod sensing;
pub mod sweep;
pub mod trajectory;
pub mod water;
pub mod world;
