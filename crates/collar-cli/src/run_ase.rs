//! Running an aeroservoelastic case: open- and closed-loop root loci over the speed sweep, the
//! designed (or given) control law, loop-at-a-time margins and the time simulations.

use crate::case::{AseCase, AseLaw, AseLoop};
use crate::output::ase::{history_svg, phase_svg, root_locus_svg, vg_csv, vg_svg};
use crate::output::write_atomic;
use collar_analysis::ase::design::{PiDesignProblem, design_pi, stretched_target};
use collar_analysis::ase::frequency::{LoopMargins, loop_margins};
use collar_analysis::ase::simulate::{Simulation, simulate};
use collar_analysis::ase::sweep::{AseCrossing, AseSweep, sweep};
use collar_analysis::ase::{Controller, Lti};
use collar_core::flight::FlightPoint;
use faer::Mat;
use serde_json::{Map, Value, json};
use std::path::Path;

/// The results of an aeroservoelastic case.
pub struct AseResults {
    /// Open-loop sweep.
    pub open: AseSweep,
    /// Open-loop flutter speed, m/s.
    pub open_flutter_speed: f64,
    /// The analog law.
    pub law: Lti,
    /// The PI gains (D_P, D_I), when the law is a PI one.
    pub gains: Option<(Mat<f64>, Mat<f64>)>,
    /// The design's cost, when designed.
    pub design_cost: Option<f64>,
    /// Closed-loop sweep with the analog law.
    pub closed: AseSweep,
    /// Closed-loop sweep with the digital law.
    pub digital: Option<AseSweep>,
    /// Margins: (speed m/s, loop, margins per command).
    pub margins: Vec<(f64, AseLoop, Vec<LoopMargins>)>,
    /// Simulations: (speed m/s, result), in the case's order.
    pub simulations: Vec<(f64, Simulation)>,
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Run the case.
pub fn run_ase(case: &AseCase) -> Result<AseResults, String> {
    let m = &case.model;
    let v = &case.speeds;
    let open = sweep(m, &Controller::Open, case.density, v).map_err(err)?;
    let Some(f) = open.flutter() else {
        return Err(format!(
            "the open loop does not flutter between {} and {} m/s: extend the sweep",
            v[0],
            v[v.len() - 1]
        ));
    };
    let vf = f.speed;
    let (law, gains, design_cost) = match &case.controller {
        AseLaw::Fixed(f) => (f.0.clone(), f.1.clone(), None),
        AseLaw::Design(dz) => {
            let fb = f.structural.ok_or("the open-loop flutter root is not a structural branch")?;
            let g_open: Vec<Vec<f64>> = open.structural.iter().map(|&b| open.damping(b)).collect();
            let target = g_open
                .iter()
                .enumerate()
                .map(|(b, g)| if b == fb { stretched_target(v, g, dz.flutter_speed_factor) } else { g.clone() })
                .collect();
            let problem = PiDesignProblem {
                density: case.density,
                speeds: v.clone(),
                target,
                weights: vec![1.0; g_open.len()],
                gain_penalty: dz.gain_penalty,
                gain_scale: dz.gain_scale.clone(),
                bounds: dz.bounds.clone(),
                required_speed: dz.required_speed.unwrap_or(vf),
            };
            let d = design_pi(m, &problem, &dz.genetic).map_err(err)?;
            let law = d.law().map_err(err)?;
            (law, Some((d.proportional.clone(), d.integral.clone())), Some(d.optimum.cost))
        }
    };
    let analog = Controller::Analog(law.clone());
    let digital_law =
        case.digital.map(|(t, tau)| Controller::digital_from_analog(&law, t, tau)).transpose().map_err(err)?;
    let closed = sweep(m, &analog, case.density, v).map_err(err)?;
    let digital = digital_law.as_ref().map(|c| sweep(m, c, case.density, v)).transpose().map_err(err)?;

    let speed_of = |s: (f64, bool)| if s.1 { s.0 * vf } else { s.0 };
    let mut margin_speeds: Vec<f64> = case.margin_factors.iter().map(|f| f * vf).collect();
    for s in &case.simulations {
        let x = speed_of(s.speed);
        if !margin_speeds.iter().any(|y| (y - x).abs() <= 1e-9 * x) {
            margin_speeds.push(x);
        }
    }
    margin_speeds.sort_by(f64::total_cmp);
    // 0.1 … 3000 rad/s, log-spaced (a digital loop stops at its Nyquist frequency).
    let omegas: Vec<f64> = (0..=4000).map(|i| 0.1 * 30000f64.powf(i as f64 / 4000.0)).collect();
    let mut margins = Vec::new();
    for &s in &margin_speeds {
        let fp = FlightPoint { speed: s, density: case.density };
        margins.push((s, AseLoop::Analog, loop_margins(m, fp, &analog, &omegas).map_err(err)?));
        if let Some(c) = &digital_law {
            margins.push((s, AseLoop::Digital, loop_margins(m, fp, c, &omegas).map_err(err)?));
        }
    }
    let mut simulations = Vec::new();
    for s in &case.simulations {
        let speed = speed_of(s.speed);
        let fp = FlightPoint { speed, density: case.density };
        let c = match s.controller {
            AseLoop::Open => &Controller::Open,
            AseLoop::Analog => &analog,
            AseLoop::Digital => digital_law.as_ref().ok_or("a digital simulation needs [analysis.digital]")?,
        };
        let r = simulate(m, fp, c, &s.options).map_err(|e| format!("simulation `{}`: {e}", s.name))?;
        simulations.push((speed, r));
    }
    Ok(AseResults { open_flutter_speed: vf, open, law, gains, design_cost, closed, digital, margins, simulations })
}

fn crossing(c: Option<&AseCrossing>) -> Value {
    match c {
        Some(c) => json!({
            "speed_m_s": c.speed,
            "frequency_hz": c.frequency_hz,
            "dynamic_pressure_pa": c.dynamic_pressure,
            "structural_branch": c.structural.map(|b| b + 1),
        }),
        None => Value::Null,
    }
}

fn loop_json(s: &AseSweep) -> Value {
    json!({
        "flutter": crossing(s.flutter()),
        "stable_through_sweep": s.flutter().is_none() && s.unstable_at_start.is_empty(),
        "unstable_at_first_speed": !s.unstable_at_start.is_empty(),
    })
}

fn rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

/// Early and late windows of a simulation, s: min(0.5 s, duration / 4).
pub fn window(duration: f64) -> f64 {
    0.5f64.min(0.25 * duration)
}

fn peak(s: &Simulation, coordinate: usize, from: f64, to: f64) -> f64 {
    s.time
        .iter()
        .zip(&s.q)
        .filter(|(t, _)| **t >= from && **t <= to)
        .map(|(_, q)| q[coordinate].abs())
        .fold(0.0, f64::max)
}

/// The summary of a run.
pub fn summary(case: &AseCase, r: &AseResults) -> Value {
    let names = case.model.structure().names();
    let vf = r.open_flutter_speed;
    let vc = r.closed.flutter().map(|c| c.speed);
    let act = &case.model.actuators()[0];
    let mut s = json!({
        "title": case.title,
        "analysis": "aeroservoelastic",
        "coordinates": names,
        "sensors": case.model.sensors().iter().map(|x| x.name.clone()).collect::<Vec<_>>(),
        "actuator": act.name,
        "density_kg_m3": case.density,
        "mach": case.mach,
        "sweep_speeds_m_s": [case.speeds[0], case.speeds[case.speeds.len() - 1]],
        "open_loop": loop_json(&r.open),
        "closed_loop": loop_json(&r.closed),
        "flutter_speed_increase": vc.map(|v| v / vf),
    });
    if let (Some(dg), Some((t, tau))) = (&r.digital, case.digital) {
        let mut j = loop_json(dg);
        j["sample_time_s"] = json!(t);
        j["delay_s"] = json!(tau);
        j["flutter_speed_increase"] = json!(dg.flutter().map(|c| c.speed / vf));
        s["digital"] = j;
    }
    s["gains"] = match &r.gains {
        Some((p, i)) => json!({
            "proportional": rows(p),
            "integral": rows(i),
            "designed": r.design_cost.is_some(),
            "design_cost": r.design_cost,
        }),
        None => json!({ "transfer_function": true }),
    };
    let mut margins = Vec::new();
    for (speed, lp, lm) in &r.margins {
        let loops: Vec<Value> = lm
            .iter()
            .map(|l| {
                let gm: Vec<Value> =
                    l.gain_margins.iter().map(|g| json!({"db": g.value, "omega_rad_s": g.omega})).collect();
                let pm: Vec<Value> =
                    l.phase_margins.iter().map(|g| json!({"deg": g.value, "omega_rad_s": g.omega})).collect();
                let min_gm = l.gain_margins.iter().min_by(|a, b| a.value.abs().total_cmp(&b.value.abs()));
                let min_pm = l.phase_margins.iter().min_by(|a, b| a.value.abs().total_cmp(&b.value.abs()));
                json!({
                    "input": case.model.actuators()[l.input].name,
                    "gain_margins": gm,
                    "phase_margins": pm,
                    "smallest_gain_margin_db": min_gm.map(|g| g.value),
                    "smallest_gain_margin_omega_rad_s": min_gm.map(|g| g.omega),
                    "smallest_phase_margin_deg": min_pm.map(|g| g.value),
                    "smallest_phase_margin_omega_rad_s": min_pm.map(|g| g.omega),
                })
            })
            .collect();
        margins.push(json!({
            "speed_m_s": speed,
            "speed_factor": speed / vf,
            "controller": lp.key(),
            "loops": loops,
        }));
    }
    s["margins"] = json!(margins);
    let mut sims = Map::new();
    let limit = act.position_limit;
    for (spec, (speed, sim)) in case.simulations.iter().zip(&r.simulations) {
        let dur = spec.options.duration;
        let w = window(dur);
        let t_end = sim.time.last().copied().unwrap_or(0.0);
        let mut early = Map::new();
        let mut late = Map::new();
        for (k, n) in names.iter().enumerate() {
            early.insert(n.clone(), json!(peak(sim, k, 0.0, w)));
            late.insert(n.clone(), json!(peak(sim, k, dur - w, dur)));
        }
        let max_delta = sim.delta.iter().map(|d| d[0].abs()).fold(0.0, f64::max);
        let saturation =
            limit.and_then(|l| sim.time.iter().zip(&sim.delta).find(|(_, d)| d[0].abs() >= 0.999 * l).map(|(t, _)| *t));
        let saturated_s = limit.map(|l| {
            let dt = spec.options.output_step;
            sim.delta.iter().filter(|d| d[0].abs() >= 0.999 * l).count() as f64 * dt
        });
        sims.insert(
            spec.name.clone(),
            json!({
                "speed_m_s": speed,
                "speed_factor": speed / vf,
                "controller": spec.controller.key(),
                "duration_s": dur,
                "end_time_s": t_end,
                "diverged": sim.diverged,
                "window_s": w,
                "peak_early": early,
                "peak_late": late,
                "max_delta_rad": max_delta,
                "first_saturation_s": saturation,
                "time_saturated_s": saturated_s,
                "evaluations": sim.evaluations,
            }),
        );
    }
    s["simulations"] = Value::Object(sims);
    s
}

/// One simulation as CSV text.
fn simulation_csv(case: &AseCase, sim: &Simulation) -> String {
    let names = case.model.structure().names();
    let acts: Vec<&str> = case.model.actuators().iter().map(|a| a.name.as_str()).collect();
    let sens: Vec<&str> = case.model.sensors().iter().map(|s| s.name.as_str()).collect();
    let mut head = vec!["time_s".to_string()];
    head.extend(names.iter().map(|n| format!("q_{n}")));
    head.extend(names.iter().map(|n| format!("q_dot_{n}")));
    head.extend(acts.iter().map(|n| format!("delta_{n}_rad")));
    head.extend(acts.iter().map(|n| format!("delta_dot_{n}_rad_s")));
    head.extend(acts.iter().map(|n| format!("command_{n}_rad")));
    head.extend(sens.iter().map(|n| format!("sensor_{n}")));
    head.push("energy_j".into());
    let mut out = head.join(",");
    out.push('\n');
    for k in 0..sim.time.len() {
        let mut row = vec![format!("{:.6e}", sim.time[k])];
        for v in [&sim.q[k], &sim.q_dot[k], &sim.delta[k], &sim.delta_dot[k], &sim.command[k], &sim.sensors[k]] {
            row.extend(v.iter().map(|x| format!("{x:.9e}")));
        }
        row.push(format!("{:.9e}", sim.energy[k]));
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// Write the results into `out`: summary.json, vg-open/closed(/digital).csv/.svg,
/// root-locus.svg, `<simulation>.csv/.svg` and `<simulation>-phase.svg` (phase portraits).
pub fn write_ase(case: &AseCase, r: &AseResults, out: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(out)?;
    let io = |e: String| std::io::Error::other(e);
    let s = serde_json::to_string_pretty(&summary(case, r)).map_err(std::io::Error::other)?;
    write_atomic(&out.join("summary.json"), s.as_bytes())?;
    let title = if case.title.is_empty() { case.path.display().to_string() } else { case.title.clone() };
    let mut loops = vec![("open", "open loop", &r.open), ("closed", "closed loop (analog)", &r.closed)];
    if let Some(dg) = &r.digital {
        loops.push(("digital", "closed loop (digital)", dg));
    }
    for (stem, what, sw) in &loops {
        write_atomic(&out.join(format!("vg-{stem}.csv")), vg_csv(sw).as_bytes())?;
        let svg = vg_svg(sw, &format!("{title}: {what}")).map_err(io)?;
        write_atomic(&out.join(format!("vg-{stem}.svg")), svg.as_bytes())?;
    }
    let locus: Vec<(&str, &AseSweep)> = loops.iter().map(|(_, w, s)| (*w, *s)).collect();
    write_atomic(&out.join("root-locus.svg"), root_locus_svg(&locus, &title).map_err(io)?.as_bytes())?;
    for (spec, (speed, sim)) in case.simulations.iter().zip(&r.simulations) {
        write_atomic(&out.join(format!("{}.csv", spec.name)), simulation_csv(case, sim).as_bytes())?;
        let t = format!(
            "{}: {} loop at V = {speed:.2} m/s{}",
            spec.name,
            spec.controller.key(),
            if sim.diverged { " (diverged)" } else { "" }
        );
        let svg = history_svg(case, sim, &t).map_err(io)?;
        write_atomic(&out.join(format!("{}.svg", spec.name)), svg.as_bytes())?;
        let svg = phase_svg(case, sim, &format!("{t}: phase portraits")).map_err(io)?;
        write_atomic(&out.join(format!("{}-phase.svg", spec.name)), svg.as_bytes())?;
    }
    Ok(())
}
