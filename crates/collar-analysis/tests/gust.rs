//! Gusts and turbulence: CS-25 gust velocities, the von Kármán spectrum, the 1 − cos response of a
//! typical section against an independent integration, and time- versus frequency-domain RMS.

use collar_analysis::gust::{
    GustError, GustSystem, OneMinusCosine, VonKarman, cs25_reference_velocity, flight_profile_alleviation,
};
use collar_core::aero::RationalGaf;
use collar_structure::{GeneralizedModel, TypicalSection};
use faer::Mat;
use std::f64::consts::PI;

#[test]
fn cs25_reference_and_design_gust_velocities() {
    // CS-25.341(a)(5): 17.07 m/s EAS at sea level, 13.41 at 15 000 ft, 6.36 at 60 000 ft, linear between.
    assert!((cs25_reference_velocity(0.0).unwrap() - 17.07).abs() < 1e-12);
    assert!((cs25_reference_velocity(4572.0).unwrap() - 13.41).abs() < 1e-12);
    assert!((cs25_reference_velocity(18_288.0).unwrap() - 6.36).abs() < 1e-12);
    assert!((cs25_reference_velocity(2286.0).unwrap() - 0.5 * (17.07 + 13.41)).abs() < 1e-12);
    assert!(cs25_reference_velocity(20_000.0).is_err());
    // U_ds = U_ref F_g (H/107)^(1/6), EAS → TAS by √(ρ₀/ρ).
    let g = OneMinusCosine::cs25(107.0, 17.07, 1.0, 1.225).unwrap();
    assert!((g.amplitude - 17.07).abs() < 1e-12);
    let g = OneMinusCosine::cs25(9.0, 17.07, 0.8, 1.225 / 4.0).unwrap();
    assert!((g.amplitude - 17.07 * 0.8 * (9.0f64 / 107.0).powf(1.0 / 6.0) * 2.0).abs() < 1e-12);
    assert!(
        matches!(OneMinusCosine::cs25(5.0, 17.07, 1.0, 1.225), Err(GustError::Invalid(m)) if m.contains("9 … 107 m"))
    );
    // The profile: zero at both ends, U_ds at s = H, zero outside.
    assert!(g.velocity(0.0).abs() < 1e-15 && (g.velocity(9.0) - g.amplitude).abs() < 1e-12);
    assert!(g.velocity(18.0).abs() < 1e-12 && g.velocity(18.1) == 0.0 && g.velocity(-1.0) == 0.0);
    // F_g: R1 = 0.85, R2 = 0.75, Z_mo = 12 500 m → ½(0.835958 + 0.768929) (by hand).
    // CS-25.341(b)(3): U_σ 27.43 m/s at sea level, 24.08 m/s at 7315 m and above.
    assert!((collar_analysis::gust::cs25_turbulence_intensity(0.0).unwrap() - 27.43).abs() < 1e-12);
    assert!((collar_analysis::gust::cs25_turbulence_intensity(3657.5).unwrap() - 25.755).abs() < 1e-12);
    assert!((collar_analysis::gust::cs25_turbulence_intensity(12_000.0).unwrap() - 24.08).abs() < 1e-12);
    let fg = flight_profile_alleviation(0.85, 0.75, 12_500.0).unwrap();
    assert!((fg - 0.802_444).abs() < 1e-6, "F_g = {fg}");
}

