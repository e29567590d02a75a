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
                .map(|iw| Sym2::symmetric_part(&iw))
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
        // a node's displacement and velocity change over the sub-step as solved
        let moved = |chain: &Chain, j: usize| match known(j) {
            Some(e) => (dx_end[e], dv_end[e]),
            None => (h * (chain.vel[j] + chain.dv[j]), chain.dv[j]),
        };
        let dl2 = self.dl * self.dl;
        for _ in 0..ACTIVE_SET_PASSES {
            self.solve(ends, h, theta, &inv_w, &dv_end, &dx_end, (lo, hi));
            // per segment, in one pass: the tension the sub-step applied, linearised as the
            // solve took it (what the ends were moved with, and what the step reports: the
            // segments' lengths after it carry the linearisation's second-order remainder,
            // k·|Δx⊥|²/(2l): on a turning tow at one 4.2 ms sub-step, 0.24 % above the
            // explicit chain's tension, while the linearised ones and the ends' forces were
            // within 0.002 %), and whether its predicted length at the end agrees with the
            // guess it was solved with
            let mut changed = false;
            let (mut xa, mut va) = moved(self, 0);
            for s in 0..n {
                let (xb, vb) = moved(self, s + 1);
                let seg = self.seg[s];
                let ldot = (self.vel[s + 1] - self.vel[s] + vb - va).dot(&seg.t);
                let stretch = if self.active[s] {
                    self.k * (seg.l - self.dl + (xb - xa).dot(&seg.t))
                } else {
                    0.0
                };
                self.applied[s] = stretch + self.c * ldot;
                let r = self.pos[s + 1] + xb - self.pos[s] - xa;
                let taut = r.norm_squared() > dl2;
                if taut != self.active[s] {
                    self.active[s] = taut;
                    changed = true;
                }
                (xa, va) = (xb, vb);
            }
            if !changed {
                break;
            }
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
                pull[k] = Some(iw.apply(&(dv / h - ends[k].acceleration)) + ends[k].force);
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
    ///
    /// One pass assembles segment s and eliminates node s (block Thomas: node s is complete
    /// once segment s is in), so that the assembly's independent arithmetic overlaps the
    /// elimination's chain of dependent inverses; a second pass substitutes back. The blocks
    /// are symmetric (mass, stiffness, damping and drag Jacobians, a body's inverse mobility)
    /// and kept as three numbers.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &mut self,
        ends: &[ChainEnd; 2],
        h: f64,
        theta: f64,
        inv_w: &[Option<Sym2>; 2],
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
        let (cn, ct) = self.drag_coefficients;
        // node j's own block and right-hand side: its mass and h·force, or a solved end's
        // body (the prescribed ends' rows are assembled too, and not solved)
        let own = |chain: &Chain, j: usize| {
            let end = if j == 0 {
                Some(0)
            } else {
                (j == n).then_some(1)
            };
            match end.and_then(|k| inv_w[k].map(|iw| (k, iw))) {
                Some((k, iw)) => {
                    let e = &ends[k];
                    (
                        iw * (1.0 / theta),
                        h * (chain.force[j] + iw.apply(&e.acceleration) - e.force),
                    )
                }
                None => (Sym2::scalar(chain.m), h * chain.force[j]),
            }
        };
        let (mut block, mut rhs) = own(self, 0);
        // the last eliminated node's coupling to the next, B, and its A⁻¹·B and A⁻¹·r
        let mut b_prev = Sym2::default();
        for s in 0..n {
            let (a, b) = (s, s + 1);
            let (mut next_block, mut next_rhs) = own(self, b);
            // the segment as `forces` saw it at this state (the sub-step's start)
            let super::Segment {
                t,
                inv_l,
                l,
                along,
                across,
                ..
            } = self.seg[s];
            let tt = Sym2::outer(&t);
            // the drag's velocity Jacobian on the segment's mean velocity: n nᵀ = I − t tᵀ
            // for a unit t (for t = 0 both speeds are 0)
            let q = (Sym2::scalar(1.0) - tt) * (0.5 * h * cn * across.abs())
                + tt * (0.5 * h * ct * along.abs());
            // a segment taut at the sub-step's end: the spring linearised about now (its
            // elastic force may be negative now if it is slack now: it snaps taut within the
            // sub-step); one slack at the end has no spring. `force` holds the tensions of
            // now: the difference goes to the right-hand side.
            // the internal damping acts taut or slack (the chain's slack rule, `forces`)
            let ldot = (self.vel[b] - self.vel[a]).dot(&t);
            let (stiff, tension) = if self.active[s] {
                let tension = self.k * (l - self.dl) + self.c * ldot;
                let geometric = tension.max(0.0) * inv_l;
                (tt * (self.k - geometric) + Sym2::scalar(geometric), tension)
            } else {
                (Sym2::default(), self.c * ldot)
            };
            let coupling = stiff * (h * h) + tt * (h * self.c);
            let shared = coupling + q;
            block = block + shared;
            next_block = next_block + shared;
            let off = q - coupling;
            // the known parts of the increments: δx = h·v for a node solved for, the end's
            // own displacement (and its velocity change) for a prescribed end
            let delta = |j: usize| match known(j) {
                Some(e) => dx_end[e],
                None => h * self.vel[j],
            };
            let pull = h * ((tension - self.tension[s]) * t + stiff.apply(&(delta(b) - delta(a))));
            rhs += pull;
            next_rhs -= pull;
            // a prescribed end's velocity change enters its neighbour's row as a known term
            // (through the damping and the drag: its displacement, above, holds the
            // stiffness's part)
            let given = tt * (h * self.c) - q;
            if let Some(e) = known(b) {
                rhs += given.apply(&dv_end[e]);
            }
            if let Some(e) = known(a) {
                next_rhs += given.apply(&dv_end[e]);
            }
            // node a is complete: eliminate it (A ← A − B·A⁻¹·B, r ← r − B·A⁻¹·r of the
            // node before), keeping A⁻¹·B and A⁻¹·r for the back substitution
            if a >= lo {
                if a > lo {
                    block = block - b_prev.times_sym(&self.elim[a - 1]);
                    rhs -= b_prev.apply(&self.dv[a - 1]);
                }
                let inv = block.inverse();
                self.elim[a] = inv.times(&off);
                self.dv[a] = inv.apply(&rhs);
                b_prev = off;
            }
            (block, rhs) = (next_block, next_rhs);
        }
        if hi == n {
            if n > lo {
                block = block - b_prev.times_sym(&self.elim[n - 1]);
                rhs -= b_prev.apply(&self.dv[n - 1]);
            }
            self.dv[n] = block.inverse().apply(&rhs);
        }
        // back substitution: Δv_j = A⁻¹·r − A⁻¹·B·Δv_{j+1} (`dv` holds A⁻¹·r)
        for j in (lo..hi).rev() {
            let next = self.dv[j + 1];
            self.dv[j] -= self.elim[j] * next;
        }
    }
}

