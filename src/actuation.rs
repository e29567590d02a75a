//! Thrusters: a requested (f, τ) becomes two forward thruster set points at ±b/2, each clamped
//! to its limits and followed with a first-order lag. This sits between the controller and the
//! plant, so what a controller asks for and what the plant gets are both on record.

use crate::control::Wrench;
use crate::world::Thrusters;

/// Thruster dynamics of every vehicle.
#[derive(Debug, Clone)]
pub struct Actuators {
    cfg: Vec<Thrusters>,
    /// Actual [left, right] thruster forces (N).
    force: Vec<[f64; 2]>,
    /// Per-step lag factor 1 − exp(−dt/lag).
    alpha: Vec<f64>,
}

impl Actuators {
    pub fn new(cfg: Vec<Thrusters>, dt: f64) -> Self {
        let alpha = cfg
            .iter()
            .map(|t| {
                if t.lag > 0.0 {
                    1.0 - (-dt / t.lag).exp()
                } else {
                    1.0
                }
            })
            .collect();
        let force = vec![[0.0; 2]; cfg.len()];
        Actuators { cfg, force, alpha }
    }

    /// Advances the thrusters one step toward `requested`; writes the applied wrench and
    /// whether each vehicle's request was clamped. Returns nothing; allocation-free.
    pub fn step(&mut self, requested: &[Wrench], applied: &mut [Wrench], saturated: &mut [bool]) {
        for i in 0..self.cfg.len() {
            let t = &self.cfg[i];
            let half_b = 0.5 * t.separation;
            let r = requested[i];
            let want = [
                0.5 * r.force - r.torque / t.separation,
                0.5 * r.force + r.torque / t.separation,
            ];
            let mut sat = false;
            for (k, w) in want.iter().enumerate() {
                let c = w.clamp(t.min, t.max);
                sat |= c != *w;
                self.force[i][k] += self.alpha[i] * (c - self.force[i][k]);
            }
            saturated[i] = sat;
            let [l, rt] = self.force[i];
            applied[i] = Wrench {
                force: l + rt,
                torque: (rt - l) * half_b,
            };
        }
    }

    /// Sum of |thruster force| of vehicle `i` (N).
    pub fn effort(&self, i: usize) -> f64 {
        self.force[i][0].abs() + self.force[i][1].abs()
    }
}
