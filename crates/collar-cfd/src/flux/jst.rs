//! JST scalar dissipation (A. Jameson, W. Schmidt, E. Turkel, "Numerical solution of the Euler
//! equations by finite volume methods using Runge–Kutta time-stepping schemes", AIAA 81-1259,
//! 1981), in the usual unstructured form:
//!
//! D_ij = λ_ij [ε⁽²⁾_ij (U_j − U_i) − ε⁽⁴⁾_ij (L_j − L_i)],  L_i = Σ_{k∈N(i)} (U_k − U_i),
//!
//! with λ_ij = (|ū·n| + c̄)|S| at the arithmetic mean state, the pressure sensor
//! ν_i = |Σ_k (p_k − p_i)| / Σ_k (p_k + p_i), ε⁽²⁾ = κ₂ max(ν_i, ν_j) and
//! ε⁽⁴⁾ = max(0, κ₄ − ε⁽²⁾). The flux is F̂ = ½(F_i + F_j)·S − D_ij. L is an undivided
//! Laplacian over the face neighbours; a boundary face contributes a ghost cell 2U_b − U_i
//! mirrored about the face (U_b: the exterior state on far-field faces, the boundary state
//! elsewhere), which keeps L = O(h²) in boundary cells. No dissipation acts across boundary
//! faces (their flux is F(W_b)·S).

use crate::gas::{Cons, Gas, Prim};
use glam::DVec3;

/// JST coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Jst {
    /// κ₂ of the shock-capturing second difference (0.5).
    pub k2: f64,
    /// κ₄ of the background fourth difference (1/64; the undivided Laplacian sums over all
    /// neighbours, so this is smaller than the structured 1/32).
    pub k4: f64,
}

impl Default for Jst {
    fn default() -> Self {
        Jst { k2: 0.5, k4: 1.0 / 64.0 }
    }
}

/// The dissipation D_ij of a face between cells i (owner) and j.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn dissipation(
    gas: &Gas,
    p: &Jst,
    wi: &Prim,
    wj: &Prim,
    ui: &Cons,
    uj: &Cons,
    li: &Cons,
    lj: &Cons,
    nu: f64,
    s: DVec3,
) -> Cons {
    let wm: Prim = std::array::from_fn(|k| 0.5 * (wi[k] + wj[k]));
    let un = (wm[1] * s.x + wm[2] * s.y + wm[3] * s.z).abs();
    let lambda = un + gas.sound_speed(&wm) * s.length();
    let e2 = p.k2 * nu;
    let e4 = (p.k4 - e2).max(0.0);
    std::array::from_fn(|k| lambda * (e2 * (uj[k] - ui[k]) - e4 * (lj[k] - li[k])))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jst_dissipation_vanishes_for_equal_states_and_is_antisymmetric() {
        let g = Gas::new(1.4).unwrap();
        let p = Jst::default();
        let (wi, wj) = ([1.0, 0.5, 0.1, 0.0, 0.7], [0.9, 0.45, 0.12, 0.01, 0.65]);
        let (ui, uj) = (g.cons(&wi), g.cons(&wj));
        let (li, lj) = ([0.01, 0.02, -0.01, 0.0, 0.03], [-0.02, 0.01, 0.0, 0.01, 0.02]);
        let s = DVec3::new(0.3, 0.4, 0.0);
        // Equal states and equal Laplacians: no dissipation.
        let d0 = dissipation(&g, &p, &wi, &wi, &ui, &ui, &li, &li, 0.3, s);
        assert!(d0.iter().all(|x| x.abs() < 1e-16), "{d0:?}");
        // Seen from the neighbour (swapped sides, reversed normal) the same amount, opposite sign
        // in the flux F̂ = F_c − D: D_ji(−S) = −D_ij(S).
        for nu in [0.0, 0.01, 0.2] {
            let a = dissipation(&g, &p, &wi, &wj, &ui, &uj, &li, &lj, nu, s);
            let b = dissipation(&g, &p, &wj, &wi, &uj, &ui, &lj, &li, nu, -s);
            for k in 0..5 {
                assert!((a[k] + b[k]).abs() < 1e-16, "{k}: {} {}", a[k], b[k]);
            }
            // λ = (|ū·n| + c̄)|S| and ε⁽²⁾ = κ₂ν, ε⁽⁴⁾ = max(0, κ₄ − ε⁽²⁾) on the density.
            let wm: Prim = std::array::from_fn(|k| 0.5 * (wi[k] + wj[k]));
            let lam = (wm[1] * s.x + wm[2] * s.y).abs() + g.sound_speed(&wm) * s.length();
            let (e2, e4) = (p.k2 * nu, (p.k4 - p.k2 * nu).max(0.0));
            let expect = lam * (e2 * (uj[0] - ui[0]) - e4 * (lj[0] - li[0]));
            assert!((a[0] - expect).abs() < 1e-16, "{} vs {expect}", a[0]);
        }
    }
}
