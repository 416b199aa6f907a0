//! The quartic kernel of [`super::kernel`] for `W` (receiving, sending) pairs at once, structure of
//! arrays and branch-free: the branches of the scalar kernel (u1 ≥ 0 or < 0, r1 = 0, R = 0, the
//! cut-off of negligible exponentials) become selects between lanes, so that every step compiles
//! to vector instructions. The same formulas in the same order as the scalar kernel, except:
//!
//! - e^{−i k x̄} = e^{−i k x} e^{i k η tan Λ}, the second factor once per sending box;
//! - Desmarais' 12 terms share one reciprocal per group of six denominators p_n² + k1²
//!   (the product trick: one division and a few multiplications instead of six divisions);
//! - at u1 < 0 the integrals at 0 and at −u1 share those reciprocals.
//!
//! Round-off differs from the scalar kernel by a few units in the last place.

// Lane loops index several arrays in step: what the vectorizer wants.
#![allow(clippy::needless_range_loop)]

use super::kernel::{DESMARAIS, DESMARAIS_B, NEGLIGIBLE};
use crate::lattice::lanes::math::{exp, sin_cos};
use crate::lattice::lanes::{C, F};

/// What the kernel needs of the sending box: its half span, sweep and the five points η.
#[derive(Debug, Clone, Copy)]
pub(crate) struct QuarticSender {
    pub tan_sweep: f64,
    pub eta: [f64; 5],
    /// e^{i k η tan Λ} at the five points.
    pub sweep_phase: [(f64, f64); 5],
}

impl QuarticSender {
    /// `e` the half span, `k` = ω/V.
    pub fn new(e: f64, tan_sweep: f64, k: f64) -> Self {
        let eta = [-e, -0.5 * e, 0.0, 0.5 * e, e];
        let sweep_phase = eta.map(|t| {
            let (s, c) = (k * (t * tan_sweep)).sin_cos();
            (c, s)
        });
        QuarticSender { tan_sweep, eta, sweep_phase }
    }
}

/// Geometry of `W` pairs in the sending box's local axes (see [`super::kernel::PairGeometry`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairLanes {
    pub x: F,
    pub y: F,
    pub z: F,
    pub cos_sr: F,
    pub sin_sr: F,
}

/// Σ a_n e^{−p_n u}/(p_n + i k1) and what I2 needs, as real sums (S = Σ c p, T = Σ c,
/// U = Σ c (p² − k1²)/d, V = Σ c p/d with c = a e^{−p u}/d, d = p² + k1²), at u and at 0.
#[derive(Clone, Copy)]
struct Sums {
    s: F,
    t: F,
    u: F,
    v: F,
}

/// Reciprocals of six lanes-values with one division (prefix products).
#[inline(always)]
fn reciprocals6(d0: F, d1: F, d2: F, d3: F, d4: F, d5: F) -> [F; 6] {
    let p1 = d0 * d1;
    let p2 = p1 * d2;
    let p3 = p2 * d3;
    let p4 = p3 * d4;
    let p5 = p4 * d5;
    let i5 = 1.0 / p5;
    let r5 = i5 * p4;
    let i4 = i5 * d5;
    let r4 = i4 * p3;
    let i3 = i4 * d4;
    let r3 = i3 * p2;
    let i2 = i3 * d3;
    let r2 = i2 * p1;
    let i1 = i2 * d2;
    let r1 = i1 * d0;
    let r0 = i1 * d1;
    [r0, r1, r2, r3, r4, r5]
}

/// Desmarais' exponents p_n = 2ⁿ⁺¹ b.
const fn desmarais_p() -> [f64; 12] {
    let mut p = [0.0; 12];
    let mut pn = 2.0 * DESMARAIS_B;
    let mut n = 0;
    while n < 12 {
        p[n] = pn;
        pn *= 2.0;
        n += 1;
    }
    p
}
const P: [f64; 12] = desmarais_p();

