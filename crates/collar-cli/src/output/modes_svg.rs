//! `modes.svg`: the first four elastic mode shapes of a beam-like model (beams and rods),
//! undeformed in grey and deformed in colour, in an oblique view (x to the right, y receding, z up).

use collar_structure::fe::{Element, FeModel};
use faer::MatRef;
use plotters::prelude::*;

/// Project a point: x to the right, y receding at 30°, z up.
fn project(p: [f64; 3]) -> (f64, f64) {
    let (c, s) = (0.5 * 30f64.to_radians().cos(), 0.5 * 30f64.to_radians().sin());
    (p[0] + c * p[1], p[2] + s * p[1])
}

/// The SVG, or `None` when the model has no line elements.
pub fn modes_svg(
    model: &FeModel,
    shapes: MatRef<'_, f64>,
    frequencies: &[f64],
    title: &str,
) -> Option<Result<String, String>> {
    let lines: Vec<[usize; 2]> = model
        .elements
        .iter()
        .filter_map(|e| match e {
            Element::Beam { grids, .. } | Element::Rod { grids, .. } => Some(*grids),
            _ => None,
        })
        .collect();
    if lines.is_empty() {
        return None;
    }
    Some(draw(model, &lines, shapes, frequencies, title))
}

fn draw(
    model: &FeModel,
    lines: &[[usize; 2]],
    shapes: MatRef<'_, f64>,
    f: &[f64],
    title: &str,
) -> Result<String, String> {
    let pos: Vec<[f64; 3]> = model.grids.iter().map(|g| g.position).collect();
    let size = (0..3)
        .map(|c| {
            let (lo, hi) = pos.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p[c]), b.max(p[c])));
            hi - lo
        })
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    // Rigid-body modes (free-free models) are skipped: the first four elastic modes are drawn.
    let fmax = f.iter().copied().fold(0.0, f64::max);
    let shown: Vec<usize> = (0..shapes.ncols()).filter(|&m| f[m] > 1e-4 * fmax).take(4).collect();
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (1000, 800)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<std::io::Error>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, ("sans-serif", 22)).map_err(e)?;
        for (&m, area) in shown.iter().zip(root.split_evenly((2, 2)).iter()) {
            let amp = (0..model.grids.len())
                .map(|g| (0..3).map(|c| shapes[(6 * g + c, m)].powi(2)).sum::<f64>().sqrt())
                .fold(0.0, f64::max);
            let scale = if amp > 0.0 { 0.15 * size / amp } else { 0.0 };
            let deformed: Vec<[f64; 3]> = pos
                .iter()
                .enumerate()
                .map(|(g, p)| std::array::from_fn(|c| p[c] + scale * shapes[(6 * g + c, m)]))
                .collect();
            let all: Vec<(f64, f64)> = pos.iter().chain(&deformed).map(|p| project(*p)).collect();
            let (x0, x1) = all.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.0)));
            let (y0, y1) = all.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
            let pad = 0.05 * size;
            let mut chart = ChartBuilder::on(area)
                .caption(format!("mode {}: {:.3} Hz", m + 1, f[m]), ("sans-serif", 16))
                .margin(10)
                .build_cartesian_2d((x0 - pad)..(x1 + pad), (y0 - pad)..(y1 + pad))
                .map_err(e)?;
            let grey = RGBColor(170, 170, 170);
            let color = Palette99::pick(m).to_rgba();
            for l in lines {
                let under = [project(pos[l[0]]), project(pos[l[1]])];
                chart.draw_series(LineSeries::new(under, grey.stroke_width(1))).map_err(e)?;
                let over = [project(deformed[l[0]]), project(deformed[l[1]])];
                chart.draw_series(LineSeries::new(over, color.stroke_width(2))).map_err(e)?;
            }
        }
        root.present().map_err(e)?;
    }
    Ok(buf)
}
