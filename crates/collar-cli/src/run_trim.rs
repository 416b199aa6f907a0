//! Running a trim case: the trimmed state, derivatives, and the loads it produces.

use crate::case::TrimCase;
use crate::output::write_atomic;
use collar_analysis::trim::{TrimDerivatives, TrimError, TrimSolution};
use collar_structure::fe::assembly::multiply;
use faer::Mat;
use glam::DVec3;
use plotters::prelude::*;
use serde_json::{Value, json};
use std::path::Path;

/// The results of a trim.
pub struct TrimResults {
    /// The trimmed state (the direct solution when it was computed, else the iterative one).
    pub solution: TrimSolution,
    /// The iterative solution, if run.
    pub iterative: Option<TrimSolution>,
    /// Relative difference between the direct and iterative trim variables, if both ran.
    pub agreement: Option<f64>,
    /// Derivatives of the rigid-mode forces.
    pub derivatives: TrimDerivatives,
}

/// Solve the trim.
pub fn run_trim(case: &TrimCase) -> Result<TrimResults, TrimError> {
    let direct = if case.solve.0 { Some(case.problem.solve_direct(&case.aero)?) } else { None };
    let iterative = if case.solve.1 {
        let mut aero = case.aero.clone();
        Some(case.problem.solve_iterative(&mut aero, &case.options)?)
    } else {
        None
    };
    let agreement = match (&direct, &iterative) {
        (Some(d), Some(i)) => {
            let scale = d.variables.iter().chain(&d.accelerations).map(|v| v.abs()).fold(0.0, f64::max).max(1e-300);
            Some(
                d.variables
                    .iter()
                    .zip(&i.variables)
                    .chain(d.accelerations.iter().zip(&i.accelerations))
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
                    / scale,
            )
        }
        _ => None,
    };
    let derivatives = case.problem.derivatives(&case.aero)?;
    let solution = direct.or_else(|| iterative.clone()).expect("at least one solution kind");
    Ok(TrimResults { solution, iterative, agreement, derivatives })
}

/// Loads of a trimmed state over all grid DOFs (basic axes): aerodynamic and inertial, N and N·m.
pub struct Loads {
    /// Elastic displacements (6 per grid) in mean axes, from the static solution of the trimmed
    /// (balanced) loads with the full stiffness.
    pub displacements: Mat<f64>,
    /// The same in grid frames, before the rigid part was removed (for element forces).
    pub static_displacements: Mat<f64>,
    /// The modal elastic displacements the aerodynamics saw.
    pub modal_displacements: Mat<f64>,
    /// Largest support force of the static solution relative to the largest load (0 when the
    /// loads balance).
    pub support_residual: f64,
    /// Aerodynamic grid loads.
    pub aero: Mat<f64>,
    /// Inertial grid loads −M ü.
    pub inertial: Mat<f64>,
    /// Δc_p of every box.
    pub delta_cp: Vec<f64>,
}

