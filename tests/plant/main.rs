//! The plants against physics: cables, contacts, drag, forces, a steady tow, thrusters, added mass,
//! currents, waves, wind, obstacles, gusts, faults, model mismatch, tension precision, the monitors of
//! physical sanity and the ideal plant itself.
//!
//! One test binary of several modules (a binary per file cost a link each); each module
//! opens with the contract it pins. Shared helpers are in `tests/support` and `tests/common`.

#[path = "../support/mod.rs"]
mod support;

mod actuators;
mod added_mass;
mod chain_implicit;
mod chain_physics;
mod chain_tow;
mod contacts;
mod currents;
mod faults;
mod gusts;
mod ideal_plant;
mod model_mismatch;
mod monitors;
mod obstacles;
mod plant_cables;
mod plant_drag;
mod plant_forces;
mod plant_steady_tow;
mod sea_log;
mod tension_precision;
mod waves;
mod wind;