/// A symmetric 2 × 2 block [[xx, xy], [xy, yy]]: every block of the implicit sub-step's
/// system is one, and three numbers carry it at about half the arithmetic of a `Matrix2`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Sym2 {
    xx: f64,
    xy: f64,
    yy: f64,
}

impl Sym2 {
    /// s·I.
    fn scalar(s: f64) -> Self {
        Sym2 {
            xx: s,
            xy: 0.0,
            yy: s,
        }
    }

    /// t tᵀ.
    fn outer(t: &Vector2<f64>) -> Self {
        Sym2 {
            xx: t.x * t.x,
            xy: t.x * t.y,
            yy: t.y * t.y,
        }
    }

    /// The symmetric part of `m` (a body's mobility is symmetric: Maxwell–Betti reciprocity).
    pub(super) fn symmetric_part(m: &Matrix2<f64>) -> Self {
        Sym2 {
            xx: m[(0, 0)],
            xy: 0.5 * (m[(0, 1)] + m[(1, 0)]),
            yy: m[(1, 1)],
        }
    }

    /// S·v.
    fn apply(&self, v: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(self.xx * v.x + self.xy * v.y, self.xy * v.x + self.yy * v.y)
    }

    /// The inverse; the identity for a singular block (cannot happen: the diagonal blocks
    /// hold the node mass, positive).
    fn inverse(&self) -> Self {
        let det = self.xx * self.yy - self.xy * self.xy;
        if det == 0.0 {
            return Sym2::scalar(1.0);
        }
        let r = 1.0 / det;
        Sym2 {
            xx: self.yy * r,
            xy: -self.xy * r,
            yy: self.xx * r,
        }
    }

    /// S·B for a symmetric B (not symmetric in general).
    fn times(&self, b: &Sym2) -> Matrix2<f64> {
        Matrix2::new(
            self.xx * b.xx + self.xy * b.xy,
            self.xx * b.xy + self.xy * b.yy,
            self.xy * b.xx + self.yy * b.xy,
            self.xy * b.xy + self.yy * b.yy,
        )
    }

    /// S·M where S·M is known to be symmetric (B·A⁻¹·B with M = A⁻¹·B).
    fn times_sym(&self, m: &Matrix2<f64>) -> Sym2 {
        Sym2 {
            xx: self.xx * m[(0, 0)] + self.xy * m[(1, 0)],
            xy: self.xx * m[(0, 1)] + self.xy * m[(1, 1)],
            yy: self.xy * m[(0, 1)] + self.yy * m[(1, 1)],
        }
    }
}

impl std::ops::Add for Sym2 {
    type Output = Sym2;
    fn add(self, o: Sym2) -> Sym2 {
        Sym2 {
            xx: self.xx + o.xx,
            xy: self.xy + o.xy,
            yy: self.yy + o.yy,
        }
    }
}

impl std::ops::Sub for Sym2 {
    type Output = Sym2;
    fn sub(self, o: Sym2) -> Sym2 {
        Sym2 {
            xx: self.xx - o.xx,
            xy: self.xy - o.xy,
            yy: self.yy - o.yy,
        }
    }
}

impl std::ops::Mul<f64> for Sym2 {
    type Output = Sym2;
    fn mul(self, s: f64) -> Sym2 {
        Sym2 {
            xx: self.xx * s,
            xy: self.xy * s,
            yy: self.yy * s,
        }
    }
}
