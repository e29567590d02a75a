//! The lumped-mass cable (`cable.model = { kind = "chain", ... }`; the plant couples it to the
//! hulls in `physics`):
//! K segments between two end points that the caller moves (a vehicle's hitch, a load's tow
//! point), K − 1 free nodes of mass μ·Δl (plus the normal added mass, lumped), joined by axial
//! springs that pull only — T = EA·ε⁺ + c·ε̇, the spring while the segment is longer than its
//! rest length Δl = L/K, the internal damping taut or slack (MoorDyn's rule) — with Morison drag on each segment on its velocity
//! relative to the water, split into a normal part ½ρ·C_dn·d·Δl·|v_n|v_n and a tangential part
//! ½ρ·C_dt·π·d·Δl·|v_t|v_t, half to each of its nodes (MoorDyn's lumping).
//!
//! The nodes are integrated by the chain itself, semi-implicit Euler with `substeps` sub-steps
//! per outer step (the axial wave is far faster than anything a rigid-body step resolves): the
//! ends start from their positions and velocities at the start of the step and move either on
//! straight lines ([`Chain::step`]) or as the bodies they hang on will ([`Chain::step_coupled`]:
//! the body's acceleration under its other forces plus its mobility times the chain's pull, on
//! the path of the body's own integrator, [`Chain::with_body_substeps`]),
//! and the chain hands back the mean force it put on each end over the step
//! (what the hulls feel, held over the step like every user force), the end tensions, the
//! largest tension and the energy bookkeeping. Stability of the explicit sub-step: the highest
//! axial mode of the chain has ω_max = 2·sqrt(EA/(m·Δl)) = (2/Δl)·sqrt(EA/μ'), μ' = m/Δl, and
//! semi-implicit Euler needs ω_max·h < 2; [`Chain::substeps_for`] keeps ω_max·h ≤ 1 (a factor
//! 2 of margin), and likewise the highest mode's damping rate 4c/(m·Δl)·h ≤ 1.

mod flow;
mod implicit;

use nalgebra::{Matrix2, Vector2};

/// Density of water (kg/m³).
pub const RHO_WATER: f64 = 1000.0;

/// The implicit step keeps its one coarse sub-step when no segment's tension changed by more
/// than this fraction of the largest tension (see `Chain::step_implicit`).
pub const COARSE_TENSION_CHANGE: f64 = 0.1;

/// ω_max·h kept at or below this by [`Chain::substeps_for`].
pub const STABILITY_MARGIN: f64 = 1.0;

/// A chain line's properties refused by [`ChainSpec::check`]: the message names the field and
/// the rule.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ChainError(pub String);

impl From<String> for ChainError {
    fn from(m: String) -> Self {
        ChainError(m)
    }
}

/// The largest normal added-mass coefficient of a chain: four times a cylinder's.
pub const ADDED_MASS_N_MAX: f64 = 4.0;

/// The physical description of one chain cable (checked by [`ChainSpec::check`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainSpec {
    /// Number of segments K (≥ 2).
    pub segments: usize,
    /// Unstretched length L (m).
    pub length: f64,
    /// Mass per unit length μ (kg/m).
    pub mass_per_length: f64,
    /// Axial stiffness EA (N).
    pub ea: f64,
    /// Internal (axial) damping (N s): tension c·ε̇ on the strain rate.
    pub damping: f64,
    /// Diameter d (m).
    pub diameter: f64,
    /// Normal drag coefficient.
    pub cdn: f64,
    /// Tangential drag coefficient.
    pub cdt: f64,
    /// Normal added-mass coefficient (lumped into the node mass); 0 for none.
    pub added_mass_n: f64,
}

impl ChainSpec {
    /// Rest length of a segment Δl (m).
    pub fn segment_length(&self) -> f64 {
        self.length / self.segments as f64
    }

    /// Mass of a free node: μ·Δl plus the normal added mass ρ·C_a·π d²/4·Δl.
    pub fn node_mass(&self) -> f64 {
        let dl = self.segment_length();
        let area = std::f64::consts::PI * self.diameter * self.diameter / 4.0;
        (self.mass_per_length + RHO_WATER * self.added_mass_n * area) * dl
    }

