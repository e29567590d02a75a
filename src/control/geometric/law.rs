//! One evaluation of the law ([`Geometric::law`]): backstepping on the load, the inverse problem
//! and its allocation over the cables, then each vehicle's heading (the cable-angle law, the
//! clearance check), torque and surge force (the taut-cable surge plan, the tension loop, the
//! slack swing), with the guards' thresholds.

use super::{formation_turn, heading_torque, CableAngleLaw, Geometric, HeadingLaw, LawReport};
use crate::control::allocation::{distribute, AllocStatus};
use crate::control::clearance::{within_reach, Placed, Turning};
use crate::control::line::LineLoad;
use crate::control::{
    after_reset, wrap_angle, BodyMeasurement, ControlError, ReferenceSample, Wrench,
};
use crate::geometry::{n, u, TowModel, VehicleModel};

/// The angular step of the clearance check's sweep (rad).
const CLEARANCE_STEP: f64 = 0.035;

/// Guard thresholds on |b_i|/l_i (notes §3.4).
const B_SMALL: f64 = 0.3;
const B_SINGULAR: f64 = 0.1;

/// The slack swing (`slack_swing`) acts only on a vehicle whose axis is more than 30° off its
/// cable (|sin| > 0.5), where its surge moves it across the cable; its surge-speed loop's
/// bandwidth (1/s; 2, 4 and 8 gave the same standard suite).
const SWING_ACROSS: f64 = 0.5;
const SWING_GAIN: f64 = 4.0;

impl Geometric {
    /// The model the controller believes (for tests).
    pub fn model(&self) -> Option<&TowModel> {
        self.model.as_ref()
    }

