//! Rational function approximations of real doublet-lattice GAF tables (the BACT wing, two rigid
//! modes, and the AGARD 445.6 plate wing, six elastic modes), built by collar's own case loader.
//! Errors are FitReport's: per entry, max over k of |H_fit − H| / max over k of |H_ij|; overall,
//! max over entries and k of |H_fit − H| / max over entries and k of |H|.

use collar_aero::GafTable;
use collar_cli::case::{AeroModel, Loaded, load};
use collar_rom::minimum_state::{MinimumStateOptions, default_poles, minimum_state, minimum_state_optimized};
use collar_rom::rfa::{default_lags, roger_optimized};
use faer::c64;
use std::path::Path;

fn table(case: &str) -> GafTable {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(case);
    let Ok(Loaded::Flutter(c)) = load(&path) else { panic!("{case} does not load as a flutter case") };
    match c.aero.source() {
        AeroModel::DoubletLattice(t, _) => t.table().clone(),
        _ => panic!("{case} is not a doublet-lattice case"),
    }
}

/// Overall error of a frequency response against the table (FitReport's normalisation).
fn overall(table: &GafTable, eval: impl Fn(f64) -> collar_core::linalg::CMat) -> f64 {
    let scale = table.matrices.iter().map(collar_core::linalg::max_abs_c).fold(0.0, f64::max);
    let worst = table
        .reduced_frequencies
        .iter()
        .zip(&table.matrices)
        .map(|(&k, h)| collar_core::linalg::max_abs_c(&(&eval(k) - h)))
        .fold(0.0, f64::max);
    worst / scale
}

/// BACT DLM table (2 modes, 16 k ∈ [0, 1]): minimum state with 4 optimised poles within 1 %
/// overall, exact at k = 0; the state-space realization (4 states) reproduces the table within the
/// same error; Roger with the same 4 states (2 lags, optimised) is compared.
#[test]
fn minimum_state_fits_the_bact_dlm_table_within_one_percent_with_four_states() {
    let t = table("examples/bact-dlm/open-loop.toml");
    let k_max = t.reduced_frequencies.iter().copied().fold(0.0, f64::max);
    let start = default_poles(k_max, 4);
    let fit = minimum_state_optimized(&t, &start, &MinimumStateOptions::with_poles(vec![]), 200).unwrap();
    let ss = fit.gaf.state_space(t.reference_length).unwrap();
    assert_eq!(ss.states(), 4);
    let e_ss = overall(&t, |k| ss.eval(c64::new(0.0, k)));
    let (_, roger2) = roger_optimized(&t, &default_lags(k_max, 2), true, 200).unwrap();
    eprintln!(
        "BACT DLM: minimum state 4 states overall {:.3e} worst entry {:.3e} (poles {:?}), state space {e_ss:.3e}; Roger 2 lags (4 states) overall {:.3e} worst entry {:.3e}",
        fit.report.overall_error,
        fit.report.worst_entry_error(),
        fit.gaf.poles,
        roger2.overall_error,
        roger2.worst_entry_error()
    );
    assert!(fit.report.overall_error < 0.01, "{}", fit.report.overall_error);
    assert!(e_ss < 0.01 && (e_ss - fit.report.overall_error).abs() < 1e-9, "{e_ss}");
    assert!(fit.report.worst_entry_error() <= roger2.worst_entry_error() * (1.0 + 1e-9));
    let d0 = collar_core::linalg::max_abs_c(&(&ss.eval(c64::new(0.0, 0.0)) - &t.matrices[0]));
    assert!(d0 < 1e-10 * collar_core::linalg::max_abs_c(&t.matrices[0]), "{d0}");
}

/// AGARD 445.6 DLM table of examples/rfa-dlm (6 elastic modes, 12 k ∈ [0, 1.6]): minimum state with 8 states (default
/// poles) within 1 % overall; with 6 states it beats Roger with the same 6 states (one lag, optimised).
#[test]
fn minimum_state_fits_a_six_mode_flexible_wing_table() {
    let t = table("examples/rfa-dlm/minimum-state.toml");
    assert_eq!(t.coordinates.len(), 6);
    let k_max = t.reduced_frequencies.iter().copied().fold(0.0, f64::max);
    let fit8 = minimum_state(&t, &MinimumStateOptions::with_poles(default_poles(k_max, 8))).unwrap();
    let ss = fit8.gaf.state_space(t.reference_length).unwrap();
    let e_ss = overall(&t, |k| ss.eval(c64::new(0.0, k)));
    let fit6 = minimum_state(&t, &MinimumStateOptions::with_poles(default_poles(k_max, 6))).unwrap();
    let (_, roger1) = roger_optimized(&t, &default_lags(k_max, 1), true, 100).unwrap();
    eprintln!(
        "AGARD DLM: minimum state 8 states overall {:.3e} (state space {e_ss:.3e}), 6 states {:.3e}; Roger 1 lag (6 states) {:.3e}",
        fit8.report.overall_error, fit6.report.overall_error, roger1.overall_error
    );
    assert!(fit8.report.overall_error < 0.01, "{}", fit8.report.overall_error);
    assert!(e_ss < 0.01 && (e_ss - fit8.report.overall_error).abs() < 1e-9, "{e_ss}");
    assert!(fit6.report.overall_error < roger1.overall_error);
}
