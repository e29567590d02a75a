//! The sweep spec and suite files (see the formats in [`crate::sweep`]): strict parsing with
//! every rule located at its line, the families of parameter axes, the run enumeration and the
//! seed streams.

use std::path::{Path, PathBuf};

use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::Distribution;
use serde::{Deserialize, Serialize};

use crate::control::registry::Registry;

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
        let below = |v: f64, b: Option<f64>| b.is_none_or(|b| v < b);
        m.termination == crate::metrics::Termination::Completed
            && m.cable_breaks == 0
            && m.tracking_rms_settled_m < self.settled_rms_max
            && below(m.slack_fraction_settled, self.slack_fraction_settled_max)
            && below(m.tracking_max_settled_m, self.settled_max_error_max)
            && below(m.peak_tension_n, self.peak_tension_max)
    }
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
}

/// What a plan was read from, as kept in the manifest (`sweep.json` or `suite.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Source {
    Sweep(Spec),
    Suite(SuiteSpec),
}

/// The key of a parameter that sets the team size N: the base world's first vehicle replicated
/// at the controllers' default cable angles, before every other override.
pub const TEAM_KEY: &str = "team.size";
/// The largest team a `team.size` parameter may ask for.
pub const MAX_TEAM: i64 = 128;

/// Worlds (grid cells × draws) of a sweep: every one is compiled before the first run and kept.
pub const MAX_WORLDS: u64 = 100_000;
/// Runs of a sweep (worlds × seeds × controllers): each is a results.csv row (≈ 1 kB), and the
/// rows are read back and sorted in memory at the end.
pub const MAX_RUNS: u64 = 1_000_000;

/// Streams with this bit set give the random draws; the others the world seeds.
const DRAW_STREAM: u64 = 1 << 63;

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
}

/// A spec the sweep refuses; the message names the file (and line) and the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct SpecError(pub String);

/// A broken rule: the TOML path it is located at, the field as named in the message, the rule.
struct Rule {
    path: String,
    field: String,
    rule: String,
}

fn rule(path: &str, field: &str, rule: String) -> Rule {
    Rule {
        path: path.into(),
        field: field.into(),
        rule,
    }
}

/// `file:line:col` of each TOML path of a parsed text (the file alone when not found).
struct Locate<'a> {
    file: String,
    text: &'a str,
    doc: Option<toml_edit::Document<String>>,
}

impl Locate<'_> {
    fn at(&self, path: &str) -> String {
        let span = self
            .doc
            .as_ref()
            .and_then(|d| crate::world::span_in(d.as_item(), path));
        match span {
            Some(s) => {
                let (l, c) = crate::world::line_col(self.text, s.start);
                format!("{}:{l}:{c}", self.file)
            }
            None if self.doc.is_some() => format!("{}:1:1", self.file),
            None => self.file.clone(),
        }
    }

    fn error(&self, r: Rule) -> SpecError {
        SpecError(format!("{}: {}: {}", self.at(&r.path), r.field, r.rule))
    }
}

impl Plan {
    /// Reads and checks a sweep spec file.
    pub fn load(path: &Path, registry: &Registry) -> Result<Plan, SpecError> {
        let text = read(path, "sweep spec")?;
        Plan::parse(&text, path, registry)
    }

    /// Reads and checks a suite file.
    pub fn load_suite(path: &Path, registry: &Registry) -> Result<Plan, SpecError> {
        let text = read(path, "suite file")?;
        Plan::parse_suite(&text, path, registry)
    }

    /// Parses and checks sweep spec text; `path` names it in messages (and anchors `world`).
    pub fn parse(text: &str, path: &Path, registry: &Registry) -> Result<Plan, SpecError> {
        let (spec, at) = parse_toml::<Spec>(text, path)?;
        Plan::build(Source::Sweep(spec), path, registry, &at)
    }

    /// Parses and checks suite text; `path` names it in messages (and anchors the worlds).
    pub fn parse_suite(text: &str, path: &Path, registry: &Registry) -> Result<Plan, SpecError> {
        let (spec, at) = parse_toml::<SuiteSpec>(text, path)?;
        Plan::build(Source::Suite(spec), path, registry, &at)
    }

    /// Checks a parsed spec (also used for the copy kept in `sweep.json`); its controllers must
    /// be in `registry`.
    pub fn from_spec(spec: Spec, path: &Path, registry: &Registry) -> Result<Plan, SpecError> {
        Plan::from_source(Source::Sweep(spec), path, registry)
    }

