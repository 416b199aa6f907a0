//! Case files: parsed in one place (raw schema → validation → typed case), so that no solver
//! ever sees TOML.
//!
//! Errors carry the dotted key they concern and, where the TOML has it, the byte span, so that
//! the CLI can show file, line and column. Each section is deserialized on its own and the
//! validation collects every problem it finds, so a case that is wrong in three places reports
//! all three.

pub mod docs;
mod load;
mod matrix;
pub mod schema;

pub use load::load;

use collar_aero::{Rational, TabulatedAero, Theodorsen};
use collar_analysis::flutter::{FlutterOptions, Method, Sweep};
use collar_core::aero::FrequencyDomainAero;
use collar_structure::GeneralizedModel;
use std::ops::Range;
use std::path::PathBuf;

/// The current case-file schema version.
pub const SCHEMA_VERSION: u32 = 1;

/// A validated case.
pub struct Case {
    /// The case file.
    pub path: PathBuf,
    /// Its title.
    pub title: String,
    /// The structural model.
    pub structure: GeneralizedModel,
    /// The aerodynamic model.
    pub aero: AeroModel,
    /// The analysis.
    pub analysis: FlutterCase,
}

/// What a case file asks for.
pub enum Loaded {
    /// A flutter analysis.
    Flutter(Box<Case>),
    /// A modal analysis of a finite-element structure.
    Modes(Box<ModesCase>),
    /// A static aeroelastic analysis of a restrained wing.
    Static(Box<StaticCase>),
    /// A trim of a free-flying aircraft.
    Trim(Box<TrimCase>),
    /// Discrete gusts and continuous turbulence.
    Gust(Box<GustCase>),
    /// An aeroservoelastic analysis: open and closed loops, margins, simulations.
    Ase(Box<AseCase>),
}

/// An aeroservoelastic analysis (see `[analysis] kind = "aeroservoelastic"`).
pub struct AseCase {
    /// The case file.
    pub path: PathBuf,
    /// Its title.
    pub title: String,
    /// The plant: structure, aerodynamics with the control column, actuator, sensors.
    pub model: collar_analysis::ase::AseModel,
    /// Mach number, if given.
    pub mach: Option<f64>,
    /// Density, kg/m³.
    pub density: f64,
    /// Sweep speeds, m/s (increasing).
    pub speeds: Vec<f64>,
    /// The control law.
    pub controller: AseLaw,
    /// Digital implementation: (sample time, delay) in s.
    pub digital: Option<(f64, f64)>,
    /// Speeds of the margins, as factors of the open-loop flutter speed.
    pub margin_factors: Vec<f64>,
    /// The simulations.
    pub simulations: Vec<AseSimulation>,
}

/// PI gains (D_P, D_I), commands × sensors.
pub type PiGains = (faer::Mat<f64>, faer::Mat<f64>);

/// The control law of an aeroservoelastic case.
pub enum AseLaw {
    /// A fixed analog law (PI gains or a transfer function); the PI gains when given as such.
    Fixed(Box<(collar_analysis::ase::Lti, Option<PiGains>)>),
    /// A PI law to design.
    Design(AseDesign),
}

/// The PI design settings (the targets come from the open-loop sweep at run time).
pub struct AseDesign {
    /// Stretch of the flutter branch's target.
    pub flutter_speed_factor: f64,
    /// Gain bounds.
    pub bounds: Vec<[f64; 2]>,
    /// Gain scales.
    pub gain_scale: Vec<f64>,
    /// Gain penalty.
    pub gain_penalty: f64,
    /// Required stable speed, m/s (None: the open-loop flutter speed).
    pub required_speed: Option<f64>,
    /// Genetic-algorithm options.
    pub genetic: collar_analysis::optimize::GeneticOptions,
}

/// Which loop a simulation runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AseLoop {
    /// No feedback.
    Open,
    /// The analog law.
    Analog,
    /// The digital law.
    Digital,
}

impl AseLoop {
    /// The case-file key.
    pub fn key(self) -> &'static str {
        match self {
            AseLoop::Open => "open",
            AseLoop::Analog => "analog",
            AseLoop::Digital => "digital",
        }
    }
}

/// One time simulation.
pub struct AseSimulation {
    /// Name (and file stem).
    pub name: String,
    /// Speed: (value, whether it is a factor of the open-loop flutter speed).
    pub speed: (f64, bool),
    /// Which loop.
    pub controller: AseLoop,
    /// Integration options.
    pub options: collar_analysis::ase::simulate::SimulationOptions,
}

