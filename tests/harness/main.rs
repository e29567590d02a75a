//! The harnesses and outputs: compare and the user-controller example, what a chain cable logs, sweeps and their
//! specs, scenario suites and their scorecards, bench and its scene, the Fig. 2 panels, the replay page, MCAP, the exit code of a stopped run, and the Gymnasium task in the core.
//!
//! One test binary of several modules (a binary per file cost a link each); each module
//! opens with the contract it pins. Shared helpers are in `tests/support` and `tests/common`.

#[path = "../common/mod.rs"]
mod common;
#[path = "../support/mod.rs"]
mod support;
#[path = "../support/task_rollout.rs"]
mod task_rollout;

mod bench_cli;
mod bench_scene;
mod chain_outputs;
mod compare_and_example;
mod external_stepping;
mod family_success;
mod mcap_export;
mod replay;
mod report_fig2;
mod run_dirs;
mod run_stopped;
mod suite;
mod sweep;
mod sweep_spec;
mod task;
mod task_bounds;
mod task_start;