    /// Checks a sweep or suite kept in a manifest.
    pub fn from_source(
        source: Source,
        path: &Path,
        registry: &Registry,
    ) -> Result<Plan, SpecError> {
        let at = Locate {
            file: path.display().to_string(),
            text: "",
            doc: None,
        };
        Plan::build(source, path, registry, &at)
    }

    /// Whether this plan is a suite (families) rather than a sweep.
    pub fn is_suite(&self) -> bool {
        matches!(self.source, Source::Suite(_))
    }

    fn build(source: Source, path: &Path, reg: &Registry, at: &Locate) -> Result<Plan, SpecError> {
        let stem = || {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "sweep".into())
        };
        let (name, controllers, seeds, seed, draws, success, families) = match &source {
            Source::Sweep(s) => {
                let name = s.name.clone().unwrap_or_else(stem);
                let f = FamilySpec {
                    name: name.clone(),
                    world: s.world.clone(),
                    set: s.set.clone(),
                    params: s.params.clone(),
                };
                (
                    name,
                    &s.controllers,
                    s.seeds,
                    s.seed,
                    s.draws,
                    &s.success,
                    vec![(String::new(), f)],
                )
            }
            Source::Suite(s) => {
                if s.families.is_empty() {
                    return Err(at.error(rule(
                        "family",
                        "family",
                        "the suite has no [[family]] (it needs at least one)".into(),
                    )));
                }
                let fams = s
                    .families
                    .iter()
                    .enumerate()
                    .map(|(i, f)| (format!("family[{i}]"), f.clone()))
                    .collect();
                let name = s.name.clone().unwrap_or_else(stem);
                (
                    name,
                    &s.controllers,
                    s.seeds,
                    s.seed,
                    s.draws,
                    &s.success,
                    fams,
                )
            }
        };
        let fail = |r: Rule| at.error(r);
        check_controllers(controllers, reg).map_err(fail)?;
        if seeds == 0 {
            return Err(fail(rule("seeds", "seeds", "must be ≥ 1".into())));
        }
        if draws == 0 {
            return Err(fail(rule("draws", "draws", "must be ≥ 1".into())));
        }
        let mut built: Vec<Family> = Vec::new();
        let mut cells = 0u64;
        for (fpath, f) in &families {
            if !fpath.is_empty() {
                let field = format!("{fpath} (`{}`)", f.name);
                if f.name.is_empty()
                    || !f
                        .name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
                {
                    return Err(fail(rule(
                        &format!("{fpath}.name"),
                        &field,
                        "name must be letters, digits, `_` or `-`".into(),
                    )));
                }
                if built.iter().any(|g| g.name == f.name) {
                    return Err(fail(rule(
                        &format!("{fpath}.name"),
                        &field,
                        format!("another family is already named `{}`", f.name),
                    )));
                }
            }
            let mut fam = family(fpath, f, at).map_err(fail)?;
            fam.first_cell = cells;
            cells = cells
                .checked_add(fam.cells)
                .ok_or_else(|| fail(rule("param", "param", "the grid is too large".into())))?;
            built.push(fam);
        }
        let random = built.iter().any(|f| f.grid.len() < f.params.len());
        if draws > 1 && !random {
            return Err(fail(rule(
                "draws",
                "draws",
                format!("is {draws} but no parameter is random"),
            )));
        }
        let worlds = cells.saturating_mul(draws);
        if worlds > MAX_WORLDS {
            return Err(fail(rule(
                "param",
                "param",
                format!(
                    "{cells} grid cells × {draws} draws = {worlds} worlds, more than the limit of \
                     {MAX_WORLDS} (each is compiled and kept in memory); split the sweep into \
                     several specs"
                ),
            )));
        }
        let runs = worlds
            .saturating_mul(seeds)
            .saturating_mul(controllers.len() as u64);
        if runs > MAX_RUNS {
            return Err(fail(rule(
                "seeds",
                "seeds",
                format!(
                    "{worlds} worlds × {seeds} seeds × {} controllers = {runs} runs, more than the \
                     limit of {MAX_RUNS} (results.csv is sorted in memory at the end); split the \
                     sweep into several specs",
                    controllers.len()
                ),
            )));
        }
        Ok(Plan {
            name,
            controllers: controllers.clone(),
            seeds,
            seed,
            draws,
            success: success.clone(),
            families: built,
            cells,
            spec_file: path.to_path_buf(),
            source,
        })
    }

    /// The path of a family's base world (relative to the spec file).
    pub fn world_path(&self, family: &Family) -> PathBuf {
        self.spec_file
            .parent()
            .unwrap_or(Path::new(""))
            .join(&family.world)
    }

    /// Runs in the whole plan: cells × draws × seeds × controllers.
    pub fn total_runs(&self) -> Option<u64> {
        self.cells
            .checked_mul(self.draws)?
            .checked_mul(self.seeds)?
            .checked_mul(self.controllers.len() as u64)
    }

    /// Run `index` of the enumeration: controller fastest, then replicate, draw, cell.
    pub fn run(&self, index: u64) -> RunId {
        let nc = self.controllers.len() as u64;
        let sample = index / nc;
        RunId {
            index,
            cell: sample / (self.seeds * self.draws),
            draw: sample / self.seeds % self.draws,
            replicate: sample % self.seeds,
            controller: (index % nc) as usize,
        }
    }

    /// The world seed of run `index`: the first word of ChaCha8 stream `index / controllers`
    /// of the sweep seed, so every controller of a sample meets the same world. Kept below 2^63
    /// so the seed fits a TOML integer: any run is reproduced by `flotilla run --seed`.
    pub fn world_seed(&self, index: u64) -> u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index / self.controllers.len() as u64);
        rng.next_u64() >> 1
    }

    /// The family of plan-wide `cell` and the cell's number within it.
    pub fn family_of(&self, cell: u64) -> (&Family, u64) {
        let f = self
            .families
            .iter()
            .rev()
            .find(|f| f.first_cell <= cell)
            .expect("cell 0 is in the first family");
        (f, cell - f.first_cell)
    }

    /// Every parameter's value in (cell, draw), in the family's order. Random parameters come
    /// from ChaCha8 stream 2^63 + cell·draws + draw of the sweep seed, drawn in spec order.
    pub fn values(&self, cell: u64, draw: u64) -> Vec<toml::Value> {
        let (fam, local) = self.family_of(cell);
        let pos = fam.cell_position(local);
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(DRAW_STREAM | (cell * self.draws + draw));
        let mut g = 0;
        fam.params
            .iter()
            .map(|p| match &p.axis {
                Axis::Grid(v) => {
                    g += 1;
                    v[pos[g - 1]].clone()
                }
                Axis::Uniform(b) => toml::Value::Float(
                    (b.low + (b.high - b.low) * rng.random::<f64>()).clamp(b.low, b.high),
                ),
                Axis::LogUniform(b) => {
                    let (a, z) = (b.low.ln(), b.high.ln());
                    toml::Value::Float(
                        (a + (z - a) * rng.random::<f64>())
                            .exp()
                            .clamp(b.low, b.high),
                    )
                }
                Axis::Normal(n) => toml::Value::Float(
                    rand_distr::Normal::new(n.mean, n.std)
                        .map(|d| d.sample(&mut rng))
                        .unwrap_or(n.mean),
                ),
            })
            .collect()
    }

    /// The overrides of (cell, draw): a `team.size=N` first when the family sets the team,
    /// then the family's `set`, then every other parameter's keys. Keys may hold `vehicles.*.`
    /// (every vehicle); the sweep expands them and the team size against the base world.
    pub fn overrides(&self, cell: u64, draw: u64) -> Vec<String> {
        let (fam, _) = self.family_of(cell);
        let values = self.values(cell, draw);
        let mut o: Vec<String> = fam
            .params
            .iter()
            .zip(&values)
            .filter(|(p, _)| p.is_team())
            .flat_map(|(p, v)| p.overrides(v))
            .collect();
        o.extend(fam.set.iter().cloned());
        for (p, v) in fam.params.iter().zip(&values) {
            if !p.is_team() {
                o.extend(p.overrides(v));
            }
        }
        o
    }

    /// A stable hash of the spec's meaning and the base worlds' texts (in family order): two
    /// outputs with the same hash come from the same sweep or suite.
    pub fn hash(&self, world_texts: &[String]) -> String {
        let json = serde_json::to_string(&self.source).expect("spec serializes");
        let mut parts: Vec<&[u8]> = vec![json.as_bytes()];
        parts.extend(world_texts.iter().map(|t| t.as_bytes()));
        format!("{:016x}", fnv1a(&parts))
    }
}

