//! Running a gust case: the lagged aeroelastic system, the CS-25 gradient sweep, turbulence.
//!
//! The doublet lattice gives, per tabulated k, the lifting pressures of every mode and of a unit
//! gust (reference: the most upstream leading edge). From them: the GAF `Q_hh(ik)`, the gust
//! column `Q_hg(ik)`, and the aerodynamic loads at the monitoring stations per mode and per gust
//! (box forces → splines → grid loads → sum outboard of the cut, as the trim's monitors). All are
//! fitted by Roger's form with the same lags (gust columns lag-only, everything exact at k = 0);
//! the inertial part of a monitor load is `−S M Φ q̈`.

use crate::case::GustCase;
use crate::output::write_atomic;
use crate::run_trim::{aero_grid_loads, monitor_sum};
use collar_aero::lattice::gaf::pressures_with_gust;
use collar_analysis::gust::{GustOutputs, GustSystem, OneMinusCosine, RationalGust, SpectralResponse, TimeHistory};
use collar_core::aero::RationalGaf;
use collar_core::linalg::CMat;
use collar_rom::rfa::{default_lags, roger_matrices};
use collar_structure::fe::assembly::multiply;
use faer::{Mat, c64};
use plotters::prelude::*;
use serde_json::{Map, Value, json};
use std::path::Path;

/// The monitor load components: (index in the force/moment 6-vector, name suffix).
const COMPONENTS: [(usize, &str); 3] = [(2, "shear_n"), (3, "bending_n_m"), (4, "torsion_n_m")];

/// The state-space gust model of a case and how well its fits are.
pub struct GustModel {
    /// The system (outputs: coordinates, grid displacements, grid accelerations, monitor loads).
    pub system: GustSystem,
    /// Output names (snake_case, with unit suffix where they have one).
    pub names: Vec<String>,
    /// The lag roots.
    pub lags: Vec<f64>,
    /// Largest per-entry relative error of the Q_hh fit over the table.
    pub motion_fit_error: f64,
    /// Largest per-entry relative error of the gust column fit.
    pub gust_fit_error: f64,
    /// x of the gust reference (the most upstream leading edge), m.
    pub gust_reference_x: f64,
}

/// The results of a gust case.
pub struct GustResults {
    /// The model.
    pub model: GustModel,
    /// Per gradient: the peak |y| of every output.
    pub peaks: Vec<Vec<f64>>,
    /// The time history of the gradient worst for the headline output.
    pub history: TimeHistory,
    /// Which output the history is the worst for, and that gradient's index.
    pub headline: (usize, usize),
    /// Turbulence: per output.
    pub turbulence: Option<Vec<SpectralResponse>>,
}

fn max_entry(m: &Mat<f64>) -> f64 {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| (i, j))).map(|(i, j)| m[(i, j)]).fold(0.0, f64::max)
}

