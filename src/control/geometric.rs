//! `geometric`: the reference paper's differential-geometric towing controller, done right
//! (Hajieghrary, Kularatne & Hsieh; corrected model in docs/model.md).
//!
//! 1. Load tracking by backstepping on the load's surge acceleration a = v̇ and yaw acceleration
//!    α = ω̇ (model notes §4.2), with the Lyapunov function
//!    V = ½(e1² + e2²) + (1 − cos e3)/k2 + z1²/(2λ1) + z2²/(2k2λ2), non-increasing in closed loop.
//! 2. The inverse problem (§3.4): the net cable force the load needs,
//!    F_c = (M a + c_v v) u + ((J α + c_ω ω)/d) n, distributed over the cables
//!    (`allocation`), then each vehicle's surge force from the constrained dynamics,
//!    f_i = m_i(β_i a + γ_i α + η_i ω̇_i + κ_i) + c_{v,i} v_i + T_i b_i/l_i.
//! 3. Vehicle torque by a linear heading controller towards either the paper's heading (parallel
//!    to the reference tangent) or the cable-angle law that holds the formation (§4.3), plus the
//!    planned tension's moment about the hull centre, T_i h_i e_i/l_i.
//!
//! Beyond the paper (each a parameter; `Params::paper()` / the registered `geometric_paper` is
//! the published law, as corrected; docs/controllers.md, "The extended law"): `hitch = "model"`
//! puts the cable at the plant description's hitch h_i on the vehicle's axis (docs/model.md,
//! "The hitch"; the paper's h = 0), `drag = "full"` feeds forward the described quadratic surge
//! and yaw drag too, `tension_gain` closes a loop on the measured tension of taut cables around
//! the feedforward surge force, `tension_aware` plans an infeasible demand for the load
//! accelerations the allocated tensions give, `turn_max` bounds the backstepping's yaw-rate
//! correction, `formation_turn` turns the formation into the reference's turns, `clearance`
//! turns each vehicle only as far as keeps its hull clear of the others' (`super::clearance`),
//! `slot_margin` widens the fan where a turn would bring the hulls together, `slack_swing`
//! carries a vehicle the cable law cannot steer across its cable by its surge while that cable
//! is measured slack (the taut-cable surge plan does not hold there), and
//! `current = "estimate"` runs the law in the frame of the estimated water
//! (`super::current`).
//!
//! Guards report instead of producing huge numbers: `flag_b_small` (|b_i|/l_i < 0.3: a vehicle
//! nearly perpendicular to its cable), `flag_b_singular` (< 0.1: its thrust no longer acts on the
//! cable; the inverse-dynamics terms are dropped for it), `flag_infeasible` (no tensions in
//! [T_min, T_max] give F_c: soft allocation), `flag_no_yaw_authority` (|d| < 1 mm),
//! `flag_cable_slow` (the cable-angle law could not steer a vehicle by its cable and held it
//! parallel to the load), `flag_slack_swing` (such a vehicle, its cable slack, was swung).

use nalgebra::{DVector, Vector2};
use serde::Deserialize;

use super::allocation::{distribute, AllocStatus};
use super::clearance::{within_reach, Placed, Turning};
use super::current::CurrentObserver;
use super::tow_model;
use super::HeldMeasurements;
use super::{
    after_reset, check_non_negative, check_positive, formation_angles, wrap_angle, BodyMeasurement,
    Command, ControlError, Controller, Diagnostics, HullOutline, Observation, PlantInfo,
    ReferenceSample,
};
use crate::geometry::{n, u, CableTerms, TowModel, VehicleModel};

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
    /// A uniform current, estimated online ([`CurrentObserver`]); the law runs in the frame
    /// moving with the estimated water.
    Estimate,
}

