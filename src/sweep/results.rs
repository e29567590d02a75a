//! `results.csv`, read and written with the `csv` crate: a row per run (fields as formatted by
//! the sweep), keyed by run index. Rows are appended as runs end and the file is rewritten
//! sorted at the end; on resume the complete rows of an earlier invocation are kept.

use std::collections::BTreeMap;
use std::path::Path;

use super::manifest::Manifest;
use super::{io_err, Shard, SweepError};

/// A row's fields.
pub(crate) type Row = csv::StringRecord;

/// One CSV line (with its newline) of `fields`.
pub(crate) fn line<I, T>(fields: I) -> Vec<u8>
where
    I: IntoIterator<Item = T>,
    T: AsRef<[u8]>,
{
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(fields).expect("writing to memory");
    w.into_inner().expect("writing to memory")
}

/// The complete rows of a `results.csv` by run index, and its header. A last line without its
/// newline (an interrupted write) and rows of the wrong width are dropped.
pub(crate) fn read_results(path: &Path) -> Result<(Row, BTreeMap<u64, Row>), SweepError> {
    let text = super::read_input(path, "results table", crate::input::TABLE_MAX_BYTES)?;
    let complete = &text[..text.rfind('\n').map_or(0, |i| i + 1)];
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(complete.as_bytes());
    let mut records = reader.records();
    let bad = |e: csv::Error| SweepError::Io(format!("cannot read {}: {e}", path.display()));
    let header = records.next().transpose().map_err(bad)?.unwrap_or_default();
    let mut rows = BTreeMap::new();
    for r in records {
        let r = r.map_err(bad)?;
        if r.len() != header.len() {
            continue;
        }
        if let Some(i) = r.get(0).and_then(|f| f.parse::<u64>().ok()) {
            rows.insert(i, r);
        }
    }
    Ok((header, rows))
}

/// Writes `header` and `rows` (in run order) to `path`, through a temporary file, so an
/// interruption never leaves half a rewrite.
pub(crate) fn write_rows(
    path: &Path,
    header: &[String],
    rows: &BTreeMap<u64, Row>,
) -> Result<(), SweepError> {
    let tmp = path.with_extension("csv.tmp");
    let csv_err = |e: csv::Error| SweepError::Io(format!("cannot write {}: {e}", tmp.display()));
    let mut w = csv::Writer::from_path(&tmp).map_err(csv_err)?;
    w.write_record(header).map_err(csv_err)?;
    for r in rows.values() {
        w.write_record(r).map_err(csv_err)?;
    }
    w.flush().map_err(io_err("cannot write", &tmp))?;
    drop(w);
    std::fs::rename(&tmp, path).map_err(io_err("cannot replace", path))
}

/// On resume: checks that `out` was written by this very spec (`hash`) and shard, and returns
/// the rows of its `results.csv` to keep (those of this shard, below `total`). A fresh
/// directory gives no rows.
pub(crate) fn resume(
    out: &Path,
    hash: &str,
    shard: Option<Shard>,
    header: &[String],
    total: u64,
    mine: impl Fn(&u64) -> bool,
) -> Result<BTreeMap<u64, Row>, SweepError> {
    let results = out.join("results.csv");
    match Manifest::read(out)? {
        Some(m) => {
            let shard_text = |s: Option<Shard>| match s {
                Some(s) => format!("{}/{}", s.k, s.n),
                None => "none".to_string(),
            };
            let why = if m.spec_hash != hash {
                Some(format!(
                    "sweep spec (spec hash {hash} here, {} there)",
                    m.spec_hash
                ))
            } else if m.shard != shard {
                Some(format!(
                    "shard (--shard {} here, {} there)",
                    shard_text(shard),
                    shard_text(m.shard)
                ))
            } else {
                None
            };
            if let Some(why) = why {
                return Err(SweepError::Bad(format!(
                    "{}: written by a different {why}; use another --out or remove it",
                    out.display()
                )));
            }
        }
        None if results.exists() => {
            return Err(SweepError::Bad(format!(
                "{}: has results.csv but no sweep.json; refusing to mix outputs",
                out.display()
            )))
        }
        None => {}
    }
    if !results.exists() {
        return Ok(BTreeMap::new());
    }
    let (h, rows) = read_results(&results)?;
    if !h.iter().eq(header.iter().map(String::as_str)) {
        return Err(SweepError::Bad(format!(
            "{}: its columns differ from this sweep's (another flotilla version?); use another --out",
            results.display()
        )));
    }
    Ok(rows
        .into_iter()
        .filter(|(i, _)| *i < total && mine(i))
        .collect())
}
