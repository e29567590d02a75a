//! Run metrics, accumulated step by step without allocation and written to `metrics.json`.
//! Every figure a researcher compares controllers by, and every event that must not pass
//! silently (slack, snaps, saturation, collisions, breaks, gusts, faults, divergence and the
//! monitors' terminations), is here.

use serde::Serialize;

use crate::geometry::wrap_angle;
use crate::plant::{BodyState, CableCondition, PlantState};
use crate::trajectory::ReferenceSample;
use crate::world::{clearance, hull_distance, hull_radius, Hull, Model, ObstacleShape, Pose2};

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The run reached its duration.
    Completed,
    /// Non-finite state or a Rapier quarantine.
    Diverged,
    /// The controller returned an error or a non-finite command.
    ControllerFailed,
    /// A body's centre left the tank (beyond the walls, or the extent plus `tank_margin`).
    LeftTank,
    /// A cable's attach points moved apart beyond its length × (1 + `max_stretch`).
    RopeOverstretched,
    /// A body's speed over ground exceeded `max_speed`.
    SpeedExceeded,
    /// Stopped before its end by a request (SIGINT or SIGTERM to `flotilla run`).
    Interrupted,
    /// A hull touched an obstacle and `monitors.end_on_obstacle_hit` is set.
    HitObstacle,
}

impl Termination {
    /// The termination's name as written to `metrics.json` (`completed`, `diverged`, ...).
    pub fn as_str(&self) -> &'static str {
        match self {
            Termination::Completed => "completed",
            Termination::Diverged => "diverged",
            Termination::ControllerFailed => "controller_failed",
            Termination::LeftTank => "left_tank",
            Termination::RopeOverstretched => "rope_overstretched",
            Termination::SpeedExceeded => "speed_exceeded",
            Termination::Interrupted => "interrupted",
            Termination::HitObstacle => "hit_obstacle",
        }
    }

    /// A physically impossible state ended the run (one of the monitors).
    pub fn is_unphysical(&self) -> bool {
        matches!(
            self,
            Termination::LeftTank | Termination::RopeOverstretched | Termination::SpeedExceeded
        )
    }
}

/// Slack and snap figures of one cable.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct CableMetrics {
    /// Fraction of this cable's (unbroken) steps spent slack.
    pub slack_fraction: f64,
    /// Slack episodes (taut → slack transitions, plus a slack start).
    pub slack_episodes: u64,
    /// Longest continuous slack episode (s).
    pub longest_slack_s: f64,
    /// Slack → taut transitions.
    pub snaps: u64,
    /// Largest snap impulse (N s): the step-mean tension of the snap step times dt. For an
    /// inextensible rope the whole impulse lands within one step, so this is the physical
    /// figure while the step-mean tension (J/dt) scales with 1/dt.
    pub max_snap_impulse_ns: f64,
    /// Largest step-mean tension of this cable (N). Snaps of an inextensible rope give J/dt here.
    pub peak_tension_n: f64,
    /// True once the cable has broken.
    pub broken: bool,
    /// A chain cable's largest step-mean tension at the load's end (N); `null` for others.
    pub peak_load_tension_n: Option<f64>,
    /// A chain cable's largest segment tension (N); `null` for others.
    pub peak_segment_tension_n: Option<f64>,
    /// A chain cable's largest bow, the distance of the line from its chord (m); `null` for
    /// others.
    pub max_bow_m: Option<f64>,
    /// A chain cable's mean bow over its unbroken steps (m); `null` for others.
    pub mean_bow_m: Option<f64>,
}

/// A scheduled fault that fired.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultEvent {
    /// Time of the step it fired at (s).
    pub t_s: f64,
    /// `cable_break`, `thruster_dead` or `sensor_blackout`.
    pub kind: &'static str,
    /// What it hit: `vehicles[1]`, `vehicles[0].left`, `load`, …
    pub target: String,
}

