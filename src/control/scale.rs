//! The scales of a compiled world, and the carrying of a controller's dimensional defaults to
//! them. The bundled controllers were tuned on the paper's tank (`worlds/paper_tank.toml`: a
//! 0.30 m cable, 12 cm hulls (a 16 cm stadium), 0.08 N of forward thrust per vehicle, a 0.1 kg
//! load, the tan curve at ~0.09 m/s); a default stated in tank units (t_max = 0.05 N, a 4 rad/s
//! heading loop) is meaningless on a 300 kg barge. So a parameter the user did not state is its
//! tank value carried to the world by its dimension: a tension by the force scale, a gain in 1/s
//! by the time scale, a gap by the hull's length, and so on ([`Dim`]); on the tank every factor
//! is 1 to the bit, so every tank run is what it was. A value the user states is used as stated
//! ([`Stated`]).
//!
//! The scales ([`Scales::of`]): length L, the mean cable length; hull H, the mean length of the
//! stadium covering a hull; speed V, the reference's mean speed
//! ([`ReferenceSpec::nominal_speed`]); force F, a vehicle's mean forward thrust (both thrusters
//! at their maximum); the load's surge drag at V, x_u V + x_uu V² (by which, with F, a tension
//! floor is carried: [`Dim::FloorForce`]); time T, the surge time constant at V of the load and
//! a pair of its boats: their mass over their drag's secant at V, (M + 2m̄) / (D(V) + 2D̄(V)) · V
//! — how long the tow, coasting at its pace, takes to shed its speed (1.95 s on the tank,
//! 3.33 s on `harbour_tow`; a pair, not the whole team, so that it does not move with the
//! team's size; without any surge drag, L/V);
//! and yaw time, sqrt(I/τ_max) of a vehicle, for heading loops (a hull turns on
//! its own inertia and torque, not at the tow's pace).
//!
//! How T was chosen (docs/results.md, "Defaults that carry no units"): L/V lost scenarios of the
//! standard suite where the reference is slower than the tank's curve and the law slowed with
//! it; the load's M/x_u lost the light loads; L over a boat's top speed kept the suite but lost
//! `tension_allocation` and `kinematic` at field scale; the team's time constant kept both.
//!
//! The load's yaw loop (the backstepping's λ2 and k5) serves the cross-track loop, whose gains
//! are carried by L and V; carried by T alone it fell behind it on a load that coasts longer
//! than the tank's (a 0.5 kg load: T 3.1× the tank's, λ2 a ninth, the tan curve 0.10 m off), so
//! it is carried by the faster of T and the reference's time L/V ([`Dim::InnerRate`]). On
//! `harbour_tow` L/V is the slower (6× the tank's against T's 1.7×) and nothing changed; under
//! the 600 and 1000 kg barges on 5 m lines it is the faster, and they settled closer.
//!
//! [`ReferenceSpec::nominal_speed`]: crate::trajectory::ReferenceSpec::nominal_speed

use crate::trajectory::ReferenceSpec;
use crate::world::{Drag, PlantInfo};

/// A world's scales (SI units); see the module's documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// Mean cable length L (m).
    pub length: f64,
    /// Mean length H of the stadium covering a hull (m; 0.16 m on the tank's 12 × 4 cm box).
    pub hull: f64,
    /// The reference's mean speed V (m/s).
    pub speed: f64,
    /// The surge time constant at V of the load and a pair of its boats (s).
    pub time: f64,
    /// Mean forward thrust of a vehicle F (N).
    pub force: f64,
    /// The load's surge drag at V, x_u·V + x_uu·V² (N; 3.5 mN on the tank).
    pub load_drag: f64,
    /// The team's size N (vehicles; 2 on the tank).
    pub team: usize,
    /// A vehicle's yaw time, sqrt(I/τ_max) with τ_max = (max − min)·separation/2 its largest
    /// thruster torque (s; mean over the vehicles): the time its hull takes to turn by a
    /// radian from rest at full torque, which sets how fast a heading loop can be.
    pub yaw_time: f64,
}

/// One vehicle's part of the scales: cable length, hull length, forward thrust, yaw time, mass
/// and drag.
type Boat = (f64, f64, f64, f64, f64, Drag);

