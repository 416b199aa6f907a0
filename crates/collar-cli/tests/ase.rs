//! `[analysis] kind = "aeroservoelastic"`: the BACT closed-loop example against its expected
//! results and the physics it must show, fixed laws against the designed one, and bad input.

mod common;

use common::{collar, root, stderr};
use std::path::Path;

fn lookup<'a>(v: &'a serde_json::Value, dotted: &str) -> Option<&'a serde_json::Value> {
    dotted.split('.').try_fold(v, |v, k| k.parse::<usize>().ok().and_then(|i| v.get(i)).or_else(|| v.get(k)))
}

fn example_text() -> String {
    std::fs::read_to_string(root().join("examples/bact-ase/closed-loop.toml")).unwrap()
}

/// Run `text` as a case in a temporary folder; its summary and the folder.
fn run_text(text: &str) -> (serde_json::Value, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("case.toml"), text).unwrap();
    let out = collar(&["run", "case.toml", "--out", "out"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let s = serde_json::from_str(&std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap()).unwrap();
    (s, dir)
}

fn f(s: &serde_json::Value, key: &str) -> f64 {
    lookup(s, key).and_then(serde_json::Value::as_f64).unwrap_or_else(|| panic!("{key} missing"))
}

/// The example through the binary: every output file, expected.toml (1e-3; COLLAR_REBASELINE=1
/// rewrites the values outside it), and the study's physics: the open loop equals the flutter
/// module's (examples/bact/expected.toml) to 1e-7, the GA law raises the flutter speed by more
/// than 40 % (analog and digital within 1 % of each other), at 1.05 V_F the open loop grows and
/// the closed loops decay, the 3° start hits the ±12° stop within 0.1 s and still decays, and
/// the gain margin at 0.5 V_F is positive.
#[test]
fn bact_ase_example_reproduces_its_expected_results() {
    let t0 = std::time::Instant::now();
    let dir = tempfile::tempdir().unwrap();
    let case = root().join("examples/bact-ase/closed-loop.toml");
    let out = collar(&["run", case.to_str().unwrap(), "--out", dir.path().to_str().unwrap()], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    eprintln!("example ran in {:?}", t0.elapsed());
    let files = ["summary.json", "vg-open.csv", "vg-open.svg", "vg-closed.csv", "vg-closed.svg", "vg-digital.csv"];
    for f in files.iter().chain(&[
        "root-locus.svg",
        "open.csv",
        "analog.svg",
        "digital.csv",
        "analog-saturated.svg",
        "open-phase.svg",
    ]) {
        assert!(dir.path().join(f).is_file(), "{f} missing");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    let path = root().join("examples/bact-ase/expected.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let expected: toml::Table = toml::from_str(&text).unwrap();
    let tol = expected["relative_tolerance"].as_float().unwrap();
    let rebaseline = std::env::var_os("COLLAR_REBASELINE").is_some();
    let mut new_text = text.clone();
    for (key, want) in expected["values"].as_table().unwrap() {
        let got = f(&s, key);
        let w = want.as_float().unwrap();
        if rebaseline {
            if (got - w).abs() > tol * w.abs() {
                new_text = new_text.replace(&format!("\"{key}\" = {want}"), &format!("\"{key}\" = {got:?}"));
            }
        } else {
            assert!((got - w).abs() <= tol * w.abs(), "{key} = {got}, expected {w}");
        }
    }
    if rebaseline {
        std::fs::write(&path, new_text).unwrap();
    }

    let open_module: toml::Table =
        toml::from_str(&std::fs::read_to_string(root().join("examples/bact/expected.toml")).unwrap()).unwrap();
    let vf = open_module["values"]["flutter.speed_m_s"].as_float().unwrap();
    let vf_ase = f(&s, "open_loop.flutter.speed_m_s");
    assert!((vf_ase - vf).abs() < 1e-7 * vf, "{vf_ase} vs the flutter module's {vf}");
    let ratio = f(&s, "flutter_speed_increase");
    assert!(ratio > 1.4, "flutter speed ×{ratio}");
    let (va, vd) = (f(&s, "closed_loop.flutter.speed_m_s"), f(&s, "digital.flutter.speed_m_s"));
    assert!((va - vd).abs() < 0.01 * va && (va / vf_ase - ratio).abs() < 1e-12);
    let sim = |name: &str, key: &str| f(&s, &format!("simulations.{name}.{key}"));
    let diverged = |name: &str| s["simulations"][name]["diverged"].as_bool().unwrap();
    assert!(diverged("open") || sim("open", "peak_late.theta") > 1.2 * sim("open", "peak_early.theta"));
    for name in ["analog", "digital", "analog-saturated"] {
        assert!(!diverged(name), "{name} diverged");
        assert!(sim(name, "peak_late.theta") < 0.5 * sim(name, "peak_early.theta"), "{name} does not decay");
        assert!((sim(name, "speed_m_s") / vf - 1.05).abs() < 1e-6);
    }
    assert!(sim("analog", "max_delta_rad") < 0.20944 && s["simulations"]["analog"]["first_saturation_s"].is_null());
    assert!(sim("analog-saturated", "first_saturation_s") < 0.1);
    assert!(sim("analog-saturated", "max_delta_rad") <= 0.20944 * (1.0 + 1e-12));
    assert!(f(&s, "margins.0.loops.0.smallest_gain_margin_db") > 6.0);
    assert_eq!(s["margins"][0]["controller"], "analog");
    assert!((f(&s, "margins.0.speed_factor") - 0.5).abs() < 1e-12);

    // The time history: one row per output step, the initial pitch in the first row.
    let csv = std::fs::read_to_string(dir.path().join("analog-saturated.csv")).unwrap();
    let mut lines = csv.lines();
    let head = lines.next().unwrap();
    assert_eq!(
        head,
        "time_s,q_h,q_theta,q_dot_h,q_dot_theta,delta_flap_rad,delta_dot_flap_rad_s,command_flap_rad,sensor_h,sensor_theta,energy_j"
    );
    let first: Vec<f64> = lines.next().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    assert!((first[2] - 3f64.to_radians()).abs() < 1e-8);
    assert_eq!(csv.lines().count(), 1 + 6001);
    let vg = std::fs::read_to_string(dir.path().join("vg-closed.csv")).unwrap();
    assert!(vg.starts_with("mode,speed_m_s,sigma_1_s,omega_rad_s,frequency_hz,damping_g"));
    assert_eq!(vg.lines().count(), 1 + 2 * 61);
    let svg = std::fs::read_to_string(dir.path().join("vg-closed.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("flutter"));
    let check = collar(&["check", case.to_str().unwrap()], dir.path());
    assert!(check.status.success() && String::from_utf8_lossy(&check.stdout).contains("aeroservoelastic"));
}

/// The example's law and analyses without the GA or the simulations.
fn fixed_law(controller: &str, sensors: &str) -> String {
    let text = example_text();
    let start = text.find("[[analysis.sensors]]").unwrap();
    let end = text.find("[analysis.digital]").unwrap();
    let mut t = format!("{}{sensors}\n{controller}\n", &text[..start]);
    t.push_str(&text[end..text.find("# At 1.05").unwrap()]);
    t
}

const BOTH: &str = "[[analysis.sensors]]\nname = \"h\"\ncoordinate = \"h\"\n\n[[analysis.sensors]]\nname = \"theta\"\nrow = [0.0, 1.0]\n";

/// The designed gains entered as a fixed `pi` law give the designed closed-loop flutter speed
/// (expected.toml) to 1e-4 (the gains there carry 16 digits); a `transfer-function` law k/1 on
/// θ alone equals the `pi` law D_P = [k], D_I = [0] to 1e-10.
#[test]
fn fixed_laws_reproduce_the_designed_one_and_each_other() {
    let expected: toml::Table =
        toml::from_str(&std::fs::read_to_string(root().join("examples/bact-ase/expected.toml")).unwrap()).unwrap();
    let e = |k: &str| expected["values"][k].as_float().unwrap();
    let pi = format!(
        "[analysis.controller]\nkind = \"pi\"\nproportional = [[{:?}, {:?}]]\nintegral = [[{:?}, {:?}]]\n",
        e("gains.proportional.0.0"),
        e("gains.proportional.0.1"),
        e("gains.integral.0.0"),
        e("gains.integral.0.1")
    );
    let (s, _d) = run_text(&fixed_law(&pi, BOTH));
    let v = f(&s, "closed_loop.flutter.speed_m_s");
    assert!((v / e("closed_loop.flutter.speed_m_s") - 1.0).abs() < 1e-4, "{v}");
    assert_eq!(s["gains"]["designed"], false);

    let theta = "[[analysis.sensors]]\nname = \"theta\"\ncoordinate = \"theta\"\n";
    let (a, _d1) = run_text(&fixed_law(
        "[analysis.controller]\nkind = \"transfer-function\"\nnumerator = [-2.0]\ndenominator = [1.0]\n",
        theta,
    ));
    let (b, _d2) = run_text(&fixed_law(
        "[analysis.controller]\nkind = \"pi\"\nproportional = [[-2.0]]\nintegral = [[0.0]]\n",
        theta,
    ));
    for key in ["closed_loop.flutter.speed_m_s", "digital.flutter.speed_m_s"] {
        let (x, y) = (f(&a, key), f(&b, key));
        assert!((x - y).abs() < 1e-10 * x, "{key}: {x} vs {y}");
    }
}

fn check_errors(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("case.toml");
    std::fs::write(&p, text).unwrap();
    let out = collar(&["check", p.to_str().unwrap()], Path::new(dir.path()));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// Bad input: every problem reported at once, each naming its key.
#[test]
fn aeroservoelastic_bad_input_names_the_keys() {
    let text = example_text()
        .replace("coordinate = \"theta\"", "coordinate = \"alpha\"")
        .replace("delay_s = 0.005 ", "delay_s = 0.01 ")
        .replace("[-100.0, 100.0], [-100.0, 100.0]]", "[100.0, -100.0], [-100.0, 100.0]]")
        .replace("damping_ratio = 0.56", "damping_ratio = -0.56")
        .replace("name = \"open\"\nspeed_factor = 1.05", "name = \"open\"\nspeed_factor = 1.05\nspeed_m_s = 90.0");
    let err = check_errors(&text);
    for needle in [
        "analysis.sensors",
        "\"alpha\" is not a coordinate",
        "analysis.digital.delay_s",
        "analysis.controller.design.gain_bounds",
        "lower < upper",
        "analysis.actuator.damping_ratio",
        "give exactly one of `speed_m_s` and `speed_factor`",
    ] {
        assert!(err.contains(needle), "`{needle}` not in:\n{err}");
    }

    // A fixed law of the wrong size, a digital simulation without a digital law, the wrong aero.
    let text = fixed_law("[analysis.controller]\nkind = \"pi\"\nproportional = [[1.0]]\nintegral = [[0.0, 0.0]]\n", BOTH)
        .replace("[analysis.digital]\nsample_time_s = 0.005                 # 200 Hz\ndelay_s = 0.005                       # one-sample computational delay\n", "")
        + "[[analysis.simulations]]\nname = \"d\"\nspeed_m_s = 90.0\nduration_s = 1.0\ncontroller = \"digital\"\n";
    let err = check_errors(&text);
    for needle in ["analysis.controller.proportional", "expected a 1 × 2 matrix", "needs `[analysis.digital]`"] {
        assert!(err.contains(needle), "`{needle}` not in:\n{err}");
    }
    let err = check_errors(&example_text().replace("kind = \"quasi-steady-derivatives\"", "kind = \"theodorsen\""));
    assert!(err.contains("aero") && err.contains("quasi-steady-derivatives"), "{err}");
    let err = check_errors(&example_text().replace("kind = \"pi-design\"", "kind = \"pi\""));
    assert!(err.contains("analysis.controller.design") && err.contains("belongs to a \"pi-design\""), "{err}");
}
