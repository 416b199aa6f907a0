//! AUSM⁺-up (M.-S. Liou, "A sequel to AUSM, Part II: AUSM⁺-up for all speeds",
//! J. Comput. Phys. 214, 2006): polynomial Mach and pressure splittings M_(4)^±, P_(5)^± with a
//! pressure diffusion term in the mass flux (K_p) and a velocity diffusion term in the pressure
//! flux (K_u), scaled by f_a(M_o) for low Mach numbers, and the interface speed of sound of
//! Liou's eq. (40) built from the critical speed c* = √(2(γ−1)/(γ+1) H).

use crate::gas::{Cons, Gas, Prim};
use glam::DVec3;

/// Parameters of AUSM⁺-up (Liou 2006, §3).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct AusmUp {
    /// Pressure diffusion coefficient K_p (0.25).
    pub kp: f64,
    /// Velocity diffusion coefficient K_u (0.75).
    pub ku: f64,
    /// σ of the pressure diffusion (1).
    pub sigma: f64,
    /// Reference (cut-off) Mach number M∞ of the low-speed scaling.
    pub mach_inf: f64,
}

impl Default for AusmUp {
    /// K_p = 0.25, K_u = 0.75, σ = 1, M∞ = 0.5.
    fn default() -> Self {
        AusmUp { kp: 0.25, ku: 0.75, sigma: 1.0, mach_inf: 0.5 }
    }
}

impl AusmUp {
    /// Default coefficients with reference Mach number `mach_inf` (use the free stream's).
    pub fn with_mach(mach_inf: f64) -> AusmUp {
        AusmUp { mach_inf, ..AusmUp::default() }
    }
}

const BETA: f64 = 0.125;

#[inline]
fn m4(m: f64, sign: f64) -> f64 {
    if m.abs() >= 1.0 {
        0.5 * (m + sign * m.abs())
    } else {
        sign * 0.25 * (m + sign).powi(2) + sign * BETA * (m * m - 1.0).powi(2)
    }
}

#[inline]
fn p5(m: f64, sign: f64, alpha: f64) -> f64 {
    if m.abs() >= 1.0 {
        0.5 * (m + sign * m.abs()) / m
    } else {
        // M_(2)^± [(±2 − M) ∓ 16 α M M_(2)^∓]
        let m2 = sign * 0.25 * (m + sign).powi(2);
        let m2o = -sign * 0.25 * (m - sign).powi(2);
        m2 * ((sign * 2.0 - m) - sign * 16.0 * alpha * m * m2o)
    }
}

/// AUSM⁺-up flux through the area vector `s` between `wl` and `wr`.
pub fn flux_ausm_up(gas: &Gas, wl: &Prim, wr: &Prim, s: DVec3, p: &AusmUp) -> Cons {
    let g = gas.gamma;
    let area = s.length();
    let n = s / area;
    let (hl, hr) = (gas.enthalpy(wl), gas.enthalpy(wr));
    let unl = wl[1] * n.x + wl[2] * n.y + wl[3] * n.z;
    let unr = wr[1] * n.x + wr[2] * n.y + wr[3] * n.z;
    let k = 2.0 * (g - 1.0) / (g + 1.0);
    let (csl, csr) = ((k * hl).sqrt(), (k * hr).sqrt());
    let cl = csl * csl / csl.max(unl);
    let cr = csr * csr / csr.max(-unr);
    let c = cl.min(cr);
    let (ml, mr) = (unl / c, unr / c);
    let mbar2 = 0.5 * (ml * ml + mr * mr);
    let mo2 = mbar2.max(p.mach_inf * p.mach_inf).min(1.0);
    let mo = mo2.sqrt();
    let fa = mo * (2.0 - mo);
    let alpha = 3.0 / 16.0 * (-4.0 + 5.0 * fa * fa);
    let rho_half = 0.5 * (wl[0] + wr[0]);
    let m_half = m4(ml, 1.0) + m4(mr, -1.0)
        - p.kp / fa * (1.0 - p.sigma * mbar2).max(0.0) * (wr[4] - wl[4]) / (rho_half * c * c);
    let (ppl, pmr) = (p5(ml, 1.0, alpha), p5(mr, -1.0, alpha));
    let p_half = ppl * wl[4] + pmr * wr[4] - p.ku * ppl * pmr * (wl[0] + wr[0]) * (fa * c) * (unr - unl);
    let mdot = if m_half > 0.0 { c * m_half * wl[0] } else { c * m_half * wr[0] };
    let (w, h) = if m_half > 0.0 { (wl, hl) } else { (wr, hr) };
    [
        area * mdot,
        area * (mdot * w[1] + p_half * n.x),
        area * (mdot * w[2] + p_half * n.y),
        area * (mdot * w[3] + p_half * n.z),
        area * mdot * h,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splittings_sum_to_identity() {
        for i in -30..=30 {
            let m = i as f64 * 0.1 + 0.013;
            assert!((m4(m, 1.0) + m4(m, -1.0) - m).abs() < 1e-15, "M4 at {m}");
            assert!((p5(m, 1.0, 0.1) + p5(m, -1.0, 0.1) - 1.0).abs() < 1e-15, "P5 at {m}");
        }
    }

    #[test]
    fn flux_ausm_up_supersonic_is_fully_upwind() {
        let g = Gas::new(1.4).unwrap();
        let (wl, wr) = ([1.0, 3.0, 0.1, 0.0, 0.7], [0.9, 2.8, 0.0, 0.1, 0.6]);
        let s = DVec3::X * 0.5;
        let f = flux_ausm_up(&g, &wl, &wr, s, &AusmUp::default());
        let e = g.flux(&wl, s);
        for k in 0..5 {
            assert!((f[k] - e[k]).abs() < 1e-14 * (1.0 + e[k].abs()), "{k}: {} vs {}", f[k], e[k]);
        }
    }
}
