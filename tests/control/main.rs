//! The controllers: the contract every registered controller meets (and the crate's
//! layering), failing controllers, the geometric controller on both plants, slack and drift
//! recovery, the paper-tank run and determinism.
//!
//! One test binary of several modules (a binary per file cost a link each); each module
//! opens with the contract it pins. Shared helpers are in `tests/support` and `tests/common`.

#[path = "../counting_alloc/mod.rs"]
mod counting_alloc;
#[path = "../support/mod.rs"]
mod support;

mod chain_lines;
mod controller_contract;
mod controller_failure;
mod current_push;
mod current_rejection;
mod current_snaps;
mod determinism;
mod geometric_ideal;
mod geometric_rapier;
mod heavy_lines;
mod hull_clearance;
mod late_diagnostics;
mod latency;
mod load_drift;
mod mpc;
mod mpc_regroup;
mod reference_governor;
mod run_paper_tank;
mod scale_free_defaults;
mod slack_recovery;
mod slack_start;
mod stern_lines;
mod thrust_lag;
