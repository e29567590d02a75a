//! The sweep spec and suite files (see the formats in [`crate::sweep`]): strict parsing with
//! every rule located at its line, the families of parameter axes, the run enumeration and the
//! seed streams.
//!
//! This file owns the types: the specs as written in the files ([`Spec`], [`SuiteSpec`] and
//! their tables), the checked [`Plan`] with its [`Family`]s and [`Param`]s, a run's [`RunId`],
//! the limits and the [`SpecError`]. Reading a text and locating a rule at its line is in
//! `locate`, the rules that make a [`Plan`] of a spec in `check`, and the plan's run
//! enumeration, parameter values and seed streams in `enumeration`.

mod check;
mod enumeration;
mod locate;

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

pub use crate::input::strict::Problem;

pub use check::linspace;

/// A sweep spec, as written in the TOML file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Optional label (default: the spec file's stem).
    #[serde(default)]
    pub name: Option<String>,
    /// The base world, relative to the spec file.
    pub world: String,
    /// Overrides applied to every run, before the parameters (`run --set` syntax).
    #[serde(default)]
    pub set: Vec<String>,
    /// Registry names of the controllers; every one runs every cell, draw and seed.
    pub controllers: Vec<String>,
    /// World seeds (replicates) per cell, draw and controller.
    #[serde(default = "one")]
    pub seeds: u64,
    /// The sweep seed every world seed and random draw derives from.
    #[serde(default)]
    pub seed: u64,
    /// Random draws per grid cell (only with random parameters).
    #[serde(default = "one")]
    pub draws: u64,
    #[serde(default)]
    pub success: Success,
    /// The parameters, in column order.
    #[serde(default, rename = "param")]
    pub params: Vec<ParamSpec>,
}

fn one() -> u64 {
    1
}

/// What counts as a successful run. Always required: termination `completed` and no broken
/// cable; the bounds are strict (`<`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Success {
    /// Bound on `tracking_rms_settled_m` (m).
    #[serde(default = "default_rms")]
    pub settled_rms_max: f64,
    /// Optional bound on `slack_fraction_settled`.
    #[serde(default)]
    pub slack_fraction_settled_max: Option<f64>,
    /// Optional bound on `tracking_max_settled_m` (m).
    #[serde(default)]
    pub settled_max_error_max: Option<f64>,
    /// Optional bound on `peak_tension_n` (N).
    #[serde(default)]
    pub peak_tension_max: Option<f64>,
}

fn default_rms() -> f64 {
    0.05
}

impl Default for Success {
    fn default() -> Self {
        Success {
            settled_rms_max: default_rms(),
            slack_fraction_settled_max: None,
            settled_max_error_max: None,
            peak_tension_max: None,
        }
    }
}

impl Success {
    /// The criterion in words, for summary.md.
    pub fn describe(&self) -> String {
        let mut s = format!(
            "termination `completed`, no cable broken, settled RMS < {} m",
            self.settled_rms_max
        );
        for (what, b) in [
            ("settled slack fraction", self.slack_fraction_settled_max),
            ("settled max error (m)", self.settled_max_error_max),
            ("peak tension (N)", self.peak_tension_max),
        ] {
            if let Some(b) = b {
                s += &format!(", {what} < {b}");
            }
        }
        s
    }

    /// Whether a run's metrics meet the criterion.
    pub fn judge(&self, m: &crate::metrics::Metrics) -> bool {
        self.judge_figures(&Judged {
            completed: m.termination == crate::metrics::Termination::Completed,
            cable_breaks: m.cable_breaks,
            tracking_rms_settled_m: m.tracking_rms_settled_m,
            slack_fraction_settled: m.slack_fraction_settled,
            tracking_max_settled_m: m.tracking_max_settled_m,
            peak_tension_n: m.peak_tension_n,
        })
    }