/// Desmarais' sums at u ≥ 0 (and at 0 when `at_zero`, with the I2 sums when `I2`).
#[inline(always)]
fn desmarais_sums<const I2: bool>(u: F, k1: F, at_zero: bool) -> (Sums, Sums) {
    let zero = F::splat(0.0);
    let k2 = k1 * k1;
    let mut d = [k2; 12];
    for n in 0..12 {
        d[n] = P[n] * P[n] + k2;
    }
    let mut inv = [zero; 12];
    if k1.gt(F::splat(1e20)).any() {
        // The products could overflow: one division each.
        for n in 0..12 {
            inv[n] = 1.0 / d[n];
        }
    } else {
        let lo = reciprocals6(d[0], d[1], d[2], d[3], d[4], d[5]);
        let hi = reciprocals6(d[6], d[7], d[8], d[9], d[10], d[11]);
        inv[..6].copy_from_slice(&lo);
        inv[6..].copy_from_slice(&hi);
    }
    let mut at_u = Sums { s: zero, t: zero, u: zero, v: zero };
    let mut at_0 = at_u;
    let mut e = exp((-2.0 * DESMARAIS_B) * u);
    let negligible = F::splat(NEGLIGIBLE);
    for n in 0..12 {
        // Once negligible, zero from there on (the scalar kernel stops there).
        e = e.lt(negligible).select(zero, e);
        let c0 = DESMARAIS[n] * inv[n];
        let c = c0 * e;
        at_u.s += c * P[n];
        at_u.t += c;
        if I2 {
            let w = (P[n] * P[n] - k2) * inv[n];
            let v = P[n] * inv[n];
            at_u.u += c * w;
            at_u.v += c * v;
        }
        e = e * e;
    }
    if at_zero {
        for n in 0..12 {
            let c0 = DESMARAIS[n] * inv[n];
            at_0.s += c0 * P[n];
            at_0.t += c0;
            if I2 {
                at_0.u += c0 * ((P[n] * P[n] - k2) * inv[n]);
                at_0.v += c0 * (P[n] * inv[n]);
            }
        }
    }
    (at_u, at_0)
}

/// The kernel numerators (P1, P2) at the five points η of the sending doublet line, for `W`
/// pairs; P2 only when `P2` (zero where its direction factor vanishes), else zero.
#[inline(always)]
pub(crate) fn quartic_points<const P2: bool>(g: &PairLanes, s: &QuarticSender, k: f64, mach: f64) -> [(C, C); 5] {
    let (sin_kx, cos_kx) = sin_cos(k * g.x);
    let ekx = C::new(cos_kx, -sin_kx);
    let coplanar = g.z.eq(F::splat(0.0)).all();
    let mut out = [(C::zero(), C::zero()); 5];
    for (m, o) in out.iter_mut().enumerate() {
        *o = quartic_point::<P2>(g, s, m, ekx, k, mach, coplanar);
    }
    out
}