/// The scales of one team, from its parts (so that the tank's and a world's are computed by
/// the same arithmetic).
fn team(load: (f64, &Drag), vehicles: &[Boat], speed: f64) -> Scales {
    let n = vehicles.len().max(1) as f64;
    let mean = |f: &dyn Fn(&Boat) -> f64| vehicles.iter().map(f).sum::<f64>() / n;
    // the drag's secant at V: D(V)/V = x_u + x_uu·V
    let secant = |d: &Drag| d.xu + d.xuu * speed;
    // the load and a pair of its boats (the tank's team), so that the scale does not move with
    // the team's size: summed over the whole team, six boats ran a 13 % faster law than two,
    // and measured behaviour of the tank's larger teams changed with it
    let mass = load.0 + 2.0 * mean(&|v| v.4);
    let damping = secant(load.1) + 2.0 * mean(&|v| secant(&v.5));
    let length = mean(&|v| v.0);
    Scales {
        length,
        hull: mean(&|v| v.1),
        speed,
        // a tow without surge drag has no such time: the time it takes to travel a cable length
        time: if damping > 0.0 {
            mass / damping
        } else {
            length / speed
        },
        force: mean(&|v| v.2),
        load_drag: secant(load.1) * speed,
        team: vehicles.len(),
        yaw_time: mean(&|v| v.3),
    }
}

impl Scales {
    /// The scales of a plant description.
    pub fn of(plant: &PlantInfo) -> Scales {
        let vehicles: Vec<_> = plant
            .vehicles
            .iter()
            .map(|v| {
                let t = &v.thrusters;
                (
                    v.cable_length,
                    2.0 * (v.hull.half_length + v.hull.radius),
                    2.0 * t.max,
                    yaw_time(v.body.inertia, (t.max - t.min) * t.separation / 2.0),
                    v.body.mass,
                    v.body.drag,
                )
            })
            .collect();
        team(
            (plant.load.mass, &plant.load.drag),
            &vehicles,
            plant.reference.nominal_speed(),
        )
    }

    /// The scales of the paper's tank (`worlds/paper_tank.toml`), where the defaults were tuned.
    pub fn tank() -> Scales {
        let reference = ReferenceSpec::PaperTan {
            x_start: -1.0,
            x_end: 1.0,
            speed_x: 0.07,
            k: 2.0 / std::f64::consts::PI,
        };
        let hull = crate::world::HullOutline::of(&crate::world::Hull::Box {
            length: 0.12,
            width: 0.04,
        });
        let drag = |xu, xuu, yv, yvv, nr, nrr| Drag {
            xu,
            xuu,
            yv,
            yvv,
            nr,
            nrr,
        };
        let boat = (
            0.30,
            2.0 * (hull.half_length + hull.radius),
            2.0 * 0.04,
            yaw_time(5.4e-5, (0.04 + 0.02) * 0.04 / 2.0),
            0.045,
            drag(0.02, 0.1, 0.4, 2.0, 1.0e-5, 1.0e-4),
        );
        team(
            (0.10, &drag(0.03, 0.1, 0.4, 1.6, 2.0e-5, 5.0e-5)),
            &[boat, boat],
            reference.nominal_speed(),
        )
    }

    /// The tank's scales, computed once (its mean speed takes 256 samples of the curve).
    fn tank_once() -> &'static Scales {
        static TANK: std::sync::OnceLock<Scales> = std::sync::OnceLock::new();
        TANK.get_or_init(Scales::tank)
    }

    /// The factor that carries a tank value of dimension `dim` to these scales.
    pub fn factor(&self, dim: Dim) -> f64 {
        let tank = Self::tank_once();
        let (l, t, h, f, y) = (
            self.length / tank.length,
            self.time / tank.time,
            self.hull / tank.hull,
            self.force / tank.force,
            self.yaw_time / tank.yaw_time,
        );
        // the load's yaw loop by the faster of the tow's time and the reference's own, L/V:
        // the cross-track loop it serves is carried by L and V (k2 in 1/m², k3 in 1/m), so on
        // a load that coasts longer than the tank's the yaw loop carried by T alone fell behind
        // it (docs/results.md, "A load that coasts")
        let inner = t.min(self.reference_time_ratio());
        match dim {
            Dim::InnerRate => 1.0 / inner,
            Dim::InnerRate2 => 1.0 / (inner * inner),
            Dim::YawRate => 1.0 / y,
            Dim::Rate => 1.0 / t,
            Dim::Rate2 => 1.0 / (t * t),
            Dim::Time => t,
            Dim::InnerTime => inner,
            Dim::PerLength => 1.0 / l,
            Dim::PerLength2 => 1.0 / (l * l),
            Dim::Speed => l / t,
            Dim::Force => f,
            // the tank's pair's floor shared over the team, and by the load's drag at V where
            // that is the smaller (a slower tow; at field scale the thrust's ratio is the
            // smaller): the floors alone must not pull the load faster than its drag at the
            // reference's speed allows
            Dim::FloorForce => {
                let d = self.load_drag / tank.load_drag;
                let by = if d > 0.0 { f.min(d) } else { f };
                by * tank.team as f64 / self.team.max(1) as f64
            }
            Dim::Hull => h,
            Dim::Time2 => t * t,
            Dim::PerSpeed2 => (t / l) * (t / l),
        }
    }

    /// The slower of the tow's time T and the reference's own L/V over the faster, each
    /// relative to the tank's: how many more steps of a prediction whose step is carried by the
    /// faster ([`Dim::InnerTime`]) it takes to look as far ahead, in the world's terms, as on the
    /// tank (1 on the tank).
    pub fn lookahead_steps(&self) -> f64 {
        let (t, r) = (self.factor(Dim::Time), self.reference_time_ratio());
        t.max(r) / t.min(r)
    }

    /// The reference's own time L/V relative to the tank's.
    fn reference_time_ratio(&self) -> f64 {
        let tank = Self::tank_once();
        (self.length / self.speed) / (tank.length / tank.speed)
    }

    /// Every scale finite and positive (a world the checks admitted has them; a hand-built
    /// plant description may not).
    pub fn check(&self) -> Result<(), String> {
        for (name, v) in [
            ("cable length", self.length),
            ("hull length", self.hull),
            ("reference speed", self.speed),
            ("time (mass over drag)", self.time),
            ("forward thrust", self.force),
            ("yaw time (inertia / torque)", self.yaw_time),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "the controller's defaults are carried by the world's scales, and its {name} \
                     scale is {v}: state every dimensional parameter, or describe a plant with \
                     a positive one"
                ));
            }
        }
        Ok(())
    }
}