    /// The highest axial frequency of the chain, ω_max = 2·sqrt(EA/(m·Δl)) (rad/s).
    pub fn max_frequency(&self) -> f64 {
        2.0 * (self.ea / (self.node_mass() * self.segment_length())).sqrt()
    }

    /// The axial wave's transit time along the line, L·sqrt(μ′/EA) with μ′ the node mass per
    /// unit length (s).
    pub fn axial_transit(&self) -> f64 {
        self.length * (self.node_mass() / (self.segment_length() * self.ea)).sqrt()
    }

    /// Checks the values (every number finite, sizes > 0, coefficients ≥ 0, the normal
    /// added-mass coefficient at most [`ADDED_MASS_N_MAX`]); the messages name the field and
    /// the rule.
    pub fn check(&self) -> Result<(), ChainError> {
        if self.segments < 2 {
            return Err(format!("segments must be at least 2 (got {})", self.segments).into());
        }
        for (name, v) in [
            ("length", self.length),
            ("mass_per_length", self.mass_per_length),
            ("ea", self.ea),
            ("diameter", self.diameter),
        ] {
            if !v.is_finite() || v <= 0.0 {
                return Err(format!("{name} must be a finite number > 0 (got {v})").into());
            }
        }
        for (name, v) in [
            ("damping", self.damping),
            ("cdn", self.cdn),
            ("cdt", self.cdt),
            ("added_mass_n", self.added_mass_n),
        ] {
            if !v.is_finite() || v < 0.0 {
                return Err(format!("{name} must be a finite number >= 0 (got {v})").into());
            }
        }
        if self.added_mass_n > ADDED_MASS_N_MAX {
            // a 1e12 coefficient was accepted and the run ended as a physical speed_exceeded
            return Err(format!(
                "added_mass_n must be at most {ADDED_MASS_N_MAX}: a circular cylinder's is 1 \
                 (DNV-RP-C205), about 2 next to a wall (got {})",
                self.added_mass_n
            )
            .into());
        }
        Ok(())
    }
}

/// What one outer step of the chain gives back.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChainStep {
    /// Mean force of the chain on end A (the vehicle) over the step (N, world frame).
    pub force_a: Vector2<f64>,
    /// Mean force of the chain on end B (the load) over the step (N).
    pub force_b: Vector2<f64>,
    /// Mean tension of the first / last segment over the step (N).
    pub tension_a: f64,
    /// Mean tension of the last segment (end B, the load) over the step (N).
    pub tension_b: f64,
    /// Largest segment tension at any sub-step (N).
    pub max_tension: f64,
    /// Smallest segment tension at the step's end (N; ≤ 0 where a segment is slack).
    pub min_tension: f64,
    /// Work done on the chain by the two ends during the step (J).
    pub work_in: f64,
    /// Energy taken out of the chain during the step by internal damping and drag (J): a loss
    /// in still water; a current can also feed the chain (negative drag part).
    pub dissipated: f64,
}

/// One end of a chain as [`Chain::step_coupled`] moves it: the body's attach point now, its
/// acceleration under a given chain force, its mobility (acceleration per unit force at the
/// point, 2 × 2) and that chain force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainEnd {
    /// The attach point's position at the start of the step (m, world frame).
    pub position: Vector2<f64>,
    /// The attach point's velocity at the start of the step (m/s, world frame).
    pub velocity: Vector2<f64>,
    /// The attach point's acceleration while the chain pulls on it with `force` (m/s², world
    /// frame): the plant gives the body's acceleration under every other force this step (its
    /// drag, thrust, gusts, the other chains) with `force` zero.
    pub acceleration: Vector2<f64>,
    /// Acceleration of the attach point per unit force applied there (1/kg, 2 × 2, world frame).
    pub mobility: nalgebra::Matrix2<f64>,
    /// The chain force (N, world frame) that `acceleration` includes.
    pub force: Vector2<f64>,
}

/// How a chain's free nodes are stepped. A [`Chain`] built in code is explicit unless asked;
/// a world file's chain is implicit unless it asks (`crate::world::ChainIntegrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Semi-implicit Euler, sub-steps set by the axial wave ([`Chain::substeps_for`]): the
    /// reference.
    #[default]
    Explicit,
    /// Backward Euler linearised about each sub-step's start (`implicit.rs`): stable at any
    /// sub-step, one block-tridiagonal solve per sub-step.
    Implicit,
}

