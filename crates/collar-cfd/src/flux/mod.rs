//! Convective numerical fluxes F̂(W_L, W_R, S) through a face with area vector S (out of the
//! left/owner side). All are consistent, F̂(W, W, S) = F(W)·S, and conservative (the flux
//! leaving the owner enters the neighbour).
//!
//! - [`flux_roe`]: Roe's approximate Riemann solver (Roe 1981) with Harten's entropy fix
//!   (Harten 1983) on the acoustic waves;
//! - [`flux_ausm_up`]: AUSM⁺-up (Liou 2006);
//! - [`jst`]: central flux plus the JST blend of second- and fourth-difference scalar
//!   dissipation (Jameson, Schmidt & Turkel 1981), in the unstructured form with undivided
//!   Laplacians.

mod ausm;
pub mod jst;
mod roe;

pub use ausm::{AusmUp, flux_ausm_up};
pub use jst::Jst;
pub use roe::{Roe, flux_roe};

use crate::gas::{Cons, Gas, Prim};
use glam::DVec3;

/// The convective flux of a discretization.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FluxScheme {
    /// Roe with Harten's entropy fix.
    Roe(Roe),
    /// AUSM⁺-up.
    AusmUp(AusmUp),
    /// Central flux with JST scalar dissipation (uses cell values; no MUSCL reconstruction).
    Jst(Jst),
}

impl FluxScheme {
    /// The upwind flux between reconstructed face states (not for [`FluxScheme::Jst`], whose
    /// dissipation needs neighbour data: there it returns the central flux).
    #[inline]
    pub fn upwind(&self, gas: &Gas, wl: &Prim, wr: &Prim, s: DVec3) -> Cons {
        match self {
            FluxScheme::Roe(p) => flux_roe(gas, wl, wr, s, p),
            FluxScheme::AusmUp(p) => flux_ausm_up(gas, wl, wr, s, p),
            FluxScheme::Jst(_) => flux_central(gas, wl, wr, s),
        }
    }
}

/// Central flux ½(F(W_L) + F(W_R))·S.
#[inline]
pub fn flux_central(gas: &Gas, wl: &Prim, wr: &Prim, s: DVec3) -> Cons {
    let (a, b) = (gas.flux(wl, s), gas.flux(wr, s));
    std::array::from_fn(|k| 0.5 * (a[k] + b[k]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gas() -> Gas {
        Gas::new(1.4).unwrap()
    }
    fn schemes() -> [FluxScheme; 3] {
        [FluxScheme::Roe(Roe::default()), FluxScheme::AusmUp(AusmUp::default()), FluxScheme::Jst(Jst::default())]
    }

    #[test]
    fn flux_consistency_all_schemes() {
        let g = gas();
        let states = [[1.2, 0.3, -0.2, 0.1, 0.9], [0.8, 1.5, 0.4, -0.3, 0.5], [1.0, -2.0, 0.0, 0.0, 0.7]];
        let s = DVec3::new(0.3, -0.7, 0.2);
        for sch in schemes() {
            for w in &states {
                let f = sch.upwind(&g, w, w, s);
                let e = g.flux(w, s);
                for k in 0..5 {
                    assert!((f[k] - e[k]).abs() <= 1e-14 * (1.0 + e[k].abs()), "{sch:?} {k}: {} vs {}", f[k], e[k]);
                }
            }
        }
    }

    #[test]
    fn flux_conservation_all_schemes() {
        // F̂(L, R, S) = −F̂(R, L, −S): what leaves one cell enters the other.
        let g = gas();
        let (wl, wr) = ([1.2, 0.3, -0.2, 0.1, 0.9], [0.8, 0.5, 0.4, -0.3, 0.5]);
        let s = DVec3::new(0.3, -0.7, 0.2);
        for sch in schemes() {
            let a = sch.upwind(&g, &wl, &wr, s);
            let b = sch.upwind(&g, &wr, &wl, -s);
            for k in 0..5 {
                assert!((a[k] + b[k]).abs() <= 1e-14 * (1.0 + a[k].abs()), "{sch:?} {k}: {} vs {}", a[k], b[k]);
            }
        }
    }
}
