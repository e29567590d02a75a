//! A plan's worlds before any run starts: every family's base world read (one reader, with
//! its own file:line:col when it does not parse) and each cell's and draw's world compiled, so
//! that a bad scenario is refused before `results.csv` exists; the header's columns.

use super::*;

/// The checked sweep or suite: the plan, every (cell, draw) world and its parameter columns.
pub(super) struct Prepared {
    pub(super) plan: Plan,
    pub(super) hash: String,
    pub(super) worlds: Vec<Model>,
    /// Per world, the parameter columns' CSV text (empty where its family has no such column).
    pub(super) values: Vec<Vec<String>>,
    pub(super) header: Vec<String>,
}

/// A world problem for the sweep's message: located in the world file when it is, otherwise
/// (a `--set` override, often the long team override) just its field and rule.
fn world_problems(e: &WorldError) -> String {
    e.problems
        .iter()
        .map(|p| {
            if p.line == 0 {
                format!("\n  {}: {}", p.field, p.rule)
            } else {
                format!("\n  {p}")
            }
        })
        .collect()
}

/// The columns before the parameters: a suite's rows also name their family.
pub(super) fn fixed_columns(plan: &Plan) -> Vec<String> {
    let mut c = vec!["run", "cell", "draw", "controller", "seed"];
    if plan.is_suite() {
        c.insert(2, "family");
    }
    c.into_iter().map(String::from).collect()
}

/// Checks every (cell, draw) world of `plan` before any run (the world's own rules, the
/// reference's reach of the tank among them), and makes the results.csv header.
pub(super) fn prepare(plan: Plan, reg: &Registry) -> Result<Prepared, SweepError> {
    let mut columns: Vec<String> = Vec::new();
    for f in &plan.families {
        for p in &f.params {
            if !columns.contains(&p.name) {
                columns.push(p.name.clone());
            }
        }
    }
    let mut texts = Vec::new();
    let mut worlds = Vec::new();
    let mut values = Vec::new();
    // every family is checked, so that the problems of all of them are reported at once (of
    // each family's cells, the first that makes an invalid world)
    let mut bad = Vec::new();
    for fam in &plan.families {
        match prepare_family(&plan, fam, reg, &columns, &mut worlds, &mut values) {
            Ok(text) => texts.push(text),
            Err(SweepError::Bad(m)) => bad.push(m),
            Err(e) => return Err(e),
        }
    }
    if !bad.is_empty() {
        return Err(SweepError::Bad(bad.join("\n")));
    }
    let file = plan.spec_file.display();
    // the header: the metric columns of the world with the most cables
    let widest = worlds
        .iter()
        .max_by_key(|w| w.vehicle_count())
        .expect("at least one cell");
    let template = unstarted(widest, "the header's template").finish(0.0);
    let mut header = fixed_columns(&plan);
    header.extend(columns);
    header.push("success".into());
    for (k, _) in metric_columns(&template) {
        if header.contains(&k) {
            return Err(SweepError::Bad(format!(
                "{file}: parameter name `{k}` is also a metric column; rename it"
            )));
        }
        header.push(k);
    }
    Ok(Prepared {
        hash: plan.hash(&texts),
        plan,
        worlds,
        values,
        header,
    })
}

/// Checks one family's base world (read, parsed, with its `set`) and compiles each of its
/// (cell, draw) worlds into `worlds` (their parameter columns into `values`); the base
/// world's text.
fn prepare_family(
    plan: &Plan,
    fam: &spec::Family,
    reg: &Registry,
    columns: &[String],
    worlds: &mut Vec<Model>,
    values: &mut Vec<Vec<String>>,
) -> Result<String, SweepError> {
    let label = if plan.is_suite() {
        format!("family `{}`: ", fam.name)
    } else {
        String::new()
    };
    let world_path = plan.world_path(fam);
    let world_text = crate::input::read_text(&world_path, "world file").map_err(|e| {
        SweepError::Bad(format!(
            "{}: {label}world: cannot read {}: {}",
            fam.at,
            world_path.display(),
            e.reason()
        ))
    })?;
    if toml::from_str::<toml::Table>(&world_text).is_err() {
        // the world loader's own message: the base world's file, line, column and rule
        let file = world_path.display().to_string();
        if let Err(e) = crate::world::load_str(&world_text, &file) {
            return Err(SweepError::Bad(format!(
                "{}: {label}the base world does not parse:{}",
                fam.at,
                world_problems(&e)
            )));
        }
    }
    if !fam.params.iter().any(spec::Param::is_team) {
        Model::load(&world_path, &fam.set, reg).map_err(|e| {
            SweepError::Bad(format!(
                "{}: {label}the base world with `set` is invalid:{}",
                fam.at,
                world_problems(&e)
            ))
        })?;
    }
    for cell in fam.first_cell..fam.first_cell + fam.cells {
        for draw in 0..plan.draws {
            let v = plan.values(cell, draw);
            let bad = |problems: Vec<(String, String)>, why: String| {
                // name the parameters whose keys the problems point at (all when none does)
                let blamed: Vec<usize> = (0..fam.params.len())
                    .filter(|&i| {
                        problems
                            .iter()
                            .any(|(f, _)| fam.params[i].keys.iter().any(|k| scenario::blames(f, k)))
                    })
                    .collect();
                let blamed = if blamed.is_empty() {
                    (0..fam.params.len()).collect()
                } else {
                    blamed
                };
                let at = match blamed.as_slice() {
                    [i] => &fam.params[*i].at,
                    _ => &fam.at,
                };
                let names: Vec<String> = blamed
                    .iter()
                    .map(|&i| {
                        format!(
                            "parameter `{}` = {}",
                            fam.params[i].name,
                            spec::toml_text(&v[i])
                        )
                    })
                    .collect();
                let what = if names.is_empty() {
                    "the family's only scenario".to_string()
                } else {
                    names.join(", ")
                };
                SweepError::Bad(format!(
                    "{at}: {label}{what} (cell {cell}, draw {draw}) {why}"
                ))
            };
            let w = Model::load(&world_path, &plan.overrides(cell, draw), reg).map_err(|e| {
                let fields = e
                    .problems
                    .iter()
                    .map(|p| (p.field.clone(), p.rule.clone()))
                    .collect();
                bad(
                    fields,
                    format!("makes an invalid world:{}", world_problems(&e)),
                )
            })?;
            let mut row = vec![String::new(); columns.len()];
            for (p, x) in fam.params.iter().zip(&v) {
                let c = columns.iter().position(|c| *c == p.name).expect("a column");
                row[c] = spec::csv_text(x);
            }
            worlds.push(w);
            values.push(row);
        }
    }
    Ok(world_text)
}
