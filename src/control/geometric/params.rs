//! `geometric`'s parameters (`[controller.params.geometric]`): the choices between the published
//! law and the extended one, the gains and limits, their defaults, the published law's values
//! ([`Params::paper`], [`paper_params`]) and their validation ([`Geometric::new`]).

use nalgebra::{DVector, Vector2};
use serde::Deserialize;

use super::governor::Governor;
use super::Geometric;
use crate::control::scale::{carried, Stated};
use crate::control::{check_non_negative, check_positive, HeldMeasurements};

/// Which heading each vehicle steers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeadingLaw {
    /// The paper's: every vehicle parallel to the reference tangent, θ_i^d = θ_r.
    Paper,
    /// Cable-angle regulation: steer so the cable angle φ_i converges to its nominal φ_i*.
    CableAngle,
}

/// Where the law puts each cable on its vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Hitch {
    /// At the hitch the plant description states (`vehicle_attach`, on the vehicle's axis), with
    /// no-sway at the hull centre: the cable's yaw moment is fed forward in the torque and the
    /// hitch's sway from the yaw rate in the surge force (docs/model.md, "The hitch").
    Model,
    /// The paper's: the cable at the vehicle's no-sway point (the measured pose is moved to the
    /// hitch, whose sway the law then ignores, and the heading loop fights the cable's moment).
    Paper,
}

/// Which drag the law's feedforward uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DragModel {
    /// The plant description's: linear and quadratic, in surge and yaw.
    Full,
    /// The paper's: linear only.
    Linear,
}

/// What the law assumes of the water's motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CurrentModel {
    /// Still water (the paper's).
    None,
    /// A uniform current, estimated online from the load's surge balance, its reading along
    /// the load's axis kept near what the vehicles' surge balances give
    /// ([`CurrentObserver::with_vehicles`]: a push on the load is not read as water); the law
    /// runs in the frame moving with the estimated water.
    ///
    /// [`CurrentObserver::with_vehicles`]: crate::control::current::CurrentObserver::with_vehicles
    Estimate,
    /// As `Estimate`, from the load's balance alone ([`CurrentObserver::new`]; `geometric`'s
    /// default before the vehicles' bound, `mpc`'s default: docs/results.md).
    ///
    /// [`CurrentObserver::new`]: crate::control::current::CurrentObserver::new
    Load,
}

impl CurrentModel {
    /// The observer this model runs on `plant`, low-passed with `tau` (s); none in still water.
    pub fn observer(
        self,
        plant: &crate::control::PlantInfo,
        tau: f64,
    ) -> Option<crate::control::current::CurrentObserver> {
        use crate::control::current::CurrentObserver;
        match self {
            CurrentModel::Estimate => Some(CurrentObserver::with_vehicles(plant, tau)),
            CurrentModel::Load => Some(CurrentObserver::new(plant, tau)),
            CurrentModel::None => None,
        }
    }
}