/// The figures of one run (`metrics.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// RMS of the load's position error to the reference over the run (m).
    pub tracking_rms_m: f64,
    /// Largest position error (m).
    pub tracking_max_m: f64,
    /// RMS position error after the settle time (m).
    pub tracking_rms_settled_m: f64,
    /// Largest position error after the settle time (m).
    pub tracking_max_settled_m: f64,
    /// RMS of the wrapped load heading error (rad).
    pub heading_rms_rad: f64,
    /// Fraction of cable-steps with a slack cable (broken cables excluded).
    pub slack_fraction: f64,
    /// Same, after the settle time.
    pub slack_fraction_settled: f64,
    /// Taut → slack transitions.
    pub slack_events: u64,
    /// Slack → taut transitions (snap loads).
    pub snap_events: u64,
    /// Largest step-mean cable tension (N). Snaps of an inextensible rope give J/dt here.
    pub peak_tension_n: f64,
    /// Mean tension over taut cable-steps (N).
    pub mean_tension_n: f64,
    /// Largest (d − L)/L of any cable while engaged (rope stretch).
    pub max_stretch: f64,
    /// Cables broken.
    pub cable_breaks: u64,
    /// ∫ Σ |thruster force| dt over both thrusters of every vehicle (N s).
    pub thrust_effort_ns: f64,
    /// Fraction of vehicle-steps whose request was clamped by a thruster limit.
    pub saturation_fraction: f64,
    /// Smallest hull-to-hull distance between two vehicles, or a vehicle and the load, sampled
    /// at the log rate (m): 0 when hulls touch; infinite with no vehicles.
    pub min_separation_m: f64,
    /// Contact onsets (hull–hull, hull–wall and hull–obstacle).
    pub collisions: u64,
    /// Of those, the onsets of a hull touching an obstacle (`[[obstacles]]`).
    pub obstacle_hits: u64,
    /// Smallest distance from any hull to the nearest obstacle, sampled at the log rate (m):
    /// 0 when one touches; `null` without obstacles.
    pub min_clearance_m: Option<f64>,
    /// Steps whose tension came from the rope impulse because the vehicle touched something.
    pub tension_from_impulse_steps: u64,
    /// Control ticks at which each of the controller's `flag_*` diagnostics was raised.
    pub controller_flags: std::collections::BTreeMap<String, u64>,
    /// Diagnostics the controller first set after the first logged tick, `;`-separated: they
    /// are not in log.csv, whose columns are fixed by then (a controller must set every
    /// diagnostic at every update). Omitted when none.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub late_diagnostics: String,
    /// Longest continuous slack episode of any cable (s).
    pub longest_slack_s: f64,
    /// Largest snap impulse of any cable (N s).
    pub max_snap_impulse_ns: f64,
    /// Largest segment tension of any chain cable (N); `null` without chain cables.
    pub peak_segment_tension_n: Option<f64>,
    /// Largest bow of any chain cable (m); `null` without chain cables.
    pub max_bow_m: Option<f64>,
    /// The slack and snap figures of each cable.
    pub cables: Vec<CableMetrics>,
    /// Gusts started (random and scheduled).
    pub gusts: u64,
    /// Σ over gusts of |impulse| delivered (N s).
    pub gust_impulse_ns: f64,
    /// Scheduled faults that fired.
    pub faults_fired: u64,
    /// Each fired fault, in firing order.
    pub faults: Vec<FaultEvent>,
    /// How the run ended.
    pub termination: Termination,
    /// What ended the run, when it did not complete.
    pub termination_detail: String,
    /// Physics steps the run took.
    pub steps: u64,
    /// Simulated time the run reached (s).
    pub sim_time_s: f64,
    /// Wall-clock time the run took (s).
    pub wall_time_s: f64,
    /// Simulated time per wall-clock time (infinite when the wall time is 0).
    pub real_time_factor: f64,
}

/// Running sums behind [`Metrics`].
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    settle_time: f64,
    n: u64,
    sq: f64,
    max: f64,
    n_settled: u64,
    sq_settled: f64,
    max_settled: f64,
    heading_sq: f64,
    cable_steps: u64,
    slack_steps: u64,
    cable_steps_settled: u64,
    slack_steps_settled: u64,
    slack_events: u64,
    snap_events: u64,
    peak_tension: f64,
    taut_steps: u64,
    tension_sum: f64,
    max_stretch: f64,
    breaks: u64,
    effort: f64,
    vehicle_steps: u64,
    saturated_steps: u64,
    min_sep: f64,
    collisions: u64,
    obstacle_hits: u64,
    /// The obstacles' shapes (built once) and the smallest clearance so far.
    obstacles: Vec<ObstacleShape>,
    min_clearance: f64,
    /// Each hull's clearance at the last sample (load first); empty without obstacles.
    clearances: Vec<f64>,
    from_impulse: u64,
    prev: Vec<CableCondition>,
    lengths: Vec<f64>,
    /// Each body's hull and its radius, load first.
    hulls: Vec<(Hull, f64)>,
    flags: Vec<(String, u64)>,
    per_cable: Vec<CableAcc>,
    dt: f64,
    gusts: u64,
    gust_impulse: f64,
    faults: Vec<FaultEvent>,
}