/// A gust analysis (see `[analysis] kind = "gust"`).
pub struct GustCase {
    /// The case file.
    pub path: PathBuf,
    /// Its title.
    pub title: String,
    /// The finite-element model (grids, mass for the inertial loads).
    pub model: collar_structure::fe::FeModel,
    /// The modal model (mode shapes over all grids, basic axes).
    pub modal: collar_structure::fe::modal::ModalModel,
    /// The generalized structure.
    pub structure: GeneralizedModel,
    /// The lattice.
    pub lattice: collar_aero::Lattice,
    /// Modes on the boxes.
    pub modes: collar_aero::lattice::gaf::BoxModes,
    /// GAF options (reference length, kernel, symmetry).
    pub options: collar_aero::lattice::gaf::GafOptions,
    /// Splines, for the grid loads.
    pub transfer: Vec<TransferPart>,
    /// Mach number.
    pub mach: f64,
    /// Tabulated reduced frequencies (include 0).
    pub reduced_frequencies: Vec<f64>,
    /// Number of lag roots.
    pub lag_count: usize,
    /// True air speed, m/s.
    pub speed: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Gradient distances, m.
    pub gradients: Vec<f64>,
    /// Design gust velocity (m/s TAS) of each gradient.
    pub amplitudes: Vec<f64>,
    /// Time step, s.
    pub time_step: f64,
    /// Time after each gust, s.
    pub time_after: f64,
    /// Output grids (indices into the model's grids).
    pub grids: Vec<usize>,
    /// Monitoring stations.
    pub monitors: Vec<Monitor>,
    /// Turbulence: the spectrum and the frequency grid (rad/s).
    pub turbulence: Option<(collar_analysis::gust::VonKarman, Vec<f64>)>,
}

/// One spline's operator, for carrying box forces back to the grids (F_s = Iᵀ F_a).
pub struct TransferPart {
    /// Driving grids (indices into the modal model's grids).
    pub grids: Vec<usize>,
    /// The boxes it drives (lattice indices); the operator's aerodynamic points are their four
    /// sample points each, the load point first.
    pub boxes: Vec<usize>,
    /// The operator.
    pub operator: collar_interface::Operator,
}

impl TransferPart {
    /// Grid loads (per driving grid: force, and moment for rigid-offset splines; basic axes) of
    /// forces acting at the boxes' load points (one per box of this part, N).
    pub fn grid_loads(&self, box_forces: &[[f64; 3]]) -> Result<Vec<[f64; 6]>, collar_interface::InterfaceError> {
        let mut fa = vec![[0.0; 3]; 4 * self.boxes.len()];
        for (k, f) in box_forces.iter().enumerate() {
            fa[4 * k] = *f;
        }
        match self.operator.layout() {
            collar_interface::Layout::Rigid6 => self.operator.rigid6_loads(&fa),
            collar_interface::Layout::Scalar => {
                Ok(self.operator.forces(&fa)?.into_iter().map(|f| [f[0], f[1], f[2], 0.0, 0.0, 0.0]).collect())
            }
        }
    }
}

/// A monitoring station: loads on the positive side of a plane, moments about its point.
#[derive(Debug, Clone)]
pub struct Monitor {
    /// Name.
    pub name: String,
    /// Point of the plane and moment reference, m.
    pub point: [f64; 3],
    /// Unit normal, towards the summed side.
    pub normal: [f64; 3],
    /// The grids (indices) that may count, if restricted.
    pub grids: Option<Vec<usize>>,
}

/// A free-flying trim (see `[analysis] kind = "trim"`).
pub struct TrimCase {
    /// The case file.
    pub path: PathBuf,
    /// Its title.
    pub title: String,
    /// The finite-element model.
    pub model: collar_structure::fe::FeModel,
    /// Grid ids of the model (for outputs).
    pub grid_ids: Vec<u32>,
    /// Modal basis over all 6 × grids DOFs (basic axes): rigid modes, then elastic ones.
    pub basis: faer::Mat<f64>,
    /// Names of the rigid modes.
    pub rigid_names: Vec<&'static str>,
    /// Which rigid motion (0–5: x, y, z, θx, θy, θz) each rigid mode is.
    pub rigid_axes: Vec<usize>,
    /// The trim problem (M, K, variables, accelerations).
    pub problem: collar_analysis::trim::TrimProblem,
    /// Linear aerodynamics in the modal basis.
    pub aero: collar_analysis::trim::LinearAerodynamics,
    /// The lattice.
    pub lattice: collar_aero::Lattice,
    /// Δc_p per unit input (boxes × (elastic coordinates, then trim variables)).
    pub pressures: faer::Mat<f64>,
    /// Splines, for the grid loads.
    pub transfer: Vec<TransferPart>,
    /// Mach number.
    pub mach: f64,
    /// Solution kind: (direct, iterative).
    pub solve: (bool, bool),
    /// Iteration options.
    pub options: collar_analysis::trim::TrimOptions,
    /// Reference point, area, chord and span.
    pub reference: ([f64; 3], f64, f64, f64),
    /// Monitoring stations.
    pub monitors: Vec<Monitor>,
    /// Whether each trim variable applies (a symmetric half model has no β, roll or yaw rate).
    pub applicable: Vec<bool>,
}