/// Parameters of `geometric` (`[controller.params.geometric]`); gains from the notes §4.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    pub lambda1: f64,
    pub lambda2: f64,
    pub k4: f64,
    pub k5: f64,
    pub heading_law: HeadingLaw,
    /// Where the law puts the cables on the vehicles (default `model`; `paper`: the published law).
    pub hitch: Hitch,
    /// The drag the feedforward uses (default `full`; `linear`: the published law).
    pub drag: DragModel,
    /// Gain k_T of the loop on the measured tension: the surge force gains
    /// k_T (T_i^plan − T_i^meas) l_i/|b_i| (dimensionless; 0: pure feedforward, the published law).
    pub tension_gain: f64,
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
    pub heading_zeta: f64,
    /// Cap on ω_n τ_i, the heading loop's natural frequency times vehicle i's described thrust
    /// lag (dimensionless; 0.7: the lag's phase at ω_n stays below 35°); 0: none (the
    /// published law).
    pub lag_bandwidth: f64,
    /// Cable-angle convergence rate (1/s) and the clip on the vehicle–cable angle (rad).
    pub k_phi: f64,
    pub eps_max: f64,
    /// How far the formation turns into the reference's turns ([`formation_turn`]; 0: fixed,
    /// the published law).
    pub formation_turn: f64,
    /// Below this attach-point speed along the cable (m/s) the cable law holds the vehicle
    /// parallel to the load.
    pub v_min: f64,
    /// Nominal cable angles φ_i* in the load frame (rad); symmetric defaults when omitted.
    pub cable_angles: Option<Vec<f64>>,
    /// Tension box of the allocation (N).
    pub t_min: f64,
    pub t_max: f64,
    /// The gap (m) each vehicle's hull keeps from the others' as it turns to its heading
    /// ([`super::clearance`]); 0: no check (the published law).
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
        }
    }
}

impl Params {
    /// The published law, as corrected in docs/model.md: the cable at the no-sway point,
    /// linear drag, pure feedforward, the demand planned even when infeasible.
    pub fn paper() -> Self {
        Params {
            hitch: Hitch::Paper,
            drag: DragModel::Linear,
            tension_gain: 0.0,
            tension_aware: false,
            current: CurrentModel::None,
            turn_max: 0.0,
            formation_turn: 0.0,
            clearance: 0.0,
            lag_bandwidth: 0.0,
            slot_margin: 0.0,
            slack_swing: 0.0,
            ..Params::default()
        }
    }
}

/// Reads `geometric_paper`'s table: the published law's values ([`Params::paper`]) where the
/// table is silent.
pub fn paper_params(t: &toml::Table) -> Result<Params, String> {
    use toml::Value;
    let mut t = t.clone();
    let published = [
        ("hitch", Value::String("paper".into())),
        ("drag", Value::String("linear".into())),
        ("tension_gain", Value::Float(0.0)),
        ("tension_aware", Value::Boolean(false)),
        ("current", Value::String("none".into())),
        ("turn_max", Value::Float(0.0)),
        ("formation_turn", Value::Float(0.0)),
        ("clearance", Value::Float(0.0)),
        ("lag_bandwidth", Value::Float(0.0)),
        ("slot_margin", Value::Float(0.0)),
        ("slack_swing", Value::Float(0.0)),
    ];
    for (k, v) in published {
        t.entry(k).or_insert(v);
    }
    super::params(&t)
}

/// Cable-angle regulation (model notes §4.3): the vehicle heading that makes its cable angle φ_i
/// (in the load frame) converge to φ_i* at rate `k_phi`, given the load's surge `v`, yaw rate `w`
/// and tow offset `d`, from ψ̇_i = [(v_a·ρ_i) tan ε_i − v_a·n(ψ_i)]/l_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableAngleLaw {
    pub k_phi: f64,
    pub eps_max: f64,
    pub v_min: f64,
}

/// What [`CableAngleLaw::heading`] asks of one vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableHeading {
    /// Desired heading θ_i^d (rad).
    pub heading: f64,
    /// The cable's desired rate ψ̇_i^d (rad/s), fed forward as the heading's rate.
    pub rate: f64,
    /// The attach point moved along the cable slower than `v_min`, so that the cable could not
    /// steer the vehicle and the heading is the load's (the law's blind spot: a vehicle swung
    /// out past acos(v_min/v) stays there).
    pub slow: bool,
    /// The vehicle's speed across its cable (m/s, along the cable's left normal) at which the
    /// cable angle would follow the law: l ψ̇_i^d + v_a·n(ψ_i), v_a the attach point's velocity.
    pub cross: f64,
}

