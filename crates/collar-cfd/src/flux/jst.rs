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
