//! A user's controller: each vehicle steers toward a point ahead of the load's reference (pure
//! pursuit) and thrusts in proportion to its distance. Registered next to the bundled
//! controllers and run on the paper tank: `cargo run --release --example custom_controller`.

use flotilla::control::registry::{Entry, Registry};
use flotilla::control::{wrap_angle, Command, ControlError, Controller, Diagnostics};
use flotilla::control::{Observation, PlantInfo};
use flotilla::runner::Runner;
use flotilla::world::load_world;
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

/// Builds from `[controller.params.pursuit]` (`gain`, optional).
fn build(t: &toml::Table) -> Result<Box<dyn Controller>, String> {
    let gain = t.get("gain").and_then(|g| g.as_float()).unwrap_or(0.05);
    Ok(Box::new(Pursuit { gain, plant: None }))
}

/// Registers `pursuit`, runs it on the paper tank, returns the settled tracking RMS (m).
pub fn run() -> Result<f64, String> {
    let mut registry = Registry::builtin();
    let summary = "pure pursuit of a point ahead";
    registry.register(Entry {
        name: "pursuit",
        summary,
        build,
    })?;
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
    let world = load_world(file.as_ref(), &[]).map_err(|e| format!("{e:?}"))?;
    let ctrl = registry.build(&world.controller, Some("pursuit"))?;
    let m = Runner::new(&world, ctrl).run(None::<std::io::Sink>);
    let m = m.map_err(|e| e.to_string())?;
    println!(
        "pursuit: {}, settled rms {:.4} m",
        m.termination.as_str(),
        m.tracking_rms_settled_m
    );
    Ok(m.tracking_rms_settled_m)
}

#[allow(dead_code)]
fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
