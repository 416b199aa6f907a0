//! Gusts and continuous turbulence on a linear aeroelastic system.
//!
//! - Discrete gusts per CS-25.341(a): the reference gust velocity U_ref(h) (EAS), the design gust
//!   velocity `U_ds = U_ref F_g (H / 107 m)^{1/6}` for gradient distances H of 9–107 m, and the
//!   "1 − cos" profile `w_g(s) = (U_ds / 2)(1 − cos(π s / H))` over the penetration distance
//!   0 ≤ s ≤ 2H.
//! - Continuous turbulence: the von Kármán vertical-gust spectrum (scale length L, 762 m in
//!   CS-25.341(b)), one-sided in circular frequency ω at true air speed V,
//!
//!   ```text
//!   Φ_w(ω) = σ² (L / (π V)) (1 + (8/3)(1.339 L ω / V)²) / (1 + (1.339 L ω / V)²)^{11/6},
//!   ```
//!
//!   which integrates over 0 < ω < ∞ to σ²; output PSDs `|H(iω)|² Φ_w`, RMS values, Ā = σ_y/σ_w and
//!   the characteristic frequency N₀; and a random-phase time-series synthesis of the same spectrum.
//! - [`GustSystem`]: a continuous linear time-invariant system driven by the gust velocity w_g
//!   (m/s), `ẋ = A x + B w_g`, `y = C x + D w_g`, built from a generalized structural model, a
//!   Roger rational aerodynamic model and the gust force column ([`GustSystem::aeroelastic`]);
//!   simulated exactly for piecewise-linear inputs (first-order hold on the eigen-decomposition of
//!   A), with frequency responses for the spectral analysis. [`GustSystem::lagged`] takes the
//!   gust column as a rational function too ([`RationalGust`], fitted to the doublet lattice's
//!   `Q_hg(ik)` with the motion's lag roots), and general outputs ([`GustOutputs`]: physical
//!   displacements and accelerations, loads at monitoring stations).
//!
//! SI units throughout: m, s, m/s, Pa; angles in rad.

use collar_core::aero::RationalGaf;
use collar_structure::GeneralizedModel;
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use std::f64::consts::PI;
use thiserror::Error;

/// Why a gust analysis failed.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GustError {
    /// A parameter is out of range.
    #[error("gust: {0}")]
    Invalid(String),
    /// The system is unstable (flutter at this flight condition) or not diagonalizable.
    #[error("gust response: {0}")]
    System(String),
}

/// CS-25.341(a)(5)(i) reference gust velocity U_ref in m/s EAS at pressure altitude `altitude`
/// (m): 17.07 m/s at sea level, linearly to 13.41 m/s at 4572 m (15 000 ft), then linearly to
/// 6.36 m/s at 18 288 m (60 000 ft). (At V_D it is half of this, CS-25.341(a)(5)(ii).)
pub fn cs25_reference_velocity(altitude: f64) -> Result<f64, GustError> {
    if !(altitude.is_finite() && (0.0..=18_288.0).contains(&altitude)) {
        return Err(GustError::Invalid(format!("altitude {altitude} m outside 0 … 18 288 m")));
    }
    Ok(if altitude <= 4572.0 {
        17.07 + (13.41 - 17.07) * altitude / 4572.0
    } else {
        13.41 + (6.36 - 13.41) * (altitude - 4572.0) / (18_288.0 - 4572.0)
    })
}

/// CS-25.341(b)(3) limit turbulence intensity U_σ in m/s TAS at altitude `altitude` (m):
/// 27.43 m/s at sea level, linearly to 24.08 m/s at 7315 m (24 000 ft), constant above (to
/// 18 288 m).
pub fn cs25_turbulence_intensity(altitude: f64) -> Result<f64, GustError> {
    if !(altitude.is_finite() && (0.0..=18_288.0).contains(&altitude)) {
        return Err(GustError::Invalid(format!("altitude {altitude} m outside 0 … 18 288 m")));
    }
    Ok(if altitude <= 7315.0 { 27.43 + (24.08 - 27.43) * altitude / 7315.0 } else { 24.08 })
}

