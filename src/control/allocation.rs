//! Tension distribution: the cable tensions T (one per cable, T_min ≤ T_i ≤ T_max) whose net
//! force Σ T_i ρ_i equals a required force F on the load, with the least ½ Σ T_i² (model notes
//! §3.5, the cable-driven-parallel-robot way). N = 2 has a closed form. For N ≥ 3 the QP is
//! solved exactly through its 2-D dual (T_i(λ) = clamp(ρ_i·λ), concave dual maximised by
//! damped Newton), which is allocation-free and takes microseconds; the tests check it against
//! clarabel. When no tension vector in the box produces F (a cable would have to push, or the
//! demand is outside the cable fan), the always-feasible soft problem
//! min ½ϖ|W T − F|² + ½|T|² over the box is solved instead and the result is flagged.

use nalgebra::{Matrix2, Vector2};

/// Penalty weight of the soft fallback (notes §3.5).
pub const SOFT_WEIGHT: f64 = 1e6;

/// Outcome of a distribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AllocStatus {
    /// W T = F exactly with every tension in the box.
    Exact,
    /// Infeasible: the soft fallback's tensions, W T ≠ F.
    Soft,
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Distributes `f` over cables with unit directions `rho` (load → vehicle) into `out`.
pub fn distribute(
    rho: &[Vector2<f64>],
    f: Vector2<f64>,
    t_min: f64,
    t_max: f64,
    out: &mut [f64],
) -> AllocStatus {
    let n = rho.len();
    let scale = f.norm().max(t_max).max(1e-12);
    let residual = |out: &[f64]| {
        let mut res = -f;
        for (r, t) in rho.iter().zip(out) {
            res += *t * r;
        }
        res.norm()
    };
    if n == 0 {
        return if f.norm() == 0.0 {
            AllocStatus::Exact
        } else {
            AllocStatus::Soft
        };
    }
    if n == 2 {
        let det = cross(rho[0], rho[1]);
        if det.abs() > 1e-9 {
            let t1 = cross(f, rho[1]) / det;
            let t2 = cross(rho[0], f) / det;
            if (t_min..=t_max).contains(&t1) && (t_min..=t_max).contains(&t2) {
                out[0] = t1;
                out[1] = t2;
                return AllocStatus::Exact;
            }
        }
    }
    // the soft problem is strongly concave in its dual and converges in a few steps; unless its
    // residual shows the demand is far out of reach, Newton from the soft multipliers (already
    // near the right active set) finishes the hard problem exactly or fails quickly
    let (_, lam) = solve_dual(rho, f, (t_min, t_max), SOFT_WEIGHT, (f, 100), out);
    if residual(out) > 1e-3 * scale {
        return AllocStatus::Soft; // far from any feasible tension vector
    }
    let (ok, _) = solve_dual(rho, f, (t_min, t_max), f64::INFINITY, (lam, 30), out);
    if ok && residual(out) <= 1e-12 * scale {
        AllocStatus::Exact
    } else {
        // keep the soft answer: recompute it (the failed hard iterate may be off)
        solve_dual(rho, f, (t_min, t_max), SOFT_WEIGHT, (lam, 100), out);
        if residual(out) <= 1e-9 * scale {
            AllocStatus::Exact
        } else {
            AllocStatus::Soft
        }
    }
}

/// Maximises the dual of min ½|T|² + ½ϖ|s|² s.t. W T − F = s, box (ϖ = ∞: hard equality).
/// The dual q(λ) is concave and C¹ with a piecewise-constant Hessian; each iteration takes a
/// Newton step (a 1/L gradient step in directions no free cable spans) and an exact line search
/// on the piecewise-linear directional derivative. Returns false when it did not converge (the
/// hard problem is infeasible: λ runs away).
fn solve_dual(
    rho: &[Vector2<f64>],
    f: Vector2<f64>,
    (t_min, t_max): (f64, f64),
    weight: f64,
    (start, max_iter): (Vector2<f64>, usize),
    out: &mut [f64],
) -> (bool, Vector2<f64>) {
    let inv_w = if weight.is_finite() {
        1.0 / weight
    } else {
        0.0
    };
    // ∇q(λ) = F − W T(λ) − λ/ϖ with T_i(λ) = clamp(ρ_i·λ); −∇²q = Σ_free ρ_i ρ_iᵀ + I/ϖ
    let grad = |lam: Vector2<f64>| {
        let mut g = f - inv_w * lam;
        for r in rho {
            g -= r.dot(&lam).clamp(t_min, t_max) * r;
        }
        g
    };
    let scale = f.norm().max(t_max).max(1e-12);
    let lip = rho.len() as f64 + inv_w;
    let mut lam = start;
    let mut converged = false;
    for _ in 0..max_iter {
        let g = grad(lam);
        // relative to the size of the terms the gradient sums (F, W T, λ/ϖ)
        let size = scale + t_max * rho.len() as f64 + inv_w * lam.norm();
        if g.norm() <= 1e-13 * size {
            converged = true;
            break;
        }
        let mut h = Matrix2::identity() * inv_w;
        for r in rho {
            let z = r.dot(&lam);
            if z > t_min && z < t_max {
                h += r * r.transpose();
            }
        }
        let eig = h.symmetric_eigen();
        let mut d = Vector2::zeros();
        for k in 0..2 {
            let vk = eig.eigenvectors.column(k).into_owned();
            let mu = eig.eigenvalues[k];
            d += g.dot(&vk) / if mu > 1e-9 * lip { mu } else { lip } * vk;
        }
        // φ'(s) = d·∇q(λ + s d) decreases in s; take s = 1 unless φ'(1) < 0, then its root
        let dphi = |s: f64| d.dot(&grad(lam + s * d));
        let mut s = 1.0;
        let d1 = dphi(1.0);
        if d1 < 0.0 {
            let (mut a, mut fa, mut b, mut fb) = (0.0, dphi(0.0), 1.0, d1);
            for _ in 0..60 {
                let c = b - fb * (b - a) / (fb - fa);
                let fc = dphi(c);
                if fc.abs() <= 1e-15 * fa.abs().max(1e-300) || (b - a).abs() < 1e-15 {
                    s = c;
                    break;
                }
                if fc > 0.0 {
                    a = c;
                    fa = fc;
                    fb *= 0.5; // Illinois: keep the bracket shrinking from both sides
                } else {
                    b = c;
                    fb = fc;
                    fa *= 0.5;
                }
                s = c;
            }
        }
        lam += s * d;
        if !lam.iter().all(|x| x.is_finite()) || lam.norm() > 1e9 * scale {
            break;
        }
        if (s * d).norm() <= 1e-15 * lam.norm() {
            converged = weight.is_finite(); // a fixed point of the soft problem
            break;
        }
    }
    for (i, o) in out.iter_mut().enumerate() {
        *o = rho[i].dot(&lam).clamp(t_min, t_max);
    }
    (converged || weight.is_finite(), lam)
}