/// (P1, P2) at the point η_m; `coplanar` when z = 0 on every lane.
#[inline(always)]
fn quartic_point<const P2: bool>(
    g: &PairLanes,
    s: &QuarticSender,
    m: usize,
    ekx: C,
    k: f64,
    mach: f64,
    coplanar: bool,
) -> (C, C) {
    let beta2 = 1.0 - mach * mach;
    let zero = F::splat(0.0);
    let one = F::splat(1.0);
    let (x, z) = (g.x, g.z);
    let eta = s.eta[m];
    let dy = g.y - eta;
    let r1 = if coplanar { dy.abs() } else { (dy * dy + z * z).sqrt() };
    let xe = x - eta * s.tan_sweep;
    let big_r = (xe * xe + beta2 * r1 * r1).sqrt();
    // On the doublet line itself (r1 = 0) the kernel has its limits; where R = 0 the steady
    // parts vanish. Elsewhere Landahl's form, with placeholders on those lanes.
    let on_line = r1.eq(zero);
    let r_zero = big_r.eq(zero);
    let r1s = on_line.select(one, r1);
    let rs = r_zero.select(one, big_r);
    let inv_rs = 1.0 / rs;
    let u1 = (mach * rs - xe) / (beta2 * r1s);
    let ua = u1.abs();
    let kr = k * r1s;
    let nonneg = u1.ge(zero);
    let all_nonneg = nonneg.all();
    let (at_u, at_0) = desmarais_sums::<P2>(ua, kr, !all_nonneg);
    let t1 = g.cos_sr;
    let k10 = r_zero.select(zero, -1.0 - xe * inv_rs);
    let (wr, wi) = s.sweep_phase[m];
    let p = ekx * C::new(F::splat(wr), F::splat(wi));
    let s2 = 1.0 + u1 * u1;
    let sq = s2.sqrt();
    let inv_sq = 1.0 / sq;
    let m_r = mach * r1s * inv_rs;
    let g_u = 1.0 - ua * inv_sq;
    // I1 e^{iku} at |u1| and at 0.
    let i1u = C::new(g_u - kr * kr * at_u.t, -(kr * at_u.s));
    let (sin_ku, cos_ku) = sin_cos(kr * ua);
    let ph = C::new(cos_ku, -sin_ku);
    let ejku = C::select(nonneg, ph, ph.conj());
    let n1 = i1u * ph;
    let i1 = if all_nonneg {
        n1
    } else {
        let i1z = C::new(1.0 - kr * kr * at_0.t, -(kr * at_0.s));
        C::select(nonneg, n1, C::new(2.0 * i1z.re - n1.re, n1.im))
    };
    let k1v = (-i1 - ejku.scale(m_r * inv_sq)) * p;
    let k1_line = x.ge(zero).select(F::splat(-2.0), zero);
    let p1 = C::select(on_line, p.scale(k1_line), k1v);
    let p1 = -C::new(p1.re - k10, p1.im).scale(t1);
    let p2 = if P2 {
        let t2 = z * (z * g.cos_sr + dy * g.sin_sr);
        let ratio_r = r1 * inv_rs;
        let k20 = r_zero.select(zero, 2.0 + xe * (2.0 + beta2 * ratio_r * ratio_r) * inv_rs);
        let inv_s3 = inv_sq * inv_sq * inv_sq;
        // 3 I2 e^{iku} at |u1| and at 0.
        let j0u = C::new(at_u.u + ua * at_u.s, -(kr * (2.0 * at_u.v + ua * at_u.t)));
        let i2u = C::new(
            2.0 * g_u - ua * inv_s3 - kr * kr * at_u.t + kr * kr * j0u.re,
            kr * ua * g_u - kr * at_u.s + kr * kr * j0u.im,
        );
        let n2 = i2u * ph;
        let i2 = if all_nonneg {
            n2
        } else {
            let j0z = C::new(at_0.u, -(kr * (2.0 * at_0.v)));
            let i2z = C::new(2.0 - kr * kr * at_0.t + kr * kr * j0z.re, -(kr * at_0.s) + kr * kr * j0z.im);
            C::select(nonneg, n2, C::new(2.0 * i2z.re - n2.re, n2.im))
        };
        let extra = C::new(m_r * (s2 * beta2 * ratio_r * ratio_r + 2.0 + m_r * u1) * inv_s3, kr * (m_r * m_r * inv_sq));
        let k2v = (i2 + ejku * extra) * p;
        let k2_line = x.ge(zero).select(F::splat(4.0), zero);
        let p2 = C::select(on_line, p.scale(k2_line), k2v);
        let p2 = -C::new(p2.re - k20, p2.im).scale(t2);
        C::select(t2.ne(zero), p2, C::zero())
    } else {
        C::zero()
    };
    (p1, p2)
}

/// The planar increment D1 (Rodden, Taylor & McIntosh 1998, eq. 20) from P1 at the five points,
/// as [`super::Pair::quartic`] computes it where the pair is planar.
#[inline(always)]
pub(crate) fn quartic_planar(p1: [C; 5], y: F, z: F, e: f64, chord: f64, big_l: F) -> C {
    let (e2, e3, e4) = (e * e, e * e * e, e * e * e * e);
    let (y2, z2) = (y * y, z * z);
    let (y4, z4) = (y2 * y2, z2 * z2);
    let q = y2 + z2 - e2;
    let d1 = q.eq(F::splat(0.0)).select(F::splat(0.0), F::splat(1.0));
    let f = d1 * (2.0 * e) / (y2 - e2);
    let [m, mh, s0, ph, pl] = p1;
    let a1 = -(m - mh * 16.0 + s0 * 30.0 - ph * 16.0 + pl) * (1.0 / (6.0 * e2));
    let b1 = (m - mh * 8.0 + ph * 8.0 - pl) * (1.0 / (6.0 * e));
    let c1 = s0;
    let dd1 = (m - mh * 2.0 + ph * 2.0 - pl) * (-2.0 / (3.0 * e3));
    let e1 = (m - mh * 4.0 + s0 * 6.0 - ph * 4.0 + pl) * (2.0 / (3.0 * e4));
    let t_f = a1.scale(y2 - z2) + b1.scale(y) + c1 + dd1.scale(y * (y2 - 3.0 * z2)) + e1.scale(y4 - 6.0 * y2 * z2 + z4);
    let t_l = b1 * 0.5 + a1.scale(y) + dd1.scale(0.5 * (3.0 * y2 - z2)) + e1.scale(2.0 * y * (y2 - z2));
    let t_e = a1 + dd1.scale(2.0 * y) + e1.scale(3.0 * y2 - z2 + e2 / 3.0);
    (t_f.scale(f) + t_l.scale(big_l) + t_e * (2.0 * e)) * (chord / (8.0 * std::f64::consts::PI))
}

