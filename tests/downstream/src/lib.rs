//! An embedder of flotilla's core: nothing of its own; its tests use the simulator as a
//! library (see `tests/mpc_tick.rs`).
