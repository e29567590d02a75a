//! `flotilla merge`: joins shard directories into what one unsharded sweep writes, refusing
//! mixed specs, duplicate runs and gaps.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::manifest::Manifest;
use super::results::{read_results, Row};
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
