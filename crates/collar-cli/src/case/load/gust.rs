//! `[analysis] kind = "gust"`: a restrained finite-element structure, a doublet lattice with its
//! gust column, the flight condition, CS-25 gusts and optional von Kármán turbulence.

use super::trim::validate_monitors;
use super::{Diagnostics, doublet_lattice_section, finite_element, kind_of, lattice_and_modes, section, sweep_values};
use crate::case::schema::{RawFiniteElement, RawGust, RawTop};
use crate::case::{GustCase, Loaded};
use collar_analysis::gust::{OneMinusCosine, VonKarman, cs25_reference_velocity, cs25_turbulence_intensity};
use collar_core::flight::isa;
use collar_structure::fe::modal::ModalModel;
use std::path::Path;
use toml::Spanned;
use toml::de::DeValue;

/// Build a gust case.
pub(super) fn build_gust(
    d: &mut Diagnostics<'_>,
    base: &Path,
    path: &Path,
    top: RawTop,
    sections: [Option<&Spanned<DeValue<'_>>>; 3],
) -> Option<Loaded> {
    let [structure, aero, analysis] = sections;
    let a: RawGust = analysis.and_then(|v| section(d, "analysis", v))?;
    if !(a.speed_m_s.is_finite() && a.speed_m_s > 0.0) {
        d.at("analysis.speed_m_s", format!("expected a true air speed > 0 m/s, got {}", a.speed_m_s));
    }
    let density = match a.density_kg_m3 {
        Some(rho) if rho.is_finite() && rho > 0.0 => Some(rho),
        Some(rho) => {
            d.at("analysis.density_kg_m3", format!("expected a density > 0 kg/m³, got {rho}"));
            None
        }
        None => match isa(a.altitude_m) {
            Some(atm) => Some(atm.density),
            None => {
                d.at("analysis.altitude_m", format!("altitude {} m is outside the ISA table", a.altitude_m));
                None
            }
        },
    };
    let u_ref = match a.reference_gust_velocity_m_s {
        Some(u) if u.is_finite() && u > 0.0 => Some(u),
        Some(u) => {
            d.at("analysis.reference_gust_velocity_m_s", format!("expected U_ref > 0 m/s, got {u}"));
            None
        }
        None => cs25_reference_velocity(a.altitude_m).map_err(|e| d.at("analysis.altitude_m", e.to_string())).ok(),
    };
    if !(a.alleviation_factor > 0.0 && a.alleviation_factor <= 1.0) {
        d.at("analysis.alleviation_factor", format!("expected 0 < F_g ≤ 1, got {}", a.alleviation_factor));
    }
    if a.lag_count == 0 {
        d.at("analysis.lag_count", "expected at least one lag root (the gust column needs them)");
    }
    if let Some(dt) = a.time_step_s
        && !(dt.is_finite() && dt > 0.0)
    {
        d.at("analysis.time_step_s", format!("expected a time step > 0 s, got {dt}"));
    }
    if !(a.time_after_s.is_finite() && a.time_after_s >= 0.0) {
        d.at("analysis.time_after_s", format!("expected a time ≥ 0 s, got {}", a.time_after_s));
    }
    let gradients = match &a.gradients_m {
        Some(v) => sweep_values(d, "analysis.gradients_m", v),
        None => Some((0..10).map(|i| 9.0 + (107.0 - 9.0) * i as f64 / 9.0).collect()),
    };
    if let Some(h) = gradients.as_ref().and_then(|g| g.iter().find(|h| !(9.0..=107.0).contains(*h))) {
        d.at("analysis.gradients_m", format!("gust gradient distance {h} m is outside CS-25's 9 … 107 m"));
    }
    let turbulence = a.turbulence.as_ref().and_then(|t| {
        let sigma = match t.intensity_m_s {
            Some(s) if s.is_finite() && s > 0.0 => Some(s),
            Some(s) => {
                d.at("analysis.turbulence.intensity_m_s", format!("expected σ_w > 0 m/s, got {s}"));
                None
            }
            None => cs25_turbulence_intensity(a.altitude_m)
                .map(|u| u * a.alleviation_factor)
                .map_err(|e| d.at("analysis.altitude_m", e.to_string()))
                .ok(),
        };
        if !(t.scale_length_m.is_finite() && t.scale_length_m > 0.0) {
            d.at("analysis.turbulence.scale_length_m", format!("expected L > 0 m, got {}", t.scale_length_m));
        }
        if !(t.max_frequency_hz.is_finite() && t.max_frequency_hz > 0.0) {
            d.at("analysis.turbulence.max_frequency_hz", format!("expected > 0 Hz, got {}", t.max_frequency_hz));
        }
        if t.points < 10 {
            d.at("analysis.turbulence.points", format!("expected at least 10 frequency intervals, got {}", t.points));
        }
        let w_max = 2.0 * std::f64::consts::PI * t.max_frequency_hz;
        let omegas = (0..=t.points).map(|i| w_max * i as f64 / t.points as f64).collect();
        Some((VonKarman { sigma: sigma?, scale_length: t.scale_length_m }, omegas))
    });

    let Some(sv) = structure else {
        d.at("structure", "the case has no [structure] section");
        return None;
    };
    let kind = kind_of(d, "structure", sv, &super::STRUCTURE_KINDS)?;
    if kind != "finite-element" {
        d.at(
            "structure.kind",
            format!(
                "a gust analysis needs a \"finite-element\" structure (mode shapes at grids and the mass of the inertial loads), not \"{kind}\""
            ),
        );
        return None;
    }
    let raw_fe: RawFiniteElement = section(d, "structure", sv)?;
    let fe = finite_element(d, base, &raw_fe)?;
    let modal = ModalModel::from_solution(&fe.model, &fe.solution, fe.damping_ratios.as_deref());
    let f_max = modal.frequencies_hz.iter().copied().fold(0.0, f64::max);
    if let Some(f) = modal.frequencies_hz.iter().find(|f| **f < 1e-4 * f_max.max(1e-300)) {
        d.at(
            "structure",
            format!("the structure has a rigid-body mode ({f:.3e} Hz): a gust analysis needs a restrained structure"),
        );
        return None;
    }
    let generalized = modal.to_generalized().map_err(|e| d.at("structure", e.to_string())).ok()?;
    let raw = doublet_lattice_section(d, aero, "a gust analysis")?;
    if !raw.controls.is_empty() {
        d.at("aero.controls", "control surfaces are used by trim analyses only");
    }
    let ks = raw.reduced_frequencies.clone();
    let good_ks =
        ks.len() >= 3 && ks[0] == 0.0 && ks.iter().all(|k| k.is_finite()) && ks.windows(2).all(|w| w[1] > w[0]);
    if !good_ks {
        d.at("aero.reduced_frequencies", "a gust analysis needs at least 3 increasing reduced frequencies from k = 0");
    }
    if raw.rational_approximation.is_some() {
        d.at(
            "aero.rational_approximation",
            "a gust analysis fits its own Roger approximation: set `analysis.lag_count`",
        );
    }
    let (lattice, modes, options, transfer) = lattice_and_modes(d, &raw, a.mach, Some(&modal))?;
    let monitors = validate_monitors(d, &a.monitors, &fe.model)?;
    let mut grids = Vec::new();
    for id in &a.grids {
        match fe.model.grids.iter().position(|g| g.id == *id) {
            Some(i) => grids.push(i),
            None => d.at("analysis.grids", format!("grid {id} is not in the model")),
        }
    }
    let (gradients, density, u_ref) = (gradients?, density?, u_ref?);
    if !d.errors.is_empty() {
        return None;
    }
    let mut amplitudes = Vec::new();
    for &h in &gradients {
        match OneMinusCosine::cs25(h, u_ref, a.alleviation_factor, density) {
            Ok(g) => amplitudes.push(g.amplitude),
            Err(e) => {
                d.at("analysis.gradients_m", e.to_string());
                return None;
            }
        }
    }
    let speed = a.speed_m_s;
    let h_min = gradients.iter().copied().fold(f64::INFINITY, f64::min);
    let time_step = a.time_step_s.unwrap_or_else(|| (1.0 / f_max).min(2.0 * h_min / speed) / 50.0);
    Some(Loaded::Gust(Box::new(GustCase {
        path: path.to_path_buf(),
        title: top.title,
        model: fe.model,
        modal,
        structure: generalized,
        lattice,
        modes,
        options,
        transfer,
        mach: raw.mach,
        reduced_frequencies: ks,
        lag_count: a.lag_count,
        speed,
        density,
        gradients,
        amplitudes,
        time_step,
        time_after: a.time_after_s,
        grids,
        monitors,
        turbulence,
    })))
}
