//! The lowest modes of K φ = λ M φ (λ = ω²) by shift-invert, for K symmetric positive
//! semi-definite and M symmetric positive semi-definite (massless DOFs allowed).
//!
//! With a shift σ ≤ 0 below every eigenvalue, K_σ = K − σ M is positive definite and is factored
//! once (Cholesky); the operator A = K_σ⁻¹ M is self-adjoint in the M inner product, with
//! eigenvalues θ = 1/(λ − σ): the lowest modes are its largest. Rigid-body modes and mechanisms
//! (λ = 0) are found like any other mode. Two paths:
//! - dense (small models): L⁻¹ M L⁻ᵀ with K_σ = L Lᵀ, all eigenpairs;
//! - sparse: block Lanczos in the M inner product with full reorthogonalization and thick
//!   restarts (Krylov–Schur-like: Ritz vectors kept, the residual block continues the basis);
//!   blocks handle repeated eigenvalues (six rigid-body modes, symmetric structures). A Ritz pair
//!   (θ, y) has converged when ‖A y − θ y‖_M ≤ tol · θ; the residual of the original problem
//!   as a backward error ‖K φ − λ M φ‖ / ((‖K‖ + |λ| ‖M‖) ‖φ‖) is reported with each mode.
//!
//! The default shift is σ = −10⁻⁸ min_i(K_ii / M_ii) (Rayleigh quotients of unit vectors bound the
//! lowest eigenvalue from above, so this is small against the spectrum of interest while K_σ stays
//! well conditioned for free-free models).

use super::assembly::{Sparse, diagonal, multiply};
use crate::StructureError;
use faer::linalg::solvers::Solve;
use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
use faer::{Mat, MatRef, Par, Side};

/// Options of the modal solver.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ModeOptions {
    /// Number of modes wanted.
    pub count: usize,
    /// Shift σ in (rad/s)², ≤ 0 and below every eigenvalue; `None` for the default.
    pub shift: Option<f64>,
    /// Relative residual at which a mode counts as converged.
    pub tolerance: f64,
    /// Models with at most this many DOFs use the dense path.
    pub dense_limit: usize,
    /// Block size of the Lanczos iteration.
    pub block: usize,
    /// Maximum number of operator applications (solves) before giving up.
    pub max_solves: usize,
}

impl Default for ModeOptions {
    fn default() -> Self {
        ModeOptions { count: 10, shift: None, tolerance: 1e-10, dense_limit: 1200, block: 6, max_solves: 5000 }
    }
}

impl ModeOptions {
    /// Options for `count` modes.
    pub fn new(count: usize) -> Self {
        ModeOptions { count, ..Default::default() }
    }
}

/// Modes, lowest first.
#[derive(Debug, Clone)]
pub struct Modes {
    /// Eigenvalues λ = ω² in (rad/s)².
    pub eigenvalues: Vec<f64>,
    /// Mass-normalized shapes (φᵀ M φ = 1), one column each.
    pub vectors: Mat<f64>,
    /// Backward error of each mode, ‖K φ − λ M φ‖ / ((‖K‖ + |λ| ‖M‖) ‖φ‖).
    pub residuals: Vec<f64>,
    /// The shift used.
    pub shift: f64,
    /// Operator applications (solves) used.
    pub solves: usize,
}

impl Modes {
    /// Natural frequencies in Hz (0 for λ ≤ 0).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues.iter().map(|&l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect()
    }
}

/// A small seeded generator for starting vectors (xorshift64*).
pub(crate) struct Random(pub(crate) u64);

