//! Aeroservoelasticity: the elastic aircraft with its control surfaces, actuators, sensors and a
//! control law as one linear time-invariant system, and the same model simulated in time with
//! non-linear elements.
//!
//! **Plant.** Generalized coordinates q (n), control-surface rotations δ (n_c, rad, positive as
//! the aerodynamic control columns are defined). With `u = [q; δ]`, `q∞ = ½ρV²`, `r = L_a/V` and a
//! rational aerodynamic model with control columns (Roger's form, thesis eqs. 2.57–2.58, the
//! controls restrained by their actuators):
//!
//! ```text
//! M q̈ + C q̇ + K q = q∞ [A0 u + r A1 u̇ + r² A2 ü + Σ_j A_j x_j] − M_qδ δ̈,
//! ẋ_j = u̇ − (β_j / r) x_j                                  (lag states, n + n_c each)
//! ```
//!
//! where `M_qδ` is the inertial coupling of the surfaces with the structure (for BACT the
//! plunge–flap static moment S_hδ). Each control surface is driven by an [`Actuator`] (a
//! transfer function from the command c to δ of relative degree ≥ 2, so δ, δ̇ and δ̈ are outputs
//! of its state), with optional position and rate limits for time simulation. [`Sensor`]s
//! measure a linear combination of q, q̇ or q̈ (accelerometers and displacement transducers at
//! points, rate gyros, generalized coordinates), optionally through a continuous filter (an
//! anti-aliasing filter, a pseudo-integrator of accelerations: any [`Lti`] block).
//!
//! **Controller** ([`Controller`]): an analog [`Lti`] from the sensor outputs to the commands,
//! or a digital one (discrete matrices, sample time T, computational delay τ ≤ T, zero-order
//! hold on its output). Closed-loop eigenvalues of a digital loop come from the exact
//! sampled-data model (the plant discretized by ZOH with the fractional delay, the matrix
//! exponential by nalgebra's Padé scaling-and-squaring), mapped back by `s = ln(z)/T`.
//!
//! Analyses: closed-loop eigenvalues at a flight point, root loci and V–g over a speed sweep with
//! the structural branches followed by continuity ([`sweep`]), open- and closed-loop frequency
//! responses and loop-at-a-time gain and phase margins ([`frequency`]), time simulation with
//! saturation, rate limits and freeplay ([`simulate`]), and the design of a PI flutter
//! suppressor by a genetic algorithm ([`design`]).
//!
//! SI units: m, s, rad, kg, N, Pa; frequencies in rad/s unless a name says Hz.

pub mod design;
pub mod frequency;
pub mod lti;
pub mod simulate;
pub mod sweep;

pub use lti::Lti;

use collar_core::aero::RationalGaf;
use collar_core::c64;
use collar_core::flight::FlightPoint;
use collar_core::linalg::RMat;
use collar_structure::GeneralizedModel;
use faer::Mat;
use faer::linalg::solvers::Solve;
use lti::all_finite;
use thiserror::Error;

/// Why an aeroservoelastic model or analysis failed.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum AseError {
    /// A model part is invalid (sizes, signs, non-finite values).
    #[error("aeroservoelastic model: {0}")]
    Invalid(String),
    /// A numerical step failed (singular matrix, eigenvalues).
    #[error("aeroservoelastic analysis: {0}")]
    Numerical(String),
    /// A time simulation diverged or could not keep its accuracy.
    #[error("time simulation: {0}")]
    Simulation(String),
}

/// Rational aerodynamics with control columns: `Q/q∞ = H(p) [q; δ]`, every matrix n × (n + n_c),
/// `H(p) = A0 + A1 p + A2 p² + Σ_j A_j p/(p + β_j)` with β_j > 0 (Roger's form).
#[derive(Debug, Clone)]
pub struct ControlAero {
    /// The rational model; its matrices have n rows and n + n_c columns.
    pub gaf: RationalGaf,
    /// Aerodynamic reference length L_a in m (half the reference chord).
    pub reference_length: f64,
}