    /// Whether a run with these figures meets the criterion (`merge` re-judges the rows of
    /// results.csv with it).
    pub fn judge_figures(&self, f: &Judged) -> bool {
        let below = |v: f64, b: Option<f64>| b.is_none_or(|b| v < b);
        f.completed
            && f.cable_breaks == 0
            && f.tracking_rms_settled_m < self.settled_rms_max
            && below(f.slack_fraction_settled, self.slack_fraction_settled_max)
            && below(f.tracking_max_settled_m, self.settled_max_error_max)
            && below(f.peak_tension_n, self.peak_tension_max)
    }
}

/// The figures of a run that [`Success`] judges (the metrics' fields of the same names).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judged {
    /// Whether the run's termination is `completed`.
    pub completed: bool,
    pub cable_breaks: u64,
    pub tracking_rms_settled_m: f64,
    pub slack_fraction_settled: f64,
    pub tracking_max_settled_m: f64,
    pub peak_tension_n: f64,
}

/// One `[[param]]` table: a name, the keys it sets, an optional template, and exactly one of
/// `values`, `linspace`, `uniform`, `normal`, `log_uniform`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamSpec {
    /// The CSV column and axis label.
    pub name: String,
    #[serde(default)]
    pub key: Option<String>,
    #[serde(default)]
    pub keys: Vec<String>,
    /// TOML text in which every `{}` is replaced by the value.
    #[serde(default)]
    pub template: Option<String>,
    #[serde(default)]
    pub values: Option<Vec<toml::Value>>,
    #[serde(default)]
    pub linspace: Option<Linspace>,
    #[serde(default)]
    pub uniform: Option<Bounds>,
    #[serde(default)]
    pub normal: Option<NormalSpec>,
    #[serde(default)]
    pub log_uniform: Option<Bounds>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Linspace {
    pub start: f64,
    pub stop: f64,
    pub num: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    pub low: f64,
    pub high: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalSpec {
    pub mean: f64,
    pub std: f64,
}

/// How a parameter's values come about.
#[derive(Debug, Clone, PartialEq)]
pub enum Axis {
    /// A grid axis: these values, in order.
    Grid(Vec<toml::Value>),
    Uniform(Bounds),
    Normal(NormalSpec),
    LogUniform(Bounds),
}

/// A parameter ready to use.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub name: String,
    pub keys: Vec<String>,
    pub template: Option<String>,
    pub axis: Axis,
    /// Where the parameter is written (`file:line:col`, or the file when not parsed from text).
    pub at: String,
}

impl Param {
    /// Whether the parameter sets the team size ([`TEAM_KEY`]).
    pub fn is_team(&self) -> bool {
        self.keys.iter().any(|k| k == TEAM_KEY)
    }

    /// The `key=value` overrides for one value.
    pub fn overrides(&self, v: &toml::Value) -> Vec<String> {
        let text = toml_text(v);
        let rendered = match &self.template {
            Some(t) => t.replace("{}", &text),
            None => text,
        };
        self.keys
            .iter()
            .map(|k| format!("{k}={rendered}"))
            .collect()
    }
}

/// A value as TOML text (floats in Rust's shortest round-trip form).
pub fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => format!("{f:?}"),
        other => other.to_string(),
    }
}

/// A value as a CSV cell.
pub fn csv_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.replace([',', '\n'], ";"),
        other => toml_text(other),
    }
}

/// One run of the enumeration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunId {
    pub index: u64,
    pub cell: u64,
    pub draw: u64,
    pub replicate: u64,
    pub controller: usize,
}

/// A suite file: several families of scenarios, each a base world with its own overrides and
/// parameter axes, run for the same controllers, seeds and success rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuiteSpec {
    /// Optional label (default: the file's stem).
    #[serde(default)]
    pub name: Option<String>,
    /// Registry names of the controllers; every one runs every scenario, draw and seed.
    pub controllers: Vec<String>,
    /// World seeds (replicates) per scenario, draw and controller.
    #[serde(default = "one")]
    pub seeds: u64,
    /// The suite seed every world seed and random draw derives from.
    #[serde(default)]
    pub seed: u64,
    /// Random draws per scenario (only with random parameters).
    #[serde(default = "one")]
    pub draws: u64,
    #[serde(default)]
    pub success: Success,
    /// The families, in scenario order.
    #[serde(default, rename = "family")]
    pub families: Vec<FamilySpec>,
}

