//! The waves' hot loop: the components in lanes of [`LANES`] (structure of arrays, padded with
//! zero-amplitude components), the sums a hull and a chain segment read, each in an AVX2 copy
//! chosen at run time (the same operations in the same order, so the same bits), and the
//! branch-free sine–cosine that lets them vectorise.

use nalgebra::Vector2;

use super::{WaveComponent, WaveField};

impl WaveField {
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn flow_avx2(&self, p: Vector2<f64>, t: f64) -> (Vector2<f64>, Vector2<f64>) {
        self.flow_sums(p, t)
    }

    #[inline(always)]
    pub(super) fn flow_sums(&self, p: Vector2<f64>, t: f64) -> (Vector2<f64>, Vector2<f64>) {
        let z = [0.0; LANES];
        let (mut ux, mut uy, mut ax, mut ay) = (z, z, z, z);
        for l in &self.lanes {
            for j in 0..LANES {
                let (s, co) = l.wave(j, p, t);
                ux[j] = fm(l.gdx[j], co, ux[j]);
                uy[j] = fm(l.gdy[j], co, uy[j]);
                let a = fm(s, l.step1[j], co * l.step0[j]);
                ax[j] = fm(a, l.dx[j], ax[j]);
                ay[j] = fm(a, l.dy[j], ay[j]);
            }
        }
        let sum = |v: [f64; LANES]| v.iter().sum::<f64>();
        (
            Vector2::new(sum(ux), sum(uy)),
            Vector2::new(sum(ax), sum(ay)),
        )
    }

    /// [`WaveField::crested_sums`], in AVX2 where the CPU has it.
    pub(super) fn crested(&self, p: Vector2<f64>, t: f64, gain: &[f64]) -> [[f64; LANES]; 6] {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: the CPU has AVX2 (checked when the field was made)
            return unsafe { self.crested_avx2(p, t, gain) };
        }
        self.crested_sums(p, t, gain)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn crested_avx2(&self, p: Vector2<f64>, t: f64, gain: &[f64]) -> [[f64; LANES]; 6] {
        self.crested_sums(p, t, gain)
    }

    /// [`WaveField::hull_sums`] for a hull at `heading` of width coefficients `shape`, in AVX2
    /// where the CPU has it.
    pub(super) fn spread(
        &self,
        p: Vector2<f64>,
        t: f64,
        gain: &[f64],
        heading: f64,
        shape: &[f64; 3],
    ) -> [[f64; LANES]; 10] {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: the CPU has AVX2 (checked when the field was made)
            return unsafe { self.spread_avx2(p, t, gain, heading, shape) };
        }
        self.hull_sums(p, t, gain, heading, shape)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn spread_avx2(
        &self,
        p: Vector2<f64>,
        t: f64,
        gain: &[f64],
        heading: f64,
        shape: &[f64; 3],
    ) -> [[f64; LANES]; 10] {
        self.hull_sums(p, t, gain, heading, shape)
    }

    /// The lane sums of [`WaveField::at_hull`] in a long-crested sea: Σ aᵢ e^{iθᵢ} (its real
    /// part η), the speed along the waves and its mean rate over the step, and
    /// Σ (Tᵢ/B) aᵢ e^{iθᵢ}.
    #[inline(always)]
    pub(super) fn crested_sums(&self, p: Vector2<f64>, t: f64, gain: &[f64]) -> [[f64; LANES]; 6] {
        let z = [0.0; LANES];
        let (mut eta, mut etas, mut u, mut a, mut pr, mut pi) = (z, z, z, z, z, z);
        for (l, gains) in self.lanes.iter().zip(gain.chunks_exact(LANES)) {
            for j in 0..LANES {
                let (s, co) = l.wave(j, p, t);
                eta[j] = fm(l.amplitude[j], co, eta[j]);
                etas[j] = fm(l.amplitude[j], s, etas[j]);
                u[j] = fm(l.gain[j], co, u[j]);
                a[j] += fm(s, l.step1[j], co * l.step0[j]);
                pr[j] = fm(gains[j], co, pr[j]);
                pi[j] = fm(gains[j], s, pi[j]);
            }
        }
        [eta, etas, u, a, pr, pi]
    }