/// Parameters of `geometric` (`[controller.params.geometric]`); gains from the notes §4.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Gain k1 of the along-track error in the surge-speed command v_c = v_r cos e3 + k1 e1 (1/s).
    pub k1: f64,
    /// Gain k2 of the cross-track error in the yaw-rate command, k2 v_r e2 (1/m²).
    pub k2: f64,
    /// Gain k3 of the heading error in the yaw-rate command, k3 v_r sin e3 (1/m).
    pub k3: f64,
    /// Backstepping gain λ1 of the along-track error in the surge acceleration (1/s²).
    pub lambda1: f64,
    /// Backstepping gain λ2 of sin e3 in the yaw acceleration (1/s²).
    pub lambda2: f64,
    /// Gain k4 on the surge-speed error z1 = v − v_c in the surge acceleration (1/s).
    pub k4: f64,
    /// Gain k5 on the yaw-rate error z2 = ω − ω_c in the yaw acceleration (1/s).
    pub k5: f64,
    /// The heading each vehicle steers to (default `cable_angle`; `paper`: parallel to the
    /// reference tangent).
    pub heading_law: HeadingLaw,
    /// Where the law puts the cables on the vehicles (default `model`; `paper`: the published law).
    pub hitch: Hitch,
    /// The drag the feedforward uses (default `full`; `linear`: the published law).
    pub drag: DragModel,
    /// Gain k_T of the loop on the measured tension: the surge force gains
    /// k_T (T_i^plan − T_i^meas) l_i/|b_i| (dimensionless; 0: pure feedforward, the published law).
    pub tension_gain: f64,
    /// The same loop's gain on a cable that lies in the water (a chain; `line_drag` only):
    /// its pull on the vehicle is its own drag's as well as the planned tension's, which the
    /// feedforward has only from the straight-line model (`crate::control::line`), so the
    /// loop carries more of it (0: pure feedforward).
    pub line_tension_gain: f64,
    /// On an infeasible demand, compute the vehicles' forces for the load accelerations the
    /// allocated tensions give (default true), not for the unreachable demand (the published law).
    pub tension_aware: bool,
    /// Bound on the backstepping's yaw-rate correction |ω_c − ω_r| (rad/s, smooth: tanh); 0
    /// leaves it unbounded (the published law).
    pub turn_max: f64,
    /// The water's motion the law assumes (default `estimate`; `none`: the published law).
    pub current: CurrentModel,
    /// Time constant of the current estimate's low-pass (s).
    pub current_time: f64,
    /// Heading loop natural frequency (rad/s) and damping ratio.
    pub heading_omega_n: f64,
    /// Damping ratio of the heading loop.
    pub heading_zeta: f64,
    /// Cap on ω_n τ_i, the heading loop's natural frequency times vehicle i's described thrust
    /// lag (dimensionless; 0.7: the lag's phase at ω_n stays below 35°); 0: none (the
    /// published law).
    pub lag_bandwidth: f64,
    /// Cable-angle convergence rate (1/s) and the clip on the vehicle–cable angle (rad).
    pub k_phi: f64,
    /// Clip on the vehicle–cable angle ε_i (rad).
    pub eps_max: f64,
    /// How far the formation turns into the reference's turns ([`formation_turn`]; 0: fixed,
    /// the published law).
    ///
    /// [`formation_turn`]: super::formation_turn
    pub formation_turn: f64,
    /// Below this attach-point speed along the cable (m/s) the cable law holds the vehicle
    /// parallel to the load.
    pub v_min: f64,
    /// Nominal cable angles φ_i* in the load frame (rad); symmetric defaults when omitted.
    pub cable_angles: Option<Vec<f64>>,
    /// Tension box of the allocation (N).
    pub t_min: f64,
    /// Upper bound of the allocation's tension box (N).
    pub t_max: f64,
    /// The gap (m) each vehicle's hull keeps from the others' as it turns to its heading
    /// ([`super::clearance`]); 0: no check (the published law).
    ///
    /// [`super::clearance`]: crate::control::clearance
    pub clearance: f64,
    /// The gap (m) the formation plans between neighbouring hulls in the reference's turns: the
    /// fan's angles widen where the hulls, yawed as the turn needs, would come closer
    /// ([`Geometric::fan_scale`]); 0: the nominal spacing always (the published law).
    pub slot_margin: f64,
    /// Slack (fraction of the cable length, from the measured poses) above which a vehicle in
    /// the cable law's blind spot (`v_min`) is swung across its cable by its surge instead of
    /// the taut-cable surge plan; 0: never (the published law).
    pub slack_swing: f64,
    /// Largest surge speed of that swing (m/s).
    pub swing_speed: f64,
    /// Act on each measurement predicted to the tick from its stamp (sensing latency, a held
    /// sample across a dropout or a slower sensor: [`BodyMeasurement::predicted`]); false:
    /// act on the samples as they are (the published law).
    ///
    /// [`BodyMeasurement::predicted`]: crate::control::BodyMeasurement::predicted
    pub predict: bool,
    /// Feed forward the drag the water puts on each cable that lies in it (a chain: its plant
    /// description's line drag, [`LineLoad`]): on the load besides the tensions, on each vehicle
    /// besides its cable's pull (default true; false: the cables are dry, the published law).
    ///
    /// [`LineLoad`]: crate::control::line::LineLoad
    pub line_drag: bool,
    /// Natural frequency (rad/s) of the loop that holds a line in the water at the chord its
    /// planned tension gives it (`line_drag` only; critically damped; 0: none).
    pub chord_omega_n: f64,
    /// The chord loop's natural frequency is at most this fraction of the line's first
    /// transverse mode at its planned tension, (π/L)·sqrt(T/μ′) (μ′ its mass per metre with
    /// the water it carries; `line_drag` only; 0: no cap, the loop at `chord_omega_n`). A loop
    /// through the vehicle's surge faster than the line itself can straighten chases the
    /// line's lag: the 50 g/m, 5 mm line (a 2.2 rad/s mode at 3 mN) was lost at 2 rad/s.
    pub chord_mode_fraction: f64,
    /// A vehicle whose cable is hitched off its centre (|h_i| > 0) and lies in the water runs
    /// its heading loop at most at this fraction of the line's first transverse mode at its
    /// planned tension (`line_drag` only; 0: no cap). Its yaw swings the hitch across the line
    /// and the line's end pulls the hitch back: a heading loop near the line's mode rings with
    /// it (a 5.3 g/m, 2.8 mm, 0.34 m line at 3.5 mN has its mode at 5.1 rad/s; at the default
    /// 4 rad/s the two boats at the sterns held 1.7 mm for 7 s, then lost the load, 0.58 m).
    pub heading_mode_fraction: f64,
    /// That cap lowers the heading loop to no less than this fraction of its own natural
    /// frequency (dimensionless, in [0, 1]): on a line whose mode is slow against the tow's own
    /// time scale (a 2 kg/m, 10 m line on harbour_tow: 0.79 rad/s) a heading loop at half
    /// the mode cannot steer the formation (69.6 mm settled → 44 m lost).
    pub heading_mode_floor: f64,
    /// Largest bow (rad: the angle |R|/T at which a line in the water leaves its chord at its
    /// ends) the chord loop's target allows for (`line_drag` only). Not a floor on the planned
    /// tension: per-cable floors of |R|/φ (φ = 0.5–3 rad) lost paper_tank_chain (1 mm → 0.15–1.2 m).
    pub bow_max: f64,
    /// Retime the reference where the demand is out of what the cables and thrusters give
    /// (default true; false: follow it on time and saturate, the published law): the
    /// reference governor of `super::governor`.
    pub governor: bool,
    /// Time (s) over which the governor's rate may rise by 1 (and fall by 4).
    pub govern_time: f64,
    /// Time (s) over which the governor makes up a delay: the rate aims at 1 + delay/catch_time.
    pub catch_time: f64,
    /// Smallest rate of the governed reference (× the reference's own speed).
    pub speed_min: f64,
    /// Largest rate of the governed reference while it catches up (× the reference's own).
    pub speed_max: f64,
    /// Which values the user stated: the others are the tank's defaults, carried to the world
    /// at reset (`Carried::carried`, `crate::control::scale`). Not a table key: a world file's table states what it
    /// sets; a `Params` built in code states everything.
    #[serde(skip)]
    pub stated: Stated,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            k1: 1.0,
            k2: 40.0,
            k3: 8.0,
            lambda1: 1.0,
            lambda2: 1.0,
            k4: 3.0,
            k5: 3.0,
            heading_law: HeadingLaw::CableAngle,
            hitch: Hitch::Model,
            drag: DragModel::Full,
            tension_gain: 0.5,
            line_tension_gain: 1.0,
            tension_aware: true,
            turn_max: 0.1,
            current: CurrentModel::Estimate,
            current_time: 1.0,
            heading_omega_n: 4.0,
            heading_zeta: 1.0,
            lag_bandwidth: 0.7,
            k_phi: 0.3,
            eps_max: 70f64.to_radians(),
            formation_turn: 0.7,
            v_min: 0.02,
            cable_angles: None,
            t_min: 2e-4,
            t_max: 0.05,
            clearance: 0.01,
            slot_margin: 0.02,
            slack_swing: 0.02,
            swing_speed: 0.25,
            predict: true,
            line_drag: true,
            chord_omega_n: 2.0,
            chord_mode_fraction: 0.5,
            heading_mode_fraction: 0.5,
            heading_mode_floor: 0.5,
            bow_max: 0.6,
            governor: true,
            govern_time: 1.0,
            catch_time: 4.0,
            speed_min: 0.2,
            speed_max: 1.5,
            stated: Stated::All,
        }
    }
}

