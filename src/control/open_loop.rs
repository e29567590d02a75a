//! `open_loop`: the nominal feedforward from the reference alone, no feedback at all. Each
//! vehicle pulls an equal share of the load's nominal tow force (its drag and inertia along the
//! reference) plus its own drag and inertia, and turns at the reference turn rate. It is the
//! lower bound any feedback controller has to beat.

use serde::Deserialize;

use super::{
    after_reset, nominal_tow_force, Command, ControlError, Controller, Diagnostics, Observation,
    PlantInfo,
};

/// Parameters of `open_loop` (`[controller.params.open_loop]`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Scale on the feedforward thrust (1 = nominal).
    pub gain: Option<f64>,
}

/// The `open_loop` controller: the nominal feedforward from the reference alone, no feedback.
pub struct OpenLoop {
    gain: f64,
    plant: Option<PlantInfo>,
}

impl OpenLoop {
    /// The controller with parameters `p` (gain 1 when omitted); refuses a gain that is not finite
    /// and ≥ 0.
    pub fn new(p: Params) -> Result<Self, crate::control::ParamError> {
        let gain = p.gain.unwrap_or(1.0);
        if !gain.is_finite() || gain < 0.0 {
            return Err(format!("gain must be a finite number ≥ 0 (got {gain})").into());
        }
        Ok(OpenLoop { gain, plant: None })
    }
}

impl Controller for OpenLoop {
    fn reset(&mut self, plant: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
        self.plant = Some(plant.clone());
        Ok(())
    }

    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        _diag: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        let plant = after_reset(&self.plant)?;
        let r = &obs.reference;
        let n = plant.vehicles.len().max(1) as f64;
        let share = nominal_tow_force(&plant.load, r) / n;
        for (c, v) in cmd.vehicles.iter_mut().zip(&plant.vehicles) {
            let d = &v.body.drag;
            let own = v.body.mass * r.speed_rate + d.xu * r.speed + d.xuu * r.speed * r.speed;
            c.force = self.gain * (share + own);
            let w = r.turn_rate;
            c.torque = v.body.inertia * r.turn_accel + d.nr * w + d.nrr * w.abs() * w;
        }
        Ok(())
    }
}
