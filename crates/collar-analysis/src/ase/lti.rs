//! Linear time-invariant blocks `ẋ = A x + B u, y = C x + D u` (or `x_{k+1} = A x_k + B u_k`
//! for a discrete block): controllers, sensor filters, actuators.

use super::AseError;
use collar_core::c64;
use collar_core::linalg::{CMat, RMat};
use faer::Mat;
use faer::linalg::solvers::Solve;

/// A linear time-invariant block in state-space form.
#[derive(Debug, Clone, PartialEq)]
pub struct Lti {
    /// State matrix (s×s).
    pub a: RMat,
    /// Input matrix (s×m).
    pub b: RMat,
    /// Output matrix (p×s).
    pub c: RMat,
    /// Feedthrough (p×m).
    pub d: RMat,
}

impl Lti {
    /// A block from its four matrices, checked for size and finiteness.
    pub fn new(a: RMat, b: RMat, c: RMat, d: RMat) -> Result<Self, AseError> {
        let s = a.nrows();
        let (p, m) = (d.nrows(), d.ncols());
        if a.ncols() != s || b.nrows() != s || b.ncols() != m || c.nrows() != p || c.ncols() != s {
            return Err(AseError::Invalid(format!(
                "LTI block: with A {s}×{} and D {p}×{m}, B must be {s}×{m} and C {p}×{s}; got B {}×{}, C {}×{}",
                a.ncols(),
                b.nrows(),
                b.ncols(),
                c.nrows(),
                c.ncols()
            )));
        }
        for (name, x) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            if !all_finite(x) {
                return Err(AseError::Invalid(format!("LTI block: {name} has a non-finite entry")));
            }
        }
        Ok(Self { a, b, c, d })
    }

    /// A static gain `y = D u`.
    pub fn gain(d: RMat) -> Self {
        let (p, m) = (d.nrows(), d.ncols());
        Self { a: Mat::zeros(0, 0), b: Mat::zeros(0, m), c: Mat::zeros(p, 0), d }
    }

    /// A single-input single-output transfer function `num(s)/den(s)`, coefficients in
    /// descending powers of s; proper (`num.len() ≤ den.len()`), realized in controllable
    /// canonical form.
    pub fn transfer_function(num: &[f64], den: &[f64]) -> Result<Self, AseError> {
        let den: Vec<f64> = den.iter().copied().skip_while(|v| *v == 0.0).collect();
        if den.is_empty() || num.is_empty() || num.iter().chain(&den).any(|v| !v.is_finite()) {
            return Err(AseError::Invalid(
                "transfer function: need finite, non-empty numerator and denominator".into(),
            ));
        }
        let m = den.len() - 1;
        if num.len() > den.len() {
            return Err(AseError::Invalid(format!(
                "transfer function is improper: numerator degree {} > denominator degree {m}",
                num.len() - 1
            )));
        }
        let lead = den[0];
        // Ascending normalized coefficients: den = s^m + a[m-1] s^{m-1} + … + a[0].
        let a: Vec<f64> = (0..m).map(|i| den[m - i] / lead).collect();
        let mut b = vec![0.0; m + 1];
        for (k, v) in num.iter().rev().enumerate() {
            b[k] = v / lead;
        }
        let am = Mat::from_fn(m, m, |i, j| if i + 1 < m { f64::from(u8::from(j == i + 1)) } else { -a[j] });
        let bm = Mat::from_fn(m, 1, |i, _| f64::from(u8::from(i + 1 == m)));
        let cm = Mat::from_fn(1, m, |_, j| b[j] - b[m] * a[j]);
        let dm = Mat::from_fn(1, 1, |_, _| b[m]);
        Self::new(am, bm, cm, dm)
    }

    /// The proportional–integral law `u = (D_P + D_I/s) y` (`D_P`, `D_I` outputs × inputs):
    /// one integrator per input.
    pub fn proportional_integral(proportional: &RMat, integral: &RMat) -> Result<Self, AseError> {
        if proportional.shape() != integral.shape() {
            return Err(AseError::Invalid(format!(
                "PI law: D_P is {}×{} but D_I is {}×{}",
                proportional.nrows(),
                proportional.ncols(),
                integral.nrows(),
                integral.ncols()
            )));
        }
        let m = proportional.ncols();
        Self::new(Mat::zeros(m, m), Mat::identity(m, m), integral.clone(), proportional.clone())
    }

    /// A Butterworth low-pass filter of the given order and cut-off (rad/s), unit DC gain
    /// (the usual anti-aliasing filter).
    pub fn butterworth(order: usize, cutoff: f64) -> Result<Self, AseError> {
        if order == 0 || !(cutoff.is_finite() && cutoff > 0.0) {
            return Err(AseError::Invalid(format!(
                "Butterworth filter: need order ≥ 1 and cut-off > 0 rad/s, got order {order}, {cutoff}"
            )));
        }
        // Denominator from the poles ω_c e^{iπ(2k+n+1)/(2n)}.
        let mut den = vec![c64::new(1.0, 0.0)];
        for k in 0..order {
            let th = std::f64::consts::PI * (2 * k + order + 1) as f64 / (2 * order) as f64;
            let p = c64::new(cutoff * th.cos(), cutoff * th.sin());
            let mut next = vec![c64::new(0.0, 0.0); den.len() + 1];
            for (i, d) in den.iter().enumerate() {
                next[i] += *d;
                next[i + 1] -= *d * p;
            }
            den = next;
        }
        let den: Vec<f64> = den.iter().map(|c| c.re).collect();
        Self::transfer_function(&[cutoff.powi(order as i32)], &den)
    }

    /// Number of states.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.d.ncols()
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.d.nrows()
    }

    /// `self` followed by `next` (the outputs of `self` feed `next`).
    pub fn then(&self, next: &Lti) -> Result<Lti, AseError> {
        if next.inputs() != self.outputs() {
            return Err(AseError::Invalid(format!(
                "series connection: {} outputs feed a block with {} inputs",
                self.outputs(),
                next.inputs()
            )));
        }
        let (s1, s2) = (self.states(), next.states());
        let bc = &next.b * &self.c;
        let bd = &next.b * &self.d;
        let a = Mat::from_fn(s1 + s2, s1 + s2, |i, j| match (i < s1, j < s1) {
            (true, true) => self.a[(i, j)],
            (true, false) => 0.0,
            (false, true) => bc[(i - s1, j)],
            (false, false) => next.a[(i - s1, j - s1)],
        });
        let b = Mat::from_fn(s1 + s2, self.inputs(), |i, j| if i < s1 { self.b[(i, j)] } else { bd[(i - s1, j)] });
        let dc = &next.d * &self.c;
        let c = Mat::from_fn(next.outputs(), s1 + s2, |i, j| if j < s1 { dc[(i, j)] } else { next.c[(i, j - s1)] });
        Lti::new(a, b, c, &next.d * &self.d)
    }

    /// Independent blocks side by side (block-diagonal; inputs and outputs concatenated).
    pub fn parallel(blocks: &[Lti]) -> Lti {
        let (s, m, p) = blocks.iter().fold((0, 0, 0), |(s, m, p), b| (s + b.states(), m + b.inputs(), p + b.outputs()));
        let mut out = Lti { a: Mat::zeros(s, s), b: Mat::zeros(s, m), c: Mat::zeros(p, s), d: Mat::zeros(p, m) };
        let (mut os, mut om, mut op) = (0, 0, 0);
        for blk in blocks {
            let (bs, bm, bp) = (blk.states(), blk.inputs(), blk.outputs());
            for i in 0..bs {
                for j in 0..bs {
                    out.a[(os + i, os + j)] = blk.a[(i, j)];
                }
                for j in 0..bm {
                    out.b[(os + i, om + j)] = blk.b[(i, j)];
                }
            }
            for i in 0..bp {
                for j in 0..bs {
                    out.c[(op + i, os + j)] = blk.c[(i, j)];
                }
                for j in 0..bm {
                    out.d[(op + i, om + j)] = blk.d[(i, j)];
                }
            }
            (os, om, op) = (os + bs, om + bm, op + bp);
        }
        out
    }

    /// The frequency response `C (zI − A)⁻¹ B + D` at a complex point z (s for a continuous
    /// block, e^{iωT} for a discrete one).
    pub fn response(&self, z: c64) -> CMat {
        let s = self.states();
        let (p, m) = (self.outputs(), self.inputs());
        let mut h = Mat::from_fn(p, m, |i, j| c64::new(self.d[(i, j)], 0.0));
        if s == 0 {
            return h;
        }
        let za =
            Mat::from_fn(s, s, |i, j| c64::new(-self.a[(i, j)], 0.0) + if i == j { z } else { c64::new(0.0, 0.0) });
        let bc = Mat::from_fn(s, m, |i, j| c64::new(self.b[(i, j)], 0.0));
        let x = za.partial_piv_lu().solve(&bc);
        for i in 0..p {
            for j in 0..m {
                let mut acc = c64::new(0.0, 0.0);
                for k in 0..s {
                    acc += x[(k, j)] * self.c[(i, k)];
                }
                h[(i, j)] += acc;
            }
        }
        h
    }

    /// The bilinear (Tustin) discretization with sample time `period` s:
    /// `A_d = (I − AT/2)⁻¹(I + AT/2)`, `B_d = T (I − AT/2)⁻¹ B`, `C_d = C (I − AT/2)⁻¹`,
    /// `D_d = D + (T/2) C (I − AT/2)⁻¹ B`.
    pub fn tustin(&self, period: f64) -> Result<Lti, AseError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(AseError::Invalid(format!("sample time must be > 0 s, got {period}")));
        }
        let s = self.states();
        if s == 0 {
            return Ok(self.clone());
        }
        let h = period / 2.0;
        let w = Mat::from_fn(s, s, |i, j| f64::from(u8::from(i == j)) - h * self.a[(i, j)]);
        let lu = w.partial_piv_lu();
        let winv = lu.solve(Mat::<f64>::identity(s, s));
        if !all_finite(&winv) {
            return Err(AseError::Invalid(format!(
                "Tustin discretization: I − A T/2 is singular (a pole at s = 2/T = {} rad/s)",
                1.0 / h
            )));
        }
        let ip = Mat::from_fn(s, s, |i, j| f64::from(u8::from(i == j)) + h * self.a[(i, j)]);
        let a = &winv * &ip;
        let wb = &winv * &self.b;
        let b = Mat::from_fn(s, self.inputs(), |i, j| period * wb[(i, j)]);
        let c = &self.c * &winv;
        let cwb = &self.c * &wb;
        let d = Mat::from_fn(self.outputs(), self.inputs(), |i, j| self.d[(i, j)] + h * cwb[(i, j)]);
        Lti::new(a, b, c, d)
    }
}

