//! Reading a case file: TOML → raw sections → validated, typed [`Case`].

use super::matrix::{read_matrix_file, to_matrix};
use super::schema::*;
use super::{AeroModel, Case, CaseError, FeStructure, FlutterCase, LoadFailure, Loaded, ModesCase, SCHEMA_VERSION};
use collar_aero::{
    Division, GafTable, Interpolation, Lattice, Rational, SectionDerivatives, Surface, Symmetries, Symmetry,
    TabulatedAero, Theodorsen,
};
use collar_analysis::flutter::{FlutterOptions, Method, Sweep};
use collar_core::aero::RationalGaf;
use collar_core::flight::isa;
use collar_core::linalg::RMat;
use collar_structure::{GeneralizedModel, StructureError, TypicalSection};
use faer::Mat;
use serde::Deserialize;
use serde::de::IntoDeserializer;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

const SECTIONS: [&str; 3] = ["structure", "aero", "analysis"];
const STRUCTURE_KINDS: [&str; 4] = ["matrices", "typical-section", "finite-element", "modal"];
const AERO_KINDS: [&str; 6] =
    ["quasi-steady-derivatives", "quasi-steady-matrices", "rational", "theodorsen", "tabulated", "doublet-lattice"];
const ANALYSIS_KINDS: [&str; 6] = ["flutter", "modes", "static-aeroelastic", "trim", "gust", "aeroservoelastic"];

mod ase;
mod gust;
mod splines;
mod static_aeroelastic;
mod trim;

/// Collected problems, with the parsed document for span look-ups.
struct Diagnostics<'a> {
    doc: &'a Spanned<DeTable<'a>>,
    errors: Vec<CaseError>,
}

impl Diagnostics<'_> {
    /// Report a problem at a dotted key (the span is looked up in the document).
    fn at(&mut self, key: &str, message: impl Into<String>) {
        let span = span_of(self.doc, key);
        self.errors.push(CaseError { key: key.into(), span, message: message.into() });
    }
}

/// Span of the value at a dotted key path (or of the deepest table on the path that exists).
fn span_of(doc: &Spanned<DeTable<'_>>, key: &str) -> Option<Range<usize>> {
    let mut table = doc.get_ref();
    let mut span = None;
    for part in key.split('.').filter(|p| !p.is_empty()) {
        let (_, v) = table.iter().find(|(k, _)| k.get_ref().as_ref() == part)?;
        span = Some(v.span());
        match v.get_ref() {
            DeValue::Table(t) => table = t,
            _ => break,
        }
    }
    span
}

/// Load and validate a case file.
pub fn load(path: &Path) -> Result<Loaded, LoadFailure> {
    let source = std::fs::read_to_string(path).map_err(|e| LoadFailure::Io(path.to_path_buf(), e))?;
    let invalid = |errors| LoadFailure::Invalid { path: path.to_path_buf(), source: source.clone(), errors };
    let doc = match DeTable::parse(&source) {
        Ok(d) => d,
        Err(e) => {
            return Err(invalid(vec![CaseError {
                key: String::new(),
                span: e.span(),
                message: format!("malformed TOML: {}", e.message().trim()),
            }]));
        }
    };
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut d = Diagnostics { doc: &doc, errors: Vec::new() };
    let case = build(&doc, &base, path, &mut d);
    match case {
        Some(c) if d.errors.is_empty() => Ok(c),
        _ => {
            let mut errors = d.errors;
            errors.sort_by_key(|e| e.span.as_ref().map_or(usize::MAX, |s| s.start));
            Err(invalid(errors))
        }
    }
}

fn from_toml_error(section: &str, e: toml::de::Error) -> CaseError {
    CaseError { key: section.into(), span: e.span(), message: e.message().trim().to_string() }
}

/// Deserialize one section as `T`, recording errors.
fn section<'a, T: Deserialize<'a>>(d: &mut Diagnostics<'_>, name: &str, value: &Spanned<DeValue<'a>>) -> Option<T> {
    match T::deserialize(value.clone().into_deserializer()) {
        Ok(t) => Some(t),
        Err(e) => {
            d.errors.push(from_toml_error(name, e));
            None
        }
    }
}

/// The `kind` of a section, checked against the allowed kinds.
fn kind_of(
    d: &mut Diagnostics<'_>,
    name: &str,
    value: &Spanned<DeValue<'_>>,
    kinds: &[&'static str],
) -> Option<&'static str> {
    let DeValue::Table(t) = value.get_ref() else {
        d.at(name, format!("`{name}` must be a table ([{name}])"));
        return None;
    };
    let Some((_, k)) = t.iter().find(|(k, _)| k.get_ref().as_ref() == "kind") else {
        d.errors.push(CaseError {
            key: name.into(),
            span: Some(value.span()),
            message: format!("[{name}] needs a `kind`: one of {}", quoted(kinds)),
        });
        return None;
    };
    match k.get_ref() {
        DeValue::String(s) if kinds.contains(&s.as_ref()) => kinds.iter().copied().find(|x| *x == s.as_ref()),
        other => {
            let found = match other {
                DeValue::String(s) => format!("\"{s}\""),
                _ => "a non-string value".into(),
            };
            d.errors.push(CaseError {
                key: format!("{name}.kind"),
                span: Some(k.span()),
                message: format!("unknown {name} kind {found}: expected one of {}", quoted(kinds)),
            });
            None
        }
    }
}

fn quoted(kinds: &[&str]) -> String {
    kinds.iter().map(|k| format!("\"{k}\"")).collect::<Vec<_>>().join(", ")
}