impl Random {
    pub(crate) fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

fn default_shift(k: &Sparse, m: &Sparse) -> Result<f64, StructureError> {
    let (kd, md) = (diagonal(k), diagonal(m));
    let mmax = md.iter().fold(0.0f64, |a, b| a.max(*b));
    if mmax.is_nan() || mmax <= 0.0 {
        return Err(StructureError::Model("the model has no mass".into()));
    }
    let ratio =
        kd.iter().zip(&md).filter(|(_, m)| **m > 1e-14 * mmax).map(|(k, m)| k / m).fold(f64::INFINITY, f64::min);
    Ok(-1e-8 * ratio.max(f64::MIN_POSITIVE))
}

/// The lowest `opts.count` modes of K φ = λ M φ.
pub fn lowest_modes(k: &Sparse, m: &Sparse, opts: &ModeOptions) -> Result<Modes, StructureError> {
    let n = k.nrows();
    if n == 0 || opts.count == 0 {
        return Err(StructureError::Empty);
    }
    let sigma = match opts.shift {
        Some(s) if s.is_finite() && s <= 0.0 => s,
        Some(s) => {
            return Err(StructureError::InvalidParameter {
                name: "shift",
                value: s,
                expected: "a finite number ≤ 0 (rad/s)², below every eigenvalue",
            });
        }
        None => default_shift(k, m)?,
    };
    let ks = add(k, m, -sigma);
    let not_pd = || {
        StructureError::Numerical(format!(
            "K − σM with σ = {sigma:e} is not positive definite: the stiffness is indefinite or the shift is \
             above the lowest eigenvalue"
        ))
    };
    let (values, vectors, solves) = if n <= opts.dense_limit {
        let (v, x) = dense(&ks, m, opts.count).ok_or_else(not_pd)?;
        (v, x, n)
    } else {
        let llt = ks.sp_cholesky(Side::Lower).map_err(|_| not_pd())?;
        let apply = |x: MatRef<'_, f64>| llt.solve(multiply(m, x));
        lanczos(&apply, m, n, opts)?
    };
    let eigenvalues: Vec<f64> = values.iter().map(|t| sigma + 1.0 / t).collect();
    let residuals = residuals(k, m, &eigenvalues, vectors.as_ref());
    Ok(Modes { eigenvalues, vectors, residuals, shift: sigma, solves })
}

/// A + β B for sparse matrices of the same size with sorted columns (merged, no sort).
fn add(a: &Sparse, b: &Sparse, beta: f64) -> Sparse {
    let (a, b) = (a.as_ref(), b.as_ref());
    let n = a.ncols();
    let mut ptr = Vec::with_capacity(n + 1);
    let mut rows = Vec::with_capacity(a.compute_nnz() + b.compute_nnz());
    let mut vals = Vec::with_capacity(rows.capacity());
    ptr.push(0);
    for j in 0..n {
        let (ra, va) = (a.symbolic().row_idx_of_col_raw(j), a.val_of_col(j));
        let (rb, vb) = (b.symbolic().row_idx_of_col_raw(j), b.val_of_col(j));
        let (mut p, mut q) = (0, 0);
        while p < ra.len() || q < rb.len() {
            let next_a = (p < ra.len()).then(|| ra[p]);
            let next_b = (q < rb.len()).then(|| rb[q]);
            let (i, v) = match (next_a, next_b) {
                (Some(x), Some(y)) if x == y => {
                    p += 1;
                    q += 1;
                    (x, va[p - 1] + beta * vb[q - 1])
                }
                (Some(x), Some(y)) if x < y => {
                    p += 1;
                    (x, va[p - 1])
                }
                (Some(x), None) => {
                    p += 1;
                    (x, va[p - 1])
                }
                (_, Some(y)) => {
                    q += 1;
                    (y, beta * vb[q - 1])
                }
                (None, None) => break,
            };
            rows.push(i);
            vals.push(v);
        }
        ptr.push(rows.len());
    }
    Sparse::new(faer::sparse::SymbolicSparseColMat::new_checked(a.nrows(), n, ptr, None, rows), vals)
}

/// Backward errors ‖K φ − λ M φ‖ / ((‖K‖ + |λ| ‖M‖) ‖φ‖), Frobenius norms for the matrices.
fn residuals(k: &Sparse, m: &Sparse, lambda: &[f64], x: MatRef<'_, f64>) -> Vec<f64> {
    let fro = |a: &Sparse| a.as_ref().triplet_iter().map(|t| t.val * t.val).sum::<f64>().sqrt();
    let (kn, mn) = (fro(k), fro(m));
    let (kx, mx) = (multiply(k, x), multiply(m, x));
    (0..x.ncols())
        .map(|j| {
            let r = (kx.col(j) - mx.col(j) * lambda[j]).norm_l2();
            r / ((kn + lambda[j].abs() * mn) * x.col(j).norm_l2()).max(f64::MIN_POSITIVE)
        })
        .collect()
}

/// Dense: θ and mass-normalized vectors for the `count` largest θ > 0 of L⁻¹ M L⁻ᵀ.
fn dense(ks: &Sparse, m: &Sparse, count: usize) -> Option<(Vec<f64>, Mat<f64>)> {
    let llt = ks.to_dense().llt(Side::Lower).ok()?;
    let l = llt.L();
    let mut x = m.to_dense();
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
    let mut b = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, b.as_mut(), Par::Seq);
    let n = b.nrows();
    let b = Mat::from_fn(n, n, |i, j| 0.5 * (b[(i, j)] + b[(j, i)]));
    let evd = b.self_adjoint_eigen(Side::Lower).ok()?;
    let s = evd.S();
    let top = s.column_vector().iter().copied().fold(0.0f64, f64::max);
    let picked: Vec<usize> = (0..n).rev().filter(|&i| s[i] > 1e-13 * top).take(count).collect();
    let mut phi = Mat::from_fn(n, picked.len(), |i, j| evd.U()[(i, picked[j])]);
    solve_upper_triangular_in_place(l.transpose(), phi.as_mut(), Par::Seq);
    let theta: Vec<f64> = picked.iter().map(|&i| s[i]).collect();
    let mphi = multiply(m, phi.as_ref());
    for j in 0..phi.ncols() {
        let norm = phi.col(j).transpose() * mphi.col(j);
        let scale = 1.0 / norm.sqrt();
        phi.col_mut(j).iter_mut().for_each(|v| *v *= scale);
    }
    Some((theta, phi))
}