/// Which segment tensions a step reports: those at the state (`Chain::forces`), or those the
/// implicit sub-step applied.
#[derive(Debug, Clone, Copy)]
enum Tensions {
    Current,
    Applied,
}

/// One segment as `Chain::forces` last saw it: unit tangent, length, the water-relative mean
/// velocity's components along and across it, and its forces.
#[derive(Debug, Clone, Copy, Default)]
struct Segment {
    t: Vector2<f64>,
    l: f64,
    /// 1/l (1e12 for a segment of no length).
    inv_l: f64,
    along: f64,
    across: f64,
    /// T·t: the segment's pull on its first node (minus it on its second).
    pull: Vector2<f64>,
    /// The segment's drag (N), half on each node.
    drag: Vector2<f64>,
}

/// One chain cable's nodes (both ends included) and its scratch, allocated once.
#[derive(Debug, Clone)]
pub struct Chain {
    spec: ChainSpec,
    dl: f64,
    m: f64,
    k: f64,
    /// c / Δl: damping force per unit of elongation rate (N s/m).
    c: f64,
    /// A segment's normal and tangential drag per squared speed, ½ρ·C_dn·d·Δl and
    /// ½ρ·C_dt·πd·Δl (N s²/m²).
    drag_coefficients: (f64, f64),
    substeps: usize,
    /// The sub-step of the integrator that moves the bodies at the ends, as a fraction of the
    /// outer step (1/n for Rapier's n solver sub-steps; 0 for a smooth path): see
    /// [`Chain::with_body_substeps`].
    body_h: f64,
    pos: Vec<Vector2<f64>>,
    vel: Vec<Vector2<f64>>,
    force: Vec<Vector2<f64>>,
    tension: Vec<f64>,
    /// The tank's inner half-extents when it has walls: a free node that reaches a wall stops
    /// there (inelastic, frictionless), its velocity into the wall removed.
    walls: Option<Vector2<f64>>,
    integrator: Integrator,
    /// The implicit sub-step's elimination A⁻¹·B and unknowns, one per node (`implicit.rs`).
    elim: Vec<Matrix2<f64>>,
    dv: Vec<Vector2<f64>>,
    /// Per segment: taut at the end of the implicit sub-step (its active-set guess).
    active: Vec<bool>,
    /// Per segment: the tension the last implicit sub-step applied (linearised, see
    /// `advance_implicit`).
    applied: Vec<f64>,
    /// Per segment, from the last `forces`: its geometry and relative water velocity.
    seg: Vec<Segment>,
    /// Per segment: the water's velocity at its middle at the step's start.
    flow: Vec<Vector2<f64>>,
    /// Per segment: the flow's inertia force on it over the step (`set_flow`; zero without).
    flow_force: Vec<Vector2<f64>>,
    /// Whether `set_flow` gave this step's flow (the step then does not read its `water`).
    flow_given: bool,
    /// The implicit step's state before its coarse try.
    saved_pos: Vec<Vector2<f64>>,
    saved_vel: Vec<Vector2<f64>>,
    saved_tension: Vec<f64>,
    saved_taut: Vec<bool>,
    /// `force`, `tension` and `seg` hold the forces of the free nodes' current state (the
    /// implicit step's last act), so that a step's start re-evaluates only its end segments.
    fresh: bool,
}

impl Chain {
    /// Sub-steps per outer step `dt` that keep ω_max·h ≤ [`STABILITY_MARGIN`] and the
    /// highest mode's damping rate 4c/(m·Δl)·h ≤ 1 (explicit damping needs it below 2).
    pub fn substeps_for(spec: &ChainSpec, dt: f64) -> f64 {
        let damp = 4.0 * spec.damping / (spec.node_mass() * spec.segment_length());
        (spec.max_frequency() * dt / STABILITY_MARGIN)
            .max(damp * dt)
            .ceil()
            .max(1.0)
    }