fn build(doc: &Spanned<DeTable<'_>>, base: &Path, path: &Path, d: &mut Diagnostics<'_>) -> Option<Loaded> {
    // Top level: plain keys go to RawTop, tables are the sections.
    let mut top = DeTable::new();
    let mut sections: [Option<&Spanned<DeValue<'_>>>; 3] = [None, None, None];
    for (k, v) in doc.get_ref().iter() {
        match SECTIONS.iter().position(|s| *s == k.get_ref().as_ref()) {
            Some(i) => sections[i] = Some(v),
            None => {
                top.insert(k.clone(), v.clone());
            }
        }
    }
    let raw_top: Option<RawTop> = match RawTop::deserialize(Spanned::new(doc.span(), top).into_deserializer()) {
        Ok(t) => Some(t),
        Err(e) => {
            let mut err = from_toml_error("", e);
            if err.message.contains("unknown field") {
                err.message.push_str(&format!("; the sections are {}", SECTIONS.map(|s| format!("[{s}]")).join(", ")));
            }
            d.errors.push(err);
            None
        }
    };
    if let Some(t) = &raw_top
        && t.schema_version != SCHEMA_VERSION
    {
        d.at(
            "schema_version",
            format!("schema_version {} is not supported: expected {SCHEMA_VERSION}", t.schema_version),
        );
    }
    let analysis_kind = sections[2].and_then(|v| kind_of(d, "analysis", v, &ANALYSIS_KINDS));
    if analysis_kind == Some("modes") {
        return build_modes(d, base, path, raw_top?, sections);
    }
    if analysis_kind == Some("trim") {
        return trim::build_trim(d, base, path, raw_top?, sections);
    }
    if analysis_kind == Some("aeroservoelastic") {
        return ase::build_ase(d, base, path, raw_top?, sections);
    }
    if analysis_kind == Some("gust") {
        return gust::build_gust(d, base, path, raw_top?, sections);
    }
    if analysis_kind == Some("static-aeroelastic") {
        return static_aeroelastic::build_static(d, base, path, raw_top?, sections);
    }
    for (i, s) in SECTIONS.iter().enumerate() {
        if sections[i].is_none() {
            d.errors.push(CaseError {
                key: (*s).into(),
                span: None,
                message: format!("the case has no [{s}] section"),
            });
        }
    }
    let [structure, aero, analysis] = sections;
    // Parse every section before validating, so that all syntax-level errors are reported.
    let structure = structure.and_then(|v| {
        let kind = kind_of(d, "structure", v, &STRUCTURE_KINDS)?;
        Some(match kind {
            "matrices" => RawStructure::Matrices(section(d, "structure", v)?),
            "finite-element" => RawStructure::FiniteElement(section(d, "structure", v)?),
            "modal" => RawStructure::Modal(section(d, "structure", v)?),
            _ => RawStructure::TypicalSection(section(d, "structure", v)?),
        })
    });
    let aero = aero.and_then(|v| {
        let kind = kind_of(d, "aero", v, &AERO_KINDS)?;
        Some(match kind {
            "quasi-steady-derivatives" => RawAero::Derivatives(section(d, "aero", v)?),
            "quasi-steady-matrices" => RawAero::QsMatrices(section(d, "aero", v)?),
            "rational" => RawAero::Rational(section(d, "aero", v)?),
            "theodorsen" => RawAero::Theodorsen(section(d, "aero", v)?),
            "doublet-lattice" => RawAero::DoubletLattice(section(d, "aero", v)?),
            _ => RawAero::Tabulated(section(d, "aero", v)?),
        })
    });
    let analysis: Option<RawFlutter> = analysis.and_then(|v| {
        analysis_kind?;
        section(d, "analysis", v)
    });
    let (raw_top, structure, aero, analysis) = (raw_top?, structure?, aero?, analysis?);

    // Semantic validation: each part reports what it finds and goes on where it can.
    let sweep = validate_sweep(d, &analysis.sweep);
    let structure = validate_structure(d, base, &structure, sweep.as_ref());
    let aero = validate_aero(d, base, &aero, &structure, analysis.mach);
    let flutter = validate_flutter(d, &analysis, sweep, aero.as_ref());
    let (structure, aero, analysis) = (structure?.0, aero?, flutter?);
    if structure.size() != aero.as_dyn().size() {
        d.at(
            "aero",
            format!(
                "the aerodynamic model has {} generalized coordinates but the structure has {}",
                aero.as_dyn().size(),
                structure.size()
            ),
        );
        return None;
    }
    Some(Loaded::Flutter(Box::new(Case { path: path.to_path_buf(), title: raw_top.title, structure, aero, analysis })))
}

/// A modes analysis: a finite-element structure, no aerodynamics.
fn build_modes(
    d: &mut Diagnostics<'_>,
    base: &Path,
    path: &Path,
    top: RawTop,
    sections: [Option<&Spanned<DeValue<'_>>>; 3],
) -> Option<Loaded> {
    let [structure, aero, analysis] = sections;
    if let Some(v) = aero {
        d.errors.push(CaseError {
            key: "aero".into(),
            span: Some(v.span()),
            message: "a modes analysis takes no [aero] section".into(),
        });
    }
    let _: RawModes = analysis.and_then(|v| section(d, "analysis", v))?;
    let Some(v) = structure else {
        d.at("structure", "the case has no [structure] section");
        return None;
    };
    let kind = kind_of(d, "structure", v, &STRUCTURE_KINDS)?;
    if kind != "finite-element" {
        d.at("structure.kind", format!("a modes analysis needs a \"finite-element\" structure, not \"{kind}\""));
        return None;
    }
    let raw: RawFiniteElement = section(d, "structure", v)?;
    let fe = finite_element(d, base, &raw)?;
    if !d.errors.is_empty() {
        return None;
    }
    Some(Loaded::Modes(Box::new(ModesCase { path: path.to_path_buf(), title: top.title, structure: fe })))
}

/// Read a finite-element model and compute its modes.
fn finite_element(d: &mut Diagnostics<'_>, base: &Path, raw: &RawFiniteElement) -> Option<FeStructure> {
    if raw.modes == 0 {
        d.at("structure.modes", "expected at least one mode");
        return None;
    }
    let ratios = match (&raw.damping_ratios, &raw.structural_damping_g) {
        (Some(_), Some(_)) => {
            d.at("structure.structural_damping_g", "give `damping_ratios` or `structural_damping_g`, not both");
            return None;
        }
        (None, Some(g)) => Some(g.iter().map(|g| 0.5 * g).collect::<Vec<f64>>()),
        (z, None) => z.clone(),
    };
    let key =
        if raw.structural_damping_g.is_some() { "structure.structural_damping_g" } else { "structure.damping_ratios" };
    if let Some(z) = &ratios {
        if z.len() != raw.modes {
            d.at(key, format!("{} values for {} modes", z.len(), raw.modes));
            return None;
        }
        if z.iter().any(|v| !(v.is_finite() && *v >= 0.0 && *v < 1.0)) {
            d.at(key, "each damping ratio (or g/2) must be in [0, 1)");
            return None;
        }
    }
    if raw.reference_point_m.iter().any(|v| !v.is_finite()) {
        d.at("structure.reference_point_m", "must be finite");
        return None;
    }
    let file = base.join(&raw.model);
    let model = match collar_structure::fe::file::read(&file) {
        Ok(m) => m.model,
        Err(e) => {
            d.at("structure.model", e.to_string());
            return None;
        }
    };
    let mut opts = collar_structure::fe::eigen::ModeOptions::new(raw.modes);
    if let Some(f) = raw.shift_hz {
        if !(f.is_finite() && f >= 0.0) {
            d.at("structure.shift_hz", format!("expected a frequency ≥ 0 in Hz, got {f}"));
            return None;
        }
        opts.shift = Some(-(2.0 * std::f64::consts::PI * f).powi(2));
    }
    match model.modes(&opts, raw.reference_point_m) {
        Ok(solution) => {
            Some(FeStructure { model, solution, damping_ratios: ratios, reference_point: raw.reference_point_m })
        }
        Err(e) => {
            d.at("structure.model", format!("{}: {e}", file.display()));
            None
        }
    }
}

enum RawStructure {
    Matrices(RawMatrices),
    TypicalSection(RawTypicalSection),
    FiniteElement(RawFiniteElement),
    Modal(RawModal),
}

enum RawAero {
    Derivatives(RawDerivatives),
    QsMatrices(RawQsMatrices),
    Rational(RawRational),
    Theodorsen(RawTheodorsen),
    Tabulated(RawTabulated),
    DoubletLattice(RawDoubletLattice),
}

/// A matrix given inline (`key`) or as a file (`key_file`); `None` when neither is given.
fn matrix(
    d: &mut Diagnostics<'_>,
    base: &Path,
    section: &str,
    name: &str,
    inline: &Option<Vec<Vec<f64>>>,
    file: &Option<PathBuf>,
) -> Result<Option<RMat>, ()> {
    let key = format!("{section}.{name}");
    let rows = match (inline, file) {
        (Some(_), Some(_)) => {
            d.at(&key, format!("give either `{name}` or `{name}_file`, not both"));
            return Err(());
        }
        (None, None) => return Ok(None),
        (Some(r), None) => r.clone(),
        (None, Some(f)) => match read_matrix_file(&base.join(f)) {
            Ok(r) => r,
            Err(e) => {
                d.at(&format!("{key}_file"), e);
                return Err(());
            }
        },
    };
    let key = if file.is_some() { format!("{key}_file") } else { key };
    to_matrix(&rows).map(Some).map_err(|e| d.at(&key, format!("`{name}`: {e}")))
}

fn positive(d: &mut Diagnostics<'_>, key: &str, v: f64, what: &str) -> bool {
    if v.is_finite() && v > 0.0 {
        true
    } else {
        d.at(key, format!("{what} must be a finite number > 0, got {v}"));
        false
    }
}

/// The structure, and its typical-section parameters when it is one.
/// A validated structure: the generalized model, the typical section it came from, or the modal
/// model (with mode shapes at grids) it came from.
type Structure = (GeneralizedModel, Option<TypicalSection>, Option<collar_structure::fe::modal::ModalModel>);

fn validate_structure(
    d: &mut Diagnostics<'_>,
    base: &Path,
    raw: &RawStructure,
    sweep: Option<&Sweep>,
) -> Option<Structure> {
    match raw {
        RawStructure::Matrices(m) => {
            let mass = matrix(d, base, "structure", "mass", &m.mass, &m.mass_file);
            let stiffness = matrix(d, base, "structure", "stiffness", &m.stiffness, &m.stiffness_file);
            let damping = matrix(d, base, "structure", "damping", &m.damping, &m.damping_file);
            let file_key = |name: &str, file: &Option<PathBuf>| {
                if file.is_some() { format!("structure.{name}_file") } else { format!("structure.{name}") }
            };
            let (Ok(mass), Ok(stiffness), Ok(damping)) = (mass, stiffness, damping) else { return None };
            let Some(mass) = mass else {
                d.at("structure", "a `matrices` structure needs `mass` or `mass_file`");
                return None;
            };
            let Some(stiffness) = stiffness else {
                d.at("structure", "a `matrices` structure needs `stiffness` or `stiffness_file`");
                return None;
            };
            if damping.is_some() && m.damping_ratios.is_some() {
                d.at("structure.damping_ratios", "give either a damping matrix or `damping_ratios`, not both");
                return None;
            }
            let damping = damping.unwrap_or_else(|| Mat::zeros(mass.nrows(), mass.nrows()));
            let names = m.coordinates.clone().unwrap_or_default();
            let model = GeneralizedModel::new(names, mass, damping, stiffness);
            let model = match model {
                Ok(md) => md,
                Err(e) => {
                    let key = match &e {
                        StructureError::NotSquare { matrix, .. }
                        | StructureError::SizeMismatch { matrix, .. }
                        | StructureError::NonFinite { matrix, .. }
                        | StructureError::NotSymmetric { matrix, .. }
                        | StructureError::NotPositiveDefinite { matrix, .. }
                        | StructureError::NotPositiveSemiDefinite { matrix, .. } => match *matrix {
                            "mass" => file_key("mass", &m.mass_file),
                            "stiffness" => file_key("stiffness", &m.stiffness_file),
                            _ => file_key("damping", &m.damping_file),
                        },
                        StructureError::WrongLength { .. } => "structure.coordinates".into(),
                        _ => "structure".into(),
                    };
                    d.at(&key, e.to_string());
                    return None;
                }
            };
            let model = match &m.damping_ratios {
                Some(z) => match model.with_modal_damping(z) {
                    Ok(md) => md,
                    Err(e) => {
                        d.at("structure.damping_ratios", e.to_string());
                        return None;
                    }
                },
                None => model,
            };
            Some((model, None, None))
        }
        RawStructure::FiniteElement(raw) => {
            let fe = finite_element(d, base, raw)?;
            let modal = collar_structure::fe::modal::ModalModel::from_solution(
                &fe.model,
                &fe.solution,
                fe.damping_ratios.as_deref(),
            );
            match modal.to_generalized() {
                Ok(g) => Some((g, None, Some(modal))),
                Err(e) => {
                    d.at("structure.model", e.to_string());
                    None
                }
            }
        }
        RawStructure::Modal(raw) => {
            let file = base.join(&raw.file);
            let text = match std::fs::read_to_string(&file) {
                Ok(t) => t,
                Err(e) => {
                    d.at("structure.file", format!("cannot read {}: {e}", file.display()));
                    return None;
                }
            };
            let parsed: Result<collar_structure::fe::modal::ModalModel, _> = serde_json::from_str(&text);
            match parsed
                .map_err(|e| e.to_string())
                .and_then(|m| Ok((m.to_generalized().map_err(|e| e.to_string())?, m)))
            {
                Ok((g, m)) => Some((g, None, Some(m))),
                Err(e) => {
                    d.at("structure.file", format!("{}: {e}", file.display()));
                    None
                }
            }
        }
        RawStructure::TypicalSection(t) => {
            let mut ok = positive(d, "structure.semichord_m", t.semichord_m, "the semichord");
            let b = t.semichord_m;
            let mass = match (t.mass_kg_per_m, t.mass_ratio) {
                (Some(m), None) => Some(m),
                (None, Some(mu)) => {
                    let rho = t.mass_ratio_density_kg_m3.or(match sweep {
                        Some(Sweep::Velocity { density, .. }) => Some(*density),
                        _ => None,
                    });
                    match rho {
                        Some(rho) if rho.is_finite() && rho > 0.0 => Some(TypicalSection::mass_from_ratio(mu, rho, b)),
                        Some(rho) => {
                            d.at(
                                "structure.mass_ratio_density_kg_m3",
                                format!("density must be a finite number > 0, got {rho}"),
                            );
                            None
                        }
                        None => {
                            d.at(
                                "structure.mass_ratio",
                                "`mass_ratio` needs a density: give `mass_ratio_density_kg_m3` (a density sweep has no fixed density)",
                            );
                            None
                        }
                    }
                }
                (Some(_), Some(_)) => {
                    d.at("structure.mass_ratio", "give either `mass_kg_per_m` or `mass_ratio`, not both");
                    None
                }
                (None, None) => {
                    d.at("structure", "a typical section needs `mass_kg_per_m` or `mass_ratio`");
                    None
                }
            };
            let mass = mass.filter(|m| {
                let key = if t.mass_ratio.is_some() { "structure.mass_ratio" } else { "structure.mass_kg_per_m" };
                positive(d, key, *m, "the mass")
            });
            let x = match (t.static_unbalance, t.static_moment_kg_m_per_m, mass) {
                (Some(x), None, _) => Some(x),
                (None, Some(s), Some(m)) if ok => Some(s / (m * b)),
                (None, None, _) => {
                    d.at("structure", "a typical section needs `static_unbalance` or `static_moment_kg_m_per_m`");
                    None
                }
                (Some(_), Some(_), _) => {
                    d.at(
                        "structure.static_moment_kg_m_per_m",
                        "give either `static_unbalance` or `static_moment_kg_m_per_m`, not both",
                    );
                    None
                }
                _ => None,
            };
            let r = match (t.radius_of_gyration, t.pitch_inertia_kg_m2_per_m, mass) {
                (Some(r), None, _) => Some(r),
                (None, Some(i), Some(m)) if ok => Some((i / m).sqrt() / b),
                (None, None, _) => {
                    d.at("structure", "a typical section needs `radius_of_gyration` or `pitch_inertia_kg_m2_per_m`");
                    None
                }
                (Some(_), Some(_), _) => {
                    d.at(
                        "structure.pitch_inertia_kg_m2_per_m",
                        "give either `radius_of_gyration` or `pitch_inertia_kg_m2_per_m`, not both",
                    );
                    None
                }
                _ => None,
            };
            ok &= positive(d, "structure.plunge_frequency_rad_s", t.plunge_frequency_rad_s, "the plunge frequency");
            ok &= positive(d, "structure.pitch_frequency_rad_s", t.pitch_frequency_rad_s, "the pitch frequency");
            for (key, z) in
                [("plunge_damping_ratio", t.plunge_damping_ratio), ("pitch_damping_ratio", t.pitch_damping_ratio)]
            {
                if !(z.is_finite() && z >= 0.0) {
                    d.at(&format!("structure.{key}"), format!("a damping ratio must be finite and ≥ 0, got {z}"));
                    ok = false;
                }
            }
            let (Some(mass), Some(x), Some(r)) = (mass, x, r) else { return None };
            if !ok {
                return None;
            }
            let ts = TypicalSection {
                semichord: b,
                elastic_axis: t.elastic_axis,
                static_unbalance: x,
                radius_of_gyration: r,
                plunge_frequency: t.plunge_frequency_rad_s,
                pitch_frequency: t.pitch_frequency_rad_s,
                plunge_damping_ratio: t.plunge_damping_ratio,
                pitch_damping_ratio: t.pitch_damping_ratio,
                mass,
            };
            match ts.model() {
                Ok(m) => Some((m, Some(ts), None)),
                Err(e) => {
                    let key = match &e {
                        StructureError::InvalidParameter { name, .. } => format!("structure.{name}"),
                        _ => "structure".into(),
                    };
                    d.at(&key, e.to_string());
                    None
                }
            }
        }
    }
}

/// The section derivatives of a `quasi-steady-derivatives` section.
fn derivatives(r: &RawDerivatives) -> SectionDerivatives {
    SectionDerivatives {
        chord: r.chord_m,
        area: r.area_m2,
        pitch_lever: r.pitch_lever_m,
        cl_alpha: r.cl_alpha,
        cm_alpha: r.cm_alpha,
        cl_alpha_dot: r.cl_alpha_dot,
        cm_alpha_dot: r.cm_alpha_dot,
        cl_delta: r.cl_delta,
        cm_delta: r.cm_delta,
        cl_delta_dot: r.cl_delta_dot,
        cm_delta_dot: r.cm_delta_dot,
    }
}

fn validate_aero(
    d: &mut Diagnostics<'_>,
    base: &Path,
    raw: &RawAero,
    structure: &Option<Structure>,
    mach: Option<f64>,
) -> Option<AeroModel> {
    let n = structure.as_ref().map(|s| s.0.size());
    let two = |d: &mut Diagnostics<'_>, what: &str| {
        if let Some(n) = n
            && n != 2
        {
            d.at("aero.kind", format!("{what} needs a structure with two coordinates (plunge, pitch); it has {n}"));
            return false;
        }
        true
    };
    match raw {
        RawAero::Derivatives(r) => {
            let mut ok = two(d, "`quasi-steady-derivatives`");
            ok &= positive(d, "aero.chord_m", r.chord_m, "the chord");
            ok &= positive(d, "aero.area_m2", r.area_m2, "the area");
            if !ok {
                return None;
            }
            let sd = derivatives(r);
            sd.model().map(|q| AeroModel::Rational(q.aero)).map_err(|e| d.at("aero", e.to_string())).ok()
        }
        RawAero::QsMatrices(r) => {
            let ok = positive(d, "aero.reference_length_m", r.reference_length_m, "the reference length");
            let k = matrix(d, base, "aero", "stiffness", &r.stiffness, &r.stiffness_file);
            let c = matrix(d, base, "aero", "damping", &r.damping, &r.damping_file);
            let m = matrix(d, base, "aero", "mass", &r.mass, &r.mass_file);
            let (Ok(k), Ok(c), Ok(m)) = (k, c, m) else { return None };
            let size = [&k, &c, &m].iter().find_map(|x| x.as_ref().map(|x| x.nrows())).or(n);
            let Some(size) = size else {
                d.at("aero", "give at least one of `stiffness`, `damping`, `mass`");
                return None;
            };
            if !ok {
                return None;
            }
            let z = || Mat::zeros(size, size);
            let gaf =
                RationalGaf { a0: k.unwrap_or_else(z), a1: c.unwrap_or_else(z), a2: m.unwrap_or_else(z), lags: vec![] };
            Rational::new("quasi-steady", gaf, r.reference_length_m)
                .map(AeroModel::Rational)
                .map_err(|e| d.at("aero", e.to_string()))
                .ok()
        }
        RawAero::Rational(r) => {
            let ok = positive(d, "aero.reference_length_m", r.reference_length_m, "the reference length");
            let a0 = to_matrix(&r.a0).map_err(|e| d.at("aero.a0", e)).ok()?;
            let size = a0.nrows();
            let opt = |d: &mut Diagnostics<'_>, key: &str, m: &Option<Vec<Vec<f64>>>| match m {
                Some(rows) => to_matrix(rows).map_err(|e| d.at(key, e)).ok(),
                None => Some(Mat::zeros(size, size)),
            };
            let a1 = opt(d, "aero.a1", &r.a1)?;
            let a2 = opt(d, "aero.a2", &r.a2)?;
            let mut lags = Vec::new();
            for (i, l) in r.lags.iter().enumerate() {
                let m = to_matrix(&l.matrix).map_err(|e| d.at("aero.lags", format!("lag {}: {e}", i + 1))).ok()?;
                lags.push((l.pole, m));
            }
            if !ok {
                return None;
            }
            Rational::new("rational", RationalGaf { a0, a1, a2, lags }, r.reference_length_m)
                .map(AeroModel::Rational)
                .map_err(|e| d.at("aero", e.to_string()))
                .ok()
        }
        RawAero::Theodorsen(r) => {
            let ts = structure.as_ref().and_then(|s| s.1);
            let ok = two(d, "`theodorsen`");
            let b = r.semichord_m.or(ts.map(|t| t.semichord));
            let a = r.elastic_axis.or(ts.map(|t| t.elastic_axis));
            let (Some(b), Some(a)) = (b, a) else {
                if structure.is_some() {
                    d.at(
                        "aero",
                        "`theodorsen` needs `semichord_m` and `elastic_axis` unless the structure is a typical section",
                    );
                }
                return None;
            };
            if !ok {
                return None;
            }
            let mut good = positive(d, "aero.semichord_m", b, "the semichord");
            good &= positive(d, "aero.span_m", r.span_m, "the span");
            if !a.is_finite() {
                d.at("aero.elastic_axis", "the elastic axis position must be finite");
                good = false;
            }
            if !good {
                return None;
            }
            Theodorsen::new(b, a, r.span_m).map(AeroModel::Theodorsen).map_err(|e| d.at("aero", e.to_string())).ok()
        }
        RawAero::DoubletLattice(r) => {
            let shapes = structure.as_ref().and_then(|s| s.2.as_ref());
            if shapes.is_none() {
                two(d, "`doublet-lattice`");
            }
            let model = doublet_lattice(d, r, mach, shapes).map(|(t, l)| {
                AeroModel::DoubletLattice(TabulatedAero::new(t, Interpolation::CubicSpline), Box::new(l))
            })?;
            fit(d, model, &r.rational_approximation)
        }
        RawAero::Tabulated(r) => {
            let table = match GafTable::read(&base.join(&r.file)) {
                Ok(t) => t,
                Err(e) => {
                    d.at("aero.file", e.to_string());
                    return None;
                }
            };
            if let Some(m) = mach
                && (m - table.mach).abs() > 1e-6
            {
                d.at(
                    "analysis.mach",
                    format!(
                        "the analysis is at Mach {m} but the GAF file {} is tabulated at Mach {}",
                        r.file.display(),
                        table.mach
                    ),
                );
                return None;
            }
            let interpolation = match r.interpolation {
                RawInterpolation::CubicSpline => Interpolation::CubicSpline,
                RawInterpolation::Linear => Interpolation::Linear,
            };
            fit(d, AeroModel::Tabulated(TabulatedAero::new(table, interpolation)), &r.rational_approximation)
        }
    }
}

