//! Aeroservoelastic outputs: the V–g table and plot of the structural branches of a loop, the
//! root locus, and the time history and phase portraits of a simulation.

use crate::case::AseCase;
use collar_analysis::ase::simulate::Simulation;
use collar_analysis::ase::sweep::AseSweep;
use collar_core::conventions::{damping_g, frequency_hz};
use plotters::prelude::*;

/// `vg-*.csv`: every structural branch at every speed.
pub fn vg_csv(s: &AseSweep) -> String {
    let mut out = String::from("mode,speed_m_s,sigma_1_s,omega_rad_s,frequency_hz,damping_g\n");
    for (b, &branch) in s.structural.iter().enumerate() {
        for (v, r) in s.speeds.iter().zip(&s.roots[branch]) {
            out.push_str(&format!(
                "{},{v:.10e},{:.10e},{:.10e},{:.10e},{:.10e}\n",
                b + 1,
                r.re,
                r.im.abs(),
                frequency_hz(*r),
                damping_g(*r)
            ));
        }
    }
    out
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn e(e: DrawingAreaErrorKind<std::io::Error>) -> String {
    e.to_string()
}

/// `vg-*.svg`: damping and frequency of the structural branches vs speed, the flutter point marked.
pub fn vg_svg(s: &AseSweep, title: &str) -> Result<String, String> {
    let (x0, x1) = (s.speeds[0], s.speeds[s.speeds.len() - 1]);
    let (mut gmin, mut gmax, mut fmax) = (-0.1_f64, 0.05_f64, 0.0_f64);
    for &b in &s.structural {
        for r in &s.roots[b] {
            gmin = gmin.min(damping_g(*r));
            gmax = gmax.max(damping_g(*r));
            fmax = fmax.max(frequency_hz(*r));
        }
    }
    let (gmin, gmax) = (gmin.max(-1.0) * 1.05, gmax.min(1.0) * 1.05);
    let fmax = if fmax > 0.0 { fmax * 1.08 } else { 1.0 };
    let mut buf = String::new();
    {
        let root: Area = SVGBackend::with_string(&mut buf, (1000, 800)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, ("sans-serif", 22)).map_err(e)?;
        let (upper, lower) = root.split_vertically(380);
        let xname = format!("speed V (m/s), density {:.4} kg/m³", s.density);
        let mut cg = ChartBuilder::on(&upper)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, gmin..gmax)
            .map_err(e)?;
        cg.configure_mesh().x_desc(xname.as_str()).y_desc("damping g = 2σ/|s|").draw().map_err(e)?;
        let mut cf = ChartBuilder::on(&lower)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, 0.0..fmax)
            .map_err(e)?;
        cf.configure_mesh().x_desc(xname.as_str()).y_desc("frequency f (Hz)").draw().map_err(e)?;
        cg.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.stroke_width(1))).map_err(e)?;
        for (k, &b) in s.structural.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            let g: Vec<(f64, f64)> = s.speeds.iter().zip(&s.roots[b]).map(|(v, r)| (*v, damping_g(*r))).collect();
            let f: Vec<(f64, f64)> = s.speeds.iter().zip(&s.roots[b]).map(|(v, r)| (*v, frequency_hz(*r))).collect();
            cg.draw_series(LineSeries::new(g, color.stroke_width(2)))
                .map_err(e)?
                .label(format!("mode {}", k + 1))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
            cf.draw_series(LineSeries::new(f, color.stroke_width(2))).map_err(e)?;
        }
        let label = match s.flutter() {
            Some(c) => {
                let red = RED.stroke_width(2);
                cg.draw_series(LineSeries::new([(c.speed, gmin), (c.speed, gmax)], red)).map_err(e)?;
                cf.draw_series(LineSeries::new([(c.speed, 0.0), (c.speed, fmax)], red)).map_err(e)?;
                cf.draw_series([Circle::new((c.speed, c.frequency_hz), 6, RED.filled())]).map_err(e)?;
                format!("flutter: V = {:.2} m/s, f = {:.3} Hz", c.speed, c.frequency_hz)
            }
            None => format!("no flutter up to {x1:.1} m/s"),
        };
        cg.draw_series([Text::new(
            label,
            (x0 + 0.02 * (x1 - x0), gmax - 0.08 * (gmax - gmin)),
            ("sans-serif", 16).into_font().color(&RED),
        )])
        .map_err(e)?;
        cg.configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(buf)
}