/// A control-surface actuator: δ(s) = N(s)/D(s) c(s), relative degree ≥ 2.
#[derive(Debug, Clone)]
pub struct Actuator {
    /// Name, for messages and outputs.
    pub name: String,
    /// Realization: ẇ = A w + B c.
    lti: Lti,
    /// Rows giving [δ, δ̇, δ̈] = Cout w + Dout c.
    c_out: RMat,
    d_out: [f64; 3],
    /// Natural frequency (rad/s) and damping ratio when second order (limits need them).
    second_order: Option<(f64, f64)>,
    /// Position limit |δ| ≤ δ_max in rad (time simulation only).
    pub position_limit: Option<f64>,
    /// Rate limit |δ̇| ≤ δ̇_max in rad/s (time simulation only).
    pub rate_limit: Option<f64>,
}

impl Actuator {
    /// The second-order servo `δ/c = ω²/(s² + 2ζω s + ω²)`.
    pub fn second_order(name: &str, omega: f64, zeta: f64) -> Result<Self, AseError> {
        if !(omega.is_finite() && omega > 0.0 && zeta.is_finite() && zeta > 0.0) {
            return Err(AseError::Invalid(format!(
                "actuator {name}: need ω > 0 rad/s and ζ > 0, got ω = {omega}, ζ = {zeta}"
            )));
        }
        let mut a = Self::transfer_function(name, &[omega * omega], &[1.0, 2.0 * zeta * omega, omega * omega])?;
        a.second_order = Some((omega, zeta));
        Ok(a)
    }

    /// A general actuator transfer function (descending powers of s), stable, with relative
    /// degree ≥ 2 so that δ̈ is defined; position and rate limits need [`Actuator::second_order`].
    pub fn transfer_function(name: &str, num: &[f64], den: &[f64]) -> Result<Self, AseError> {
        let lti = Lti::transfer_function(num, den).map_err(|e| AseError::Invalid(format!("actuator {name}: {e}")))?;
        let m = lti.states();
        let n_num = num.iter().skip_while(|v| **v == 0.0).count();
        if m < 2 || n_num + 2 > m + 1 {
            return Err(AseError::Invalid(format!(
                "actuator {name}: relative degree must be ≥ 2 (δ̈ must not jump with the command); numerator degree {} over denominator degree {m}",
                n_num.saturating_sub(1)
            )));
        }
        if let Ok(ev) = lti.a.eigenvalues()
            && let Some(l) = ev.iter().find(|l| l.re >= 0.0)
        {
            return Err(AseError::Invalid(format!("actuator {name} is not stable: pole {} + {}i", l.re, l.im)));
        }
        // δ = C w, δ̇ = C A w (C B = 0), δ̈ = C A² w + C A B c.
        let ca = &lti.c * &lti.a;
        let caa = &ca * &lti.a;
        let cab = (&ca * &lti.b)[(0, 0)];
        let c_out = Mat::from_fn(3, m, |i, j| [lti.c[(0, j)], ca[(0, j)], caa[(0, j)]][i]);
        Ok(Self {
            name: name.to_string(),
            lti,
            c_out,
            d_out: [0.0, 0.0, cab],
            second_order: None,
            position_limit: None,
            rate_limit: None,
        })
    }

    /// The same actuator with a position limit (rad) and/or a rate limit (rad/s).
    pub fn with_limits(mut self, position: Option<f64>, rate: Option<f64>) -> Result<Self, AseError> {
        for (what, v) in [("position", position), ("rate", rate)] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(AseError::Invalid(format!(
                    "actuator {}: the {what} limit must be > 0, got {v}",
                    self.name
                )));
            }
        }
        if (position.is_some() || rate.is_some()) && self.second_order.is_none() {
            return Err(AseError::Invalid(format!(
                "actuator {}: position and rate limits are modelled for second-order actuators only",
                self.name
            )));
        }
        self.position_limit = position;
        self.rate_limit = rate;
        Ok(self)
    }

    /// Number of states.
    pub fn states(&self) -> usize {
        self.lti.states()
    }
}

