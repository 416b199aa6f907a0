//! Sparse assembly and the reduction to the free DOFs.
//!
//! The global ("g-set") DOFs are the six components of every grid in its displacement frame. A
//! reduction u_g = T u_f removes single-point constraints (rows of T empty) and eliminates the
//! dependent DOFs of rigid links exactly (their rows are the link's coefficients on independent
//! DOFs, substituted recursively when links are chained); K_f = Tᵀ K_g T, M_f = Tᵀ M_g T and loads
//! f_f = Tᵀ f_g, so virtual work is the same in both sets. DOFs that end up with neither stiffness
//! nor mass (e.g. the rotations of a grid joined only by rods) are constrained automatically and
//! listed; a DOF with mass but no stiffness is an error naming it.

use super::{ElementDofs, FeModel};
use crate::StructureError;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, MatRef, Par};
use std::collections::HashMap;

/// Sparse matrix type of the FE solver.
pub type Sparse = SparseColMat<usize, f64>;

/// Dependent DOFs: the link id and the coefficients on other global DOFs.
type Dependent = HashMap<usize, (u32, Vec<(usize, f64)>)>;

/// Relative size below which a diagonal entry counts as zero.
const ZERO_DIAGONAL: f64 = 1e-12;

/// Global matrices over all 6 × grids DOFs (grid frames).
#[derive(Debug, Clone)]
pub struct Global {
    /// Stiffness.
    pub stiffness: Sparse,
    /// Mass.
    pub mass: Sparse,
    /// Viscous damping.
    pub damping: Sparse,
}

/// The map u_g = T u_f from the free DOFs to all DOFs.
#[derive(Debug, Clone)]
pub struct Reduction {
    /// For every global DOF, its coefficients on the free DOFs.
    rows: Vec<Vec<(usize, f64)>>,
    /// The global DOF of each free DOF.
    free: Vec<usize>,
}

impl Reduction {
    /// Number of free DOFs.
    pub fn free_count(&self) -> usize {
        self.free.len()
    }

    /// Number of global DOFs.
    pub fn global_count(&self) -> usize {
        self.rows.len()
    }

    /// The global DOF index (6 × grid + component) of each free DOF.
    pub fn free_dofs(&self) -> &[usize] {
        &self.free
    }

    /// u_g = T u_f, column by column.
    pub fn expand(&self, uf: MatRef<'_, f64>) -> Mat<f64> {
        Mat::from_fn(self.rows.len(), uf.ncols(), |i, j| self.rows[i].iter().map(|&(a, t)| t * uf[(a, j)]).sum())
    }

    /// f_f = Tᵀ f_g, column by column.
    pub fn restrict(&self, fg: MatRef<'_, f64>) -> Mat<f64> {
        let mut out = Mat::zeros(self.free.len(), fg.ncols());
        for (i, row) in self.rows.iter().enumerate() {
            for &(a, t) in row {
                for j in 0..fg.ncols() {
                    out[(a, j)] += t * fg[(i, j)];
                }
            }
        }
        out
    }

    /// Tᵀ A T for a global matrix A.
    pub fn reduce(&self, a: &Sparse) -> Result<Sparse, StructureError> {
        if self.rows.iter().all(|r| r.len() <= 1 && r.iter().all(|&(_, t)| t == 1.0)) {
            return Ok(self.select(a));
        }
        let mut trip = Vec::with_capacity(a.compute_nnz());
        for t in a.as_ref().triplet_iter() {
            for &(ca, ta) in &self.rows[t.row] {
                for &(cb, tb) in &self.rows[t.col] {
                    trip.push(Triplet::new(ca, cb, ta * tb * *t.val));
                }
            }
        }
        let n = self.free.len();
        Sparse::try_new_from_triplets(n, n, &trip).map_err(|e| StructureError::Numerical(format!("{e:?}")))
    }
}

impl Reduction {
    /// Tᵀ A T when T only selects DOFs: the free rows and columns of A, kept in order (no sort).
    fn select(&self, a: &Sparse) -> Sparse {
        let n = self.free.len();
        let mut new_index = vec![usize::MAX; self.rows.len()];
        for (j, &d) in self.free.iter().enumerate() {
            new_index[d] = j;
        }
        let ar = a.as_ref();
        let (col_ptr, row_idx, val) = (ar.col_ptr(), ar.row_idx(), ar.val());
        let mut ptr = Vec::with_capacity(n + 1);
        let mut rows = Vec::new();
        let mut vals = Vec::new();
        ptr.push(0);
        for &d in &self.free {
            for k in col_ptr[d]..col_ptr[d + 1] {
                let r = new_index[row_idx[k]];
                if r != usize::MAX {
                    rows.push(r);
                    vals.push(val[k]);
                }
            }
            ptr.push(rows.len());
        }
        let symbolic = faer::sparse::SymbolicSparseColMat::new_checked(n, n, ptr, None, rows);
        Sparse::new(symbolic, vals)
    }
}