/// CS-25.341(a)(6) flight-profile alleviation factor at sea level: `F_g = ½ (F_gz + F_gm)`,
/// `F_gz = 1 − Z_mo / 76 200 m`, `F_gm = √(R₂ tan(π R₁ / 4))`, R₁ = MLW/MTOW, R₂ = MZFW/MTOW.
/// It increases linearly with altitude to 1 at Z_mo ([`alleviation_at`]).
pub fn flight_profile_alleviation(r1: f64, r2: f64, max_operating_altitude: f64) -> Result<f64, GustError> {
    if !((0.0..=1.0).contains(&r1) && (0.0..=1.0).contains(&r2)) {
        return Err(GustError::Invalid(format!("weight ratios R1 = {r1}, R2 = {r2} must be in [0, 1]")));
    }
    if !(max_operating_altitude.is_finite() && max_operating_altitude > 0.0) {
        return Err(GustError::Invalid(format!("Z_mo = {max_operating_altitude} m must be > 0")));
    }
    let fgz = 1.0 - max_operating_altitude / 76_200.0;
    let fgm = (r2 * (PI * r1 / 4.0).tan()).sqrt();
    Ok(0.5 * (fgz + fgm))
}

/// The alleviation factor at `altitude`: linear from its sea-level value to 1 at Z_mo.
pub fn alleviation_at(sea_level: f64, altitude: f64, max_operating_altitude: f64) -> f64 {
    let f = (altitude / max_operating_altitude).clamp(0.0, 1.0);
    sea_level + (1.0 - sea_level) * f
}

/// A "1 − cos" discrete gust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneMinusCosine {
    /// Gradient distance H in m (half the gust length).
    pub gradient: f64,
    /// Peak gust velocity U_ds in m/s (true air speed, positive up).
    pub amplitude: f64,
}

impl OneMinusCosine {
    /// The CS-25.341(a) design gust of gradient distance `gradient` (9–107 m) for the reference
    /// velocity `u_ref` (m/s EAS) and alleviation factor `f_g`, converted to true air speed at
    /// `density` (kg/m³): `U_ds = U_ref F_g (H/107)^{1/6} √(ρ₀/ρ)`.
    pub fn cs25(gradient: f64, u_ref: f64, f_g: f64, density: f64) -> Result<Self, GustError> {
        if !(9.0..=107.0).contains(&gradient) {
            return Err(GustError::Invalid(format!("gradient distance {gradient} m outside 9 … 107 m")));
        }
        if !(u_ref.is_finite() && u_ref > 0.0 && f_g > 0.0 && f_g <= 1.0 && density.is_finite() && density > 0.0) {
            return Err(GustError::Invalid(format!(
                "need U_ref > 0 (got {u_ref}), 0 < F_g ≤ 1 (got {f_g}), density > 0 (got {density})"
            )));
        }
        let eas = u_ref * f_g * (gradient / 107.0).powf(1.0 / 6.0);
        Ok(OneMinusCosine { gradient, amplitude: eas * (collar_core::flight::SEA_LEVEL_DENSITY / density).sqrt() })
    }

    /// Gust velocity (m/s) at penetration distance `s` (m): zero outside 0 ≤ s ≤ 2H.
    pub fn velocity(&self, s: f64) -> f64 {
        if (0.0..=2.0 * self.gradient).contains(&s) {
            0.5 * self.amplitude * (1.0 - (PI * s / self.gradient).cos())
        } else {
            0.0
        }
    }

    /// Duration 2H/V in s at true air speed `speed`.
    pub fn duration(&self, speed: f64) -> f64 {
        2.0 * self.gradient / speed
    }
}

/// The von Kármán vertical turbulence spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VonKarman {
    /// RMS gust velocity σ_w in m/s.
    pub sigma: f64,
    /// Scale length L in m (762 m in CS-25.341(b)).
    pub scale_length: f64,
}