impl Family {
    /// The grid position of each grid parameter in the family's `cell` (last fastest).
    pub fn cell_position(&self, cell: u64) -> Vec<usize> {
        let mut rest = cell;
        let mut pos = vec![0; self.grid.len()];
        for (k, &i) in self.grid.iter().enumerate().rev() {
            let n = grid_len(&self.params[i]);
            pos[k] = (rest % n) as usize;
            rest /= n;
        }
        pos
    }

    /// The grid values of a grid parameter.
    pub fn grid_values(&self, param: usize) -> &[toml::Value] {
        match &self.params[param].axis {
            Axis::Grid(v) => v,
            _ => &[],
        }
    }
}

fn read(path: &Path, what: &'static str) -> Result<String, SpecError> {
    crate::input::read_text(path, what).map_err(|e| {
        SpecError(format!(
            "{}: cannot read the {what}: {}",
            path.display(),
            e.reason()
        ))
    })
}

/// Syntax, non-finite numbers and strict types of a spec text, and the locator of its paths.
fn parse_toml<'a, T: serde::de::DeserializeOwned>(
    text: &'a str,
    path: &Path,
) -> Result<(T, Locate<'a>), SpecError> {
    let file = path.display().to_string();
    let at = |off: usize| {
        let (l, c) = crate::world::line_col(text, off);
        format!("{file}:{l}:{c}")
    };
    let doc = toml_edit::Document::parse(text.to_string()).map_err(|e| {
        let off = e.span().map(|s| s.start).unwrap_or(0);
        SpecError(format!(
            "{}: TOML syntax error: {}",
            at(off),
            e.message().trim()
        ))
    })?;
    if let Some((field, span, v)) = crate::world::non_finite(doc.as_item()).first() {
        return Err(SpecError(format!(
            "{}: {field}: must be a finite number (got {v})",
            at(span.start)
        )));
    }
    let spec: T = toml::from_str(text).map_err(|e| {
        let loc = e
            .span()
            .map(|s| at(s.start))
            .unwrap_or_else(|| file.clone());
        SpecError(format!("{loc}: {}", e.message().trim().replace('\n', " ")))
    })?;
    Ok((
        spec,
        Locate {
            file,
            text,
            doc: Some(doc),
        },
    ))
}

