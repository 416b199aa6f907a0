//! Branch-free `exp`, `sin`/`cos` and `ln` on lanes, for the ranges the lattice kernels need,
//! with a scalar fallback (the standard library's) for lanes outside them. The polynomials are
//! those of fdlibm (Sun Microsystems, 1993: `k_sin.c`, `k_cos.c`, `e_log.c`) and the Taylor series
//! of `exp`; errors are about one unit in the last place (tests below, against the standard library).

// fdlibm's coefficients as published (more digits than an f64 holds).
#![allow(clippy::excessive_precision)]
// Lane loops index several arrays in step: what the vectorizer wants.
#![allow(clippy::needless_range_loop)]

use super::{F, M, W};

/// 1.5 · 2⁵²: adding and subtracting it rounds to the nearest integer (|x| < 2⁵¹).
const ROUND: f64 = 6755399441055744.0;

/// Round to the nearest integer: the integer as `f64` and as the low bits of an `i64`.
#[inline(always)]
fn round_int(x: F) -> (F, [i64; W]) {
    let shifted = x + ROUND;
    let n = shifted - ROUND;
    let bits = shifted.to_bits();
    let mut i = [0i64; W];
    for l in 0..W {
        i[l] = (bits[l] as i64).wrapping_sub(ROUND.to_bits() as i64);
    }
    (n, i)
}

/// Horner's scheme, highest coefficient first.
#[inline(always)]
fn poly(x: F, c: &[f64]) -> F {
    let mut p = F::splat(c[0]);
    for &a in &c[1..] {
        p = p * x + a;
    }
    p
}

/// 1/n! for n = 13 down to 0.
const EXP_TAYLOR: [f64; 14] = [
    1.0 / 6227020800.0,
    1.0 / 479001600.0,
    1.0 / 39916800.0,
    1.0 / 3628800.0,
    1.0 / 362880.0,
    1.0 / 40320.0,
    1.0 / 5040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    0.5,
    1.0,
    1.0,
];

/// e^x for x ≤ 0 (and moderate positive x); e^x below e^−708 (and NaN) flush to 0.
#[inline(always)]
pub(crate) fn exp(x: F) -> F {
    let ln2_hi = f64::from_bits(0x3fe62e42fee00000); // 21 trailing zero bits: n·ln2_hi is exact
    let ln2_lo = f64::from_bits(0x3dea39ef35793c76);
    let (n, ni) = round_int(x * std::f64::consts::LOG2_E);
    let r = (x - n * ln2_hi) - n * ln2_lo;
    let p = poly(r, &EXP_TAYLOR);
    let mut scale = [0u64; W];
    for l in 0..W {
        scale[l] = (ni[l].wrapping_add(1023) as u64) << 52;
    }
    let e = p * F::from_bits(scale);
    x.ge(F::splat(-708.0)).select(e, F::splat(0.0))
}

const SIN: [f64; 6] = [
    1.58969099521155010221e-10,
    -2.50507602534068634195e-08,
    2.75573137070700676789e-06,
    -1.98412698298579493134e-04,
    8.33333333332248946124e-03,
    -1.66666666666666324348e-01,
];
const COS: [f64; 6] = [
    -1.13596475577881948265e-11,
    2.08757232129817482790e-09,
    -2.75573143513906633035e-07,
    2.48015872894767294178e-05,
    -1.38888888888741095749e-03,
    4.16666666666666019037e-02,
];

/// Arguments beyond this go to the standard library (the two-part reduction by π/2 is exact
/// up to 2²⁰ quadrants).
const SINCOS_LIMIT: f64 = 1e5;

/// (sin x, cos x).
#[inline(always)]
pub(crate) fn sin_cos(x: F) -> (F, F) {
    let pio2_1 = f64::from_bits(0x3ff921fb54400000); // π/2, first 33 bits
    let pio2_1t = f64::from_bits(0x3dd0b4611a626331); // π/2 − pio2_1
    let (n, ni) = round_int(x * std::f64::consts::FRAC_2_PI);
    let y = (x - n * pio2_1) - n * pio2_1t;
    let z = y * y;
    let s = y + (y * z) * poly(z, &SIN);
    let c = 1.0 - (0.5 * z - (z * z) * poly(z, &COS));
    let mut swap = [false; W];
    let mut neg_sin = [false; W];
    let mut neg_cos = [false; W];
    for l in 0..W {
        swap[l] = ni[l] & 1 != 0;
        neg_sin[l] = ni[l] & 2 != 0;
        neg_cos[l] = (ni[l].wrapping_add(1)) & 2 != 0;
    }
    let (swap, neg_sin, neg_cos) = (M(swap), M(neg_sin), M(neg_cos));
    let sin = swap.select(c, s);
    let cos = swap.select(s, c);
    let mut sin = neg_sin.select(-sin, sin);
    let mut cos = neg_cos.select(-cos, cos);
    let far = !x.abs().le(F::splat(SINCOS_LIMIT)); // also NaN
    if far.any() {
        for l in 0..W {
            if far.0[l] {
                (sin.0[l], cos.0[l]) = x.0[l].sin_cos();
            }
        }
    }
    (sin, cos)
}

const LG: [f64; 7] = [
    6.666666666666735130e-01,
    3.999999999940941908e-01,
    2.857142874366239149e-01,
    2.222219843214978396e-01,
    1.818357216161805012e-01,
    1.531383769920937332e-01,
    1.479819860511658591e-01,
];

