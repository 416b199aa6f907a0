//! A compressed sparse row matrix and Jacobi-preconditioned conjugate gradients for the
//! symmetric positive definite systems of the baseline mesh-motion solvers.

use super::DeformError;
use rayon::prelude::*;

/// A square sparse matrix in CSR form.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Csr {
    pub(crate) row_ptr: Vec<usize>,
    pub(crate) cols: Vec<usize>,
    pub(crate) vals: Vec<f64>,
}

impl Csr {
    /// From (row, column, value) triplets of an `n × n` matrix; duplicates are summed.
    pub(crate) fn from_triplets(n: usize, mut t: Vec<(usize, usize, f64)>) -> Csr {
        t.par_sort_unstable_by_key(|e| (e.0, e.1));
        let mut row_ptr = vec![0usize; n + 1];
        let mut cols = Vec::with_capacity(t.len());
        let mut vals: Vec<f64> = Vec::with_capacity(t.len());
        let mut last = (usize::MAX, usize::MAX);
        for (r, c, v) in t {
            if (r, c) == last {
                *vals.last_mut().expect("a previous entry") += v;
                continue;
            }
            last = (r, c);
            cols.push(c);
            vals.push(v);
            row_ptr[r + 1] = cols.len();
        }
        for r in 0..n {
            row_ptr[r + 1] = row_ptr[r + 1].max(row_ptr[r]);
        }
        Csr { row_ptr, cols, vals }
    }

    pub(crate) fn n(&self) -> usize {
        self.row_ptr.len() - 1
    }

    pub(crate) fn diagonal(&self) -> Vec<f64> {
        (0..self.n())
            .map(|r| (self.row_ptr[r]..self.row_ptr[r + 1]).find(|&k| self.cols[k] == r).map_or(0.0, |k| self.vals[k]))
            .collect()
    }

    /// y = A x (parallel over rows).
    pub(crate) fn apply(&self, x: &[f64], y: &mut [f64]) {
        y.par_iter_mut().enumerate().for_each(|(r, yr)| {
            *yr = (self.row_ptr[r]..self.row_ptr[r + 1]).map(|k| self.vals[k] * x[self.cols[k]]).sum();
        });
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.par_iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Solves A x = b by CG with the Jacobi preconditioner from x = 0, to ‖r‖ ≤ `tol` ‖b‖; returns
/// the iterations, or [`DeformError::NotConverged`] with the residual every 100 iterations.
pub(crate) fn pcg(
    a: &Csr,
    b: &[f64],
    x: &mut [f64],
    tol: f64,
    max_it: usize,
    what: &str,
) -> Result<usize, DeformError> {
    let diag = a.diagonal();
    if let Some(r) = diag.iter().position(|d| !(*d > 0.0)) {
        return Err(DeformError::Degenerate(format!("{what}: diagonal entry {r} is {} (not positive)", diag[r])));
    }
    x.iter_mut().for_each(|v| *v = 0.0);
    let b_norm = dot(b, b).sqrt();
    if b_norm == 0.0 {
        return Ok(0);
    }
    let mut r = b.to_vec();
    let mut z: Vec<f64> = r.iter().zip(&diag).map(|(ri, d)| ri / d).collect();
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let mut q = vec![0.0; b.len()];
    let mut history = Vec::new();
    for it in 0..max_it {
        let res = dot(&r, &r).sqrt() / b_norm;
        if res <= tol {
            return Ok(it);
        }
        if it % 100 == 0 {
            history.push(res);
        }
        a.apply(&p, &mut q);
        let alpha = rz / dot(&p, &q);
        x.par_iter_mut().zip(&p).for_each(|(xi, pi)| *xi += alpha * pi);
        r.par_iter_mut().zip(&q).for_each(|(ri, qi)| *ri -= alpha * qi);
        z.par_iter_mut().zip(&r).zip(&diag).for_each(|((zi, ri), d)| *zi = ri / d);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        p.par_iter_mut().zip(&z).for_each(|(pi, zi)| *pi = zi + beta * *pi);
    }
    Err(DeformError::NotConverged {
        what: what.to_string(),
        iterations: max_it,
        residual: dot(&r, &r).sqrt() / b_norm,
        history,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pcg_solves_a_1d_laplacian() {
        let n = 50;
        let mut t = Vec::new();
        for i in 0..n {
            t.push((i, i, 2.0));
            if i > 0 {
                t.push((i, i - 1, -0.5));
                t.push((i, i - 1, -0.5));
            }
            if i + 1 < n {
                t.push((i, i + 1, -1.0));
            }
        }
        let a = Csr::from_triplets(n, t);
        assert_eq!(a.vals.len(), 3 * n - 2, "duplicates summed");
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin()).collect();
        let mut b = vec![0.0; n];
        a.apply(&x_true, &mut b);
        let mut x = vec![0.0; n];
        let it = pcg(&a, &b, &mut x, 1e-13, 1000, "test").unwrap();
        assert!(it <= n + 1);
        assert!(x.iter().zip(&x_true).all(|(p, q)| (p - q).abs() < 1e-11));
    }
}
