//! What a sweep or suite does to a scenario before and after loading its world: the team-size
//! axis (`team.size=N` becomes N copies of the base world's first vehicle at the controllers'
//! default cable angles, cable length unchanged, before every other override), `vehicles.*.`
//! keys (one override per vehicle), and for suites the check that the reference stays in the
//! tank.

use crate::control::default_cable_angles;

use super::spec::TEAM_KEY;

/// A scenario override that cannot be expanded against its base world.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ScenarioError(pub String);

/// `overrides` with the team size and `vehicles.*` keys expanded against the base world's text.
pub fn expand(overrides: &[String], world_text: &str) -> Result<Vec<String>, ScenarioError> {
    expand_text(overrides, world_text).map_err(ScenarioError)
}

fn expand_text(overrides: &[String], world_text: &str) -> Result<Vec<String>, String> {
    let world: toml::Table = toml::from_str(world_text)
        .map_err(|e| format!("the base world does not parse: {}", e.message()))?;
    let vehicles = world
        .get("vehicles")
        .and_then(toml::Value::as_array)
        .cloned()
        .unwrap_or_default();
    let mut n = vehicles.len();
    let mut out = Vec::new();
    for o in overrides {
        let (key, value) = o.split_once('=').unwrap_or((o.as_str(), ""));
        if key.trim() == TEAM_KEY {
            n = value
                .trim()
                .parse()
                .map_err(|_| format!("`{o}`: the team size is not a whole number"))?;
            out.push(team(vehicles.first(), n)?);
        } else if let Some(rest) = key.trim().strip_prefix("vehicles.*.") {
            out.extend((0..n).map(|i| format!("vehicles.{i}.{rest}={value}")));
        } else {
            out.push(o.clone());
        }
    }
    Ok(out)
}

/// The `vehicles=[...]` override of `n` copies of `first` on the default fan.
fn team(first: Option<&toml::Value>, n: usize) -> Result<String, String> {
    let first = first.ok_or("`team.size` needs a base world with at least one vehicle")?;
    let team: Vec<toml::Value> = default_cable_angles(n)
        .map(|a| {
            let mut v = first.clone();
            if let Some(t) = v.as_table_mut() {
                let mut start = toml::Table::new();
                start.insert("frame".into(), "cable".into());
                start.insert("angle".into(), a.into());
                start.insert("heading".into(), a.into());
                t.insert("start".into(), toml::Value::Table(start));
            }
            v
        })
        .collect();
    Ok(format!("vehicles={}", toml::Value::Array(team)))
}

/// Whether a field of a world problem (`vehicles[3].cable`) lies under a parameter's key
/// (`vehicles.*.cable.vehicle_attach`, `team.size`), to name the parameters a problem blames.
pub fn blames(field: &str, key: &str) -> bool {
    let f = field.replace('[', ".").replace(']', "");
    if key == TEAM_KEY {
        return f.starts_with("vehicles");
    }
    let (fs, ks): (Vec<&str>, Vec<&str>) = (f.split('.').collect(), key.split('.').collect());
    fs.iter().zip(&ks).all(|(a, b)| *b == "*" || a == b)
}