impl VonKarman {
    /// One-sided PSD Φ_w(ω) in (m/s)² per rad/s at circular frequency `omega` (rad/s) and true
    /// air speed `speed` (m/s).
    pub fn psd(&self, omega: f64, speed: f64) -> f64 {
        let x = 1.339 * self.scale_length * omega / speed;
        let x2 = x * x;
        self.sigma * self.sigma * self.scale_length / (PI * speed) * (1.0 + 8.0 / 3.0 * x2)
            / (1.0 + x2).powf(11.0 / 6.0)
    }

    /// A random-phase realization `w(t) = Σ √(2 Φ(ω_k) Δω) cos(ω_k t + φ_k)` on `components`
    /// equally spaced frequencies ω_k = (k − ½) Δω up to `omega_max`, sampled at `times`; phases
    /// from `seed` (reproducible). Its mean square is the spectrum's integral up to `omega_max`.
    pub fn realize(&self, speed: f64, omega_max: f64, components: usize, seed: u64, times: &[f64]) -> Vec<f64> {
        let dw = omega_max / components as f64;
        let mut rng = SplitMix64(seed);
        let parts: Vec<(f64, f64, f64)> = (0..components)
            .map(|k| {
                let w = (k as f64 + 0.5) * dw;
                ((2.0 * self.psd(w, speed) * dw).sqrt(), w, 2.0 * PI * rng.next_f64())
            })
            .collect();
        times.iter().map(|t| parts.iter().map(|(a, w, p)| a * (w * t + p).cos()).sum()).collect()
    }
}

/// SplitMix64: a small seeded generator for reproducible phases.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// q∞, L_a/V, (M − q∞ r² A₂)⁻¹, C − q∞ r A₁ and K − q∞ A₀ at a flight condition.
struct Effective {
    q: f64,
    r: f64,
    m_inv: Mat<f64>,
    c_eff: Mat<f64>,
    k_eff: Mat<f64>,
}

/// The flight condition and lag roots checked, and the aerodynamically modified structural
/// matrices of both gust-system constructors.
fn effective(
    structure: &GeneralizedModel,
    aero: &RationalGaf,
    more_lags: &[(f64, Mat<f64>)],
    reference_length: f64,
    speed: f64,
    density: f64,
) -> Result<Effective, GustError> {
    if !(speed > 0.0 && density > 0.0 && reference_length > 0.0) {
        return Err(GustError::Invalid(format!(
            "need speed > 0 (got {speed}), density > 0 (got {density}), L > 0 (got {reference_length})"
        )));
    }
    if let Some((beta, _)) = aero.lags.iter().chain(more_lags).find(|(b, _)| b.is_nan() || *b <= 0.0) {
        return Err(GustError::Invalid(format!("lag root {beta} must be > 0 (a stable lag −β < 0)")));
    }
    let n = structure.size();
    let q = 0.5 * density * speed * speed;
    let r = reference_length / speed;
    let m_eff = structure.mass() - &aero.a2 * (q * r * r);
    let c_eff = structure.damping() - &aero.a1 * (q * r);
    let k_eff = structure.stiffness() - &aero.a0 * q;
    let m_inv = m_eff.partial_piv_lu().solve(Mat::<f64>::identity(n, n));
    if m_inv.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(GustError::System("the effective mass M − q∞ A₂ (L/V)² is singular".into()));
    }
    Ok(Effective { q, r, m_inv, c_eff, k_eff })
}

/// A continuous LTI system driven by the gust velocity: `ẋ = A x + B w_g`, `y = C x + D w_g`.
#[derive(Debug, Clone)]
pub struct GustSystem {
    /// State matrix (n × n).
    pub a: Mat<f64>,
    /// Gust input (n × 1), per m/s.
    pub b: Mat<f64>,
    /// Outputs (p × n).
    pub c: Mat<f64>,
    /// Feed-through (p × 1).
    pub d: Mat<f64>,
}

/// Time histories of a simulation.
#[derive(Debug, Clone)]
pub struct TimeHistory {
    /// Times, s.
    pub time: Vec<f64>,
    /// Input gust velocity, m/s.
    pub input: Vec<f64>,
    /// Outputs: one vector per output, one value per time.
    pub outputs: Vec<Vec<f64>>,
}