/// Running event counts of a run (see [`MetricsAccumulator::counts`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LiveCounts {
    /// Contact onsets (hull–hull and hull–wall).
    pub collisions: u64,
    /// Slack cables coming taut.
    pub snaps: u64,
    /// Vehicle steps with a saturated request.
    pub saturated_steps: u64,
}

#[derive(Debug, Clone, Default)]
struct CableAcc {
    steps: u64,
    slack_steps: u64,
    episodes: u64,
    run: u64,
    longest: u64,
    snaps: u64,
    max_impulse: f64,
    peak: f64,
    broken: bool,
    /// A chain cable's readings: (peak load-end tension, peak segment tension, max bow, Σ bow,
    /// steps summed).
    chain: Option<ChainAcc>,
}

#[derive(Debug, Clone, Copy, Default)]
struct ChainAcc {
    peak_load: f64,
    peak_segment: f64,
    max_bow: f64,
    bow_sum: f64,
    steps: u64,
}

impl MetricsAccumulator {
    /// Each hull's clearance to the nearest obstacle at the last sample (m; load first, then
    /// the vehicles); empty without obstacles.
    pub fn clearances(&self) -> &[f64] {
        &self.clearances
    }

    /// Counts so far, for a caller that steps the run itself (a reward, a live display).
    pub fn counts(&self) -> LiveCounts {
        LiveCounts {
            collisions: self.collisions,
            snaps: self.snap_events,
            saturated_steps: self.saturated_steps,
        }
    }

    /// The accumulator of a run of `model` starting from `initial` (each cable's condition at
    /// t = 0).
    pub fn new(model: &Model, initial: &PlantState) -> Self {
        let w = model.world();
        let hull = |h: &Hull| (*h, hull_radius(h));
        MetricsAccumulator {
            settle_time: w.simulation.settle_time,
            n: 0,
            sq: 0.0,
            max: 0.0,
            n_settled: 0,
            sq_settled: 0.0,
            max_settled: 0.0,
            heading_sq: 0.0,
            cable_steps: 0,
            slack_steps: 0,
            cable_steps_settled: 0,
            slack_steps_settled: 0,
            slack_events: 0,
            snap_events: 0,
            peak_tension: 0.0,
            taut_steps: 0,
            tension_sum: 0.0,
            max_stretch: 0.0,
            breaks: 0,
            effort: 0.0,
            vehicle_steps: 0,
            saturated_steps: 0,
            min_sep: f64::INFINITY,
            collisions: 0,
            obstacle_hits: 0,
            obstacles: w.obstacles.iter().map(ObstacleShape::new).collect(),
            min_clearance: f64::INFINITY,
            clearances: if w.obstacles.is_empty() {
                Vec::new()
            } else {
                vec![f64::INFINITY; w.vehicles.len() + 1]
            },
            from_impulse: 0,
            per_cable: initial
                .cables
                .iter()
                .zip(&w.vehicles)
                .map(|(c, v)| CableAcc {
                    episodes: (c.condition == CableCondition::Slack) as u64,
                    chain: matches!(v.cable.model, crate::world::CableModel::Chain { .. })
                        .then(ChainAcc::default),
                    ..Default::default()
                })
                .collect(),
            prev: initial.cables.iter().map(|c| c.condition).collect(),
            lengths: (0..w.vehicles.len())
                .map(|i| model.hitch(i).length)
                .collect(),
            hulls: std::iter::once(&w.load.hull)
                .chain(w.vehicles.iter().map(|v| &v.hull))
                .map(hull)
                .collect(),
            flags: Vec::new(),
            dt: 0.0,
            gusts: 0,
            gust_impulse: 0.0,
            faults: Vec::new(),
        }
    }

    /// The gusts so far: how many started and their total |impulse| (N s).
    pub fn set_gusts(&mut self, count: u64, impulse: f64) {
        self.gusts = count;
        self.gust_impulse = impulse;
    }

    /// A scheduled fault fired at `t`.
    pub fn on_fault(&mut self, t: f64, kind: &'static str, target: String) {
        self.faults.push(FaultEvent {
            t_s: t,
            kind,
            target,
        });
    }