/// What a sensor measures of the generalized coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measured {
    /// `φ·q` (a displacement or rotation).
    Displacement,
    /// `φ·q̇` (a velocity; a rate gyro when φ is a rotation row).
    Velocity,
    /// `φ·q̈` (an accelerometer).
    Acceleration,
}

/// A sensor: `y = φ · {q, q̇, q̈}`, φ the mode-shape row of the measured quantity.
#[derive(Debug, Clone)]
pub struct Sensor {
    /// Name, for messages and outputs.
    pub name: String,
    /// The row φ (one entry per generalized coordinate).
    pub row: Vec<f64>,
    /// What is measured.
    pub measured: Measured,
}

impl Sensor {
    /// A sensor of one generalized coordinate.
    pub fn coordinate(name: &str, n: usize, index: usize, measured: Measured) -> Self {
        Self { name: name.into(), row: (0..n).map(|i| f64::from(u8::from(i == index))).collect(), measured }
    }
}

/// Freeplay of a generalized coordinate: the restoring force `k q_i` of the linear model becomes
/// `k · dz(q_i)` with the dead zone `dz(q) = q − g` for q > g, 0 for |q| ≤ g, q + g for q < −g
/// (time simulation only; the linear analyses use the nominal stiffness).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Freeplay {
    /// The coordinate.
    pub coordinate: usize,
    /// Half-width g of the gap (units of the coordinate).
    pub gap: f64,
    /// The stiffness k acting through the gap (part of K_ii).
    pub stiffness: f64,
}

/// The aeroservoelastic plant: structure, aerodynamics with control columns, actuators, sensors.
#[derive(Debug, Clone)]
pub struct AseModel {
    structure: GeneralizedModel,
    aero: ControlAero,
    control_inertia: RMat,
    actuators: Vec<Actuator>,
    sensors: Vec<Sensor>,
    filter: Option<Lti>,
    freeplay: Vec<Freeplay>,
}

/// A controller from the sensor outputs to the actuator commands.
#[derive(Debug, Clone)]
pub enum Controller {
    /// No feedback (open loop).
    Open,
    /// A continuous law.
    Analog(Lti),
    /// A discrete law `x_{k+1} = A x_k + B y_k, c_k = C x_k + D y_k`, sampled every `period` s;
    /// c_k is applied `delay` s after the sample (0 ≤ delay ≤ period) and held to the next.
    Digital {
        /// The discrete law.
        law: Lti,
        /// Sample time T in s.
        period: f64,
        /// Computational delay τ in s.
        delay: f64,
    },
}

impl Controller {
    /// A digital implementation of an analog law by the Tustin transform.
    pub fn digital_from_analog(law: &Lti, period: f64, delay: f64) -> Result<Self, AseError> {
        let c = Controller::Digital { law: law.tustin(period)?, period, delay };
        c.check_timing()?;
        Ok(c)
    }

    fn check_timing(&self) -> Result<(), AseError> {
        if let Controller::Digital { period, delay, .. } = self
            && !(period.is_finite() && *period > 0.0 && delay.is_finite() && (0.0..=*period).contains(delay))
        {
            return Err(AseError::Invalid(format!(
                "digital controller: need sample time T > 0 and 0 ≤ delay ≤ T, got T = {period} s, delay = {delay} s"
            )));
        }
        Ok(())
    }

    fn law(&self) -> Option<&Lti> {
        match self {
            Controller::Open => None,
            Controller::Analog(l) | Controller::Digital { law: l, .. } => Some(l),
        }
    }
}