/// Replace a tabulated model by its rational fit (Roger or minimum state) when the case asks for one.
fn fit(d: &mut Diagnostics<'_>, model: AeroModel, rfa: &Option<RawRfa>) -> Option<AeroModel> {
    use collar_rom::minimum_state::{MinimumStateOptions, default_poles, minimum_state, minimum_state_optimized};
    let Some(r) = rfa else { return Some(model) };
    let table = match &model {
        AeroModel::Tabulated(t) | AeroModel::DoubletLattice(t, _) => t.table().clone(),
        _ => return Some(model),
    };
    let key = "aero.rational_approximation";
    let ks = &table.reduced_frequencies;
    let k_max = ks.iter().copied().fold(0.0, f64::max);
    let k_min = ks.iter().copied().fold(f64::INFINITY, f64::min);
    let mut ok = true;
    // The roots: positive lag roots β (Roger) or negative poles r (minimum state), distinct.
    let mut roots = |name: &str, values: &Option<Vec<f64>>, sign: f64, rule: &str| {
        let Some(v) = values else { return };
        let at = format!("{key}.{name}");
        if v.is_empty() {
            d.at(&at, format!("`{name}` must not be empty"));
            ok = false;
        }
        if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x * sign > 0.0)) {
            d.at(&at, format!("{name} must be {rule}; got {x}"));
            ok = false;
        }
        let mut sorted = v.clone();
        sorted.sort_by(f64::total_cmp);
        if let Some(w) = sorted.windows(2).find(|w| (w[1] - w[0]).abs() <= 1e-9 * w[0].abs().max(w[1].abs())) {
            d.at(&at, format!("{name} must be distinct: {} appears twice", w[0]));
            ok = false;
        }
    };
    roots("lags", &r.lags, 1.0, "> 0 (Roger's lag terms A_j p/(p + β_j) with β_j > 0)");
    roots("poles", &r.poles, -1.0, "< 0 (stable aerodynamic states, R = diag(r_l) with r_l < 0)");
    let minimum = r.method == RawRfaMethod::MinimumState;
    if minimum && r.lags.is_some() {
        d.at(&format!("{key}.lags"), "`lags` are Roger's; the minimum-state method takes `poles` (< 0) or `states`");
        ok = false;
    }
    if !minimum && (r.poles.is_some() || r.states.is_some()) {
        let k = if r.poles.is_some() { "poles" } else { "states" };
        d.at(
            &format!("{key}.{k}"),
            format!("`{k}` is for method = \"minimum-state\"; Roger's fit takes `lags` or `lag_count`"),
        );
        ok = false;
    }
    if let (Some(p), Some(m)) = (&r.poles, r.states)
        && p.len() != m
    {
        d.at(&format!("{key}.states"), format!("states = {m} but {} poles are given", p.len()));
        ok = false;
    }
    if r.states == Some(0) || (!minimum && r.lag_count == 0 && r.lags.is_none()) {
        let k = if minimum { "states" } else { "lag_count" };
        d.at(&format!("{key}.{k}"), format!("`{k}` must be at least 1"));
        ok = false;
    }
    if let Some(k_c) = r.exact_at_k
        && !(k_c.is_finite() && k_c > 0.0 && k_c >= k_min && k_c <= k_max)
    {
        d.at(
            &format!("{key}.exact_at_k"),
            format!("exact_at_k = {k_c} must be > 0 and within the tabulated reduced frequencies [{k_min}, {k_max}]"),
        );
        ok = false;
    }
    if !ok {
        return None;
    }
    let n = table.coordinates.len();
    let fitted = if minimum {
        let poles = r.poles.clone().unwrap_or_else(|| default_poles(k_max.max(1e-3), r.states.unwrap_or(4)));
        let mut options = MinimumStateOptions::with_poles(poles.clone());
        options.exact_at_zero = r.exact_at_zero;
        options.exact_at_k = r.exact_at_k;
        let f = if r.optimize_lags {
            minimum_state_optimized(&table, &poles, &options, 400)
        } else {
            minimum_state(&table, &options)
        };
        f.map(|f| (f.gaf.to_rational(), f.report, "minimum-state", f.gaf.poles.len()))
    } else {
        let lags = r.lags.clone().unwrap_or_else(|| collar_rom::rfa::default_lags(k_max.max(1e-3), r.lag_count));
        let mut options = collar_rom::rfa::RogerOptions::with_lags(lags.clone());
        options.exact_at_zero = r.exact_at_zero;
        options.exact_at_k = r.exact_at_k;
        let f = if r.optimize_lags {
            collar_rom::rfa::roger_optimized_with(&table, &lags, &options, 400)
        } else {
            collar_rom::rfa::roger(&table, &options)
        };
        f.map(|(g, rep)| {
            let m = g.lags.len();
            (g, rep, "roger", n * m)
        })
    };
    let (gaf, report, method, states) = match fitted {
        Ok(x) => x,
        Err(e) => {
            d.at(key, e.to_string());
            return None;
        }
    };
    let rational = Rational::new(format!("{method} fit"), gaf, table.reference_length)
        .map_err(|e| d.at(key, e.to_string()))
        .ok()?;
    Some(AeroModel::Fitted { rational, source: Box::new(model), report, method, states, exact_at_k: r.exact_at_k })
}

