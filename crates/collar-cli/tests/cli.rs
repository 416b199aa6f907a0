//! The `collar` binary end to end: examples against their expected results, bad input, the
//! generated case-file reference, the tabulated-GAF path.

mod common;

use common::{collar, root, stderr};
use std::path::{Path, PathBuf};
use std::process::Output;

/// Write `text` as `case.toml` in `dir`, run it into `dir/out`, and return its summary.
fn run_in(dir: &Path, text: &str) -> serde_json::Value {
    std::fs::write(dir.join("case.toml"), text).unwrap();
    let out = collar(&["run", "case.toml", "--out", "out"], dir);
    assert!(out.status.success(), "{}", stderr(&out));
    serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap()).unwrap()
}

fn summary_kind(p: &Path) -> String {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
    v["aerodynamics"].as_str().unwrap_or("").to_string()
}

fn lookup<'a>(v: &'a serde_json::Value, dotted: &str) -> Option<&'a serde_json::Value> {
    dotted.split('.').try_fold(v, |v, k| k.parse::<usize>().ok().and_then(|i| v.get(i)).or_else(|| v.get(k)))
}

/// Compare a summary with the expected.toml beside the case (or rewrite it with COLLAR_REBASELINE).
fn compare_with_expected(case: &Path, summary: &serde_json::Value) {
    compare_with(case, "expected.toml", summary);
}

/// Compare a summary with the named expectations file beside the case.
fn compare_with(case: &Path, expected_name: &str, summary: &serde_json::Value) {
    let expected_path = case.parent().unwrap().join(expected_name);
    let text = std::fs::read_to_string(&expected_path).unwrap();
    let expected: toml::Table = toml::from_str(&text).unwrap();
    let tol = expected["relative_tolerance"].as_float().unwrap();
    let values = expected["values"].as_table().unwrap();
    let rebaseline = std::env::var_os("COLLAR_REBASELINE").is_some();
    let mut new_text = text.clone();
    for (key, want) in values {
        let got = lookup(summary, key).and_then(serde_json::Value::as_f64).unwrap_or_else(|| panic!("{key} missing"));
        let want = want.as_float().or_else(|| want.as_integer().map(|i| i as f64)).unwrap();
        let within = (got - want).abs() <= tol * want.abs();
        if rebaseline {
            // Only values outside the tolerance are rewritten (integers stay integers).
            if !within {
                let text =
                    if got.fract() == 0.0 && values[key].is_integer() { format!("{got}") } else { format!("{got:?}") };
                new_text = new_text.replace(&format!("\"{key}\" = {}", values[key]), &format!("\"{key}\" = {text}"));
            }
        } else {
            assert!(within, "{}: {key} = {got}, expected {want}", case.display());
        }
    }
    if rebaseline {
        std::fs::write(&expected_path, new_text).unwrap();
    }
}

