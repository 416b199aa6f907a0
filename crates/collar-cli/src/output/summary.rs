//! `summary.json`: the headline numbers under stable snake_case keys carrying their units.

use crate::case::Case;
use collar_analysis::flutter::{Crossing, CrossingKind, Divergence, FlutterSolution, RootPoint, Sweep};
use collar_core::c64;
use collar_core::conventions::{frequency_hz, reduced_frequency};
use serde_json::{Value, json};

/// Everything a run produced.
pub struct Results {
    /// One solution per method, in the order run.
    pub solutions: Vec<FlutterSolution>,
    /// The static divergence point.
    pub divergence: Option<Divergence>,
    /// Warnings of the run (beyond the solutions' own).
    pub warnings: Vec<String>,
}

fn kind_key(k: CrossingKind) -> &'static str {
    match k {
        CrossingKind::Flutter => "flutter",
        CrossingKind::Stabilizing => "stabilizing",
        CrossingKind::Divergence => "divergence",
    }
}

/// The eigenvector normalized so that its largest component is 1 (phase 0), per coordinate.
pub fn participation(shape: &[c64], names: &[String]) -> Vec<Value> {
    let big = shape.iter().copied().max_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap_or(c64::new(1.0, 0.0));
    let scale = if big.norm() > 0.0 { big.inv() } else { c64::new(1.0, 0.0) };
    shape
        .iter()
        .zip(names)
        .map(|(z, n)| {
            let v = z * scale;
            json!({"coordinate": n, "re": v.re, "im": v.im, "magnitude": v.norm(), "phase_deg": v.arg().to_degrees()})
        })
        .collect()
}

fn root_json(r: &RootPoint, la: f64) -> Value {
    json!({
        "speed_m_s": r.point.speed,
        "density_kg_m3": r.point.density,
        "dynamic_pressure_pa": r.point.dynamic_pressure(),
        "sigma_1_s": r.s.re,
        "omega_rad_s": r.s.im.abs(),
        "frequency_hz": frequency_hz(r.s),
        "reduced_frequency": reduced_frequency(r.s.im.abs(), la, r.point.speed),
    })
}

fn crossing_json(c: &Crossing, la: f64, names: &[String]) -> Value {
    let mut v = root_json(&c.root, la);
    let o = v.as_object_mut().expect("an object");
    o.insert("kind".into(), json!(kind_key(c.kind)));
    o.insert("mode".into(), json!(c.mode));
    o.insert("refined".into(), json!(c.refined));
    o.insert("eigenvector".into(), Value::Array(participation(&c.root.shape, names)));
    v
}

/// The summary document.
pub fn summary(case: &Case, results: &Results) -> Value {
    let la = case.aero.as_dyn().reference_length();
    let names = case.structure.names();
    let mut methods = serde_json::Map::new();
    for sol in &results.solutions {
        methods.insert(
            sol.method.key().into(),
            json!({
                "flutter": sol.flutter().map(|c| crossing_json(c, la, names)),
                "crossings": sol.crossings.iter().map(|c| crossing_json(c, la, names)).collect::<Vec<_>>(),
                "warnings": sol.warnings,
            }),
        );
    }
    let headline = results.solutions.iter().find_map(|s| {
        s.flutter().map(|c| {
            let mut v = crossing_json(c, la, names);
            v.as_object_mut().expect("an object").insert("method".into(), json!(s.method.key()));
            v
        })
    });
    let sweep = match &case.analysis.sweep {
        Sweep::Velocity { density, speeds } => json!({
            "swept": "speed_m_s", "density_kg_m3": density,
            "speed_m_s": [speeds[0], speeds[speeds.len() - 1]], "points": speeds.len(),
        }),
        Sweep::Density { speed, densities } => json!({
            "swept": "density_kg_m3", "speed_m_s": speed,
            "density_kg_m3": [densities[0], densities[densities.len() - 1]], "points": densities.len(),
        }),
    };
    let divergence = results.divergence.map(|d| {
        let mut v = json!({"dynamic_pressure_pa": d.dynamic_pressure, "within_sweep": d.within_sweep});
        let key = match case.analysis.sweep {
            Sweep::Velocity { .. } => "speed_m_s",
            Sweep::Density { .. } => "density_kg_m3",
        };
        v.as_object_mut().expect("an object").insert(key.into(), json!(d.parameter));
        v
    });
    let mut warnings = results.warnings.clone();
    for s in &results.solutions {
        warnings.extend(s.warnings.iter().map(|w| format!("{}: {w}", s.method.key())));
    }
    let rfa = match &case.aero {
        crate::case::AeroModel::Fitted { report, method, states, exact_at_k, .. } => json!({
            "method": method,
            "states": states,
            "lags": report.lags,
            "exact_at_k": exact_at_k,
            "overall_error": report.overall_error,
            "worst_entry_error": report.worst_entry_error(),
        }),
        _ => Value::Null,
    };
    json!({
        "collar_version": env!("CARGO_PKG_VERSION"),
        "rational_approximation": rfa,
        "title": case.title,
        "case_file": case.path.display().to_string(),
        "analysis": "flutter",
        "aerodynamics": case.aero.kind(),
        "mach": case.analysis.mach,
        "reference_length_m": la,
        "coordinates": names,
        "sweep": sweep,
        "flutter": headline,
        "divergence": divergence,
        "methods": methods,
        "warnings": warnings,
    })
}