impl TimeHistory {
    /// Largest |y| of output `i` and its time.
    pub fn peak(&self, i: usize) -> (f64, f64) {
        self.outputs[i]
            .iter()
            .zip(&self.time)
            .fold((0.0, 0.0), |m, (y, t)| if y.abs() > m.0 { (y.abs(), *t) } else { m })
    }
}

impl GustSystem {
    /// The aeroelastic system at true air speed `speed` and density `density`: structure
    /// `M q̈ + C q̇ + K q = Q`, aerodynamics in Roger's form
    /// `Q = q∞ [A₀ q + A₁ (L/V) q̇ + A₂ (L/V)² q̈ + Σ_j x_j]`, `ẋ_j = A_{j} q̇ − β_j (V/L) x_j`,
    /// and the quasi-steady gust force `q∞ G w_g / V` (G: n × 1, the gust GAF at k = 0 per unit
    /// w_g/V). States `[q, q̇, x_1 … x_m]`; outputs the coordinates q (n outputs, D = 0).
    pub fn aeroelastic(
        structure: &GeneralizedModel,
        aero: &RationalGaf,
        gust: &Mat<f64>,
        reference_length: f64,
        speed: f64,
        density: f64,
    ) -> Result<Self, GustError> {
        let n = structure.size();
        if gust.shape() != (n, 1) || aero.a0.shape() != (n, n) {
            return Err(GustError::Invalid(format!(
                "the structure has {n} coordinates; the aerodynamic model is {}×{} and the gust column {}×{}",
                aero.a0.nrows(),
                aero.a0.ncols(),
                gust.nrows(),
                gust.ncols()
            )));
        }
        let Effective { q, r, m_inv, c_eff, k_eff } =
            effective(structure, aero, &[], reference_length, speed, density)?;
        let lags = aero.lags.len();
        let ns = 2 * n + lags * n;
        let mut a = Mat::<f64>::zeros(ns, ns);
        let mk = &m_inv * &k_eff;
        let mc = &m_inv * &c_eff;
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
                a[(n + i, n + j)] = -mc[(i, j)];
            }
        }
        for (l, (beta, aj)) in aero.lags.iter().enumerate() {
            let off = 2 * n + l * n;
            for i in 0..n {
                for j in 0..n {
                    a[(n + i, off + j)] = q * m_inv[(i, j)];
                    a[(off + i, n + j)] = aj[(i, j)];
                }
                a[(off + i, off + i)] = -beta / r;
            }
        }
        let g = &m_inv * gust * (q / speed);
        let b = Mat::from_fn(ns, 1, |i, _| if (n..2 * n).contains(&i) { g[(i - n, 0)] } else { 0.0 });
        let c = Mat::from_fn(n, ns, |i, j| if i == j { 1.0 } else { 0.0 });
        Ok(GustSystem { a, b, c, d: Mat::zeros(n, 1) })
    }

    /// Frequency response of every output to w_g at circular frequency `omega` (rad/s).
    pub fn frequency_response(&self, omega: f64) -> Vec<c64> {
        let ns = self.a.nrows();
        let m = Mat::from_fn(ns, ns, |i, j| c64::new(-self.a[(i, j)], if i == j { omega } else { 0.0 }));
        let b = Mat::from_fn(ns, 1, |i, _| c64::new(self.b[(i, 0)], 0.0));
        let x = m.partial_piv_lu().solve(&b);
        (0..self.c.nrows()).map(|o| (0..ns).map(|j| x[(j, 0)] * self.c[(o, j)]).sum::<c64>() + self.d[(o, 0)]).collect()
    }

    /// Simulate from rest for the input samples `input` (m/s) at times `k dt`, exactly for an
    /// input linear between samples (first-order hold on the eigen-decomposition of A).
    pub fn simulate(&self, input: &[f64], dt: f64) -> Result<TimeHistory, GustError> {
        if let Some(k) = input.iter().position(|u| !u.is_finite()) {
            return Err(GustError::Invalid(format!("input sample {k} is not finite ({})", input[k])));
        }
        Ok(self.stepper(dt)?.run(self, input))
    }

    /// The first-order-hold step of the modal (diagonal) form, for time step `dt`: computed once,
    /// reused for every input history at that step.
    fn stepper(&self, dt: f64) -> Result<Stepper, GustError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(GustError::Invalid(format!("time step {dt} s must be > 0")));
        }
        let ns = self.a.nrows();
        let evd = self.a.eigen().map_err(|e| GustError::System(format!("eigen-decomposition failed: {e:?}")))?;
        let lambda: Vec<c64> = (0..ns).map(|i| evd.S()[i]).collect();
        if let Some(l) = lambda.iter().find(|l| l.re >= 0.0) {
            return Err(GustError::System(format!(
                "the system is unstable at this flight condition (eigenvalue {} + {}i): flutter or divergence",
                l.re, l.im
            )));
        }
        let v = evd.U().to_owned();
        let v_inv = v.partial_piv_lu().solve(Mat::<c64>::identity(ns, ns));
        let cond = v.norm_l2() * v_inv.norm_l2();
        if !(cond.is_finite() && cond < 1e10) {
            return Err(GustError::System(format!("A is not (well) diagonalizable: condition number {cond:.3e}")));
        }
        let bz: Vec<c64> = (0..ns).map(|i| (0..ns).map(|j| v_inv[(i, j)] * self.b[(j, 0)]).sum()).collect();
        let cv = Mat::from_fn(self.c.nrows(), ns, |o, j| (0..ns).map(|k| v[(k, j)] * self.c[(o, k)]).sum::<c64>());
        let step: Vec<(c64, c64, c64)> = lambda
            .iter()
            .map(|&l| {
                let x = l * dt;
                let e = x.exp();
                let (p1, p2) = if x.norm() < 1e-4 {
                    (c64::new(1.0, 0.0) + x / 2.0 + x * x / 6.0, c64::new(0.5, 0.0) + x / 6.0 + x * x / 24.0)
                } else {
                    ((e - 1.0) / x, (e - 1.0 - x) / (x * x))
                };
                (e, p1 * dt, p2 * dt)
            })
            .collect();
        Ok(Stepper { dt, bz, cv, step })
    }

    /// Response to a 1 − cos gust entered at t = 0, at true air speed `speed`, sampled at `dt`
    /// up to `t_end`.
    pub fn one_minus_cosine(
        &self,
        gust: &OneMinusCosine,
        speed: f64,
        dt: f64,
        t_end: f64,
    ) -> Result<TimeHistory, GustError> {
        if !(t_end > 0.0 && speed > 0.0) {
            return Err(GustError::Invalid(format!("need t_end > 0 (got {t_end}) and speed > 0 (got {speed})")));
        }
        Ok(self.stepper(dt)?.run(self, &gust_input(gust, speed, dt, t_end)))
    }

    /// The worst 1 − cos gust for output `output` over the gradient distances `gradients`:
    /// `(H, peak |y|)` for each, and the index of the largest.
    pub fn worst_gust(
        &self,
        output: usize,
        gradients: &[f64],
        amplitude: impl Fn(f64) -> f64,
        speed: f64,
        dt: f64,
        t_after: f64,
    ) -> Result<(Vec<(f64, f64)>, usize), GustError> {
        if !(speed > 0.0 && t_after >= 0.0) {
            return Err(GustError::Invalid(format!("need speed > 0 (got {speed}) and t_after ≥ 0 (got {t_after})")));
        }
        let stepper = self.stepper(dt)?;
        let mut peaks = Vec::with_capacity(gradients.len());
        for &h in gradients {
            let g = OneMinusCosine { gradient: h, amplitude: amplitude(h) };
            let r = stepper.run(self, &gust_input(&g, speed, dt, g.duration(speed) + t_after));
            peaks.push((h, r.peak(output).0));
        }
        let worst = (0..peaks.len()).max_by(|&i, &j| peaks[i].1.total_cmp(&peaks[j].1)).unwrap_or(0);
        Ok((peaks, worst))
    }

    /// Spectral response to von Kármán turbulence, output `output`: RMS σ_y, Ā = σ_y/σ_w and
    /// N₀ = (1/2π) √(∫ω² Φ_y dω / ∫ Φ_y dω) in Hz, by the trapezoidal rule on `omegas` (rad/s).
    pub fn turbulence(&self, output: usize, spectrum: &VonKarman, speed: f64, omegas: &[f64]) -> SpectralResponse {
        let phi: Vec<f64> =
            omegas.iter().map(|&w| self.frequency_response(w)[output].norm_sqr() * spectrum.psd(w, speed)).collect();
        let (mut m0, mut m2) = (0.0, 0.0);
        for i in 1..omegas.len() {
            let h = omegas[i] - omegas[i - 1];
            m0 += 0.5 * h * (phi[i] + phi[i - 1]);
            m2 += 0.5 * h * (phi[i] * omegas[i].powi(2) + phi[i - 1] * omegas[i - 1].powi(2));
        }
        let rms = m0.sqrt();
        SpectralResponse {
            rms,
            a_bar: rms / spectrum.sigma,
            n0: (m2 / m0).sqrt() / (2.0 * PI),
            psd: omegas.iter().copied().zip(phi).collect(),
        }
    }
}