fn check_controllers(controllers: &[String], reg: &Registry) -> Result<(), Rule> {
    if controllers.is_empty() {
        return Err(rule(
            "controllers",
            "controllers",
            "names no controller".into(),
        ));
    }
    for (i, c) in controllers.iter().enumerate() {
        let field = format!("controllers[{i}]");
        if reg.find(c).is_none() {
            return Err(rule(
                &field,
                &field,
                format!("unknown controller `{c}` (known: {})", reg.names()),
            ));
        }
        if controllers[..i].contains(c) {
            return Err(rule(&field, &field, format!("`{c}` is listed twice")));
        }
    }
    Ok(())
}

/// Checks one family's parameters (a sweep's are the family at path ``).
fn family(fpath: &str, f: &FamilySpec, at: &Locate) -> Result<Family, Rule> {
    let prefix = if fpath.is_empty() {
        String::new()
    } else {
        format!("{fpath} (`{}`).", f.name)
    };
    let tpath = |p: &str| {
        if fpath.is_empty() {
            p.to_string()
        } else {
            format!("{fpath}.{p}")
        }
    };
    let mut params = Vec::new();
    let fixed = [
        "run",
        "cell",
        "family",
        "draw",
        "controller",
        "seed",
        "success",
    ];
    for (i, p) in f.params.iter().enumerate() {
        let path = tpath(&format!("param[{i}]"));
        let field = format!("{prefix}param[{i}] (`{}`)", p.name);
        let bad = |r: String| rule(&path, &field, r);
        if p.name.is_empty()
            || !p
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
        {
            return Err(bad("name must be letters, digits, `_` or `.`".into()));
        }
        if fixed.contains(&p.name.as_str()) || f.params[..i].iter().any(|q| q.name == p.name) {
            return Err(bad(format!("the name `{}` is already a column", p.name)));
        }
        let keys: Vec<String> = p.key.iter().cloned().chain(p.keys.clone()).collect();
        if keys.is_empty() {
            return Err(bad("needs `key` or `keys`".into()));
        }
        if let Some(k) = keys.iter().find(|k| k.is_empty() || k.contains('=')) {
            return Err(bad(format!("`{k}` is not a key path")));
        }
        if let Some(k) = keys.iter().find(|k| {
            k.contains('*') && !(k.starts_with("vehicles.*.") && k.matches('*').count() == 1)
        }) {
            return Err(bad(format!(
                "`{k}`: `*` stands only for the vehicle index, as in `vehicles.*.mass`"
            )));
        }
        if let Some(t) = &p.template {
            if !t.contains("{}") {
                return Err(bad(format!("template `{t}` has no `{{}}` for the value")));
            }
        }
        let mut axes = Vec::new();
        if let Some(v) = &p.values {
            if v.is_empty() {
                return Err(bad(
                    "values is empty (an axis needs at least one value)".into()
                ));
            }
            if let Some(x) = v.iter().find(|x| {
                !matches!(
                    x,
                    toml::Value::Integer(_)
                        | toml::Value::Float(_)
                        | toml::Value::Boolean(_)
                        | toml::Value::String(_)
                )
            }) {
                return Err(bad(format!(
                    "values: `{x}` is not a number, boolean or string (use a template for structured fields)"
                )));
            }
            axes.push(Axis::Grid(v.clone()));
        }
        if let Some(l) = p.linspace {
            if l.num == 0 {
                return Err(bad("linspace.num must be ≥ 1".into()));
            }
            if l.num > MAX_WORLDS {
                return Err(bad(format!(
                    "linspace.num is {}, more than the limit of {MAX_WORLDS} worlds in a sweep",
                    l.num
                )));
            }
            axes.push(Axis::Grid(linspace(l)));
        }
        if let Some(b) = p.uniform {
            if b.low > b.high {
                return Err(bad("uniform: low must be ≤ high".into()));
            }
            axes.push(Axis::Uniform(b));
        }
        if let Some(n) = p.normal {
            if n.std < 0.0 {
                return Err(bad("normal.std must be ≥ 0".into()));
            }
            axes.push(Axis::Normal(n));
        }
        if let Some(b) = p.log_uniform {
            if !(b.low > 0.0 && b.low <= b.high) {
                return Err(bad("log_uniform: needs 0 < low ≤ high".into()));
            }
            axes.push(Axis::LogUniform(b));
        }
        if axes.len() != 1 {
            return Err(bad(
                "needs exactly one of values, linspace, uniform, normal, log_uniform".into(),
            ));
        }
        let param = Param {
            name: p.name.clone(),
            keys,
            template: p.template.clone(),
            axis: axes.remove(0),
            at: at.at(&path),
        };
        if param.keys.iter().any(|k| k == TEAM_KEY) {
            team_rule(&param, &params).map_err(bad)?;
        }
        params.push(param);
    }
    let grid: Vec<usize> = (0..params.len())
        .filter(|&i| matches!(params[i].axis, Axis::Grid(_)))
        .collect();
    let cells = grid
        .iter()
        .map(|&i| grid_len(&params[i]))
        .try_fold(1u64, |a, n| a.checked_mul(n))
        .ok_or_else(|| {
            rule(
                &tpath("param"),
                &format!("{prefix}param"),
                "the grid is too large".into(),
            )
        })?;
    Ok(Family {
        name: f.name.clone(),
        world: f.world.clone(),
        set: f.set.clone(),
        params,
        grid,
        cells,
        first_cell: 0,
        path: fpath.to_string(),
        // a sweep's world errors point at its `world`, a suite's at the `[[family]]`
        at: at.at(if fpath.is_empty() { "world" } else { fpath }),
    })
}

