//! The sweep spec file (see the format in [`crate::sweep`]): strict parsing, the parameter axes,
//! the run enumeration and the seed streams.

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
}

impl Param {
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

/// Worlds (grid cells × draws) of a sweep: every one is compiled before the first run and kept.
pub const MAX_WORLDS: u64 = 100_000;
/// Runs of a sweep (worlds × seeds × controllers): each is a results.csv row (≈ 1 kB), and the
/// rows are read back and sorted in memory at the end.
pub const MAX_RUNS: u64 = 1_000_000;

/// Streams with this bit set give the random draws; the others the world seeds.
const DRAW_STREAM: u64 = 1 << 63;

/// A parsed, checked spec: the axes, the run enumeration and the seed streams. Needs no world.
#[derive(Debug, Clone)]
pub struct Plan {
    pub spec: Spec,
    pub spec_file: PathBuf,
    pub name: String,
    pub params: Vec<Param>,
    /// Positions in `params` of the grid parameters (Cartesian product, last fastest).
    pub grid: Vec<usize>,
    pub cells: u64,
}

/// A spec the sweep refuses; the message names the file and the field or line.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecError(pub String);

impl std::fmt::Display for SpecError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl Plan {
    /// Reads and checks a spec file.
    pub fn load(path: &Path, registry: &Registry) -> Result<Plan, SpecError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SpecError(format!("{file}: cannot read the sweep spec: {e}")))?;
        Plan::parse(&text, path, registry)
    }

    /// Parses and checks spec text; `path` names it in messages (and anchors `world`).
    pub fn parse(text: &str, path: &Path, registry: &Registry) -> Result<Plan, SpecError> {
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
        let spec: Spec = toml::from_str(text).map_err(|e| {
            let loc = e
                .span()
                .map(|s| at(s.start))
                .unwrap_or_else(|| file.clone());
            SpecError(format!("{loc}: {}", e.message().trim().replace('\n', " ")))
        })?;
        Plan::from_spec(spec, path, registry)
    }

    /// Checks a parsed spec (also used for the copy kept in `sweep.json`); its controllers must
    /// be in `registry`.
    pub fn from_spec(spec: Spec, path: &Path, registry: &Registry) -> Result<Plan, SpecError> {
        let file = path.display().to_string();
        let bad = |field: &str, rule: String| SpecError(format!("{file}: {field}: {rule}"));
        if spec.controllers.is_empty() {
            return Err(bad("controllers", "names no controller".into()));
        }
        let reg = registry;
        for (i, c) in spec.controllers.iter().enumerate() {
            if reg.find(c).is_none() {
                return Err(bad(
                    &format!("controllers[{i}]"),
                    format!("unknown controller `{c}` (known: {})", reg.names()),
                ));
            }
            if spec.controllers[..i].contains(c) {
                return Err(bad(
                    &format!("controllers[{i}]"),
                    format!("`{c}` is listed twice"),
                ));
            }
        }
        if spec.seeds == 0 {
            return Err(bad("seeds", "must be ≥ 1".into()));
        }
        if spec.draws == 0 {
            return Err(bad("draws", "must be ≥ 1".into()));
        }
        let mut params = Vec::new();
        let fixed = ["run", "cell", "draw", "controller", "seed", "success"];
        for (i, p) in spec.params.iter().enumerate() {
            let field = format!("param[{i}] (`{}`)", p.name);
            let bad = |rule: String| bad(&field, rule);
            if p.name.is_empty()
                || !p
                    .name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
            {
                return Err(bad("name must be letters, digits, `_` or `.`".into()));
            }
            if fixed.contains(&p.name.as_str()) || spec.params[..i].iter().any(|q| q.name == p.name)
            {
                return Err(bad(format!("the name `{}` is already a column", p.name)));
            }
            let keys: Vec<String> = p.key.iter().cloned().chain(p.keys.clone()).collect();
            if keys.is_empty() {
                return Err(bad("needs `key` or `keys`".into()));
            }
            if let Some(k) = keys.iter().find(|k| k.is_empty() || k.contains('=')) {
                return Err(bad(format!("`{k}` is not a key path")));
            }
            if let Some(t) = &p.template {
                if !t.contains("{}") {
                    return Err(bad(format!("template `{t}` has no `{{}}` for the value")));
                }
            }
            let mut axes = Vec::new();
            if let Some(v) = &p.values {
                if v.is_empty() {
                    return Err(bad("values is empty".into()));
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
            params.push(Param {
                name: p.name.clone(),
                keys,
                template: p.template.clone(),
                axis: axes.remove(0),
            });
        }
        let grid: Vec<usize> = (0..params.len())
            .filter(|&i| matches!(params[i].axis, Axis::Grid(_)))
            .collect();
        if spec.draws > 1 && grid.len() == params.len() {
            return Err(bad(
                "draws",
                format!("is {} but no parameter is random", spec.draws),
            ));
        }
        let cells = grid
            .iter()
            .map(|&i| grid_len(&params[i]))
            .try_fold(1u64, |a, n| a.checked_mul(n))
            .ok_or_else(|| bad("param", "the grid is too large".into()))?;
        let name = spec.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "sweep".into())
        });
        let plan = Plan {
            spec,
            spec_file: path.to_path_buf(),
            name,
            params,
            grid,
            cells,
        };
        let worlds = plan.cells.saturating_mul(plan.spec.draws);
        if worlds > MAX_WORLDS {
            return Err(bad(
                "param",
                format!(
                    "{} grid cells × {} draws = {worlds} worlds, more than the limit of \
                     {MAX_WORLDS} (each is compiled and kept in memory); split the sweep into \
                     several specs",
                    plan.cells, plan.spec.draws
                ),
            ));
        }
        let runs = worlds
            .saturating_mul(plan.spec.seeds)
            .saturating_mul(plan.spec.controllers.len() as u64);
        if runs > MAX_RUNS {
            return Err(bad(
                "seeds",
                format!(
                    "{worlds} worlds × {} seeds × {} controllers = {runs} runs, more than the \
                     limit of {MAX_RUNS} (results.csv is sorted in memory at the end); split the \
                     sweep into several specs",
                    plan.spec.seeds,
                    plan.spec.controllers.len()
                ),
            ));
        }
        Ok(plan)
    }

    /// The base world's path (relative to the spec file).
    pub fn world_path(&self) -> PathBuf {
        self.spec_file
            .parent()
            .unwrap_or(Path::new(""))
            .join(&self.spec.world)
    }

    /// Runs in the whole sweep: cells × draws × seeds × controllers.
    pub fn total_runs(&self) -> Option<u64> {
        self.cells
            .checked_mul(self.spec.draws)?
            .checked_mul(self.spec.seeds)?
            .checked_mul(self.spec.controllers.len() as u64)
    }

    /// Run `index` of the enumeration: controller fastest, then replicate, draw, cell.
    pub fn run(&self, index: u64) -> RunId {
        let nc = self.spec.controllers.len() as u64;
        let sample = index / nc;
        RunId {
            index,
            cell: sample / (self.spec.seeds * self.spec.draws),
            draw: sample / self.spec.seeds % self.spec.draws,
            replicate: sample % self.spec.seeds,
            controller: (index % nc) as usize,
        }
    }

    /// The world seed of run `index`: the first word of ChaCha8 stream `index / controllers`
    /// of the sweep seed, so every controller of a sample meets the same world. Kept below 2^63
    /// so the seed fits a TOML integer: any run is reproduced by `flotilla run --seed`.
    pub fn world_seed(&self, index: u64) -> u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(self.spec.seed);
        rng.set_stream(index / self.spec.controllers.len() as u64);
        rng.next_u64() >> 1
    }

    /// The grid position of each grid parameter in `cell` (last parameter fastest).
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

    /// Every parameter's value in (cell, draw), in spec order. Random parameters come from
    /// ChaCha8 stream 2^63 + cell·draws + draw of the sweep seed, drawn in spec order.
    pub fn values(&self, cell: u64, draw: u64) -> Vec<toml::Value> {
        let pos = self.cell_position(cell);
        let mut rng = ChaCha8Rng::seed_from_u64(self.spec.seed);
        rng.set_stream(DRAW_STREAM | (cell * self.spec.draws + draw));
        let mut g = 0;
        self.params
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

    /// The overrides of (cell, draw): the spec's `set`, then every parameter's keys.
    pub fn overrides(&self, cell: u64, draw: u64) -> Vec<String> {
        let mut o = self.spec.set.clone();
        for (p, v) in self.params.iter().zip(self.values(cell, draw)) {
            o.extend(p.overrides(&v));
        }
        o
    }

    /// The grid values of a grid parameter.
    pub fn grid_values(&self, param: usize) -> &[toml::Value] {
        match &self.params[param].axis {
            Axis::Grid(v) => v,
            _ => &[],
        }
    }

    /// A stable hash of the spec's meaning and the base world's text (`sweep.json`): two
    /// outputs with the same hash come from the same sweep.
    pub fn hash(&self, world_text: &str) -> String {
        let json = serde_json::to_string(&self.spec).expect("spec serializes");
        format!("{:016x}", fnv1a(&[json.as_bytes(), world_text.as_bytes()]))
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