impl CableAngleLaw {
    /// The heading law for the cable vector `r` (attach point → vehicle), towards the nominal
    /// angle φ_i* moving at φ̇_i* (0 for a fixed formation).
    pub fn heading(
        &self,
        r: Vector2<f64>,
        th: f64,
        v: f64,
        w: f64,
        d: f64,
        (phi_star, phi_star_rate): (f64, f64),
    ) -> CableHeading {
        let len = r.norm();
        let psi = r.y.atan2(r.x);
        let phi = wrap_angle(psi - th);
        let psid_d = w + phi_star_rate - self.k_phi * wrap_angle(phi - phi_star);
        let along = v * phi.cos() + d * w * phi.sin();
        let slow = along < self.v_min;
        let cross = len * psid_d - v * phi.sin() + d * w * phi.cos();
        let eps = if slow {
            -phi // too slow to steer by the cable: stay parallel to the load
        } else {
            (cross / along).atan().clamp(-self.eps_max, self.eps_max)
        };
        CableHeading {
            heading: psi + eps,
            rate: psid_d,
            slow,
            cross,
        }
    }
}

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

/// The linear heading controller (notes §4.3): τ = J[θ̈_d − k_d(ω − θ̇_d) − k_p wrap(θ − θ_d)] + c_ω ω
/// with k_p = ω_n², k_d = 2ζω_n.
pub fn heading_torque(
    inertia: f64,
    drag_w: f64,
    omega_n: f64,
    zeta: f64,
    m: &BodyMeasurement,
    (th_d, thd_d, thdd_d): (f64, f64, f64),
) -> f64 {
    let (kp, kd) = (omega_n * omega_n, 2.0 * zeta * omega_n);
    inertia * (thdd_d - kd * (m.yaw_rate - thd_d) - kp * wrap_angle(m.heading - th_d))
        + drag_w * m.yaw_rate
}

/// The largest nominal cable angle (rad) [`Geometric::fan_scale`] widens the fan to, and the
/// margin over the cable law's blind spot it keeps: the outer angle stays below
/// acos(`FAN_REACH`·v_min/v), where the outer vehicle's tow point still moves along its cable
/// at 1.5 v_min (the law cannot steer a vehicle past acos(v_min/v): 73° at 7 cm/s, 62° at the
/// lemniscate's 4.2 cm/s turn, where a fan widened to 60° stranded its outer vehicles).
const FAN_MAX: f64 = 60.0 * std::f64::consts::PI / 180.0;
const FAN_REACH: f64 = 1.5;

/// The angular step of the clearance check's sweep (rad).
const CLEARANCE_STEP: f64 = 0.035;

/// Guard thresholds on |b_i|/l_i (notes §3.4).
const B_SMALL: f64 = 0.3;
const B_SINGULAR: f64 = 0.1;

/// The slack swing (`slack_swing`) acts only on a vehicle whose axis is more than 30° off its
/// cable (|sin| > 0.5), where its surge moves it across the cable; its surge-speed loop's
/// bandwidth (1/s; 2, 4 and 8 gave the same standard suite).
const SWING_ACROSS: f64 = 0.5;
const SWING_GAIN: f64 = 4.0;

pub struct Geometric {
    p: Params,
    model: Option<TowModel>,
    attach: Vec<Vector2<f64>>,
    phi_star: Vec<f64>,
    held: HeldMeasurements,
    meas: Vec<BodyMeasurement>,
    q: DVector<f64>,
    nu: DVector<f64>,
    rho: Vec<Vector2<f64>>,
    terms: Vec<CableTerms>,
    tensions: Vec<f64>,
    names: Vec<String>,
    /// Cables the allocation may use (all, for the plain controller): `geometric_recovery`
    /// takes slack cables out while their vehicles re-tension them.
    pub(crate) active: Vec<bool>,
    /// When the demand is infeasible, compute the vehicles' forces from the load accelerations
    /// the allocated tensions actually produce (tension-aware), not from the unreachable demand.
    pub(crate) consistent: bool,
    /// Subtracted from the reference's position (m) and heading (rad): `geometric_recovery`
    /// hands back from a slack episode with the error it left, fading it out.
    pub(crate) reference_offset: (Vector2<f64>, f64),
    rho_active: Vec<Vector2<f64>>,
    t_active: Vec<f64>,
    /// The cables' measured tensions of this tick (empty when the law is evaluated directly).
    measured: Vec<f64>,
    /// The current estimate, with `current = "estimate"` (set at reset).
    observer: Option<CurrentObserver>,
    /// Each vehicle's hull, its hitch on its axis (m), and where the hulls were measured.
    hulls: Vec<HullOutline>,
    hitch_x: Vec<f64>,
    placed: Vec<Placed>,
    near: Vec<Placed>,
    /// Each vehicle's heading-loop natural frequency (rad/s), capped by its thrusters' lag.
    omega_n: Vec<f64>,
    /// The vehicles by nominal cable angle, the fan's middle angle (rad, midway between its
    /// edges), and each one's cable length (m): the neighbours, the centre and the radii for
    /// [`Geometric::fan_scale`].
    fan_order: Vec<usize>,
    fan_mid: f64,
    cable_len: Vec<f64>,
}