carried!(Params {
    k1: Rate,
    k2: PerLength2,
    k3: PerLength,
    lambda1: Rate2,
    lambda2: InnerRate2,
    k4: Rate,
    k5: InnerRate,
    turn_max: Rate,
    current_time: Time,
    heading_omega_n: YawRate,
    k_phi: Rate,
    v_min: Speed,
    t_min: Force,
    t_max: Force,
    clearance: Hull,
    slot_margin: Hull,
    swing_speed: Speed,
    chord_omega_n: Rate,
    govern_time: Time,
    catch_time: Time,
});

impl Params {
    /// The published law, as corrected in docs/model.md: the cable at the no-sway point,
    /// linear drag, pure feedforward, the demand planned even when infeasible.
    pub fn paper() -> Self {
        Params {
            hitch: Hitch::Paper,
            drag: DragModel::Linear,
            tension_gain: 0.0,
            line_tension_gain: 0.0,
            tension_aware: false,
            current: CurrentModel::None,
            turn_max: 0.0,
            formation_turn: 0.0,
            clearance: 0.0,
            lag_bandwidth: 0.0,
            slot_margin: 0.0,
            slack_swing: 0.0,
            predict: false,
            line_drag: false,
            governor: false,
            ..Params::default()
        }
    }
}

/// Reads `geometric_paper`'s table: the published law's values ([`Params::paper`]) where the
/// table is silent.
pub fn paper_params(t: &toml::Table) -> Result<Params, crate::control::ParamError> {
    use toml::Value;
    let mut t = t.clone();
    let published = [
        ("hitch", Value::String("paper".into())),
        ("drag", Value::String("linear".into())),
        ("tension_gain", Value::Float(0.0)),
        ("line_tension_gain", Value::Float(0.0)),
        ("tension_aware", Value::Boolean(false)),
        ("current", Value::String("none".into())),
        ("turn_max", Value::Float(0.0)),
        ("formation_turn", Value::Float(0.0)),
        ("clearance", Value::Float(0.0)),
        ("lag_bandwidth", Value::Float(0.0)),
        ("slot_margin", Value::Float(0.0)),
        ("slack_swing", Value::Float(0.0)),
        ("predict", Value::Boolean(false)),
        ("line_drag", Value::Boolean(false)),
        ("governor", Value::Boolean(false)),
    ];
    for (k, v) in published {
        t.entry(k).or_insert(v);
    }
    crate::control::params(&t)
}