/// ∫₀^∞ Φ_w dω = σ²: trapezoidal rule on a log grid to 10⁴ rad/s plus the analytic ω^(−5/3) tail.
#[test]
fn von_karman_spectrum_integrates_to_the_variance() {
    let vk = VonKarman { sigma: 2.5, scale_length: 762.0 };
    let v = 200.0;
    let n = 20_000;
    let (lo, hi) = (1e-7f64, 1e4f64);
    let w: Vec<f64> = (0..=n).map(|i| lo * (hi / lo).powf(i as f64 / n as f64)).collect();
    let mut integral = vk.psd(lo, v) * lo; // the flat part below lo
    for i in 1..=n {
        integral += 0.5 * (w[i] - w[i - 1]) * (vk.psd(w[i], v) + vk.psd(w[i - 1], v));
    }
    // Tail: Φ → C ω^(−5/3) with C = Φ(hi) hi^(5/3); ∫_hi^∞ = (3/2) C hi^(−2/3).
    integral += 1.5 * vk.psd(hi, v) * hi;
    assert!((integral / (vk.sigma * vk.sigma) - 1.0).abs() < 1e-4, "∫Φ = {integral}");
    // A realization's mean square is the spectrum's integral up to ω_max.
    let t: Vec<f64> = (0..50_000).map(|k| k as f64 * 0.04).collect();
    let series = vk.realize(v, 20.0, 1000, 7, &t);
    let ms = series.iter().map(|x| x * x).sum::<f64>() / series.len() as f64;
    let band: f64 = (0..1000).map(|k| vk.psd((k as f64 + 0.5) * 0.02, v) * 0.02).sum();
    assert!((ms / band - 1.0).abs() < 0.03, "mean square {ms} vs {band}");
    assert_eq!(series[..10], vk.realize(v, 20.0, 1000, 7, &t[..10])[..], "reproducible from the seed");
}

/// Hodges & Pierce-like typical section (b = 1 m, a = −0.2, x_α = 0.1, r_α² = 0.25,
/// ω_h = 5, ω_α = 15 rad/s, m = 50 kg/m) with quasi-steady strip aerodynamics per unit span:
/// lift L = q∞ (2b) 2π (α + ḣ/V + w_g/V) at the aerodynamic centre, e = (a + ½) b ahead of the
/// elastic axis; h positive down.
fn section() -> (GeneralizedModel, RationalGaf, Mat<f64>, f64) {
    let ts = TypicalSection {
        semichord: 1.0,
        elastic_axis: -0.2,
        static_unbalance: 0.1,
        radius_of_gyration: 0.5,
        plunge_frequency: 5.0,
        pitch_frequency: 15.0,
        plunge_damping_ratio: 0.01,
        pitch_damping_ratio: 0.01,
        mass: 50.0,
    };
    let model = ts.model().unwrap();
    let (s, a, e, la) = (2.0, 2.0 * PI, 0.3, 1.0);
    let a0 = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 1) => -s * a,
        (1, 1) => s * a * e,
        _ => 0.0,
    });
    // ḣ/V = (L_a/V) ḣ / L_a.
    let a1 = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 0) => -s * a / la,
        (1, 0) => s * a * e / la,
        _ => 0.0,
    });
    let gust = Mat::from_fn(2, 1, |i, _| if i == 0 { -s * a } else { s * a * e });
    (model, RationalGaf { a0, a1, a2: Mat::zeros(2, 2), lags: vec![] }, gust, la)
}

