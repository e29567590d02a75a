//! Physical sanity, checked after every step: a body's centre outside the tank, a cable
//! stretched beyond its bound, a body faster than its bound; and, when asked, a hull touching
//! an obstacle. Each ends a run with a named
//! termination and a detail (time, body, value, bound), so an impossible state is never
//! reported as `completed`. The bounds are the world's `[monitors]` section.

use crate::metrics::Termination;
use crate::plant::{BodyState, CableCondition, PlantState};
use crate::world::{CableModel, Model, MonitorName};

/// The compiled bounds of one model; `check` reads a state and allocates only when it fails.
#[derive(Debug, Clone)]
pub struct Monitor {
    /// Half extents (m) beyond which a centre has left the tank.
    half: [f64; 2],
    walls: bool,
    max_speed: f64,
    max_stretch: f64,
    /// Whether touching an obstacle ends the run.
    end_on_obstacle_hit: bool,
    /// Per cable: the length its stretch is measured against (L, or backstop·L) and the attach
    /// distance beyond which it is overstretched.
    cables: Vec<(f64, f64)>,
}

fn body_name(i: usize) -> String {
    match i {
        0 => "the load".into(),
        i => format!("vehicle {}", i - 1),
    }
}

impl Monitor {
    /// The monitors of `model`'s world (`[monitors]`: tank bounds, cable stretch, speed).
    pub fn new(model: &Model) -> Self {
        let w = model.world();
        let m = &w.monitors;
        // a monitor switched off has an infinite bound: the checks stay branch-free
        let bound = |name, v: f64| if m.is_on(name) { v } else { f64::INFINITY };
        let pad = if w.tank.walls {
            w.tank.wall_thickness
        } else {
            m.tank_margin
        };
        let pad = bound(MonitorName::TankMargin, pad);
        let max_stretch = bound(MonitorName::MaxStretch, m.max_stretch);
        Monitor {
            half: [w.tank.size[0] / 2.0 + pad, w.tank.size[1] / 2.0 + pad],
            walls: w.tank.walls,
            max_speed: bound(MonitorName::MaxSpeed, m.max_speed),
            max_stretch,
            end_on_obstacle_hit: m.end_on_obstacle_hit,
            cables: (0..w.vehicles.len())
                .map(|i| {
                    let l = model.hitch(i).length;
                    let base = match w.vehicles[i].cable.model {
                        CableModel::Rope | CableModel::Chain { .. } => l,
                        CableModel::Elastic { backstop, .. } => backstop * l,
                    };
                    (base, base * (1.0 + max_stretch))
                })
                .collect(),
        }
    }

    /// The first bound `s` breaks (tank, then cables, then speeds, then an obstacle hit when
    /// it ends runs) with its detail.
    pub fn check(&self, s: &PlantState) -> Option<(Termination, String)> {
        let bodies = || std::iter::once(&s.load).chain(&s.vehicles).enumerate();
        let [hx, hy] = self.half;
        let outside = |b: &BodyState| b.position.x.abs() > hx || b.position.y.abs() > hy;
        if let Some((i, b)) = bodies().find(|(_, b)| outside(b)) {
            let edge = if self.walls {
                "the walls' outer face"
            } else {
                "the tank's extent plus tank_margin"
            };
            return Some((
                Termination::LeftTank,
                format!(
                    "{} at t = {:.4} s: centre ({:.3}, {:.3}) m is beyond {edge}, ±{hx} × ±{hy} m",
                    body_name(i),
                    s.t,
                    b.position.x,
                    b.position.y
                ),
            ));
        }
        for (i, (c, &(base, limit))) in s.cables.iter().zip(&self.cables).enumerate() {
            if c.condition != CableCondition::Broken && c.length > limit {
                return Some((
                    Termination::RopeOverstretched,
                    format!(
                        "cable {i} at t = {:.4} s: attach points {:.4} m apart, stretch {:.4} of \
                         {base} m (bound max_stretch = {})",
                        s.t,
                        c.length,
                        (c.length - base) / base,
                        self.max_stretch
                    ),
                ));
            }
        }
        let v2 = self.max_speed * self.max_speed;
        if let Some((i, b)) = bodies().find(|(_, b)| b.velocity.norm_squared() > v2) {
            return Some((
                Termination::SpeedExceeded,
                format!(
                    "{} at t = {:.4} s: {:.3} m/s over ground (bound max_speed = {} m/s)",
                    body_name(i),
                    s.t,
                    b.velocity.norm(),
                    self.max_speed
                ),
            ));
        }
        if self.end_on_obstacle_hit && s.new_obstacle_contacts > 0 {
            return Some((
                Termination::HitObstacle,
                format!(
                    "at t = {:.4} s a hull touched an obstacle ({} contact onset(s) with obstacles \
                     in the step; monitors.end_on_obstacle_hit is set)",
                    s.t, s.new_obstacle_contacts
                ),
            ));
        }
        None
    }
}
