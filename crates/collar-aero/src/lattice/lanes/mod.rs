//! Fixed-width lanes of `f64` for the lattice kernels: plain arrays with element-wise operations,
//! always inlined, that LLVM turns into SIMD instructions once a kernel is compiled for a vector
//! instruction set ([`dispatch!`]: AVX-512 or AVX2 detected at run time, with a portable fallback).
//!
//! No operation fuses a multiply and an add, so every instruction set gives bit-identical
//! results. The transcendental functions in [`math`] are branch-free polynomials accurate to about
//! one unit in the last place.

// Lane loops index several arrays in step: what the vectorizer wants.
#![allow(clippy::needless_range_loop)]

pub(crate) mod math;

use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Not, Sub, SubAssign};

/// Number of lanes: one AVX-512 register of `f64`, two AVX2 registers.
pub(crate) const W: usize = 8;

/// `[f(0), f(1), …]`: like `std::array::from_fn`, but always inlined (closures that are not
/// inlined into a kernel lose its instruction set).
#[inline(always)]
pub(crate) fn each<T: Copy, const N: usize>(f: impl Fn(usize) -> T) -> [T; N] {
    let mut out = [f(0); N];
    for (i, o) in out.iter_mut().enumerate().skip(1) {
        *o = f(i);
    }
    out
}

/// `W` lanes of `f64`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct F(pub [f64; W]);

/// `W` lanes of booleans (the result of a comparison).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct M(pub [bool; W]);

impl F {
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        F([v; W])
    }

    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut o = [0.0; W];
        for l in 0..W {
            o[l] = f(self.0[l]);
        }
        F(o)
    }

    #[inline(always)]
    pub fn zip(self, b: F, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut o = [0.0; W];
        for l in 0..W {
            o[l] = f(self.0[l], b.0[l]);
        }
        F(o)
    }

    #[inline(always)]
    fn cmp(self, b: F, f: impl Fn(f64, f64) -> bool) -> M {
        let mut o = [false; W];
        for l in 0..W {
            o[l] = f(self.0[l], b.0[l]);
        }
        M(o)
    }

    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }

    #[inline(always)]
    pub fn abs(self) -> Self {
        self.map(f64::abs)
    }

    #[inline(always)]
    pub fn lt(self, b: F) -> M {
        self.cmp(b, |x, y| x < y)
    }

    #[inline(always)]
    pub fn le(self, b: F) -> M {
        self.cmp(b, |x, y| x <= y)
    }

    #[inline(always)]
    pub fn ge(self, b: F) -> M {
        self.cmp(b, |x, y| x >= y)
    }

    #[inline(always)]
    pub fn gt(self, b: F) -> M {
        self.cmp(b, |x, y| x > y)
    }

    #[inline(always)]
    pub fn eq(self, b: F) -> M {
        self.cmp(b, |x, y| x == y)
    }

    #[inline(always)]
    pub fn ne(self, b: F) -> M {
        self.cmp(b, |x, y| x != y)
    }

    /// The raw bits of each lane.
    #[inline(always)]
    pub fn to_bits(self) -> [u64; W] {
        let mut o = [0; W];
        for l in 0..W {
            o[l] = self.0[l].to_bits();
        }
        o
    }

    #[inline(always)]
    pub fn from_bits(b: [u64; W]) -> Self {
        let mut o = [0.0; W];
        for l in 0..W {
            o[l] = f64::from_bits(b[l]);
        }
        F(o)
    }
}

impl M {
    /// `a` where set, `b` elsewhere.
    #[inline(always)]
    pub fn select(self, a: F, b: F) -> F {
        let mut o = [0.0; W];
        for l in 0..W {
            o[l] = if self.0[l] { a.0[l] } else { b.0[l] };
        }
        F(o)
    }

    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(false, |a, &b| a | b)
    }

    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.iter().fold(true, |a, &b| a & b)
    }
}

macro_rules! binary {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F {
            type Output = F;
            #[inline(always)]
            fn $f(self, b: F) -> F {
                self.zip(b, |x, y| x $op y)
            }
        }
        impl $tr<f64> for F {
            type Output = F;
            #[inline(always)]
            fn $f(self, b: f64) -> F {
                self.map(|x| x $op b)
            }
        }
        impl $tr<F> for f64 {
            type Output = F;
            #[inline(always)]
            fn $f(self, b: F) -> F {
                b.map(|y| self $op y)
            }
        }
    };
}
binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl Neg for F {
    type Output = F;
    #[inline(always)]
    fn neg(self) -> F {
        self.map(|x| -x)
    }
}

impl AddAssign for F {
    #[inline(always)]
    fn add_assign(&mut self, b: F) {
        *self = *self + b;
    }
}

impl SubAssign for F {
    #[inline(always)]
    fn sub_assign(&mut self, b: F) {
        *self = *self - b;
    }
}

impl BitAnd for M {
    type Output = M;
    #[inline(always)]
    fn bitand(self, b: M) -> M {
        let mut o = [false; W];
        for l in 0..W {
            o[l] = self.0[l] & b.0[l];
        }
        M(o)
    }
}

impl BitOr for M {
    type Output = M;
    #[inline(always)]
    fn bitor(self, b: M) -> M {
        let mut o = [false; W];
        for l in 0..W {
            o[l] = self.0[l] | b.0[l];
        }
        M(o)
    }
}

