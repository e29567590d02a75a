//! Reports: figures and summaries built from run outputs.

pub mod fig2;
pub mod heatmap;