/// What one evaluation of the law produced (also logged as diagnostics).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LawReport {
    pub e1: f64,
    pub e2: f64,
    pub e3: f64,
    pub lyapunov: f64,
    pub a: f64,
    pub alpha: f64,
    pub infeasible: bool,
    pub b_small: bool,
    pub b_singular: bool,
    pub no_yaw_authority: bool,
    /// A vehicle's heading was held short of its law's to keep its hull clear.
    pub clearance: bool,
    /// A vehicle's attach point moved along its cable slower than `v_min`: the cable-angle law
    /// held it parallel to the load instead of steering its cable angle.
    pub cable_slow: bool,
    /// A vehicle in the blind spot with its cable slack was swung across it by its surge
    /// (`slack_swing`).
    pub slack_swing: bool,
}

impl LawReport {
    /// A tick without measurements: no errors to report (zeros: diagnostics are finite), no
    /// guard tripped. Every diagnostic is still set, since the log's columns are the names of
    /// the first tick.
    pub const IDLE: LawReport = LawReport {
        e1: 0.0,
        e2: 0.0,
        e3: 0.0,
        lyapunov: 0.0,
        a: 0.0,
        alpha: 0.0,
        infeasible: false,
        b_small: false,
        b_singular: false,
        no_yaw_authority: false,
        clearance: false,
        cable_slow: false,
        slack_swing: false,
    };
}