fn division(
    d: &mut Diagnostics<'_>,
    key: &str,
    count: Option<usize>,
    fractions: &Option<Vec<f64>>,
) -> Option<Division> {
    match (count, fractions) {
        (Some(n), None) => Some(Division::Uniform(n)),
        (None, Some(f)) => Some(Division::Fractions(f.clone())),
        _ => {
            d.at(key, format!("give exactly one of `{key}_boxes` and `{key}_fractions`").replace("aero.surfaces.", ""));
            None
        }
    }
}

/// Build the lattice and tabulate the GAF of its modes: the structure's (splined) or rigid plunge
/// (down) and pitch (nose up).
fn doublet_lattice(
    d: &mut Diagnostics<'_>,
    r: &RawDoubletLattice,
    analysis_mach: Option<f64>,
    shapes: Option<&collar_structure::fe::modal::ModalModel>,
) -> Option<(GafTable, Lattice)> {
    use collar_aero::lattice::gaf::generalized_forces;
    let ks = &r.reduced_frequencies;
    let good_ks = !ks.is_empty() && ks.iter().all(|k| k.is_finite() && *k >= 0.0) && ks.windows(2).all(|w| w[1] > w[0]);
    if !good_ks {
        d.at("aero.reduced_frequencies", "expected a non-empty, strictly increasing list of finite k ≥ 0");
    }
    if !r.controls.is_empty() {
        d.at("aero.controls", "control surfaces are used by trim analyses only");
    }
    let (lattice, modes, options, _) = lattice_and_modes(d, r, analysis_mach, shapes)?;
    if !good_ks || !r.controls.is_empty() {
        return None;
    }
    let table =
        generalized_forces(&lattice, &modes, r.mach, ks, options).map_err(|e| d.at("aero", e.to_string())).ok()?;
    Some((table, lattice))
}