/// Where the blocks of the plant state sit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    /// Generalized coordinates.
    pub n: usize,
    /// Control surfaces.
    pub controls: usize,
    /// Lag roots.
    pub lags: usize,
    /// First actuator state.
    pub actuator_start: usize,
    /// First sensor-filter state.
    pub filter_start: usize,
    /// Total number of plant states.
    pub total: usize,
}

/// The plant at one flight point: `Ẋ = A X + B c, y = C X + D c` and the pieces the time
/// simulation needs.
#[derive(Debug, Clone)]
pub struct Plant {
    /// State matrix.
    pub a: RMat,
    /// Command input matrix.
    pub b: RMat,
    /// Sensor output matrix.
    pub c: RMat,
    /// Command feedthrough to the sensors.
    pub d: RMat,
    /// The state layout.
    pub layout: StateLayout,
    /// q̈ = G_x [q; q̇; x_lag] + G_δ [δ; δ̇; δ̈] (n × …).
    pub(crate) g_x: RMat,
    pub(crate) g_delta: RMat,
    /// M̃⁻¹ (for freeplay forces).
    pub(crate) m_inv: RMat,
    /// β_j V / L_a.
    pub(crate) lag_rates: Vec<f64>,
}

impl AseModel {
    /// A plant; `control_inertia` is M_qδ (n × n_c), one actuator per control column.
    pub fn new(
        structure: GeneralizedModel,
        aero: ControlAero,
        control_inertia: RMat,
        actuators: Vec<Actuator>,
        sensors: Vec<Sensor>,
    ) -> Result<Self, AseError> {
        let n = structure.size();
        let nc = actuators.len();
        let g = &aero.gaf;
        let shape = (n, n + nc);
        let bad = |what: &str, r: usize, c: usize| {
            AseError::Invalid(format!(
                "{what} is {r}×{c}; with {n} generalized coordinates and {nc} actuators it must be {n}×{}",
                n + nc
            ))
        };
        for (what, m) in [("aerodynamic A0", &g.a0), ("aerodynamic A1", &g.a1), ("aerodynamic A2", &g.a2)] {
            if m.shape() != shape {
                return Err(bad(what, m.nrows(), m.ncols()));
            }
            if !all_finite(m) {
                return Err(AseError::Invalid(format!("{what} has a non-finite entry")));
            }
        }
        for (j, (beta, m)) in g.lags.iter().enumerate() {
            if !(beta.is_finite() && *beta > 0.0) {
                return Err(AseError::Invalid(format!(
                    "lag root {} is β = {beta}: lag roots −β must be negative (β > 0)",
                    j + 1
                )));
            }
            if m.shape() != shape {
                return Err(bad(&format!("lag matrix {}", j + 1), m.nrows(), m.ncols()));
            }
        }
        if !(aero.reference_length.is_finite() && aero.reference_length > 0.0) {
            return Err(AseError::Invalid(format!("reference length must be > 0 m, got {}", aero.reference_length)));
        }
        if control_inertia.shape() != (n, nc) || !all_finite(&control_inertia) {
            return Err(AseError::Invalid(format!(
                "control inertia M_qδ must be a finite {n}×{nc} matrix, got {}×{}",
                control_inertia.nrows(),
                control_inertia.ncols()
            )));
        }
        for s in &sensors {
            if s.row.len() != n || s.row.iter().any(|v| !v.is_finite()) {
                return Err(AseError::Invalid(format!(
                    "sensor {}: its row has {} finite entries, the structure has {n} coordinates",
                    s.name,
                    s.row.len()
                )));
            }
        }
        Ok(Self { structure, aero, control_inertia, actuators, sensors, filter: None, freeplay: Vec::new() })
    }

