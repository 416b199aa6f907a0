//! The fit report of a rational function approximation: `rfa.csv` (every tabulated point and
//! entry, tabulated vs fitted, with the error relative to the entry's largest tabulated magnitude),
//! `rfa-entries.csv` (the per-entry error) and `rfa.svg` (Re and Im of a few entries vs k:
//! tabulated points as circles, the fit as a line sampled between them).

use collar_aero::GafTable;
use collar_core::aero::FrequencyDomainAero;
use collar_rom::rfa::FitReport;
use plotters::prelude::*;

/// The three files' contents.
pub struct RfaFiles {
    /// `rfa.csv`.
    pub points: String,
    /// `rfa-entries.csv`.
    pub entries: String,
    /// `rfa.svg`.
    pub svg: String,
}

/// The entries drawn: the diagonal and the first row, at most four.
fn drawn(n: usize) -> Vec<(usize, usize)> {
    let mut e: Vec<(usize, usize)> = (0..n).map(|i| (i, i)).collect();
    e.extend((1..n).map(|j| (0, j)));
    e.truncate(4);
    e
}

/// Build the fit-report files of `fit` against `table`.
pub fn rfa_files(
    table: &GafTable,
    fit: &dyn FrequencyDomainAero,
    report: &FitReport,
    method: &str,
) -> Result<RfaFiles, String> {
    let n = table.coordinates.len();
    let names = &table.coordinates;
    let ks = &table.reduced_frequencies;
    let fitted: Vec<_> = ks.iter().map(|&k| fit.gaf(k)).collect::<Result<_, _>>().map_err(|e| e.to_string())?;
    let scale = |i: usize, j: usize| table.matrices.iter().map(|h| h[(i, j)].norm()).fold(0.0, f64::max);
    let mut points = String::from("k,row,column,entry,tabulated_re,tabulated_im,fitted_re,fitted_im,error\n");
    for (t, &k) in ks.iter().enumerate() {
        for i in 0..n {
            for j in 0..n {
                let (h, f) = (table.matrices[t][(i, j)], fitted[t][(i, j)]);
                let s = scale(i, j);
                let err = if s > 0.0 { (f - h).norm() / s } else { 0.0 };
                points.push_str(&format!(
                    "{k:e},{},{},{}/{},{:e},{:e},{:e},{:e},{err:e}\n",
                    i + 1,
                    j + 1,
                    names[i],
                    names[j],
                    h.re,
                    h.im,
                    f.re,
                    f.im
                ));
            }
        }
    }
    let mut entries = String::from("row,column,entry,max_abs_tabulated,error\n");
    for i in 0..n {
        for j in 0..n {
            entries.push_str(&format!(
                "{},{},{}/{},{:e},{:e}\n",
                i + 1,
                j + 1,
                names[i],
                names[j],
                scale(i, j),
                report.entry_error[(i, j)]
            ));
        }
    }
    // Plot: one panel per drawn entry, Re and Im vs k.
    let k_max = ks.iter().copied().fold(0.0, f64::max);
    let fine: Vec<f64> = (0..=200).map(|i| k_max * i as f64 / 200.0).collect();
    let curve: Vec<_> = fine.iter().map(|&k| fit.gaf(k)).collect::<Result<_, _>>().map_err(|e| e.to_string())?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 800)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<std::io::Error>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let title = format!(
            "{method} fit: overall error {:.2e}, worst entry {:.2e}",
            report.overall_error,
            report.worst_entry_error()
        );
        let root = root.titled(&title, ("sans-serif", 22)).map_err(e)?;
        let entries_drawn = drawn(n);
        let panels = root.split_evenly((2, 2));
        for (panel, &(i, j)) in panels.iter().zip(&entries_drawn) {
            let values = table.matrices.iter().chain(curve.iter()).flat_map(|h| [h[(i, j)].re, h[(i, j)].im]);
            let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
            let pad = 0.05 * (hi - lo).max(1e-12);
            let mut chart = ChartBuilder::on(panel)
                .margin(10)
                .caption(
                    format!("H[{}/{}], error {:.2e}", names[i], names[j], report.entry_error[(i, j)]),
                    ("sans-serif", 16),
                )
                .x_label_area_size(35)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..k_max.max(1e-12), (lo - pad)..(hi + pad))
                .map_err(e)?;
            chart.configure_mesh().x_desc("reduced frequency k").draw().map_err(e)?;
            for (part, colour) in [(0, BLUE), (1, RED)] {
                let pick = |h: &collar_core::linalg::CMat| if part == 0 { h[(i, j)].re } else { h[(i, j)].im };
                let label = if part == 0 { "Re" } else { "Im" };
                chart
                    .draw_series(LineSeries::new(fine.iter().zip(&curve).map(|(&k, h)| (k, pick(h))), colour))
                    .map_err(e)?
                    .label(format!("{label} fitted"))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour));
                chart
                    .draw_series(ks.iter().zip(&table.matrices).map(|(&k, h)| Circle::new((k, pick(h)), 3, colour)))
                    .map_err(e)?
                    .label(format!("{label} tabulated"))
                    .legend(move |(x, y)| Circle::new((x + 8, y), 3, colour));
            }
            chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(e)?;
        }
        root.present().map_err(e)?;
    }
    Ok(RfaFiles { points, entries, svg })
}