/// Assembled matrices over the free DOFs.
#[derive(Debug, Clone)]
pub struct Assembled {
    /// Stiffness over the free DOFs.
    pub stiffness: Sparse,
    /// Mass over the free DOFs.
    pub mass: Sparse,
    /// Viscous damping over the free DOFs.
    pub damping: Sparse,
    /// (grid index, component) of each free DOF.
    pub dofs: Vec<(usize, usize)>,
    /// u_g = T u_f.
    pub reduction: Reduction,
    /// DOFs without stiffness and mass that were constrained automatically (grid, component).
    pub auto_constrained: Vec<(usize, usize)>,
    /// The global matrices it was reduced from.
    pub global: Global,
}

/// y = A x for a sparse A.
pub fn multiply(a: &Sparse, x: MatRef<'_, f64>) -> Mat<f64> {
    let mut y = Mat::zeros(a.nrows(), x.ncols());
    faer::sparse::linalg::matmul::sparse_dense_matmul(y.as_mut(), Accum::Replace, a.as_ref(), x, 1.0, Par::Seq);
    y
}

/// The diagonal of a sparse matrix.
pub fn diagonal(a: &Sparse) -> Vec<f64> {
    let mut d = vec![0.0; a.nrows()];
    for t in a.as_ref().triplet_iter() {
        if t.row == t.col {
            d[t.row] += *t.val;
        }
    }
    d
}

fn component_name(c: usize) -> &'static str {
    ["u (1)", "v (2)", "w (3)", "θx (4)", "θy (5)", "θz (6)"][c]
}

impl FeModel {
    /// Assemble the global stiffness, mass and damping over all grid DOFs.
    pub fn assemble_global(&self) -> Result<Global, StructureError> {
        let n = 6 * self.grids.len();
        let (mut kt, mut mt, mut ct) = (Vec::new(), Vec::new(), Vec::new());
        for e in &self.elements {
            let em = self.element_matrices(e)?;
            let (dofs, rot): (Vec<usize>, Option<Mat<f64>>) = match &em.dofs {
                ElementDofs::Scalar(d) => (d.iter().map(|(g, c)| 6 * g + c).collect(), None),
                ElementDofs::Grids(gs) => {
                    let dofs = gs.iter().flat_map(|g| (0..6).map(move |c| 6 * g + c)).collect();
                    // u_basic = B u_frame with B = diag(Λᵀ, Λᵀ) per grid.
                    let rot = gs.iter().any(|&g| self.grids[g].frame.is_some()).then(|| {
                        Mat::from_fn(6 * gs.len(), 6 * gs.len(), |i, j| {
                            if i / 3 != j / 3 {
                                return 0.0;
                            }
                            match self.grids[gs[i / 6]].frame {
                                Some(l) => l[j % 3][i % 3],
                                None => f64::from(u8::from(i == j)),
                            }
                        })
                    });
                    (dofs, rot)
                }
            };
            for (mat, out) in [(&em.stiffness, &mut kt), (&em.mass, &mut mt), (&em.damping, &mut ct)] {
                let Some(a) = mat else { continue };
                let rotated;
                let a = match &rot {
                    Some(b) => {
                        rotated = b.transpose() * a * b;
                        &rotated
                    }
                    None => a,
                };
                let mut nonfinite = None;
                for j in 0..a.ncols() {
                    for i in 0..a.nrows() {
                        if !a[(i, j)].is_finite() {
                            nonfinite = Some(a[(i, j)]);
                        }
                    }
                }
                if let Some(v) = nonfinite {
                    return Err(StructureError::Element {
                        kind: e.kind(),
                        id: e.id(),
                        message: format!("its matrices have a non-finite entry {v}"),
                    });
                }
                for (j, &dj) in dofs.iter().enumerate() {
                    for (i, &di) in dofs.iter().enumerate() {
                        let v = a[(i, j)];
                        if v != 0.0 {
                            out.push(Triplet::new(di, dj, v));
                        }
                    }
                }
            }
        }
        let build = |t: &[Triplet<usize, usize, f64>]| {
            Sparse::try_new_from_triplets(n, n, t).map_err(|e| StructureError::Numerical(format!("{e:?}")))
        };
        Ok(Global { stiffness: build(&kt)?, mass: build(&mt)?, damping: build(&ct)? })
    }

