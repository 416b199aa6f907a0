//! Running a case: the analysis, progress on a terminal, the result files.

use crate::case::Case;
use crate::output::summary::{Results, summary};
use crate::output::{plot::vg_svg, vg::vg_csv, write_atomic};
use collar_analysis::flutter::{
    AeroelasticSystem, FlutterError, FlutterSolution, Method, divergence, pk, root_tracking, state_space,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;

/// A progress bar on stderr when it is a terminal and not CI; hidden otherwise.
fn progress_bar(total: u64) -> ProgressBar {
    let visible = std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
    let pb = ProgressBar::with_draw_target(
        Some(total),
        if visible { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() },
    );
    if let Ok(style) = ProgressStyle::with_template("{msg:>14} [{bar:40}] {pos}/{len} ({elapsed})") {
        pb.set_style(style.progress_chars("=> "));
    }
    pb
}

/// Run the flutter analysis of a case.
pub fn run_flutter(case: &Case) -> Result<Results, FlutterError> {
    let aero = case.aero.as_dyn();
    let sys = AeroelasticSystem::new(&case.structure, aero)?;
    let a = &case.analysis;
    let modes = sys.vacuum_roots()?.len() as u64;
    let total: u64 = a
        .methods
        .iter()
        .map(|m| match m {
            Method::StateSpace => a.sweep.parameters().len() as u64,
            _ => modes,
        })
        .sum();
    let pb = progress_bar(total);
    let tick = || pb.inc(1);
    let mut solutions: Vec<FlutterSolution> = Vec::new();
    for m in &a.methods {
        pb.set_message(m.key());
        solutions.push(match m {
            Method::RootTracking => root_tracking::root_tracking(&sys, &a.sweep, &a.options, &tick)?,
            Method::Pk => pk::pk(&sys, &a.sweep, &a.options, &tick)?,
            Method::StateSpace => state_space::state_space(&sys, &a.sweep, &a.options, &tick)?,
        });
    }
    pb.finish_and_clear();
    let divergence = divergence(&sys, &a.sweep)?;
    let mut warnings = Vec::new();
    if let crate::case::AeroModel::Tabulated(t) | crate::case::AeroModel::DoubletLattice(t, _) = &case.aero.source()
        && t.extrapolated()
    {
        let ks = &t.table().reduced_frequencies;
        warnings.push(format!(
            "reduced frequencies outside the tabulated range [{}, {}] were needed; the end values were held there",
            ks[0],
            ks[ks.len() - 1]
        ));
    }
    Ok(Results { solutions, divergence, warnings })
}

/// Write `summary.json`, `vg.csv` and `vg.svg` into `out` (and the fit report `rfa.csv`,
/// `rfa-entries.csv`, `rfa.svg` of a rational approximation; `gaf.json`, `lattice.vtk` of a
/// doublet lattice).
pub fn write_results(case: &Case, results: &Results, out: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(out)?;
    let s = serde_json::to_string_pretty(&summary(case, results)).map_err(std::io::Error::other)?;
    write_atomic(&out.join("summary.json"), s.as_bytes())?;
    let la = case.aero.as_dyn().reference_length();
    let csv = vg_csv(&results.solutions, la).map_err(std::io::Error::other)?;
    write_atomic(&out.join("vg.csv"), &csv)?;
    let title = if case.title.is_empty() { "flutter".to_string() } else { case.title.clone() };
    let svg = vg_svg(&results.solutions, &case.analysis.sweep, &title).map_err(std::io::Error::other)?;
    write_atomic(&out.join("vg.svg"), svg.as_bytes())?;
    if let crate::case::AeroModel::Fitted { rational, source, report, method, .. } = &case.aero
        && let crate::case::AeroModel::Tabulated(t) | crate::case::AeroModel::DoubletLattice(t, _) = source.as_ref()
    {
        let files =
            crate::output::rfa::rfa_files(t.table(), rational, report, method).map_err(std::io::Error::other)?;
        write_atomic(&out.join("rfa.csv"), files.points.as_bytes())?;
        write_atomic(&out.join("rfa-entries.csv"), files.entries.as_bytes())?;
        write_atomic(&out.join("rfa.svg"), files.svg.as_bytes())?;
    }
    if let crate::case::AeroModel::DoubletLattice(t, lattice) = case.aero.source() {
        write_atomic(&out.join("gaf.json"), t.table().to_json().as_bytes())?;
        let vtk = collar_aero::lattice::vtk::lattice_vtk(lattice, &[]).map_err(std::io::Error::other)?;
        write_atomic(&out.join("lattice.vtk"), vtk.as_bytes())?;
    }
    Ok(())
}

/// Write the results of a modes analysis into `out`: `summary.json`, `frequencies.csv`,
/// `modes.vtk`, `modal-model.json`, and `modes.svg` for models with beams or rods.
pub fn write_modes(case: &crate::case::ModesCase, out: &Path) -> std::io::Result<()> {
    use collar_structure::fe::{modal::ModalModel, vtk::modes_vtk};
    use serde_json::json;
    std::fs::create_dir_all(out)?;
    let fe = &case.structure;
    let sol = &fe.solution;
    let f = sol.modes.frequencies_hz();
    let mp = &sol.mass_properties;
    let modes: Vec<_> = f
        .iter()
        .enumerate()
        .map(|(i, fi)| {
            let fraction: Vec<f64> = (0..6)
                .map(|d| if sol.rigid_mass[d] > 0.0 { sol.effective_mass[i][d] / sol.rigid_mass[d] } else { 0.0 })
                .collect();
            json!({
                "mode": i + 1,
                "frequency_hz": fi,
                "eigenvalue_rad2_s2": sol.modes.eigenvalues[i],
                "backward_error": sol.modes.residuals[i],
                "effective_mass": sol.effective_mass[i],
                "effective_mass_fraction": fraction,
            })
        })
        .collect();
    let grid = |i: usize| fe.model.grids[i].id;
    let summary = json!({
        "title": case.title,
        "analysis": "modes",
        "model": {
            "grids": fe.model.grids.len(),
            "elements": fe.model.elements.len(),
            "rigid_links": fe.model.links.len(),
            "free_dofs": sol.modes.vectors.nrows(),
            "auto_constrained": sol.auto_constrained.iter().map(|(g, c)| json!([grid(*g), c + 1])).collect::<Vec<_>>(),
        },
        "mass_properties": {
            "mass_kg": mp.mass,
            "center_of_gravity_m": mp.center_of_gravity,
            "reference_point_m": fe.reference_point,
            "inertia_reference_kg_m2": mp.inertia_reference,
            "inertia_cg_kg_m2": mp.inertia_cg,
        },
        "solver": { "shift_rad2_s2": sol.modes.shift, "solves": sol.modes.solves },
        "modes": modes,
    });
    let s = serde_json::to_string_pretty(&summary).map_err(std::io::Error::other)?;
    write_atomic(&out.join("summary.json"), s.as_bytes())?;
    let mut csv = String::from(
        "mode,frequency_hz,eigenvalue_rad2_s2,effective_mass_x_kg,effective_mass_y_kg,effective_mass_z_kg,effective_inertia_x_kg_m2,effective_inertia_y_kg_m2,effective_inertia_z_kg_m2\n",
    );
    for (i, fi) in f.iter().enumerate() {
        let e = sol.effective_mass[i].map(|v| format!("{v:e}")).join(",");
        csv.push_str(&format!("{},{fi:e},{:e},{e}\n", i + 1, sol.modes.eigenvalues[i]));
    }
    write_atomic(&out.join("frequencies.csv"), csv.as_bytes())?;
    let labels: Vec<String> = f.iter().enumerate().map(|(i, fi)| format!("mode_{}_{:.3}Hz", i + 1, fi)).collect();
    write_atomic(&out.join("modes.vtk"), modes_vtk(&fe.model, sol.shapes.as_ref(), &labels).as_bytes())?;
    let title = if case.title.is_empty() { "modes".to_string() } else { case.title.clone() };
    if let Some(svg) = crate::output::modes_svg::modes_svg(&fe.model, sol.shapes.as_ref(), &f, &title) {
        write_atomic(&out.join("modes.svg"), svg.map_err(std::io::Error::other)?.as_bytes())?;
    }
    let modal = ModalModel::from_solution(&fe.model, sol, fe.damping_ratios.as_deref());
    let s = serde_json::to_string(&modal).map_err(std::io::Error::other)?;
    write_atomic(&out.join("modal-model.json"), s.as_bytes())
}
