//! `--set` overrides (`dotted.path=value`), applied to a world file's TOML document before it
//! is read, so that they get exactly the file's checks. Besides a key that names one item
//! (`vehicles.0.mass`, array indices as numbers), the same two keys a sweep or suite family
//! takes: `vehicles.*.<field>` sets the field on every vehicle the document has at that point,
//! and `team.size=N` replaces the team by N copies of its first vehicle on the controllers'
//! default fan ([`default_cable_angles`]: cable length and everything else unchanged). Every
//! shell (`run`, `compare`, sweeps and suites, Python's `set=`) goes through here.

use thiserror::Error;
use toml_edit::{value, DocumentMut, InlineTable, Item, Value};

use crate::geometry::default_cable_angles;

/// The override key that sets the team size N: N copies of the world's first vehicle at the
/// default cable angles. Applied in order like any override, so it comes before the keys that
/// set the copies' fields.
pub const TEAM_KEY: &str = "team.size";
/// The largest team `team.size` may ask for (each copy is a vehicle to simulate).
pub const MAX_TEAM: usize = 128;

/// The key prefix that reaches every vehicle.
const EVERY_VEHICLE: &str = "vehicles.*.";

/// Applies one override: `team.size=N`, `vehicles.*.<field>=value` on every vehicle, or
/// `dotted.path=value` on one item. The value is read as a TOML value, or as a string when it
/// is not one.
pub fn apply_override(doc: &mut DocumentMut, spec: &str) -> Result<(), OverrideError> {
    let Some((key, raw)) = spec.split_once('=') else {
        return apply_one(doc, spec); // its message
    };
    let key = key.trim();
    if key == TEAM_KEY {
        return set_team(doc, raw.trim());
    }
    if let Some(rest) = key.strip_prefix(EVERY_VEHICLE) {
        let n = team_len(doc);
        if n == 0 {
            return Err(format!("--set key `{key}`: the world has no vehicles").into());
        }
        for i in 0..n {
            apply_one(doc, &format!("vehicles.{i}.{rest}={raw}"))?;
        }
        return Ok(());
    }
    apply_one(doc, spec)
}

/// The key an override reaches in the world, for locating the problems it causes:
/// `vehicles` for `team.size`, its own key otherwise (`*` reaching any one vehicle).
pub(crate) fn reach(spec: &str) -> String {
    let key = spec.split_once('=').map_or(spec, |(k, _)| k).trim();
    if key == TEAM_KEY {
        "vehicles".to_string()
    } else {
        key.to_string()
    }
}

/// How many vehicles the document has (a `[[vehicles]]` array or an inline array).
fn team_len(doc: &DocumentMut) -> usize {
    match doc.get("vehicles") {
        Some(Item::ArrayOfTables(a)) => a.len(),
        Some(Item::Value(Value::Array(a))) => a.len(),
        _ => 0,
    }
}

/// `team.size=N`: the team replaced by N copies of its first vehicle, each starting on the
/// default fan (`start = { frame = "cable", angle = a, heading = a }`).
fn set_team(doc: &mut DocumentMut, raw: &str) -> Result<(), OverrideError> {
    let n: usize = match raw.parse() {
        Ok(n) if (1..=MAX_TEAM).contains(&n) => n,
        _ => {
            return Err(format!(
                "--set `{TEAM_KEY}={raw}`: the team size must be a whole number from 1 to \
                 {MAX_TEAM}"
            )
            .into())
        }
    };
    let first = match doc.get("vehicles") {
        Some(Item::ArrayOfTables(a)) => a.get(0).cloned(),
        Some(Item::Value(Value::Array(a))) => a
            .get(0)
            .and_then(Value::as_inline_table)
            .map(|t| t.clone().into_table()),
        _ => None,
    };
    let Some(first) = first else {
        return Err(format!("--set `{TEAM_KEY}`: the world has no vehicle to copy").into());
    };
    let mut team = toml_edit::ArrayOfTables::new();
    for a in default_cable_angles(n) {
        let mut v = first.clone();
        let mut start = InlineTable::new();
        start.insert("frame", "cable".into());
        start.insert("angle", a.into());
        start.insert("heading", a.into());
        v.insert("start", value(start));
        team.push(v);
    }
    doc.insert("vehicles", Item::ArrayOfTables(team));
    Ok(())
}

