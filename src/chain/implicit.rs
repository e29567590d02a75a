//! The linearly implicit sub-step of a chain (`integrator = "implicit"`): backward Euler
//! linearised about the sub-step's start, in the axial stiffness, the internal damping and the
//! drag's velocity dependence, so that its step is set by the motion it resolves, not by the
//! axial wave (ω_max·h may be ≫ 1).
//!
//! For the free nodes' velocity changes Δv over a sub-step h, with Δx = h (v + Δv):
//! M Δv = h [F + K Δx + C Δv], K = ∂F/∂x and C = ∂F/∂v at the start. Per taut segment (l > Δl)
//! with unit tangent t and tension T: S = EA/Δl · t tᵀ + T/l · (I − t tᵀ) (the axial and the
//! geometric stiffness) and D = c/Δl · t tᵀ; per segment its drag's Jacobian on the mean
//! velocity u is G = 2 C_n |u_n| n nᵀ + 2 C_t |u_t| t tᵀ, a quarter of it between each pair of
//! its nodes. A slack segment contributes nothing (it carries nothing). The system is
//! (M + h² S + h D + h G/4 on the diagonal blocks, −h² S − h D + h G/4 between neighbours):
//! symmetric positive definite and block-tridiagonal (2 × 2 blocks), solved by the block Thomas
//! algorithm in O(K) per sub-step in scratch allocated with the chain. The ends move first (as
//! the explicit step moves them), and enter the free nodes' right-hand side through their
//! displacement. Backward Euler damps what it does not resolve (the axial wave at a large h)
//! and creates no energy on an undamped free line (pinned by `tests/plant/chain_physics.rs`).

use nalgebra::{Matrix2, Vector2};

use super::{Chain, ChainEnd};

/// Most solves of one sub-step's active-set iteration (a snap settles in two or three).
const ACTIVE_SET_PASSES: usize = 4;

/// A 2 × 2 block's inverse; the identity for a singular block (cannot happen: the diagonal
/// blocks hold the node mass, positive).
fn inverse(m: &Matrix2<f64>) -> Matrix2<f64> {
    m.try_inverse().unwrap_or_else(Matrix2::identity)
}

