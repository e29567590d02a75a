//! `flotilla merge`: joins shard directories into what one unsharded sweep writes, refusing
//! mixed specs, duplicate runs and gaps.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::manifest::Manifest;
use super::results::{read_results, Row};
use super::spec::{csv_text, Judged};
use super::summary::overall;
use super::{finish, Outcome, Plan, SweepError};
use crate::control::registry::Registry;

/// Joins shard directories into `out`: the same results.csv, summary.md and heatmaps as one
/// unsharded sweep. Refuses mixed specs, duplicate runs and missing runs.
pub fn merge(dirs: &[PathBuf], out: &Path, reg: &Registry) -> Result<Outcome, SweepError> {
    let bad = SweepError::Bad;
    let mut first: Option<(Manifest, Row, PathBuf)> = None;
    let mut rows: BTreeMap<u64, Row> = BTreeMap::new();
    let mut origin: BTreeMap<u64, usize> = BTreeMap::new();
    for (d, dir) in dirs.iter().enumerate() {
        let m = Manifest::read(dir)?.ok_or_else(|| {
            bad(format!(
                "{}: no sweep.json or suite.json (not a sweep or suite output?)",
                dir.display()
            ))
        })?;
        let (header, mine) = read_results(&dir.join("results.csv"))?;
        let shard = m.shard;
        match &first {
            None => first = Some((m, header, dir.clone())),
            Some((m0, h0, d0)) => {
                if m0.spec_hash != m.spec_hash {
                    return Err(bad(format!(
                        "{} and {} come from different sweep specs (hash {:?} and {:?})",
                        d0.display(),
                        dir.display(),
                        m0.spec_hash,
                        m.spec_hash
                    )));
                }
                if *h0 != header {
                    return Err(bad(format!(
                        "{} and {} have different results.csv columns",
                        d0.display(),
                        dir.display()
                    )));
                }
            }
        }
        for (i, line) in mine {
            if let Some(s) = shard.filter(|s| i % s.n != s.k) {
                return Err(bad(format!(
                    "{}:{}: run {i} is not one of shard {}/{}'s runs (i % {} == {})",
                    dir.join("results.csv").display(),
                    line_of(&line),
                    s.k,
                    s.n,
                    s.n,
                    s.k
                )));
            }
            if let Some(&e) = origin.get(&i) {
                return Err(bad(format!(
                    "run {i} appears in both {} and {}",
                    dirs[e].display(),
                    dir.display()
                )));
            }
            origin.insert(i, d);
            rows.insert(i, line);
        }
    }
    let Some((m0, header, _)) = first else {
        return Err(bad("merge: no directories given".into()));
    };
    let plan = Plan::from_source(m0.spec.clone(), Path::new(&m0.spec_file), reg)?;
    let total = plan.total_runs().expect("checked");
    // every row must be what the spec makes of its run index: re-derived, not trusted
    for (i, row) in &rows {
        if *i >= total {
            continue; // reported below
        }
        if let Err(why) = check_row(&plan, &header, *i, row) {
            return Err(bad(format!(
                "{}:{}: run {i}: {why}; the row is not what the spec makes of run {i} (edited, \
                 or from another flotilla version?)",
                dirs[origin[i]].join("results.csv").display(),
                line_of(row)
            )));
        }
    }
    let missing: Vec<u64> = (0..total).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(bad(format!(
            "merge: {} of {total} runs missing: {} (an unfinished shard? rerun its `flotilla sweep` command to resume it)",
            missing.len(),
            ranges(&missing)
        )));
    }
    if let Some((&i, _)) = rows.range(total..).next() {
        return Err(bad(format!(
            "merge: run {i} is beyond the sweep's {total} runs"
        )));
    }
    if let Some(d) = dirs.iter().find(|d| same_dir(d, out)) {
        return Err(bad(format!(
            "--out {} is one of the shards being merged ({}): the merge would overwrite it; \
             choose another directory",
            out.display(),
            d.display()
        )));
    }
    if let Some(m) = Manifest::read(out)? {
        if m.spec_hash != m0.spec_hash {
            return Err(bad(format!(
                "{}: written by a different sweep spec; use another --out",
                out.display()
            )));
        }
    }
    let _held = super::hold(out)?;
    let header: Vec<String> = header.iter().map(str::to_string).collect();
    let mut files = finish(&plan, &header, &rows, out)?;
    let mut man = Manifest::new(&plan, &m0.spec_hash, None, (total, total, 0, 0), true);
    man.merged_from = Some(dirs.iter().map(|d| d.display().to_string()).collect());
    let mpath = out.join(Manifest::file_name(&plan));
    man.write(&mpath)?;
    files.push(mpath);
    Ok(Outcome {
        total,
        in_shard: total,
        skipped: 0,
        executed: 0,
        overall: overall(&plan, &header, &rows),
        files,
        suite: plan.is_suite(),
    })
}

