//! The drag the water puts on a cable that lies in it (a chain), as the bodies at its ends feel
//! it: what a controller that plans the tension at the load's end must add to its load's and
//! its vehicle's force balance, and the tension that keeps the line's bow small.
//!
//! A taut line of length L along the unit chord ρ (load → vehicle), its ends moving at v_L and
//! v_V, is taken straight and its velocity linear along it: v(σ) = v_L + σ(v_V − v_L), σ ∈ [0, 1].
//! The water's velocity relative to it, w = −v (the law's frame moves with the water), gives the
//! drag per metre f = c_n|w_n|w_n + c_t|w_t|w_t (`LineInfo`). The line is a string under tension
//! T: the part across it bends the line and returns to the ends as a simply supported beam's
//! reactions, R_L = L∫(1 − σ) f_n dσ at the load and R_V = L∫σ f_n dσ at the vehicle; the part
//! along it raises the tension towards the vehicle, which takes all of F_t = L∫f_t dσ (T is the
//! tension where the line meets the load). The line's ends leave the chord at angles ≈ |R|/T,
//! so a bow of at most φ needs T ≥ max(|R_L|, |R_V|)/φ. The line's inertia is left out: a
//! chain light against the bodies it joins (the tank's 0.6 g line between 45 g boats and a
//! 100 g load). Three-point Gauss–Legendre in σ: |w|w is piecewise quadratic in σ.

use nalgebra::Vector2;

use crate::geometry::TowModel;
use crate::world::LineInfo;

/// `model` with each line's mass shared between its ends, as a taut line moving with them
/// carries it: half of m_l = μ′L on the load at its tow point, half on the vehicle at its hitch
/// (`lines[i]` and `lengths[i]` are vehicle i's line and its length).
pub fn with_line_mass(mut model: TowModel, lines: &[LineInfo], lengths: &[f64]) -> TowModel {
    let d = model.tow_offset;
    for ((v, line), len) in model.vehicles.iter_mut().zip(lines).zip(lengths) {
        let half = 0.5 * line.mass * len;
        model.load_mass += half;
        model.load_inertia += half * d * d;
        v.mass += half;
        v.inertia += half * v.hitch * v.hitch;
    }
    model
}

/// Gauss–Legendre nodes and weights on [0, 1].
const GAUSS: [(f64, f64); 3] = [
    (0.112_701_665_379_258_31, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// The line's drag as its ends feel it (N, world frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LineLoad {
    /// On the load, at the tow point, besides the tension T ρ.
    pub at_load: Vector2<f64>,
    /// On the vehicle, at its hitch, besides −T ρ.
    pub at_vehicle: Vector2<f64>,
    /// The larger end reaction across the line, max(|R_L|, |R_V|) (N): T times the bow's angle.
    pub across: f64,
}

impl LineLoad {
    /// The load of a line of length `length` along the unit chord `rho`, its ends moving at
    /// `v_load` and `v_vehicle` through the water.
    pub fn of(
        line: &LineInfo,
        length: f64,
        rho: Vector2<f64>,
        v_load: Vector2<f64>,
        v_vehicle: Vector2<f64>,
    ) -> Self {
        if line.is_dry() {
            return LineLoad::default();
        }
        let (mut r_load, mut r_vehicle, mut along) = (Vector2::zeros(), Vector2::zeros(), 0.0);
        for (s, wgt) in GAUSS {
            let w = -(v_load + s * (v_vehicle - v_load));
            let wt = w.dot(&rho);
            let wn = w - wt * rho;
            let fnorm = line.normal * wn.norm() * wn;
            r_load += (wgt * (1.0 - s)) * fnorm;
            r_vehicle += (wgt * s) * fnorm;
            along += wgt * line.tangential * wt.abs() * wt;
        }
        let (r_load, r_vehicle) = (length * r_load, length * r_vehicle);
        LineLoad {
            at_load: r_load,
            at_vehicle: r_vehicle + (length * along) * rho,
            across: r_load.norm().max(r_vehicle.norm()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LINE: LineInfo = LineInfo {
        normal: 0.9,
        tangential: 0.01,
        mass: 0.002,
    };

    #[test]
    fn a_line_dragged_broadside_splits_its_drag_evenly() {
        let v = Vector2::new(0.0, 0.1);
        let l = LineLoad::of(&LINE, 0.3, Vector2::x(), v, v);
        let total = 0.9 * 0.01 * 0.3; // c_n v² L, against the motion
        assert!((l.at_load.y + 0.5 * total).abs() < 1e-15, "{l:?}");
        assert!((l.at_vehicle.y + 0.5 * total).abs() < 1e-15, "{l:?}");
        assert!(l.at_load.x.abs() < 1e-18 && l.at_vehicle.x.abs() < 1e-18);
        assert!((l.across - 0.5 * total).abs() < 1e-15);
    }

    #[test]
    fn a_line_towed_along_itself_loads_only_the_vehicle() {
        let v = Vector2::new(0.2, 0.0);
        let l = LineLoad::of(&LINE, 0.3, Vector2::x(), v, v);
        assert_eq!(l.at_load, Vector2::zeros());
        assert!((l.at_vehicle.x + 0.01 * 0.04 * 0.3).abs() < 1e-15, "{l:?}");
        assert_eq!(l.across, 0.0);
    }

    #[test]
    fn a_line_swung_about_its_load_end_loads_the_vehicle_end_more() {
        // v(σ) = σ v_V across the line: f ∝ σ², R_L = L c v² ∫(1−σ)σ² = L c v²/12,
        // R_V = L c v² ∫σ³ = L c v²/4 (Gauss–Legendre with three nodes is exact here)
        let l = LineLoad::of(
            &LINE,
            0.3,
            Vector2::x(),
            Vector2::zeros(),
            Vector2::new(0.0, 0.1),
        );
        let q = 0.9 * 0.01 * 0.3;
        assert!((l.at_load.y + q / 12.0).abs() < 1e-16, "{l:?}");
        assert!((l.at_vehicle.y + q / 4.0).abs() < 1e-16, "{l:?}");
    }

    #[test]
    fn a_rope_has_no_line_load() {
        let v = Vector2::new(0.3, -0.2);
        let l = LineLoad::of(&LineInfo::default(), 1.0, Vector2::x(), v, -v);
        assert_eq!(l, LineLoad::default());
    }
}
