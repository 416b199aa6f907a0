//! The `collar-fem` model file: a hand-written TOML model gives the same frequencies as the model
//! built in code, and bad files give one clear message naming the entity.

use collar_structure::fe::eigen::ModeOptions;
use collar_structure::fe::file::parse;

const CANTILEVER: &str = r#"
format = "collar-fem"
version = 1
title = "aluminium cantilever, 4 beams"
grids = [
  { id = 1, xyz = [0.0, 0.0, 0.0] }, { id = 2, xyz = [0.5, 0.0, 0.0] }, { id = 3, xyz = [1.0, 0.0, 0.0] },
  { id = 4, xyz = [1.5, 0.0, 0.0] }, { id = 5, xyz = [2.0, 0.0, 0.0] },
]
materials = [{ kind = "isotropic", id = 1, youngs_modulus = 70e9, poisson_ratio = 0.33, density = 2700.0 }]
beam_sections = [{ id = 7, material = 1, area = 1e-3, iy = 2e-8, iz = 2e-7, torsion = 5e-8 }]
beams = [
  { id = 1, grids = [1, 2], section = 7, orientation = [0.0, 1.0, 0.0] },
  { id = 2, grids = [2, 3], section = 7, orientation = [0.0, 1.0, 0.0] },
  { id = 3, grids = [3, 4], section = 7, orientation = [0.0, 1.0, 0.0] },
  { id = 4, grids = [4, 5], section = 7, orientation = [0.0, 1.0, 0.0] },
]
constraints = [{ grids = [1], components = "123456" }]
"#;

/// Four cubic beams already give the first bending frequency of the cantilever within 0.1 %:
/// ω = 1.8751² √(E I / (ρ A L⁴)).
#[test]
fn toml_model_gives_the_cantilever_frequency() {
    let f = parse(CANTILEVER, "cantilever.toml", true).unwrap();
    assert_eq!(f.title, "aluminium cantilever, 4 beams");
    let sol = f.model.modes(&ModeOptions::new(1), [0.0; 3]).unwrap();
    let exact = 1.8751f64.powi(2) * (70e9 * 2e-8 / (2700.0 * 1e-3 * 16.0f64)).sqrt();
    let got = sol.modes.eigenvalues[0].sqrt();
    assert!((got / exact - 1.0).abs() < 1e-3, "{got} vs {exact}");
    // Effective mass in z of the first bending mode: about 61 % of the beam's mass for a cantilever.
    let total = 2700.0 * 1e-3 * 2.0;
    let fraction = sol.effective_mass[0][2] / total;
    assert!((fraction - 0.613).abs() < 0.01, "{fraction}");
}

fn error_of(text: &str) -> String {
    parse(text, "model.toml", true).unwrap_err().to_string()
}

#[test]
fn bad_files_name_the_entity() {
    let e = error_of(&CANTILEVER.replace("grids = [4, 5], section = 7", "grids = [4, 9], section = 7"));
    assert!(e.contains("model.toml") && e.contains("beam 4") && e.contains("grid 9"), "{e}");
    let e = error_of(&CANTILEVER.replace("grids = [2, 3], section = 7", "grids = [2, 3], section = 8"));
    assert!(e.contains("beam 2") && e.contains("beam section 8"), "{e}");
    let e = error_of(&CANTILEVER.replace("{ id = 5, xyz", "{ id = 4, xyz"));
    assert!(e.contains("grid id 4 is defined twice"), "{e}");
    let e = error_of(&CANTILEVER.replace("components = \"123456\"", "components = \"1239\""));
    assert!(e.contains("constraint 1") && e.contains("1239"), "{e}");
    let e = error_of(&CANTILEVER.replace("version = 1", "version = 2"));
    assert!(e.contains("version 2") && e.contains("collar-fem"), "{e}");
    let e = error_of(&CANTILEVER.replace("youngs_modulus = 70e9", "youngs_modulus = \"stiff\""));
    assert!(e.contains("model.toml") && e.contains("line"), "{e}");
    // JSON syntax errors carry the line and column.
    let e = parse("{\n \"format\": \"collar-fem\",\n \"version\": 1,\n \"grids\": [ }", "m.json", false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("m.json") && e.contains("line 4"), "{e}");
    // A negative thickness is found when the element is formed, naming it.
    let plate = r#"
format = "collar-fem"
version = 1
grids = [{ id = 1, xyz = [0.0, 0.0, 0.0] }, { id = 2, xyz = [1.0, 0.0, 0.0] }, { id = 3, xyz = [1.0, 1.0, 0.0] }, { id = 4, xyz = [0.0, 1.0, 0.0] }]
materials = [{ kind = "isotropic", id = 1, youngs_modulus = 70e9, shear_modulus = 26e9, density = 2700.0 }]
shells = [{ id = 1, material = 1, thickness = 0.01 }]
quads = [{ id = 3, grids = [1, 2, 3, 4], shell = 1, thickness = -0.01 }]
constraints = [{ grids = [1, 2], components = "123456" }]
"#;
    let f = parse(plate, "plate.toml", true).unwrap();
    let e = f.model.assemble().unwrap_err().to_string();
    assert!(e.contains("quad 3") && e.contains("thickness -0.01"), "{e}");
    let e = error_of(&plate.replace("shell = 1, thickness", "shell = 2, thickness"));
    assert!(e.contains("quad 3") && e.contains("shell 2"), "{e}");
}
