//! The formation's planning: how far the fan turns into the reference's turns
//! ([`formation_turn`]), how far it widens so that neighbouring hulls keep clear
//! ([`Geometric::fan_scale`]), and each vehicle's slot and nominal cable angle in it.

use nalgebra::Vector2;

use super::Geometric;
use crate::control::{wrap_angle, ReferenceSample};

/// How far the formation turns into the reference's turn, and how fast: g·asin(l κ/2) for a
/// cable of length `len` on a path of curvature κ (signed, + to the left), the angle at the tow
/// point between the tangent and the chord to the point one cable length ahead on the path,
/// scaled by `g` (0: the fixed formation). In a turn tighter than the cables are long the outer
/// vehicle of a fixed fan would need an angle to its cable past the clip; turned inwards the fan
/// follows the path.
pub fn formation_turn(g: f64, len: f64, r: &ReferenceSample) -> (f64, f64) {
    if g == 0.0 || r.speed <= 1e-6 {
        return (0.0, 0.0);
    }
    let kappa = r.turn_rate / r.speed;
    let kappa_d = (r.turn_accel * r.speed - r.turn_rate * r.speed_rate) / (r.speed * r.speed);
    let x = 0.5 * len * kappa;
    const X_MAX: f64 = 0.9;
    if x.abs() >= X_MAX {
        (g * X_MAX.copysign(x).asin(), 0.0)
    } else {
        (g * x.asin(), g * 0.5 * len * kappa_d / (1.0 - x * x).sqrt())
    }
}

/// The largest nominal cable angle (rad) [`Geometric::fan_scale`] widens the fan to, and the
/// margin over the cable law's blind spot it keeps: the outer angle stays below
/// acos(`FAN_REACH`·v_min/v), where the outer vehicle's tow point still moves along its cable
/// at 1.5 v_min (the law cannot steer a vehicle past acos(v_min/v): 73° at 7 cm/s, 62° at the
/// lemniscate's 4.2 cm/s turn, where a fan widened to 60° stranded its outer vehicles).
const FAN_MAX: f64 = 60.0 * std::f64::consts::PI / 180.0;
const FAN_REACH: f64 = 1.5;

impl Geometric {
    /// How far the fan widens (the factor ≥ 1 on every φ_i*'s offset from the fan's middle,
    /// midway between its edges: 0 for the symmetric default) for the reference `r` and tow
    /// offset `d`, with `slot_margin`: in a steady turn at the reference's speed and yaw rate
    /// each vehicle heads along the load's velocity at its hitch, ε_i across its cable; two
    /// neighbouring hulls yawed ε a chord s apart are s·cos ε apart across their axes and s·sin ε
    /// along them, and clear when either leaves their width (or length) and the margin. The fan
    /// widens until each neighbouring pair's chord does, its edges at most `FAN_MAX` and
    /// short of the cable law's blind spot at the reference's speed (`FAN_REACH`).
    /// ε is taken at the angles turned into the turn (`formation_turn`), where the vehicles sit
    /// (left out, the spacing it asks for differs enough to lose suite scenarios).
    pub fn fan_scale(&self, r: &ReferenceSample, d: f64) -> f64 {
        let m = self.p.slot_margin;
        if m <= 0.0 || self.fan_order.len() < 2 {
            return 1.0;
        }
        let delta = formation_turn(self.p.formation_turn, self.cable_len[0], r).0;
        let (v, w) = (r.speed, r.turn_rate);
        let yaw = |i: usize| {
            let (phi, len) = (self.phi_star[i] + delta, self.cable_len[i]);
            let p = Vector2::new(d + len * phi.cos(), len * phi.sin());
            let vel = Vector2::new(v - w * p.y, w * p.x);
            if vel.norm() < 1e-9 {
                0.0
            } else {
                wrap_angle(vel.y.atan2(vel.x) - phi).abs().min(1.5)
            }
        };
        let (mut k, mut outer) = (1.0f64, 0.0f64);
        for pair in self.fan_order.windows(2) {
            let (i, j) = (pair[0], pair[1]);
            outer = outer
                .max((self.phi_star[i] - self.fan_mid).abs())
                .max((self.phi_star[j] - self.fan_mid).abs());
            let e = yaw(i).max(yaw(j));
            let (hi, hj) = (&self.hulls[i], &self.hulls[j]);
            let width = hi.radius + hj.radius + m;
            let length = hi.half_length + hi.radius + hj.half_length + hj.radius + m;
            let chord = (width / e.cos()).min(length / e.sin().max(1e-9));
            let len = 0.5 * (self.cable_len[i] + self.cable_len[j]);
            let need = 2.0 * (chord / (2.0 * len)).min(1.0).asin();
            let have = (self.phi_star[i] - self.phi_star[j]).abs();
            if have > 1e-9 {
                k = k.max(need / have);
            }
        }
        if outer > 0.0 {
            let reach = (FAN_REACH * self.p.v_min / v.max(1e-9)).min(1.0).acos();
            k = k.min((FAN_MAX.min(reach) - self.fan_mid.abs()) / outer);
        }
        k.max(1.0)
    }

    /// Vehicle `i`'s slot angle in the load frame (rad) with the fan widened `k`-fold about its
    /// middle: φ_m + k (φ_i* − φ_m).
    pub(super) fn slot(&self, i: usize, k: f64) -> f64 {
        self.fan_mid + k * (self.phi_star[i] - self.fan_mid)
    }

    /// The fan's widening on the reference `r` at the model's tow offset ([`Self::fan_scale`]),
    /// once per tick for every [`Self::nominal_angle`].
    pub(crate) fn fan_for(&self, r: &ReferenceSample) -> f64 {
        let d = self.model.as_ref().map_or(0.0, |m| m.tow_offset);
        self.fan_scale(r, d)
    }

    /// Vehicle `i`'s nominal cable angle in the load frame (rad) for a cable `len` long on the
    /// reference `r`: its slot in the fan widened `fan`-fold ([`Self::fan_for`]), turned into
    /// the reference's turn by `formation_turn`.
    pub(crate) fn nominal_angle(&self, i: usize, len: f64, r: &ReferenceSample, fan: f64) -> f64 {
        self.slot(i, fan) + formation_turn(self.p.formation_turn, len, r).0
    }
}