/// Build the lagged gust system of a case.
pub fn gust_model(case: &GustCase) -> Result<GustModel, String> {
    let lattice = &case.lattice;
    let n = case.modes.names.len();
    let nb = lattice.len();
    let dofs = 6 * case.model.grids.len();
    let x0 = lattice.boxes.iter().map(|b| b.load_point.x - 0.25 * b.chord).fold(f64::INFINITY, f64::min);
    let ks = &case.reduced_frequencies;
    let nm = 3 * case.monitors.len();
    let (mut hh, mut hg, mut lh, mut lg) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for &k in ks {
        let p = pressures_with_gust(lattice, &case.modes, case.mach, k, x0, case.options).map_err(|e| e.to_string())?;
        let h = Mat::from_fn(n, n + 1, |i, j| {
            (0..nb).map(|b| p[(b, j)] * (case.modes.load[(b, i)] * lattice.boxes[b].area)).sum::<c64>()
        });
        hh.push(Mat::from_fn(n, n, |i, j| h[(i, j)]));
        hg.push(Mat::from_fn(n, 1, |i, _| h[(i, n)]));
        let mut loads = CMat::zeros(nm, n + 1);
        for j in 0..=n {
            let re: Vec<f64> = (0..nb).map(|b| p[(b, j)].re).collect();
            let im: Vec<f64> = (0..nb).map(|b| p[(b, j)].im).collect();
            let (gr, gi) = (
                aero_grid_loads(lattice, &case.transfer, &re, 1.0, dofs)?,
                aero_grid_loads(lattice, &case.transfer, &im, 1.0, dofs)?,
            );
            for (m, mo) in case.monitors.iter().enumerate() {
                let (sr, si) = (monitor_sum(&case.model, mo, &gr), monitor_sum(&case.model, mo, &gi));
                for (c, (idx, _)) in COMPONENTS.iter().enumerate() {
                    loads[(3 * m + c, j)] = c64::new(sr[*idx], si[*idx]);
                }
            }
        }
        lh.push(Mat::from_fn(nm, n, |i, j| loads[(i, j)]));
        lg.push(Mat::from_fn(nm, 1, |i, _| loads[(i, n)]));
    }
    let k_max = ks.iter().copied().fold(0.0, f64::max);
    let lags = default_lags(k_max.max(1e-3), case.lag_count);
    let e = |e: collar_rom::rfa::RfaError| e.to_string();
    let motion = roger_matrices(ks, &hh, &lags, true, true).map_err(e)?;
    let gust = roger_matrices(ks, &hg, &lags, true, false).map_err(e)?;
    let motion_fit_error = max_entry(&motion.entry_error(ks, &hh));
    let gust_fit_error = max_entry(&gust.entry_error(ks, &hg));
    let aero = RationalGaf { a0: motion.a0, a1: motion.a1, a2: motion.a2, lags: motion.lags };
    let gust = RationalGust { g0: gust.a0, lags: gust.lags };

    // Outputs: coordinates, grid z, grid z acceleration, monitor loads.
    let ng = case.grids.len();
    let p = n + 2 * ng + nm;
    let mut names: Vec<String> = case.modes.names.clone();
    let mut outputs = GustOutputs::coordinates(p, &lags, &lags);
    let zero = |r: usize, c: usize| Mat::<f64>::zeros(r, c);
    outputs.displacement = zero(p, n);
    outputs.acceleration = zero(p, n);
    outputs.aerodynamic = RationalGaf {
        a0: zero(p, n),
        a1: zero(p, n),
        a2: zero(p, n),
        lags: lags.iter().map(|&b| (b, zero(p, n))).collect(),
    };
    for i in 0..n {
        outputs.displacement[(i, i)] = 1.0;
    }
    for (g, &grid) in case.grids.iter().enumerate() {
        let id = case.model.grids[grid].id;
        names.push(format!("grid_{id}_z_m"));
        for j in 0..n {
            outputs.displacement[(n + g, j)] = case.modal.shapes[j][grid][2];
            outputs.acceleration[(n + ng + g, j)] = case.modal.shapes[j][grid][2];
        }
    }
    for &grid in &case.grids {
        names.push(format!("grid_{}_z_acceleration_m_s2", case.model.grids[grid].id));
    }
    if nm > 0 {
        let loads = roger_matrices(ks, &lh, &lags, true, true).map_err(e)?;
        let loads_gust = roger_matrices(ks, &lg, &lags, true, false).map_err(e)?;
        let global = case.model.assemble_global().map_err(|e| e.to_string())?;
        let off = n + 2 * ng;
        for j in 0..n {
            let phi = Mat::from_fn(dofs, 1, |i, _| case.modal.shapes[j][i / 6][i % 6]);
            let inertial = multiply(&global.mass, phi.as_ref()) * -1.0;
            for (m, mo) in case.monitors.iter().enumerate() {
                let s = monitor_sum(&case.model, mo, &inertial);
                for (c, (idx, _)) in COMPONENTS.iter().enumerate() {
                    outputs.acceleration[(off + 3 * m + c, j)] = s[*idx];
                }
            }
        }
        for i in 0..nm {
            for j in 0..n {
                outputs.aerodynamic.a0[(off + i, j)] = loads.a0[(i, j)];
                outputs.aerodynamic.a1[(off + i, j)] = loads.a1[(i, j)];
                outputs.aerodynamic.a2[(off + i, j)] = loads.a2[(i, j)];
                for l in 0..lags.len() {
                    outputs.aerodynamic.lags[l].1[(off + i, j)] = loads.lags[l].1[(i, j)];
                }
            }
            outputs.aerodynamic_gust.g0[(off + i, 0)] = loads_gust.a0[(i, 0)];
            for l in 0..lags.len() {
                outputs.aerodynamic_gust.lags[l].1[(off + i, 0)] = loads_gust.lags[l].1[(i, 0)];
            }
        }
        for mo in &case.monitors {
            for (_, suffix) in COMPONENTS {
                names.push(format!("{}_{suffix}", mo.name));
            }
        }
    }
    let system = GustSystem::lagged(
        &case.structure,
        &aero,
        &gust,
        &outputs,
        case.options.reference_length,
        case.speed,
        case.density,
    )
    .map_err(|e| e.to_string())?;
    Ok(GustModel { system, names, lags, motion_fit_error, gust_fit_error, gust_reference_x: x0 })
}

