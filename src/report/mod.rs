//! Reports: figures, replays and exports built from run outputs (the `report` feature; the
//! run-log reader they share is the core's [`crate::runlog`]).

pub mod error;
pub mod fig2;
pub mod heatmap;
pub mod mcap;
pub mod overlay;
pub mod plot;
pub mod replay;
