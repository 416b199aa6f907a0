//! Rigid-body motion of a finite-element model: rigid-body modes about a reference point and the
//! grid-point weight generator (total mass, centre of gravity, inertia tensor), as Nastran's GRDPNT.

use super::FeModel;
use crate::StructureError;
use faer::Mat;
use glam::DVec3;

/// The six rigid-body modes about `reference` over all 6 × grids DOFs (translations x, y, z, then
/// rotations about x, y, z of the basic axes): for a grid at r, translation e_i gives u = e_i;
/// rotation e_i gives u = e_i × (r − r₀), θ = e_i; components in each grid's frame.
pub fn rigid_body_modes(model: &FeModel, reference: [f64; 3]) -> Mat<f64> {
    let r0 = DVec3::from(reference);
    let n = 6 * model.grids.len();
    let basic = Mat::from_fn(n, 6, |dof, mode| {
        let (g, c) = (dof / 6, dof % 6);
        let r = DVec3::from(model.grids[g].position) - r0;
        if mode < 3 {
            f64::from(u8::from(c == mode))
        } else {
            let axis = [DVec3::X, DVec3::Y, DVec3::Z][mode - 3];
            if c < 3 { axis.cross(r)[c] } else { f64::from(u8::from(c - 3 == mode - 3)) }
        }
    });
    Mat::from_fn(n, 6, |dof, mode| {
        let (g, c) = (dof / 6, dof % 6);
        match model.grids[g].frame {
            Some(l) => (0..3).map(|k| l[c % 3][k] * basic[(6 * g + 3 * (c / 3) + k, mode)]).sum(),
            None => basic[(dof, mode)],
        }
    })
}

/// Mass properties of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    /// Total mass in kg.
    pub mass: f64,
    /// Centre of gravity in m (basic axes).
    pub center_of_gravity: [f64; 3],
    /// The 6 × 6 rigid-body mass matrix about the reference point.
    pub rigid_mass: Mat<f64>,
    /// Inertia tensor about the reference point (kg·m²), with I_xy = −Σ m x y convention: the
    /// rotational block of the rigid-body mass matrix.
    pub inertia_reference: [[f64; 3]; 3],
    /// Inertia tensor about the centre of gravity (kg·m²).
    pub inertia_cg: [[f64; 3]; 3],
}

/// The grid-point weight generator: M_RR = Φ_Rᵀ M Φ_R about `reference`, from the full
/// (unconstrained) mass matrix.
pub fn mass_properties(model: &FeModel, reference: [f64; 3]) -> Result<MassProperties, StructureError> {
    let global = model.assemble_global()?;
    let phi = rigid_body_modes(model, reference);
    let mrr = phi.transpose() * super::assembly::multiply(&global.mass, phi.as_ref());
    mass_properties_from(&mrr, reference)
}

/// Mass properties from the 6 × 6 rigid-body mass matrix about `reference`.
pub fn mass_properties_from(mrr: &Mat<f64>, reference: [f64; 3]) -> Result<MassProperties, StructureError> {
    let mrr = mrr.clone();
    let mass = mrr[(0, 0)];
    if !(mass.is_finite() && mass > 0.0) {
        return Err(StructureError::Numerical(format!("the model's total mass is {mass}")));
    }
    // M_RR = [[m I, −m [c×]], [m [c×], J_ref]] with c the CG offset from the reference.
    let c = DVec3::new(mrr[(1, 5)], mrr[(2, 3)], mrr[(0, 4)]) / mass;
    let cg = (DVec3::from(reference) + c).to_array();
    let jref = [
        [mrr[(3, 3)], mrr[(3, 4)], mrr[(3, 5)]],
        [mrr[(4, 3)], mrr[(4, 4)], mrr[(4, 5)]],
        [mrr[(5, 3)], mrr[(5, 4)], mrr[(5, 5)]],
    ];
    // Parallel axes: J_cg = J_ref − m (|c|² I − c cᵀ).
    let cv = c.to_array();
    let mut jcg = jref;
    for i in 0..3 {
        for j in 0..3 {
            let d = if i == j { c.length_squared() } else { 0.0 } - cv[i] * cv[j];
            jcg[i][j] -= mass * d;
        }
    }
    Ok(MassProperties { mass, center_of_gravity: cg, rigid_mass: mrr, inertia_reference: jref, inertia_cg: jcg })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::{Element, Grid};

    /// Three point masses: analytic mass, CG and inertia tensor.
    #[test]
    fn weight_generator_reproduces_point_masses() {
        let pts = [([1.0, 0.0, 0.0], 2.0), ([0.0, 2.0, 0.0], 3.0), ([0.0, 0.0, -1.0], 5.0)];
        let model = FeModel {
            grids: pts.iter().enumerate().map(|(i, (p, _))| Grid::new(i as u32 + 1, *p)).collect(),
            elements: pts
                .iter()
                .enumerate()
                .map(|(i, (_, m))| Element::Mass {
                    id: i as u32 + 1,
                    grid: i,
                    mass: *m,
                    offset: [0.0; 3],
                    inertia: [[0.0; 3]; 3],
                })
                .collect(),
            ..Default::default()
        };
        let mp = mass_properties(&model, [0.0; 3]).unwrap();
        assert!((mp.mass - 10.0).abs() < 1e-12);
        let cg = [0.2, 0.6, -0.5];
        for (got, want) in mp.center_of_gravity.iter().zip(cg) {
            assert!((got - want).abs() < 1e-12);
        }
        // About the origin: I_xx = Σ m (y² + z²) = 3·4 + 5·1 = 17, I_yy = 2 + 5 = 7, I_zz = 2 + 12 = 14,
        // products I_xy = −Σ m x y = 0, I_xz = −Σ m x z = 0, I_yz = −Σ m y z = 0.
        let want = [[17.0, 0.0, 0.0], [0.0, 7.0, 0.0], [0.0, 0.0, 14.0]];
        for (row, wrow) in mp.inertia_reference.iter().zip(want) {
            for (got, w) in row.iter().zip(wrow) {
                assert!((got - w).abs() < 1e-12);
            }
        }
        // About the CG: I_xx = 17 − 10 (0.36 + 0.25) = 10.9; I_xy = 0 + 10·0.2·0.6 = 1.2.
        assert!((mp.inertia_cg[0][0] - 10.9).abs() < 1e-12);
        assert!((mp.inertia_cg[0][1] - 1.2).abs() < 1e-12);
        assert!((mp.inertia_cg[1][2] - (10.0 * 0.6 * -0.5)).abs() < 1e-12);
    }
}
