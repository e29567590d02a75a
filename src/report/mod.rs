//! Reports: figures, replays and exports built from run outputs.

pub mod error;
pub mod fig2;
pub mod heatmap;
pub mod mcap;
pub mod overlay;
pub mod plot;
pub mod replay;
pub mod runlog;
