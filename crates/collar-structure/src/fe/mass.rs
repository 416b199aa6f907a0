//! The concentrated mass with offset and full inertia tensor (Nastran's CONM2).
//!
//! With the mass centre at x from the grid, its motion is u_c = u + θ × x = u − X θ with X = [x]×, and
//! the 6 × 6 grid mass matrix is Sᵀ diag(m I, J) S with S = [[I, −X], [0, I]]:
//! [[m I, −m X], [m X, J − m X X]], where −m X X = m (|x|² I − x xᵀ) is the parallel-axis term.

use faer::Mat;

/// The 6 × 6 mass matrix at the grid, basic axes.
pub fn concentrated(mass: f64, offset: [f64; 3], inertia: [[f64; 3]; 3]) -> Result<Mat<f64>, String> {
    if !(mass.is_finite() && mass >= 0.0) {
        return Err(format!("mass {mass} must be finite and ≥ 0"));
    }
    if offset.iter().chain(inertia.iter().flatten()).any(|v| !v.is_finite()) {
        return Err("offset and inertia must be finite".into());
    }
    for i in 0..3 {
        for j in 0..i {
            if (inertia[i][j] - inertia[j][i]).abs() > 1e-12 * (inertia[i][i].abs() + inertia[j][j].abs()) {
                return Err(format!(
                    "the inertia tensor is not symmetric (entries {}{} and {}{})",
                    i + 1,
                    j + 1,
                    j + 1,
                    i + 1
                ));
            }
        }
    }
    let j = Mat::from_fn(3, 3, |r, c| inertia[r][c]);
    if j.self_adjoint_eigenvalues(faer::Side::Lower).map_or(true, |ev| ev.iter().any(|&e| e < -1e-12 * (e.abs() + 1.0)))
    {
        return Err("the inertia tensor is not positive semi-definite".into());
    }
    let x = offset;
    let skew = [[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]];
    let xx = |r: usize, c: usize| (0..3).map(|k| skew[r][k] * skew[k][c]).sum::<f64>();
    Ok(Mat::from_fn(6, 6, |r, c| match (r < 3, c < 3) {
        (true, true) => {
            if r == c {
                mass
            } else {
                0.0
            }
        }
        (true, false) => -mass * skew[r][c - 3],
        (false, true) => mass * skew[r - 3][c],
        (false, false) => inertia[r - 3][c - 3] - mass * xx(r - 3, c - 3),
    }))
}