/// sqrt(I/τ) (s).
fn yaw_time(inertia: f64, torque: f64) -> f64 {
    (inertia / torque).sqrt()
}

/// The dimension of a controller parameter, by which its tank default is carried.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dim {
    /// 1/s of a vehicle's own yaw (a heading loop's natural frequency): by the yaw time.
    YawRate,
    /// 1/s of the load's yaw loop, which serves the cross-track loop: by the faster of the time
    /// T and the reference's time L/V.
    InnerRate,
    /// 1/s² of the load's yaw loop (as [`Dim::InnerRate`]).
    InnerRate2,
    /// 1/s (a rate, a loop's natural frequency, a gain on a speed error).
    Rate,
    /// 1/s² (a gain on a position error giving an acceleration).
    Rate2,
    /// s (a time constant).
    Time,
    /// s of a step that must resolve the faster of the tow's motions (a prediction's step): by
    /// the faster of T and L/V, as [`Dim::InnerRate`].
    InnerTime,
    /// 1/m.
    PerLength,
    /// 1/m².
    PerLength2,
    /// m/s.
    Speed,
    /// N.
    Force,
    /// N of a tension floor every cable holds at once (a planner's T_min): by the smaller of
    /// the force scale and the load's drag at V (each over the tank's), and the team's size, so
    /// that the floors sum to the tank's pair's. Every cable at the floor pulls the load on
    /// whatever the plan asks; held per cable as the team grows, four boats' floors alone
    /// outpulled the tank load's drag at the reference's speed, and the plan could not slow it
    /// (docs/results.md, "The MPC's tension floor and a larger team"); carried by the force
    /// alone, the pair's outpulled it on a circle at 4 cm/s (docs/results.md, "The MPC's floor
    /// on a slow tow").
    FloorForce,
    /// m, a gap between hulls (by the hull's length).
    Hull,
    /// s² (a weight on a squared rate error).
    Time2,
    /// (s/m)² (a weight on a squared speed error).
    PerSpeed2,
}

/// Which of a controller's parameters the user stated; the others are tank defaults to carry.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum Stated {
    /// Every value as it is (a controller built in code: its values are taken as meant).
    #[default]
    All,
    /// Only these keys (a world file's parameter table): the others are carried.
    Keys(Vec<String>),
}

impl Stated {
    /// The keys a parameter table states.
    pub fn from_table(t: &toml::Table) -> Stated {
        Stated::Keys(t.keys().cloned().collect())
    }

    /// Whether `key` was stated.
    pub fn has(&self, key: &str) -> bool {
        match self {
            Stated::All => true,
            Stated::Keys(k) => k.iter().any(|s| s == key),
        }
    }
}

/// Parameters whose dimensional defaults are carried to a world.
pub trait Carried: Clone {
    /// Which values the user stated.
    fn stated(&self) -> &Stated;

    /// The same, to set.
    fn stated_mut(&mut self) -> &mut Stated;

