//! The vortex-lattice method: steady normalwash influence of horseshoe vortices.
//!
//! Each box carries a horseshoe vortex: the bound segment P1 → P3 on the box's quarter-chord line
//! and two trailing legs to x = +∞. Compressibility by Prandtl–Glauert: x is divided by
//! β = √(1 − M²) for the influence computation (Hedman 1965). With the Kutta–Joukowski relation
//! Γ = Δc_p V c / 2 per box (c its mean chord), the normalwash at the collocation points is
//!
//! ```text
//! w_j / V = Σ_k D⁰_jk Δc_p,k,      D⁰_jk = (v_jk · n_j) c_k / 2
//! ```
//!
//! with `v_jk` the velocity induced at collocation point j by the unit horseshoe k (Biot–Savart,
//! Katz & Plotkin §10.4). Collar's convention for the AIC (the same as Nastran's and panelaero's):
//! the lifting pressure `Δc_p` (positive for lift along the normal) answers a prescribed normalwash
//! `w/V` (the flow's angle of attack relative to the box, e.g. α for a flat wing) through
//! `Δc_p = −D⁻¹ (w/V)`.

use super::lanes::{F, ReceiverLanes, W, dispatch, par_columns};
use super::{Lattice, LatticeBox, LatticeError};
use faer::Mat;
use glam::DVec3;
use std::f64::consts::PI;

/// Velocity induced at `p` by a unit vortex segment from `a` to `b` (0 on the line itself);
/// the scalar reference of [`segment_lanes`].
#[cfg(test)]
fn segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let (r1, r2) = (p - a, p - b);
    let c = r1.cross(r2);
    let c2 = c.length_squared();
    let (l1, l2) = (r1.length(), r2.length());
    let scale = (b - a).length_squared();
    if l1 <= 1e-10 * scale.sqrt() || l2 <= 1e-10 * scale.sqrt() || c2 <= 1e-20 * scale * scale {
        return DVec3::ZERO;
    }
    let r0 = b - a;
    c * (r0.dot(r1 / l1 - r2 / l2) / (4.0 * PI * c2))
}

/// Velocity induced at `p` by a unit semi-infinite vortex from `a` to +∞ along +x (0 on its axis).
#[cfg(test)]
fn trailing(p: DVec3, a: DVec3, reference: f64) -> DVec3 {
    let r = p - a;
    let d = DVec3::X;
    let c = d.cross(r);
    let c2 = c.length_squared();
    let l = r.length();
    if l <= 1e-10 * reference || c2 <= 1e-20 * reference * reference {
        return DVec3::ZERO;
    }
    c * ((1.0 + d.dot(r) / l) / (4.0 * PI * c2))
}

/// Velocity induced at `p` by the unit horseshoe with bound segment `p1 → p3`.
#[cfg(test)]
fn horseshoe(p: DVec3, p1: DVec3, p3: DVec3) -> DVec3 {
    let reference = (p3 - p1).length();
    segment(p, p1, p3) + trailing(p, p3, reference) - trailing(p, p1, reference)
}

pub(crate) fn check_mach(mach: f64, method: &'static str) -> Result<f64, LatticeError> {
    if !(mach.is_finite() && (0.0..1.0).contains(&mach)) {
        return Err(LatticeError::Mach { method, mach });
    }
    Ok((1.0 - mach * mach).sqrt())
}

/// The steady normalwash influence matrix D⁰ (`w/V = D⁰ Δc_p`) at Mach number `mach`.
pub fn steady_aic(lattice: &Lattice, mach: f64) -> Result<Mat<f64>, LatticeError> {
    let beta = check_mach(mach, "vortex lattice")?;
    Ok(steady_influence(&lattice.boxes, &lattice.boxes, beta))
}

/// Steady influence of the horseshoes of `senders` on the collocation points of `receivers`.
pub(crate) fn steady_influence(receivers: &[LatticeBox], senders: &[LatticeBox], beta: f64) -> Mat<f64> {
    let lanes = ReceiverLanes::new(receivers, |_| 0.0);
    let mut d = Mat::zeros(receivers.len(), senders.len());
    par_columns(d.as_mut(), |j, col| steady_column(&lanes, &senders[j], beta, col));
    d
}

dispatch! {
    fn steady_column(lanes: &ReceiverLanes, sender: &LatticeBox, beta: f64, col: &mut [f64]) -> () {
        for i in (0..lanes.len).step_by(W) {
            let v = steady_lanes(lanes, i, sender, beta);
            let n = W.min(lanes.len - i);
            col[i..i + n].copy_from_slice(&v.0[..n]);
        }
    }
}