/// The loads of a solution.
pub fn loads(case: &TrimCase, s: &TrimSolution) -> Result<Loads, String> {
    let r = case.rigid_names.len();
    let ne = s.elastic.len();
    let n = case.basis.nrows();
    let u = Mat::from_fn(n, 1, |i, _| (0..ne).map(|j| case.basis[(i, r + j)] * s.elastic[j]).sum::<f64>());
    let acc = Mat::from_fn(n, 1, |i, _| (0..r).map(|j| case.basis[(i, j)] * s.accelerations[j]).sum::<f64>());
    let global = case.model.assemble_global().map_err(|e| e.to_string())?;
    let inertial = multiply(&global.mass, acc.as_ref()) * -1.0;
    let nb = case.lattice.len();
    let nx = s.variables.len();
    let delta_cp: Vec<f64> = (0..nb)
        .map(|b| {
            (0..ne).map(|j| case.pressures[(b, j)] * s.elastic[j]).sum::<f64>()
                + (0..nx).map(|j| case.pressures[(b, ne + j)] * s.variables[j]).sum::<f64>()
        })
        .collect();
    let aero = aero_grid_loads(&case.lattice, &case.transfer, &delta_cp, case.aero.dynamic_pressure, n)?;
    // The balanced load on the structure held at the grid nearest the reference point, in the
    // rigid modes' directions (a statically determinate support), solved with the full stiffness:
    // internal loads exact for the trimmed loads whatever the number of modes.
    let total = &aero + &inertial;
    let r0 = DVec3::from(case.reference.0);
    let support = (0..case.model.grids.len())
        .min_by(|&a, &b| {
            let d = |g: usize| (DVec3::from(case.model.grids[g].position) - r0).length();
            d(a).total_cmp(&d(b))
        })
        .unwrap_or(0);
    let mut held = case.model.clone();
    for &axis in &case.rigid_axes {
        held.constraints.push((support, axis));
    }
    let sol = held.solve_static(case.model.from_basic(total.as_ref()).as_ref()).map_err(|e| e.to_string())?;
    let scale = total.norm_max().max(aero.norm_max()).max(f64::MIN_POSITIVE);
    let support_residual =
        case.rigid_axes.iter().map(|&c| sol.constraint_forces[(6 * support + c, 0)].abs()).fold(0.0, f64::max) / scale;
    let basic = case.model.to_basic(sol.displacements.as_ref());
    // Mean axes: remove the rigid part in the mass metric.
    let phi_r = Mat::from_fn(n, r, |i, j| case.basis[(i, j)]);
    let m_phi = multiply(&global.mass, phi_r.as_ref());
    let mrr = phi_r.transpose() * &m_phi;
    use faer::linalg::solvers::Solve;
    let c = mrr.partial_piv_lu().solve(m_phi.transpose() * &basic);
    let displacements = &basic - &phi_r * &c;
    Ok(Loads {
        displacements,
        static_displacements: sol.displacements,
        modal_displacements: u,
        support_residual,
        aero,
        inertial,
        delta_cp,
    })
}

/// Grid loads (6 per grid, basic axes; `dofs` = 6 × grids) of the box forces `q Δc_p A n`
/// carried to the grids by the splines (F_s = Iᵀ F_a).
pub fn aero_grid_loads(
    lattice: &collar_aero::Lattice,
    transfer: &[crate::case::TransferPart],
    delta_cp: &[f64],
    q: f64,
    dofs: usize,
) -> Result<Mat<f64>, String> {
    let mut aero = Mat::<f64>::zeros(dofs, 1);
    for part in transfer {
        let forces: Vec<[f64; 3]> = part
            .boxes
            .iter()
            .map(|&b| (lattice.boxes[b].normal * (q * delta_cp[b] * lattice.boxes[b].area)).to_array())
            .collect();
        let gl = part.grid_loads(&forces).map_err(|e| e.to_string())?;
        for (k, l) in gl.iter().enumerate() {
            for c in 0..6 {
                aero[(6 * part.grids[k] + c, 0)] += l[c];
            }
        }
    }
    Ok(aero)
}

/// The force and moment (about its point) at a monitor of grid loads `src` (6 per grid, basic
/// axes): the loads on the grids on the positive side of its plane (and among its grids).
pub fn monitor_sum(model: &collar_structure::fe::FeModel, m: &crate::case::Monitor, src: &Mat<f64>) -> [f64; 6] {
    let p0 = DVec3::from(m.point);
    let n = DVec3::from(m.normal);
    let mut acc = [0.0; 6];
    for (g, grid) in model.grids.iter().enumerate() {
        let r = DVec3::from(grid.position) - p0;
        if r.dot(n) <= 1e-12 * r.length().max(1.0) || m.grids.as_ref().is_some_and(|gs| !gs.contains(&g)) {
            continue;
        }
        let f = DVec3::new(src[(6 * g, 0)], src[(6 * g + 1, 0)], src[(6 * g + 2, 0)]);
        let mo = DVec3::new(src[(6 * g + 3, 0)], src[(6 * g + 4, 0)], src[(6 * g + 5, 0)]) + r.cross(f);
        for c in 0..3 {
            acc[c] += f[c];
            acc[3 + c] += mo[c];
        }
    }
    acc
}

/// Integrated loads at a monitor: (aerodynamic, inertial) force and moment about its point.
fn monitor_loads(case: &TrimCase, l: &Loads, m: &crate::case::Monitor) -> ([f64; 6], [f64; 6]) {
    (monitor_sum(&case.model, m, &l.aero), monitor_sum(&case.model, m, &l.inertial))
}

