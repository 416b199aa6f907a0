//! The doublet-lattice kernel: Landahl's form of K1, K2 with approximations of the integrals
//! I1, I2 (Rodden, Giesing & Kálmán 1971 and Rodden, Taylor & McIntosh 1998; notation of those
//! papers), with the steady parts K10, K20 subtracted (the steady part comes from the VLM).

use faer::c64;

/// How the kernel integrals I1, I2 are approximated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegralApproximation {
    /// Laschka's 11-term exponential fit of u/√(1+u²) (coefficients as in Blair 1992).
    Laschka,
    /// Desmarais' 12-term fit (Desmarais 1982), used with the quartic kernel.
    Desmarais,
}

const LASCHKA: [f64; 11] = [
    0.24186198, -2.7918027, 24.991079, -111.59196, 271.43549, -305.75288, -41.183630, 545.98537, -644.78155, 328.72755,
    -64.279511,
];
const LASCHKA_C: f64 = 0.372;

pub(crate) const DESMARAIS: [f64; 12] = [
    0.000319759140,
    -0.000055461471,
    0.002726074362,
    0.005749551566,
    0.031455895072,
    0.106031126212,
    0.406838011567,
    0.798112357155,
    -0.417749229098,
    0.077480713894,
    -0.012677284771,
    0.001787032960,
];
pub(crate) const DESMARAIS_B: f64 = 0.009054814793;

/// Exponential factors below this contribute nothing at double precision.
pub(crate) const NEGLIGIBLE: f64 = 1e-30;

/// I1 e^{iku}, I2 e^{iku} for u1 ≥ 0, i.e. without the common factor e^{−i k1 u1} (Rodden 1971,
/// eqs. A.1, A.4, A.6, A.8; I2 divided by 3); I2 only when `with_i2`.
fn integrals_nonneg_unphased(u1: f64, k1: f64, method: IntegralApproximation, with_i2: bool) -> (c64, c64) {
    let i = c64::new(0.0, 1.0);
    let mut i0 = c64::new(0.0, 0.0);
    let mut j0 = c64::new(0.0, 0.0);
    let mut term = |a: f64, p: f64, e: f64| {
        // p = n c (Laschka) or 2ⁿ b (Desmarais); e = e^{−p u1}
        let d = p * p + k1 * k1;
        let ad = a * e / d;
        i0 += ad * c64::new(p, -k1);
        if with_i2 {
            j0 += ad / d * c64::new(p * p - k1 * k1 + p * u1 * d, -k1 * (2.0 * p + u1 * d));
        }
    };
    // The exponentials e^{−p_n u} by recurrence from one exp: p_n = n c gives powers of e^{−c u},
    // p_n = 2ⁿ b repeated squares of e^{−2 b u}.
    match method {
        IntegralApproximation::Laschka => {
            let base = (-LASCHKA_C * u1).exp();
            let mut e = 1.0;
            for (n, a) in LASCHKA.iter().enumerate() {
                e *= base;
                if e < NEGLIGIBLE {
                    break; // later terms are smaller still (and would be slow denormals)
                }
                term(*a, (n + 1) as f64 * LASCHKA_C, e);
            }
        }
        IntegralApproximation::Desmarais => {
            let mut e = (-2.0 * DESMARAIS_B * u1).exp();
            let mut p = 2.0 * DESMARAIS_B;
            for a in DESMARAIS.iter() {
                if e < NEGLIGIBLE {
                    break;
                }
                term(*a, p, e);
                e *= e;
                p *= 2.0;
            }
        }
    }
    let s = (1.0 + u1 * u1).sqrt();
    let g = 1.0 - u1 / s;
    let i1 = g - i * k1 * i0;
    let i2 = if with_i2 {
        ((2.0 + i * k1 * u1) * g - u1 / (s * s * s) - i * k1 * i0 + k1 * k1 * j0) / 3.0
    } else {
        c64::new(0.0, 0.0)
    };
    (i1, i2)
}

