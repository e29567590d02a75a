//! Naming the parameters of a sweep or suite family that a world problem blames. The
//! scenario's overrides themselves, `team.size` and `vehicles.*` keys included, are the world
//! loader's ([`crate::world::apply_override`]), as for `run --set` and Python's `set=`.

use super::spec::TEAM_KEY;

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