    /// Sensor outputs pass through a continuous filter (inputs = outputs = number of sensors),
    /// e.g. [`Lti::parallel`] of anti-aliasing filters.
    pub fn with_sensor_filter(mut self, filter: Lti) -> Result<Self, AseError> {
        let ny = self.sensors.len();
        if filter.inputs() != ny || filter.outputs() != ny {
            return Err(AseError::Invalid(format!(
                "sensor filter has {} inputs and {} outputs; there are {ny} sensors",
                filter.inputs(),
                filter.outputs()
            )));
        }
        self.filter = Some(filter);
        Ok(self)
    }

    /// Freeplay elements (time simulation).
    pub fn with_freeplay(mut self, freeplay: Vec<Freeplay>) -> Result<Self, AseError> {
        for f in &freeplay {
            if f.coordinate >= self.structure.size() || !(f.gap.is_finite() && f.gap >= 0.0 && f.stiffness.is_finite())
            {
                return Err(AseError::Invalid(format!(
                    "freeplay on coordinate {}: need an existing coordinate, a gap ≥ 0 and a finite stiffness",
                    f.coordinate
                )));
            }
        }
        self.freeplay = freeplay;
        Ok(self)
    }

    /// The structural model.
    pub fn structure(&self) -> &GeneralizedModel {
        &self.structure
    }

    /// The actuators, one per control surface.
    pub fn actuators(&self) -> &[Actuator] {
        &self.actuators
    }

    /// Mutable actuators (to change limits).
    pub fn actuators_mut(&mut self) -> &mut [Actuator] {
        &mut self.actuators
    }