impl Not for M {
    type Output = M;
    #[inline(always)]
    fn not(self) -> M {
        let mut o = [false; W];
        for l in 0..W {
            o[l] = !self.0[l];
        }
        M(o)
    }
}

/// `W` lanes of complex numbers, real and imaginary parts apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct C {
    pub re: F,
    pub im: F,
}

impl C {
    #[inline(always)]
    pub fn new(re: F, im: F) -> Self {
        C { re, im }
    }

    #[inline(always)]
    pub fn zero() -> Self {
        C { re: F::splat(0.0), im: F::splat(0.0) }
    }

    #[inline(always)]
    pub fn scale(self, s: F) -> Self {
        C { re: self.re * s, im: self.im * s }
    }

    #[inline(always)]
    pub fn conj(self) -> Self {
        C { re: self.re, im: -self.im }
    }

    /// `a` where set, `b` elsewhere.
    #[inline(always)]
    pub fn select(m: M, a: C, b: C) -> C {
        C { re: m.select(a.re, b.re), im: m.select(a.im, b.im) }
    }

    /// Lane `l` as a faer complex number.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> faer::c64 {
        faer::c64::new(self.re.0[l], self.im.0[l])
    }
}

impl Add for C {
    type Output = C;
    #[inline(always)]
    fn add(self, b: C) -> C {
        C { re: self.re + b.re, im: self.im + b.im }
    }
}

impl Sub for C {
    type Output = C;
    #[inline(always)]
    fn sub(self, b: C) -> C {
        C { re: self.re - b.re, im: self.im - b.im }
    }
}

impl Neg for C {
    type Output = C;
    #[inline(always)]
    fn neg(self) -> C {
        C { re: -self.re, im: -self.im }
    }
}

impl Mul for C {
    type Output = C;
    /// The textbook product, as `num_complex` computes it.
    #[inline(always)]
    fn mul(self, b: C) -> C {
        C { re: self.re * b.re - self.im * b.im, im: self.re * b.im + self.im * b.re }
    }
}

impl Mul<F> for C {
    type Output = C;
    #[inline(always)]
    fn mul(self, s: F) -> C {
        self.scale(s)
    }
}

impl Mul<f64> for C {
    type Output = C;
    #[inline(always)]
    fn mul(self, s: f64) -> C {
        C { re: self.re * s, im: self.im * s }
    }
}

/// Calls `$body` (an expression using only always-inlined code) compiled for the best vector
/// instruction set the processor has: AVX-512F, else AVX2, else the portable baseline. The
/// results are identical on every path (no fused multiply-adds).
macro_rules! dispatch {
    (fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty $body:block) => {
        #[allow(clippy::too_many_arguments)]
        fn $name($($arg: $ty),*) -> $ret {
            #[inline(always)]
            fn body($($arg: $ty),*) -> $ret $body
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                #[allow(clippy::too_many_arguments)]
                fn avx512($($arg: $ty),*) -> $ret {
                    body($($arg),*)
                }
                #[target_feature(enable = "avx2")]
                #[allow(clippy::too_many_arguments)]
                fn avx2($($arg: $ty),*) -> $ret {
                    body($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the processor has AVX-512F (checked just above).
                    return unsafe { avx512($($arg),*) };
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the processor has AVX2 (checked just above).
                    return unsafe { avx2($($arg),*) };
                }
            }
            body($($arg),*)
        }
    };
}
pub(crate) use dispatch;

/// Per-receiving-box data in lanes: the boxes' collocation points, normals and dihedral angles,
/// padded to a multiple of `W` with copies of the last box.
#[derive(Debug, Clone)]
pub(crate) struct ReceiverLanes {
    pub len: usize,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub normal: [Vec<f64>; 3],
    pub dihedral: Vec<f64>,
}

impl ReceiverLanes {
    pub fn new(boxes: &[super::LatticeBox], dihedral: impl Fn(&super::LatticeBox) -> f64) -> Self {
        let len = boxes.len();
        let padded = len.div_ceil(W) * W;
        let at = |i: usize| &boxes[i.min(len.saturating_sub(1))];
        let col = |f: &dyn Fn(&super::LatticeBox) -> f64| (0..padded).map(|i| f(at(i))).collect::<Vec<f64>>();
        ReceiverLanes {
            len,
            x: col(&|b| b.collocation.x),
            y: col(&|b| b.collocation.y),
            z: col(&|b| b.collocation.z),
            normal: [col(&|b| b.normal.x), col(&|b| b.normal.y), col(&|b| b.normal.z)],
            dihedral: col(&dihedral),
        }
    }

    /// Lanes `i..i + W` of a padded column.
    #[inline(always)]
    pub fn load(v: &[f64], i: usize) -> F {
        let mut o = [0.0; W];
        o.copy_from_slice(&v[i..i + W]);
        F(o)
    }
}

/// Runs `column(j, out_j)` for every column of `out` on the lattice pool.
pub(crate) fn par_columns<T: Send>(out: faer::MatMut<'_, T>, column: impl Fn(usize, &mut [T]) + Sync + Send) {
    use rayon::prelude::*;
    let ncols = out.ncols();
    if ncols == 0 || out.nrows() == 0 {
        return;
    }
    super::pool().install(|| {
        out.par_col_chunks_mut(1).enumerate().for_each(|(j, c)| {
            let col = c.col_mut(0).try_as_col_major_mut().expect("faer columns are contiguous");
            column(j, col.as_slice_mut());
        })
    });
    let _ = ncols;
}