/// I1, I2 for any u1 (negative u1 by Rodden 1971, eqs. A.5 and A.9).
pub fn integrals(u1: f64, k1: f64, method: IntegralApproximation) -> (c64, c64) {
    let ejku = c64::new(0.0, -k1 * u1).exp();
    integrals_with(u1, k1, method, true, ejku)
}

/// I1, I2 given e^{−i k1 u1}.
fn integrals_with(u1: f64, k1: f64, method: IntegralApproximation, with_i2: bool, ejku: c64) -> (c64, c64) {
    if u1 >= 0.0 {
        let (a, b) = integrals_nonneg_unphased(u1, k1, method, with_i2);
        return (a * ejku, b * ejku);
    }
    // At −u1 the phase factor is the conjugate; at 0 it is 1.
    let (a1, a2) = integrals_nonneg_unphased(0.0, k1, method, with_i2);
    let (n1, n2) = integrals_nonneg_unphased(-u1, k1, method, with_i2);
    let (n1, n2) = (n1 * ejku.conj(), n2 * ejku.conj());
    (c64::new(2.0 * a1.re - n1.re, n1.im), c64::new(2.0 * a2.re - n2.re, n2.im))
}

/// Geometry of one (receiving, sending) pair in the sending box's local axes.
#[derive(Debug, Clone, Copy)]
pub struct PairGeometry {
    /// Streamwise distance from the sending point to the receiving point.
    pub x: f64,
    /// Local spanwise coordinate ȳ of the receiving point.
    pub y: f64,
    /// Local normal coordinate z̄ of the receiving point.
    pub z: f64,
    /// cos(γ_s − γ_r), the relative dihedral's cosine.
    pub cos_gamma_sr: f64,
    /// sin(γ_s − γ_r).
    pub sin_gamma_sr: f64,
    /// tan Λ of the sending doublet line.
    pub tan_sweep: f64,
}