/// M-orthonormalize the columns of `w` against `basis` (with `mbasis` = M basis) and among
/// themselves; columns that vanish are replaced by `fresh()`. Returns the block and M times it.
fn orthonormalize(
    w: Mat<f64>,
    basis: MatRef<'_, f64>,
    mbasis: MatRef<'_, f64>,
    m: &Sparse,
    fresh: &mut dyn FnMut() -> Mat<f64>,
) -> (Mat<f64>, Mat<f64>) {
    let n = w.nrows();
    let p = w.ncols();
    let mut out = Mat::<f64>::zeros(n, p);
    let mut mout = Mat::<f64>::zeros(n, p);
    for j in 0..p {
        let mut v = w.col(j).to_owned();
        for attempt in 0..4 {
            let before = v.norm_l2();
            for _ in 0..2 {
                if basis.ncols() > 0 {
                    let c = mbasis.transpose() * &v;
                    v -= basis * &c;
                }
                if j > 0 {
                    let c = mout.as_ref().subcols(0, j).transpose() * &v;
                    v -= out.as_ref().subcols(0, j) * &c;
                }
            }
            let mv = multiply(m, v.as_mat());
            let norm2 = (v.transpose() * mv.col(0)).max(0.0);
            if norm2.sqrt() > 1e-8 * before && before > 0.0 {
                let s = 1.0 / norm2.sqrt();
                out.col_mut(j).copy_from(&v * s);
                mout.col_mut(j).copy_from(mv.col(0) * s);
                break;
            }
            if attempt == 3 {
                break;
            }
            v = fresh().col(0).to_owned();
        }
    }
    drop(w);
    (out, mout)
}

type Solutions = (Vec<f64>, Mat<f64>, usize);

/// Append the columns of `b` to `a` (capacity reserved ahead).
fn append(a: &mut Mat<f64>, b: &Mat<f64>) {
    let ca = a.ncols();
    a.resize_with(b.nrows(), ca + b.ncols(), |i, j| b[(i, j - ca)]);
}