/// The gust force column in a lag-only rational form (per unit q∞ and unit w_g/V):
/// `G(p) = G₀ + Σ_j G_j p / (p + β_j)`. With β_j the lag roots of the motion's fit this is a
/// fit of the tabulated DLM column `Q_hg(ik)` (`collar_rom::rfa::roger_matrices` with
/// `quadratic = false`); the lags carry the gust-penetration delay across the surface (Küssner's
/// ψ(s) = 1 − 0.5 e^{−0.13 s} − 0.5 e^{−s} is this form with G₀ = 1, G = −0.5, −0.5).
#[derive(Debug, Clone, PartialEq)]
pub struct RationalGust {
    /// G₀ (rows × 1): the quasi-steady column, exact at k = 0.
    pub g0: Mat<f64>,
    /// (β_j, G_j), β_j > 0 in units of reduced frequency.
    pub lags: Vec<(f64, Mat<f64>)>,
}

/// Outputs of a lagged gust system, p rows:
/// `y = Y_q q + Y_a q̈ + q∞ [L₀ q + L₁ (L/V) q̇ + L₂ (L/V)² q̈ + Σ L_j z_j + L_g(p) w_g/V]`
/// with z_j the lag states of the motion (`p/(p + β_j) q`); e.g. the coordinates (Y_q = I), a
/// physical displacement or acceleration (a mode-shape row in Y_q or Y_a), or a load at a
/// monitoring station (aerodynamic part in L, L_g; inertial part −S M Φ in Y_a).
#[derive(Debug, Clone)]
pub struct GustOutputs {
    /// Y_q (p × n).
    pub displacement: Mat<f64>,
    /// Y_a (p × n).
    pub acceleration: Mat<f64>,
    /// L₀, L₁, L₂ and L_j (p × n each; lag roots those of the aerodynamic model).
    pub aerodynamic: RationalGaf,
    /// L_g (p × 1; lag roots those of the gust column).
    pub aerodynamic_gust: RationalGust,
}