/// The kernel numerators P1, P2 (planar and non-planar) at a point η̄ of the sending doublet line,
/// with the steady parts removed (Rodden 1971, eqs. 27b and 36b). `k` is ω/V in 1/m. P2 vanishes
/// (and is not computed) where its direction factor T2 does, e.g. for coplanar boxes.
pub fn kernel(g: &PairGeometry, eta: f64, k: f64, mach: f64, method: IntegralApproximation) -> (c64, c64) {
    let i = c64::new(0.0, 1.0);
    let zero = c64::new(0.0, 0.0);
    let (x, y, z) = (g.x, g.y, g.z);
    let r1 = ((y - eta).powi(2) + z * z).sqrt();
    let beta2 = 1.0 - mach * mach;
    let xe = x - eta * g.tan_sweep;
    let big_r = (xe * xe + beta2 * r1 * r1).sqrt();
    let t1 = g.cos_gamma_sr;
    let t2 = z * (z * g.cos_gamma_sr + (y - eta) * g.sin_gamma_sr);
    let with_p2 = t2 != 0.0;
    // Steady parts, removed here because the VLM carries them; where R = 0 the limit is zero.
    let (k10, k20) = if big_r == 0.0 {
        (0.0, 0.0)
    } else {
        (-1.0 - xe / big_r, 2.0 + xe * (2.0 + beta2 * r1 * r1 / (big_r * big_r)) / big_r)
    };
    let phase = |a: f64| c64::new(0.0, -a).exp();
    if r1 == 0.0 {
        let p = phase(k * xe);
        let (k1v, k2v) = if x >= 0.0 { (-2.0, 4.0) } else { (0.0, 0.0) };
        let p1 = -(p * k1v - k10) * t1;
        let p2 = if with_p2 { -(p * k2v - k20) * t2 } else { zero };
        return (p1, p2);
    }
    let u1 = (mach * big_r - xe) / (beta2 * r1);
    let kr = k * r1;
    let s = (1.0 + u1 * u1).sqrt();
    let m_r = mach * r1 / big_r;
    // Landahl's K1, K2 (Rodden 1971, eqs. 7 and 8) as e^{−ik1u1}·(…), then times e^{−ik x̄}.
    let (k1v, k2v) = if u1 >= 0.0 {
        let (a1, a2) = integrals_nonneg_unphased(u1, kr, method, with_p2);
        let ep = phase(kr * u1 + k * xe);
        let k1v = -(a1 + m_r / s) * ep;
        let k2v = if with_p2 {
            (3.0 * a2
                + i * kr * (m_r * m_r / s)
                + m_r * ((1.0 + u1 * u1) * beta2 * r1 * r1 / (big_r * big_r) + 2.0 + m_r * u1) / (s * s * s))
                * ep
        } else {
            zero
        };
        (k1v, k2v)
    } else {
        let ejku = phase(kr * u1);
        let (i1, i2) = integrals_with(u1, kr, method, with_p2, ejku);
        let p = phase(k * xe);
        let k1v = (-i1 - ejku * (m_r / s)) * p;
        let k2v = if with_p2 {
            (3.0 * i2
                + i * kr * ejku * (m_r * m_r / s)
                + ejku * (m_r * ((1.0 + u1 * u1) * beta2 * r1 * r1 / (big_r * big_r) + 2.0 + m_r * u1) / (s * s * s)))
                * p
        } else {
            zero
        };
        (k1v, k2v)
    };
    let p1 = -(k1v - k10) * t1;
    let p2 = if with_p2 { -(k2v - k20) * t2 } else { zero };
    (p1, p2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At k1 = 0 both approximations reduce to the steady closed forms:
    /// I1 = 1 − u/√(1+u²), 3 I2 = 2 (1 − u/√(1+u²)) − u/(1+u²)^{3/2}.
    #[test]
    fn integrals_reduce_to_the_steady_closed_forms() {
        for m in [IntegralApproximation::Laschka, IntegralApproximation::Desmarais] {
            for u in [-3.0, -0.5, 0.0, 0.7, 4.0] {
                let (i1, i2) = integrals(u, 0.0, m);
                let s = (1.0 + u * u).sqrt();
                let g = 1.0 - u / s;
                assert!((i1 - c64::new(g, 0.0)).norm() < 1e-14, "{m:?} u = {u}");
                assert!((i2 * 3.0 - c64::new(2.0 * g - u / (s * s * s), 0.0)).norm() < 1e-14, "{m:?} u = {u}");
            }
        }
    }

    /// I1(u, k) = ∫_u^∞ e^{−ikt} / (1+t²)^{3/2} dt: both approximations against a direct quadrature.
    #[test]
    fn integral_i1_matches_quadrature() {
        for m in [IntegralApproximation::Laschka, IntegralApproximation::Desmarais] {
            for (u, k) in [(0.0, 0.5), (1.0, 2.0), (3.0, 0.1), (-1.0, 1.0)] {
                // Simpson on [u, u + 400] (the tail is below 1e-5 / 400²).
                let n = 400_000;
                let h = 400.0 / n as f64;
                let f = |t: f64| c64::new(0.0, -k * t).exp() / (1.0 + t * t).powf(1.5);
                let mut s = f(u) + f(u + 400.0);
                for j in 1..n {
                    s += f(u + j as f64 * h) * if j % 2 == 1 { 4.0 } else { 2.0 };
                }
                let exact = s * (h / 3.0);
                let (i1, _) = integrals(u, k, m);
                let tol = match m {
                    IntegralApproximation::Laschka => 2e-3,
                    IntegralApproximation::Desmarais => 2e-4,
                };
                assert!((i1 - exact).norm() < tol, "{m:?} u = {u}, k = {k}: {i1} vs {exact}");
            }
        }
    }
}