/// A `--set` override that cannot be applied (not `key=value`, a key that does not reach
/// into the document, a value that starts like a number but is not one).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{0}")]
pub struct OverrideError(pub String);

impl From<String> for OverrideError {
    fn from(m: String) -> Self {
        OverrideError(m)
    }
}

/// Applies one `dotted.path=value` override to the one item its key names.
fn apply_one(doc: &mut DocumentMut, spec: &str) -> Result<(), OverrideError> {
    let (key, raw) = spec
        .split_once('=')
        .ok_or_else(|| format!("--set expects key=value, got `{spec}`"))?;
    let key = key.trim();
    if key.chars().chain(raw.chars()).any(char::is_control) {
        // a newline would let `a=1\nb=2` set `a` and silently drop the rest
        return Err(format!(
            "--set `{}`: keys and values must be one line without control characters",
            spec.escape_debug()
        )
        .into());
    }
    let raw = raw.trim();
    let value: Value = match format!("v = {raw}").parse::<DocumentMut>() {
        Ok(d) => match d.get("v").and_then(|i| i.as_value()) {
            Some(v) => v.clone(),
            None => Value::from(raw),
        },
        // a bare word is a string (`--set controller.kind=geometric`), but what starts like a
        // number is one: `1e400` is an overflow, not the string "1e400"
        Err(e) if raw.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c)) => {
            return Err(format!("`{raw}` is not a TOML number: {}", e.message().trim()).into());
        }
        Err(_) => Value::from(raw),
    };
    let segs: Vec<&str> = key.split('.').collect();
    if segs.iter().any(|s| s.is_empty()) {
        return Err(format!("--set key `{key}` has an empty segment").into());
    }
    let mut item: &mut Item = doc.as_item_mut();
    for (n, seg) in segs.iter().enumerate() {
        let last = n + 1 == segs.len();
        // a value in place of one `[[vehicles]]` element is dropped when the document is
        // written back: `vehicles.0=5` silently deleted the vehicle
        if last && item.is_array_of_tables() && seg.parse::<usize>().is_ok() {
            let walked = segs[..n].join(".");
            return Err(format!(
                "--set key `{key}` names a whole `[[{walked}]]` element; set its fields one by \
                 one (`{key}.<field>=<value>`)"
            )
            .into());
        }
        let exists = match seg.parse::<usize>() {
            Ok(i) => item.get(i).is_some(),
            Err(_) => item.get(*seg).is_some(),
        };
        if !exists {
            let walked = segs[..n].join(".");
            let Some(t) = item.as_table_like_mut() else {
                return Err(format!("--set key `{key}`: `{walked}` has no element `{seg}`").into());
            };
            if seg.parse::<usize>().is_ok() {
                return Err(format!("--set key `{key}`: `{walked}` is not an array").into());
            }
            // new keys are allowed (optional fields); the world's own rules judge them
            t.insert(
                seg,
                if last {
                    Item::Value(value.clone())
                } else {
                    Item::Table(toml_edit::Table::new())
                },
            );
        }
        item = match seg.parse::<usize>() {
            Ok(i) => item.get_mut(i),
            Err(_) => item.get_mut(*seg),
        }
        .ok_or_else(|| format!("--set key `{key}`: cannot reach `{seg}`"))?;
        if last {
            let decor = item.as_value().map(|v| v.decor().clone());
            let mut v = value.clone();
            if let Some(d) = decor {
                *v.decor_mut() = d;
            }
            *item = Item::Value(v);
        }
    }
    Ok(())
}
