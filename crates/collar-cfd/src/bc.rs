//! Boundary conditions: a boundary state W_b from the interior state W_i (reconstructed at the
//! face) and the outward unit normal n; the boundary flux is the exact flux F(W_b)·S.
//!
//! - [`BcKind::FarField`]: characteristic far field with the Riemann invariants
//!   R± = u_n ± 2c/(γ−1): R⁺ from the interior, R⁻ from the exterior state (free stream, or a
//!   per-face state set with `EulerSolver::set_exterior`), entropy p/ρ^γ and tangential
//!   velocity from the upwind side; supersonic in- and outflow take the exterior and interior
//!   state;
//! - [`BcKind::SlipWall`] and [`BcKind::Symmetry`]: the interior state with its normal velocity
//!   removed (identical for the Euler equations; kept apart for viscous walls later);
//! - [`BcKind::SubsonicInflow`]: total pressure and temperature and a flow direction given,
//!   static pressure extrapolated from the interior;
//! - [`BcKind::SubsonicOutflow`]: static pressure given; entropy and the outgoing invariant
//!   R⁺ extrapolated (supersonic outflow extrapolates everything).

use crate::error::CfdError;
use crate::gas::{FreeStream, Gas, Prim};
use collar_mesh::Mesh;
use glam::DVec3;

/// The kind of boundary condition of a patch. Dimensional values in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum BcKind {
    /// Characteristic far field.
    FarField,
    /// Inviscid (slip) wall.
    SlipWall,
    /// Symmetry plane (also the two planes of a 2-D mesh extruded to one layer).
    Symmetry,
    /// Subsonic inflow at total pressure (Pa) and total temperature (K) along `direction`
    /// (into the domain; normalised here).
    SubsonicInflow {
        /// Total pressure p₀ in Pa.
        total_pressure: f64,
        /// Total temperature T₀ in K.
        total_temperature: f64,
        /// Flow direction (need not be unit length).
        direction: DVec3,
    },
    /// Subsonic outflow at static pressure (Pa).
    SubsonicOutflow {
        /// Static pressure in Pa.
        pressure: f64,
    },
}

/// A boundary condition in solver (non-dimensional) form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Bc {
    FarField,
    Wall,
    Inflow { p0: f64, t0: f64, dir: DVec3 },
    Outflow { p: f64 },
}

/// Assignment of boundary conditions to mesh patches by name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BcMap {
    entries: Vec<(String, BcKind)>,
}

impl BcMap {
    /// An empty map.
    pub fn new() -> Self {
        BcMap::default()
    }

    /// Assigns `kind` to the patch `patch` (a later assignment replaces an earlier one).
    pub fn with(mut self, patch: &str, kind: BcKind) -> Self {
        self.set_mut(patch, kind);
        self
    }

    /// Assigns `kind` to the patch `patch` in place.
    pub fn set_mut(&mut self, patch: &str, kind: BcKind) {
        self.entries.retain(|(n, _)| n != patch);
        self.entries.push((patch.to_string(), kind));
    }

    /// The kind assigned to `patch`.
    pub fn get(&self, patch: &str) -> Option<BcKind> {
        self.entries.iter().find(|(n, _)| n == patch).map(|e| e.1)
    }

    /// The boundary condition of every patch of `mesh`, in patch order. A patch without an
    /// assignment, a name the mesh lacks, and invalid values are errors.
    pub(crate) fn resolve(&self, mesh: &Mesh, fs: &FreeStream) -> Result<Vec<Bc>, CfdError> {
        let names: Vec<String> = mesh.patches().iter().map(|p| p.name.clone()).collect();
        if let Some((n, _)) = self.entries.iter().find(|(n, _)| !names.contains(n)) {
            return Err(CfdError::UnknownPatch { patch: n.clone(), patches: names });
        }
        let mut out = Vec::with_capacity(names.len());
        for patch in mesh.patches() {
            // Patches without faces need no condition.
            let Some(kind) = self.get(&patch.name) else {
                if patch.size == 0 {
                    out.push(Bc::Wall);
                    continue;
                }
                return Err(CfdError::MissingBoundaryCondition {
                    patch: patch.name.clone(),
                    assigned: self.entries.iter().map(|e| e.0.clone()).collect(),
                });
            };
            out.push(match kind {
                BcKind::FarField => Bc::FarField,
                BcKind::SlipWall | BcKind::Symmetry => Bc::Wall,
                BcKind::SubsonicInflow { total_pressure, total_temperature, direction } => {
                    positive("total_pressure", total_pressure)?;
                    positive("total_temperature", total_temperature)?;
                    let l = direction.length();
                    if !(l.is_finite() && l > 0.0) {
                        return Err(CfdError::Input {
                            name: "direction",
                            value: l,
                            reason: "inflow direction must be finite and non-zero",
                        });
                    }
                    Bc::Inflow {
                        p0: total_pressure / fs.pressure_scale(),
                        t0: total_temperature / fs.temperature,
                        dir: direction / l,
                    }
                }
                BcKind::SubsonicOutflow { pressure } => {
                    positive("pressure", pressure)?;
                    Bc::Outflow { p: pressure / fs.pressure_scale() }
                }
            });
        }
        Ok(out)
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), CfdError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(CfdError::Input { name, value, reason: "must be finite and > 0" })
    }
}