    /// The dimensional fields, each with its key and dimension.
    fn dimensional(&mut self) -> Vec<(&'static str, &mut f64, Dim)>;

    /// These parameters on a world of `scales`: every dimensional value the user did not state
    /// carried from the tank by its dimension.
    fn carried(&self, scales: Scales) -> Result<Self, String> {
        let stated = self.stated().clone();
        let mut p = self.clone();
        let c = Carry::new(&stated, scales);
        for (key, value, dim) in p.dimensional() {
            c.apply(key, value, dim)?;
        }
        Ok(p)
    }
}

/// `impl Carried` for a parameter struct with a `stated: Stated` field and the dimensional
/// fields listed: `carried!(Params { k1: Rate, t_max: Force });`.
macro_rules! carried {
    ($ty:ty { $($key:ident: $dim:ident),* $(,)? }) => {
        impl $crate::control::scale::Carried for $ty {
            fn stated(&self) -> &$crate::control::scale::Stated {
                &self.stated
            }

            fn stated_mut(&mut self) -> &mut $crate::control::scale::Stated {
                &mut self.stated
            }

            fn dimensional(
                &mut self,
            ) -> Vec<(&'static str, &mut f64, $crate::control::scale::Dim)> {
                vec![$((stringify!($key), &mut self.$key, $crate::control::scale::Dim::$dim)),*]
            }
        }
    };
}
pub(crate) use carried;

/// Parameters read from a world file's table: what the table does not state is carried.
pub fn from_table<P>(t: &toml::Table) -> Result<P, crate::control::ParamError>
where
    P: Carried + serde::de::DeserializeOwned,
{
    let mut p: P = crate::control::params(t)?;
    *p.stated_mut() = Stated::from_table(t);
    Ok(p)
}

/// Carries the unstated parameters to a world's scales: `carry.apply("k1", &mut p.k1, Dim::Rate)`.
pub struct Carry<'a> {
    stated: &'a Stated,
    scales: Scales,
}

impl<'a> Carry<'a> {
    /// For `stated` on a world of `scales` (checked: a scale that is not finite and positive
    /// is refused when some parameter needs it).
    pub fn new(stated: &'a Stated, scales: Scales) -> Self {
        Carry { stated, scales }
    }

    /// `value` carried by its dimension, unless the user stated `key`.
    pub fn apply(&self, key: &str, value: &mut f64, dim: Dim) -> Result<(), String> {
        if !self.stated.has(key) {
            self.scales.check()?;
            *value *= self.scales.factor(dim);
        }
        Ok(())
    }
}

/// A tension box after carrying: t_min may have been carried above a stated t_max.
pub(crate) fn check_box(t_min: f64, t_max: f64) -> Result<(), crate::control::ControlError> {
    if t_min > t_max {
        return Err(crate::control::ControlError(format!(
            "t_min ({t_min} N) above t_max ({t_max} N) once the unstated one is carried to the \
             world's force scale: state both"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tank_carries_every_default_to_itself() {
        let tank = Scales::tank();
        for dim in [
            Dim::Time2,
            Dim::PerSpeed2,
            Dim::YawRate,
            Dim::InnerRate,
            Dim::InnerRate2,
            Dim::Rate,
            Dim::Rate2,
            Dim::Time,
            Dim::InnerTime,
            Dim::PerLength,
            Dim::PerLength2,
            Dim::Speed,
            Dim::Force,
            Dim::FloorForce,
            Dim::Hull,
        ] {
            assert_eq!(tank.factor(dim), 1.0, "{dim:?}");
        }
        // and `mpc`'s horizon to its own 7 steps
        assert_eq!(tank.lookahead_steps(), 1.0);
    }

    #[test]
    fn a_tension_floor_is_shared_over_the_team() {
        // the tank's boats in a team of four or six: forces as on the tank, a floor per cable
        // that sums to the pair's
        for n in [4usize, 6] {
            let scales = Scales {
                team: n,
                ..Scales::tank()
            };
            assert_eq!(scales.factor(Dim::Force), 1.0);
            assert!((scales.factor(Dim::FloorForce) * n as f64 - 2.0).abs() < 1e-15);
        }
    }

    #[test]
    fn a_tension_floor_is_lowered_by_a_slower_tows_drag() {
        // the tank at 4 cm/s (the standard suite's slow circles): the load's drag is 0.40 of
        // the tank's at its curve's speed, and so is the pair's floor
        let tank = Scales::tank();
        let load = Drag {
            xu: 0.03,
            xuu: 0.1,
            yv: 0.0,
            yvv: 0.0,
            nr: 0.0,
            nrr: 0.0,
        };
        let slow = team((0.10, &load), &[], 0.04);
        let ratio = slow.load_drag / tank.load_drag;
        assert!((0.39..0.41).contains(&ratio), "drag ratio {ratio}");
        let scales = Scales {
            load_drag: slow.load_drag,
            ..tank
        };
        assert_eq!(scales.factor(Dim::FloorForce), ratio);
        assert_eq!(scales.factor(Dim::Force), 1.0);
        // where the thrust is the smaller ratio (a barge's drag 10⁴ × the tank load's, its
        // boats' thrust 10³ ×), the floor stays the thrust's; without drag, too
        for (drag, force) in [(1e4, 1e3), (0.0, 2.0)] {
            let s = Scales {
                load_drag: tank.load_drag * drag,
                force: tank.force * force,
                ..tank
            };
            assert!((s.factor(Dim::FloorForce) / force - 1.0).abs() < 1e-12);
        }
    }
}