/// The 1 − cos response from the exact first-order-hold stepping equals an independent RK4
/// integration of the second-order equations (written out here, step 100× smaller) to 1e-3 of
/// the peak.
#[test]
fn one_minus_cosine_response_matches_an_independent_integration() {
    let (model, aero, gust, la) = section();
    let (v, rho) = (10.0, 1.225); // 70 % of the flutter speed (≈ 14 m/s)
    let sys = GustSystem::aeroelastic(&model, &aero, &gust, la, v, rho).unwrap();
    let g = OneMinusCosine { gradient: 30.0, amplitude: 5.0 };
    let dt = 1e-3;
    let t_end = g.duration(v) + 2.0;
    let r = sys.one_minus_cosine(&g, v, dt, t_end).unwrap();

    // Reference: M q̈ + C q̇ + K q = q∞ [A0 q + A1 (L/V) q̇ + G w_g/V], RK4 at dt/100.
    let q = 0.5 * rho * v * v;
    let (m, c, k) = (model.mass(), model.damping(), model.stiffness());
    let minv = {
        let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
        [[m[(1, 1)] / det, -m[(0, 1)] / det], [-m[(1, 0)] / det, m[(0, 0)] / det]]
    };
    let rhs = |t: f64, x: [f64; 4]| -> [f64; 4] {
        let w = g.velocity(v * t);
        let mut f = [0.0; 2];
        for i in 0..2 {
            f[i] = q * gust[(i, 0)] * w / v;
            for j in 0..2 {
                f[i] += -k[(i, j)] * x[j] - c[(i, j)] * x[2 + j]
                    + q * (aero.a0[(i, j)] * x[j] + aero.a1[(i, j)] * la / v * x[2 + j]);
            }
        }
        [x[2], x[3], minv[0][0] * f[0] + minv[0][1] * f[1], minv[1][0] * f[0] + minv[1][1] * f[1]]
    };
    let h = dt / 100.0;
    let mut x = [0.0; 4];
    let mut reference = vec![[0.0; 2]];
    for step in 0..(r.time.len() - 1) * 100 {
        let t = step as f64 * h;
        let add =
            |a: [f64; 4], b: [f64; 4], s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2], a[3] + s * b[3]];
        let k1 = rhs(t, x);
        let k2 = rhs(t + h / 2.0, add(x, k1, h / 2.0));
        let k3 = rhs(t + h / 2.0, add(x, k2, h / 2.0));
        let k4 = rhs(t + h, add(x, k3, h));
        for i in 0..4 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if (step + 1) % 100 == 0 {
            reference.push([x[0], x[1]]);
        }
    }
    for o in 0..2 {
        let peak = r.peak(o).0;
        assert!(peak > 0.0);
        let err = r.outputs[o].iter().zip(&reference).map(|(a, b)| (a - b[o]).abs()).fold(0.0, f64::max);
        assert!(err <= 1e-3 * peak, "output {o}: max error {err:e}, peak {peak:e}");
    }
    // An upward gust lifts the section (h positive down goes negative) and pitches it nose up.
    assert!(r.outputs[0].iter().copied().fold(0.0, f64::min) < 0.0);
    assert!(r.outputs[1].iter().copied().fold(0.0, f64::max) > 0.0);

    // The worst of a gradient sweep is the largest peak, and the sweep is not flat.
    let (peaks, worst) = sys
        .worst_gust(1, &[9.0, 20.0, 40.0, 80.0, 107.0], |h| 5.0 * (h / 107.0f64).powf(1.0 / 6.0), v, 2e-3, 1.0)
        .unwrap();
    assert!(peaks.iter().all(|p| p.1 <= peaks[worst].1));
    assert!(peaks[worst].1 > 1.2 * peaks.iter().map(|p| p.1).fold(f64::INFINITY, f64::min));
}

/// Continuous turbulence: the RMS from the output PSD ∫|H|² Φ dω equals the RMS of the simulated
/// response to a random-phase realization of the same spectrum within sampling error (3 %).
#[test]
fn turbulence_rms_in_time_and_frequency_domain_agree() {
    let (model, aero, gust, la) = section();
    let (v, rho) = (10.0, 1.225); // 70 % of the flutter speed (≈ 14 m/s)
    let sys = GustSystem::aeroelastic(&model, &aero, &gust, la, v, rho).unwrap();
    // A short scale length puts the turbulence energy near the section's modes at this low speed.
    let vk = VonKarman { sigma: 1.0, scale_length: 20.0 };
    let (omega_max, components) = (60.0, 1500);
    let dw = omega_max / components as f64;
    let omegas: Vec<f64> = (0..=components).map(|k| k as f64 * dw).collect();
    let dt = 0.005;
    let t: Vec<f64> = (0..100_000).map(|k| k as f64 * dt).collect();
    let w = vk.realize(v, omega_max, components, 11, &t);
    let r = sys.simulate(&w, dt).unwrap();
    let skip = 4000; // 20 s of start-up transient
    for o in 0..2 {
        let spectral = sys.turbulence(o, &vk, v, &omegas);
        let y = &r.outputs[o][skip..];
        let rms = (y.iter().map(|x| x * x).sum::<f64>() / y.len() as f64).sqrt();
        assert!((rms / spectral.rms - 1.0).abs() < 0.03, "output {o}: time {rms:e} vs spectral {:e}", spectral.rms);
        assert!((spectral.a_bar - spectral.rms).abs() < 1e-15, "σ_w = 1: Ā = σ_y");
        // N₀ lies between the coupled modes' frequencies (0.8 … 2.4 Hz here).
        assert!(spectral.n0 > 0.3 && spectral.n0 < 3.0, "N0 = {}", spectral.n0);
    }
}