/// `root-locus.svg`: the structural branches (Im s ≥ 0) of each loop over the sweep.
pub fn root_locus_svg(loops: &[(&str, &AseSweep)], title: &str) -> Result<String, String> {
    let pts = |s: &AseSweep, b: usize| -> Vec<(f64, f64)> { s.roots[b].iter().map(|r| (r.re, r.im.abs())).collect() };
    let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
    for (_, s) in loops {
        for &b in &s.structural {
            for (x, y) in pts(s, b) {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y1 = y1.max(y);
            }
        }
    }
    let pad = 0.05 * (x1 - x0).max(1.0);
    let (x0, x1, y1) = (x0 - pad, x1.max(0.0) + pad, y1 * 1.08 + 1.0);
    let mut buf = String::new();
    {
        let root: Area = SVGBackend::with_string(&mut buf, (900, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(&format!("{title}: root locus over the sweep"), ("sans-serif", 20)).map_err(e)?;
        let mut c = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, 0.0..y1)
            .map_err(e)?;
        c.configure_mesh().x_desc("Re s (1/s)").y_desc("Im s (rad/s)").draw().map_err(e)?;
        c.draw_series(LineSeries::new([(0.0, 0.0), (0.0, y1)], BLACK.stroke_width(1))).map_err(e)?;
        for (i, (name, s)) in loops.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            for (k, &b) in s.structural.iter().enumerate() {
                let p = pts(s, b);
                let start = p[0];
                let series = c.draw_series(LineSeries::new(p, color.stroke_width(2))).map_err(e)?;
                if k == 0 {
                    series
                        .label(name.to_string())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
                }
                c.draw_series([Circle::new(start, 4, color.filled())]).map_err(e)?;
            }
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(buf)
}

fn bounds(series: &[Vec<(f64, f64)>]) -> (f64, f64) {
    let (a, b) =
        series.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |acc, p| (acc.0.min(p.1), acc.1.max(p.1)));
    let pad = 0.05 * (b - a).max(1e-12);
    if a.is_finite() { (a - pad, b + pad) } else { (-1.0, 1.0) }
}

/// `<simulation>.svg`: the generalized coordinates and the surface deflection vs time.
pub fn history_svg(case: &AseCase, sim: &Simulation, title: &str) -> Result<String, String> {
    let names = case.model.structure().names();
    let t1 = sim.time.last().copied().filter(|t| *t > 0.0).unwrap_or(1.0);
    let q: Vec<Vec<(f64, f64)>> =
        (0..names.len()).map(|k| sim.time.iter().zip(&sim.q).map(|(t, q)| (*t, q[k])).collect()).collect();
    let acts = case.model.actuators();
    let d: Vec<Vec<(f64, f64)>> =
        (0..acts.len()).map(|k| sim.time.iter().zip(&sim.delta).map(|(t, x)| (*t, x[k])).collect()).collect();
    let mut buf = String::new();
    {
        let root: Area = SVGBackend::with_string(&mut buf, (1000, 800)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(e)?;
        let (upper, lower) = root.split_vertically(380);
        let (a, b) = bounds(&q);
        let mut cq = ChartBuilder::on(&upper)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t1, a..b)
            .map_err(e)?;
        cq.configure_mesh().x_desc("t (s)").y_desc("q (m, rad)").draw().map_err(e)?;
        for (k, pts) in q.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            cq.draw_series(LineSeries::new(pts.clone(), color.stroke_width(1)))
                .map_err(e)?
                .label(names[k].clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        cq.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw().map_err(e)?;
        let mut with_limits = d.clone();
        for a in acts {
            if let Some(l) = a.position_limit {
                with_limits.push(vec![(0.0, l), (0.0, -l)]);
            }
        }
        let (a0, b0) = bounds(&with_limits);
        let mut cd = ChartBuilder::on(&lower)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t1, a0..b0)
            .map_err(e)?;
        cd.configure_mesh().x_desc("t (s)").y_desc("δ (rad)").draw().map_err(e)?;
        for (k, pts) in d.iter().enumerate() {
            let color = Palette99::pick(names.len() + k).to_rgba();
            cd.draw_series(LineSeries::new(pts.clone(), color.stroke_width(1)))
                .map_err(e)?
                .label(acts[k].name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
            if let Some(l) = acts[k].position_limit {
                for y in [l, -l] {
                    cd.draw_series(LineSeries::new([(0.0, y), (t1, y)], RED.stroke_width(1))).map_err(e)?;
                }
            }
        }
        cd.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw().map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(buf)
}

/// Phase portraits of a simulation: q̇_k against q_k, one panel per generalized coordinate.
pub fn phase_svg(case: &AseCase, sim: &Simulation, title: &str) -> Result<String, String> {
    let names = case.model.structure().names().to_vec();
    let n = names.len();
    let mut buf = String::new();
    {
        let root: Area = SVGBackend::with_string(&mut buf, (500 * n.max(1) as u32, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(e)?;
        let panels = root.split_evenly((1, n.max(1)));
        for (k, panel) in panels.iter().enumerate().take(n) {
            let pts: Vec<(f64, f64)> = sim.q.iter().zip(&sim.q_dot).map(|(q, v)| (q[k], v[k])).collect();
            let (xa, xb) = bounds(&[pts.iter().map(|p| (p.0, p.0)).collect()]);
            let (ya, yb) = bounds(&[pts.iter().map(|p| (p.1, p.1)).collect()]);
            let mut c = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .caption(names[k].clone(), ("sans-serif", 16))
                .build_cartesian_2d(xa..xb, ya..yb)
                .map_err(e)?;
            c.configure_mesh().x_desc(format!("{} (m or rad)", names[k])).y_desc("rate (per s)").draw().map_err(e)?;
            c.draw_series(LineSeries::new(pts.clone(), Palette99::pick(k).to_rgba().stroke_width(1))).map_err(e)?;
            if let Some(p) = pts.first() {
                c.draw_series(std::iter::once(Circle::new(*p, 4, GREEN.filled()))).map_err(e)?;
            }
        }
        root.present().map_err(e)?;
    }
    Ok(buf)
}
