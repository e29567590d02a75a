//! A user's controller: each vehicle steers toward a point ahead of the load's reference (pure
//! pursuit) and thrusts in proportion to its distance. Registered next to the bundled
//! controllers, it is named in its own world file (`examples/custom_controller.toml`:
//! `[controller] kind = "pursuit"`), which the library compiles against the registry.
//!
//! `cargo run --release --example custom_controller` runs that world through the library;
//! with arguments the example is the whole `flotilla` command line over the extended
//! registry: `cargo run --release --example custom_controller -- compare
//! examples/custom_controller.toml --controllers pursuit,geometric`.

use flotilla::control::registry::{Entry, Registry};
use flotilla::control::{wrap_angle, Command, ControlError, Controller, Diagnostics};
use flotilla::control::{Observation, ParamError, PlantInfo};
use flotilla::runner::Episode;
use flotilla::world::Model;
use nalgebra::Vector2;

struct Pursuit {
    gain: f64,                // N per metre of distance to the aim point
    plant: Option<PlantInfo>, // what the controller believes: masses, cables, thruster limits
}

impl Controller for Pursuit {
    fn reset(&mut self, plant: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
        self.plant = Some(plant.clone());
        Ok(())
    }

    fn update(
        &mut self,
        o: &Observation,
        cmd: &mut Command,
        d: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        let plant = self.plant.as_ref().ok_or(ControlError("no reset".into()))?;
        let (s, c) = o.reference.heading.sin_cos();
        for (i, (w, v)) in cmd.vehicles.iter_mut().zip(&plant.vehicles).enumerate() {
            let Some(m) = o.vehicles[i] else { continue }; // dropout: hold the last command
            let side = if i % 2 == 0 { 0.15 } else { -0.15 }; // 0.4 m ahead, beside the path
            let aim = o.reference.position + Vector2::new(0.4 * c - side * s, 0.4 * s + side * c);
            let to = aim - m.position;
            w.force = (self.gain * to.norm()).min(2.0 * v.thrusters.max);
            let err = wrap_angle(to.y.atan2(to.x) - m.heading); // heading PD, ω_n = 4 rad/s
            w.torque = v.body.inertia * (16.0 * err - 8.0 * m.yaw_rate);
            d.set(["aim_0", "aim_1", "aim_n"][i.min(2)], to.norm()); // logged as d_aim_0, …
        }
        Ok(())
    }
}

/// Builds from `[controller.params.pursuit]` (`gain`, optional, > 0).
fn build(t: &toml::Table) -> Result<Box<dyn Controller>, ParamError> {
    let gain = match t.get("gain") {
        None => 0.05,
        Some(g) => g
            .as_float()
            .filter(|g| g.is_finite() && *g > 0.0)
            .ok_or("gain must be a finite number > 0")?,
    };
    Ok(Box::new(Pursuit { gain, plant: None }))
}

/// The bundled controllers and `pursuit`.
pub fn registry() -> Registry {
    let mut registry = Registry::builtin();
    let summary = "pure pursuit of a point ahead";
    registry
        .register(Entry {
            name: "pursuit",
            summary,
            build,
        })
        .expect("a new name");
    registry
}

/// The example's world file, which names `pursuit`.
pub const WORLD: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/custom_controller.toml"
);

/// Compiles the example's world against the extended registry and runs its episode; returns
/// the settled tracking RMS (m).
pub fn run() -> Result<f64, String> {
    let registry = registry();
    let model = Model::load(WORLD.as_ref(), &[], &registry).map_err(|e| format!("{e:?}"))?;
    let m = Episode::of(&model)
        .runner(&model, &registry)
        .map_err(|e| e.to_string())?
        .run(None::<std::io::Sink>)
        .map_err(|e| e.to_string())?;
    println!(
        "pursuit: {}, settled rms {:.4} m",
        m.termination.as_str(),
        m.tracking_rms_settled_m
    );
    Ok(m.tracking_rms_settled_m)
}

#[allow(dead_code)]
fn main() -> std::process::ExitCode {
    if std::env::args_os().len() > 1 {
        return flotilla::cli::main_with(&registry());
    }
    match run() {
        Ok(_) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