/// The `[aero]` section of an analysis that needs a doublet lattice (`what` names the analysis in
/// the messages).
fn doublet_lattice_section(
    d: &mut Diagnostics<'_>,
    aero: Option<&Spanned<DeValue<'_>>>,
    what: &str,
) -> Option<RawDoubletLattice> {
    let Some(av) = aero else {
        d.at("aero", "the case has no [aero] section");
        return None;
    };
    let kind = kind_of(d, "aero", av, &AERO_KINDS)?;
    if kind != "doublet-lattice" {
        d.at("aero.kind", format!("{what} needs \"doublet-lattice\" aerodynamics, not \"{kind}\""));
        return None;
    }
    section(d, "aero", av)
}

/// The lattice of `[aero]`, the structure's modes on its boxes, and the GAF options.
fn lattice_and_modes(
    d: &mut Diagnostics<'_>,
    r: &RawDoubletLattice,
    analysis_mach: Option<f64>,
    shapes: Option<&collar_structure::fe::modal::ModalModel>,
) -> Option<(
    Lattice,
    collar_aero::lattice::gaf::BoxModes,
    collar_aero::lattice::gaf::GafOptions,
    Vec<super::TransferPart>,
)> {
    use collar_aero::lattice::dlm::KernelApproximation;
    use collar_aero::lattice::gaf::{BoxModes, GafOptions};
    let mut ok = positive(d, "aero.reference_chord_m", r.reference_chord_m, "the reference chord");
    if !(r.mach.is_finite() && (0.0..1.0).contains(&r.mach)) {
        d.at("aero.mach", format!("the doublet lattice needs 0 ≤ M < 1, got {}", r.mach));
        ok = false;
    }
    if let Some(m) = analysis_mach
        && (m - r.mach).abs() > 1e-6
    {
        d.at("analysis.mach", format!("the analysis is at Mach {m} but [aero] mach is {}", r.mach));
        ok = false;
    }
    if r.surfaces.is_empty() {
        d.at("aero", "a doublet lattice needs at least one [[aero.surfaces]]");
        ok = false;
    }
    let mut surfaces = Vec::new();
    for s in &r.surfaces {
        let c = division(d, "aero.surfaces.chordwise", s.chordwise_boxes, &s.chordwise_fractions);
        let sp = division(d, "aero.surfaces.spanwise", s.spanwise_boxes, &s.spanwise_fractions);
        if let (Some(chordwise), Some(spanwise)) = (c, sp) {
            surfaces.push(Surface {
                name: s.name.clone(),
                root_leading_edge: s.first_leading_edge_m,
                root_chord: s.first_chord_m,
                tip_leading_edge: s.second_leading_edge_m,
                tip_chord: s.second_chord_m,
                chordwise,
                spanwise,
            });
        } else {
            ok = false;
        }
    }
    if shapes.is_none() && (r.spline.is_some() || !r.splines.is_empty()) {
        d.at("aero.spline", "splines need a structure with mode shapes at grids (finite-element or modal)");
        ok = false;
    }
    if !ok {
        return None;
    }
    let lattice = Lattice::new(surfaces).map_err(|e| d.at("aero.surfaces", e.to_string())).ok()?;
    let (modes, transfer) = match shapes {
        Some(m) => splines::splined_modes_and_transfer(d, r, &lattice, m)?,
        None => {
            let Some(x) = r.pitch_axis_x_m else {
                d.at("aero.pitch_axis_x_m", "a rigid pitch–plunge structure needs the pitch axis `pitch_axis_x_m`");
                return None;
            };
            let pivot = glam::DVec3::new(x, 0.0, 0.0);
            // Structural coordinates: h positive down, θ nose up (a positive rotation about +y).
            let modes = BoxModes::from_displacement_field(&lattice, vec!["h".into(), "theta".into()], |j, p| match j {
                0 => -glam::DVec3::Z,
                _ => glam::DVec3::Y.cross(p - pivot),
            });
            (modes, Vec::new())
        }
    };
    let mut options = GafOptions::new(0.5 * r.reference_chord_m);
    options.approximation = match r.kernel {
        RawKernel::Quartic => KernelApproximation::Quartic,
        RawKernel::Parabolic => KernelApproximation::Parabolic,
    };
    let plane = |s: RawSymmetry| match s {
        RawSymmetry::None => Symmetry::None,
        RawSymmetry::Symmetric => Symmetry::Symmetric,
        RawSymmetry::Antisymmetric => Symmetry::Antisymmetric,
    };
    options.symmetry = Symmetries { xz: plane(r.symmetry), xy: plane(r.symmetry_xy) };
    Some((lattice, modes, options, transfer))
}