impl Geometric {
    pub fn new(p: Params) -> Result<Self, String> {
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
        ])?;
        if !p.formation_turn.is_finite() || !(0.0..=1.0).contains(&p.formation_turn) {
            return Err(format!(
                "formation_turn must be in [0, 1] (got {})",
                p.formation_turn
            ));
        }
        check_non_negative(&[
            ("turn_max", p.turn_max),
            ("tension_gain", p.tension_gain),
            ("k_phi", p.k_phi),
            ("clearance", p.clearance),
            ("lag_bandwidth", p.lag_bandwidth),
            ("slot_margin", p.slot_margin),
        ])?;
        if !p.slack_swing.is_finite() || !(0.0..1.0).contains(&p.slack_swing) {
            return Err(format!(
                "slack_swing must be in [0, 1) (got {})",
                p.slack_swing
            ));
        }
        if !p.t_min.is_finite() || p.t_min < 0.0 || p.t_min > p.t_max {
            return Err(format!(
                "t_min must be in [0, t_max = {}] (got {})",
                p.t_max, p.t_min
            ));
        }
        if p.eps_max >= std::f64::consts::FRAC_PI_2 {
            return Err(format!("eps_max must be < π/2 (got {})", p.eps_max));
        }
        if let Some(a) = &p.cable_angles {
            if a.iter().any(|x| !x.is_finite()) {
                return Err("cable_angles must be finite".into());
            }
        }
        let consistent = p.tension_aware;
        Ok(Geometric {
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
        })
    }

    /// The model the controller believes (for tests).
    pub fn model(&self) -> Option<&TowModel> {
        self.model.as_ref()
    }

    /// Evaluates the law on one (load, vehicles) state: writes each vehicle's (f_i, τ_i) into
    /// `out` and returns the report. Vehicle measurements are of hull centres.
    pub fn law(
        &mut self,
        load: &BodyMeasurement,
        vehicles: &[BodyMeasurement],
        r: &ReferenceSample,
        out: &mut [super::Wrench],
    ) -> Result<LawReport, ControlError> {
        let model = after_reset(&self.model)?;
        let p = &self.p;
        let nv = model.n();
        // state in the model's chart
        let th = load.heading;
        let (uu, nn) = (u(th), n(th));
        let v = load.velocity.dot(&uu);
        let w = load.yaw_rate;
        self.q[0] = load.position.x;
        self.q[1] = load.position.y;
        self.q[2] = th;
        self.nu[0] = v;
        self.nu[1] = w;
        for (i, m) in vehicles.iter().enumerate() {
            let (s, c) = m.heading.sin_cos();
            let a = self.attach[i];
            self.q[3 + 3 * i] = m.position.x + c * a.x - s * a.y;
            self.q[4 + 3 * i] = m.position.y + s * a.x + c * a.y;
            self.q[5 + 3 * i] = m.heading;
            self.nu[2 + i] = m.yaw_rate;
        }

        // 1. backstepping (notes §4.2)
        let d = r.position - self.reference_offset.0 - load.position;
        let e3 = wrap_angle(r.heading - self.reference_offset.1 - th);
        let e1 = th.cos() * d.x + th.sin() * d.y;
        let e2 = -th.sin() * d.x + th.cos() * d.y;
        let (se, ce) = e3.sin_cos();
        let (vr, wr) = (r.speed, r.turn_rate);
        let e1d = w * e2 - v + vr * ce;
        let e2d = -w * e1 + vr * se;
        let e3d = wr - w;
        let vc = vr * ce + p.k1 * e1;
        let uw = p.k2 * vr * e2 + p.k3 * vr * se;
        let uwd =
            p.k2 * (r.speed_rate * e2 + vr * e2d) + p.k3 * (r.speed_rate * se + vr * ce * e3d);
        // the yaw-rate correction, smoothly bounded by turn_max: a formation on cables as long
        // as the paper tank's cannot follow the load through the turn the unbounded law asks
        // of it from a 15° start (docs/controllers.md)
        let (wc, wcd) = if p.turn_max > 0.0 {
            let sat = (uw / p.turn_max).tanh();
            (
                wr + p.turn_max * sat,
                r.turn_accel + (1.0 - sat * sat) * uwd,
            )
        } else {
            (wr + uw, r.turn_accel + uwd)
        };
        let vcd = r.speed_rate * ce - vr * se * e3d + p.k1 * e1d;
        let (z1, z2) = (v - vc, w - wc);
        let a = vcd + p.lambda1 * e1 - p.k4 * z1;
        let alpha = wcd + p.lambda2 * se - p.k5 * z2;
        let lyapunov = 0.5 * (e1 * e1 + e2 * e2)
            + (1.0 - ce) / p.k2
            + z1 * z1 / (2.0 * p.lambda1)
            + z2 * z2 / (2.0 * p.k2 * p.lambda2);

        // 2. inverse problem (notes §3.4)
        let dd = model.tow_offset;
        let no_yaw_authority = dd.abs() < 1e-3;
        let fu = model.load_mass * a + model.load_surge_drag(v);
        let fn_ = if no_yaw_authority {
            0.0
        } else {
            (model.load_inertia * alpha + model.load_yaw_drag(w)) / dd
        };
        let fc = fu * uu + fn_ * nn;
        let (mut b_small, mut b_singular) = (false, false);
        let mut clear_clipped = false;
        let fan = self.fan_scale(r, dd);
        let mut cable_slow = false;
        let mut slack_swung = false;
        for i in 0..nv {
            let t = model.cable_terms(&self.q, &self.nu, i);
            self.rho[i] = t.r / t.len;
            self.terms[i] = t;
        }
        let status = if self.active.iter().all(|a| *a) {
            distribute(&self.rho, fc, p.t_min, p.t_max, &mut self.tensions)
        } else {
            // capacity reserved at reset: no allocation here
            self.rho_active.clear();
            self.t_active.clear();
            for (r, on) in self.rho.iter().zip(&self.active) {
                if *on {
                    self.rho_active.push(*r);
                    self.t_active.push(0.0);
                }
            }
            let st = distribute(&self.rho_active, fc, p.t_min, p.t_max, &mut self.t_active);
            let mut k = 0;
            for (t, on) in self.tensions.iter_mut().zip(&self.active) {
                *t = if *on {
                    k += 1;
                    self.t_active[k - 1]
                } else {
                    0.0
                };
            }
            st
        };
        // tension-aware: an unreachable demand would have the vehicles brake (or push) for a load
        // acceleration the cables cannot give; plan for the one the allocated tensions give
        let (a, alpha) = if self.consistent && status == AllocStatus::Soft {
            let mut fa = Vector2::zeros();
            for (t, r) in self.tensions.iter().zip(&self.rho) {
                fa += *t * r;
            }
            let a_got = (fa.dot(&uu) - model.load_surge_drag(v)) / model.load_mass;
            let alpha_got = if no_yaw_authority {
                alpha
            } else {
                (fa.dot(&nn) * dd - model.load_yaw_drag(w)) / model.load_inertia
            };
            (a_got, alpha_got)
        } else {
            (a, alpha)
        };
        if p.clearance > 0.0 {
            for (j, m) in vehicles.iter().enumerate() {
                self.placed[j] = Placed::new(&self.hulls[j], m.position, m.heading);
            }
        }
        for i in 0..nv {
            let veh: &VehicleModel = &model.vehicles[i];
            let t = self.terms[i];
            let ratio = t.b / t.len;
            b_small |= ratio.abs() < B_SMALL;
            let mut swing = None;
            // 3. heading law (notes §4.3)
            let (th_d, thd_d, thdd_d) = match p.heading_law {
                HeadingLaw::Paper => (r.heading, r.turn_rate, r.turn_accel),
                HeadingLaw::CableAngle => {
                    let law = CableAngleLaw {
                        k_phi: p.k_phi,
                        eps_max: p.eps_max,
                        v_min: p.v_min,
                    };
                    let (delta, delta_d) = formation_turn(p.formation_turn, t.len, r);
                    let phi_i = self.slot(i, fan) + delta;
                    let h = law.heading(t.r, th, v, w, dd, (phi_i, delta_d));
                    cable_slow |= h.slow;
                    // in the blind spot with the cable measurably slack, the taut-cable surge
                    // plan does not hold (the vehicle is free) and the heading cannot steer the
                    // cable: the surge carries the vehicle across its cable at the law's rate
                    let slack = self.cable_len[i] - t.len;
                    // sin(θ_i − ψ_i) = −e_i/l_i (e_i = r_i·n_i)
                    let across = -t.e / t.len;
                    if h.slow
                        && p.slack_swing > 0.0
                        && slack > p.slack_swing * self.cable_len[i]
                        && across.abs() > SWING_ACROSS
                    {
                        swing = Some((h.cross / across).clamp(-p.swing_speed, p.swing_speed));
                    }
                    (h.heading, h.rate, 0.0)
                }
            };
            // a vehicle yawed across its cable sweeps its hull into its neighbour's: turn only
            // as far as stays clear, the formation's rotation the rate fed forward there
            let (th_d, thd_d) = if p.clearance > 0.0 && nv > 1 {
                let m = &vehicles[i];
                let hitch = m.position + self.hitch_x[i] * u(m.heading);
                self.near.clear(); // capacity reserved at reset
                for (j, o) in self.placed.iter().enumerate() {
                    if j != i
                        && within_reach(&self.hulls[i], hitch, self.hitch_x[i], o, p.clearance)
                    {
                        self.near.push(*o);
                    }
                }
                let turning = Turning {
                    outline: self.hulls[i],
                    hitch,
                    hitch_offset: self.hitch_x[i],
                    others: &self.near,
                    margin: p.clearance,
                };
                match turning.heading(m.heading, th_d, CLEARANCE_STEP) {
                    (h, true) => {
                        clear_clipped = true;
                        (h, w)
                    }
                    (_, false) => (th_d, thd_d),
                }
            } else {
                (th_d, thd_d)
            };
            let wi = vehicles[i].yaw_rate;
            let torque = heading_torque(
                veh.inertia,
                veh.drag_w + veh.drag_ww * wi.abs(),
                self.omega_n[i],
                p.heading_zeta,
                &vehicles[i],
                (th_d, thd_d, thdd_d),
            );
            // the yaw acceleration the heading loop asks for; with a hitch the vehicle's surge
            // depends on it (η_i ω̇_i) and the planned tension's moment −T_i h_i e_i/l_i acts on
            // the yaw, fed forward (both vanish at h = 0: the paper's law)
            let wdot = (torque - veh.yaw_drag(wi)) / veh.inertia;
            let surge = vehicles[i].velocity.dot(&u(vehicles[i].heading));
            let force = if let Some(vd) = swing {
                slack_swung = true;
                veh.surge_drag(vd) + veh.mass * SWING_GAIN * (vd - surge) + self.tensions[i] * ratio
            } else if ratio.abs() < B_SINGULAR {
                b_singular = true;
                veh.surge_drag(surge)
            } else {
                veh.mass * (t.beta * a + t.gamma * alpha + t.eta * wdot + t.kappa)
                    + veh.surge_drag(t.v_i)
                    + self.tensions[i] * ratio
            };
            let fb = match self.measured.get(i) {
                Some(tm) if p.tension_gain > 0.0 && tm.is_finite() => {
                    p.tension_gain * (self.tensions[i] - tm) / ratio.abs().max(B_SINGULAR)
                }
                _ => 0.0,
            };
            let force = force + fb;
            let torque = torque + self.tensions[i] * veh.hitch * t.e / t.len;
            out[i] = super::Wrench { force, torque };
        }
        Ok(LawReport {
            e1,
            e2,
            e3,
            lyapunov,
            a,
            alpha,
            infeasible: status == AllocStatus::Soft,
            b_small,
            b_singular,
            no_yaw_authority,
            clearance: clear_clipped,
            cable_slow,
            slack_swing: slack_swung,
        })
    }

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
    fn slot(&self, i: usize, k: f64) -> f64 {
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

    /// Planned tensions of the last evaluation (N).
    pub fn planned_tensions(&self) -> &[f64] {
        &self.tensions
    }
}

