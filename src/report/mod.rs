//! Reports: figures, replays and exports built from run outputs.

pub mod fig2;
pub mod heatmap;
pub mod mcap;
pub mod replay;
pub mod runlog;
