//! BACT closed loop (thesis §5.2; `shared/reference/bact.md`): the open-loop model as written
//! (quasi-steady derivatives, C_Mδ and the rate derivatives missing and taken as 0), the flap
//! driven by Waszak's second-order actuator (ω_n = 165.3 rad/s, ζ = 0.56) with the plunge–flap
//! inertial coupling S_hδ = 1.28e-2 kg m, and the thesis's PI flutter suppressor
//! δ = (D_P + D_I/s) q designed by the genetic algorithm.

use collar_aero::SectionDerivatives;
use collar_analysis::ase::design::{PiDesignProblem, design_pi, stretched_target};
use collar_analysis::ase::simulate::{SimulationOptions, simulate};
use collar_analysis::ase::sweep::sweep;
use collar_analysis::ase::{Actuator, AseModel, ControlAero, Controller, Measured, Sensor};
use collar_analysis::optimize::GeneticOptions;
use collar_core::aero::RationalGaf;
use collar_core::flight::FlightPoint;
use collar_structure::GeneralizedModel;
use faer::Mat;

const RHO: f64 = 1.1617; // kg/m³ (bact.md)
/// The open-loop flutter speed of this model by the flutter module (examples/bact/expected.toml).
const VF_OPEN: f64 = 88.5632651802182;

fn bact() -> AseModel {
    let (m, s, i) = (88.73, 6.31e-2, 3.79);
    let (wh, wt, zh, zt) = (21.01, 32.72, 1.4e-3, 1.0e-3);
    let mm = Mat::from_fn(2, 2, |r, c| [[m, s], [s, i]][r][c]);
    let cc = Mat::from_fn(2, 2, |r, c| [[2.0 * m * zh * wh, 0.0], [0.0, 2.0 * i * zt * wt]][r][c]);
    let kk = Mat::from_fn(2, 2, |r, c| [[m * wh * wh, 0.0], [0.0, i * wt * wt]][r][c]);
    let structure = GeneralizedModel::new(vec!["h".into(), "theta".into()], mm, cc, kk).unwrap();
    let qs = SectionDerivatives {
        chord: 0.4053,
        area: 0.3298,
        pitch_lever: -0.1750,
        cl_alpha: 4.584,
        cm_alpha: 1.490,
        cl_delta: 0.63,
        ..Default::default()
    }
    .model()
    .unwrap();
    let g = qs.aero.gaf_rational();
    let ext = |a: &Mat<f64>, col: &[f64]| Mat::from_fn(2, 3, |r, c| if c < 2 { a[(r, c)] } else { col[r] });
    let gaf = RationalGaf {
        a0: ext(&g.a0, &qs.control.0),
        a1: ext(&g.a1, &qs.control.1),
        a2: ext(&g.a2, &[0.0, 0.0]),
        lags: vec![],
    };
    let flap =
        Actuator::second_order("flap", 165.3, 0.56).unwrap().with_limits(Some(12f64.to_radians()), None).unwrap();
    AseModel::new(
        structure,
        ControlAero { gaf, reference_length: 0.4053 / 2.0 },
        Mat::from_fn(2, 1, |r, _| [1.28e-2, 0.0][r]),
        vec![flap],
        vec![
            Sensor::coordinate("h", 2, 0, Measured::Displacement),
            Sensor::coordinate("theta", 2, 1, Measured::Displacement),
        ],
    )
    .unwrap()
}

fn speeds() -> Vec<f64> {
    (0..=60).map(|i| 20.0 + 2.5 * i as f64).collect()
}

#[test]
fn open_loop_flutter_equals_the_flutter_module() {
    let m = bact();
    let sw = sweep(&m, &Controller::Open, RHO, &speeds()).unwrap();
    let f = sw.flutter().expect("open-loop flutter");
    assert!((f.speed - VF_OPEN).abs() < 1e-7 * VF_OPEN, "{} vs {VF_OPEN}", f.speed);
    assert!(f.structural.is_some());
}