fn coefficient_scale(case: &TrimCase, axis: usize) -> f64 {
    let (_, s, c, b) = case.reference;
    let q = case.aero.dynamic_pressure;
    match axis {
        0..=2 => q * s,
        4 => q * s * c,
        _ => q * s * b,
    }
}

/// The summary of a trim.
pub fn summary(case: &TrimCase, r: &TrimResults, l: &Loads) -> Value {
    let names: Vec<String> = case.problem.variables.iter().map(|v| v.name.clone()).collect();
    let s = &r.solution;
    let vars: Vec<Value> = case
        .problem
        .variables
        .iter()
        .zip(&s.variables)
        .zip(&case.applicable)
        .filter(|(_, a)| **a)
        .map(|((v, x), _)| json!({ "name": v.name, "value": x, "free": v.fixed.is_none() }))
        .collect();
    let accs: Vec<Value> = case
        .problem
        .accelerations
        .iter()
        .zip(&s.accelerations)
        .enumerate()
        .map(|(j, (v, x))| {
            let mut o = json!({ "mode": v.name, "value": x, "free": v.fixed.is_none() });
            if case.rigid_axes[j] < 3 {
                o["load_factor"] = json!(x / 9.80665);
            }
            o
        })
        .collect();
    let table = |m: &Mat<f64>| -> Value {
        let mut o = serde_json::Map::new();
        for (i, name) in case.rigid_names.iter().enumerate() {
            let scale = coefficient_scale(case, case.rigid_axes[i]);
            let row: serde_json::Map<String, Value> = names
                .iter()
                .enumerate()
                .filter(|(j, _)| case.applicable[*j])
                .map(|(j, n)| (n.clone(), json!(m[(i, j)] / scale)))
                .collect();
            o.insert(name.to_string(), Value::Object(row));
        }
        Value::Object(o)
    };
    let coefficients: serde_json::Map<String, Value> = case
        .rigid_names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.to_string(), json!(s.aero_forces[i] / coefficient_scale(case, case.rigid_axes[i]))))
        .collect();
    let momentum = case.problem.rigid_momentum(&s.elastic);
    let (mut gmax, mut wmax) = (0, 0.0f64);
    for g in 0..case.model.grids.len() {
        let w = (0..3).map(|c| l.displacements[(6 * g + c, 0)].powi(2)).sum::<f64>().sqrt();
        if w > wmax {
            (gmax, wmax) = (g, w);
        }
    }
    let monitors: Vec<Value> = case
        .monitors
        .iter()
        .map(|m| {
            let (a, i) = monitor_loads(case, l, m);
            json!({ "name": m.name, "aerodynamic": a, "inertial": i,
                    "total": (0..6).map(|c| a[c] + i[c]).collect::<Vec<_>>() })
        })
        .collect();
    let (point, s_ref, c_ref, b_ref) = case.reference;
    json!({
        "title": case.title,
        "analysis": "trim",
        "mach": case.mach,
        "dynamic_pressure_pa": case.aero.dynamic_pressure,
        "reference": { "point_m": point, "area_m2": s_ref, "chord_m": c_ref, "span_m": b_ref },
        "rigid_modes": case.rigid_names,
        "elastic_modes": s.elastic.len(),
        "variables": vars,
        "accelerations": accs,
        "coefficients": Value::Object(coefficients),
        "derivatives": {
            "note": "per unit trim variable (rad, or non-dimensional rate); forces / (q S), pitch moment / (q S c), roll and yaw / (q S b); basic axes about the reference point",
            "rigid": table(&r.derivatives.rigid),
            "elastic": table(&r.derivatives.unrestrained),
        },
        "iterative": r.iterative.as_ref().map(|i| json!({ "iterations": i.history.len(), "final_residual": i.history.last() })),
        "direct_vs_iterative": r.agreement,
        "mean_axes_momentum": momentum,
        "static_support_residual": l.support_residual,
        "modal_truncation": (!s.elastic.is_empty()).then(|| json!({
            "note": "largest |static − modal| elastic displacement over the largest static one",
            "relative_difference": (&l.displacements - &l.modal_displacements).norm_max() / l.displacements.norm_max().max(f64::MIN_POSITIVE),
        })),
        "max_displacement_m": wmax,
        "max_displacement_grid": case.grid_ids.get(gmax),
        "monitors": monitors,
    })
}

