//! Making a [`Plan`] of a spec: loading and parsing a sweep or suite, and every rule of its
//! controllers, seeds, draws, families and parameters (each located at its line), with the
//! limits on worlds and runs.

use std::path::Path;

use crate::control::registry::Registry;

use super::enumeration::grid_len;
use super::locate::{locate, parse_toml, read, rule, Rule};
use super::{
    toml_text, Axis, Family, FamilySpec, Linspace, Param, ParamSpec, Plan, Source, Spec, SpecError,
    SuiteSpec, MAX_RUNS, MAX_TEAM, MAX_WORLDS, TEAM_KEY,
};
use crate::input::strict::Located;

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
        let (spec, problems, at) = parse_toml::<Spec>(text, path);
        Plan::judge(spec.map(Source::Sweep), problems, path, registry, &at)
    }

    /// Parses and checks suite text; `path` names it in messages (and anchors the worlds).
    pub fn parse_suite(text: &str, path: &Path, registry: &Registry) -> Result<Plan, SpecError> {
        let (spec, problems, at) = parse_toml::<SuiteSpec>(text, path);
        Plan::judge(spec.map(Source::Suite), problems, path, registry, &at)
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
        let at = Located::unread(&path.display().to_string());
        Plan::judge(Some(source), Vec::new(), path, registry, &at)
    }

    /// Whether this plan is a suite (families) rather than a sweep.
    pub fn is_suite(&self) -> bool {
        matches!(self.source, Source::Suite(_))
    }

    /// The plan of a source read with `problems` (the loader's: unknown keys, when the source
    /// could still be read): every problem, the loader's and the plan's rules', at once.
    fn judge(
        source: Option<Source>,
        mut problems: Vec<crate::input::strict::Problem>,
        path: &Path,
        reg: &Registry,
        at: &Located,
    ) -> Result<Plan, SpecError> {
        let plan = source.map(|s| Plan::build(s, path, reg, at));
        match plan {
            Some(Ok(plan)) if problems.is_empty() => return Ok(plan),
            Some(Err(rules)) => problems.extend(locate(at, rules)),
            _ => {}
        }
        Err(SpecError::new(&at.file, problems))
    }

    fn build(source: Source, path: &Path, reg: &Registry, at: &Located) -> Result<Plan, Vec<Rule>> {
        let stem = || {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "sweep".into())
        };
        let mut rules = Vec::new();
        let (name, controllers, seeds, seed, draws, success, families) = match &source {
            Source::Sweep(s) => {
                let name = s.name.clone().unwrap_or_else(stem);
                let f = FamilySpec {
                    name: name.clone(),
                    world: s.world.clone(),
                    set: s.set.clone(),
                    params: s.params.clone(),
                    success: None,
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
                    rules.push(rule(
                        "family",
                        "family",
                        "the suite has no [[family]] (it needs at least one)".into(),
                    ));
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
        check_controllers(controllers, reg, &mut rules);
        check_success("success", success, &mut rules);
        for (fpath, f) in &families {
            if let Some(s) = &f.success {
                check_success(&format!("{fpath}.success"), s, &mut rules);
            }
        }
        if seeds == 0 {
            rules.push(rule("seeds", "seeds", "must be ≥ 1".into()));
        }
        if draws == 0 {
            rules.push(rule("draws", "draws", "must be ≥ 1".into()));
        }
        let mut built: Vec<Family> = Vec::new();
        let mut names: Vec<&str> = Vec::new();
        let mut cells = Some(0u64);
        for (fpath, f) in &families {
            if !fpath.is_empty() {
                let field = format!("{fpath} (`{}`)", f.name);
                if f.name.is_empty()
                    || !f
                        .name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
                {
                    rules.push(rule(
                        &format!("{fpath}.name"),
                        &field,
                        "name must be letters, digits, `_` or `-`".into(),
                    ));
                } else if names.contains(&f.name.as_str()) {
                    rules.push(rule(
                        &format!("{fpath}.name"),
                        &field,
                        format!("another family is already named `{}`", f.name),
                    ));
                }
                names.push(&f.name);
            }
            let Some(mut fam) = family(fpath, f, at, &mut rules) else {
                continue;
            };
            fam.first_cell = cells.unwrap_or(0);
            cells = cells.and_then(|c| c.checked_add(fam.cells));
            if cells.is_none() {
                rules.push(rule("param", "param", "the grid is too large".into()));
                break;
            }
            built.push(fam);
        }
        if !rules.is_empty() {
            // the limits below count the plan's runs: meaningless with a family missing
            return Err(rules);
        }
        let cells = cells.unwrap_or(0);
        let random = built.iter().any(|f| f.grid.len() < f.params.len());
        if draws > 1 && !random {
            rules.push(rule(
                "draws",
                "draws",
                format!("is {draws} but no parameter is random"),
            ));
        }
        let worlds = cells.saturating_mul(draws);
        let suite = matches!(source, Source::Suite(_));
        let what = if suite { "suite" } else { "sweep" };
        if worlds > MAX_WORLDS {
            // a suite's grid is its families': point at the largest
            let (path, field) = match built.iter().max_by_key(|f| f.cells) {
                Some(f) if suite => (f.path.clone(), format!("{} (`{}`)", f.path, f.name)),
                _ => ("param".to_string(), "param".to_string()),
            };
            rules.push(rule(
                &path,
                &field,
                format!(
                    "{cells} grid cells × {draws} draws = {worlds} worlds, more than the limit of \
                     {MAX_WORLDS} (each is compiled and kept in memory); split the {what} into \
                     several files"
                ),
            ));
        }
        let runs = worlds
            .saturating_mul(seeds)
            .saturating_mul(controllers.len() as u64);
        if runs > MAX_RUNS {
            rules.push(rule(
                "seeds",
                "seeds",
                format!(
                    "{worlds} worlds × {seeds} seeds × {} controllers = {runs} runs, more than the \
                     limit of {MAX_RUNS} (results.csv is sorted in memory at the end); split the \
                     {what} into several files",
                    controllers.len()
                ),
            ));
        }
        if !rules.is_empty() {
            return Err(rules);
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
}

/// Bounds no run can meet (all are strict, `<`, on quantities ≥ 0) count every run a failure.
fn check_success(path: &str, s: &super::Success, rules: &mut Vec<Rule>) {
    for (k, b) in [
        ("settled_rms_max", Some(s.settled_rms_max)),
        ("slack_fraction_settled_max", s.slack_fraction_settled_max),
        ("settled_max_error_max", s.settled_max_error_max),
        ("peak_tension_max", s.peak_tension_max),
    ] {
        if let Some(b) = b.filter(|b| b.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)) {
            let field = format!("{path}.{k}");
            rules.push(rule(
                &field,
                &field,
                format!(
                    "must be > 0: the bound is strict on a quantity ≥ 0, so no run could meet {b}"
                ),
            ));
        }
    }
}

fn check_controllers(controllers: &[String], reg: &Registry, rules: &mut Vec<Rule>) {
    if controllers.is_empty() {
        rules.push(rule(
            "controllers",
            "controllers",
            "names no controller".into(),
        ));
    }
    for (i, c) in controllers.iter().enumerate() {
        let field = format!("controllers[{i}]");
        if reg.find(c).is_none() {
            rules.push(rule(
                &field,
                &field,
                format!("unknown controller `{c}` (known: {})", reg.names()),
            ));
        } else if controllers[..i].contains(c) {
            rules.push(rule(&field, &field, format!("`{c}` is listed twice")));
        }
    }
}

/// Checks one family's parameters (a sweep's are the family at path ``): the family, or none
/// when one of its parameters breaks a rule (each such rule pushed to `rules`).
fn family(fpath: &str, f: &FamilySpec, at: &Located, rules: &mut Vec<Rule>) -> Option<Family> {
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
    check_set(&tpath("set"), &f.set, rules);
    let mut params: Vec<Param> = Vec::new();
    let mut broken = false;
    for (i, p) in f.params.iter().enumerate() {
        let path = tpath(&format!("param[{i}]"));
        let field = format!("{prefix}param[{i}] (`{}`)", p.name);
        let mut bad: Vec<String> = Vec::new();
        let param = param(p, &f.params[..i], &path, at, &mut bad);
        if let Some(param) = param.filter(|q| {
            if q.keys.iter().any(|k| k == TEAM_KEY) {
                if let Err(r) = team_rule(q, &params) {
                    bad.push(r);
                }
            }
            bad.is_empty()
        }) {
            params.push(param);
        }
        broken |= !bad.is_empty();
        rules.extend(bad.into_iter().map(|r| rule(&path, &field, r)));
    }
    if broken {
        return None;
    }
    let grid: Vec<usize> = (0..params.len())
        .filter(|&i| matches!(params[i].axis, Axis::Grid(_)))
        .collect();
    let Some(cells) = grid
        .iter()
        .map(|&i| grid_len(&params[i]))
        .try_fold(1u64, |a, n| a.checked_mul(n))
    else {
        rules.push(rule(
            &tpath("param"),
            &format!("{prefix}param"),
            "the grid is too large".into(),
        ));
        return None;
    };
    Some(Family {
        name: f.name.clone(),
        world: f.world.clone(),
        set: f.set.clone(),
        params,
        grid,
        cells,
        first_cell: 0,
        path: fpath.to_string(),
        success: f.success.clone(),
        // a sweep's world errors point at its `world`, a suite's at the `[[family]]`
        at: at.at(if fpath.is_empty() { "world" } else { fpath }),
    })
}

/// Why a key may not be set by a sweep (`set` or a parameter): the sweep itself sets it for
/// every run, so a value there would be silently replaced.
fn reserved(key: &str) -> Option<&'static str> {
    match key.trim() {
        "simulation.seed" => Some(
            "is set by the sweep for every run (from `seed` and the run index); use `seeds` for \
             replicates",
        ),
        "controller.kind" => {
            Some("is set by the sweep for every run; list the controllers in `controllers`")
        }
        _ => None,
    }
}

/// The `set` overrides of a spec or family (`path`: where they are): none may set a key the
/// sweep sets itself.
fn check_set(path: &str, set: &[String], rules: &mut Vec<Rule>) {
    for (i, o) in set.iter().enumerate() {
        let key = o.split_once('=').map_or(o.as_str(), |(k, _)| k);
        if let Some(why) = reserved(key) {
            let field = format!("{path}[{i}]");
            rules.push(rule(&field, &field, format!("`{}` {why}", key.trim())));
        }
    }
}

/// The columns a parameter may not be named after: the results' fixed columns.
const FIXED_COLUMNS: [&str; 7] = [
    "run",
    "cell",
    "family",
    "draw",
    "controller",
    "seed",
    "success",
];

/// Checks one `[[param]]` (`earlier`: the family's parameters before it): the parameter when
/// it breaks no rule; every rule it breaks pushed to `bad`.
fn param(
    p: &ParamSpec,
    earlier: &[ParamSpec],
    path: &str,
    at: &Located,
    bad: &mut Vec<String>,
) -> Option<Param> {
    if p.name.is_empty()
        || !p
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
    {
        bad.push("name must be letters, digits, `_` or `.`".into());
    } else if FIXED_COLUMNS.contains(&p.name.as_str()) || earlier.iter().any(|q| q.name == p.name) {
        bad.push(format!("the name `{}` is already a column", p.name));
    }
    let keys: Vec<String> = p.key.iter().cloned().chain(p.keys.clone()).collect();
    if keys.is_empty() {
        bad.push("needs `key` or `keys`".into());
    }
    if let Some(k) = keys.iter().find(|k| k.is_empty() || k.contains('=')) {
        bad.push(format!("`{k}` is not a key path"));
    }
    if let Some((k, why)) = keys.iter().find_map(|k| reserved(k).map(|w| (k, w))) {
        bad.push(format!("`{k}` {why}"));
    }
    if let Some(k) = keys
        .iter()
        .find(|k| k.contains('*') && !(k.starts_with("vehicles.*.") && k.matches('*').count() == 1))
    {
        bad.push(format!(
            "`{k}`: `*` stands only for the vehicle index, as in `vehicles.*.mass`"
        ));
    }
    if let Some(t) = &p.template {
        if !t.contains("{}") {
            bad.push(format!("template `{t}` has no `{{}}` for the value"));
        }
    }
    let axis = axis(p, bad)?;
    if !bad.is_empty() {
        return None;
    }
    Some(Param {
        name: p.name.clone(),
        keys,
        template: p.template.clone(),
        axis,
        at: at.at(path),
    })
}

/// A parameter's one axis (`values`, `linspace`, `uniform`, `normal` or `log_uniform`); every
/// rule its axes break pushed to `bad`.
fn axis(p: &ParamSpec, bad: &mut Vec<String>) -> Option<Axis> {
    let mut axes = Vec::new();
    if let Some(v) = &p.values {
        if v.is_empty() {
            bad.push("values is empty (an axis needs at least one value)".into());
        } else if let Some(x) = v.iter().find(|x| {
            !matches!(
                x,
                toml::Value::Integer(_)
                    | toml::Value::Float(_)
                    | toml::Value::Boolean(_)
                    | toml::Value::String(_)
            )
        }) {
            bad.push(format!(
                "values: `{x}` is not a number, boolean or string (use a template for structured fields)"
            ));
        }
        axes.push(Axis::Grid(v.clone()));
    }
    if let Some(l) = p.linspace {
        if l.num == 0 {
            bad.push("linspace.num must be ≥ 1".into());
        } else if l.num > MAX_WORLDS {
            bad.push(format!(
                "linspace.num is {}, more than the limit of {MAX_WORLDS} worlds in a sweep",
                l.num
            ));
        } else {
            axes.push(Axis::Grid(linspace(l)));
        }
    }
    if let Some(b) = p.uniform {
        if b.low > b.high {
            bad.push("uniform: low must be ≤ high".into());
        }
        axes.push(Axis::Uniform(b));
    }
    if let Some(n) = p.normal {
        if n.std < 0.0 {
            bad.push("normal.std must be ≥ 0".into());
        }
        axes.push(Axis::Normal(n));
    }
    if let Some(b) = p.log_uniform {
        if !(b.low > 0.0 && b.low <= b.high) {
            bad.push("log_uniform: needs 0 < low ≤ high".into());
        }
        axes.push(Axis::LogUniform(b));
    }
    let set = [
        p.values.is_some(),
        p.linspace.is_some(),
        p.uniform.is_some(),
        p.normal.is_some(),
        p.log_uniform.is_some(),
    ];
    if set.iter().filter(|&&s| s).count() != 1 {
        bad.push("needs exactly one of values, linspace, uniform, normal, log_uniform".into());
        return None;
    }
    axes.pop()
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