impl Geometric {
    /// The controller with parameters `p`; refuses gains and limits that are out of range (not
    /// finite, not > 0, or negative where 0 means off).
    pub fn new(p: Params) -> Result<Self, crate::control::ParamError> {
        Geometric::check(&p)?;
        let consistent = p.tension_aware;
        Ok(Geometric {
            given: p.clone(),
            p,
            model: None,
            attach: Vec::new(),
            phi_star: Vec::new(),
            held: HeldMeasurements::default(),
            meas: Vec::new(),
            q: DVector::zeros(0),
            nu: DVector::zeros(0),
            rho: Vec::new(),
            terms: Vec::new(),
            tensions: Vec::new(),
            names: Vec::new(),
            active: Vec::new(),
            consistent,
            reference_offset: (Vector2::zeros(), 0.0),
            rho_active: Vec::new(),
            t_active: Vec::new(),
            measured: Vec::new(),
            observer: None,
            hulls: Vec::new(),
            hitch_x: Vec::new(),
            placed: Vec::new(),
            near: Vec::new(),
            omega_n: Vec::new(),
            fan_order: Vec::new(),
            fan_mid: 0.0,
            cable_len: Vec::new(),
            lines: Vec::new(),
            line_attach: Vec::new(),
            line_loads: Vec::new(),
            chord_rate: Vec::new(),
            governor: Governor::default(),
            spec: None,
            thrusters: Vec::new(),
        })
    }