    /// A chain from end A at `a` to end B at `b`, its free nodes evenly spaced on the chord
    /// (a chord shorter than L leaves every segment slack), at rest; `substeps` sub-steps per
    /// outer step.
    pub fn new(spec: ChainSpec, a: Vector2<f64>, b: Vector2<f64>, substeps: usize) -> Self {
        let n = spec.segments;
        let dl = spec.segment_length();
        let pos = (0..=n)
            .map(|j| a + (b - a) * (j as f64 / n as f64))
            .collect();
        Chain {
            dl,
            m: spec.node_mass(),
            k: spec.ea / dl,
            c: spec.damping / dl,
            drag_coefficients: {
                let half_rho_d = 0.5 * RHO_WATER * spec.diameter * dl;
                (
                    half_rho_d * spec.cdn,
                    half_rho_d * spec.cdt * std::f64::consts::PI,
                )
            },
            substeps: substeps.max(1),
            body_h: 0.0,
            pos,
            vel: vec![Vector2::zeros(); n + 1],
            force: vec![Vector2::zeros(); n + 1],
            tension: vec![0.0; n],
            flow: vec![Vector2::zeros(); n],
            flow_force: vec![Vector2::zeros(); n],
            flow_given: false,
            walls: None,
            integrator: Integrator::Explicit,
            elim: vec![Matrix2::zeros(); n + 1],
            dv: vec![Vector2::zeros(); n + 1],
            active: vec![false; n],
            applied: vec![0.0; n],
            seg: vec![Segment::default(); n],
            saved_pos: vec![Vector2::zeros(); n + 1],
            saved_vel: vec![Vector2::zeros(); n + 1],
            saved_tension: vec![0.0; n],
            saved_taut: vec![false; n],
            fresh: false,
            spec,
        }
    }

    /// Steps the free nodes with `integrator` (explicit by default).
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// The ends' bodies are integrated by semi-implicit Euler in `n` sub-steps per outer step
    /// (Rapier's solver sub-steps): the chain then moves each end as such a body moves its
    /// attach point. Under a constant acceleration a over a step dt, n sub-steps of
    /// v += a·h, x += h·v move a point by v·dt + a·dt²·(n + 1)/(2n), not by ½·a·dt² (with
    /// Rapier's 4, dt·(3/8·v₀ + 5/8·v₁)); an end path that assumed the latter left the end
    /// node up to a micrometre from the hull at each step's end, and the next step's start
    /// kicked the end segment's tension by that much stretch. Without this (`n` = 0) the ends
    /// follow the smooth path x + v·τ + ½·a·τ².
    pub fn with_body_substeps(mut self, n: usize) -> Self {
        self.body_h = if n == 0 { 0.0 } else { 1.0 / n as f64 };
        self
    }

    /// How the free nodes are stepped.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// Keeps the free nodes inside the box |x| ≤ half.x, |y| ≤ half.y (a tank centred on the
    /// origin): walls the nodes touch; nothing else (hulls, other cables) does.
    pub fn with_walls(mut self, half: Vector2<f64>) -> Self {
        self.walls = Some(half);
        self
    }

    /// The chain's physical description.
    pub fn spec(&self) -> &ChainSpec {
        &self.spec
    }

    /// Node positions, end A first (m).
    pub fn nodes(&self) -> &[Vector2<f64>] {
        &self.pos
    }

    /// Node velocities (m/s).
    pub fn velocities(&self) -> &[Vector2<f64>] {
        &self.vel
    }

    /// Sets the free nodes' positions and velocities (tests, a restart).
    pub fn set_state(&mut self, pos: &[Vector2<f64>], vel: &[Vector2<f64>]) {
        self.pos.copy_from_slice(pos);
        self.vel.copy_from_slice(vel);
        self.fresh = false;
    }

    /// Segment tensions after the last sub-step (N).
    pub fn tensions(&self) -> &[f64] {
        &self.tension
    }

    /// Distance between the ends (m).
    pub fn chord(&self) -> f64 {
        (self.pos[self.spec.segments] - self.pos[0]).norm()
    }

    /// Largest distance of a node from the chord (m).
    pub fn bow(&self) -> f64 {
        self.bow_between(self.pos[0], self.pos[self.spec.segments])
    }

