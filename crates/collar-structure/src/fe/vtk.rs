//! Mode shapes as a legacy VTK unstructured grid: the grids as points, beams and rods as lines,
//! shells as quads and triangles, masses as vertices; one point vector field per mode
//! (`mode_1_6.32Hz`, translations in basic axes), which ParaView can warp and animate.

use super::{Element, FeModel};
use faer::MatRef;
use std::fmt::Write;

/// The VTK text for the model with the shapes (6 × grids rows, basic axes) and their labels.
pub fn modes_vtk(model: &FeModel, shapes: MatRef<'_, f64>, labels: &[String]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# vtk DataFile Version 3.0\ncollar mode shapes\nASCII\nDATASET UNSTRUCTURED_GRID");
    let _ = writeln!(s, "POINTS {} double", model.grids.len());
    for g in &model.grids {
        let _ = writeln!(s, "{:e} {:e} {:e}", g.position[0], g.position[1], g.position[2]);
    }
    let cells: Vec<(u8, Vec<usize>)> = model
        .elements
        .iter()
        .filter_map(|e| match e {
            Element::Beam { grids, .. } | Element::Rod { grids, .. } => Some((3, grids.to_vec())),
            Element::Quad { grids, .. } => Some((9, grids.to_vec())),
            Element::Tria { grids, .. } => Some((5, grids.to_vec())),
            Element::Hexa { grids, .. } => Some((12, grids.to_vec())),
            Element::Mass { grid, .. } => Some((1, vec![*grid])),
            _ => None,
        })
        .collect();
    let size: usize = cells.iter().map(|(_, g)| g.len() + 1).sum();
    let _ = writeln!(s, "CELLS {} {size}", cells.len());
    for (_, g) in &cells {
        let ids: Vec<String> = g.iter().map(|i| i.to_string()).collect();
        let _ = writeln!(s, "{} {}", g.len(), ids.join(" "));
    }
    let _ = writeln!(s, "CELL_TYPES {}", cells.len());
    for (t, _) in &cells {
        let _ = writeln!(s, "{t}");
    }
    let _ = writeln!(s, "POINT_DATA {}", model.grids.len());
    for (m, label) in labels.iter().enumerate().take(shapes.ncols()) {
        let _ = writeln!(s, "VECTORS {label} double");
        for g in 0..model.grids.len() {
            let _ = writeln!(s, "{:e} {:e} {:e}", shapes[(6 * g, m)], shapes[(6 * g + 1, m)], shapes[(6 * g + 2, m)]);
        }
    }
    s
}