fn history_svg(history: &[f64], title: &str) -> Result<String, String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (800, 500)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<std::io::Error>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(e)?;
        let pts: Vec<(f64, f64)> =
            history.iter().enumerate().map(|(i, h)| ((i + 1) as f64, h.max(1e-300).log10())).collect();
        let lo = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min).min(-1.0).floor();
        let hi = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max).max(0.0).ceil();
        let mut c = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..(history.len().max(2) as f64), lo..hi)
            .map_err(e)?;
        c.configure_mesh().x_desc("iteration").y_desc("log10 relative residual").draw().map_err(e)?;
        c.draw_series(LineSeries::new(pts.clone(), BLUE.stroke_width(2))).map_err(e)?;
        c.draw_series(pts.iter().map(|p| Circle::new(*p, 3, BLUE.filled()))).map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(buf)
}

/// Shear, bending and torsion of the spanwise beams (axis mostly along y) against the span
/// station of their inboard end, one panel each.
fn beam_loads_svg(case: &TrimCase, beams: &[(u32, [f64; 12])], title: &str) -> Result<String, String> {
    let mut pts: [Vec<(f64, f64)>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    for (id, f) in beams {
        let Some(collar_structure::fe::Element::Beam { grids, .. }) = case
            .model
            .elements
            .iter()
            .find(|e| e.id() == *id && matches!(e, collar_structure::fe::Element::Beam { .. }))
        else {
            continue;
        };
        let (a, b) =
            (DVec3::from(case.model.grids[grids[0]].position), DVec3::from(case.model.grids[grids[1]].position));
        let d = b - a;
        if d.y.abs() < d.x.abs().max(d.z.abs()) {
            continue;
        }
        // Inboard end: the one nearer the plane y = 0; its internal forces (A end: the grid's force on the element).
        let (y, k) = if a.y.abs() <= b.y.abs() { (a.y.abs(), 0) } else { (b.y.abs(), 6) };
        let sign = if k == 0 { -1.0 } else { 1.0 };
        pts[0].push((y, sign * f[k + 2]));
        pts[1].push((y, sign * f[k + 4]));
        pts[2].push((y, sign * f[k + 3]));
    }
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (900, 1000)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<std::io::Error>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(e)?;
        let panels = root.split_evenly((3, 1));
        let labels = ["vertical shear V_z (N)", "bending moment M_y (N·m)", "torsion T (N·m)"];
        let ymax = pts.iter().flatten().map(|p| p.0).fold(1.0, f64::max);
        for (i, panel) in panels.iter().enumerate() {
            let lo = pts[i].iter().map(|p| p.1).fold(0.0, f64::min);
            let hi = pts[i].iter().map(|p| p.1).fold(0.0, f64::max);
            let pad = 0.05 * (hi - lo).max(1e-9);
            let mut c = ChartBuilder::on(panel)
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(90)
                .build_cartesian_2d(0.0..ymax * 1.02, (lo - pad)..(hi + pad))
                .map_err(e)?;
            c.configure_mesh()
                .x_desc("span station |y| of the beam's inboard end (m)")
                .y_desc(labels[i])
                .draw()
                .map_err(e)?;
            c.draw_series(pts[i].iter().map(|p| Circle::new(*p, 4, BLUE.filled()))).map_err(e)?;
        }
        root.present().map_err(e)?;
    }
    Ok(buf)
}

