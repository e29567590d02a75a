//! The `sweep.json` (or a suite's `suite.json`) manifest: what spec (and hash) and shard wrote
//! a sweep directory, its run counts, and for a merge the directories merged. Written with its keys in alphabetical order;
//! read back to check a resume or a merge.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::spec::{Plan, Source};
use super::{io_err, Shard, SweepError};

/// The contents of `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Manifest {
    pub(crate) spec_file: String,
    /// The hash of the spec with the base world's text.
    pub(crate) spec_hash: String,
    pub(crate) spec: Source,
    pub(crate) name: String,
    pub(crate) cells: u64,
    pub(crate) runs_total: u64,
    /// `None` for an unsharded sweep (and a merge).
    pub(crate) shard: Option<Shard>,
    pub(crate) runs_in_shard: u64,
    pub(crate) skipped_existing: u64,
    pub(crate) executed: u64,
    /// Whether every run of the shard is in `results.csv`.
    pub(crate) complete: bool,
    pub(crate) crate_version: String,
    /// A merge's input directories.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) merged_from: Option<Vec<String>>,
}

impl Manifest {
    /// The manifest of `plan`; `counts` are (total, in shard, skipped, executed).
    pub(crate) fn new(
        plan: &Plan,
        hash: &str,
        shard: Option<Shard>,
        counts: (u64, u64, u64, u64),
        complete: bool,
    ) -> Manifest {
        let (total, in_shard, skipped, executed) = counts;
        Manifest {
            spec_file: plan.spec_file.display().to_string(),
            spec_hash: hash.to_string(),
            spec: plan.source.clone(),
            name: plan.name.clone(),
            cells: plan.cells,
            runs_total: total,
            shard,
            runs_in_shard: in_shard,
            skipped_existing: skipped,
            executed,
            complete,
            crate_version: env!("CARGO_PKG_VERSION").to_string(),
            merged_from: None,
        }
    }

    /// Writes it as pretty JSON with sorted keys (through a `serde_json::Value`, whose maps
    /// are sorted), the spec's too.
    pub(crate) fn write(&self, path: &Path) -> Result<(), SweepError> {
        let v = serde_json::to_value(self).expect("a manifest serializes");
        std::fs::write(path, serde_json::to_string_pretty(&v).expect("json") + "\n")
            .map_err(io_err("cannot write", path))
    }

    /// The manifest's file name: `suite.json` for a suite, else `sweep.json`.
    pub(crate) fn file_name(plan: &Plan) -> &'static str {
        if plan.is_suite() {
            "suite.json"
        } else {
            "sweep.json"
        }
    }

    /// The manifest in `dir`, if it has a `sweep.json` or a `suite.json`.
    pub(crate) fn read(dir: &Path) -> Result<Option<Manifest>, SweepError> {
        let Some(p) = ["sweep.json", "suite.json"]
            .iter()
            .map(|f| dir.join(f))
            .find(|p| p.exists())
        else {
            return Ok(None);
        };
        let text = super::read_input(&p, "sweep manifest", crate::input::TEXT_MAX_BYTES)?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| SweepError::Bad(format!("{}: not a sweep manifest: {e}", p.display())))
    }
}
