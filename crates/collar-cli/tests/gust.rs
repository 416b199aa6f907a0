//! `[analysis] kind = "gust"`: the wing-gust example against its expected results, the worst
//! gust against a brute-force scan, monitor loads in a very long gust against a static
//! aeroelastic solution, time- against frequency-domain turbulence RMS, and bad input.

mod common;

use collar_aero::lattice::gaf::pressures_with_gust;
use collar_analysis::gust::{OneMinusCosine, VonKarman};
use collar_analysis::static_aeroelastic::StaticProblem;
use collar_cli::case::{GustCase, Loaded, load};
use collar_cli::run_gust::{gust_model, run_gust, summary, worst_index};
use collar_cli::run_trim::{aero_grid_loads, monitor_sum};
use common::{collar, root, stderr};
use faer::Mat;

fn example() -> Box<GustCase> {
    match load(&root().join("examples/wing-gust/gust.toml")) {
        Ok(Loaded::Gust(c)) => c,
        _ => panic!("the example is not a gust case"),
    }
}

fn lookup<'a>(v: &'a serde_json::Value, dotted: &str) -> Option<&'a serde_json::Value> {
    dotted.split('.').try_fold(v, |v, k| k.parse::<usize>().ok().and_then(|i| v.get(i)).or_else(|| v.get(k)))
}