#[test]
fn ga_designed_pi_law_raises_flutter_speed_by_15_percent_and_the_simulations_behave() {
    let m = bact();
    let v = speeds();
    let open = sweep(&m, &Controller::Open, RHO, &v).unwrap();
    let fb = open.flutter().unwrap().structural.unwrap();
    let g_open: Vec<Vec<f64>> = open.structural.iter().map(|&b| open.damping(b)).collect();
    let target: Vec<Vec<f64>> =
        (0..2).map(|b| if b == fb { stretched_target(&v, &g_open[b], 1.4) } else { g_open[b].clone() }).collect();
    let problem = PiDesignProblem {
        density: RHO,
        speeds: v.clone(),
        target,
        weights: vec![1.0, 1.0],
        gain_penalty: 1e-6,
        gain_scale: vec![1.0, 1.0, 10.0, 10.0],
        bounds: vec![[-10.0, 10.0], [-10.0, 10.0], [-100.0, 100.0], [-100.0, 100.0]],
        required_speed: 1.25 * VF_OPEN,
    };
    let ga = GeneticOptions { population: 40, generations: 60, seed: 2026, ..Default::default() };
    let t0 = std::time::Instant::now();
    let design = design_pi(&m, &problem, &ga).unwrap();
    eprintln!("design in {:?}: {:?} cost {}", t0.elapsed(), design.optimum.x, design.optimum.cost);
    let law = design.law().unwrap();
    let closed = sweep(&m, &Controller::Analog(law.clone()), RHO, &v).unwrap();
    eprintln!("crossings {:?}", closed.crossings);
    let vf_closed = closed.flutter().map_or(f64::INFINITY, |f| f.speed);
    eprintln!("closed-loop flutter {vf_closed} ({:+.1} %)", 100.0 * (vf_closed / VF_OPEN - 1.0));
    assert!(vf_closed >= 1.15 * VF_OPEN, "closed-loop V_F {vf_closed} m/s is not 15 % above {VF_OPEN}");
    // The plunge-like (non-flutter) branch keeps its damping below the open-loop flutter speed.
    let other = 1 - fb;
    let g_cl = closed.damping(closed.structural[other]);
    let dg = v
        .iter()
        .zip(g_cl.iter().zip(&g_open[other]))
        .filter(|(s, _)| **s <= VF_OPEN)
        .map(|(_, (a, b))| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("max |Δg| of the other branch below V_F: {dg}");
    assert!(dg < 0.02, "the other branch's damping changed by {dg}");
    // Reproducible from the seed.
    let again = design_pi(&m, &problem, &ga).unwrap();
    assert_eq!(again.optimum.x, design.optimum.x);

    // Direct simulations at 1.05 V_F of the open loop, θ₀ = 2°.
    let fp = FlightPoint { speed: 1.05 * VF_OPEN, density: RHO };
    let o = SimulationOptions {
        duration: 6.0,
        output_step: 1e-3,
        initial_q: vec![0.0, 2f64.to_radians()],
        divergence_bound: 1.0,
        ..Default::default()
    };
    let peak = |s: &collar_analysis::ase::simulate::Simulation, from: f64, to: f64| {
        s.time.iter().zip(&s.q).filter(|(t, _)| **t >= from && **t < to).map(|(_, q)| q[1].abs()).fold(0.0, f64::max)
    };
    let t0 = std::time::Instant::now();
    let ol = simulate(&m, fp, &Controller::Open, &o).unwrap();
    eprintln!("open-loop simulation {:?}, {} evaluations", t0.elapsed(), ol.evaluations);
    let cl = simulate(&m, fp, &Controller::Analog(law.clone()), &o).unwrap();
    eprintln!("closed-loop simulation {:?}, {} evaluations", t0.elapsed(), cl.evaluations);
    let dig = simulate(&m, fp, &Controller::digital_from_analog(&law, 0.005, 0.005).unwrap(), &o).unwrap();
    eprintln!("digital simulation {:?}, {} evaluations", t0.elapsed(), dig.evaluations);
    let (ol_early, ol_late) = (peak(&ol, 0.0, 0.5), peak(&ol, 5.5, 6.0));
    let (cl_early, cl_late) = (peak(&cl, 0.0, 0.5), peak(&cl, 5.5, 6.0));
    let dmax = cl.delta.iter().map(|d| d[0].abs()).fold(0.0, f64::max);
    eprintln!("open {ol_early} → {ol_late}; closed {cl_early} → {cl_late}; max δ {}°", dmax.to_degrees());
    assert!(ol.diverged || ol_late > 1.2 * ol_early, "open loop must diverge");
    assert!(!cl.diverged && cl_late < 0.5 * cl_early, "closed loop must converge");
    // The digital law (T = 5 ms, one-sample computational delay) lags the analog one: the shift
    // that best aligns the two flap histories over the first second.
    let n1 = 1000;
    let shift = (0..30)
        .max_by(|&a, &b| {
            let corr = |k: usize| (0..n1).map(|i| cl.delta[i][0] * dig.delta[i + k][0]).sum::<f64>();
            corr(a).total_cmp(&corr(b))
        })
        .unwrap();
    eprintln!("digital delay ≈ {shift} ms");
    // With this law a 2° start commands less than 12°; from 3° the flap hits its ±12° stop in the
    // first instants, and the loop still converges through the saturation.
    let o3 = SimulationOptions { initial_q: vec![0.0, 3f64.to_radians()], ..o.clone() };
    let sat = simulate(&m, fp, &Controller::Analog(law.clone()), &o3).unwrap();
    let lim = 12f64.to_radians();
    let t_sat = sat.time.iter().zip(&sat.delta).find(|(_, d)| d[0].abs() > 0.999 * lim).map(|(t, _)| *t);
    let dmax = sat.delta.iter().map(|d| d[0].abs()).fold(0.0, f64::max);
    eprintln!("θ₀ = 3°: saturated at {t_sat:?} s, max δ = {}°", dmax.to_degrees());
    assert!(t_sat.is_some_and(|t| t < 0.1) && dmax <= lim * (1.0 + 1e-12));
    assert!(!sat.diverged && peak(&sat, 5.5, 6.0) < 0.5 * peak(&sat, 0.0, 0.5));
    assert!((4..=12).contains(&shift), "digital lag {shift} ms");
}