/// Run the gradient sweep and the turbulence analysis.
pub fn run_gust(case: &GustCase) -> Result<GustResults, String> {
    let model = gust_model(case)?;
    let unstable = |e: collar_analysis::gust::GustError| {
        let s = e.to_string();
        if s.contains("unstable") { format!("analysis.speed_m_s = {} m/s: {s}", case.speed) } else { s }
    };
    let mut peaks = Vec::new();
    let mut histories = Vec::new();
    for (&h, &u) in case.gradients.iter().zip(&case.amplitudes) {
        let g = OneMinusCosine { gradient: h, amplitude: u };
        let r = model
            .system
            .one_minus_cosine(&g, case.speed, case.time_step, g.duration(case.speed) + case.time_after)
            .map_err(unstable)?;
        peaks.push((0..model.names.len()).map(|o| r.peak(o).0).collect::<Vec<f64>>());
        histories.push(r);
    }
    // Headline output: the first monitor's bending moment, else the last grid output, else q1.
    let n = case.modes.names.len();
    let headline_output = if case.monitors.is_empty() {
        if case.grids.is_empty() { 0 } else { n + case.grids.len() - 1 }
    } else {
        n + 2 * case.grids.len() + 1
    };
    let worst = worst_index(&peaks, headline_output);
    let turbulence = case.turbulence.as_ref().map(|(vk, omegas)| {
        (0..model.names.len()).map(|o| model.system.turbulence(o, vk, case.speed, omegas)).collect()
    });
    let history = histories.swap_remove(worst);
    Ok(GustResults { model, peaks, history, headline: (headline_output, worst), turbulence })
}

/// The gradient index of the largest peak of output `o`.
pub fn worst_index(peaks: &[Vec<f64>], o: usize) -> usize {
    (0..peaks.len()).max_by(|&i, &j| peaks[i][o].total_cmp(&peaks[j][o])).unwrap_or(0)
}

/// summary.json.
pub fn summary(case: &GustCase, r: &GustResults) -> Value {
    let names = &r.model.names;
    let mut peak = Map::new();
    let mut worst = Map::new();
    for (o, name) in names.iter().enumerate() {
        let w = worst_index(&r.peaks, o);
        peak.insert(name.clone(), json!(r.peaks[w][o]));
        worst.insert(name.clone(), json!(case.gradients[w]));
    }
    let mut s = json!({
        "title": case.title,
        "speed_m_s": case.speed,
        "density_kg_m3": case.density,
        "dynamic_pressure_pa": 0.5 * case.density * case.speed * case.speed,
        "lags": r.model.lags,
        "motion_fit_error": r.model.motion_fit_error,
        "gust_fit_error": r.model.gust_fit_error,
        "gust_reference_x_m": r.model.gust_reference_x,
        "gradients_m": case.gradients,
        "design_gust_velocities_m_s": case.amplitudes,
        "peak": peak,
        "worst_gradient_m": worst,
        "time_history_output": names[r.headline.0],
        "time_history_gradient_m": case.gradients[r.headline.1],
    });
    if let (Some(t), Some((vk, _))) = (&r.turbulence, &case.turbulence) {
        let field = |f: &dyn Fn(&SpectralResponse) -> f64| -> Map<String, Value> {
            names.iter().zip(t).map(|(n, sr)| (n.clone(), json!(f(sr)))).collect()
        };
        s["turbulence"] = json!({
            "intensity_m_s": vk.sigma,
            "scale_length_m": vk.scale_length,
            "rms": field(&|x| x.rms),
            "a_bar": field(&|x| x.a_bar),
            "n0_hz": field(&|x| x.n0),
        });
    }
    s
}

