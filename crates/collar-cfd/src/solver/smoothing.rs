//! Central implicit residual smoothing on an unstructured mesh.
//!
//! The increments r_i = Δt_i R_i / V_i are replaced by r̄ solving
//! (1 + ε n_i) r̄_i − ε Σ_{j ∈ N(i)} r̄_j = r_i (N(i): the face neighbours, n_i = |N(i)|),
//! approximately, by Jacobi sweeps r̄⁽ᵐ⁺¹⁾_i = (r_i + ε Σ_j r̄⁽ᵐ⁾_j) / (1 + ε n_i) from r̄⁽⁰⁾ = r.
//! The operator is diagonally dominant, so the sweeps converge; two to four are enough to widen
//! the stability region of the multistage scheme and allow about twice the CFL number
//! (Jameson & Baker, AIAA 83-1929; Blazek, §9.4).

use crate::error::CfdError;
use crate::gas::Cons;
use rayon::prelude::*;

/// Controls of implicit residual smoothing.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ResidualSmoothing {
    /// Smoothing coefficient ε (≥ 0; 0 switches smoothing off).
    pub epsilon: f64,
    /// Jacobi sweeps (≥ 1).
    pub sweeps: usize,
}

impl Default for ResidualSmoothing {
    /// ε = 0.5, 2 sweeps.
    fn default() -> Self {
        ResidualSmoothing { epsilon: 0.5, sweeps: 2 }
    }
}

impl ResidualSmoothing {
    /// Smoothing with coefficient `epsilon` and `sweeps` Jacobi sweeps.
    pub fn new(epsilon: f64, sweeps: usize) -> Self {
        ResidualSmoothing { epsilon, sweeps }
    }

    pub(crate) fn validate(&self) -> Result<(), CfdError> {
        if !(self.epsilon.is_finite() && self.epsilon >= 0.0) {
            return Err(CfdError::Input {
                name: "smoothing_epsilon",
                value: self.epsilon,
                reason: "must be finite and ≥ 0",
            });
        }
        if self.sweeps == 0 {
            return Err(CfdError::Input { name: "smoothing_sweeps", value: 0.0, reason: "must be ≥ 1" });
        }
        Ok(())
    }
}

/// Cell-to-cell neighbours in compressed rows.
#[derive(Debug, Clone, Default)]
pub(crate) struct Adjacency {
    pub offsets: Vec<usize>,
    pub cells: Vec<usize>,
}

impl Adjacency {
    /// From the internal faces (i, j) of `n` cells; neighbours in face order.
    pub fn from_pairs(n: usize, pairs: impl Iterator<Item = (usize, usize)> + Clone) -> Adjacency {
        let mut count = vec![0usize; n + 1];
        for (i, j) in pairs.clone() {
            count[i + 1] += 1;
            count[j + 1] += 1;
        }
        for k in 0..n {
            count[k + 1] += count[k];
        }
        let mut fill = count.clone();
        let mut cells = vec![0; count[n]];
        for (i, j) in pairs {
            cells[fill[i]] = j;
            fill[i] += 1;
            cells[fill[j]] = i;
            fill[j] += 1;
        }
        Adjacency { offsets: count, cells }
    }

    #[inline]
    pub fn of(&self, c: usize) -> &[usize] {
        &self.cells[self.offsets[c]..self.offsets[c + 1]]
    }

    pub fn n_cells(&self) -> usize {
        self.offsets.len() - 1
    }
}

/// Smooths `r` in place (`tmp` holds 2 N entries of scratch, resized on first use).
pub(crate) fn smooth_in_place(adj: &Adjacency, p: &ResidualSmoothing, r: &mut [Cons], tmp: &mut Vec<Cons>) {
    if p.epsilon == 0.0 {
        return;
    }
    let eps = p.epsilon;
    let n = r.len();
    debug_assert_eq!(adj.n_cells(), n);
    tmp.resize(2 * n, [0.0; 5]);
    let (rhs, tmp) = tmp.split_at_mut(n);
    rhs.copy_from_slice(r);
    let rhs: &[Cons] = rhs;
    for _ in 0..p.sweeps {
        {
            let cur: &[Cons] = r;
            tmp.par_iter_mut().enumerate().for_each(|(c, out)| {
                let nb = adj.of(c);
                let mut acc = rhs[c];
                for &j in nb {
                    for k in 0..5 {
                        acc[k] += eps * cur[j][k];
                    }
                }
                let d = 1.0 / (1.0 + eps * nb.len() as f64);
                *out = acc.map(|x| x * d);
            });
        }
        r.copy_from_slice(tmp);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothing_keeps_constants_and_damps_oscillations() {
        // A chain of 8 cells: constants stay (the operator has row sum 1 on the interior), the
        // odd–even mode is damped by 1/(1 + 4ε) per exact solve.
        let adj = Adjacency::from_pairs(8, (0..7).map(|i| (i, i + 1)));
        let p = ResidualSmoothing::new(0.5, 4);
        let mut r = vec![[1.0; 5]; 8];
        let mut tmp = Vec::new();
        smooth_in_place(&adj, &p, &mut r, &mut tmp);
        assert!(r.iter().all(|x| (x[0] - 1.0).abs() < 1e-14));
        let mut r: Vec<Cons> = (0..8).map(|i| [if i % 2 == 0 { 1.0 } else { -1.0 }; 5]).collect();
        smooth_in_place(&adj, &p, &mut r, &mut tmp);
        assert!(r[3..5].iter().all(|x| x[0].abs() < 0.5), "{r:?}");
    }
}