#[cfg(test)]
mod tests {
    use super::super::kernel::{IntegralApproximation, PairGeometry, kernel};
    use super::*;
    use crate::lattice::lanes::W;

    /// Deterministic numbers in [lo, hi).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self, lo: f64, hi: f64) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    /// The lanes agree with the scalar kernel at every point, for planar and non-planar pairs,
    /// upstream and downstream (u1 of both signs), on the doublet line (r1 = 0) and off it.
    #[test]
    fn lanes_agree_with_the_scalar_kernel() {
        let mut rng = Lcg(7);
        let mut worst = 0.0_f64;
        for case in 0..2000 {
            let e = rng.next(0.01, 0.5);
            let tan_sweep = if case % 3 == 0 { 0.0 } else { rng.next(-1.5, 1.5) };
            let k = [0.0, 1e-3, 0.3, 1.0, 5.0][case % 5];
            let mach = [0.0, 0.3, 0.5, 0.8, 0.95][(case / 5) % 5];
            let planar = case % 2 == 0;
            let mut geo = Vec::new();
            for l in 0..W {
                let x = rng.next(-10.0, 10.0);
                let y = if l == 0 { 0.0 } else { rng.next(-5.0, 5.0) };
                let z = if planar || l == 0 { 0.0 } else { rng.next(-2.0, 2.0) };
                let gamma: f64 = if planar { 0.0 } else { rng.next(-1.5, 1.5) };
                geo.push(PairGeometry { x, y, z, cos_gamma_sr: gamma.cos(), sin_gamma_sr: gamma.sin(), tan_sweep });
            }
            let lanes = PairLanes {
                x: F(std::array::from_fn(|l| geo[l].x)),
                y: F(std::array::from_fn(|l| geo[l].y)),
                z: F(std::array::from_fn(|l| geo[l].z)),
                cos_sr: F(std::array::from_fn(|l| geo[l].cos_gamma_sr)),
                sin_sr: F(std::array::from_fn(|l| geo[l].sin_gamma_sr)),
            };
            let sender = QuarticSender::new(e, tan_sweep, k);
            let got = if planar {
                quartic_points::<false>(&lanes, &sender, k, mach)
            } else {
                quartic_points::<true>(&lanes, &sender, k, mach)
            };
            for (m, &eta) in sender.eta.iter().enumerate() {
                for (l, g) in geo.iter().enumerate() {
                    let (p1, p2) = kernel(g, eta, k, mach, IntegralApproximation::Desmarais);
                    let (q1, q2) = (got[m].0.lane(l), got[m].1.lane(l));
                    // On the scale of the steady parts that were subtracted (|K10| ≤ 2, |K20| ≤ 4).
                    let t2 = g.z * (g.z * g.cos_gamma_sr + (g.y - eta) * g.sin_gamma_sr);
                    let e1 = (q1 - p1).norm() / p1.norm().max(1.0);
                    // The phases' arguments carry a rounding error of their own size, and the
                    // integrals lose about log10(k1 (1 + |u1|)) digits to cancellation.
                    let (r1, xe) = (((g.y - eta).powi(2) + g.z * g.z).sqrt(), g.x - eta * tan_sweep);
                    let big_r = (xe * xe + (1.0 - mach * mach) * r1 * r1).sqrt();
                    let u1 = (mach * big_r - xe) / ((1.0 - mach * mach) * r1);
                    let kr_u = if r1 > 0.0 { k * r1 * (1.0 + u1.abs()) } else { 0.0 };
                    let tol = 2e-15 * (10.0 + (k * xe).abs() + kr_u);
                    worst = worst.max(e1);
                    assert!(e1 < tol, "case {case} lane {l} η = {eta}: P1 {q1} vs {p1} ({e1:e}), {g:?}");
                    if !planar {
                        let e2 = (q2 - p2).norm() / p2.norm().max(t2.abs()).max(1.0);
                        worst = worst.max(e2);
                        assert!(e2 < tol, "case {case} lane {l} η = {eta}: P2 {q2} vs {p2} ({e2:e}), {g:?}");
                    }
                }
            }
        }
        eprintln!("worst relative difference {worst:e}");
    }
}