/// A static aeroelastic analysis: `(K − q∞ Q₀) u = q∞ Q_α α` in modal coordinates.
pub struct StaticCase {
    /// The case file.
    pub path: PathBuf,
    /// Its title.
    pub title: String,
    /// The modal model (grids and mode shapes).
    pub modal: collar_structure::fe::modal::ModalModel,
    /// The finite-element model it came from, if any (for the deformed-shape VTK).
    pub fe_model: Option<collar_structure::fe::FeModel>,
    /// The generalized stiffness K (n × n).
    pub stiffness: faer::Mat<f64>,
    /// The lattice.
    pub lattice: collar_aero::Lattice,
    /// Mach number.
    pub mach: f64,
    /// Δc_p per unit modal coordinate (boxes × n) and, in the last column, per rad of incidence.
    pub pressures: faer::Mat<f64>,
    /// Normal displacement of each box's load point per unit modal coordinate (boxes × n).
    pub load_points: faer::Mat<f64>,
    /// Dynamic pressures, Pa.
    pub dynamic_pressures: Vec<f64>,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Relaxation factor of the iteration.
    pub relaxation: f64,
    /// Relative residual tolerance of the iteration.
    pub tolerance: f64,
    /// Maximum iterations.
    pub max_iterations: usize,
    /// Reference area of the lift coefficient, m².
    pub reference_area: f64,
}

/// A modal analysis.
pub struct ModesCase {
    /// The case file.
    pub path: PathBuf,
    /// Its title.
    pub title: String,
    /// The structure.
    pub structure: FeStructure,
}

/// A finite-element structure and its modes.
pub struct FeStructure {
    /// The model.
    pub model: collar_structure::fe::FeModel,
    /// Its modes.
    pub solution: collar_structure::fe::modal::ModalSolution,
    /// Modal damping ratios.
    pub damping_ratios: Option<Vec<f64>>,
    /// Reference point of the weight generator, m.
    pub reference_point: [f64; 3],
}

/// The aerodynamic models a case can hold.
pub enum AeroModel {
    /// Quasi-steady (from derivatives or matrices) or a rational function.
    Rational(Rational),
    /// Theodorsen's theory.
    Theodorsen(Theodorsen),
    /// Tabulated GAF.
    Tabulated(TabulatedAero),
    /// GAF tabulated from collar's doublet lattice, and the lattice.
    DoubletLattice(TabulatedAero, Box<collar_aero::Lattice>),
    /// A rational function fitted to a tabulated source (kept for its outputs).
    Fitted {
        /// The fit.
        rational: Rational,
        /// What it was fitted to.
        source: Box<AeroModel>,
        /// How well.
        report: collar_rom::rfa::FitReport,
        /// "roger" or "minimum-state".
        method: &'static str,
        /// Aerodynamic states of the fit's own realization (n per lag for Roger, one per pole
        /// for minimum state).
        states: usize,
        /// The reduced frequency the fit is also exact at, if any.
        exact_at_k: Option<f64>,
    },
}

impl AeroModel {
    /// The model behind the common trait.
    pub fn as_dyn(&self) -> &dyn FrequencyDomainAero {
        match self {
            AeroModel::Rational(a) => a,
            AeroModel::Theodorsen(a) => a,
            AeroModel::Tabulated(a) | AeroModel::DoubletLattice(a, _) => a,
            AeroModel::Fitted { rational, .. } => rational,
        }
    }
    /// The model a fit was made from, or the model itself.
    pub fn source(&self) -> &AeroModel {
        match self {
            AeroModel::Fitted { source, .. } => source,
            other => other,
        }
    }
    /// The case-file kind.
    pub fn kind(&self) -> &'static str {
        match self {
            AeroModel::Rational(_) => "rational",
            AeroModel::Theodorsen(_) => "theodorsen",
            AeroModel::Tabulated(_) => "tabulated",
            AeroModel::DoubletLattice(..) => "doublet-lattice",
            AeroModel::Fitted { source, .. } => source.kind(),
        }
    }
}

/// A flutter analysis.
pub struct FlutterCase {
    /// Methods to run, in this order.
    pub methods: Vec<Method>,
    /// The sweep.
    pub sweep: Sweep,
    /// Solver options.
    pub options: FlutterOptions,
    /// Mach number, if given.
    pub mach: Option<f64>,
}

/// One problem in a case file.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseError {
    /// Dotted key path (`structure.mass`), or empty for the whole file.
    pub key: String,
    /// Byte span in the case file, where known.
    pub span: Option<Range<usize>>,
    /// What is wrong and what was expected.
    pub message: String,
}

/// Why a case could not be loaded.
#[derive(Debug)]
pub enum LoadFailure {
    /// The case file could not be read.
    Io(PathBuf, std::io::Error),
    /// The case file has errors.
    Invalid {
        /// The case file.
        path: PathBuf,
        /// Its text.
        source: String,
        /// All problems found.
        errors: Vec<CaseError>,
    },
}