impl GustOutputs {
    /// The n coordinates q, for an aerodynamic model with `lags` and a gust column with `gust_lags`.
    pub fn coordinates(n: usize, lags: &[f64], gust_lags: &[f64]) -> Self {
        GustOutputs {
            displacement: Mat::identity(n, n),
            acceleration: Mat::zeros(n, n),
            aerodynamic: RationalGaf {
                a0: Mat::zeros(n, n),
                a1: Mat::zeros(n, n),
                a2: Mat::zeros(n, n),
                lags: lags.iter().map(|&b| (b, Mat::zeros(n, n))).collect(),
            },
            aerodynamic_gust: RationalGust {
                g0: Mat::zeros(n, 1),
                lags: gust_lags.iter().map(|&b| (b, Mat::zeros(n, 1))).collect(),
            },
        }
    }

    /// Number of outputs.
    pub fn len(&self) -> usize {
        self.displacement.nrows()
    }

    /// Whether there are no outputs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl GustSystem {
    /// The aeroelastic system with a rational gust column: as [`GustSystem::aeroelastic`], but
    /// the gust force is `q∞ G(p) w_g / V` ([`RationalGust`]) and the outputs are `outputs`.
    /// States `[q, q̇, z_1 … z_m, y_1 … y_l]`: the motion's lag states `ż_j = q̇ − (β_j V/L) z_j`
    /// (n each; force `q∞ A_j z_j`) and the gust's `ẏ_j = (β_j V/L)(w_g − y_j)` (scalars;
    /// `p/(p + β) w = w − y`, force `q∞ G_j (w_g − y_j)/V`).
    pub fn lagged(
        structure: &GeneralizedModel,
        aero: &RationalGaf,
        gust: &RationalGust,
        outputs: &GustOutputs,
        reference_length: f64,
        speed: f64,
        density: f64,
    ) -> Result<Self, GustError> {
        let n = structure.size();
        let p = outputs.len();
        let bad_gust = gust.g0.shape() != (n, 1) || gust.lags.iter().any(|(_, g)| g.shape() != (n, 1));
        if aero.a0.shape() != (n, n) || bad_gust {
            return Err(GustError::Invalid(format!(
                "the structure has {n} coordinates; the aerodynamic model is {}×{} and the gust column {}×{}",
                aero.a0.nrows(),
                aero.a0.ncols(),
                gust.g0.nrows(),
                gust.g0.ncols()
            )));
        }
        let o = outputs;
        let shapes_ok = [&o.displacement, &o.acceleration, &o.aerodynamic.a0, &o.aerodynamic.a1, &o.aerodynamic.a2]
            .into_iter()
            .chain(o.aerodynamic.lags.iter().map(|l| &l.1))
            .all(|m| m.shape() == (p, n))
            && o.aerodynamic_gust.g0.shape() == (p, 1)
            && o.aerodynamic_gust.lags.iter().all(|l| l.1.shape() == (p, 1));
        let same_roots = |a: &[(f64, Mat<f64>)], b: &[(f64, Mat<f64>)]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.0 == y.0)
        };
        if !shapes_ok
            || !same_roots(&o.aerodynamic.lags, &aero.lags)
            || !same_roots(&o.aerodynamic_gust.lags, &gust.lags)
        {
            return Err(GustError::Invalid(format!(
                "the outputs must be {p}×{n} (gust terms {p}×1) with the lag roots of the aerodynamic model and gust column"
            )));
        }
        let Effective { q, r, m_inv, c_eff, k_eff } =
            effective(structure, aero, &gust.lags, reference_length, speed, density)?;
        let (ml, gl) = (aero.lags.len(), gust.lags.len());
        let ns = 2 * n + ml * n + gl;
        let goff = 2 * n + ml * n;
        // The generalized force F = F_x x + F_w w_g (without the A₂ q̈ and A₁ q̇ terms, which are in M_eff, C_eff).
        let mut fx = Mat::<f64>::zeros(n, ns);
        let mut fw = Mat::<f64>::zeros(n, 1);
        for i in 0..n {
            for j in 0..n {
                fx[(i, j)] = -k_eff[(i, j)];
                fx[(i, n + j)] = -c_eff[(i, j)];
            }
            for (l, (_, aj)) in aero.lags.iter().enumerate() {
                for j in 0..n {
                    fx[(i, 2 * n + l * n + j)] = q * aj[(i, j)];
                }
            }
            fw[(i, 0)] = q / speed * (gust.g0[(i, 0)] + gust.lags.iter().map(|(_, g)| g[(i, 0)]).sum::<f64>());
            for (l, (_, g)) in gust.lags.iter().enumerate() {
                fx[(i, goff + l)] = -q / speed * g[(i, 0)];
            }
        }
        let acc_x = &m_inv * &fx;
        let acc_w = &m_inv * &fw;
        let mut a = Mat::<f64>::zeros(ns, ns);
        let mut b = Mat::<f64>::zeros(ns, 1);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..ns {
                a[(n + i, j)] = acc_x[(i, j)];
            }
            b[(n + i, 0)] = acc_w[(i, 0)];
        }
        for (l, (beta, _)) in aero.lags.iter().enumerate() {
            let off = 2 * n + l * n;
            for i in 0..n {
                a[(off + i, n + i)] = 1.0;
                a[(off + i, off + i)] = -beta / r;
            }
        }
        for (l, (beta, _)) in gust.lags.iter().enumerate() {
            a[(goff + l, goff + l)] = -beta / r;
            b[(goff + l, 0)] = beta / r;
        }
        // Outputs: q̈ = acc_x x + acc_w w.
        let yq = &o.displacement + &o.aerodynamic.a0 * q;
        let yv = &o.aerodynamic.a1 * (q * r);
        let ya = &o.acceleration + &o.aerodynamic.a2 * (q * r * r);
        let mut c = &ya * &acc_x;
        let mut d = &ya * &acc_w;
        for i in 0..p {
            for j in 0..n {
                c[(i, j)] += yq[(i, j)];
                c[(i, n + j)] += yv[(i, j)];
            }
            for (l, (_, lj)) in o.aerodynamic.lags.iter().enumerate() {
                for j in 0..n {
                    c[(i, 2 * n + l * n + j)] += q * lj[(i, j)];
                }
            }
            let g = &o.aerodynamic_gust;
            d[(i, 0)] += q / speed * (g.g0[(i, 0)] + g.lags.iter().map(|(_, x)| x[(i, 0)]).sum::<f64>());
            for (l, (_, x)) in g.lags.iter().enumerate() {
                c[(i, goff + l)] -= q / speed * x[(i, 0)];
            }
        }
        Ok(GustSystem { a, b, c, d })
    }
}