impl Controller for Geometric {
    fn reset(&mut self, plant: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
        let nv = plant.vehicles.len();
        let tow = plant
            .vehicles
            .first()
            .map(|v| v.load_attach)
            .unwrap_or_else(Vector2::zeros);
        if tow.y != 0.0 {
            return Err(ControlError(
                "geometric needs the tow point on the load's axis (tow_point = [d, 0])".into(),
            ));
        }
        if self.p.hitch == Hitch::Model && plant.vehicles.iter().any(|v| v.vehicle_attach.y != 0.0)
        {
            return Err(ControlError(
                "geometric with hitch = \"model\" needs every hitch on its vehicle's axis \
                 (vehicle_attach = [h, 0]); hitch = \"paper\" takes any"
                    .into(),
            ));
        }
        if plant.vehicles.iter().any(|v| v.load_attach != tow) {
            return Err(ControlError(
                "geometric needs every cable at the one tow point of the paper's model".into(),
            ));
        }
        self.phi_star = formation_angles(&self.p.cable_angles, nv)?;
        let quad = match self.p.drag {
            DragModel::Full => 1.0,
            DragModel::Linear => 0.0,
        };
        self.model = Some(tow_model(plant, quad, self.p.hitch == Hitch::Model));
        // the offset from the measured hull centre to the model's vehicle point
        self.attach = plant
            .vehicles
            .iter()
            .map(|v| match self.p.hitch {
                Hitch::Model => Vector2::zeros(),
                Hitch::Paper => v.vehicle_attach,
            })
            .collect();
        self.q = DVector::zeros(3 + 3 * nv);
        self.nu = DVector::zeros(2 + nv);
        self.rho = vec![Vector2::zeros(); nv];
        self.terms = vec![CableTerms::default(); nv];
        self.tensions = vec![0.0; nv];
        self.active = vec![true; nv];
        self.rho_active = Vec::with_capacity(nv);
        self.t_active = Vec::with_capacity(nv);
        self.measured = Vec::with_capacity(nv);
        self.observer = match self.p.current {
            CurrentModel::Estimate => Some(CurrentObserver::new(plant, self.p.current_time)),
            CurrentModel::None => None,
        };
        self.hulls = plant.vehicles.iter().map(|v| v.hull).collect();
        self.hitch_x = plant.vehicles.iter().map(|v| v.vehicle_attach.x).collect();
        self.placed = vec![Placed::default(); nv];
        self.near = Vec::with_capacity(nv);
        // a heading loop faster than the thrusters can follow chases its own lag
        self.omega_n = plant
            .vehicles
            .iter()
            .map(|v| {
                let (c, lag) = (self.p.lag_bandwidth, v.thrusters.lag);
                if c > 0.0 && lag > 0.0 {
                    self.p.heading_omega_n.min(c / lag)
                } else {
                    self.p.heading_omega_n
                }
            })
            .collect();
        self.fan_order = (0..nv).collect();
        let phi = &self.phi_star;
        self.fan_order.sort_by(|&a, &b| phi[b].total_cmp(&phi[a]));
        self.fan_mid = match (self.fan_order.first(), self.fan_order.last()) {
            (Some(&hi), Some(&lo)) => 0.5 * (phi[hi] + phi[lo]),
            _ => 0.0,
        };
        self.cable_len = plant.vehicles.iter().map(|v| v.cable_length).collect();
        self.held = HeldMeasurements::new(nv);
        self.meas = vec![BodyMeasurement::default(); nv];
        self.names = (0..nv).map(|i| format!("T{i}_plan")).collect();
        Ok(())
    }

    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        diag: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        self.held.update(obs);
        self.measured.clear();
        if obs.cables.len() == self.tensions.len() {
            // a slack cable's zero says nothing the feedforward can correct: no loop on it
            self.measured.extend(
                obs.cables
                    .iter()
                    .map(|c| if c.taut { c.tension } else { f64::NAN }),
            );
        }
        let mut meas = std::mem::take(&mut self.meas);
        let rep = match self.held.complete(&mut meas) {
            Some(mut load) => match self.observer.as_mut() {
                // the law runs in the frame moving with the estimated water: velocities and
                // the reference's velocity through it (positions and errors are the same)
                Some(ob) => {
                    let c = ob.update(&load, &meas, &obs.cables);
                    load.velocity -= c;
                    for m in meas.iter_mut() {
                        m.velocity -= c;
                    }
                    let r = &obs.reference;
                    let rw = ReferenceSample::from_derivatives(
                        r.t,
                        r.position,
                        r.velocity - c,
                        r.acceleration,
                        r.jerk,
                    );
                    self.law(&load, &meas, &rw, &mut cmd.vehicles)
                }
                None => self.law(&load, &meas, &obs.reference, &mut cmd.vehicles),
            },
            None => {
                cmd.idle(); // nothing measured yet: hold still
                Ok(LawReport::IDLE)
            }
        };
        self.meas = meas;
        let rep = rep?;
        diag.set("lyapunov", rep.lyapunov);
        diag.set("e1", rep.e1);
        diag.set("e2", rep.e2);
        diag.set("e3", rep.e3);
        diag.set("a", rep.a);
        diag.set("alpha", rep.alpha);
        for i in 0..self.tensions.len() {
            diag.set(&self.names[i], self.tensions[i]);
        }
        diag.set("alloc_soft", rep.infeasible as u8 as f64);
        diag.set("flag_infeasible", rep.infeasible as u8 as f64);
        diag.set("flag_b_small", rep.b_small as u8 as f64);
        diag.set("flag_b_singular", rep.b_singular as u8 as f64);
        diag.set("flag_no_yaw_authority", rep.no_yaw_authority as u8 as f64);
        if self.p.heading_law == HeadingLaw::CableAngle {
            diag.set("flag_cable_slow", rep.cable_slow as u8 as f64);
            if self.p.slack_swing > 0.0 {
                diag.set("flag_slack_swing", rep.slack_swing as u8 as f64);
            }
        }
        if self.p.clearance > 0.0 {
            diag.set("flag_clearance", rep.clearance as u8 as f64);
        }
        if let Some(ob) = &self.observer {
            let c = ob.estimate();
            diag.set("current_x", c.x);
            diag.set("current_y", c.y);
        }
        Ok(())
    }
}