/// The boundary state for interior state `wi`, outward unit normal `n` and exterior state `we`
/// (used by the far field only).
#[inline]
pub(crate) fn boundary_state(bc: &Bc, gas: &Gas, wi: &Prim, n: DVec3, we: &Prim) -> Prim {
    let g = gas.gamma;
    let ui = DVec3::new(wi[1], wi[2], wi[3]);
    let uni = ui.dot(n);
    match *bc {
        Bc::Wall => {
            let u = ui - uni * n;
            [wi[0], u.x, u.y, u.z, wi[4]]
        }
        Bc::FarField => {
            let ci = gas.sound_speed(wi);
            if uni >= ci {
                return *wi;
            }
            if uni <= -ci {
                return *we;
            }
            let ue = DVec3::new(we[1], we[2], we[3]);
            let une = ue.dot(n);
            let ce = gas.sound_speed(we);
            let rp = uni + 2.0 * ci / (g - 1.0);
            let rm = une - 2.0 * ce / (g - 1.0);
            let unb = 0.5 * (rp + rm);
            let cb = 0.25 * (g - 1.0) * (rp - rm);
            let (src, un_src, u_src) = if unb > 0.0 { (wi, uni, ui) } else { (we, une, ue) };
            let s = src[4] / src[0].powf(g);
            let rho = (cb * cb / (g * s)).powf(1.0 / (g - 1.0));
            let u = u_src + (unb - un_src) * n;
            [rho, u.x, u.y, u.z, rho * cb * cb / g]
        }
        Bc::Inflow { p0, t0, dir } => {
            let p = wi[4].min(p0);
            let m2 = 2.0 / (g - 1.0) * ((p0 / p).powf((g - 1.0) / g) - 1.0);
            let t = t0 / (1.0 + 0.5 * (g - 1.0) * m2);
            let u = m2.max(0.0).sqrt() * t.sqrt() * dir;
            [g * p / t, u.x, u.y, u.z, p]
        }
        Bc::Outflow { p } => {
            let ci = gas.sound_speed(wi);
            if uni >= ci {
                return *wi;
            }
            let rho = wi[0] * (p / wi[4]).powf(1.0 / g);
            let cb = (g * p / rho).sqrt();
            let unb = uni + 2.0 / (g - 1.0) * (ci - cb);
            let u = ui + (unb - uni) * n;
            [rho, u.x, u.y, u.z, p]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bc_far_field_returns_free_stream_for_free_stream() {
        let fs = FreeStream::new(0.6, 0.1, 0.05, 1.4).unwrap();
        let w = fs.prim();
        for n in [DVec3::X, DVec3::new(-0.6, 0.8, 0.0), DVec3::new(0.0, 0.6, -0.8)] {
            let b = boundary_state(&Bc::FarField, &fs.gas, &w, n, &w);
            for k in 0..5 {
                assert!((b[k] - w[k]).abs() < 1e-14, "{k}: {} vs {}", b[k], w[k]);
            }
        }
    }

    #[test]
    fn bc_slip_wall_removes_normal_velocity() {
        let g = Gas::new(1.4).unwrap();
        let n = DVec3::new(0.6, 0.8, 0.0);
        let b = boundary_state(&Bc::Wall, &g, &[1.0, 0.3, 0.2, 0.1, 0.7], n, &[0.0; 5]);
        assert!((b[1] * n.x + b[2] * n.y + b[3] * n.z).abs() < 1e-16);
        assert_eq!((b[0], b[3], b[4]), (1.0, 0.1, 0.7));
    }

    #[test]
    fn bc_inflow_recovers_total_conditions() {
        let g = Gas::new(1.4).unwrap();
        let (p0, t0) = (0.9, 1.1);
        let b =
            boundary_state(&Bc::Inflow { p0, t0, dir: DVec3::X }, &g, &[1.0, 0.3, 0.0, 0.0, 0.8], -DVec3::X, &[0.0; 5]);
        let t = 1.4 * b[4] / b[0];
        let m2 = b[1] * b[1] / t;
        assert!((t * (1.0 + 0.2 * m2) - t0).abs() < 1e-14);
        assert!((b[4] * (1.0 + 0.2 * m2).powf(3.5) - p0).abs() < 1e-14);
    }

    #[test]
    fn bc_map_names_missing_and_unknown_patches() {
        let mesh = collar_mesh::generate::box_mesh(
            [1, 1, 1],
            DVec3::ZERO,
            DVec3::ONE,
            collar_mesh::generate::BoxCells::Hexahedra,
        )
        .unwrap();
        let fs = FreeStream::new(0.5, 0.0, 0.0, 1.4).unwrap();
        let mut map = BcMap::new();
        for p in ["xmin", "xmax", "ymin", "ymax", "zmin"] {
            map.set_mut(p, BcKind::FarField);
        }
        match map.resolve(&mesh, &fs) {
            Err(CfdError::MissingBoundaryCondition { patch, .. }) => assert_eq!(patch, "zmax"),
            other => panic!("expected a missing-BC error, got {other:?}"),
        }
        let map = map.with("zmax", BcKind::SlipWall).with("wing", BcKind::SlipWall);
        let e = map.resolve(&mesh, &fs).unwrap_err();
        assert!(e.to_string().contains("`wing`"), "{e}");
    }
}