    /// Largest distance of a free node from the chord between `a` and `b` (m): the bow against
    /// the hulls' attach points, which the chain's own end nodes follow to within the step's
    /// coupling error.
    pub fn bow_between(&self, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
        let d = b - a;
        let len = d.norm();
        let free = &self.pos[1..self.spec.segments];
        if len < 1e-12 {
            return free.iter().map(|p| (p - a).norm()).fold(0.0, f64::max);
        }
        let e = d / len;
        free.iter()
            .map(|p| {
                let r = p - a;
                (r.x * e.y - r.y * e.x).abs()
            })
            .fold(0.0, f64::max)
    }

    /// Kinetic energy of the free nodes (J).
    pub fn kinetic_energy(&self) -> f64 {
        let n = self.spec.segments;
        self.vel[1..n]
            .iter()
            .map(|v| 0.5 * self.m * v.norm_squared())
            .sum()
    }

    /// Strain energy of the stretched segments (J).
    pub fn strain_energy(&self) -> f64 {
        self.pos
            .windows(2)
            .map(|w| {
                let s = ((w[1] - w[0]).norm() - self.dl).max(0.0);
                0.5 * self.k * s * s
            })
            .sum()
    }

    /// Segment forces on the nodes at the current state; returns the power taken out by
    /// damping and drag.
    fn forces(&mut self) -> f64 {
        let mut dissipated = 0.0;
        for j in 0..self.spec.segments {
            dissipated += self.segment(j);
            // node j's two segments are in
            self.node_force(j);
        }
        self.node_force(self.spec.segments);
        self.fresh = true;
        dissipated
    }

    /// [`Chain::forces`] after only the end nodes moved since it last ran (a step's start,
    /// where the ends are put on the bodies): the two end segments are evaluated again, the
    /// others kept.
    fn end_forces(&mut self) {
        let n = self.spec.segments;
        self.segment(0);
        self.segment(n - 1);
        for j in [0, 1, n - 1, n] {
            self.node_force(j);
        }
    }

    /// Segment `j`'s tension, geometry and drag at the current state (into `seg[j]` and
    /// `tension[j]`); returns the power its damping and drag take out.
    fn segment(&mut self, j: usize) -> f64 {
        let (cn, ct) = self.drag_coefficients;
        let r = self.pos[j + 1] - self.pos[j];
        let l = r.norm();
        let inv_l = 1.0 / l.max(1e-12);
        let t = if l > 1e-12 {
            r * inv_l
        } else {
            Vector2::zeros()
        };
        let rel_v = self.vel[j + 1] - self.vel[j];
        let ldot = rel_v.dot(&t);
        // The spring pulls only while the segment is longer than its rest length; the
        // internal damping acts taut or slack (MoorDyn's rule, T = EA·ε⁺ + c·ε̇, so a damping
        // force may push a slack segment apart or together). Without damping on a slack
        // segment its nodes are undamped between snaps, and the slack-start snap was chaotic:
        // a 1e-12 m shift of an end path moved the snap peak by ~10 %.
        let elastic = if l > self.dl {
            self.k * (l - self.dl)
        } else {
            0.0
        };
        let tension = elastic + self.c * ldot;
        self.tension[j] = tension;
        // Morison drag on the segment's mean velocity relative to the water
        let v_mean = 0.5 * (self.vel[j] + self.vel[j + 1]);
        let v = v_mean - self.flow[j];
        // t is a unit vector (or 0): |v_t| = |v·t| and |v_n| = |v × t|, without the two
        // square roots of the norms (this runs K times per sub-step)
        let (along, across) = (v.dot(&t), v.x * t.y - v.y * t.x);
        let vt = along * t;
        let vn = v - vt;
        let drag = -cn * across.abs() * vn - ct * along.abs() * vt;
        // kept for the node forces and the implicit sub-step's Jacobians, at this same state
        self.seg[j] = Segment {
            t,
            l,
            inv_l,
            along,
            across,
            pull: tension * t,
            drag,
        };
        // what is not stored is lost, c·l̇², and the drag's power on the chain (negative in
        // still water; a current can feed it)
        self.c * ldot * ldot - drag.dot(&v_mean)
    }

