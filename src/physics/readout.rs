//! The readout after a step: a quarantined or non-finite body ends the step with a fault;
//! otherwise the bodies' states, and each cable's length, tension and condition (from the
//! vehicle's momentum balance, the rope impulse while it touches something, or the chain's
//! own step), breaking a cable loaded past its breaking load.

use rapier2d_f64::prelude::*;

use super::RapierPlant;
use crate::plant::{CableCondition, CableState, ChainReading, PlantFault, TAUT_THRESHOLD};

impl RapierPlant {
    pub(super) fn read_out(&mut self) -> Result<(), PlantFault> {
        let q = self.pipeline.quarantine();
        if !q.is_empty() {
            let what = q
                .bodies()
                .iter()
                .map(|h| {
                    if *h == self.load.handle {
                        "the load".to_string()
                    } else {
                        match self.vehicles.iter().position(|b| b.handle == *h) {
                            Some(i) => format!("vehicle {i}"),
                            None => "a body".to_string(),
                        }
                    }
                })
                .collect::<Vec<_>>()
                .join(", ");
            return Err(PlantFault::Quarantine(what));
        }
        self.state.t += self.dt;
        (self.state.new_contacts, self.state.new_obstacle_contacts) = self.new_contacts;
        self.read_bodies();
        if !self.state.load.is_finite() {
            return Err(PlantFault::NonFinite("the load".into()));
        }
        for (i, v) in self.state.vehicles.iter().enumerate() {
            if !v.is_finite() {
                return Err(PlantFault::NonFinite(format!("vehicle {i}")));
            }
        }

        let inv_dt = 1.0 / self.dt;
        for i in 0..self.cables.len() {
            let (pv, pl, d) = self.cable_points(i);
            let c = &self.cables[i];
            if let Some(chain) = &c.chain {
                let s = c.chain_step;
                // slack while a segment carries nothing: a line bowed by its drag but pulling
                // end to end is taut (its chord can be well short of its length)
                let mut condition = if s.min_tension <= TAUT_THRESHOLD {
                    CableCondition::Slack
                } else {
                    CableCondition::Taut
                };
                let bow = chain.bow_between(pv, pl);
                let nodes = chain.nodes();
                self.state.cable_nodes[i].copy_from_slice(&nodes[1..nodes.len() - 1]);
                if c.breaking.is_some_and(|b| s.max_tension > b) {
                    self.break_joint(i);
                    condition = CableCondition::Broken;
                }
                self.state.cables[i] = CableState {
                    length: d,
                    tension: s.tension_a,
                    condition,
                    from_impulse: false,
                    chain: Some(ChainReading {
                        load_tension: s.tension_b,
                        max_tension: s.max_tension,
                        bow,
                    }),
                };
                continue;
            }
            let Some(jh) = c.joint else {
                self.state.cables[i] = CableState {
                    length: d,
                    tension: 0.0,
                    condition: CableCondition::Broken,
                    from_impulse: false,
                    chain: None,
                };
                continue;
            };
            let imp = self
                .joints
                .get(jh)
                .expect("live joint")
                .data
                .limits(JointAxis::LinX)
                .map(|l| l.impulse)
                .unwrap_or(0.0);
            let was = self.state.cables[i].length;
            let engaged = (1.0 - 1e-6) * c.joint_length;
            let veh = &self.vehicles[i];
            let (tension, from_impulse) = if imp == 0.0 && d < engaged && was < engaged {
                // the rope never reached its limit during the step: it applied nothing
                (self.spring[i], false)
            } else if self.in_contact(veh.collider) {
                (
                    imp * self.params.num_solver_iterations as f64 * inv_dt + self.spring[i],
                    true,
                )
            } else {
                let e = (pv - pl) / d.max(1e-12);
                let f_cable =
                    veh.mass * (self.state.vehicles[i].velocity - self.v_before[i]) * inv_dt
                        - self.ext_force[i];
                ((-f_cable.dot(&e)).max(0.0), false)
            };
            let mut condition = if tension > TAUT_THRESHOLD {
                CableCondition::Taut
            } else {
                CableCondition::Slack
            };
            if c.breaking.is_some_and(|b| tension > b) {
                self.break_joint(i);
                condition = CableCondition::Broken;
            }
            self.state.cables[i] = CableState {
                length: d,
                tension: if condition == CableCondition::Slack {
                    0.0
                } else {
                    tension
                },
                condition,
                from_impulse,
                chain: None,
            };
        }
        Ok(())
    }
}