/// D⁰ for the receiving boxes `i..i + W` of `lanes` and one sending box.
#[inline(always)]
pub(crate) fn steady_lanes(lanes: &ReceiverLanes, i: usize, sender: &LatticeBox, beta: f64) -> F {
    let load = |v: &[f64]| ReceiverLanes::load(v, i);
    let p = [load(&lanes.x) / beta, load(&lanes.y), load(&lanes.z)];
    let stretch = |v: DVec3| DVec3::new(v.x / beta, v.y, v.z);
    let v = horseshoe_lanes(p, stretch(sender.p1), stretch(sender.p3));
    let n = [load(&lanes.normal[0]), load(&lanes.normal[1]), load(&lanes.normal[2])];
    (v[0] * n[0] + v[1] * n[1] + v[2] * n[2]) * 0.5 * sender.chord
}

/// [`horseshoe`] at `W` points.
#[inline(always)]
fn horseshoe_lanes(p: [F; 3], p1: DVec3, p3: DVec3) -> [F; 3] {
    let reference = (p3 - p1).length();
    let s = segment_lanes(p, p1, p3);
    let t3 = trailing_lanes(p, p3, reference);
    let t1 = trailing_lanes(p, p1, reference);
    [s[0] + t3[0] - t1[0], s[1] + t3[1] - t1[1], s[2] + t3[2] - t1[2]]
}

/// [`segment`] at `W` points.
#[inline(always)]
fn segment_lanes(p: [F; 3], a: DVec3, b: DVec3) -> [F; 3] {
    let r1 = [p[0] - a.x, p[1] - a.y, p[2] - a.z];
    let r2 = [p[0] - b.x, p[1] - b.y, p[2] - b.z];
    let c = [r1[1] * r2[2] - r2[1] * r1[2], r1[2] * r2[0] - r2[2] * r1[0], r1[0] * r2[1] - r2[0] * r1[1]];
    let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let l1 = (r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]).sqrt();
    let l2 = (r2[0] * r2[0] + r2[1] * r2[1] + r2[2] * r2[2]).sqrt();
    let scale = (b - a).length_squared();
    let tiny = F::splat(1e-10 * scale.sqrt());
    let off = l1.gt(tiny) & l2.gt(tiny) & c2.gt(F::splat(1e-20 * scale * scale));
    let r0 = b - a;
    let (i1, i2) = (1.0 / l1, 1.0 / l2);
    let dot = r0.x * (r1[0] * i1 - r2[0] * i2) + r0.y * (r1[1] * i1 - r2[1] * i2) + r0.z * (r1[2] * i1 - r2[2] * i2);
    let f = off.select(dot / (4.0 * PI * c2), F::splat(0.0));
    [c[0] * f, c[1] * f, c[2] * f]
}

/// [`trailing`] at `W` points.
#[inline(always)]
fn trailing_lanes(p: [F; 3], a: DVec3, reference: f64) -> [F; 3] {
    let r = [p[0] - a.x, p[1] - a.y, p[2] - a.z];
    let c2 = r[2] * r[2] + r[1] * r[1];
    let l = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let off = l.gt(F::splat(1e-10 * reference)) & c2.gt(F::splat(1e-20 * reference * reference));
    let f = off.select((1.0 + r[0] / l) / (4.0 * PI * c2), F::splat(0.0));
    [F::splat(0.0), -r[2] * f, r[1] * f]
}

/// A steady VLM solution.
#[derive(Debug, Clone)]
pub struct SteadySolution {
    /// Spanwise load of each strip: (strip centre y, z, in m; c_l c = Σ Δc_p Δx over the strip, in m).
    pub spanload: Vec<([f64; 2], f64)>,
    /// Induced-drag coefficient from the Trefftz plane.
    pub induced_drag: f64,
    /// Lifting pressure coefficient of each box (positive along the box normal).
    pub delta_cp: Vec<f64>,
    /// Force coefficient vector Σ Δc_p A n / S_ref (x, y, z).
    pub force: [f64; 3],
    /// Moment coefficient vector Σ (r − r_ref) × Δc_p A n / (S_ref c_ref) about the reference point.
    pub moment: [f64; 3],
}

/// Solve for Δc_p given the normalwash `w/V` at the collocation points, and integrate the loads.
///
/// Forces act at the load points. `reference` gives (S_ref in m², c_ref in m, reference point).
pub fn solve_steady(
    lattice: &Lattice,
    mach: f64,
    normalwash: &[f64],
    reference: (f64, f64, [f64; 3]),
) -> Result<SteadySolution, LatticeError> {
    use faer::linalg::solvers::Solve;
    let d = steady_aic(lattice, mach)?;
    let n = lattice.len();
    let w = Mat::from_fn(n, 1, |i, _| -normalwash[i]);
    let x = d.partial_piv_lu().solve(&w);
    let delta_cp: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
    if delta_cp.iter().any(|v| !v.is_finite()) {
        return Err(LatticeError::Singular("the steady solve gave non-finite pressures".into()));
    }
    let (s_ref, c_ref, r_ref) = (reference.0, reference.1, DVec3::from(reference.2));
    let (mut f, mut m) = (DVec3::ZERO, DVec3::ZERO);
    for (b, cp) in lattice.boxes.iter().zip(&delta_cp) {
        let df = b.normal * (cp * b.area);
        f += df;
        m += (b.load_point - r_ref).cross(df);
    }
    let (spanload, induced_drag) = trefftz(lattice, &delta_cp, s_ref);
    Ok(SteadySolution {
        spanload,
        induced_drag,
        delta_cp,
        force: (f / s_ref).to_array(),
        moment: (m / (s_ref * c_ref)).to_array(),
    })
}