    /// The sensors.
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }

    /// Number of control surfaces.
    pub fn controls(&self) -> usize {
        self.actuators.len()
    }

    /// The aerodynamic reference length L_a in m.
    pub fn reference_length(&self) -> f64 {
        self.aero.reference_length
    }

    /// Check that a controller fits this plant.
    pub fn check_controller(&self, controller: &Controller) -> Result<(), AseError> {
        controller.check_timing()?;
        if let Some(l) = controller.law()
            && (l.inputs() != self.sensors.len() || l.outputs() != self.controls())
        {
            return Err(AseError::Invalid(format!(
                "controller has {} inputs and {} outputs; the plant has {} sensors and {} actuators",
                l.inputs(),
                l.outputs(),
                self.sensors.len(),
                self.controls()
            )));
        }
        Ok(())
    }

    /// The plant matrices at a flight point.
    pub fn plant(&self, fp: FlightPoint) -> Result<Plant, AseError> {
        if !(fp.speed.is_finite() && fp.speed > 0.0 && fp.density.is_finite() && fp.density >= 0.0) {
            return Err(AseError::Invalid(format!(
                "flight point needs speed > 0 and density ≥ 0, got V = {} m/s, ρ = {} kg/m³",
                fp.speed, fp.density
            )));
        }
        let n = self.structure.size();
        let nc = self.controls();
        let nu = n + nc;
        let g = &self.aero.gaf;
        let nl = g.lags.len();
        let q = fp.dynamic_pressure();
        let r = self.aero.reference_length / fp.speed;
        let (m, c, k) = (self.structure.mass(), self.structure.damping(), self.structure.stiffness());
        let mt = Mat::from_fn(n, n, |i, j| m[(i, j)] - q * r * r * g.a2[(i, j)]);
        let m_inv = mt.partial_piv_lu().solve(Mat::<f64>::identity(n, n));
        if !all_finite(&m_inv) {
            return Err(AseError::Numerical(
                "the aerodynamically modified mass matrix M − q∞ r² A2 is singular".into(),
            ));
        }
        // Forces on q: [q | q̇ | x_lag (nl × nu)] and [δ | δ̇ | δ̈].
        let nx = 2 * n + nl * nu;
        let fx = Mat::from_fn(n, nx, |i, j| {
            if j < n {
                -(k[(i, j)] - q * g.a0[(i, j)])
            } else if j < 2 * n {
                -(c[(i, j - n)] - q * r * g.a1[(i, j - n)])
            } else {
                let l = (j - 2 * n) / nu;
                q * g.lags[l].1[(i, (j - 2 * n) % nu)]
            }
        });
        let fd = Mat::from_fn(n, 3 * nc, |i, j| {
            let (kind, jc) = (j / nc.max(1), j % nc.max(1));
            match kind {
                0 => q * g.a0[(i, n + jc)],
                1 => q * r * g.a1[(i, n + jc)],
                _ => q * r * r * g.a2[(i, n + jc)] - self.control_inertia[(i, jc)],
            }
        });
        let g_x = &m_inv * &fx;
        let g_delta = &m_inv * &fd;
        let lag_rates: Vec<f64> = g.lags.iter().map(|(b, _)| b / r).collect();

        // Actuator stack.
        let na: usize = self.actuators.iter().map(Actuator::states).sum();
        let actuator_start = nx;
        let filter_start = nx + na;
        let ny = self.sensors.len();
        let nf = self.filter.as_ref().map_or(0, Lti::states);
        let total = filter_start + nf;
        let layout = StateLayout { n, controls: nc, lags: nl, actuator_start, filter_start, total };
        // [δ; δ̇; δ̈] = E_w X + E_c c (3nc rows).
        let mut e_w = Mat::<f64>::zeros(3 * nc, total);
        let mut e_c = Mat::<f64>::zeros(3 * nc, nc);
        let mut a = Mat::<f64>::zeros(total, total);
        let mut b = Mat::<f64>::zeros(total, nc);
        let mut off = actuator_start;
        for (ic, act) in self.actuators.iter().enumerate() {
            let s = act.states();
            for d in 0..3 {
                for j in 0..s {
                    e_w[(d * nc + ic, off + j)] = act.c_out[(d, j)];
                }
                e_c[(d * nc + ic, ic)] = act.d_out[d];
            }
            for i in 0..s {
                for j in 0..s {
                    a[(off + i, off + j)] = act.lti.a[(i, j)];
                }
                b[(off + i, ic)] = act.lti.b[(i, 0)];
            }
            off += s;
        }
        // q̈ rows: g_x on the first nx states plus g_delta (E_w X + E_c c).
        let gw = &g_delta * &e_w;
        let gc = &g_delta * &e_c;
        let qdd = Mat::from_fn(n, total, |i, j| gw[(i, j)] + if j < nx { g_x[(i, j)] } else { 0.0 });
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..total {
                a[(n + i, j)] = qdd[(i, j)];
            }
            for j in 0..nc {
                b[(n + i, j)] = gc[(i, j)];
            }
        }
        // Lag rows: ẋ_l = [q̇; δ̇] − rate_l x_l.
        for (l, rate) in lag_rates.iter().enumerate() {
            for i in 0..nu {
                let row = 2 * n + l * nu + i;
                a[(row, row)] -= rate;
                if i < n {
                    a[(row, n + i)] += 1.0;
                } else {
                    for j in 0..total {
                        a[(row, j)] += e_w[(nc + i - n, j)];
                    }
                    b[(row, i - n)] += e_c[(nc + i - n, i - n)];
                }
            }
        }
        // Raw sensors.
        let mut yr = Mat::<f64>::zeros(ny, total);
        let mut yd = Mat::<f64>::zeros(ny, nc);
        for (is, s) in self.sensors.iter().enumerate() {
            for (i, phi) in s.row.iter().enumerate() {
                match s.measured {
                    Measured::Displacement => yr[(is, i)] += phi,
                    Measured::Velocity => yr[(is, n + i)] += phi,
                    Measured::Acceleration => {
                        for j in 0..total {
                            yr[(is, j)] += phi * qdd[(i, j)];
                        }
                        for j in 0..nc {
                            yd[(is, j)] += phi * gc[(i, j)];
                        }
                    }
                }
            }
        }
        let (cy, dy) = match &self.filter {
            None => (yr, yd),
            Some(f) => {
                let fb_r = &f.b * &yr;
                let fb_d = &f.b * &yd;
                for i in 0..nf {
                    for j in 0..total {
                        a[(filter_start + i, j)] += fb_r[(i, j)];
                    }
                    for j in 0..nf {
                        a[(filter_start + i, filter_start + j)] += f.a[(i, j)];
                    }
                    for j in 0..nc {
                        b[(filter_start + i, j)] += fb_d[(i, j)];
                    }
                }
                let dr = &f.d * &yr;
                let cy = Mat::from_fn(ny, total, |i, j| {
                    dr[(i, j)] + if j >= filter_start { f.c[(i, j - filter_start)] } else { 0.0 }
                });
                (cy, &f.d * &yd)
            }
        };
        Ok(Plant { a, b, c: cy, d: dy, layout, g_x, g_delta, m_inv, lag_rates })
    }

    /// The closed-loop eigenvalues (continuous-time equivalents `ln(z)/T` for a digital law).
    pub fn eigenvalues(&self, fp: FlightPoint, controller: &Controller) -> Result<Vec<c64>, AseError> {
        self.check_controller(controller)?;
        let plant = self.plant(fp)?;
        closed_loop_eigenvalues(&plant, controller)
    }
}