pub(crate) fn all_finite(m: &RMat) -> bool {
    (0..m.ncols()).all(|j| (0..m.nrows()).all(|i| m[(i, j)].is_finite()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> c64 {
        c64::new(re, im)
    }

    #[test]
    fn transfer_function_realization_reproduces_the_rational_function() {
        let num = [2.0, 3.0, 5.0];
        let den = [4.0, 1.0, 7.0, 11.0];
        let t = Lti::transfer_function(&num, &den).unwrap();
        for s in [c(0.3, 1.7), c(-2.0, 0.5), c(0.0, 10.0)] {
            let n = c(2.0, 0.0) * s * s + c(3.0, 0.0) * s + c(5.0, 0.0);
            let d = c(4.0, 0.0) * s * s * s + s * s + c(7.0, 0.0) * s + c(11.0, 0.0);
            let h = t.response(s)[(0, 0)];
            assert!((h - n / d).norm() < 1e-13 * (n / d).norm(), "{h:?} vs {:?}", n / d);
        }
        // Biproper: feedthrough.
        let t = Lti::transfer_function(&[3.0, 1.0], &[2.0, 4.0]).unwrap();
        let s = c(0.1, 2.0);
        assert!(
            (t.response(s)[(0, 0)] - (c(3.0, 0.0) * s + c(1.0, 0.0)) / (c(2.0, 0.0) * s + c(4.0, 0.0))).norm() < 1e-14
        );
        assert!(Lti::transfer_function(&[1.0, 0.0, 0.0], &[1.0, 1.0]).is_err());
    }

    #[test]
    fn butterworth_has_unit_dc_gain_and_half_power_at_cutoff() {
        for order in 1..=4 {
            let f = Lti::butterworth(order, 50.0).unwrap();
            assert!((f.response(c(0.0, 0.0))[(0, 0)].norm() - 1.0).abs() < 1e-12);
            assert!((f.response(c(0.0, 50.0))[(0, 0)].norm() - 0.5f64.sqrt()).abs() < 1e-12);
            // |H|² = 1/(1 + (ω/ω_c)^{2n}).
            let h = f.response(c(0.0, 120.0))[(0, 0)].norm();
            assert!((h * h - 1.0 / (1.0 + 2.4f64.powi(2 * order as i32))).abs() < 1e-12);
        }
    }

    #[test]
    fn series_and_parallel_multiply_and_stack_responses() {
        let a = Lti::transfer_function(&[1.0], &[1.0, 2.0]).unwrap();
        let b = Lti::transfer_function(&[1.0, 3.0], &[1.0, 5.0, 4.0]).unwrap();
        let s = c(0.7, 1.1);
        let ab = a.then(&b).unwrap();
        assert!((ab.response(s)[(0, 0)] - a.response(s)[(0, 0)] * b.response(s)[(0, 0)]).norm() < 1e-14);
        let p = Lti::parallel(&[a.clone(), b.clone()]);
        let h = p.response(s);
        assert!((h[(1, 1)] - b.response(s)[(0, 0)]).norm() < 1e-14 && h[(0, 1)].norm() == 0.0);
    }

    #[test]
    fn tustin_maps_the_frequency_response_with_the_bilinear_warp() {
        let t = Lti::transfer_function(&[2.0, 1.0], &[1.0, 0.4, 9.0]).unwrap();
        let period = 0.01;
        let d = t.tustin(period).unwrap();
        for w in [1.0, 3.0, 50.0] {
            let z = c64::cis(w * period);
            // s = (2/T)(z − 1)/(z + 1).
            let s = c(2.0 / period, 0.0) * (z - c(1.0, 0.0)) / (z + c(1.0, 0.0));
            assert!((d.response(z)[(0, 0)] - t.response(s)[(0, 0)]).norm() < 1e-10);
        }
        let pi = Lti::proportional_integral(&Mat::from_fn(1, 2, |_, j| [1.0, 2.0][j]), &Mat::zeros(1, 2)).unwrap();
        assert_eq!(pi.states(), 2);
        assert!(Lti::proportional_integral(&Mat::zeros(1, 2), &Mat::zeros(2, 1)).is_err());
    }
}