/// Spanload and Trefftz-plane induced drag of a steady solution.
///
/// Each box's horseshoe has circulation Γ/V = Δc_p c/2 (c the mean chord); in the Trefftz plane
/// its trailing legs are 2-D point vortices at the (y, z) of P1 (−Γ) and P3 (+Γ). The strip's
/// circulation is the sum over its boxes; with w_n the wake-induced velocity normal to the strip
/// at its centre, `C_Di = −(1/S) Σ_strips (Γ/V)(w_n/V) Δs`.
fn trefftz(lattice: &Lattice, delta_cp: &[f64], s_ref: f64) -> (Vec<([f64; 2], f64)>, f64) {
    let nstrips = lattice.boxes.iter().map(|b| b.strip + 1).max().unwrap_or(0);
    // Per strip: circulation Γ/V, centre (y, z), width Δs, normal (n_y, n_z).
    let mut gamma = vec![0.0; nstrips];
    let mut geom = vec![([0.0; 2], 0.0, [0.0; 2]); nstrips];
    let mut vortices = Vec::with_capacity(2 * lattice.len());
    for (b, cp) in lattice.boxes.iter().zip(delta_cp) {
        let g = 0.5 * cp * b.chord;
        gamma[b.strip] += g;
        let e = b.p3 - b.p1;
        let n = DVec3::new(0.0, -e.z, e.y).normalize_or_zero();
        let mid = 0.5 * (b.p1 + b.p3);
        geom[b.strip] = ([mid.y, mid.z], (e.y * e.y + e.z * e.z).sqrt(), [n.y, n.z]);
        vortices.push(([b.p1.y, b.p1.z], -g));
        vortices.push(([b.p3.y, b.p3.z], g));
    }
    let mut cdi = 0.0;
    for s in 0..nstrips {
        let ([y, z], ds, [ny, nz]) = geom[s];
        let (mut vy, mut vz) = (0.0, 0.0);
        for &([yv, zv], g) in &vortices {
            let (dy, dz) = (y - yv, z - zv);
            let r2 = dy * dy + dz * dz;
            if r2 > 1e-24 * ds * ds {
                vy += -g * dz / (2.0 * PI * r2);
                vz += g * dy / (2.0 * PI * r2);
            }
        }
        cdi -= gamma[s] * (vy * ny + vz * nz) * ds;
    }
    let spanload = (0..nstrips).map(|s| (geom[s].0, 2.0 * gamma[s])).collect();
    (spanload, cdi / s_ref)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_segment_induces_the_biot_savart_velocity() {
        // Infinite line limit: v = Γ / (2π d) at distance d from a long segment.
        let v = segment(DVec3::new(0.0, 0.0, 1.0), DVec3::new(-1e6, 0.0, 0.0), DVec3::new(1e6, 0.0, 0.0));
        assert!((v.length() - 1.0 / (2.0 * PI)).abs() < 1e-9);
        // Semi-infinite line, abeam its start: half of that.
        let v = trailing(DVec3::new(0.0, 1.0, 0.0), DVec3::ZERO, 1.0);
        assert!((v.length() - 1.0 / (4.0 * PI)).abs() < 1e-15);
        assert!(v.z > 0.0, "right-hand rule about +x at +y gives +z");
    }

    /// The lanes give the scalar horseshoe's velocity, on and off its lines.
    #[test]
    fn horseshoe_lanes_agree_with_the_scalar_horseshoe() {
        let (p1, p3) = (DVec3::new(0.1, -0.3, 0.05), DVec3::new(0.4, 0.5, 0.2));
        let mut pts: Vec<DVec3> = (0..61)
            .map(|i| {
                let t = i as f64;
                DVec3::new((0.37 * t).sin() * 2.0, (0.11 * t).cos() * 1.5, (0.23 * t).sin() * 0.7)
            })
            .collect();
        // On the bound segment, at its ends, on a trailing leg: zero there.
        pts.extend([p1, p3, 0.5 * (p1 + p3), p3 + DVec3::X * 2.0, p1 - DVec3::X]);
        for c in pts.chunks(W) {
            let lane = |f: fn(DVec3) -> f64| F(std::array::from_fn(|l| f(c[l.min(c.len() - 1)])));
            let v = horseshoe_lanes([lane(|p| p.x), lane(|p| p.y), lane(|p| p.z)], p1, p3);
            for (l, &p) in c.iter().enumerate() {
                let want = horseshoe(p, p1, p3);
                let got = DVec3::new(v[0].0[l], v[1].0[l], v[2].0[l]);
                assert!((got - want).length() <= 1e-14 * want.length().max(1.0), "{p}: {got} vs {want}");
            }
        }
    }
}