/// A `team.size` parameter: its only key, no template, whole values 1..=MAX_TEAM, one a family.
fn team_rule(p: &Param, earlier: &[Param]) -> Result<(), String> {
    if p.keys.len() != 1 || p.template.is_some() {
        return Err(format!(
            "`{TEAM_KEY}` must be the parameter's only key, without a template"
        ));
    }
    if earlier.iter().any(Param::is_team) {
        return Err(format!("a family sets `{TEAM_KEY}` once"));
    }
    let Axis::Grid(v) = &p.axis else {
        return Err(format!("`{TEAM_KEY}` takes `values` (whole numbers)"));
    };
    match v
        .iter()
        .find(|x| !matches!(x, toml::Value::Integer(n) if (1..=MAX_TEAM).contains(n)))
    {
        Some(x) => Err(format!(
            "`{TEAM_KEY}` values must be whole numbers from 1 to {MAX_TEAM} (got {})",
            toml_text(x)
        )),
        None => Ok(()),
    }
}

fn grid_len(p: &Param) -> u64 {
    match &p.axis {
        Axis::Grid(v) => v.len() as u64,
        _ => 1,
    }
}

/// `num` evenly spaced values from `start` to `stop`, both ends exact.
pub fn linspace(l: Linspace) -> Vec<toml::Value> {
    (0..l.num)
        .map(|k| {
            let v = if k + 1 == l.num && l.num > 1 {
                l.stop
            } else if l.num == 1 {
                l.start
            } else {
                l.start + (l.stop - l.start) * k as f64 / (l.num - 1) as f64
            };
            toml::Value::Float(v)
        })
        .collect()
}

/// 64-bit FNV-1a over the parts, each followed by a zero byte.
fn fnv1a(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for &b in p.iter().chain(&[0u8]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}