    /// The lane sums of [`WaveField::at_hull`]: Σ aᵢ e^{iθᵢ} (its real part η), u, ∂u/∂t (mean
    /// over the step), and the drift's Σ Tᵢ aᵢ e^{iθᵢ} dᵢ, with Bᵢ of the hull's `shape` at
    /// `heading`. In three loops over each block of lanes — the phases' sine–cosine pairs into
    /// a buffer, then the flow's sums, then the drift's — because ten sums of eight lanes do not
    /// fit in the registers with a sine–cosine's temporaries (one loop spilled a third of its
    /// operations to the stack); each sum adds in the same order, so the bits are a single
    /// loop's.
    #[inline(always)]
    pub(super) fn hull_sums(
        &self,
        p: Vector2<f64>,
        t: f64,
        gain: &[f64],
        heading: f64,
        shape: &[f64; 3],
    ) -> [[f64; LANES]; 10] {
        let (sh, ch) = heading.sin_cos();
        let z = [0.0; LANES];
        let (mut eta, mut etas, mut ux, mut uy, mut ax, mut ay) = (z, z, z, z, z, z);
        let (mut qrx, mut qry, mut qix, mut qiy) = (z, z, z, z);
        for (l, gains) in self.lanes.iter().zip(gain.chunks_exact(LANES)) {
            for j in 0..LANES {
                let (s, co) = l.wave(j, p, t);
                let (dx, dy) = (l.dx[j], l.dy[j]);
                eta[j] = fm(l.amplitude[j], co, eta[j]);
                etas[j] = fm(l.amplitude[j], s, etas[j]);
                ux[j] = fm(l.gdx[j], co, ux[j]);
                uy[j] = fm(l.gdy[j], co, uy[j]);
                // cos(θ − ωΔt) − cos θ = cos θ (cos ωΔt − 1) + sin θ sin ωΔt
                let a = fm(s, l.step1[j], co * l.step0[j]);
                ax[j] = fm(a, dx, ax[j]);
                ay[j] = fm(a, dy, ay[j]);
                let g = gains[j] * hull_width(shape, sh, ch, dx, dy);
                let (gc, gs) = (g * co, g * s);
                qrx[j] = fm(gc, dx, qrx[j]);
                qry[j] = fm(gc, dy, qry[j]);
                qix[j] = fm(gs, dx, qix[j]);
                qiy[j] = fm(gs, dy, qiy[j]);
            }
        }
        [eta, etas, ux, uy, ax, ay, qrx, qry, qix, qiy]
    }
}

/// B of a hull of width coefficients `shape` at heading (sin, cos) = (`sh`, `ch`) across a wave
/// travelling along (`dx`, `dy`): B(γ) at the wave's body-frame angle γ.
#[inline(always)]
pub(super) fn hull_width(shape: &[f64; 3], sh: f64, ch: f64, dx: f64, dy: f64) -> f64 {
    let (cg, sg) = (fm(dx, ch, dy * sh), fm(dy, ch, -(dx * sh)));
    fm(shape[0], sg.abs(), fm(shape[1], cg.abs(), shape[2]))
}

/// a·b + c with one rounding (IEEE 754 fused multiply–add): one instruction where the CPU has
/// FMA — the AVX2 loops, aarch64 — and the C library's exact emulation elsewhere, the same bits
/// either way.
#[inline(always)]
fn fm(a: f64, b: f64, c: f64) -> f64 {
    a.mul_add(b, c)
}

/// Whether the CPU has AVX2 and FMA.
pub(super) fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Components per lane of the hot loop: eight independent sums, which the compiler keeps in
/// vector registers (a float sum in one accumulator cannot be reordered, so is not vectorised;
/// eight measured faster than four with AVX2, slower without: 2.9 against 3.1 µs a step, 9.2
/// against 7.1, for 64 components on nine hulls).
pub(super) const LANES: usize = 8;

/// [`LANES`] components, structure of arrays.
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct Lane {
    kx: [f64; LANES],
    ky: [f64; LANES],
    omega: [f64; LANES],
    phase: [f64; LANES],
    amplitude: [f64; LANES],
    gain: [f64; LANES],
    /// The orbital speed's amplitude along each axis.
    gdx: [f64; LANES],
    gdy: [f64; LANES],
    dx: [f64; LANES],
    dy: [f64; LANES],
    /// The amplitude times [`WaveComponent`]'s step factors.
    step0: [f64; LANES],
    step1: [f64; LANES],
}

impl Lane {
    /// (sin θ, cos θ) of component `j`'s phase θ = k·p − ω t + φ at `p` at `t`.
    #[inline(always)]
    fn wave(&self, j: usize, p: Vector2<f64>, t: f64) -> (f64, f64) {
        sincos(fm(
            self.kx[j],
            p.x,
            fm(self.ky[j], p.y, fm(-self.omega[j], t, self.phase[j])),
        ))
    }
}

/// The components in lanes, the last padded with zero-amplitude components.
pub(super) fn lanes(components: &[WaveComponent]) -> Vec<Lane> {
    components
        .chunks(LANES)
        .map(|chunk| {
            let mut l = Lane::default();
            for (j, c) in chunk.iter().enumerate() {
                l.kx[j] = c.k * c.direction.x;
                l.ky[j] = c.k * c.direction.y;
                l.omega[j] = c.omega;
                l.phase[j] = c.phase;
                l.amplitude[j] = c.amplitude;
                l.gain[j] = c.velocity_gain;
                l.gdx[j] = c.velocity_gain * c.direction.x;
                l.gdy[j] = c.velocity_gain * c.direction.y;
                l.dx[j] = c.direction.x;
                l.dy[j] = c.direction.y;
                (l.step0[j], l.step1[j]) = (c.velocity_gain * c.step.0, c.velocity_gain * c.step.1);
            }
            l
        })
        .collect()
}

