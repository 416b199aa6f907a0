//! The finite-element model file, `collar-fem` version 1 (JSON, or TOML for small hand-written
//! models; documented in `docs/fem-format.md`). SI units throughout: m, kg, s, N, Pa, rad (material
//! angles in degrees where the key says `_deg`).
//!
//! Entities are referenced by user id; every reference is checked and an error names the entity,
//! its id and what it references. JSON syntax and type errors carry the line and column.

use super::plate::MaterialAxis;
use super::{
    BeamSection, Components, Element, FeModel, Grid, MassKind, Material, Orthotropic, RigidLink, Shell, ShellMaterial,
};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::Path;

/// Why a model file was rejected.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid JSON/TOML of this format.
    #[error("{path}: {message}")]
    Syntax {
        /// The file.
        path: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// An entity is inconsistent.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong, naming the entity.
        message: String,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    format: String,
    version: u32,
    #[serde(default)]
    title: String,
    grids: Vec<RawGrid>,
    #[serde(default)]
    materials: Vec<RawMaterial>,
    #[serde(default)]
    beam_sections: Vec<RawBeamSection>,
    #[serde(default)]
    shells: Vec<RawShell>,
    #[serde(default)]
    beams: Vec<RawBeam>,
    #[serde(default)]
    rods: Vec<RawRod>,
    #[serde(default)]
    springs: Vec<RawScalar>,
    #[serde(default)]
    dampers: Vec<RawScalar>,
    #[serde(default)]
    masses: Vec<RawMass>,
    #[serde(default)]
    quads: Vec<RawPlate>,
    #[serde(default)]
    trias: Vec<RawPlate>,
    #[serde(default)]
    hexas: Vec<RawHexa>,
    #[serde(default)]
    rigid_bodies: Vec<RawBody>,
    #[serde(default)]
    interpolations: Vec<RawInterpolation>,
    #[serde(default)]
    constraints: Vec<RawConstraint>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrid {
    id: u32,
    xyz: [f64; 3],
    frame: Option<[[f64; 3]; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "kebab-case")]
enum RawMaterial {
    Isotropic { id: u32, youngs_modulus: f64, shear_modulus: Option<f64>, poisson_ratio: Option<f64>, density: f64 },
    Orthotropic { id: u32, e1: f64, e2: f64, nu12: f64, g12: f64, g1z: f64, g2z: f64, density: f64 },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBeamSection {
    id: u32,
    material: u32,
    area: f64,
    iy: f64,
    iz: f64,
    torsion: f64,
    #[serde(default)]
    nonstructural_mass: f64,
    shear_factors: Option<(f64, f64)>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShell {
    id: u32,
    material: u32,
    thickness: f64,
    #[serde(default)]
    nonstructural_mass: f64,
    material_angle_deg: Option<f64>,
    material_direction: Option<[f64; 3]>,
    #[serde(default)]
    lumped_mass: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBeam {
    id: u32,
    grids: [u32; 2],
    section: u32,
    orientation: [f64; 3],
    #[serde(default)]
    offsets: [[f64; 3]; 2],
    #[serde(default)]
    lumped_mass: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRod {
    id: u32,
    grids: [u32; 2],
    material: u32,
    area: f64,
    #[serde(default)]
    torsion: f64,
    #[serde(default)]
    nonstructural_mass: f64,
    #[serde(default)]
    lumped_mass: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScalar {
    id: u32,
    /// [grid, component 1–6].
    a: [u32; 2],
    b: Option<[u32; 2]>,
    value: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMass {
    id: u32,
    grid: u32,
    mass: f64,
    #[serde(default)]
    offset: [f64; 3],
    #[serde(default)]
    inertia: [[f64; 3]; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlate {
    id: u32,
    grids: Vec<u32>,
    shell: u32,
    thickness: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHexa {
    id: u32,
    grids: [u32; 8],
    material: u32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    id: u32,
    independent: u32,
    dependent: Vec<u32>,
    #[serde(default = "all")]
    components: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInterpolation {
    id: u32,
    reference: u32,
    #[serde(default = "all")]
    components: String,
    independent: Vec<u32>,
    weights: Option<Vec<f64>>,
    #[serde(default = "translations")]
    independent_components: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConstraint {
    grids: Vec<u32>,
    components: String,
}

fn all() -> String {
    "123456".into()
}
fn translations() -> String {
    "123".into()
}

/// A model read from a file.
#[derive(Debug, Clone)]
pub struct ModelFile {
    /// The model.
    pub model: FeModel,
    /// Its title.
    pub title: String,
}

/// Read a `collar-fem` file (`.json`, or `.toml`).
pub fn read(path: &Path) -> Result<ModelFile, FileError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| FileError::Io { path: name.clone(), source })?;
    parse(&text, &name, path.extension().is_some_and(|e| e == "toml"))
}

/// Parse the text of a `collar-fem` file; `name` is used in messages.
pub fn parse(text: &str, name: &str, toml_syntax: bool) -> Result<ModelFile, FileError> {
    let raw: RawFile = if toml_syntax {
        toml::from_str(text).map_err(|e| FileError::Syntax { path: name.into(), message: e.to_string() })?
    } else {
        serde_json::from_str(text).map_err(|e| FileError::Syntax { path: name.into(), message: e.to_string() })?
    };
    let invalid = |message: String| FileError::Invalid { path: name.into(), message };
    if raw.format != "collar-fem" || raw.version != 1 {
        return Err(invalid(format!(
            "format \"{}\" version {} is not supported: expected format \"collar-fem\", version 1",
            raw.format, raw.version
        )));
    }
    build(raw).map_err(invalid)
}

fn index<'a, T>(what: &str, items: impl Iterator<Item = (u32, &'a T)>) -> Result<HashMap<u32, &'a T>, String>
where
    T: 'a,
{
    let mut map = HashMap::new();
    for (id, item) in items {
        if map.insert(id, item).is_some() {
            return Err(format!("{what} id {id} is defined twice"));
        }
    }
    Ok(map)
}

fn components(s: &str, owner: &str) -> Result<Components, String> {
    Components::parse(s).map_err(|e| format!("{owner}: components: {e}"))
}

fn build(raw: RawFile) -> Result<ModelFile, String> {
    let mut grid_index = HashMap::new();
    let mut grids = Vec::with_capacity(raw.grids.len());
    for (i, g) in raw.grids.iter().enumerate() {
        if grid_index.insert(g.id, i).is_some() {
            return Err(format!("grid id {} is defined twice", g.id));
        }
        if g.xyz.iter().any(|v| !v.is_finite()) {
            return Err(format!("grid {}: position {:?} is not finite", g.id, g.xyz));
        }
        if let Some(f) = g.frame {
            let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            let ok = (0..3).all(|i| (0..3).all(|j| (dot(f[i], f[j]) - f64::from(u8::from(i == j))).abs() < 1e-9));
            if !ok {
                return Err(format!("grid {}: frame rows must be orthonormal", g.id));
            }
        }
        grids.push(Grid { id: g.id, position: g.xyz, frame: g.frame });
    }
    let grid = |id: u32, owner: &str| {
        grid_index.get(&id).copied().ok_or_else(|| format!("{owner} references grid {id}, which does not exist"))
    };
    let mut materials: HashMap<u32, ShellMaterial> = HashMap::new();
    for m in &raw.materials {
        let (id, value) = match *m {
            RawMaterial::Isotropic { id, youngs_modulus, shear_modulus, poisson_ratio, density } => {
                let g = match (shear_modulus, poisson_ratio) {
                    (Some(g), None) => g,
                    (None, Some(nu)) => youngs_modulus / (2.0 * (1.0 + nu)),
                    _ => return Err(format!("material {id}: give exactly one of shear_modulus and poisson_ratio")),
                };
                (id, ShellMaterial::Isotropic(Material { youngs_modulus, shear_modulus: g, density }))
            }
            RawMaterial::Orthotropic { id, e1, e2, nu12, g12, g1z, g2z, density } => {
                (id, ShellMaterial::Orthotropic(Orthotropic { e1, e2, nu12, g12, g1z, g2z, density }))
            }
        };
        if materials.insert(id, value).is_some() {
            return Err(format!("material id {id} is defined twice"));
        }
    }
    let isotropic = |id: u32, owner: &str| match materials.get(&id) {
        Some(ShellMaterial::Isotropic(m)) => Ok(*m),
        Some(_) => Err(format!("{owner} needs an isotropic material, but material {id} is orthotropic")),
        None => Err(format!("{owner} references material {id}, which does not exist")),
    };
    let sections = index("beam section", raw.beam_sections.iter().map(|s| (s.id, s)))?;
    let shells = index("shell", raw.shells.iter().map(|s| (s.id, s)))?;
    let mass_kind = |lumped: bool| if lumped { MassKind::Lumped } else { MassKind::Consistent };
    let mut elements = Vec::new();
    let mut ids: HashMap<u32, &str> = HashMap::new();
    let mut claim = |id: u32, kind: &'static str| match ids.insert(id, kind) {
        Some(other) => Err(format!("element id {id} is used by a {other} and a {kind}")),
        None => Ok(()),
    };
    for b in &raw.beams {
        let owner = format!("beam {}", b.id);
        claim(b.id, "beam")?;
        let s = sections
            .get(&b.section)
            .ok_or_else(|| format!("{owner} references beam section {}, which does not exist", b.section))?;
        elements.push(Element::Beam {
            id: b.id,
            grids: [grid(b.grids[0], &owner)?, grid(b.grids[1], &owner)?],
            material: isotropic(s.material, &format!("beam section {}", s.id))?,
            section: BeamSection {
                area: s.area,
                iy: s.iy,
                iz: s.iz,
                torsion: s.torsion,
                nonstructural_mass: s.nonstructural_mass,
                shear_factors: s.shear_factors,
            },
            orientation: b.orientation,
            offsets: b.offsets,
            mass: mass_kind(b.lumped_mass),
        });
    }
    for r in &raw.rods {
        let owner = format!("rod {}", r.id);
        claim(r.id, "rod")?;
        elements.push(Element::Rod {
            id: r.id,
            grids: [grid(r.grids[0], &owner)?, grid(r.grids[1], &owner)?],
            material: isotropic(r.material, &owner)?,
            area: r.area,
            torsion: r.torsion,
            nonstructural_mass: r.nonstructural_mass,
            mass: mass_kind(r.lumped_mass),
        });
    }
    for (list, kind) in [(&raw.springs, "spring"), (&raw.dampers, "damper")] {
        for s in list {
            let owner = format!("{kind} {}", s.id);
            claim(s.id, kind)?;
            let dof = |d: [u32; 2]| -> Result<(usize, usize), String> {
                if !(1..=6).contains(&d[1]) {
                    return Err(format!("{owner}: component {} is not 1–6", d[1]));
                }
                Ok((grid(d[0], &owner)?, d[1] as usize - 1))
            };
            let (a, b) = (dof(s.a)?, s.b.map(dof).transpose()?);
            elements.push(if kind == "spring" {
                Element::Spring { id: s.id, a, b, stiffness: s.value }
            } else {
                Element::Damper { id: s.id, a, b, damping: s.value }
            });
        }
    }
    for m in &raw.masses {
        let owner = format!("mass {}", m.id);
        claim(m.id, "mass")?;
        elements.push(Element::Mass {
            id: m.id,
            grid: grid(m.grid, &owner)?,
            mass: m.mass,
            offset: m.offset,
            inertia: m.inertia,
        });
    }
    for (list, kind, n) in [(&raw.quads, "quad", 4), (&raw.trias, "tria", 3)] {
        for p in list {
            let owner = format!("{kind} {}", p.id);
            claim(p.id, kind)?;
            if p.grids.len() != n {
                return Err(format!("{owner} has {} grids; a {kind} has {n}", p.grids.len()));
            }
            let s = shells
                .get(&p.shell)
                .ok_or_else(|| format!("{owner} references shell {}, which does not exist", p.shell))?;
            let material = *materials
                .get(&s.material)
                .ok_or_else(|| format!("shell {} references material {}, which does not exist", s.id, s.material))?;
            let axis = match (s.material_angle_deg, s.material_direction) {
                (Some(a), None) => MaterialAxis::Angle(a.to_radians()),
                (None, Some(d)) => MaterialAxis::Direction(d),
                (None, None) => MaterialAxis::Angle(0.0),
                (Some(_), Some(_)) => {
                    return Err(format!("shell {}: give material_angle_deg or material_direction, not both", s.id));
                }
            };
            let shell = Shell {
                material,
                thickness: p.thickness.unwrap_or(s.thickness),
                nonstructural_mass: s.nonstructural_mass,
                axis,
                mass: mass_kind(s.lumped_mass),
            };
            let g: Vec<usize> = p.grids.iter().map(|&id| grid(id, &owner)).collect::<Result<_, _>>()?;
            elements.push(if n == 4 {
                Element::Quad { id: p.id, grids: [g[0], g[1], g[2], g[3]], shell }
            } else {
                Element::Tria { id: p.id, grids: [g[0], g[1], g[2]], shell }
            });
        }
    }
    for h in &raw.hexas {
        let owner = format!("hexa {}", h.id);
        claim(h.id, "hexa")?;
        let g: Vec<usize> = h.grids.iter().map(|&id| grid(id, &owner)).collect::<Result<_, _>>()?;
        elements.push(Element::Hexa {
            id: h.id,
            grids: std::array::from_fn(|i| g[i]),
            material: isotropic(h.material, &owner)?,
        });
    }
    let mut links = Vec::new();
    for b in &raw.rigid_bodies {
        let owner = format!("rigid body {}", b.id);
        links.push(RigidLink::Body {
            id: b.id,
            independent: grid(b.independent, &owner)?,
            dependent: b.dependent.iter().map(|&g| grid(g, &owner)).collect::<Result<_, _>>()?,
            components: components(&b.components, &owner)?,
        });
    }
    for r in &raw.interpolations {
        let owner = format!("interpolation {}", r.id);
        let weights = r.weights.clone().unwrap_or_else(|| vec![1.0; r.independent.len()]);
        if weights.len() != r.independent.len() {
            return Err(format!("{owner}: {} weights for {} independent grids", weights.len(), r.independent.len()));
        }
        let ic = components(&r.independent_components, &owner)?;
        links.push(RigidLink::Interpolation {
            id: r.id,
            reference: grid(r.reference, &owner)?,
            components: components(&r.components, &owner)?,
            independent: r
                .independent
                .iter()
                .zip(&weights)
                .map(|(&g, &w)| Ok((grid(g, &owner)?, w, ic)))
                .collect::<Result<_, String>>()?,
        });
    }
    let mut constraints = Vec::new();
    for (k, c) in raw.constraints.iter().enumerate() {
        let owner = format!("constraint {}", k + 1);
        let comps = components(&c.components, &owner)?;
        for &g in &c.grids {
            let gi = grid(g, &owner)?;
            constraints.extend(comps.iter().map(|c| (gi, c)));
        }
    }
    Ok(ModelFile { model: FeModel { grids, elements, links, constraints }, title: raw.title })
}