    /// Refuses values out of range (at construction, and at reset once the defaults are
    /// carried to the world).
    pub(super) fn check(p: &Params) -> Result<(), crate::control::ParamError> {
        check_positive(&[
            ("k1", p.k1),
            ("k2", p.k2),
            ("k3", p.k3),
            ("lambda1", p.lambda1),
            ("lambda2", p.lambda2),
            ("k4", p.k4),
            ("k5", p.k5),
            ("heading_omega_n", p.heading_omega_n),
            ("heading_zeta", p.heading_zeta),
            ("eps_max", p.eps_max),
            ("v_min", p.v_min),
            ("t_max", p.t_max),
            ("current_time", p.current_time),
            ("swing_speed", p.swing_speed),
            ("bow_max", p.bow_max),
            ("govern_time", p.govern_time),
            ("catch_time", p.catch_time),
        ])?;
        if !p.speed_max.is_finite() || p.speed_max < 1.0 {
            return Err(format!("speed_max must be ≥ 1 (got {})", p.speed_max).into());
        }
        if !p.speed_min.is_finite() || !(0.0..=1.0).contains(&p.speed_min) {
            return Err(format!("speed_min must be in [0, 1] (got {})", p.speed_min).into());
        }
        if !p.formation_turn.is_finite() || !(0.0..=1.0).contains(&p.formation_turn) {
            return Err(format!(
                "formation_turn must be in [0, 1] (got {})",
                p.formation_turn
            )
            .into());
        }
        check_non_negative(&[
            ("turn_max", p.turn_max),
            ("tension_gain", p.tension_gain),
            ("line_tension_gain", p.line_tension_gain),
            ("k_phi", p.k_phi),
            ("clearance", p.clearance),
            ("lag_bandwidth", p.lag_bandwidth),
            ("slot_margin", p.slot_margin),
            ("chord_omega_n", p.chord_omega_n),
            ("chord_mode_fraction", p.chord_mode_fraction),
            ("heading_mode_fraction", p.heading_mode_fraction),
        ])?;
        if !p.heading_mode_floor.is_finite() || !(0.0..=1.0).contains(&p.heading_mode_floor) {
            return Err(format!(
                "heading_mode_floor must be in [0, 1] (got {})",
                p.heading_mode_floor
            )
            .into());
        }
        if !p.slack_swing.is_finite() || !(0.0..1.0).contains(&p.slack_swing) {
            return Err(format!("slack_swing must be in [0, 1) (got {})", p.slack_swing).into());
        }
        if !p.t_min.is_finite() || p.t_min < 0.0 || p.t_min > p.t_max {
            return Err(format!(
                "t_min must be in [0, t_max = {}] (got {})",
                p.t_max, p.t_min
            )
            .into());
        }
        if p.eps_max >= std::f64::consts::FRAC_PI_2 {
            return Err(format!("eps_max must be < π/2 (got {})", p.eps_max).into());
        }
        if let Some(a) = &p.cable_angles {
            if a.iter().any(|x| !x.is_finite()) {
                return Err("cable_angles must be finite".into());
            }
        }
        Ok(())
    }
}