fn sweep_values(d: &mut Diagnostics<'_>, key: &str, v: &RawSweepValue) -> Option<Vec<f64>> {
    let values = match v {
        RawSweepValue::Value(x) => vec![*x],
        RawSweepValue::List(l) => l.clone(),
        RawSweepValue::Range { start, stop, points } => {
            if *points < 2 || !(start.is_finite() && stop.is_finite()) || stop <= start {
                d.at(key, format!("a range needs finite start < stop and points ≥ 2, got start = {start}, stop = {stop}, points = {points}"));
                return None;
            }
            (0..*points).map(|i| start + (stop - start) * i as f64 / (*points - 1) as f64).collect()
        }
    };
    if values.is_empty() {
        d.at(key, "the list is empty");
        return None;
    }
    if let Some(x) = values.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        d.at(key, format!("expected finite values > 0, got {x}"));
        return None;
    }
    if let Some(w) = values.windows(2).find(|w| w[1] <= w[0]) {
        d.at(key, format!("values must be strictly increasing ({} is followed by {})", w[0], w[1]));
        return None;
    }
    Some(values)
}

fn validate_sweep(d: &mut Diagnostics<'_>, s: &RawSweep) -> Option<Sweep> {
    let speed = sweep_values(d, "analysis.sweep.speed_m_s", &s.speed_m_s);
    let density = match (&s.density_kg_m3, s.altitude_m) {
        (Some(v), None) => sweep_values(d, "analysis.sweep.density_kg_m3", v),
        (None, Some(h)) => match isa(h) {
            Some(a) => Some(vec![a.density]),
            None => {
                d.at(
                    "analysis.sweep.altitude_m",
                    format!("altitude {h} m is outside the ISA's range −2000 … 32 000 m"),
                );
                None
            }
        },
        (Some(_), Some(_)) => {
            d.at("analysis.sweep.altitude_m", "give either `density_kg_m3` or `altitude_m`, not both");
            None
        }
        (None, None) => {
            d.at("analysis.sweep", "the sweep needs `density_kg_m3` or `altitude_m`");
            None
        }
    };
    let (speed, density) = (speed?, density?);
    match (speed.len() > 1, density.len() > 1) {
        (true, false) => Some(Sweep::Velocity { density: density[0], speeds: speed }),
        (false, true) => {
            if s.altitude_m.is_some() {
                d.at("analysis.sweep.altitude_m", "a density sweep cannot take `altitude_m`");
                return None;
            }
            Some(Sweep::Density { speed: speed[0], densities: density })
        }
        (true, true) => {
            d.at("analysis.sweep", "sweep either the speed or the density, not both");
            None
        }
        (false, false) => {
            d.at(
                "analysis.sweep",
                "nothing is swept: give a list or a { start, stop, points } range for `speed_m_s` or `density_kg_m3`",
            );
            None
        }
    }
}