/// Write the results into `out`.
pub fn write_trim(case: &TrimCase, r: &TrimResults, out: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(out)?;
    let l = loads(case, &r.solution).map_err(std::io::Error::other)?;
    let s = serde_json::to_string_pretty(&summary(case, r, &l)).map_err(std::io::Error::other)?;
    write_atomic(&out.join("summary.json"), s.as_bytes())?;
    let ids = &case.grid_ids;
    let mut csv = String::from(
        "grid,aero_fx_n,aero_fy_n,aero_fz_n,aero_mx_nm,aero_my_nm,aero_mz_nm,inertial_fx_n,inertial_fy_n,inertial_fz_n,inertial_mx_nm,inertial_my_nm,inertial_mz_nm\n",
    );
    let mut disp = String::from("grid,u_m,v_m,w_m,rx_rad,ry_rad,rz_rad\n");
    for (g, id) in ids.iter().enumerate() {
        let a: Vec<String> = (0..6).map(|c| format!("{:e}", l.aero[(6 * g + c, 0)])).collect();
        let i: Vec<String> = (0..6).map(|c| format!("{:e}", l.inertial[(6 * g + c, 0)])).collect();
        csv.push_str(&format!("{id},{},{}\n", a.join(","), i.join(",")));
        let u: Vec<String> = (0..6).map(|c| format!("{:e}", l.displacements[(6 * g + c, 0)])).collect();
        disp.push_str(&format!("{id},{}\n", u.join(",")));
    }
    write_atomic(&out.join("grid_loads.csv"), csv.as_bytes())?;
    write_atomic(&out.join("displacements.csv"), disp.as_bytes())?;
    let beams = case.model.beam_end_forces(l.static_displacements.as_ref()).map_err(std::io::Error::other)?;
    let mut csv = String::from("element,end,axial_n,shear_y_n,shear_z_n,torsion_nm,bending_y_nm,bending_z_nm\n");
    for (id, f) in &beams {
        for (end, k) in [("A", 0), ("B", 6)] {
            let v: Vec<String> = (0..6).map(|c| format!("{:e}", f[k + c])).collect();
            csv.push_str(&format!("{id},{end},{}\n", v.join(",")));
        }
    }
    write_atomic(&out.join("beam_loads.csv"), csv.as_bytes())?;
    let title = if case.title.is_empty() { "beam loads".to_string() } else { case.title.clone() };
    let svg = beam_loads_svg(case, &beams, &title).map_err(std::io::Error::other)?;
    write_atomic(&out.join("beam_loads.svg"), svg.as_bytes())?;
    let mut csv = String::from("monitor,component,aerodynamic,inertial,total\n");
    for m in &case.monitors {
        let (a, i) = monitor_loads(case, &l, m);
        for (c, name) in ["fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm"].iter().enumerate() {
            csv.push_str(&format!("{},{name},{:e},{:e},{:e}\n", m.name, a[c], i[c], a[c] + i[c]));
        }
    }
    write_atomic(&out.join("monitors.csv"), csv.as_bytes())?;
    let mut csv = String::from("box,surface,x_m,y_m,z_m,delta_cp\n");
    for (b, bx) in case.lattice.boxes.iter().enumerate() {
        let p = bx.load_point;
        csv.push_str(&format!(
            "{},{},{:e},{:e},{:e},{:e}\n",
            b + 1,
            case.lattice.surfaces[bx.surface].name,
            p.x,
            p.y,
            p.z,
            l.delta_cp[b]
        ));
    }
    write_atomic(&out.join("pressures.csv"), csv.as_bytes())?;
    let mut csv = String::from("surface,strip,y_m,z_m,ccl_m\n");
    for (k, (surface, y, z, ccl)) in crate::output::spanload(&case.lattice, &l.delta_cp).iter().enumerate() {
        csv.push_str(&format!("{},{},{y:e},{z:e},{ccl:e}\n", case.lattice.surfaces[*surface].name, k + 1));
    }
    write_atomic(&out.join("spanload.csv"), csv.as_bytes())?;
    if let Some(it) = &r.iterative {
        let mut csv = String::from("iteration,relative_residual\n");
        for (k, h) in it.history.iter().enumerate() {
            csv.push_str(&format!("{},{h:e}\n", k + 1));
        }
        write_atomic(&out.join("convergence.csv"), csv.as_bytes())?;
        let svg = history_svg(&it.history, "trim convergence").map_err(std::io::Error::other)?;
        write_atomic(&out.join("convergence.svg"), svg.as_bytes())?;
    }
    let vtk = collar_structure::fe::vtk::modes_vtk(&case.model, l.displacements.as_ref(), &["displacement".into()]);
    write_atomic(&out.join("deformed.vtk"), vtk.as_bytes())?;
    let vtk = collar_aero::lattice::vtk::lattice_vtk(&case.lattice, &[("delta_cp", &l.delta_cp)])
        .map_err(std::io::Error::other)?;
    write_atomic(&out.join("lattice.vtk"), vtk.as_bytes())
}
