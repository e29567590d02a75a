//! The stability rules of the explicit integration: the stiffest time constant of a world,
//! which bounds dt (drag and spring forces are held over a step), the bound on the explicit
//! anisotropic added mass, and the sub-steps a chain cable needs.

use super::fields::nonneg;
use super::limits::{MAX_CHAIN_SEGMENTS, MAX_CHAIN_SUBSTEPS};
use crate::world::{AddedMass, CableModel, Drag, World};

/// Characteristic speeds at which the quadratic drag is linearised for the time-step rule.
const CHAR_SPEED: f64 = 0.5; // m/s: a fast mASV in a tank
const CHAR_YAW_RATE: f64 = 2.0; // rad/s

/// The stiffest (shortest) time constant of the world, and what it belongs to.
///
/// Drag and spring forces are held constant over a step (zero-order hold), so they behave like
/// explicit Euler: the step must stay well below the shortest drag time constant m/(∂F/∂v) and
/// below the period of an elastic cable.
pub fn stiffest_time_constant(w: &World) -> (f64, String) {
    let mut best = (f64::INFINITY, String::from("none"));
    let mut consider = |tau: f64, what: String| {
        if tau.is_finite() && tau > 0.0 && tau < best.0 {
            best = (tau, what);
        }
    };
    // with the anisotropic added mass on, the explicit feedback makes the drag recursion of
    // the heavier axis as stiff as a body of mass m + min(surge, sway) (see `AddedMass`)
    let lin = |m: f64, a: &AddedMass| {
        if a.anisotropic {
            m + a.surge.min(a.sway)
        } else {
            a.folded_mass(m)
        }
    };
    let mut body = |name: &str, m: f64, j: f64, d: &Drag| {
        consider(
            m / (d.xu + 2.0 * d.xuu * CHAR_SPEED),
            format!("{name} surge drag τ = m/(Xu + 2·Xuu·{CHAR_SPEED} m/s)"),
        );
        consider(
            m / (d.yv + 2.0 * d.yvv * CHAR_SPEED),
            format!("{name} sway drag τ = m/(Yv + 2·Yvv·{CHAR_SPEED} m/s)"),
        );
        consider(
            j / (d.nr + 2.0 * d.nrr * CHAR_YAW_RATE),
            format!("{name} yaw drag τ = I/(Nr + 2·Nrr·{CHAR_YAW_RATE} rad/s)"),
        );
    };
    let lm = w.load.added_mass.folded_mass(w.load.mass);
    body(
        "load",
        lin(w.load.mass, &w.load.added_mass),
        w.load.inertia + w.load.added_mass.yaw,
        &w.load.drag,
    );
    let mut springs = Vec::new();
    for (i, v) in w.vehicles.iter().enumerate() {
        let m = v.added_mass.folded_mass(v.mass);
        body(
            &format!("vehicles[{i}]"),
            lin(v.mass, &v.added_mass),
            v.inertia + v.added_mass.yaw,
            &v.drag,
        );
        if let CableModel::Elastic { stiffness, .. } = v.cable.model {
            let mu = m * lm / (m + lm);
            springs.push((
                (mu / stiffness).sqrt(),
                format!("vehicles[{i}].cable elastic period τ = √(μ/k)"),
            ));
        }
        // a chain's end forces are held over the step like a spring's: the hull on the whole
        // line's stiffness EA/L is the same explicit oscillator
        if let CableModel::Chain { ea, .. } = v.cable.model {
            let mu = m * lm / (m + lm);
            let k = ea / v.cable.length;
            if k.is_finite() && k > 0.0 {
                springs.push((
                    (mu / k).sqrt(),
                    format!("vehicles[{i}].cable chain's axial period on the hulls τ = √(μ·L/EA)"),
                ));
            }
        }
    }
    for (t, what) in springs {
        consider(t, what);
    }
    best
}

/// Largest |Δ|/(m + m_a) of the explicit anisotropic added mass: an acceleration error is
/// multiplied by −Δ/(m + m_a) every step, so this bound at least halves it per step.
pub const ANISOTROPY_MAX: f64 = 0.5;

pub(super) fn added_mass(out: &mut Vec<(String, String)>, path: &str, m: f64, a: &AddedMass) {
    for (k, v) in [("surge", a.surge), ("sway", a.sway), ("yaw", a.yaw)] {
        nonneg(out, format!("{path}.{k}"), v);
    }
    let total = a.folded_mass(m);
    let d = a.delta();
    if total > 0.0 && d.abs() > ANISOTROPY_MAX * total {
        out.push((
            format!("{path}.anisotropic"),
            format!(
                "the explicit anisotropic added mass is stable only for |surge − sway|/2 ≤ \
                 {ANISOTROPY_MAX}·(mass + (surge + sway)/2): |Δ| = {:.4} kg > {:.4} kg",
                d.abs(),
                ANISOTROPY_MAX * total
            ),
        ));
    }
}

/// A chain cable's rules: its values, its size, and the stability of its sub-step.
pub(super) fn chain_rules(
    o: &mut Vec<(String, String)>,
    p: &str,
    spec: &crate::chain::ChainSpec,
    model: &CableModel,
    dt: f64,
) {
    let f = format!("{p}.cable.model");
    if let Err(crate::chain::ChainError(m)) = spec.check() {
        let field = m.split_whitespace().next().unwrap_or("").to_string();
        o.push((format!("{f}.{field}"), m));
        return;
    }
    if spec.segments > MAX_CHAIN_SEGMENTS {
        o.push((
            format!("{f}.segments"),
            format!(
                "at most {MAX_CHAIN_SEGMENTS} segments (got {})",
                spec.segments
            ),
        ));
        return;
    }
    if !dt.is_finite() || dt <= 0.0 {
        return; // the step's own rule reports it
    }
    if model.chain_integrator() == Some(super::super::ChainIntegrator::Implicit) {
        // stable at any sub-step: only the count's own bounds
        if let CableModel::Chain {
            substeps: Some(n), ..
        } = model
        {
            if *n == 0 || *n > MAX_CHAIN_SUBSTEPS {
                o.push((
                    format!("{f}.substeps"),
                    format!("must be in 1..={MAX_CHAIN_SUBSTEPS} (got {n})"),
                ));
            }
        }
        return;
    }
    let w = spec.max_frequency();
    let needed = crate::chain::Chain::substeps_for(spec, dt);
    let rule = format!(
        "the chain's highest axial mode ω_max = 2·sqrt(EA/(m·Δl)) = {w:.4e} rad/s (m = {:.3e} kg \
         per node, Δl = {:.4e} m) and its damping need dt/substeps ≤ {:.3e} s at dt = {dt} s: at \
         least {needed} sub-steps",
        spec.node_mass(),
        spec.segment_length(),
        dt / needed
    );
    match model {
        CableModel::Chain {
            substeps: Some(n), ..
        } => {
            if *n == 0 || (*n as f64) < needed {
                o.push((format!("{f}.substeps"), format!("{n} is too few: {rule}")));
            } else if *n > MAX_CHAIN_SUBSTEPS {
                o.push((
                    format!("{f}.substeps"),
                    format!("at most {MAX_CHAIN_SUBSTEPS} sub-steps (got {n})"),
                ));
            }
        }
        _ => {
            if needed > MAX_CHAIN_SUBSTEPS as f64 {
                o.push((
                    format!("{f}.ea"),
                    format!(
                        "too stiff for this step: {rule}, more than the {MAX_CHAIN_SUBSTEPS} \
                         allowed (a smaller dt, fewer segments, a lower EA or a heavier line)"
                    ),
                ));
            }
        }
    }
}
