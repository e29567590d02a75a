//! Naming the parameters of a sweep or suite family that a world problem blames. The
//! scenario's overrides themselves, `team.size` and `vehicles.*` keys included, are the world
//! loader's ([`crate::world::apply_override`]), as for `run --set` and Python's `set=`.

/// Whether a field of a world problem (`vehicles[3].cable`) lies under a parameter's key
/// (`vehicles.*.cable.vehicle_attach`, `team.size`), to name the parameters a problem blames:
/// the loader's own rule for which override a problem is located in.
pub fn blames(field: &str, key: &str) -> bool {
    crate::input::strict::reaches(field, &crate::world::override_reach(key))
}