impl Chain {
    /// One implicit sub-step `h`: the ends from `ends` under the chain's start-of-sub-step pull
    /// `fa`, `fb` (as the explicit step), then the free nodes by one block-tridiagonal solve.
    /// `self.force` and `self.tension` hold the start-of-sub-step forces (see `forces`). The
    /// ends move as a body integrated in sub-steps `h_body` moves (`Chain::with_body_substeps`;
    /// 0 for a smooth path): by h·v + θ·h·Δv with θ = (h + h_body)/(2h).
    pub(super) fn advance_implicit(
        &mut self,
        ends: &[ChainEnd; 2],
        h: f64,
        h_body: f64,
        fa: Vector2<f64>,
        fb: Vector2<f64>,
    ) -> [Option<Vector2<f64>>; 2] {
        let theta = 0.5 * (h + h_body) / h;
        let n = self.spec.segments;
        // An end on a body (an invertible mobility W) is solved with the free nodes, as a node
        // of mass W⁻¹ pushed by W⁻¹·(its estimated acceleration) less last step's pull: the
        // body then answers the chain's pull at the sub-step's end, not at its start (an
        // explicit coupling of the stiff end segment to a light hull is unstable at dt). An
        // end without mobility (`Chain::step`) moves on its own, known before the solve.
        let coupled = |k: usize| {
            let w = ends[k].mobility;
            (w.determinant().abs() > 1e-300)
                .then(|| w.try_inverse())
                .flatten()
        };
        let inv_w = [coupled(0), coupled(1)];
        let mut dv_end = [Vector2::zeros(); 2];
        let mut dx_end = [Vector2::zeros(); 2];
        for (k, (j, f)) in [(0, fa), (n, fb)].into_iter().enumerate() {
            let e = &ends[k];
            dv_end[k] = h * (e.acceleration + e.mobility * (f - e.force));
            dx_end[k] = h * (self.vel[j] + theta * dv_end[k]);
        }
        // the prescribed ends (those not solved for)
        let known = |j: usize| match j {
            0 if inv_w[0].is_none() => Some(0),
            j if j == n && inv_w[1].is_none() => Some(1),
            _ => None,
        };
        let (lo, hi) = (
            if inv_w[0].is_some() { 0 } else { 1 },
            if inv_w[1].is_some() { n } else { n - 1 },
        );

        // The segments taut at the end of the sub-step are not known at its start (a slack
        // segment snapping taut, a taut one going slack): solve with a guess of them (those
        // taut now), predict each segment's length at the end, and solve again with the
        // prediction until it holds (an active-set iteration; one pass when nothing changes).
        for s in 0..n {
            self.active[s] = self.seg[s].l > self.dl;
        }
        for _ in 0..ACTIVE_SET_PASSES {
            self.solve(ends, h, theta, &inv_w, &dv_end, &dx_end, (lo, hi));
            let mut changed = false;
            for s in 0..n {
                let step = |j: usize| match known(j) {
                    Some(e) => dx_end[e],
                    None => h * (self.vel[j] + self.dv[j]),
                };
                let r = self.pos[s + 1] + step(s + 1) - self.pos[s] - step(s);
                let taut = r.norm_squared() > self.dl * self.dl;
                if taut != self.active[s] {
                    self.active[s] = taut;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        // the tensions the sub-step applied, linearised as the solve took them: what the ends
        // were moved with, and what the step reports (the segments' lengths after it carry
        // the linearisation's second-order remainder, k·|Δx⊥|²/(2l): on a turning tow at one
        // 4.2 ms sub-step, 0.24 % above the explicit chain's tension, while the linearised
        // ones and the ends' forces were within 0.002 %)
        for s in 0..n {
            let step = |j: usize| match known(j) {
                Some(e) => (dx_end[e], dv_end[e]),
                None => (h * (self.vel[j] + self.dv[j]), self.dv[j]),
            };
            let ((xa, va), (xb, vb)) = (step(s), step(s + 1));
            let seg = self.seg[s];
            let ldot = (self.vel[s + 1] - self.vel[s] + vb - va).dot(&seg.t);
            let stretch = if self.active[s] {
                self.k * (seg.l - self.dl + (xb - xa).dot(&seg.t))
            } else {
                0.0
            };
            self.applied[s] = stretch + self.c * ldot;
        }
        // a solved end's unknown is θ·Δv, its path's velocity change (see `solve`); the pull
        // it was moved with is its row's: W⁻¹·(Δv/h − a) + the force `a` includes
        let mut pull = [None; 2];
        for (k, j) in [0, n].into_iter().enumerate() {
            if known(j).is_some() {
                self.pos[j] += dx_end[k];
                self.vel[j] += dv_end[k];
            } else if let Some(iw) = inv_w[k] {
                let dv = self.dv[j] / theta;
                pull[k] = Some(iw * (dv / h - ends[k].acceleration) + ends[k].force);
                self.pos[j] += h * (self.vel[j] + self.dv[j]);
                self.vel[j] += dv;
            }
        }
        for j in 1..n {
            self.vel[j] += self.dv[j];
            self.pos[j] += h * self.vel[j];
        }
        pull
    }

    /// Assembles and solves the sub-step's system with the segments `self.active` taut:
    /// `self.dv` of the nodes `lo..=hi` (the others are prescribed ends, `dv_end`, `dx_end`).
    /// A solved end moves by h·(v + θ·Δv): its unknown is u = θ·Δv, so that the system stays
    /// symmetric, its mass block W⁻¹/θ, and the segment's damping and drag see the end's path
    /// velocity v + u.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &mut self,
        ends: &[ChainEnd; 2],
        h: f64,
        theta: f64,
        inv_w: &[Option<Matrix2<f64>>; 2],
        dv_end: &[Vector2<f64>; 2],
        dx_end: &[Vector2<f64>; 2],
        (lo, hi): (usize, usize),
    ) {
        let n = self.spec.segments;
        let known = |j: usize| match j {
            0 if inv_w[0].is_none() => Some(0),
            j if j == n && inv_w[1].is_none() => Some(1),
            _ => None,
        };
        // the blocks: diag[j], off[j] (between j and j + 1), rhs[j], for the nodes 0..=n (the
        // prescribed ends' rows are assembled too, and not solved)
        let (cn, ct) = self.drag_coefficients;
        let m = self.m;
        for j in 0..=n {
            self.diag[j] = Matrix2::identity() * m;
            self.rhs[j] = h * self.force[j];
        }
        for (k, j) in [0, n].into_iter().enumerate() {
            if let Some(iw) = inv_w[k] {
                let e = &ends[k];
                self.diag[j] = iw / theta;
                self.rhs[j] += h * (iw * e.acceleration - e.force);
            }
        }
        for s in 0..n {
            let (a, b) = (s, s + 1);
            // the segment as `forces` saw it at this state (the sub-step's start)
            let super::Segment {
                t,
                l,
                along,
                across,
                ..
            } = self.seg[s];
            let tt = t * t.transpose();
            // the drag's velocity Jacobian on the segment's mean velocity
            let nrm = Vector2::new(t.y, -t.x);
            let g =
                (2.0 * cn * across.abs()) * (nrm * nrm.transpose()) + (2.0 * ct * along.abs()) * tt;
            let q = 0.25 * h * g;
            // a segment taut at the sub-step's end: the spring linearised about now (its
            // elastic force may be negative now if it is slack now: it snaps taut within the
            // sub-step); one slack at the end has no spring. `force` holds the tensions of
            // now: the difference goes to the right-hand side.
            // the internal damping acts taut or slack (the chain's slack rule, `forces`)
            let ldot = (self.vel[b] - self.vel[a]).dot(&t);
            let damp = self.c * tt;
            let (stiff, tension) = if self.active[s] {
                let tension = self.k * (l - self.dl) + self.c * ldot;
                let geometric = (tension.max(0.0) / l.max(1e-12)) * (Matrix2::identity() - tt);
                (self.k * tt + geometric, tension)
            } else {
                (Matrix2::zeros(), self.c * ldot)
            };
            let correction = h * (tension - self.tension[s]) * t;
            self.rhs[a] += correction;
            self.rhs[b] -= correction;
            let coupling = h * h * stiff + h * damp;
            self.diag[a] += coupling + q;
            self.diag[b] += coupling + q;
            self.off[s] = q - coupling;
            // the known parts of the increments: δx = h·v for a node solved for, the end's
            // own displacement (and its velocity change) for a prescribed end
            let delta = |j: usize, v: &Vector2<f64>| match known(j) {
                Some(e) => dx_end[e],
                None => h * v,
            };
            let (da, db) = (delta(a, &self.vel[a]), delta(b, &self.vel[b]));
            self.rhs[a] += h * (stiff * (db - da));
            self.rhs[b] += h * (stiff * (da - db));
            // a prescribed end's velocity change enters its neighbour's row as a known term
            // (through the damping and the drag: its displacement, above, holds the
            // stiffness's part)
            let given = h * damp - q;
            if let Some(e) = known(b) {
                self.rhs[a] += given * dv_end[e];
            }
            if let Some(e) = known(a) {
                self.rhs[b] += given * dv_end[e];
            }
        }

        // block Thomas over the nodes lo..=hi: forward elimination (diag[j] becomes the
        // inverse of the eliminated block, rhs[j] the eliminated right-hand side), then back
        // substitution into dv
        for j in lo..=hi {
            if j > lo {
                let w = self.off[j - 1] * self.diag[j - 1]; // off is symmetric
                self.diag[j] -= w * self.off[j - 1];
                let r = self.rhs[j - 1];
                self.rhs[j] -= w * r;
            }
            self.diag[j] = inverse(&self.diag[j]);
        }
        for j in (lo..=hi).rev() {
            let next = if j < hi {
                self.off[j] * self.dv[j + 1]
            } else {
                Vector2::zeros()
            };
            self.dv[j] = self.diag[j] * (self.rhs[j] - next);
        }
    }
}