/// Run an example and compare its summary.json with the sidecar expected.toml.
fn check_example(case: &str) {
    let dir = tempfile::tempdir().unwrap();
    let case = root().join(case);
    let out = collar(&["run", case.to_str().unwrap(), "--out", dir.path().to_str().unwrap()], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("flutter") && stdout.contains("results:"), "{stdout}");
    for f in ["summary.json", "vg.csv", "vg.svg"] {
        assert!(dir.path().join(f).is_file(), "{f} missing");
    }
    if summary_kind(&dir.path().join("summary.json")) == "doublet-lattice" {
        // The doublet lattice's GAF table is part of the results, in the collar-gaf format.
        let t = collar_aero::GafTable::read(&dir.path().join("gaf.json")).unwrap();
        let vtk = std::fs::read_to_string(dir.path().join("lattice.vtk")).unwrap();
        assert!(vtk.starts_with("# vtk DataFile"));
        if case.ends_with("bact-dlm/open-loop.toml") {
            assert_eq!(t.coordinates, ["h", "theta"]);
            assert!(vtk.contains("POLYGONS 96 480"));
        }
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    // Several cases in one folder: expected-<stem>.toml beside them.
    let named = format!("expected-{}.toml", case.file_stem().unwrap().to_string_lossy());
    if case.parent().unwrap().join(&named).is_file() {
        compare_with(&case, &named, &summary);
    } else {
        compare_with_expected(&case, &summary);
    }
    if !summary["rational_approximation"].is_null() {
        // The fit report: every k and entry, the per-entry errors and the comparison plot.
        let n = summary["coordinates"].as_array().unwrap().len();
        let points = std::fs::read_to_string(dir.path().join("rfa.csv")).unwrap();
        assert!(points.starts_with("k,row,column,entry,tabulated_re,tabulated_im,fitted_re,fitted_im,error"));
        let worst =
            points.lines().skip(1).map(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap()).fold(0.0, f64::max);
        let reported = summary["rational_approximation"]["worst_entry_error"].as_f64().unwrap();
        assert!((worst / reported - 1.0).abs() < 1e-6, "{worst} vs {reported}");
        let entries = std::fs::read_to_string(dir.path().join("rfa-entries.csv")).unwrap();
        assert_eq!(entries.lines().count(), 1 + n * n);
        let svg = std::fs::read_to_string(dir.path().join("rfa.svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains("tabulated") && svg.contains("fitted"));
    }
    // The V–g table has every method's branches at every sweep point.
    let csv = std::fs::read_to_string(dir.path().join("vg.csv")).unwrap();
    assert!(csv.starts_with("method,mode,speed_m_s,density_kg_m3,dynamic_pressure_pa,sigma_1_s,omega_rad_s"));
    let svg = std::fs::read_to_string(dir.path().join("vg.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("flutter"));
}

#[test]
fn examples_reproduce_their_expected_results() {
    check_example("examples/bact/open-loop.toml");
    check_example("examples/typical-section/theodorsen.toml");
    check_example("examples/bact-dlm/open-loop.toml");
    check_example("examples/rfa-dlm/roger.toml");
    check_example("examples/rfa-dlm/minimum-state.toml");
}

/// The AGARD 445.6 plate model: its modes against the expected values, the reference FE
/// frequencies 9.60, 38.17, 48.35, 91.54 Hz within 8 % (shared/reference/agard445.md, Yates AGARD
/// R-765) in the right order — 1st bending, 1st torsion, 2nd bending, 2nd torsion, read from the
/// shapes — and the modal model file, which enters a case as `kind = "modal"`.
#[test]
fn agard_445_plate_modes() {
    let dir = tempfile::tempdir().unwrap();
    let case = root().join("examples/agard445/modes.toml");
    let out = collar(&["run", case.to_str().unwrap(), "--out", dir.path().to_str().unwrap()], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    // Several cases in one folder: expected-<stem>.toml beside them.
    let named = format!("expected-{}.toml", case.file_stem().unwrap().to_string_lossy());
    if case.parent().unwrap().join(&named).is_file() {
        compare_with(&case, &named, &summary);
    } else {
        compare_with_expected(&case, &summary);
    }
    if !summary["rational_approximation"].is_null() {
        // The fit report: every k and entry, the per-entry errors and the comparison plot.
        let n = summary["coordinates"].as_array().unwrap().len();
        let points = std::fs::read_to_string(dir.path().join("rfa.csv")).unwrap();
        assert!(points.starts_with("k,row,column,entry,tabulated_re,tabulated_im,fitted_re,fitted_im,error"));
        let worst =
            points.lines().skip(1).map(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap()).fold(0.0, f64::max);
        let reported = summary["rational_approximation"]["worst_entry_error"].as_f64().unwrap();
        assert!((worst / reported - 1.0).abs() < 1e-6, "{worst} vs {reported}");
        let entries = std::fs::read_to_string(dir.path().join("rfa-entries.csv")).unwrap();
        assert_eq!(entries.lines().count(), 1 + n * n);
        let svg = std::fs::read_to_string(dir.path().join("rfa.svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains("tabulated") && svg.contains("fitted"));
    }
    let reference = [9.60, 38.17, 48.35, 91.54];
    for (i, r) in reference.iter().enumerate() {
        let f = summary["modes"][i]["frequency_hz"].as_f64().unwrap();
        assert!((f / r - 1.0).abs() < 0.08, "mode {}: {f} Hz vs {r} Hz", i + 1);
    }
    // Mode order from the shapes: the 16 × 16 grid is numbered chordwise first, 17 grids a row.
    let modal: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("modal-model.json")).unwrap()).unwrap();
    let w = |mode: usize, i: usize, j: usize| modal["shapes"][mode][j * 17 + i][2].as_f64().unwrap();
    let torsion = |m: usize| w(m, 0, 16) * w(m, 16, 16) < 0.0;
    let nodes = |m: usize| (1..16).filter(|&j| w(m, 8, j) * w(m, 8, j + 1) < 0.0).count();
    assert!(!torsion(0) && nodes(0) == 0, "mode 1 is the first bending");
    assert!(torsion(1), "mode 2 is the first torsion");
    assert!(!torsion(2) && nodes(2) == 1, "mode 3 is the second bending");
    assert!(torsion(3), "mode 4 is the second torsion");
    let vtk = std::fs::read_to_string(dir.path().join("modes.vtk")).unwrap();
    assert!(vtk.contains("POINTS 289 double") && vtk.contains("VECTORS mode_2_39.379Hz double"));
    // The modal model file drives a flutter case as a structure.
    let modal_case = format!(
        "schema_version = 1\n[structure]\nkind = \"modal\"\nfile = \"{}\"\n\n[aero]\nkind = \"quasi-steady-matrices\"\n\
         reference_length_m = 0.2794\nstiffness = {}\n\n[analysis]\nkind = \"flutter\"\n\
         [analysis.sweep]\nspeed_m_s = {{ start = 10.0, stop = 20.0, points = 3 }}\ndensity_kg_m3 = 0.1\n",
        dir.path().join("modal-model.json").display(),
        "[[0.0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0]]"
    );
    let flutter = run_in(dir.path(), &modal_case);
    assert_eq!(flutter["coordinates"][5], "mode6");
    assert!(flutter["flutter"].is_null(), "no aerodynamic coupling, no flutter: {flutter}");
    // Without aerodynamic forces the roots are the structure's: ω₁ = 2π f₁.
    let csv = std::fs::read_to_string(dir.path().join("out/vg.csv")).unwrap();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let f1 = summary["modes"][0]["frequency_hz"].as_f64().unwrap();
    let omega: f64 = row[6].parse().unwrap();
    assert!((omega / (2.0 * std::f64::consts::PI * f1) - 1.0).abs() < 1e-8, "{row:?}");
}

/// The cantilever and the free-free stick aircraft: expected values; the cantilever's bending
/// frequencies against f = (βL)² √(EI/(ρAL⁴))/2π within 0.1 %; the aircraft's six rigid-body modes
/// below 1e-4 of the first elastic one and carrying the whole mass; `modes.svg` drawn.
#[test]
fn beam_model_examples() {
    for case in ["examples/cantilever/modes.toml", "examples/stick-aircraft/modes.toml"] {
        let dir = tempfile::tempdir().unwrap();
        let path = root().join(case);
        let out = collar(&["run", path.to_str().unwrap(), "--out", dir.path().to_str().unwrap()], dir.path());
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(String::from_utf8_lossy(&out.stdout).contains("modes.svg"));
        let svg = std::fs::read_to_string(dir.path().join("modes.svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains("mode "));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
        compare_with_expected(&path, &summary);
        let f = |i: usize| summary["modes"][i]["frequency_hz"].as_f64().unwrap();
        if case.contains("cantilever") {
            let bending =
                |bl: f64, i: f64| bl * bl * (70e9 * i / (2700.0 * 1e-3 * 16.0)).sqrt() / (2.0 * std::f64::consts::PI);
            let (iy, iz) = (2.0833333333333e-7, 3.3333333333333e-8);
            let exact = [
                bending(1.8751, iz),
                bending(1.8751, iy),
                bending(4.6941, iz),
                bending(4.6941, iy),
                bending(7.8548, iz),
            ];
            for (i, e) in exact.iter().enumerate() {
                assert!((f(i) / e - 1.0).abs() < 1e-3, "mode {}: {} vs {e}", i + 1, f(i));
            }
        } else {
            assert!((0..6).all(|i| f(i) < 1e-4 * f(6)), "{summary}");
            let mass = summary["mass_properties"]["mass_kg"].as_f64().unwrap();
            for d in 0..3 {
                let rigid: f64 = (0..6).map(|i| summary["modes"][i]["effective_mass"][d].as_f64().unwrap()).sum();
                assert!((rigid / mass - 1.0).abs() < 1e-8, "direction {d}: {rigid} vs {mass}");
            }
        }
    }
}

#[test]
fn examples_pass_check() {
    for case in [
        "examples/bact/open-loop.toml",
        "examples/typical-section/theodorsen.toml",
        "examples/bact-dlm/open-loop.toml",
        "examples/rfa-dlm/roger.toml",
        "examples/rfa-dlm/minimum-state.toml",
        "examples/agard445/modes.toml",
        "examples/cantilever/modes.toml",
        "examples/stick-aircraft/modes.toml",
        "examples/bact-ase/closed-loop.toml",
    ] {
        let out = collar(&["check", root().join(case).to_str().unwrap()], &root());
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(String::from_utf8_lossy(&out.stdout).contains(": ok"));
    }
}

#[test]
fn case_file_reference_is_the_generated_one() {
    let out = collar(&["doc"], &root());
    assert!(out.status.success());
    let doc = std::fs::read_to_string(root().join("docs/case-files.md")).unwrap();
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        doc,
        "docs/case-files.md is out of date: run `cargo run -p collar-cli -- doc > docs/case-files.md`"
    );
}

const GOOD: &str = r#"
schema_version = 1
[structure]
kind = "matrices"
mass = [[2.0, 0.1], [0.1, 1.0]]
stiffness = [[800.0, 0.0], [0.0, 900.0]]
[aero]
kind = "quasi-steady-matrices"
reference_length_m = 0.5
stiffness = [[0.0, -1.0], [0.0, 0.3]]
damping = [[-1.0, 0.0], [0.2, -0.1]]
[analysis]
kind = "flutter"
[analysis.sweep]
speed_m_s = { start = 5.0, stop = 60.0, points = 12 }
density_kg_m3 = 1.225
"#;

/// Write `text` as a case file and run `collar check` on it.
fn check_text(text: &str) -> (Output, PathBuf, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("case.toml");
    std::fs::write(&p, text).unwrap();
    (collar(&["check", p.to_str().unwrap()], dir.path()), p, dir)
}

fn assert_clear_error(text: &str, needles: &[&str]) -> String {
    let (out, _, _d) = check_text(text);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in:\n{err}");
    }
    err
}

#[test]
fn a_good_case_checks_and_runs() {
    let (out, p, d) = check_text(GOOD);
    assert!(out.status.success(), "{}", stderr(&out));
    let run = collar(&["run", p.to_str().unwrap()], d.path());
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(d.path().join("results/case/summary.json").is_file());
}

#[test]
fn malformed_toml_is_one_clear_error() {
    assert_clear_error(&GOOD.replace("kind = \"matrices\"", "kind = \"matrices"), &["case.toml:4:", "malformed TOML"]);
}

#[test]
fn unknown_keys_are_rejected_with_their_line() {
    assert_clear_error(
        &GOOD.replace("mass = [[2.0", "masss = [[1.0, 0.0], [0.0, 1.0]]\nmass = [[2.0"),
        &["case.toml:5:", "masss"],
    );
}

#[test]
fn a_mass_matrix_that_is_not_positive_definite_names_the_matrix() {
    let err = assert_clear_error(
        &GOOD.replace("mass = [[2.0, 0.1], [0.1, 1.0]]", "mass = [[1.0, 2.0], [2.0, 1.0]]"),
        &["case.toml:5:", "structure.mass", "not positive definite"],
    );
    assert!(err.contains("1 error"), "{err}");
}

#[test]
fn mismatched_sizes_are_reported() {
    assert_clear_error(
        &GOOD.replace(
            "stiffness = [[800.0, 0.0], [0.0, 900.0]]",
            "stiffness = [[800.0, 0.0, 0.0], [0.0, 900.0, 0.0], [0.0, 0.0, 1.0]]",
        ),
        &["structure.stiffness", "3×3", "2 coordinates"],
    );
    assert_clear_error(
        &GOOD.replace("[[0.0, -1.0], [0.0, 0.3]]", "[[0.0, -1.0, 0.0], [0.0, 0.3]]"),
        &["aero.stiffness", "row 2"],
    );
}

#[test]
fn a_negative_density_is_reported() {
    assert_clear_error(
        &GOOD.replace("density_kg_m3 = 1.225", "density_kg_m3 = -1.225"),
        &["case.toml:16:", "density_kg_m3", "> 0"],
    );
}

#[test]
fn a_case_wrong_in_three_places_reports_all_three() {
    let text = GOOD
        .replace("mass = [[2.0, 0.1], [0.1, 1.0]]", "mass = [[1.0, 2.0], [2.0, 1.0]]")
        .replace("reference_length_m = 0.5", "reference_length_m = -0.5")
        .replace("density_kg_m3 = 1.225", "density_kg_m3 = -1.225");
    let err = assert_clear_error(&text, &["3 errors", "structure.mass", "aero.reference_length_m", "density_kg_m3"]);
    // Unknown keys in three sections are reported together too.
    let text = GOOD
        .replace("schema_version = 1", "schema_version = 1\ncolour = 3")
        .replace("reference_length_m = 0.5", "reference_length_m = 0.5\nspeed = 2")
        .replace("kind = \"flutter\"", "kind = \"flutter\"\nmethod = \"pk\"");
    assert_clear_error(&text, &["3 errors", "colour", "speed", "method"]);
    let _ = err;
}

#[test]
fn unknown_kinds_list_the_valid_ones() {
    assert_clear_error(
        &GOOD.replace("kind = \"quasi-steady-matrices\"", "kind = \"vortex\""),
        &["case.toml:8:", "\"theodorsen\"", "\"tabulated\""],
    );
}

#[test]
fn state_space_on_non_rational_aerodynamics_is_refused() {
    let text = std::fs::read_to_string(root().join("examples/typical-section/theodorsen.toml"))
        .unwrap()
        .replace("methods = [\"root-tracking\", \"pk\"]", "methods = [\"state-space\"]");
    assert_clear_error(&text, &["analysis.methods", "rational"]);
}

#[test]
fn matrix_files_are_relative_to_the_case_file_and_errors_name_them() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("model")).unwrap();
    std::fs::write(dir.path().join("model/M.csv"), "# mass\n2.0, 0.1\n0.1, 1.0\n").unwrap();
    std::fs::write(dir.path().join("model/K.json"), "[[800.0, 0.0], [0.0, 900.0]]").unwrap();
    let text = GOOD
        .replace("mass = [[2.0, 0.1], [0.1, 1.0]]", "mass_file = \"M.csv\"")
        .replace("stiffness = [[800.0, 0.0], [0.0, 900.0]]", "stiffness_file = \"K.json\"");
    let case = dir.path().join("model/case.toml");
    std::fs::write(&case, &text).unwrap();
    // Run from another folder: paths resolve against the case file.
    let out = collar(&["run", case.to_str().unwrap(), "--out", dir.path().join("out").to_str().unwrap()], &root());
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::write(dir.path().join("model/M.csv"), "2.0, x\n0.1, 1.0\n").unwrap();
    let out = collar(&["check", case.to_str().unwrap()], &root());
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("M.csv:1: `x` is not a number"), "{}", stderr(&out));
}

/// Theodorsen tabulated at 41 reduced frequencies and read back through the GAF file format
/// gives the flutter point of the analytic model (cubic spline, PK approximation of H(p)).
#[test]
fn tabulated_gaf_reproduces_the_analytic_model() {
    use collar_aero::{GafTable, Theodorsen};
    let dir = tempfile::tempdir().unwrap();
    let t = Theodorsen::new(0.5, -0.2, 1.0).unwrap();
    let ks: Vec<f64> = (0..=40).map(|i| 0.025 * i as f64).collect();
    let table = GafTable::from_model(&t, 0.0, vec!["h".into(), "alpha".into()], &ks).unwrap();
    std::fs::write(dir.path().join("gaf.json"), table.to_json()).unwrap();
    let text = std::fs::read_to_string(root().join("examples/typical-section/theodorsen.toml"))
        .unwrap()
        .replace("kind = \"theodorsen\"", "kind = \"tabulated\"\nfile = \"gaf.json\"");
    let s = run_in(dir.path(), &text);
    let v = s["flutter"]["speed_m_s"].as_f64().unwrap();
    assert!((v / 54.59787398185896 - 1.0).abs() < 1e-4, "{v}");
    // The sweep starts at V = 1 m/s, i.e. k far above the table: that is said.
    assert!(
        s["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("outside the tabulated range"))
    );
}

#[test]
fn a_density_sweep_finds_the_same_flutter_dynamic_pressure() {
    // At fixed speed 88.5633 m/s, BACT flutters at the density of the velocity sweep, 1.1617 kg/m³.
    let text = std::fs::read_to_string(root().join("examples/bact/open-loop.toml"))
        .unwrap()
        .replace("speed_m_s = { start = 20.0, stop = 200.0, points = 91 }", "speed_m_s = 88.5632651802182")
        .replace("density_kg_m3 = 1.1617 ", "density_kg_m3 = { start = 0.2, stop = 3.0, points = 57 } ");
    let s = run_in(tempfile::tempdir().unwrap().path(), &text);
    for m in ["root_tracking", "pk", "state_space"] {
        let rho = s["methods"][m]["flutter"]["density_kg_m3"].as_f64().unwrap();
        assert!((rho / 1.1617 - 1.0).abs() < 1e-7, "{m}: {rho}");
    }
}

#[test]
fn doublet_lattice_surfaces_are_validated_with_their_keys() {
    let text = std::fs::read_to_string(root().join("examples/bact-dlm/open-loop.toml"))
        .unwrap()
        .replace("chordwise_boxes = 8", "chordwise_boxes = 8\nchordwise_fractions = [0.0, 1.0]")
        .replace("mach = 0.77\nreference_chord_m", "mach = 1.2\nreference_chord_m");
    assert_clear_error(&text, &["3 errors", "chordwise", "aero.mach", "analysis.mach"]);
}

/// `[aero.rational_approximation]` turns the doublet-lattice table into a Roger model, so the
/// state-space method runs; its flutter point agrees with the tabulated model's.
#[test]
fn a_rational_approximation_enables_state_space_flutter() {
    let text = std::fs::read_to_string(root().join("examples/bact-dlm/open-loop.toml"))
        .unwrap()
        .replace(
            "[[aero.surfaces]]",
            "[aero.rational_approximation]\nlag_count = 4\noptimize_lags = true\n\n[[aero.surfaces]]",
        )
        .replace("methods = [\"root-tracking\", \"pk\"]", "methods = [\"root-tracking\", \"state-space\"]");
    let s = run_in(tempfile::tempdir().unwrap().path(), &text);
    let fit_error = s["rational_approximation"]["overall_error"].as_f64().unwrap();
    assert!(fit_error < 0.01, "{fit_error}");
    let v_rt = s["methods"]["root_tracking"]["flutter"]["speed_m_s"].as_f64().unwrap();
    let v_ss = s["methods"]["state_space"]["flutter"]["speed_m_s"].as_f64().unwrap();
    // Both solve the fitted model: the same flutter point.
    assert!((v_ss / v_rt - 1.0).abs() < 1e-6, "{v_ss} vs {v_rt}");
    // And within 1 % of the tabulated model's own flutter speed (examples/bact-dlm/expected.toml;
    // issue 8's acceptance for state-space flutter of an RFA; measured 0.3 %).
    assert!((v_rt / 116.10215842450303 - 1.0).abs() < 1e-2, "{v_rt}");
}

/// A minimum-state fit of the BACT DLM table (4 aerodynamic states, optimised poles, exact at
/// k = 0 and at k = 0.1, near flutter) within 1 %; state-space flutter of it agrees with PK on the
/// tabulated GAF (examples/bact-dlm/expected.toml) within 1 %.
#[test]
fn a_minimum_state_approximation_gives_state_space_flutter_within_one_percent_of_pk() {
    let text = std::fs::read_to_string(root().join("examples/bact-dlm/open-loop.toml"))
        .unwrap()
        .replace(
            "[[aero.surfaces]]",
            "[aero.rational_approximation]\nmethod = \"minimum-state\"\nstates = 4\noptimize_lags = true\nexact_at_k = 0.1\n\n[[aero.surfaces]]",
        )
        .replace("methods = [\"root-tracking\", \"pk\"]", "methods = [\"state-space\"]");
    let s = run_in(tempfile::tempdir().unwrap().path(), &text);
    let rfa = &s["rational_approximation"];
    assert_eq!(rfa["method"], "minimum-state");
    assert_eq!(rfa["states"], 4);
    let fit_error = rfa["overall_error"].as_f64().unwrap();
    let v_ss = s["methods"]["state_space"]["flutter"]["speed_m_s"].as_f64().unwrap();
    eprintln!("minimum state, 4 states: fit {fit_error:.3e}, state-space flutter {v_ss} m/s vs PK 116.102 m/s");
    assert!(fit_error < 0.01, "{fit_error}");
    assert!((v_ss / 116.10215842450303 - 1.0).abs() < 1e-2, "{v_ss}");
}

/// Bad `[aero.rational_approximation]` input names the key.
#[test]
fn bad_rational_approximations_are_clear_errors() {
    let base = std::fs::read_to_string(root().join("examples/bact-dlm/open-loop.toml")).unwrap();
    let with = |rfa: &str| {
        base.replace("[[aero.surfaces]]", &format!("[aero.rational_approximation]\n{rfa}\n\n[[aero.surfaces]]"))
    };
    assert_clear_error(&with("lags = [0.1, -0.3]"), &["aero.rational_approximation.lags", "> 0", "-0.3"]);
    assert_clear_error(&with("lags = [0.1, 0.3, 0.1]"), &["aero.rational_approximation.lags", "distinct"]);
    assert_clear_error(
        &with("method = \"minimum-state\"\npoles = [-0.1, 0.3]"),
        &["aero.rational_approximation.poles", "< 0"],
    );
    assert_clear_error(
        &with("method = \"minimum-state\"\npoles = [-0.2, -0.2]"),
        &["aero.rational_approximation.poles", "distinct"],
    );
    assert_clear_error(&with("exact_at_k = 1.5"), &["aero.rational_approximation.exact_at_k", "[0, 1]"]);
    assert_clear_error(&with("states = 4"), &["aero.rational_approximation.states", "minimum-state"]);
    assert_clear_error(
        &with("method = \"minimum-state\"\nlags = [0.2]"),
        &["aero.rational_approximation.lags", "poles"],
    );
}

#[test]
fn help_and_version_describe_the_commands() {
    let out = collar(&["--version"], &root());
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains(env!("CARGO_PKG_VERSION")));
    let out = collar(&["--help"], &root());
    let help = String::from_utf8_lossy(&out.stdout);
    for cmd in ["run", "check", "doc"] {
        assert!(help.contains(cmd), "{help}");
    }
    // A missing case file is a clear error, not a panic.
    let out = collar(&["run", "no-such-case.toml"], &root());
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("cannot read the case file no-such-case.toml"), "{}", stderr(&out));
}

/// Finite-element structures in case files: structural damping g enters as C = diag(g ω), and a
/// missing model file, a damping list of the wrong length or both damping keys are clear errors.
#[test]
fn finite_element_structure_keys() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(root().join("examples/cantilever/beam.toml"), dir.path().join("beam.toml")).unwrap();
    let case = |extra: &str| {
        format!(
            "schema_version = 1\n[structure]\nkind = \"finite-element\"\nmodel = \"beam.toml\"\nmodes = 2\n{extra}\n\
             [analysis]\nkind = \"modes\"\n"
        )
    };
    run_in(dir.path(), &case("structural_damping_g = [0.04, 0.02]"));
    let modal: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("out/modal-model.json")).unwrap()).unwrap();
    let k = modal["stiffness"][1][1].as_f64().unwrap();
    let c = modal["damping"][1][1].as_f64().unwrap();
    assert!((c / (0.02 * k.sqrt()) - 1.0).abs() < 1e-12, "C = {c}, K = {k}");
    for (extra, needle) in [
        ("damping_ratios = [0.01]", "1 values for 2 modes"),
        ("damping_ratios = [0.01, 0.01]\nstructural_damping_g = [0.02, 0.02]", "not both"),
    ] {
        std::fs::write(dir.path().join("bad.toml"), case(extra)).unwrap();
        let out = collar(&["check", "bad.toml"], dir.path());
        assert_eq!(out.status.code(), Some(1));
        assert!(stderr(&out).contains(needle), "{}", stderr(&out));
    }
    std::fs::write(dir.path().join("bad.toml"), case("").replace("beam.toml", "missing.json")).unwrap();
    let out = collar(&["check", "bad.toml"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    let e = stderr(&out);
    assert!(e.contains("structure.model") && e.contains("missing.json"), "{e}");
}

/// `collar mesh`: info on a Gmsh mesh (a unit cube of 24 tetrahedra), quality files, conversion to
/// SU2 and VTU with the same sizes read back, and a clear error for a missing or corrupt mesh.
#[test]
fn mesh_info_quality_convert() {
    let dir = tempfile::tempdir().unwrap();
    let cube = root().join("crates/collar-mesh/tests/data/cube_tet_41_bin.msh");
    let out = collar(&["mesh", "info", cube.to_str().unwrap()], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let info = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(info.contains("cells 24") && info.contains("volume 1.000000000e0 m³") && info.contains("walls"), "{info}");
    let out = collar(&["mesh", "quality", cube.to_str().unwrap(), "--out", "q"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let q: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("q/quality.json")).unwrap()).unwrap();
    assert_eq!(q["inverted_cells"], 0);
    assert!(q["min_tet_rho"].as_f64().unwrap() > 0.0);
    assert!(std::fs::read_to_string(dir.path().join("q/tet_rho.svg")).unwrap().contains("<svg"));
    for target in ["cube.su2", "cube.vtu"] {
        let out = collar(&["mesh", "convert", cube.to_str().unwrap(), target], dir.path());
        assert!(out.status.success(), "{}", stderr(&out));
    }
    let out = collar(&["mesh", "info", "cube.su2"], dir.path());
    assert_eq!(String::from_utf8_lossy(&out.stdout), info);
    assert!(String::from_utf8_lossy(&std::fs::read(dir.path().join("cube.boundary.vtu")).unwrap()).contains("walls"));
    std::fs::write(dir.path().join("bad.msh"), "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 99999999 1 3\n")
        .unwrap();
    let out = collar(&["mesh", "info", "bad.msh"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("bad.msh"), "{}", stderr(&out));
}

/// AGARD 445.6 flutter through the case file (finite-element modes, infinite-plate spline,
/// doublet lattice, PK and root tracking) at the experimental points of shared/reference/agard445.md:
/// the flutter speed index FSI = V_F / (b_s ω_α √μ) within 5 % of the experiment at M = 0.499 and
/// 0.678 and within 8 % at 0.901 (Yates, AGARD R-765), both methods agreeing.
#[test]
fn agard_445_flutter_cases() {
    let cases =
        [("0499", 33.465, 0.4459), ("0678", 68.753, 0.4174), ("0901", 143.92, 0.3700), ("0954", 225.82, 0.3059)];
    for (m, mu, fsi) in cases {
        let dir = tempfile::tempdir().unwrap();
        let case = root().join(format!("examples/agard445/flutter-m{m}.toml"));
        let out = collar(&["run", case.to_str().unwrap(), "--out", dir.path().to_str().unwrap()], dir.path());
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(!stderr(&out).contains("warning"), "{}", stderr(&out));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
        compare_with(&case, &format!("expected-m{m}.toml"), &summary);
        let v = summary["flutter"]["speed_m_s"].as_f64().unwrap();
        let v_rt = summary["methods"]["root_tracking"]["flutter"]["speed_m_s"].as_f64().unwrap();
        assert!((v / v_rt - 1.0).abs() < 1e-6, "PK {v} vs root tracking {v_rt}");
        let got = v / (0.2794 * 239.3 * f64::sqrt(mu));
        if m == "0954" {
            // The transonic dip: a linear method over-predicts the flutter boundary here (by
            // ≈ 20 % in flutter density in the literature); the CFD path is to close the gap.
            assert!(got / fsi > 1.05 && got / fsi < 1.25, "M = 0.954: FSI {got} vs {fsi}");
        } else {
            let tol = if m == "0901" { 0.08 } else { 0.05 };
            assert!((got / fsi - 1.0).abs() < tol, "M = 0.{m}: FSI {got} vs {fsi}");
        }
    }
}

/// `collar mesh deform`: a box with a cavity, the cavity wall rotated by 5° about z and moved. The
/// weighted-least-squares level identifies the rigid motion exactly and the whole mesh follows it
/// (the far field's residual is zero: it moves with the body, as for a free-flying aircraft), so
/// every node takes the rigid motion to 1e-12 and no cell inverts. A non-rigid wall displacement
/// from a file is followed exactly at the wall; bad patch names are clear errors.
#[test]
fn mesh_deform_moves_the_walls_rigidly() {
    use collar_mesh::generate::{BoxCells, CAVITY_PATCH, box_mesh_with_cavity};
    use glam::{DMat3, DVec3};
    let dir = tempfile::tempdir().unwrap();
    let m = box_mesh_with_cavity(
        [8, 8, 4],
        DVec3::ZERO,
        DVec3::new(4.0, 4.0, 2.0),
        BoxCells::Hexahedra,
        Some([3..5, 3..5, 1..3]),
    )
    .unwrap();
    collar_mesh::io::write_su2(&dir.path().join("box.su2"), &m).unwrap();
    let far = "xmin,xmax,ymin,ymax,zmin,zmax";
    let args = ["mesh", "deform", "box.su2", "moved.su2", "--walls", CAVITY_PATCH, "--fixed", far];
    let out = collar(
        &[&args[..], &["--rotate-deg", "0,0,5", "--about", "2,2,1", "--translate", "0.05,0,0"]].concat(),
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let moved = collar_mesh::io::read_su2(&dir.path().join("moved.su2")).unwrap();
    let rot = DMat3::from_rotation_z(5f64.to_radians());
    let c = DVec3::new(2.0, 2.0, 1.0);
    let wall = m.patch_index(CAVITY_PATCH).unwrap();
    let p = &m.patches()[wall];
    for (v, x) in m.points().iter().enumerate() {
        let want = DVec3::new(0.05, 0.0, 0.0) + c + rot * (*x - c);
        assert!((moved.points()[v] - want).length() < 1e-12, "node {v}");
    }
    let q: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("moved-quality/quality.json")).unwrap()).unwrap();
    assert_eq!(q["inverted_cells"], 0);
    // A bending-like wall displacement from a file (scaled by 2): the wall follows it exactly.
    let bend = |x: DVec3| DVec3::new(0.0, 0.0, 0.01 * (x.x - 2.0) * (x.x - 2.0));
    let mut csv = String::from("x,y,z,dx,dy,dz\n");
    for f in p.start..p.start + p.size {
        for &v in m.face(f) {
            let (x, d) = (m.points()[v], bend(m.points()[v]));
            csv.push_str(&format!("{},{},{},{:e},{:e},{:e}\n", x.x, x.y, x.z, d.x, d.y, d.z));
        }
    }
    std::fs::write(dir.path().join("d.csv"), csv).unwrap();
    let file_args = ["--displacements", "d.csv", "--scale", "2"];
    let out = collar(
        &[&["mesh", "deform", "box.su2", "file.su2", "--walls", CAVITY_PATCH, "--fixed", far][..], &file_args].concat(),
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let file = collar_mesh::io::read_su2(&dir.path().join("file.su2")).unwrap();
    for f in p.start..p.start + p.size {
        for &v in m.face(f) {
            let want = m.points()[v] + bend(m.points()[v]) * 2.0;
            assert!((file.points()[v] - want).length() < 1e-12, "wall node {v}");
        }
    }
    let out = collar(&["mesh", "deform", "box.su2", "x.su2", "--walls", "wing"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("no patch `wing`") && stderr(&out).contains("`cavity`"), "{}", stderr(&out));
}