fn validate_flutter(
    d: &mut Diagnostics<'_>,
    a: &RawFlutter,
    sweep: Option<Sweep>,
    aero: Option<&AeroModel>,
) -> Option<FlutterCase> {
    let rational = aero.map(|m| m.as_dyn().rational().is_some());
    let methods: Vec<Method> = match &a.methods {
        Some(list) => {
            if list.is_empty() {
                d.at("analysis.methods", "the list of methods is empty");
            }
            list.iter()
                .map(|m| match m {
                    RawMethod::RootTracking => Method::RootTracking,
                    RawMethod::Pk => Method::Pk,
                    RawMethod::StateSpace => Method::StateSpace,
                })
                .collect()
        }
        None => {
            let mut m = vec![Method::RootTracking, Method::Pk];
            if rational == Some(true) {
                m.push(Method::StateSpace);
            }
            m
        }
    };
    if methods.contains(&Method::StateSpace) && rational == Some(false) {
        d.at(
            "analysis.methods",
            format!(
                "\"state-space\" needs rational aerodynamics (quasi-steady or rational), not `{}`",
                aero.map_or("", |m| m.kind())
            ),
        );
    }
    let mut dedup = methods.clone();
    dedup.sort();
    dedup.dedup();
    if dedup.len() != methods.len() {
        d.at("analysis.methods", "a method is listed twice");
    }
    if let Some(m) = a.mach
        && !(m.is_finite() && m >= 0.0)
    {
        d.at("analysis.mach", format!("the Mach number must be finite and ≥ 0, got {m}"));
    }
    let s = &a.solver;
    if !(s.tolerance.is_finite() && s.tolerance > 0.0 && s.tolerance <= 1e-3) {
        d.at("analysis.solver.tolerance", format!("expected 0 < tolerance ≤ 1e-3, got {}", s.tolerance));
    }
    if s.max_newton_iterations == 0 {
        d.at("analysis.solver.max_newton_iterations", "expected at least 1");
    }
    if s.max_pk_iterations == 0 {
        d.at("analysis.solver.max_pk_iterations", "expected at least 1");
    }
    let mut options = FlutterOptions::default();
    options.tolerance = s.tolerance;
    options.max_newton_iterations = s.max_newton_iterations;
    options.max_pk_iterations = s.max_pk_iterations;
    options.refine_crossings = s.refine_crossings;
    Some(FlutterCase { methods, sweep: sweep?, options, mach: a.mach })
}
