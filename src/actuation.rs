//! Thrusters: a requested (f, τ) becomes two forward thruster set points at ±b/2, each clamped
//! to its limits, zeroed inside the deadband, scaled by the reverse efficiency when negative,
//! and followed with a first-order lag. An optional onboard speed loop first turns f into thrust
//! (a PI loop on the vehicle's surge speed); a dead thruster (scheduled fault) delivers nothing.
//! This sits between the controller and the plant, so what a controller asks for and what the
//! plant gets are both on record.

use crate::plant::BodyState;
use crate::plant::Wrench;
use crate::world::{Drag, SpeedLoop, ThrusterSide, Thrusters, Vehicle};

/// The speed loop's state of one vehicle.
#[derive(Debug, Clone, Copy, Default)]
struct LoopState {
    /// Filtered speed set point (m/s).
    set_point: f64,
    /// ∫ speed error dt (m).
    integral: f64,
}

/// Thruster dynamics of every vehicle.
#[derive(Debug, Clone)]
pub struct Actuators {
    cfg: Vec<Thrusters>,
    drag: Vec<Drag>,
    /// Actual [left, right] thruster forces (N).
    force: Vec<[f64; 2]>,
    /// Per-step lag factor 1 − exp(−dt/lag).
    alpha: Vec<f64>,
    /// [left, right] thrusters that died (a fault).
    dead: Vec<[bool; 2]>,
    loops: Vec<LoopState>,
    dt: f64,
}

/// The steady surge speed u at which Xu·u + Xuu·|u|·u = f (the vehicle's own drag balance).
pub fn steady_speed(d: &Drag, f: f64) -> f64 {
    let a = f.abs();
    let u = if d.xuu > 0.0 {
        2.0 * a / (d.xu + (d.xu * d.xu + 4.0 * d.xuu * a).sqrt())
    } else if d.xu > 0.0 {
        a / d.xu
    } else {
        0.0
    };
    u.copysign(f)
}

impl Actuators {
    /// The actuators of `vehicles` stepped every `dt` (s): each thruster's first-order lag folded
    /// into a per-step factor, no thruster dead.
    pub fn new(vehicles: &[Vehicle], dt: f64) -> Self {
        let cfg: Vec<Thrusters> = vehicles.iter().map(|v| v.thrusters).collect();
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
        let n = cfg.len();
        Actuators {
            cfg,
            drag: vehicles.iter().map(|v| v.drag).collect(),
            force: vec![[0.0; 2]; n],
            alpha,
            dead: vec![[false; 2]; n],
            loops: vec![LoopState::default(); n],
            dt,
        }
    }

    /// Kills a thruster of vehicle `i` for the rest of the run (its force drops to 0 at once).
    pub fn kill(&mut self, i: usize, side: ThrusterSide) {
        for (k, s) in [ThrusterSide::Left, ThrusterSide::Right]
            .into_iter()
            .enumerate()
        {
            if side == s || side == ThrusterSide::Both {
                self.dead[i][k] = true;
                self.force[i][k] = 0.0;
            }
        }
    }

    /// The surge thrust the onboard speed loop of vehicle `i` asks for, given the requested
    /// force `f` and the vehicle's state.
    fn speed_loop(&mut self, i: usize, l: &SpeedLoop, f: f64, s: &BodyState) -> f64 {
        let t = &self.cfg[i];
        let target = steady_speed(&self.drag[i], f);
        let st = &mut self.loops[i];
        st.set_point = if l.time_constant > 0.0 {
            st.set_point + (1.0 - (-self.dt / l.time_constant).exp()) * (target - st.set_point)
        } else {
            target
        };
        let (sn, cs) = s.heading.sin_cos();
        let u = s.velocity.x * cs + s.velocity.y * sn;
        let e = st.set_point - u;
        let trial = st.integral + e * self.dt;
        let raw = l.kp * e + l.ki * trial;
        // conditional integration: integrate unless the output is beyond the surge capacity
        // and the error would push it further
        let (lo, hi) = (2.0 * t.min, 2.0 * t.max);
        if (lo..=hi).contains(&raw) || (raw > hi && e < 0.0) || (raw < lo && e > 0.0) {
            st.integral = trial;
        }
        l.kp * e + l.ki * st.integral
    }

    /// Advances the thrusters one step toward `requested`, with each vehicle's true state
    /// `states` (for the speed loops); writes the applied wrench and whether each vehicle's
    /// request was not met (clamped by a limit, or asked of a dead thruster). Allocation-free.
    pub fn step(
        &mut self,
        requested: &[Wrench],
        states: &[BodyState],
        applied: &mut [Wrench],
        saturated: &mut [bool],
    ) {
        for i in 0..self.cfg.len() {
            let t = self.cfg[i];
            let half_b = 0.5 * t.separation;
            let r = requested[i];
            let f = match (&t.speed_loop, states.get(i)) {
                (Some(l), Some(s)) => self.speed_loop(i, l, r.force, s),
                _ => r.force,
            };
            let want = [
                0.5 * f - r.torque / t.separation,
                0.5 * f + r.torque / t.separation,
            ];
            let mut sat = false;
            for (k, w) in want.iter().enumerate() {
                if self.dead[i][k] {
                    sat |= *w != 0.0;
                    continue;
                }
                let mut c = w.clamp(t.min, t.max);
                sat |= c != *w;
                if c.abs() < t.deadband {
                    c = 0.0;
                } else if c < 0.0 {
                    c *= t.reverse_efficiency;
                }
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

    /// Actual [left, right] thruster forces of vehicle `i` (N).
    pub fn thruster_forces(&self, i: usize) -> [f64; 2] {
        self.force[i]
    }
}