    /// Evaluates the law on one (load, vehicles) state: writes each vehicle's (f_i, τ_i) into
    /// `out` and returns the report. Vehicle measurements are of hull centres.
    pub fn law(
        &mut self,
        load: &BodyMeasurement,
        vehicles: &[BodyMeasurement],
        r: &ReferenceSample,
        out: &mut [Wrench],
    ) -> Result<LawReport, ControlError> {
        let model = after_reset(&self.model)?;
        let p = &self.p;
        let nv = model.n();
        // state in the model's chart
        let th = load.heading;
        let (uu, nn) = (u(th), n(th));
        let v = load.velocity.dot(&uu);
        let w = load.yaw_rate;
        self.q[0] = load.position.x;
        self.q[1] = load.position.y;
        self.q[2] = th;
        self.nu[0] = v;
        self.nu[1] = w;
        for (i, m) in vehicles.iter().enumerate() {
            let (s, c) = m.heading.sin_cos();
            let a = self.attach[i];
            self.q[3 + 3 * i] = m.position.x + c * a.x - s * a.y;
            self.q[4 + 3 * i] = m.position.y + s * a.x + c * a.y;
            self.q[5 + 3 * i] = m.heading;
            self.nu[2 + i] = m.yaw_rate;
        }

        // 1. backstepping (notes §4.2)
        let d = r.position - self.reference_offset.0 - load.position;
        let e3 = wrap_angle(r.heading - self.reference_offset.1 - th);
        let e1 = th.cos() * d.x + th.sin() * d.y;
        let e2 = -th.sin() * d.x + th.cos() * d.y;
        let (se, ce) = e3.sin_cos();
        let (vr, wr) = (r.speed, r.turn_rate);
        let e1d = w * e2 - v + vr * ce;
        let e2d = -w * e1 + vr * se;
        let e3d = wr - w;
        let vc = vr * ce + p.k1 * e1;
        let uw = p.k2 * vr * e2 + p.k3 * vr * se;
        let uwd =
            p.k2 * (r.speed_rate * e2 + vr * e2d) + p.k3 * (r.speed_rate * se + vr * ce * e3d);
        // the yaw-rate correction, smoothly bounded by turn_max: a formation on cables as long
        // as the paper tank's cannot follow the load through the turn the unbounded law asks
        // of it from a 15° start (docs/controllers.md)
        let (wc, wcd) = if p.turn_max > 0.0 {
            let sat = (uw / p.turn_max).tanh();
            (
                wr + p.turn_max * sat,
                r.turn_accel + (1.0 - sat * sat) * uwd,
            )
        } else {
            (wr + uw, r.turn_accel + uwd)
        };
        let vcd = r.speed_rate * ce - vr * se * e3d + p.k1 * e1d;
        let (z1, z2) = (v - vc, w - wc);
        let a = vcd + p.lambda1 * e1 - p.k4 * z1;
        let alpha = wcd + p.lambda2 * se - p.k5 * z2;
        let lyapunov = 0.5 * (e1 * e1 + e2 * e2)
            + (1.0 - ce) / p.k2
            + z1 * z1 / (2.0 * p.lambda1)
            + z2 * z2 / (2.0 * p.k2 * p.lambda2);

        // 2. inverse problem (notes §3.4)
        let dd = model.tow_offset;
        let no_yaw_authority = dd.abs() < 1e-3;
        let fu = model.load_mass * a + model.load_surge_drag(v);
        let fn_ = if no_yaw_authority {
            0.0
        } else {
            (model.load_inertia * alpha + model.load_yaw_drag(w)) / dd
        };
        let fc = fu * uu + fn_ * nn;
        let fc_full = fc;
        let (mut b_small, mut b_singular) = (false, false);
        let mut clear_clipped = false;
        let fan = self.fan_scale(r, dd);
        let mut cable_slow = false;
        let mut slack_swung = false;
        for i in 0..nv {
            let t = model.cable_terms(&self.q, &self.nu, i);
            self.rho[i] = t.r / t.len;
            self.terms[i] = t;
        }
        // a line in the water pulls the load and its vehicle besides its tension (dry ropes:
        // nothing)
        let fc = if self.lines.iter().all(|l| l.is_dry()) {
            fc
        } else {
            let v_tow = load.velocity + (w * dd) * nn;
            let mut fc = fc;
            for (i, m) in vehicles.iter().enumerate() {
                let v_hitch = m.point_velocity(self.line_attach[i]);
                let l = LineLoad::of(
                    &self.lines[i],
                    self.cable_len[i],
                    self.rho[i],
                    v_tow,
                    v_hitch,
                );
                fc -= l.at_load;
                self.line_loads[i] = l;
                self.chord_rate[i] = self.rho[i].dot(&(v_hitch - v_tow));
            }
            fc
        };
        let status = if self.active.iter().all(|a| *a) {
            distribute(&self.rho, fc, p.t_min, p.t_max, &mut self.tensions)
        } else {
            // capacity reserved at reset: no allocation here
            self.rho_active.clear();
            self.t_active.clear();
            for (r, on) in self.rho.iter().zip(&self.active) {
                if *on {
                    self.rho_active.push(*r);
                    self.t_active.push(0.0);
                }
            }
            let st = distribute(&self.rho_active, fc, p.t_min, p.t_max, &mut self.t_active);
            let mut k = 0;
            for (t, on) in self.tensions.iter_mut().zip(&self.active) {
                *t = if *on {
                    k += 1;
                    self.t_active[k - 1]
                } else {
                    0.0
                };
            }
            st
        };
        let shortfall = if status == AllocStatus::Soft {
            let mut got = -fc;
            for (t, r) in self.tensions.iter().zip(&self.rho) {
                got += *t * r;
            }
            got.norm()
        } else {
            0.0
        };
        // tension-aware: an unreachable demand would have the vehicles brake (or push) for a load
        // acceleration the cables cannot give; plan for the one the allocated tensions give
        let (a, alpha) = if self.consistent && status == AllocStatus::Soft {
            // fc is the part the tensions are to give (the lines' own pull taken out)
            let mut fa = fc_full - fc;
            for (t, r) in self.tensions.iter().zip(&self.rho) {
                fa += *t * r;
            }
            let a_got = (fa.dot(&uu) - model.load_surge_drag(v)) / model.load_mass;
            let alpha_got = if no_yaw_authority {
                alpha
            } else {
                (fa.dot(&nn) * dd - model.load_yaw_drag(w)) / model.load_inertia
            };
            (a_got, alpha_got)
        } else {
            (a, alpha)
        };
        if p.clearance > 0.0 {
            for (j, m) in vehicles.iter().enumerate() {
                self.placed[j] = Placed::new(&self.hulls[j], m.position, m.heading);
            }
        }
        for i in 0..nv {
            let veh: &VehicleModel = &model.vehicles[i];
            let t = self.terms[i];
            let ratio = t.b / t.len;
            b_small |= ratio.abs() < B_SMALL;
            let mut swing = None;
            // 3. heading law (notes §4.3)
            let (th_d, thd_d, thdd_d) = match p.heading_law {
                HeadingLaw::Paper => (r.heading, r.turn_rate, r.turn_accel),
                HeadingLaw::CableAngle => {
                    let law = CableAngleLaw {
                        k_phi: p.k_phi,
                        eps_max: p.eps_max,
                        v_min: p.v_min,
                    };
                    let (delta, delta_d) = formation_turn(p.formation_turn, t.len, r);
                    let phi_i = self.slot(i, fan) + delta;
                    let h = law.heading(t.r, th, v, w, dd, (phi_i, delta_d));
                    cable_slow |= h.slow;
                    // in the blind spot with the cable measurably slack, the taut-cable surge
                    // plan does not hold (the vehicle is free) and the heading cannot steer the
                    // cable: the surge carries the vehicle across its cable at the law's rate
                    let slack = self.cable_len[i] - t.len;
                    // sin(θ_i − ψ_i) = −e_i/l_i (e_i = r_i·n_i)
                    let across = -t.e / t.len;
                    if h.slow
                        && p.slack_swing > 0.0
                        && slack > p.slack_swing * self.cable_len[i]
                        && across.abs() > SWING_ACROSS
                    {
                        swing = Some((h.cross / across).clamp(-p.swing_speed, p.swing_speed));
                    }
                    (h.heading, h.rate, 0.0)
                }
            };
            // a vehicle yawed across its cable sweeps its hull into its neighbour's: turn only
            // as far as stays clear, the formation's rotation the rate fed forward there
            let (th_d, thd_d) = if p.clearance > 0.0 && nv > 1 {
                let m = &vehicles[i];
                let hitch = m.position + self.hitch_x[i] * u(m.heading);
                self.near.clear(); // capacity reserved at reset
                for (j, o) in self.placed.iter().enumerate() {
                    if j != i
                        && within_reach(&self.hulls[i], hitch, self.hitch_x[i], o, p.clearance)
                    {
                        self.near.push(*o);
                    }
                }
                let turning = Turning {
                    outline: self.hulls[i],
                    hitch,
                    hitch_offset: self.hitch_x[i],
                    others: &self.near,
                    margin: p.clearance,
                };
                match turning.heading(m.heading, th_d, CLEARANCE_STEP) {
                    (h, true) => {
                        clear_clipped = true;
                        (h, w)
                    }
                    (_, false) => (th_d, thd_d),
                }
            } else {
                (th_d, thd_d)
            };
            let wi = vehicles[i].yaw_rate;
            // a hitch off the centre couples the vehicle's yaw to its line's transverse swing:
            // the heading loop is held below the line's mode, but not below a fraction of its
            // own rate, which the formation needs
            let omega_h = if p.heading_mode_fraction > 0.0
                && self.hitch_x[i] != 0.0
                && !self.lines[i].is_dry()
            {
                let w = self.omega_n[i];
                w.min(p.heading_mode_fraction * self.line_mode(i, p.t_min))
                    .max(p.heading_mode_floor * w)
            } else {
                self.omega_n[i]
            };
            let torque = heading_torque(
                veh.inertia,
                veh.drag_w + veh.drag_ww * wi.abs(),
                omega_h,
                p.heading_zeta,
                &vehicles[i],
                (th_d, thd_d, thdd_d),
            );
            // the yaw acceleration the heading loop asks for; with a hitch the vehicle's surge
            // depends on it (η_i ω̇_i) and the planned tension's moment −T_i h_i e_i/l_i acts on
            // the yaw, fed forward (both vanish at h = 0: the paper's law)
            let wdot = (torque - veh.yaw_drag(wi)) / veh.inertia;
            let surge = vehicles[i].velocity.dot(&u(vehicles[i].heading));
            let force = if let Some(vd) = swing {
                slack_swung = true;
                veh.surge_drag(vd) + veh.mass * SWING_GAIN * (vd - surge) + self.tensions[i] * ratio
            } else if ratio.abs() < B_SINGULAR {
                b_singular = true;
                veh.surge_drag(surge)
            } else {
                veh.mass * (t.beta * a + t.gamma * alpha + t.eta * wdot + t.kappa)
                    + veh.surge_drag(t.v_i)
                    + self.tensions[i] * ratio
            };
            let gain = if self.lines[i].is_dry() {
                p.tension_gain
            } else {
                p.line_tension_gain
            };
            let fb = match self.measured.get(i) {
                Some(tm) if gain > 0.0 && tm.is_finite() => {
                    gain * (self.tensions[i] - tm) / ratio.abs().max(B_SINGULAR)
                }
                _ => 0.0,
            };
            let force = force + fb;
            let torque = torque + self.tensions[i] * veh.hitch * t.e / t.len;
            // the line's own pull on the vehicle, at its hitch, cancelled like the tension's
            let (force, torque) = if self.lines[i].is_dry() || ratio.abs() < B_SINGULAR {
                (force, torque)
            } else {
                let l = self.line_loads[i];
                let g = l.at_vehicle;
                let arm = vehicles[i].arm(self.line_attach[i]);
                // the chord the line has at its planned tension (a circular arc whose ends
                // leave the chord at φ = |R|/T, capped at bow_max), held by a loop on the
                // measured chord (the rigid-cable plan keeps a chord, it does not restore
                // one), no faster than a fraction of the line's own first transverse mode at
                // the tension it is planned to carry: a heavy line straightens slower than a
                // light one, and a loop faster than the line chases its lag
                let wc = if p.chord_mode_fraction > 0.0 {
                    p.chord_omega_n
                        .min(p.chord_mode_fraction * self.line_mode(i, p.t_min))
                } else {
                    p.chord_omega_n
                };
                let chord = if wc > 0.0 {
                    let phi = (l.across / self.tensions[i].max(1e-12)).min(p.bow_max);
                    let target = if phi > 0.0 {
                        self.cable_len[i] * phi.sin() / phi
                    } else {
                        self.cable_len[i]
                    };
                    veh.mass * (wc * wc * (target - t.len) - 2.0 * wc * self.chord_rate[i])
                        / ratio.abs().max(B_SMALL).copysign(ratio)
                } else {
                    0.0
                };
                (
                    force - g.dot(&u(vehicles[i].heading)) + chord,
                    torque - (arm.x * g.y - arm.y * g.x),
                )
            };
            out[i] = Wrench { force, torque };
        }
        Ok(LawReport {
            e1,
            e2,
            e3,
            lyapunov,
            a,
            alpha,
            infeasible: status == AllocStatus::Soft,
            shortfall,
            b_small,
            b_singular,
            no_yaw_authority,
            clearance: clear_clipped,
            cable_slow,
            slack_swing: slack_swung,
        })
    }

    /// First transverse mode (rad/s) of vehicle i's line in the water at its planned tension
    /// (not below `t_min`): (π/L)·sqrt(T/μ′), μ′ its mass per metre with the water it carries.
    fn line_mode(&self, i: usize, t_min: f64) -> f64 {
        std::f64::consts::PI / self.cable_len[i]
            * (self.tensions[i].max(t_min) / self.lines[i].mass).sqrt()
    }

    /// Planned tensions of the last evaluation (N).
    pub fn planned_tensions(&self) -> &[f64] {
        &self.tensions
    }
}