/// Block Lanczos with thick restart on A = K_σ⁻¹ M.
///
/// The basis V (M-orthonormal) and its images A V are kept; Rayleigh–Ritz on H = (M V)ᵀ A V. With
/// the pending block W (M-orthonormal) and C = (M W)ᵀ A V_last, A V = V H + W C E_lastᵀ, so the
/// residual of a Ritz vector V s is W C s_last and ‖r‖_M = ‖C s_last‖: checked every step at no
/// cost, and confirmed with the explicit residual before returning.
fn lanczos(
    apply: &dyn Fn(MatRef<'_, f64>) -> Mat<f64>,
    m: &Sparse,
    n: usize,
    opts: &ModeOptions,
) -> Result<Solutions, StructureError> {
    let count = opts.count.min(n);
    let p = opts.block.clamp(1, n);
    let max_basis = (2 * count + 3 * p).max(count + 5 * p).min(n);
    let mut start_rng = Random(0x9e37_79b9_7f4a_7c15);
    let mut rng = Random(0x2545_f491_4f6c_dd1d);
    let mut fresh = || {
        let r = Mat::from_fn(n, 1, |_, _| rng.next());
        apply(r.as_ref())
    };
    // Start in the range of A (massless directions removed).
    let start = apply(Mat::from_fn(n, p, |_, _| start_rng.next()).as_ref());
    let mut solves = p;
    let new_basis = || {
        let mut b = Mat::<f64>::zeros(n, 0);
        b.reserve(n, max_basis + p);
        b
    };
    let (mut basis, mut mbasis, mut abasis) = (new_basis(), new_basis(), new_basis());
    let (mut block, mut mblock) = orthonormalize(start, basis.as_ref(), mbasis.as_ref(), m, &mut fresh);
    // H = (M V)ᵀ A V, grown by the new block's rows and columns.
    let mut h = Mat::<f64>::zeros(0, 0);
    loop {
        // Expand: A applied to the newest block.
        let ablock = apply(block.as_ref());
        solves += block.ncols();
        append(&mut basis, &block);
        append(&mut mbasis, &mblock);
        append(&mut abasis, &ablock);
        let last = block.ncols();
        (block, mblock) = orthonormalize(ablock.clone(), basis.as_ref(), mbasis.as_ref(), m, &mut fresh);
        let c = mblock.transpose() * &ablock;
        let nb_cols = basis.ncols();
        let old = h.nrows();
        let hnew = mbasis.transpose() * abasis.as_ref().subcols(old, nb_cols - old);
        h.resize_with(nb_cols, nb_cols, |i, j| if j >= old { hnew[(i, j - old)] } else { hnew[(j, i - old)] });
        for i in old..nb_cols {
            for j in old..nb_cols {
                h[(i, j)] = 0.5 * (hnew[(i, j - old)] + hnew[(j, i - old)]);
            }
        }
        if nb_cols < count && nb_cols + p <= max_basis {
            continue;
        }
        // Rayleigh–Ritz over the basis with known A-images.
        let evd = h.self_adjoint_eigen(Side::Lower).map_err(|e| StructureError::Numerical(format!("{e:?}")))?;
        let order: Vec<usize> = (0..nb_cols).rev().collect();
        let s = Mat::from_fn(nb_cols, nb_cols, |i, j| evd.U()[(i, order[j])]);
        let theta: Vec<f64> = order.iter().map(|&i| evd.S()[i]).collect();
        let want = count.min(nb_cols);
        let estimate_ok = (0..want).all(|j| {
            let tail = Mat::from_fn(last, 1, |i, _| s[(nb_cols - last + i, j)]);
            theta[j] > 0.0 && (&c * &tail).norm_l2() <= opts.tolerance * theta[j]
        });
        if estimate_ok {
            // Confirm with the explicit residual r = A y − θ y in the M norm.
            let sw = s.as_ref().subcols(0, want);
            let y = &basis * sw;
            let mut r = &abasis * sw;
            for (j, &t) in theta.iter().enumerate().take(want) {
                let yj = y.col(j).to_owned();
                r.col_mut(j).iter_mut().zip(yj.iter()).for_each(|(a, b)| *a -= t * b);
            }
            let mr = multiply(m, r.as_ref());
            let converged = (0..want).all(|j| {
                let rm = (r.col(j).transpose() * mr.col(j)).max(0.0).sqrt();
                rm <= 10.0 * opts.tolerance * theta[j]
            });
            if converged && want == count {
                return Ok((theta[..want].to_vec(), y, solves));
            }
        }
        if solves > opts.max_solves {
            return Err(StructureError::Numerical(format!(
                "the Lanczos iteration did not converge to {count} modes in {solves} solves (tolerance {:e})",
                opts.tolerance
            )));
        }
        if nb_cols + p > max_basis {
            // Thick restart: keep the best Ritz vectors; the pending block continues the basis.
            let keep = (count + p).min(nb_cols);
            let sk = s.as_ref().subcols(0, keep);
            let restart = |a: &Mat<f64>| {
                let mut b = new_basis();
                append(&mut b, &(a * sk));
                b
            };
            basis = restart(&basis);
            mbasis = restart(&mbasis);
            abasis = restart(&abasis);
            h = Mat::from_fn(keep, keep, |i, j| if i == j { theta[i] } else { 0.0 });
        }
    }
}