/// `1, 4-7, 9` (at most 20 pieces, then `…`).
fn ranges(v: &[u64]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut k = 0;
    while k < v.len() {
        let mut j = k;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        parts.push(if j > k {
            format!("{}-{}", v[k], v[j])
        } else {
            v[k].to_string()
        });
        k = j + 1;
    }
    if parts.len() > 20 {
        parts.truncate(20);
        parts.push("…".into());
    }
    parts.join(", ")
}

/// The line of results.csv a row was read from.
fn line_of(row: &Row) -> u64 {
    row.position().map_or(0, |p| p.line())
}

/// Whether two paths name one directory (after links; a path that does not exist is none).
fn same_dir(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Checks one row against the plan: run `i`'s cell, family, draw, controller, seed and
/// parameter values are the plan's, and its `success` is what `[success]` makes of its
/// metrics. The reason when it is not.
fn check_row(plan: &Plan, header: &Row, i: u64, row: &Row) -> Result<(), String> {
    let cell = |name: &str| -> Result<&str, String> {
        let k = header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("results.csv has no `{name}` column"))?;
        Ok(row.get(k).unwrap_or(""))
    };
    let expect = |name: &str, want: String| -> Result<(), String> {
        let got = cell(name)?;
        if got == want {
            Ok(())
        } else {
            Err(format!("`{name}` is `{got}`, the spec's is `{want}`"))
        }
    };
    let id = plan.run(i);
    expect("cell", id.cell.to_string())?;
    expect("draw", id.draw.to_string())?;
    expect("controller", plan.controllers[id.controller].clone())?;
    expect("seed", plan.world_seed(i).to_string())?;
    let (family, _) = plan.family_of(id.cell);
    if plan.is_suite() {
        expect("family", family.name.clone())?;
    }
    let values = plan.values(id.cell, id.draw);
    for (p, v) in family.params.iter().zip(&values) {
        expect(&p.name, csv_text(v))?;
    }
    for other in plan.families.iter().flat_map(|f| &f.params) {
        if !family.params.iter().any(|p| p.name == other.name) {
            expect(&other.name, String::new())?;
        }
    }
    let num = |name: &str| -> Result<f64, String> {
        let t = cell(name)?;
        t.parse::<f64>()
            .map_err(|_| format!("`{name}` is `{t}`, not a number"))
    };
    let breaks = cell("cable_breaks")?;
    let figures = Judged {
        completed: cell("termination")? == "completed",
        cable_breaks: breaks
            .parse()
            .map_err(|_| format!("`cable_breaks` is `{breaks}`, not a count"))?,
        tracking_rms_settled_m: num("tracking_rms_settled_m")?,
        slack_fraction_settled: num("slack_fraction_settled")?,
        tracking_max_settled_m: num("tracking_max_settled_m")?,
        peak_tension_n: num("peak_tension_n")?,
    };
    let judged = plan.success_of(id.cell).judge_figures(&figures);
    expect("success", judged.to_string())
        .map_err(|e| format!("{e} by `[success]` on the row's own metrics"))
}