/// ln x (0, negative, subnormal and non-finite lanes by the standard library).
#[inline(always)]
pub(crate) fn ln(x: F) -> F {
    let ln2_hi = f64::from_bits(0x3fe62e42fee00000);
    let ln2_lo = f64::from_bits(0x3dea39ef35793c76);
    let sqrt_half = 0x3fe6a09e667f3bcd_u64; // √½
    // x = 2^k m with m in [√½, √2).
    let bits = x.to_bits();
    let mut k = [0.0; W];
    let mut mb = [0u64; W];
    for l in 0..W {
        let ix = bits[l].wrapping_add(0x3ff0000000000000 - sqrt_half);
        k[l] = ((ix >> 52) as i64 - 1023) as f64;
        mb[l] = (ix & 0x000fffffffffffff) + sqrt_half;
    }
    let (k, m) = (F(k), F::from_bits(mb));
    let f = m - 1.0;
    let hfsq = 0.5 * f * f;
    let s = f / (2.0 + f);
    let z = s * s;
    let w = z * z;
    let t1 = w * (LG[1] + w * (LG[3] + w * LG[5]));
    let t2 = z * (LG[0] + w * (LG[2] + w * (LG[4] + w * LG[6])));
    let r = t2 + t1;
    let mut out = k * ln2_hi - ((hfsq - (s * (hfsq + r) + k * ln2_lo)) - f);
    let odd = !(x.ge(F::splat(f64::MIN_POSITIVE)) & x.le(F::splat(f64::MAX)));
    if odd.any() {
        for l in 0..W {
            if odd.0[l] {
                out.0[l] = x.0[l].ln();
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic points: a linear congruential sequence mapped to [lo, hi].
    fn points(n: usize, lo: f64, hi: f64) -> Vec<f64> {
        let mut s = 0x2545f4914f6cdd1d_u64;
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
            })
            .collect()
    }

    fn check(xs: &[f64], f: impl Fn(F) -> F, reference: impl Fn(f64) -> f64, tol: f64, abs_floor: f64) -> f64 {
        let mut worst = 0.0_f64;
        for c in xs.chunks(W) {
            let mut x = [0.0; W];
            x[..c.len()].copy_from_slice(c);
            let y = f(F(x));
            for (l, &xl) in c.iter().enumerate() {
                let want = reference(xl);
                let err = (y.0[l] - want).abs() / want.abs().max(abs_floor);
                assert!(err <= tol, "x = {xl:e}: {} vs {want} ({err:e})", y.0[l]);
                worst = worst.max(err);
            }
        }
        worst
    }

    #[test]
    fn exp_matches_the_standard_library_to_a_few_ulp() {
        let mut xs = points(20000, -708.0, 0.0);
        xs.extend(points(20000, -2.0, 2.0));
        xs.extend([0.0, -0.0, -1e-300, -708.0, 1.0, -0.5 * std::f64::consts::LN_2]);
        let worst = check(&xs, exp, f64::exp, 4e-16, 0.0);
        eprintln!("exp: worst relative error {worst:e}");
        let y = exp(F([-709.0, -1e10, f64::NEG_INFINITY, f64::NAN, -745.0, -800.0, 0.0, -1.0]));
        assert_eq!(&y.0[..6], &[0.0; 6]);
        assert_eq!(y.0[6], 1.0);
    }

    #[test]
    fn sin_cos_match_the_standard_library_to_a_few_ulp() {
        let mut xs = points(20000, -10.0, 10.0);
        xs.extend(points(20000, -SINCOS_LIMIT, SINCOS_LIMIT));
        xs.extend(points(2000, -1e-8, 1e-8));
        xs.extend([0.0, -0.0, std::f64::consts::FRAC_PI_2, std::f64::consts::PI, 1e5, 2e5, -3e7, 1e300]);
        // Absolute error for the phase factors: relative to max(|value|, 1).
        let ws = check(&xs, |x| sin_cos(x).0, f64::sin, 4e-16, 1.0);
        let wc = check(&xs, |x| sin_cos(x).1, f64::cos, 4e-16, 1.0);
        // Relative error where the value is not near a zero of the function.
        let near: Vec<f64> = points(20000, -3.0, 3.0);
        let nonzero: Vec<f64> = near.iter().copied().filter(|x| x.abs() > 1e-3 && x.sin().abs() > 1e-3).collect();
        check(&nonzero, |x| sin_cos(x).0, f64::sin, 1e-15, 0.0);
        let nonzero: Vec<f64> = near.iter().copied().filter(|x| x.cos().abs() > 1e-3).collect();
        check(&nonzero, |x| sin_cos(x).1, f64::cos, 1e-15, 0.0);
        eprintln!("sin: worst error {ws:e}, cos: {wc:e}");
        assert_eq!(sin_cos(F::splat(0.0)), (F::splat(0.0), F::splat(1.0)));
    }

    #[test]
    fn ln_matches_the_standard_library_to_a_few_ulp() {
        let mut xs = points(20000, 1e-6, 10.0);
        xs.extend(points(20000, 0.5, 2.0));
        xs.extend(points(2000, 1.0 - 1e-9, 1.0 + 1e-9));
        xs.extend([1.0, 2.0, 0.5, 1e-300, 1e300, f64::MIN_POSITIVE, f64::MAX]);
        // Absolute for ln x near 0 (x near 1), relative elsewhere.
        let worst = check(&xs, ln, f64::ln, 4e-16, 1.0);
        eprintln!("ln: worst error {worst:e}");
        let y = ln(F([0.0, -1.0, f64::INFINITY, f64::NAN, 1e-310, 1.0, 4.0, 0.25]));
        assert_eq!(y.0[0], f64::NEG_INFINITY);
        assert!(y.0[1].is_nan() && y.0[3].is_nan());
        assert_eq!(y.0[2], f64::INFINITY);
        assert_eq!(y.0[4], 1e-310f64.ln());
        assert_eq!(y.0[5], 0.0);
    }
}