    /// Node `j`'s force from its segments' pull, drag and flow inertia (half of each segment's
    /// drag and inertia to each of its nodes).
    fn node_force(&mut self, j: usize) {
        let mut f = Vector2::zeros();
        if j < self.spec.segments {
            f += self.seg[j].pull + 0.5 * (self.seg[j].drag + self.flow_force[j]);
        }
        if j > 0 {
            f += 0.5 * (self.seg[j - 1].drag + self.flow_force[j - 1]) - self.seg[j - 1].pull;
        }
        self.force[j] = f;
    }

    /// One outer step `dt` with prescribed ends: they move on straight lines from `a`, `b`
    /// with velocities `va`, `vb`; the water's velocity at a point is `water(p)`. Returns the
    /// mean end forces and tensions.
    pub fn step(
        &mut self,
        a: Vector2<f64>,
        va: Vector2<f64>,
        b: Vector2<f64>,
        vb: Vector2<f64>,
        dt: f64,
        water: &dyn Fn(Vector2<f64>) -> Vector2<f64>,
    ) -> ChainStep {
        let end = |position, velocity| ChainEnd {
            position,
            velocity,
            acceleration: Vector2::zeros(),
            mobility: nalgebra::Matrix2::zeros(),
            force: Vector2::zeros(),
        };
        self.step_coupled(&[end(a, va), end(b, vb)], dt, water)
    }

    /// One outer step `dt` coupled to the bodies at its ends: each end starts at its
    /// position and velocity and accelerates at its `acceleration` plus its `mobility` times
    /// the change of the chain's force on it from `force`, so that within the step the end
    /// answers the chain as the hull will (a snap decelerates the vehicle while it happens, not
    /// one step later), on the path of the body's sub-steps ([`Chain::with_body_substeps`]).
    /// The body is then stepped with the mean force this returns, and lands where the chain's
    /// end did to within the variation of its acceleration over the step.
    pub fn step_coupled(
        &mut self,
        ends: &[ChainEnd; 2],
        dt: f64,
        water: &dyn Fn(Vector2<f64>) -> Vector2<f64>,
    ) -> ChainStep {
        let n = self.spec.segments;
        let h = dt / self.substeps as f64;
        let mut out = ChainStep::default();
        self.pos[0] = ends[0].position;
        self.vel[0] = ends[0].velocity;
        self.pos[n] = ends[1].position;
        self.vel[n] = ends[1].velocity;
        // the water at each segment's middle, read once a step at its start: the field moves
        // far slower than a step, and a wave field summed per segment per sub-step cost 18
        // times the rest of the step (64 components, 8 chains)
        if !std::mem::take(&mut self.flow_given) {
            for j in 0..n {
                self.flow[j] = water(0.5 * (self.pos[j] + self.pos[j + 1]));
            }
        }
        if self.integrator == Integrator::Implicit {
            return self.step_implicit(ends, dt);
        }
        let inv_m = 1.0 / self.m;
        for _ in 0..self.substeps {
            let p_diss = self.forces();
            // the nodes move on from the state those forces are of
            self.fresh = false;
            let (fa, fb) = (self.force[0], self.force[n]);
            self.record(&mut out, h, p_diss, (fa, fb), Tensions::Current);
            for j in 1..n {
                self.vel[j] += h * inv_m * self.force[j];
                self.pos[j] += h * self.vel[j];
            }
            self.stop_at_walls();
            for (j, e, f) in [(0, &ends[0], fa), (n, &ends[1], fb)] {
                let acc = e.acceleration + e.mobility * (f - e.force);
                self.pos[j] += h * self.vel[j] + 0.5 * h * (h + self.body_h * dt) * acc;
                self.vel[j] += h * acc;
            }
        }
        self.mean(out, self.substeps)
    }

    /// The sums over `substeps` sub-steps made means.
    fn mean(&self, mut out: ChainStep, substeps: usize) -> ChainStep {
        let k = substeps as f64;
        out.force_a /= k;
        out.force_b /= k;
        out.tension_a /= k;
        out.tension_b /= k;
        out
    }