/// Samples of a 1 − cos gust entered at t = 0, every `dt` up to `t_end`.
fn gust_input(gust: &OneMinusCosine, speed: f64, dt: f64, t_end: f64) -> Vec<f64> {
    let steps = (t_end / dt).ceil() as usize + 1;
    (0..steps).map(|k| gust.velocity(speed * k as f64 * dt)).collect()
}

/// The exact first-order-hold step of a [`GustSystem`] in modal coordinates.
struct Stepper {
    dt: f64,
    /// V⁻¹ B.
    bz: Vec<c64>,
    /// C V.
    cv: Mat<c64>,
    /// Per mode: (e^{λh}, h φ₁(λh), h φ₂(λh)).
    step: Vec<(c64, c64, c64)>,
}

impl Stepper {
    fn run(&self, sys: &GustSystem, input: &[f64]) -> TimeHistory {
        let ns = self.step.len();
        let mut z = vec![c64::new(0.0, 0.0); ns];
        let mut outputs = vec![Vec::with_capacity(input.len()); self.cv.nrows()];
        for (kk, &u) in input.iter().enumerate() {
            if kk > 0 {
                let u0 = input[kk - 1];
                for ((zi, &(e, p1, p2)), &b) in z.iter_mut().zip(&self.step).zip(&self.bz) {
                    *zi = e * *zi + p1 * b * u0 + p2 * b * (u - u0);
                }
            }
            for (o, series) in outputs.iter_mut().enumerate() {
                let y: c64 = (0..ns).map(|j| self.cv[(o, j)] * z[j]).sum();
                series.push(y.re + sys.d[(o, 0)] * u);
            }
        }
        TimeHistory { time: (0..input.len()).map(|k| k as f64 * self.dt).collect(), input: input.to_vec(), outputs }
    }
}

/// The spectral response of one output to continuous turbulence.
#[derive(Debug, Clone)]
pub struct SpectralResponse {
    /// RMS of the output.
    pub rms: f64,
    /// Ā = σ_y / σ_w.
    pub a_bar: f64,
    /// Characteristic frequency N₀ in Hz.
    pub n0: f64,
    /// The output PSD: (ω in rad/s, Φ_y per rad/s).
    pub psd: Vec<(f64, f64)>,
}