/// `(I − D_c D_y)⁻¹`, or an error for an algebraic loop without a solution.
fn loop_inverse(dc: &RMat, dy: &RMat) -> Result<RMat, AseError> {
    let nc = dc.nrows();
    let w = Mat::from_fn(nc, nc, |i, j| f64::from(u8::from(i == j))) - dc * dy;
    let inv = w.partial_piv_lu().solve(Mat::<f64>::identity(nc, nc));
    if !all_finite(&inv) {
        return Err(AseError::Numerical("the algebraic loop I − D_c D_y through the controller is singular".into()));
    }
    Ok(inv)
}

/// The continuous closed-loop state matrix of a plant with an analog law, states [X_p; x_c].
pub fn closed_loop_analog(plant: &Plant, law: &Lti) -> Result<RMat, AseError> {
    let (np, ncs) = (plant.a.nrows(), law.states());
    let li = loop_inverse(&law.d, &plant.d)?;
    // c = Kx X_p + Kc x_c.
    let kx = &li * &(&law.d * &plant.c);
    let kc = &li * &law.c;
    let a_pp = &plant.a + &plant.b * &kx;
    let a_pc = &plant.b * &kc;
    let y_x = &plant.c + &plant.d * &kx;
    let y_c = &plant.d * &kc;
    let a_cp = &law.b * &y_x;
    let a_cc = &law.a + &law.b * &y_c;
    Ok(Mat::from_fn(np + ncs, np + ncs, |i, j| match (i < np, j < np) {
        (true, true) => a_pp[(i, j)],
        (true, false) => a_pc[(i, j - np)],
        (false, true) => a_cp[(i - np, j)],
        (false, false) => a_cc[(i - np, j - np)],
    }))
}

/// `e^{At}` and `∫₀ᵗ e^{Aσ} dσ B` by the exponential of `[[A, B], [0, 0]] t`.
pub(crate) fn zoh(a: &RMat, b: &RMat, t: f64) -> (RMat, RMat) {
    let (n, m) = (a.nrows(), b.ncols());
    let big = nalgebra::DMatrix::from_fn(n + m, n + m, |i, j| {
        if i < n { t * if j < n { a[(i, j)] } else { b[(i, j - n)] } } else { 0.0 }
    });
    let e = big.exp();
    (Mat::from_fn(n, n, |i, j| e[(i, j)]), Mat::from_fn(n, m, |i, j| e[(i, n + j)]))
}