    /// [`Chain::step_coupled`] with the implicit sub-step. The step is first tried as one
    /// sub-step of `dt`, and kept when no segment went taut or slack in it and no segment's
    /// tension changed by more than [`COARSE_TENSION_CHANGE`] of the largest: a held tow,
    /// where a coarse step is as good as fine ones. Otherwise (a snap, a line going slack) it
    /// is undone and taken in the chain's `substeps` (a snap needs its ~1 ms resolved: one
    /// 4.2 ms step doubled its peak). Each sub-step's forces on the ends are those at its end
    /// (backward Euler's); the wall contact as in the explicit step.
    fn step_implicit(&mut self, ends: &[ChainEnd; 2], dt: f64) -> ChainStep {
        if self.fresh {
            self.end_forces();
        } else {
            self.forces();
        }
        if self.substeps > 1 {
            self.saved_pos.copy_from_slice(&self.pos);
            self.saved_vel.copy_from_slice(&self.vel);
            self.saved_tension.copy_from_slice(&self.tension);
            for (was, seg) in self.saved_taut.iter_mut().zip(&self.seg) {
                *was = seg.l > self.dl;
            }
            let out = self.implicit_substeps(ends, dt, 1);
            let largest = self
                .tension
                .iter()
                .chain(&self.saved_tension)
                .copied()
                .fold(0.0, f64::max);
            let dl = self.dl;
            let calm = (0..self.spec.segments).all(|s| {
                (self.seg[s].l > dl) == self.saved_taut[s]
                    && (self.tension[s] - self.saved_tension[s]).abs()
                        <= COARSE_TENSION_CHANGE * largest
            });
            if calm {
                return out;
            }
            self.pos.copy_from_slice(&self.saved_pos);
            self.vel.copy_from_slice(&self.saved_vel);
            self.forces();
        }
        self.implicit_substeps(ends, dt, self.substeps)
    }

    /// `count` implicit sub-steps over `dt`, from the forces last computed.
    fn implicit_substeps(&mut self, ends: &[ChainEnd; 2], dt: f64, count: usize) -> ChainStep {
        let n = self.spec.segments;
        let h = dt / count as f64;
        let mut out = ChainStep::default();
        for _ in 0..count {
            let (fa, fb) = (self.force[0], self.force[n]);
            let moved_by = self.advance_implicit(ends, h, self.body_h * dt, fa, fb);
            self.stop_at_walls();
            let p_diss = self.forces();
            // a solved end hands its body the force it was moved with (the sub-step's
            // linearised pull), so the body's step lands where the chain's end did
            let pull = (
                moved_by[0].unwrap_or(self.force[0]),
                moved_by[1].unwrap_or(self.force[n]),
            );
            self.record(&mut out, h, p_diss, pull, Tensions::Applied);
        }
        self.mean(out, count)
    }

    /// Adds the end forces `(fa, fb)`, the tensions `which` and the power (`p_diss`, from
    /// `forces`) to the sums of a step over a sub-step `h`.
    fn record(
        &self,
        out: &mut ChainStep,
        h: f64,
        p_diss: f64,
        (fa, fb): (Vector2<f64>, Vector2<f64>),
        which: Tensions,
    ) {
        let n = self.spec.segments;
        let tension = match which {
            Tensions::Current => &self.tension,
            Tensions::Applied => &self.applied,
        };
        out.force_a += fa;
        out.force_b += fb;
        // a line carries tension only: the damping's push on a slack segment is in the forces
        // and not read as a negative tension
        out.tension_a += tension[0].max(0.0);
        out.tension_b += tension[n - 1].max(0.0);
        out.max_tension = tension.iter().copied().fold(out.max_tension, f64::max);
        // the last sub-step's is the step's end
        out.min_tension = tension.iter().copied().fold(f64::INFINITY, f64::min);
        out.work_in -= (fa.dot(&self.vel[0]) + fb.dot(&self.vel[n])) * h;
        out.dissipated += p_diss * h;
    }

    /// A free node beyond a wall is put back on it, its velocity into the wall removed.
    fn stop_at_walls(&mut self) {
        let n = self.spec.segments;
        if let Some(half) = self.walls {
            for j in 1..n {
                for ax in 0..2 {
                    let (p, v) = (&mut self.pos[j][ax], &mut self.vel[j][ax]);
                    if p.abs() > half[ax] {
                        *p = p.clamp(-half[ax], half[ax]);
                        // only the velocity into the wall goes
                        if *v * *p > 0.0 {
                            *v = 0.0;
                        }
                    }
                }
            }
        }
    }
}