    /// One step's contribution, with the state after the step and the reference at its time.
    pub fn on_step(
        &mut self,
        s: &PlantState,
        r: &ReferenceSample,
        effort: f64,
        saturated: &[bool],
        dt: f64,
    ) {
        self.dt = dt;
        let e = (s.load.position - r.position).norm();
        self.n += 1;
        self.sq += e * e;
        self.max = self.max.max(e);
        let settled = s.t >= self.settle_time;
        if settled {
            self.n_settled += 1;
            self.sq_settled += e * e;
            self.max_settled = self.max_settled.max(e);
        }
        let he = wrap_angle(s.load.heading - r.heading);
        self.heading_sq += he * he;
        for (i, c) in s.cables.iter().enumerate() {
            let prev = self.prev[i];
            let acc = &mut self.per_cable[i];
            match c.condition {
                CableCondition::Broken => acc.broken = true,
                CableCondition::Slack => {
                    acc.steps += 1;
                    acc.slack_steps += 1;
                    acc.run += 1;
                    acc.longest = acc.longest.max(acc.run);
                    if prev == CableCondition::Taut {
                        acc.episodes += 1;
                    }
                }
                CableCondition::Taut => {
                    acc.steps += 1;
                    acc.run = 0;
                    if prev == CableCondition::Slack {
                        acc.snaps += 1;
                        acc.max_impulse = acc.max_impulse.max(c.tension * dt);
                    }
                    acc.peak = acc.peak.max(c.tension);
                }
            }
            match c.condition {
                CableCondition::Broken => {
                    if prev != CableCondition::Broken {
                        self.breaks += 1;
                    }
                }
                cond => {
                    self.cable_steps += 1;
                    let slack = cond == CableCondition::Slack;
                    if settled {
                        self.cable_steps_settled += 1;
                    }
                    if slack {
                        self.slack_steps += 1;
                        if settled {
                            self.slack_steps_settled += 1;
                        }
                        if prev == CableCondition::Taut {
                            self.slack_events += 1;
                        }
                    } else {
                        if prev == CableCondition::Slack {
                            self.snap_events += 1;
                        }
                        self.taut_steps += 1;
                        self.tension_sum += c.tension;
                        let l = self.lengths[i];
                        self.max_stretch = self.max_stretch.max((c.length - l) / l);
                    }
                    self.peak_tension = self.peak_tension.max(c.tension);
                }
            }
            if let (Some(a), Some(r)) = (acc.chain.as_mut(), c.chain) {
                a.peak_load = a.peak_load.max(r.load_tension);
                a.peak_segment = a.peak_segment.max(r.max_tension);
                a.max_bow = a.max_bow.max(r.bow);
                a.bow_sum += r.bow;
                a.steps += 1;
            }
            if c.from_impulse {
                self.from_impulse += 1;
            }
            self.prev[i] = c.condition;
        }
        self.effort += effort * dt;
        self.vehicle_steps += saturated.len() as u64;
        self.saturated_steps += saturated.iter().filter(|s| **s).count() as u64;
        self.collisions += s.new_contacts as u64;
        self.obstacle_hits += s.new_obstacle_contacts as u64;
    }

    /// Counts the raised `flag_*` diagnostics of one control tick.
    pub fn on_diagnostics(&mut self, d: &crate::control::Diagnostics) {
        for (name, v) in d.names().iter().zip(d.values()) {
            if let Some(flag) = name.strip_prefix("flag_") {
                let raised = (*v != 0.0) as u64;
                match self.flags.iter_mut().find(|(n, _)| n == flag) {
                    Some((_, c)) => *c += raised,
                    None => self.flags.push((flag.to_string(), raised)),
                }
            }
        }
    }

    /// Samples each hull's clearance to the obstacles and the closest approach between hulls
    /// (O(N²) centre distances: called at the log rate); the hull distance is computed only for pairs whose centres are close enough to
    /// beat the smallest so far.
    pub fn sample_separation(&mut self, s: &PlantState) {
        if !self.obstacles.is_empty() {
            let bodies = std::iter::once(&s.load).chain(&s.vehicles);
            for ((b, (hull, _)), c) in bodies.zip(&self.hulls).zip(&mut self.clearances) {
                let pose = Pose2 {
                    x: b.position.x,
                    y: b.position.y,
                    heading: b.heading,
                };
                *c = clearance(&self.obstacles, hull, &pose);
                self.min_clearance = self.min_clearance.min(*c);
            }
        }
        for (i, a) in s.vehicles.iter().enumerate() {
            self.approach(&s.load, 0, a, i + 1);
            for (j, b) in s.vehicles.iter().enumerate().skip(i + 1) {
                self.approach(a, i + 1, b, j + 1);
            }
        }
    }