/// The discrete closed-loop transition matrix of a plant with a digital law (one sample).
pub fn closed_loop_digital(plant: &Plant, law: &Lti, period: f64, delay: f64) -> Result<RMat, AseError> {
    let (np, nc, ncs) = (plant.a.nrows(), plant.b.ncols(), law.states());
    // Input c_{k−1} over [0, τ), c_k over [τ, T).
    let (phi_a, g_a) = zoh(&plant.a, &plant.b, delay);
    let (phi_b, g_b) = zoh(&plant.a, &plant.b, period - delay);
    let phi = &phi_b * &phi_a;
    let gamma1 = &phi_b * &g_a;
    let gamma0 = g_b;
    if delay == 0.0 {
        let li = loop_inverse(&law.d, &plant.d)?;
        let kx = &li * &(&law.d * &plant.c);
        let kc = &li * &law.c;
        let a_pp = &phi + &gamma0 * &kx;
        let a_pc = &gamma0 * &kc;
        let y_x = &plant.c + &plant.d * &kx;
        let y_c = &plant.d * &kc;
        let a_cp = &law.b * &y_x;
        let a_cc = &law.a + &law.b * &y_c;
        return Ok(Mat::from_fn(np + ncs, np + ncs, |i, j| match (i < np, j < np) {
            (true, true) => a_pp[(i, j)],
            (true, false) => a_pc[(i, j - np)],
            (false, true) => a_cp[(i - np, j)],
            (false, false) => a_cc[(i - np, j - np)],
        }));
    }
    // Z = [x; c_prev; x_c]: y = C x + D c_prev; c = C_c x_c + D_c y.
    let dim = np + nc + ncs;
    let mut z = Mat::<f64>::zeros(dim, dim);
    // c_k rows as a function of Z.
    let (dc, dd) = (&law.d * &plant.c, &law.d * &plant.d);
    let ck = Mat::from_fn(nc, dim, |i, j| {
        if j < np {
            dc[(i, j)]
        } else if j < np + nc {
            dd[(i, j - np)]
        } else {
            law.c[(i, j - np - nc)]
        }
    });
    let g0c = &gamma0 * &ck;
    for i in 0..np {
        for j in 0..dim {
            z[(i, j)] = g0c[(i, j)]
                + if j < np {
                    phi[(i, j)]
                } else if j < np + nc {
                    gamma1[(i, j - np)]
                } else {
                    0.0
                };
        }
    }
    for i in 0..nc {
        for j in 0..dim {
            z[(np + i, j)] = ck[(i, j)];
        }
    }
    let bcy = &law.b * &plant.c;
    let bdy = &law.b * &plant.d;
    for i in 0..ncs {
        for j in 0..dim {
            z[(np + nc + i, j)] = if j < np {
                bcy[(i, j)]
            } else if j < np + nc {
                bdy[(i, j - np)]
            } else {
                law.a[(i, j - np - nc)]
            };
        }
    }
    Ok(z)
}

/// Closed-loop eigenvalues of a plant with a controller.
pub fn closed_loop_eigenvalues(plant: &Plant, controller: &Controller) -> Result<Vec<c64>, AseError> {
    let eig = |a: &RMat| -> Result<Vec<c64>, AseError> {
        if a.nrows() == 0 {
            return Ok(Vec::new());
        }
        let ev = a.eigenvalues().map_err(|e| AseError::Numerical(format!("eigenvalues failed: {e:?}")))?;
        if ev.iter().any(|l| !l.re.is_finite() || !l.im.is_finite()) {
            return Err(AseError::Numerical("non-finite closed-loop eigenvalue".into()));
        }
        Ok(ev)
    };
    match controller {
        Controller::Open => eig(&plant.a),
        Controller::Analog(law) => eig(&closed_loop_analog(plant, law)?),
        Controller::Digital { law, period, delay } => {
            let z = eig(&closed_loop_digital(plant, law, *period, *delay)?)?;
            // s = ln(z)/T; z = 0 (pure delays) carries no dynamics.
            Ok(z.iter().filter(|z| z.norm() > 1e-300).map(|z| c64::new(z.norm().ln(), z.arg()) / *period).collect())
        }
    }
}

#[cfg(test)]
mod tests;