/// Bad input: above the flutter speed the simulation refuses the unstable system; a lag root
/// that is not positive, and mismatched sizes, are errors.
#[test]
fn unstable_systems_and_bad_models_are_refused() {
    let (model, aero, gust, la) = section();
    let sys = GustSystem::aeroelastic(&model, &aero, &gust, la, 400.0, 1.225).unwrap();
    let e = sys.simulate(&[0.0, 1.0, 0.0], 1e-3).unwrap_err();
    assert!(e.to_string().contains("unstable"), "{e}");
    let mut lagged = aero.clone();
    lagged.lags.push((-0.3, Mat::zeros(2, 2)));
    let e = GustSystem::aeroelastic(&model, &lagged, &gust, la, 40.0, 1.225).unwrap_err();
    assert!(e.to_string().contains("lag root -0.3"), "{e}");
    let e = GustSystem::aeroelastic(&model, &aero, &Mat::zeros(3, 1), la, 40.0, 1.225).unwrap_err();
    assert!(e.to_string().contains("gust column 3×1"), "{e}");
}

/// A high-aspect-ratio rectangular wing (chord 1 m, L_a = b = 0.5 m, half span 20 m with a
/// symmetry wall: AR = 40) in rigid heave: the DLM gust column (gust reference at the leading
/// edge) fitted by Roger's lag-only form with four lags is within 2 % of the table over
/// 0 ≤ k ≤ 2, and the lift growth in a short 1 − cos gust (H = 5 chords) follows the
/// convolution of the gust with Küssner's function ψ(s) = 1 − 0.5 e^{−0.13 s} − 0.5 e^{−s}
/// (s in semichords), normalized by the quasi-steady lift, within 8 % of the peak (measured 7 %:
/// finite span, the fit, Küssner's approximation); the quasi-steady column alone misses it by 47 %.
#[test]
fn lagged_gust_column_fits_the_lattice_and_follows_kussner() {
    use collar_aero::lattice::gaf::{BoxModes, GafOptions, gust_column};
    use collar_aero::{Division, Lattice, Surface, Symmetry};
    use collar_analysis::gust::{GustOutputs, RationalGust};
    use faer::c64;
    let lattice = Lattice::new(vec![Surface {
        name: "wing".into(),
        root_leading_edge: [0.0, 0.0, 0.0],
        root_chord: 1.0,
        tip_leading_edge: [0.0, 20.0, 0.0],
        tip_chord: 1.0,
        chordwise: Division::Uniform(8),
        spanwise: Division::Uniform(20),
    }])
    .unwrap();
    let la = 0.5;
    let mut options = GafOptions::new(la);
    options.symmetry = Symmetry::Symmetric.into();
    let modes = BoxModes::from_displacement_field(&lattice, vec!["heave".into()], |_, _| glam::DVec3::Z);
    let ks: Vec<f64> = (0..=20).map(|i| 0.1 * i as f64).collect();
    let table: Vec<collar_core::linalg::CMat> = ks
        .iter()
        .map(|&k| {
            let col = gust_column(&lattice, &modes, 0.0, k, 0.0, options).unwrap();
            Mat::from_fn(1, 1, |i, _| col[i])
        })
        .collect();
    let lags = collar_rom::rfa::default_lags(2.0, 4);
    let fit = collar_rom::rfa::roger_matrices(&ks, &table, &lags, true, false).unwrap();
    let err = fit.entry_error(&ks, &table)[(0, 0)];
    assert!(err < 0.02, "gust column fit error {err}");
    // The phase lag is large (the gust takes two semichords to cross): over 45° at k = 2.
    let phase = table.last().unwrap()[(0, 0)].arg() - table[0][(0, 0)].arg();
    assert!(phase < -0.75, "phase {phase}");
    let g0 = fit.a0[(0, 0)];
    assert!(g0 > 0.0 && fit.eval(c64::new(0.0, 0.0))[(0, 0)].re == g0);

    // A heavy, stiff wing (heave frequency 50 Hz, mass 1e6 kg): the aerodynamic force is the
    // rigid wing's gust lift.
    let (mass, omega) = (1e6, 2.0 * PI * 50.0);
    let structure = GeneralizedModel::new(
        vec!["heave".into()],
        Mat::from_fn(1, 1, |_, _| mass),
        Mat::from_fn(1, 1, |_, _| 2.0 * 0.02 * omega * mass),
        Mat::from_fn(1, 1, |_, _| omega * omega * mass),
    )
    .unwrap();
    let zero = |r: usize, c: usize| Mat::<f64>::zeros(r, c);
    let aero = RationalGaf { a0: zero(1, 1), a1: zero(1, 1), a2: zero(1, 1), lags: vec![] };
    let gust = RationalGust { g0: fit.a0.clone(), lags: fit.lags.clone() };
    let mut outputs = GustOutputs::coordinates(1, &[], &lags);
    outputs.displacement = zero(1, 1);
    outputs.aerodynamic_gust = gust.clone();
    let (v, rho) = (50.0, 1.225);
    let sys = GustSystem::lagged(&structure, &aero, &gust, &outputs, la, v, rho).unwrap();
    let g = OneMinusCosine { gradient: 5.0, amplitude: 1.0 };
    let dt = 1e-4;
    let r = sys.one_minus_cosine(&g, v, dt, g.duration(v) + 0.5).unwrap();
    let q_inf = 0.5 * rho * v * v;
    let quasi_steady = q_inf * g0 / v; // lift per m/s of gust, steady
    // Reference: L(s)/L_qs = ∫₀^s ψ(s − σ) dw/dσ dσ (w in units of the peak), midpoint rule.
    let psi = |s: f64| 1.0 - 0.5 * (-0.13 * s).exp() - 0.5 * (-s).exp();
    let h_semichords = g.gradient / la;
    let dwds = |s: f64| {
        if (0.0..=2.0 * h_semichords).contains(&s) {
            0.5 * PI / h_semichords * (PI * s / h_semichords).sin()
        } else {
            0.0
        }
    };
    let kussner = |s: f64| {
        let m = 4000;
        let ds = s / m as f64;
        (0..m).map(|i| (i as f64 + 0.5) * ds).map(|x| psi(s - x) * dwds(x) * ds).sum::<f64>()
    };
    let mut worst: f64 = 0.0;
    let mut worst_qs: f64 = 0.0;
    let peak_ref = (0..200).map(|i| kussner(0.2 * i as f64)).fold(0.0, f64::max);
    for (t, y) in r.time.iter().zip(&r.outputs[0]).step_by(50) {
        let s = v * t / la;
        let reference = kussner(s);
        worst = worst.max((y / quasi_steady - reference).abs());
        worst_qs = worst_qs.max((g.velocity(v * t) - reference).abs());
    }
    eprintln!("Küssner: peak {peak_ref:.4}, max deviation lagged {worst:.4}, quasi-steady {worst_qs:.4}, fit {err:.4}");
    // Measured: 0.053 of a 0.763 peak (7 %; finite span, the 2 % fit and Küssner's own
    // approximation), against 0.36 (47 %) for the quasi-steady column.
    assert!(worst < 0.08 * peak_ref, "lagged column vs Küssner: {worst} of {peak_ref}");
    assert!(worst_qs > 5.0 * worst, "the quasi-steady column is no better: {worst_qs}");
}
