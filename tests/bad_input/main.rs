//! World files and command lines that break a rule: every bad input is exit 2 with
//! its file, line, field and rule (never a panic), sizes that drive memory or time are refused
//! before any work, the loader and the whole command line survive random mutations, and every
//! bundled world compiles and round-trips.
//!
//! One test binary of several modules (a binary per file cost a link each); each module
//! opens with the contract it pins. Shared helpers are in `tests/support` and `tests/common`.

#[path = "../common/mod.rs"]
mod common;

mod bad_cable_length;
mod bad_cable_too_long;
mod bad_control_period;
mod bad_dropout;
mod bad_dt;
mod bad_faults;
mod bad_many_errors;
mod bad_missing_key;
mod bad_monitors;
mod bad_negative_drag;
mod bad_noise;
mod bad_non_finite;
mod bad_non_positive;
mod bad_outside_tank;
mod bad_overlap;
mod bad_spec_every_problem;
mod bad_suite;
mod bad_syntax;
mod bad_thruster_limits;
mod bad_unknown_key;
mod bad_unknown_name;
mod bad_wrong_type;
mod cli_fuzz;
mod loader_fuzz;
mod resource_limits;
mod second_campaign;
mod set_keys;
mod silently_accepted;
mod worlds;