/// (sin x, cos x) without branches, so that the hot loop vectorises (the library's pair of
/// calls costs ~29 ns here, this ~9 ns within a lane): x reduced by the nearest multiple q of
/// π/2 in two parts (Cody–Waite: fdlibm's 33-bit head of π/2, so q times it is exact up to
/// |q| ~ 2²⁰, and its tail; a third part would buy relative accuracy in r near multiples of
/// π/2, which sums of sines weighed by amplitude do not need — the absolute error is r's
/// rounding either way), then
/// fdlibm's minimax kernels on |r| ≤ π/4 (by Estrin's scheme), the quadrant from q's low bits.
/// Within 2.2e-16 of the library's on |x| ≤ 3e5 (tested), far below what linear wave theory
/// resolves.
#[inline(always)]
pub fn sincos(x: f64) -> (f64, f64) {
    const PIO2_1: f64 = 1.570_796_326_734_125_6;
    // π/2 − PIO2_1, rounded
    const PIO2_1T: f64 = 6.077_100_506_506_192e-11;
    // 1.5 · 2⁵²: adding it rounds to an integer, held in the low bits of the mantissa
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let qs = fm(x, std::f64::consts::FRAC_2_PI, SHIFT);
    let bits = qs.to_bits();
    let q = qs - SHIFT;
    let r = fm(-q, PIO2_1T, fm(-q, PIO2_1, x));
    // the kernels' polynomials by Estrin's scheme: a third of Horner's chain of dependent
    // operations, so that the lanes do not wait on each other
    let z = r * r;
    let (z2, z4) = (z * z, (z * z) * (z * z));
    let ps = fm(
        z4,
        fm(z, 1.589_690_995_211_55e-10, -2.505_076_025_340_686_3e-8),
        fm(
            z2,
            fm(z, 2.755_731_370_707_006_8e-6, -1.984_126_982_985_795e-4),
            fm(z, 8.333_333_333_322_49e-3, -1.666_666_666_666_663_2e-1),
        ),
    );
    let pc = fm(
        z4,
        fm(z, -1.135_964_755_778_819_5e-11, 2.087_572_321_298_175e-9),
        fm(
            z2,
            fm(z, -2.755_731_435_139_066_3e-7, 2.480_158_728_947_673e-5),
            fm(z, -1.388_888_888_887_411e-3, 4.166_666_666_666_66e-2),
        ),
    );
    let sin = fm(r * z, ps, r);
    let cos = fm(z2, pc, fm(-0.5, z, 1.0));
    let odd = bits & 1 == 1;
    let (s, c) = (if odd { cos } else { sin }, if odd { sin } else { cos });
    // sin is negated in quadrants 2 and 3, cos in quadrants 1 and 2
    let s_sign = ((bits >> 1) & 1) << 63;
    let c_sign = (((bits + 1) >> 1) & 1) << 63;
    (
        f64::from_bits(s.to_bits() ^ s_sign),
        f64::from_bits(c.to_bits() ^ c_sign),
    )
}

#[cfg(test)]
mod tests {
    use super::super::*;
    use crate::world::{Hull, WaveSpectrum, Waves};

    /// The AVX2 loop and the portable one give the same bits: logs do not depend on the CPU.
    #[test]
    fn the_vector_loop_gives_the_portable_loops_bits() {
        for spreading in [None, Some(6.0)] {
            let w = Waves {
                spectrum: WaveSpectrum::Jonswap {
                    hs: 0.01,
                    tp: 0.8,
                    gamma: 3.3,
                },
                toward: 0.7,
                spreading,
                components: Some(61),
                f_min: None,
                f_max: None,
                depth: Some(0.4),
            };
            let fast = WaveField::new(&w, 9).with_step(1.0 / 240.0);
            let mut portable = fast.clone();
            portable.avx2 = false;
            let hull = Hull::Box {
                length: 0.15,
                width: 0.1,
            };
            let d = HullDrift::new(&fast, &hull, 0.1, None);
            for (x, y, t, h) in [(0.0, 0.0, 0.0, 0.0), (1.3, -0.4, 77.1, 2.0)] {
                let p = Vector2::new(x, y);
                let (a, fa) = fast.at_hull(p, t, h, &d);
                let (b, fb) = portable.at_hull(p, t, h, &d);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&[
                        a.elevation,
                        a.velocity.x,
                        a.velocity.y,
                        a.acceleration.x,
                        fa.x,
                        fa.y
                    ]),
                    bits(&[
                        b.elevation,
                        b.velocity.x,
                        b.velocity.y,
                        b.acceleration.x,
                        fb.x,
                        fb.y
                    ])
                );
                let (va, vb) = (fast.velocity(p, t), portable.velocity(p, t));
                assert_eq!(bits(&[va.x, va.y]), bits(&[vb.x, vb.y]));
            }
        }
    }
}