/// The example runs through the binary, writes its files, and reproduces expected.toml (1e-6;
/// COLLAR_REBASELINE=1 rewrites the values outside the tolerance).
#[test]
fn wing_gust_example_reproduces_its_expected_results() {
    let dir = tempfile::tempdir().unwrap();
    let case = root().join("examples/wing-gust/gust.toml");
    let out = collar(&["run", case.to_str().unwrap(), "--out", dir.path().to_str().unwrap()], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    for f in ["summary.json", "peaks.csv", "time_history.csv", "time_history.svg", "psd.csv", "psd.svg"] {
        assert!(dir.path().join(f).is_file(), "{f} missing");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    let path = root().join("examples/wing-gust/expected.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let expected: toml::Table = toml::from_str(&text).unwrap();
    let tol = expected["relative_tolerance"].as_float().unwrap();
    let rebaseline = std::env::var_os("COLLAR_REBASELINE").is_some();
    let mut new_text = text.clone();
    for (key, want) in expected["values"].as_table().unwrap() {
        let got = lookup(&s, key).and_then(serde_json::Value::as_f64).unwrap_or_else(|| panic!("{key} missing"));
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
    let check = collar(&["check", case.to_str().unwrap()], dir.path());
    assert!(check.status.success() && String::from_utf8_lossy(&check.stdout).contains(": ok"));
}

/// The worst gradient of every output and its peak are the maximum of a brute-force scan: each
/// gradient simulated on its own by `GustSystem::worst_gust` (the cached first-order-hold step),
/// equal to 1e-12.
#[test]
fn worst_gust_equals_a_brute_force_scan() {
    let case = example();
    let r = run_gust(&case).unwrap();
    let s = summary(&case, &r);
    let amplitude = |h: f64| case.amplitudes[case.gradients.iter().position(|g| *g == h).unwrap()];
    for (o, name) in r.model.names.iter().enumerate() {
        let (scan, worst) = r
            .model
            .system
            .worst_gust(o, &case.gradients, amplitude, case.speed, case.time_step, case.time_after)
            .unwrap();
        let peak = s["peak"][name].as_f64().unwrap();
        let scale = scan[worst].1.max(1e-30);
        assert!((peak - scan[worst].1).abs() <= 1e-12 * scale, "{name}: {peak} vs {}", scan[worst].1);
        if scan[worst].1 > 1e-9 {
            assert_eq!(worst_index(&r.peaks, o), worst, "{name}");
            assert_eq!(s["worst_gradient_m"][name].as_f64().unwrap(), case.gradients[worst]);
        }
    }
}

/// A very long gust (H = 3000 m, 100 s at 60 m/s, far below the first mode): the peak monitor
/// loads equal the static aeroelastic loads at α_g = U/V — `(K − q∞Q₀) u = q∞ Q_α α_g` with the
/// gust column at k = 0 as Q_α, box pressures of u and α_g carried to the grids and summed
/// outboard of each cut — within 1e-4 (measured 3e-6).
#[test]
fn long_gust_monitor_loads_equal_the_static_aeroelastic_loads() {
    let case = example();
    let m = gust_model(&case).unwrap();
    let (u, h) = (1.0, 3000.0);
    let g = OneMinusCosine { gradient: h, amplitude: u };
    let r = m.system.one_minus_cosine(&g, case.speed, 0.02, g.duration(case.speed)).unwrap();
    // Static solution.
    let n = case.modes.names.len();
    let p = pressures_with_gust(&case.lattice, &case.modes, case.mach, 0.0, m.gust_reference_x, case.options).unwrap();
    let nb = case.lattice.len();
    let cp = Mat::from_fn(nb, n + 1, |b, j| p[(b, j)].re);
    let generalized = Mat::from_fn(n, n + 1, |i, j| {
        (0..nb).map(|b| cp[(b, j)] * case.modes.load[(b, i)] * case.lattice.boxes[b].area).sum::<f64>()
    });
    let q0 = Mat::from_fn(n, n, |i, j| generalized[(i, j)]);
    let qa = Mat::from_fn(n, 1, |i, _| generalized[(i, n)]);
    let problem = StaticProblem::new(case.structure.stiffness().clone(), q0, qa).unwrap();
    let q = 0.5 * case.density * case.speed * case.speed;
    let alpha = u / case.speed;
    let disp = problem.solve_direct(q, alpha).unwrap();
    let delta_cp: Vec<f64> =
        (0..nb).map(|b| (0..n).map(|j| cp[(b, j)] * disp[(j, 0)]).sum::<f64>() + cp[(b, n)] * alpha).collect();
    let loads = aero_grid_loads(&case.lattice, &case.transfer, &delta_cp, q, 6 * case.model.grids.len()).unwrap();
    let first = n + 2 * case.grids.len();
    for (k, mo) in case.monitors.iter().enumerate() {
        let s = monitor_sum(&case.model, mo, &loads);
        for (c, idx) in [2, 3, 4].into_iter().enumerate() {
            let o = first + 3 * k + c;
            let peak = r.outputs[o].iter().copied().fold(0.0f64, |a, y| if y.abs() > a.abs() { y } else { a });
            let rel = (peak / s[idx] - 1.0).abs();
            eprintln!("{}: gust {peak:.6e}, static {:.6e}, relative {rel:.2e}", m.names[o], s[idx]);
            assert!(rel < 1e-4, "{}: {peak} vs static {}", m.names[o], s[idx]);
        }
    }
}

/// Turbulence on the example: the RMS of the root bending moment simulated for a random-phase
/// realization of the von Kármán spectrum (the same band, 0–30 Hz) equals the spectral RMS
/// ∫|H|² Φ dω within 5 % (sampling error of 400 s of response; measured 1.4 %).
#[test]
fn turbulence_rms_in_time_and_frequency_domain_agree_on_the_example() {
    let case = example();
    let m = gust_model(&case).unwrap();
    let o = m.names.iter().position(|n| n == "root_bending_n_m").unwrap();
    let vk = VonKarman { sigma: 1.0, scale_length: 762.0 };
    let (w_max, parts) = (2.0 * std::f64::consts::PI * 30.0, 3000);
    let omegas: Vec<f64> = (0..=parts).map(|i| w_max * i as f64 / parts as f64).collect();
    let spectral = m.system.turbulence(o, &vk, case.speed, &omegas);
    let dt = 0.004;
    let t: Vec<f64> = (0..100_000).map(|k| k as f64 * dt).collect();
    let w = vk.realize(case.speed, w_max, parts, 3, &t);
    let sim = m.system.simulate(&w, dt).unwrap();
    let y = &sim.outputs[o][2500..];
    let rms = (y.iter().map(|x| x * x).sum::<f64>() / y.len() as f64).sqrt();
    eprintln!("root bending RMS: time {rms:.5e}, spectral {:.5e}", spectral.rms);
    assert!((rms / spectral.rms - 1.0).abs() < 0.05, "time {rms} vs spectral {}", spectral.rms);
}

/// Bad input names the key: a gradient outside 9–107 m, a non-positive speed, an unknown grid
/// or monitor grid; a speed above flutter fails the run naming `analysis.speed_m_s`.
#[test]
fn bad_gust_input_is_refused_naming_the_key() {
    let text = std::fs::read_to_string(root().join("examples/wing-gust/gust.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(root().join("examples/wing-gust/wing.json"), dir.path().join("wing.json")).unwrap();
    let bad = [
        (
            "gradients_m = { start = 9.0, stop = 107.0, points = 8 }",
            "gradients_m = [5.0, 50.0]",
            "analysis.gradients_m",
        ),
        ("speed_m_s = 60.0", "speed_m_s = -3.0", "analysis.speed_m_s"),
        ("grids = [21]", "grids = [99]", "analysis.grids"),
        ("normal = [0.0, 1.0, 0.0]\n", "normal = [0.0, 1.0, 0.0]\ngrids = [77]\n", "analysis.monitors"),
    ];
    for (from, to, key) in bad {
        assert!(text.contains(from), "{from}");
        std::fs::write(dir.path().join("case.toml"), text.replacen(from, to, 1)).unwrap();
        let out = collar(&["check", "case.toml"], dir.path());
        assert!(!out.status.success());
        assert!(stderr(&out).contains(key), "{key}: {}", stderr(&out));
    }
    std::fs::write(dir.path().join("case.toml"), text.replacen("speed_m_s = 60.0", "speed_m_s = 400.0", 1)).unwrap();
    let out = collar(&["run", "case.toml", "--out", "out"], dir.path());
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("analysis.speed_m_s") && stderr(&out).contains("unstable"), "{}", stderr(&out));
}
