//! The paper's geometry and the references: the corrected model's identities and errata,
//! the KKT DAE, the closed-loop trajectories, the reference trajectories and the tension
//! allocation.
//!
//! One test binary of several modules (a binary per file cost a link each); each module
//! opens with the contract it pins. Shared helpers are in `tests/support` and `tests/common`.
#[path = "../support/mod.rs"]
mod support;

mod allocation;
mod geometry_errata;
mod geometry_identities;
mod geometry_kkt;
mod geometry_trajectories;
mod trajectory;
