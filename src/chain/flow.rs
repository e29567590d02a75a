//! The water a chain's segments move through over a step, when the plant knows more of it than
//! a velocity: the orbital flow of waves, whose acceleration pushes on the line's own displaced
//! water (Froude–Krylov) and on its normal added mass (Morison's inertia term), beside the drag
//! on the velocity relative to it that every segment already feels.

use nalgebra::Vector2;

use super::{Chain, RHO_WATER};

impl Chain {
    /// The water for the coming step from `flow(p)` = (velocity, acceleration) at each
    /// segment's middle now: the velocity for the drag (in place of the step's own reading of
    /// its `water`), and the flow's inertia force on each segment, held over the step,
    /// ρV·a + ρ C_a V·a_n (V = π d²/4 · Δl the segment's volume, a_n the acceleration across
    /// the segment), half to each of its nodes.
    pub fn set_flow(&mut self, flow: &dyn Fn(Vector2<f64>) -> (Vector2<f64>, Vector2<f64>)) {
        let volume = 0.25 * std::f64::consts::PI * self.spec.diameter.powi(2) * self.dl;
        let (displaced, added) = (
            RHO_WATER * volume,
            RHO_WATER * self.spec.added_mass_n * volume,
        );
        for j in 0..self.spec.segments {
            let (a, b) = (self.pos[j], self.pos[j + 1]);
            let (u, acc) = flow(0.5 * (a + b));
            self.flow[j] = u;
            let r = b - a;
            let l = r.norm();
            let t = if l > 1e-12 { r / l } else { Vector2::zeros() };
            let across = acc - acc.dot(&t) * t;
            self.flow_force[j] = displaced * acc + added * across;
        }
        self.flow_given = true;
    }
}
