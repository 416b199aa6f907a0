//! `[analysis] kind = "aeroservoelastic"`: a pitch–plunge structure with quasi-steady derivative
//! aerodynamics and its control column, the actuator, the sensors, the control law, the digital
//! implementation and the simulations.

use super::{Diagnostics, RawStructure, STRUCTURE_KINDS, kind_of, section, validate_structure, validate_sweep};
use crate::case::schema::*;
use crate::case::{AseCase, AseDesign, AseLaw, AseLoop, AseSimulation, CaseError, Loaded};
use collar_analysis::ase::simulate::{Integrator, SimulationOptions};
use collar_analysis::ase::{Actuator, AseModel, ControlAero, Lti, Measured, Sensor};
use collar_analysis::flutter::Sweep;
use collar_analysis::optimize::GeneticOptions;
use collar_core::aero::RationalGaf;
use faer::Mat;
use std::path::Path;
use toml::Spanned;
use toml::de::DeValue;

fn finite_positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// Build an aeroservoelastic case.
pub(super) fn build_ase(
    d: &mut Diagnostics<'_>,
    base: &Path,
    path: &Path,
    top: RawTop,
    sections: [Option<&Spanned<DeValue<'_>>>; 3],
) -> Option<Loaded> {
    let [structure, aero, analysis] = sections;
    for (name, s) in [("structure", structure), ("aero", aero)] {
        if s.is_none() {
            d.errors.push(CaseError {
                key: name.into(),
                span: None,
                message: format!("the case has no [{name}] section"),
            });
        }
    }
    let a: Option<RawAse> = analysis.and_then(|v| section(d, "analysis", v));
    let raw_structure = structure.and_then(|v| {
        let kind = kind_of(d, "structure", v, &STRUCTURE_KINDS)?;
        match kind {
            "matrices" => Some(RawStructure::Matrices(section(d, "structure", v)?)),
            "typical-section" => Some(RawStructure::TypicalSection(section(d, "structure", v)?)),
            other => {
                d.at(
                    "structure.kind",
                    format!("an aeroservoelastic case needs a \"matrices\" or \"typical-section\" structure, not \"{other}\""),
                );
                None
            }
        }
    });
    let raw_aero: Option<RawDerivatives> = aero.and_then(|v| {
        let kind = kind_of(d, "aero", v, &super::AERO_KINDS)?;
        if kind != "quasi-steady-derivatives" {
            d.at(
                "aero.kind",
                format!("an aeroservoelastic case needs \"quasi-steady-derivatives\" aerodynamics (the control column), not \"{kind}\""),
            );
            return None;
        }
        section(d, "aero", v)
    });
    let a = a?;
    let sweep = validate_sweep(d, &a.sweep);
    let (density, speeds) = match sweep {
        Some(Sweep::Velocity { density, ref speeds }) => (Some(density), Some(speeds.clone())),
        Some(Sweep::Density { .. }) => {
            d.at("analysis.sweep", "an aeroservoelastic case sweeps the speed at a fixed density");
            (None, None)
        }
        None => (None, None),
    };
    let structure = raw_structure.and_then(|s| validate_structure(d, base, &s, sweep.as_ref())).map(|s| s.0);
    let n = structure.as_ref().map(|s| s.size());
    if let Some(n) = n
        && n != 2
    {
        d.at(
            "structure",
            format!("quasi-steady derivatives need two coordinates (plunge, pitch); the structure has {n}"),
        );
    }
    let names: Vec<String> = structure.as_ref().map(|s| s.names().to_vec()).unwrap_or_default();
    let control = raw_aero.as_ref().and_then(|r| control_aero(d, r));

    // Actuator.
    let act = &a.actuator;
    let mut ok = true;
    if !finite_positive(act.natural_frequency_rad_s) {
        d.at(
            "analysis.actuator.natural_frequency_rad_s",
            format!("expected ω_n > 0 rad/s, got {}", act.natural_frequency_rad_s),
        );
        ok = false;
    }
    if !finite_positive(act.damping_ratio) {
        d.at("analysis.actuator.damping_ratio", format!("expected ζ > 0, got {}", act.damping_ratio));
        ok = false;
    }
    for (key, v, unit) in
        [("position_limit_rad", act.position_limit_rad, "rad"), ("rate_limit_rad_s", act.rate_limit_rad_s, "rad/s")]
    {
        if let Some(v) = v
            && !finite_positive(v)
        {
            d.at(&format!("analysis.actuator.{key}"), format!("expected a limit > 0 {unit}, got {v}"));
            ok = false;
        }
    }
    let inertia = match (&act.control_inertia_kg_m, n) {
        (Some(v), Some(n)) if v.len() != n || v.iter().any(|x| !x.is_finite()) => {
            d.at(
                "analysis.actuator.control_inertia_kg_m",
                format!("expected {n} finite values (one per generalized coordinate), got {}", v.len()),
            );
            None
        }
        (Some(v), _) => Some(v.clone()),
        (None, n) => n.map(|n| vec![0.0; n]),
    };
    let actuator = if ok {
        Actuator::second_order(&act.name, act.natural_frequency_rad_s, act.damping_ratio)
            .and_then(|x| x.with_limits(act.position_limit_rad, act.rate_limit_rad_s))
            .map_err(|e| d.at("analysis.actuator", e.to_string()))
            .ok()
    } else {
        None
    };

    // Sensors.
    let sensors = sensors(d, &a.sensors, &names, n);
    let ny = a.sensors.len();
    let controller = controller(d, &a.controller, ny);
    let digital = a.digital.as_ref().and_then(|g| {
        if !finite_positive(g.sample_time_s) {
            d.at("analysis.digital.sample_time_s", format!("expected a sample time > 0 s, got {}", g.sample_time_s));
            return None;
        }
        if !(g.delay_s.is_finite() && (0.0..=g.sample_time_s).contains(&g.delay_s)) {
            d.at(
                "analysis.digital.delay_s",
                format!(
                    "the computational delay must be in [0, sample_time_s] = [0, {}] s, got {} s",
                    g.sample_time_s, g.delay_s
                ),
            );
            return None;
        }
        Some((g.sample_time_s, g.delay_s))
    });
    if let Some(x) = a.margin_speed_factors.iter().find(|x| !finite_positive(**x)) {
        d.at("analysis.margin_speed_factors", format!("expected factors > 0 of the flutter speed, got {x}"));
    }
    if let Some(m) = a.mach
        && !(m.is_finite() && m >= 0.0)
    {
        d.at("analysis.mach", format!("the Mach number must be finite and ≥ 0, got {m}"));
    }
    let simulations = simulations(d, &a.simulations, n, a.digital.is_some());

    let (structure, control, actuator, inertia, sensors, controller, simulations) =
        (structure?, control?, actuator?, inertia?, sensors?, controller?, simulations?);
    let (density, speeds) = (density?, speeds?);
    if !d.errors.is_empty() {
        return None;
    }
    let model =
        AseModel::new(structure, control, Mat::from_fn(inertia.len(), 1, |r, _| inertia[r]), vec![actuator], sensors)
            .map_err(|e| d.at("analysis", e.to_string()))
            .ok()?;
    Some(Loaded::Ase(Box::new(AseCase {
        path: path.to_path_buf(),
        title: top.title,
        model,
        mach: a.mach,
        density,
        speeds,
        controller,
        digital,
        margin_factors: a.margin_speed_factors.clone(),
        simulations,
    })))
}

/// The quasi-steady aerodynamics with the control column (one surface).
fn control_aero(d: &mut Diagnostics<'_>, r: &RawDerivatives) -> Option<ControlAero> {
    let mut ok = super::positive(d, "aero.chord_m", r.chord_m, "the chord");
    ok &= super::positive(d, "aero.area_m2", r.area_m2, "the area");
    if !ok {
        return None;
    }
    let sd = super::derivatives(r);
    let qs = sd.model().map_err(|e| d.at("aero", e.to_string())).ok()?;
    if qs.control.0.iter().chain(&qs.control.1).all(|v| *v == 0.0) {
        d.at(
            "aero.cl_delta",
            "the control column is zero: give `cl_delta` and/or `cm_delta` (or their rate derivatives)",
        );
        return None;
    }
    let g = qs.aero.gaf_rational();
    let ext = |a: &Mat<f64>, col: &[f64]| Mat::from_fn(2, 3, |r, c| if c < 2 { a[(r, c)] } else { col[r] });
    let gaf = RationalGaf {
        a0: ext(&g.a0, &qs.control.0),
        a1: ext(&g.a1, &qs.control.1),
        a2: ext(&g.a2, &[0.0, 0.0]),
        lags: vec![],
    };
    Some(ControlAero { gaf, reference_length: r.chord_m / 2.0 })
}

fn sensors(d: &mut Diagnostics<'_>, raw: &[RawSensor], names: &[String], n: Option<usize>) -> Option<Vec<Sensor>> {
    if raw.is_empty() {
        d.at("analysis.sensors", "an aeroservoelastic case needs at least one `[[analysis.sensors]]`");
        return None;
    }
    let mut out = Vec::new();
    let mut ok = true;
    for (i, s) in raw.iter().enumerate() {
        if raw[..i].iter().any(|o| o.name == s.name) {
            d.at("analysis.sensors", format!("sensor `{}` is listed twice", s.name));
            ok = false;
        }
        let measured = match s.measure {
            RawMeasure::Displacement => Measured::Displacement,
            RawMeasure::Velocity => Measured::Velocity,
            RawMeasure::Acceleration => Measured::Acceleration,
        };
        let row = match (&s.coordinate, &s.row) {
            (Some(c), None) => match names.iter().position(|x| x == c) {
                Some(k) => Some((0..names.len()).map(|j| f64::from(u8::from(j == k))).collect::<Vec<f64>>()),
                None => {
                    if n.is_some() {
                        d.at(
                            "analysis.sensors",
                            format!(
                                "sensor `{}`: `coordinate` \"{c}\" is not a coordinate of the structure ({})",
                                s.name,
                                names.iter().map(|x| format!("\"{x}\"")).collect::<Vec<_>>().join(", ")
                            ),
                        );
                    }
                    None
                }
            },
            (None, Some(r)) => match n {
                Some(n) if r.len() != n || r.iter().any(|v| !v.is_finite()) => {
                    d.at(
                        "analysis.sensors",
                        format!(
                            "sensor `{}`: `row` needs {n} finite entries (one per coordinate), got {}",
                            s.name,
                            r.len()
                        ),
                    );
                    None
                }
                _ => Some(r.clone()),
            },
            _ => {
                d.at("analysis.sensors", format!("sensor `{}`: give exactly one of `coordinate` and `row`", s.name));
                None
            }
        };
        match row {
            Some(row) => out.push(Sensor { name: s.name.clone(), row, measured }),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

fn gain_matrix(d: &mut Diagnostics<'_>, key: &str, m: &Option<Vec<Vec<f64>>>, ny: usize) -> Option<Mat<f64>> {
    let Some(rows) = m else {
        d.at(key, "a \"pi\" controller needs `proportional` and `integral` (commands × sensors)");
        return None;
    };
    if rows.len() != 1 || rows.iter().any(|r| r.len() != ny) || rows.iter().flatten().any(|v| !v.is_finite()) {
        d.at(
            key,
            format!(
                "expected a 1 × {ny} matrix (1 command × {ny} sensors) of finite gains, got {} row(s) of {:?} entries",
                rows.len(),
                rows.iter().map(Vec::len).collect::<Vec<_>>()
            ),
        );
        return None;
    }
    Some(Mat::from_fn(1, ny, |i, j| rows[i][j]))
}

fn controller(d: &mut Diagnostics<'_>, c: &RawController, ny: usize) -> Option<AseLaw> {
    let k = "analysis.controller";
    let present = [
        ("proportional", c.proportional.is_some(), RawControllerKind::Pi),
        ("integral", c.integral.is_some(), RawControllerKind::Pi),
        ("numerator", c.numerator.is_some(), RawControllerKind::TransferFunction),
        ("denominator", c.denominator.is_some(), RawControllerKind::TransferFunction),
        ("design", c.design.is_some(), RawControllerKind::PiDesign),
    ];
    let kind_name = |k: RawControllerKind| match k {
        RawControllerKind::Pi => "pi",
        RawControllerKind::TransferFunction => "transfer-function",
        RawControllerKind::PiDesign => "pi-design",
    };
    let mut ok = true;
    for (key, given, kind) in present {
        if given && kind != c.kind {
            d.at(
                &format!("{k}.{key}"),
                format!("`{key}` belongs to a \"{}\" controller, not \"{}\"", kind_name(kind), kind_name(c.kind)),
            );
            ok = false;
        }
    }
    match c.kind {
        RawControllerKind::Pi => {
            let p = gain_matrix(d, &format!("{k}.proportional"), &c.proportional, ny);
            let i = gain_matrix(d, &format!("{k}.integral"), &c.integral, ny);
            let (p, i) = (p?, i?);
            let law = Lti::proportional_integral(&p, &i).map_err(|e| d.at(k, e.to_string())).ok()?;
            ok.then_some(AseLaw::Fixed(Box::new((law, Some((p, i))))))
        }
        RawControllerKind::TransferFunction => {
            let (Some(num), Some(den)) = (&c.numerator, &c.denominator) else {
                d.at(k, "a \"transfer-function\" controller needs `numerator` and `denominator`");
                return None;
            };
            if ny != 1 {
                d.at(k, format!("a \"transfer-function\" controller is single-input: give one sensor, not {ny}"));
                return None;
            }
            let law =
                Lti::transfer_function(num, den).map_err(|e| d.at(&format!("{k}.denominator"), e.to_string())).ok()?;
            ok.then_some(AseLaw::Fixed(Box::new((law, None))))
        }
        RawControllerKind::PiDesign => {
            let Some(g) = &c.design else {
                d.at(k, "a \"pi-design\" controller needs `[analysis.controller.design]`");
                return None;
            };
            let k = "analysis.controller.design";
            let nvar = 2 * ny;
            if !(g.flutter_speed_factor.is_finite() && g.flutter_speed_factor > 1.0) {
                d.at(
                    &format!("{k}.flutter_speed_factor"),
                    format!("expected a stretch > 1, got {}", g.flutter_speed_factor),
                );
                ok = false;
            }
            if g.population < 4 {
                d.at(&format!("{k}.population"), format!("expected a population ≥ 4, got {}", g.population));
                ok = false;
            }
            if g.generations == 0 {
                d.at(&format!("{k}.generations"), "expected at least one generation");
                ok = false;
            }
            if g.gain_bounds.len() != nvar {
                d.at(
                    &format!("{k}.gain_bounds"),
                    format!(
                        "1 command × {ny} sensors give {nvar} gains (D_P, then D_I): expected {nvar} bounds, got {}",
                        g.gain_bounds.len()
                    ),
                );
                ok = false;
            } else if let Some(b) =
                g.gain_bounds.iter().find(|b| !(b[0].is_finite() && b[1].is_finite() && b[0] < b[1]))
            {
                d.at(
                    &format!("{k}.gain_bounds"),
                    format!("each bound must be [lower, upper] with lower < upper, got {b:?}"),
                );
                ok = false;
            }
            let scale = g.gain_scale.clone().unwrap_or_else(|| vec![1.0; nvar]);
            if scale.len() != nvar || scale.iter().any(|s| !finite_positive(*s)) {
                d.at(&format!("{k}.gain_scale"), format!("expected {nvar} scales > 0, got {scale:?}"));
                ok = false;
            }
            if !(g.gain_penalty.is_finite() && g.gain_penalty >= 0.0) {
                d.at(&format!("{k}.gain_penalty"), format!("expected a penalty ≥ 0, got {}", g.gain_penalty));
                ok = false;
            }
            if let Some(v) = g.required_speed_m_s
                && !finite_positive(v)
            {
                d.at(&format!("{k}.required_speed_m_s"), format!("expected a speed > 0 m/s, got {v}"));
                ok = false;
            }
            let genetic = GeneticOptions {
                population: g.population,
                generations: g.generations,
                seed: g.seed,
                ..Default::default()
            };
            ok.then(|| {
                AseLaw::Design(AseDesign {
                    flutter_speed_factor: g.flutter_speed_factor,
                    bounds: g.gain_bounds.clone(),
                    gain_scale: scale,
                    gain_penalty: g.gain_penalty,
                    required_speed: g.required_speed_m_s,
                    genetic,
                })
            })
        }
    }
}

fn simulations(
    d: &mut Diagnostics<'_>,
    raw: &[RawSimulation],
    n: Option<usize>,
    digital: bool,
) -> Option<Vec<AseSimulation>> {
    let k = "analysis.simulations";
    let mut out = Vec::new();
    let mut ok = true;
    for (i, s) in raw.iter().enumerate() {
        let mut bad = |d: &mut Diagnostics<'_>, msg: String| {
            d.at(k, format!("simulation `{}`: {msg}", s.name));
            ok = false;
        };
        if s.name.is_empty() || !s.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
            bad(d, "`name` must be non-empty letters, digits, `-` or `_` (it names the output files)".into());
        }
        if raw[..i].iter().any(|o| o.name == s.name) {
            bad(d, "the name is used twice".into());
        }
        let speed = match (s.speed_m_s, s.speed_factor) {
            (Some(v), None) if finite_positive(v) => Some((v, false)),
            (None, Some(f)) if finite_positive(f) => Some((f, true)),
            (Some(v), None) | (None, Some(v)) => {
                bad(d, format!("`speed_m_s` / `speed_factor` must be > 0, got {v}"));
                None
            }
            _ => {
                bad(d, "give exactly one of `speed_m_s` and `speed_factor`".into());
                None
            }
        };
        if !finite_positive(s.duration_s) {
            bad(d, format!("`duration_s` must be > 0 s, got {}", s.duration_s));
        }
        if !(finite_positive(s.output_step_s) && s.output_step_s <= s.duration_s) {
            bad(d, format!("`output_step_s` must be in (0, duration_s], got {}", s.output_step_s));
        }
        if !finite_positive(s.divergence_bound) {
            bad(d, format!("`divergence_bound` must be > 0, got {}", s.divergence_bound));
        }
        for (key, v) in [("initial_q", &s.initial_q), ("initial_q_dot", &s.initial_q_dot)] {
            if let (Some(v), Some(n)) = (v, n)
                && (v.len() != n || v.iter().any(|x| !x.is_finite()))
            {
                bad(d, format!("`{key}` needs {n} finite values (one per coordinate), got {}", v.len()));
            }
        }
        if s.controller == RawLoop::Digital && !digital {
            bad(d, "`controller = \"digital\"` needs `[analysis.digital]`".into());
        }
        let options = SimulationOptions {
            duration: s.duration_s,
            output_step: s.output_step_s,
            integrator: match s.integrator {
                RawIntegrator::Explicit => Integrator::Explicit,
                RawIntegrator::Implicit => Integrator::Implicit,
            },
            initial_q: s.initial_q.clone().unwrap_or_default(),
            initial_q_dot: s.initial_q_dot.clone().unwrap_or_default(),
            divergence_bound: s.divergence_bound,
            ..Default::default()
        };
        let controller = match s.controller {
            RawLoop::Open => AseLoop::Open,
            RawLoop::Analog => AseLoop::Analog,
            RawLoop::Digital => AseLoop::Digital,
        };
        if let Some(speed) = speed {
            out.push(AseSimulation { name: s.name.clone(), speed, controller, options });
        }
    }
    ok.then_some(out)
}