    /// The reduction over the model's constraints and links, with `extra` DOFs also constrained.
    pub fn reduction(&self, extra: &[(usize, usize)]) -> Result<Reduction, StructureError> {
        let ng = 6 * self.grids.len();
        let mut fixed = vec![false; ng];
        for &(g, c) in self.constraints.iter().chain(extra) {
            if g >= self.grids.len() || c > 5 {
                return Err(StructureError::Model(format!(
                    "a constraint names grid index {g}, component {}, which does not exist",
                    c + 1
                )));
            }
            fixed[6 * g + c] = true;
        }
        // Dependent DOFs and their coefficients on other global DOFs.
        let mut dependent: Dependent = HashMap::new();
        for link in &self.links {
            for (dof, coefs) in link.equations(self)? {
                if fixed[dof] {
                    return Err(StructureError::Link {
                        id: link.id(),
                        message: format!(
                            "grid {} component {} is both constrained and dependent",
                            self.grids[dof / 6].id,
                            dof % 6 + 1
                        ),
                    });
                }
                if let Some((other, _)) = dependent.insert(dof, (link.id(), coefs)) {
                    return Err(StructureError::Link {
                        id: link.id(),
                        message: format!(
                            "grid {} component {} is already dependent in rigid link {other}",
                            self.grids[dof / 6].id,
                            dof % 6 + 1
                        ),
                    });
                }
            }
        }
        let free: Vec<usize> = (0..ng).filter(|d| !fixed[*d] && !dependent.contains_key(d)).collect();
        let mut col = vec![usize::MAX; ng];
        for (j, &d) in free.iter().enumerate() {
            col[d] = j;
        }
        // Resolve dependent rows recursively (links may hang on other links), detecting cycles.
        let mut rows: Vec<Option<Vec<(usize, f64)>>> = (0..ng)
            .map(|d| {
                if fixed[d] {
                    Some(vec![])
                } else if col[d] != usize::MAX {
                    Some(vec![(col[d], 1.0)])
                } else {
                    None
                }
            })
            .collect();
        fn resolve(
            d: usize,
            rows: &mut [Option<Vec<(usize, f64)>>],
            dependent: &Dependent,
            visiting: &mut Vec<usize>,
        ) -> Result<(), u32> {
            if rows[d].is_some() {
                return Ok(());
            }
            let (id, coefs) = &dependent[&d];
            if visiting.contains(&d) {
                return Err(*id);
            }
            visiting.push(d);
            let mut acc: HashMap<usize, f64> = HashMap::new();
            for &(src, c) in coefs {
                resolve(src, rows, dependent, visiting)?;
                for &(j, t) in rows[src].as_ref().expect("resolved") {
                    *acc.entry(j).or_default() += c * t;
                }
            }
            visiting.pop();
            let mut row: Vec<(usize, f64)> = acc.into_iter().filter(|(_, t)| *t != 0.0).collect();
            row.sort_by_key(|(j, _)| *j);
            rows[d] = Some(row);
            Ok(())
        }
        for d in 0..ng {
            resolve(d, &mut rows, &dependent, &mut Vec::new()).map_err(|id| StructureError::Link {
                id,
                message: "its dependent DOFs depend on themselves through a chain of rigid links".into(),
            })?;
        }
        Ok(Reduction { rows: rows.into_iter().map(|r| r.expect("resolved")).collect(), free })
    }

    /// Assemble and reduce to the free DOFs, constraining DOFs that have neither stiffness nor mass.
    pub fn assemble(&self) -> Result<Assembled, StructureError> {
        if self.grids.is_empty() {
            return Err(StructureError::Model("the model has no grids".into()));
        }
        let global = self.assemble_global()?;
        // DOFs that no link touches and that have neither stiffness nor mass are constrained up
        // front; the loop below catches the rest after the reduction.
        let mut linked = vec![false; 6 * self.grids.len()];
        for link in &self.links {
            for (dof, coefs) in link.equations(self)? {
                linked[dof] = true;
                coefs.iter().for_each(|(d, _)| linked[*d] = true);
            }
        }
        let (kd, md) = (diagonal(&global.stiffness), diagonal(&global.mass));
        let kmax = kd.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let mmax = md.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let constrained: std::collections::HashSet<(usize, usize)> = self.constraints.iter().copied().collect();
        let mut extra: Vec<(usize, usize)> = (0..kd.len())
            .filter(|&d| {
                !linked[d]
                    && !constrained.contains(&(d / 6, d % 6))
                    && kd[d].abs() <= ZERO_DIAGONAL * kmax
                    && md[d].abs() <= ZERO_DIAGONAL * mmax
            })
            .map(|d| (d / 6, d % 6))
            .collect();
        loop {
            let reduction = self.reduction(&extra)?;
            let stiffness = reduction.reduce(&global.stiffness)?;
            let mass = reduction.reduce(&global.mass)?;
            let (kd, md) = (diagonal(&stiffness), diagonal(&mass));
            let kmax = kd.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let mmax = md.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let mut new = Vec::new();
            for (j, &d) in reduction.free.iter().enumerate() {
                if kd[j].abs() <= ZERO_DIAGONAL * kmax {
                    let (g, c) = (d / 6, d % 6);
                    if md[j].abs() > ZERO_DIAGONAL * mmax {
                        return Err(StructureError::Mechanism(format!(
                            "grid {} component {} has mass but no stiffness",
                            self.grids[g].id,
                            component_name(c)
                        )));
                    }
                    new.push((g, c));
                }
            }
            if new.is_empty() {
                let damping = reduction.reduce(&global.damping)?;
                let dofs = reduction.free.iter().map(|d| (d / 6, d % 6)).collect();
                if reduction.free.is_empty() {
                    return Err(StructureError::Model("every DOF of the model is constrained".into()));
                }
                return Ok(Assembled { stiffness, mass, damping, dofs, reduction, auto_constrained: extra, global });
            }
            extra.extend(new);
        }
    }
}