fn lines_svg(series: &[(String, Vec<(f64, f64)>)], title: &str, x_desc: &str, y_desc: &str) -> Result<String, String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (900, 560)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<std::io::Error>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(e)?;
        let all = series.iter().flat_map(|s| s.1.iter());
        let (x0, x1) = all.clone().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| (a.0.min(p.0), a.1.max(p.0)));
        let (y0, y1) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| (a.0.min(p.1), a.1.max(p.1)));
        let (x0, x1) = if x1 > x0 { (x0, x1) } else { (0.0, 1.0) };
        let pad = 0.05 * (y1 - y0).max(1e-12);
        let mut c = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(e)?;
        c.configure_mesh().x_desc(x_desc).y_desc(y_desc).draw().map_err(e)?;
        for (i, (name, pts)) in series.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            c.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .map_err(e)?
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        c.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(buf)
}

/// Write the results into `out`: summary.json, peaks.csv, time_history.csv/.svg, psd.csv/.svg.
pub fn write_gust(case: &GustCase, r: &GustResults, out: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(out)?;
    let io = |e: String| std::io::Error::other(e);
    let s = serde_json::to_string_pretty(&summary(case, r)).map_err(std::io::Error::other)?;
    write_atomic(&out.join("summary.json"), s.as_bytes())?;
    let names = &r.model.names;
    let mut csv = format!("gradient_m,design_gust_velocity_m_s,{}\n", names.join(","));
    for (i, p) in r.peaks.iter().enumerate() {
        let row: Vec<String> = p.iter().map(|v| format!("{v:.9e}")).collect();
        csv.push_str(&format!("{},{},{}\n", case.gradients[i], case.amplitudes[i], row.join(",")));
    }
    write_atomic(&out.join("peaks.csv"), csv.as_bytes())?;
    let h = &r.history;
    let mut csv = format!("time_s,gust_velocity_m_s,{}\n", names.join(","));
    for (k, t) in h.time.iter().enumerate() {
        let row: Vec<String> = h.outputs.iter().map(|y| format!("{:.9e}", y[k])).collect();
        csv.push_str(&format!("{t:.6e},{:.9e},{}\n", h.input[k], row.join(",")));
    }
    write_atomic(&out.join("time_history.csv"), csv.as_bytes())?;
    let norm = |y: &[f64]| y.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
    let mut series = vec![(
        "gust velocity".to_string(),
        h.time.iter().zip(&h.input).map(|(t, u)| (*t, u / norm(&h.input))).collect::<Vec<_>>(),
    )];
    for (o, y) in h.outputs.iter().enumerate() {
        let m = norm(y);
        series.push((names[o].clone(), h.time.iter().zip(y).map(|(t, v)| (*t, v / m)).collect()));
    }
    let title = format!(
        "1 − cos gust H = {} m (worst for {}), each curve over its peak",
        case.gradients[r.headline.1], names[r.headline.0]
    );
    write_atomic(
        &out.join("time_history.svg"),
        lines_svg(&series, &title, "t (s)", "y / max |y|").map_err(io)?.as_bytes(),
    )?;
    if let Some(t) = &r.turbulence {
        let mut csv = format!(
            "frequency_hz,{}\n",
            names.iter().map(|n| format!("{n}_psd_per_rad_s")).collect::<Vec<_>>().join(",")
        );
        for k in 0..t[0].psd.len() {
            let row: Vec<String> = t.iter().map(|s| format!("{:.9e}", s.psd[k].1)).collect();
            csv.push_str(&format!("{:.6e},{}\n", t[0].psd[k].0 / (2.0 * std::f64::consts::PI), row.join(",")));
        }
        write_atomic(&out.join("psd.csv"), csv.as_bytes())?;
        let series: Vec<(String, Vec<(f64, f64)>)> = names
            .iter()
            .zip(t)
            .map(|(n, s)| {
                let m = s.psd.iter().map(|p| p.1).fold(f64::MIN_POSITIVE, f64::max);
                (
                    n.clone(),
                    s.psd
                        .iter()
                        .skip(1)
                        .map(|p| (p.0 / (2.0 * std::f64::consts::PI), (p.1 / m).max(1e-12).log10()))
                        .collect(),
                )
            })
            .collect();
        write_atomic(
            &out.join("psd.svg"),
            lines_svg(&series, "von Kármán turbulence: output PSD over its maximum", "f (Hz)", "log10 Φ/Φmax")
                .map_err(io)?
                .as_bytes(),
        )?;
    }
    Ok(())
}