    /// Bodies `a` (hull `ha`) and `b` (hull `hb`): the hulls' distance when it may be a new
    /// minimum (it is at least the centres' distance less both radii).
    fn approach(&mut self, a: &BodyState, ha: usize, b: &BodyState, hb: usize) {
        let ((hull_a, ra), (hull_b, rb)) = (self.hulls[ha], self.hulls[hb]);
        if (a.position - b.position).norm() - ra - rb < self.min_sep {
            let pose = |s: &BodyState| Pose2 {
                x: s.position.x,
                y: s.position.y,
                heading: s.heading,
            };
            let d = hull_distance(&hull_a, &pose(a), &hull_b, &pose(b));
            self.min_sep = self.min_sep.min(d);
        }
    }

    /// The metrics of the run so far, ended by `termination` (with `detail`, empty when it
    /// completed) at `sim_time` (s), having taken `wall_time` (s).
    pub fn finish(
        &self,
        termination: Termination,
        detail: String,
        sim_time: f64,
        wall_time: f64,
    ) -> Metrics {
        let rms = |sq: f64, n: u64| if n > 0 { (sq / n as f64).sqrt() } else { 0.0 };
        let frac = |a: u64, b: u64| if b > 0 { a as f64 / b as f64 } else { 0.0 };
        let frac_f = |a: f64, b: u64| if b > 0 { a / b as f64 } else { 0.0 };
        Metrics {
            tracking_rms_m: rms(self.sq, self.n),
            tracking_max_m: self.max,
            tracking_rms_settled_m: rms(self.sq_settled, self.n_settled),
            tracking_max_settled_m: self.max_settled,
            heading_rms_rad: rms(self.heading_sq, self.n),
            slack_fraction: frac(self.slack_steps, self.cable_steps),
            slack_fraction_settled: frac(self.slack_steps_settled, self.cable_steps_settled),
            slack_events: self.slack_events,
            snap_events: self.snap_events,
            peak_tension_n: self.peak_tension,
            mean_tension_n: if self.taut_steps > 0 {
                self.tension_sum / self.taut_steps as f64
            } else {
                0.0
            },
            max_stretch: self.max_stretch,
            cable_breaks: self.breaks,
            thrust_effort_ns: self.effort,
            saturation_fraction: frac(self.saturated_steps, self.vehicle_steps),
            min_separation_m: self.min_sep,
            collisions: self.collisions,
            obstacle_hits: self.obstacle_hits,
            min_clearance_m: (!self.obstacles.is_empty()).then_some(self.min_clearance),
            tension_from_impulse_steps: self.from_impulse,
            controller_flags: self.flags.iter().cloned().collect(),
            late_diagnostics: String::new(),
            longest_slack_s: self
                .per_cable
                .iter()
                .map(|c| c.longest as f64 * self.dt)
                .fold(0.0, f64::max),
            max_snap_impulse_ns: self
                .per_cable
                .iter()
                .map(|c| c.max_impulse)
                .fold(0.0, f64::max),
            peak_segment_tension_n: self
                .per_cable
                .iter()
                .filter_map(|c| c.chain.map(|a| a.peak_segment))
                .reduce(f64::max),
            max_bow_m: self
                .per_cable
                .iter()
                .filter_map(|c| c.chain.map(|a| a.max_bow))
                .reduce(f64::max),
            cables: self
                .per_cable
                .iter()
                .map(|c| CableMetrics {
                    slack_fraction: frac(c.slack_steps, c.steps),
                    slack_episodes: c.episodes,
                    longest_slack_s: c.longest as f64 * self.dt,
                    snaps: c.snaps,
                    max_snap_impulse_ns: c.max_impulse,
                    peak_tension_n: c.peak,
                    broken: c.broken,
                    peak_load_tension_n: c.chain.map(|a| a.peak_load),
                    peak_segment_tension_n: c.chain.map(|a| a.peak_segment),
                    max_bow_m: c.chain.map(|a| a.max_bow),
                    mean_bow_m: c.chain.map(|a| frac_f(a.bow_sum, a.steps)),
                })
                .collect(),
            gusts: self.gusts,
            gust_impulse_ns: self.gust_impulse,
            faults_fired: self.faults.len() as u64,
            faults: self.faults.clone(),
            termination,
            termination_detail: detail,
            steps: self.n,
            sim_time_s: sim_time,
            wall_time_s: wall_time,
            real_time_factor: if wall_time > 0.0 {
                sim_time / wall_time
            } else {
                f64::INFINITY
            },
        }
    }
}