/// One `[[family]]` of a suite: its scenarios are the grid of its parameter axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FamilySpec {
    /// The family's label (letters, digits, `_`, `-`).
    pub name: String,
    /// The base world, relative to the suite file.
    pub world: String,
    /// Overrides for every scenario of the family, before the parameters.
    #[serde(default)]
    pub set: Vec<String>,
    #[serde(default, rename = "param")]
    pub params: Vec<ParamSpec>,
    /// What counts as success in this family (`[family.success]`), in place of the suite's
    /// `[success]`: a family at another scale than the others (a harbour beside a tank) needs
    /// its own bounds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub success: Option<Success>,
}

/// What a plan was read from, as kept in the manifest (`sweep.json` or `suite.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Source {
    Sweep(Spec),
    Suite(SuiteSpec),
}

/// The key of a parameter that sets the team size N: the base world's first vehicle replicated
/// at the controllers' default cable angles, before every other override (the world loader's
/// override, [`crate::world::TEAM_KEY`]).
pub use crate::world::TEAM_KEY;
/// The largest team a `team.size` parameter may ask for (the loader's bound).
pub const MAX_TEAM: i64 = crate::world::MAX_TEAM as i64;

/// Worlds (grid cells × draws) of a sweep: every one is compiled before the first run and kept.
pub const MAX_WORLDS: u64 = 100_000;
/// Runs of a sweep (worlds × seeds × controllers): each is a results.csv row (≈ 1 kB), and the
/// rows are read back and sorted in memory at the end.
pub const MAX_RUNS: u64 = 1_000_000;

/// A parsed, checked sweep or suite: its families of cells (a sweep is one family), the run
/// enumeration and the seed streams. Needs no world.
#[derive(Debug, Clone)]
pub struct Plan {
    pub source: Source,
    pub spec_file: PathBuf,
    pub name: String,
    pub controllers: Vec<String>,
    pub seeds: u64,
    pub seed: u64,
    pub draws: u64,
    pub success: Success,
    pub families: Vec<Family>,
    /// Cells of all families; family `f` holds cells `first_cell .. first_cell + cells`.
    pub cells: u64,
}

/// One family of cells: a base world, its overrides and its parameter axes.
#[derive(Debug, Clone)]
pub struct Family {
    pub name: String,
    /// The base world as written (relative to the spec file).
    pub world: String,
    pub set: Vec<String>,
    pub params: Vec<Param>,
    /// Positions in `params` of the grid parameters (Cartesian product, last fastest).
    pub grid: Vec<usize>,
    pub cells: u64,
    /// The plan-wide number of the family's first cell.
    pub first_cell: u64,
    /// The family's path in the file (`family[2]`; empty for a sweep) and where it is
    /// (`file:line:col`, or the file when not parsed from text).
    pub path: String,
    pub at: String,
    /// The family's own success criterion, if it states one (else the plan's).
    pub success: Option<Success>,
}

/// A sweep spec or suite the sweep refuses: every problem of the file at once, each with its
/// `file:line:col`, field and rule (the world loader's [`Problem`]).
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("{}", self.message())]
#[diagnostic(code(flotilla::bad_spec))]
pub struct SpecError {
    /// The spec or suite file's path.
    pub file: String,
    /// Every broken rule, in the order found (syntax and types first, then the plan's rules).
    #[related]
    pub problems: Vec<Problem>,
}

impl SpecError {
    pub(crate) fn new(file: &str, problems: Vec<Problem>) -> SpecError {
        SpecError {
            file: file.to_string(),
            problems,
        }
    }

    /// One problem as itself; several as a count and one line each.
    fn message(&self) -> String {
        match self.problems.as_slice() {
            [one] => one.to_string(),
            all => {
                let lines: String = all.iter().map(|p| format!("\n  {p}")).collect();
                format!("{}: {} problems:{lines}", self.file, all.len())
            }
        }
    }
}
