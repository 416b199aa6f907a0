//! The total AIC column by column: one sending box per column, `W` receiving boxes at a time in
//! lanes ([`super::kernel_lanes`]), columns in parallel on the lattice pool. Planar pairs are
//! finished in lanes too; a non-planar pair's spanwise integration (rare: boxes in different
//! planes) goes through the scalar [`super::Pair`], with the kernel values from the lanes. The
//! parabolic kernel runs the scalar code for every pair.

use super::kernel_lanes::{PairLanes, QuarticSender, quartic_planar, quartic_points};
use super::{KernelApproximation, Pair, dihedral, increment, is_planar};
use crate::lattice::LatticeBox;
use crate::lattice::lanes::math::{ln, sin_cos};
use crate::lattice::lanes::{F, ReceiverLanes, W, dispatch, each, par_columns};
use crate::lattice::vlm::steady_lanes;
use faer::{Mat, MatRef, c64};

/// One set of sending boxes (the lattice or an image of it) and what to add of it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pass<'a> {
    /// The sending boxes: one column each.
    pub senders: &'a [LatticeBox],
    /// The sign of their loading (images).
    pub sign: f64,
    /// Add their steady (VLM) influence at this β = √(1 − M²).
    pub steady_beta: Option<f64>,
    /// Add their oscillatory increment at (ω/V in 1/m, Mach, kernel).
    pub increment: Option<(f64, f64, KernelApproximation)>,
}

/// How a pass writes its values v into the matrix.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Write<'a> {
    /// d = base + sign · v.
    Onto(MatRef<'a, f64>),
    /// d = sign · v.
    Set,
    /// d += sign · v.
    Add,
}

/// The matrix of the passes, the first written by `first`, the others added; `None` if an
/// entry is not finite.
pub(crate) fn assemble(receivers: &[LatticeBox], passes: &[Pass], first: Write) -> Option<Mat<c64>> {
    let lanes = ReceiverLanes::new(receivers, dihedral);
    let m = passes.first().map_or(0, |p| p.senders.len());
    let mut d = Mat::<c64>::zeros(receivers.len(), m);
    for (n, pass) in passes.iter().enumerate() {
        debug_assert_eq!(pass.senders.len(), m);
        let write = if n == 0 { first } else { Write::Add };
        let finite = std::sync::atomic::AtomicBool::new(true);
        par_columns(d.as_mut(), |j, col| {
            let base = match write {
                Write::Onto(b) => Some(b.col(j).try_as_col_major().expect("contiguous").as_slice()),
                _ => None,
            };
            let add = matches!(write, Write::Add);
            if !column(&lanes, receivers, pass, j, base, add, col) {
                finite.store(false, std::sync::atomic::Ordering::Relaxed);
            }
        });
        if !finite.into_inner() {
            return None;
        }
    }
    Some(d)
}

/// Writes one column; whether all its entries are finite.
fn column(
    lanes: &ReceiverLanes,
    receivers: &[LatticeBox],
    pass: &Pass,
    j: usize,
    base: Option<&[f64]>,
    add: bool,
    col: &mut [c64],
) -> bool {
    match pass.increment {
        Some((k, mach, KernelApproximation::Quartic)) => {
            quartic_column(lanes, receivers, pass, j, k, mach, base, add, col)
        }
        Some((k, mach, approx @ KernelApproximation::Parabolic)) => {
            let s = &pass.senders[j];
            let steady = pass.steady_beta.map(|beta| steady_column(lanes, s, beta));
            let mut finite = true;
            for (i, r) in receivers.iter().enumerate() {
                let v = increment(r, s, k, mach, approx) + steady.as_ref().map_or(0.0, |st| st[i]);
                finite &= write(col, i, v, pass.sign, base, add);
            }
            finite
        }
        None => {
            let s = &pass.senders[j];
            let steady = pass.steady_beta.map(|beta| steady_column(lanes, s, beta));
            let mut finite = true;
            for i in 0..receivers.len() {
                let v = c64::new(steady.as_ref().map_or(0.0, |st| st[i]), 0.0);
                finite &= write(col, i, v, pass.sign, base, add);
            }
            finite
        }
    }
}

#[inline(always)]
fn write(col: &mut [c64], i: usize, v: c64, sign: f64, base: Option<&[f64]>, add: bool) -> bool {
    let v = v * sign;
    col[i] = match (base, add) {
        (Some(b), _) => c64::new(b[i] + v.re, v.im),
        (None, true) => col[i] + v,
        (None, false) => v,
    };
    col[i].re.is_finite() && col[i].im.is_finite()
}

dispatch! {
    fn steady_column(lanes: &ReceiverLanes, sender: &LatticeBox, beta: f64) -> Vec<f64> {
        let mut out = vec![0.0; lanes.x.len()];
        for i in (0..lanes.len).step_by(W) {
            out[i..i + W].copy_from_slice(&steady_lanes(lanes, i, sender, beta).0);
        }
        out
    }
}

dispatch! {
    fn quartic_column(
        lanes: &ReceiverLanes,
        receivers: &[LatticeBox],
        pass: &Pass,
        j: usize,
        k: f64,
        mach: f64,
        base: Option<&[f64]>,
        add: bool,
        col: &mut [c64],
    ) -> bool {
        let s = &pass.senders[j];
        let d = s.p3 - s.p1;
        let e = 0.5 * (d.y * d.y + d.z * d.z).sqrt();
        let (sin_s, cos_s, tan_sweep) = (d.z / (2.0 * e), d.y / (2.0 * e), d.x / (2.0 * e));
        let gamma_s = sin_s.clamp(-1.0, 1.0).asin();
        let sender = QuarticSender::new(e, tan_sweep, k);
        let mut finite = true;
        for i in (0..lanes.len).step_by(W) {
            let load = |v: &[f64]| ReceiverLanes::load(v, i);
            let rel = [load(&lanes.x) - s.load_point.x, load(&lanes.y) - s.load_point.y, load(&lanes.z) - s.load_point.z];
            let y = rel[1] * cos_s + rel[2] * sin_s;
            let z = rel[2] * cos_s - rel[1] * sin_s;
            let (sin_sr, cos_sr) = sin_cos(gamma_s - load(&lanes.dihedral));
            let planar = (z.abs() / e).le(F::splat(0.001));
            debug_assert!((0..W).all(|l| planar.0[l] == is_planar(z.0[l], e)));
            let g = PairLanes { x: rel[0], y, z, cos_sr, sin_sr };
            let p = if planar.all() {
                quartic_points::<false>(&g, &sender, k, mach)
            } else {
                quartic_points::<true>(&g, &sender, k, mach)
            };
            let z2 = z * z;
            let big_l = ln(((y - e) * (y - e) + z2) / ((y + e) * (y + e) + z2));
            let v = quartic_planar(each(|m| p[m].0), y, z, e, s.chord, big_l);
            let steady = pass.steady_beta.map(|beta| steady_lanes(lanes, i, s, beta));
            let n = W.min(lanes.len - i);
            for l in 0..n {
                let mut vl = if planar.0[l] {
                    v.lane(l)
                } else {
                    Pair::new(&receivers[i + l], s).quartic(each(|m| (p[m].0.lane(l), p[m].1.lane(l))))
                };
                if let Some(st) = steady {
                    vl.re += st.0[l];
                }
                finite &= write(col, i + l, vl, pass.sign, base, add);
            }
        }
        finite
    }
}
