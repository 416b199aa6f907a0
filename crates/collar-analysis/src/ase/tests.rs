use super::frequency::{loop_margins, plant_response};
use super::simulate::{Integrator, SimulationOptions, simulate};
use super::*;
use collar_core::linalg::CMat;

fn c(re: f64, im: f64) -> c64 {
    c64::new(re, im)
}

fn mat(rows: &[&[f64]]) -> RMat {
    Mat::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// A 2-DOF pitch–plunge section with two aerodynamic lags and one flap (made-up but
/// representative numbers: every block of the assembly is non-zero).
fn section(sensors: Vec<Sensor>) -> AseModel {
    let st = GeneralizedModel::new(
        vec!["h".into(), "theta".into()],
        mat(&[&[12.0, 0.3], &[0.3, 0.9]]),
        mat(&[&[0.5, 0.0], &[0.0, 0.05]]),
        mat(&[&[12.0 * 40.0f64.powi(2), 0.0], &[0.0, 0.9 * 90.0f64.powi(2)]]),
    )
    .unwrap();
    let gaf = RationalGaf {
        a0: mat(&[&[0.0, -0.8, -0.2], &[0.0, 0.15, -0.03]]),
        a1: mat(&[&[-0.8, -0.1, -0.05], &[0.1, -0.02, 0.01]]),
        a2: mat(&[&[-0.05, 0.01, -0.01], &[0.01, -0.004, 0.002]]),
        lags: vec![
            (0.2, mat(&[&[0.1, 0.05, 0.02], &[-0.02, 0.01, 0.005]])),
            (0.8, mat(&[&[-0.04, 0.03, -0.01], &[0.01, -0.02, 0.003]])),
        ],
    };
    AseModel::new(
        st,
        ControlAero { gaf, reference_length: 0.25 },
        mat(&[&[0.02], &[0.004]]),
        vec![Actuator::second_order("flap", 150.0, 0.6).unwrap()],
        sensors,
    )
    .unwrap()
}

/// The plant response from its second-order frequency-domain equations, independently of the
/// state-space assembly: q = Z(s)⁻¹ (q∞ H_qδ(p) − M_qδ s²) A(s) c.
fn direct_response(model: &AseModel, fp: FlightPoint, s: c64) -> CMat {
    let st = model.structure();
    let n = st.size();
    let nc = model.controls();
    let q = fp.dynamic_pressure();
    let la = model.reference_length();
    let p = s * (la / fp.speed);
    let g = &model.aero.gaf;
    let h = |i: usize, j: usize| {
        let mut v = c(g.a0[(i, j)], 0.0) + p * g.a1[(i, j)] + p * p * g.a2[(i, j)];
        for (b, a) in &g.lags {
            v += p / (p + *b) * a[(i, j)];
        }
        v
    };
    let z = Mat::from_fn(n, n, |i, j| {
        s * s * st.mass()[(i, j)] + s * st.damping()[(i, j)] + c(st.stiffness()[(i, j)], 0.0) - h(i, j) * q
    });
    let rhs = Mat::from_fn(n, nc, |i, j| {
        let a = model.actuators[j].lti.response(s)[(0, 0)];
        (h(i, n + j) * q - s * s * model.control_inertia[(i, j)]) * a
    });
    let qs = z.partial_piv_lu().solve(&rhs);
    let ny = model.sensors().len();
    let mut y = Mat::from_fn(ny, nc, |i, j| {
        let sen = &model.sensors()[i];
        let f = match sen.measured {
            Measured::Displacement => c(1.0, 0.0),
            Measured::Velocity => s,
            Measured::Acceleration => s * s,
        };
        (0..n).map(|k| qs[(k, j)] * sen.row[k]).fold(c(0.0, 0.0), |a, b| a + b) * f
    });
    if let Some(f) = &model.filter {
        y = &f.response(s) * &y;
    }
    y
}

fn all_sensors() -> Vec<Sensor> {
    vec![
        Sensor::coordinate("h", 2, 0, Measured::Displacement),
        Sensor { name: "tip accel".into(), row: vec![1.0, -0.3], measured: Measured::Acceleration },
        Sensor::coordinate("theta rate", 2, 1, Measured::Velocity),
    ]
}

#[test]
fn plant_assembly_equals_the_frequency_domain_equations() {
    let fp = FlightPoint { speed: 60.0, density: 1.2 };
    for filtered in [false, true] {
        let mut m = section(all_sensors());
        if filtered {
            let f = Lti::parallel(&[
                Lti::butterworth(2, 300.0).unwrap(),
                Lti::butterworth(2, 300.0).unwrap(),
                Lti::transfer_function(&[1.0], &[1.0, 5.0]).unwrap(),
            ]);
            m = m.with_sensor_filter(f).unwrap();
        }
        let plant = m.plant(fp).unwrap();
        for s in [c(0.0, 10.0), c(-3.0, 55.0), c(2.0, 120.0), c(0.0, 400.0)] {
            let a = plant_response(&plant, s);
            let b = direct_response(&m, fp, s);
            for i in 0..3 {
                let err = (a[(i, 0)] - b[(i, 0)]).norm() / b[(i, 0)].norm();
                assert!(err < 1e-10, "filtered {filtered}, s = {s:?}, sensor {i}: {err:e}");
            }
        }
    }
}

#[test]
fn closed_loop_roots_satisfy_the_return_difference_equation() {
    // SISO: every closed-loop root s of c = K(s) y with y = G(s) c satisfies 1 − K(s) G(s) = 0.
    let m = section(vec![Sensor { name: "a".into(), row: vec![1.0, -0.3], measured: Measured::Acceleration }]);
    let fp = FlightPoint { speed: 60.0, density: 1.2 };
    // A pseudo-integrator-like law with feedthrough: K(s) = 0.02 (s + 3)/(s + 20).
    let law = Lti::transfer_function(&[0.02, 0.06], &[1.0, 20.0]).unwrap();
    let roots = m.eigenvalues(fp, &Controller::Analog(law.clone())).unwrap();
    let open = m.eigenvalues(fp, &Controller::Open).unwrap();
    let mut checked = 0;
    for s in roots {
        // Skip roots that coincide with open-loop or controller poles (G or K infinite there).
        if open.iter().any(|o| (o - s).norm() < 1e-6 * s.norm().max(1.0)) || (s + c(20.0, 0.0)).norm() < 1e-6 {
            continue;
        }
        let g = direct_response(&m, fp, s)[(0, 0)];
        let k = law.response(s)[(0, 0)];
        let rd = (c(1.0, 0.0) - k * g).norm() / (1.0 + (k * g).norm());
        assert!(rd < 1e-7, "s = {s:?}: |1 − KG| = {rd:e}");
        checked += 1;
    }
    assert!(checked >= 6, "only {checked} roots checked");
}

/// A one-state plant ẋ = a x + b c, y = x for the sampled-data checks.
fn scalar_plant(a: f64, b: f64) -> Plant {
    Plant {
        a: mat(&[&[a]]),
        b: mat(&[&[b]]),
        c: mat(&[&[1.0]]),
        d: mat(&[&[0.0]]),
        layout: StateLayout { n: 0, controls: 1, lags: 0, actuator_start: 0, filter_start: 0, total: 1 },
        g_x: Mat::zeros(0, 0),
        g_delta: Mat::zeros(0, 0),
        m_inv: Mat::zeros(0, 0),
        lag_rates: vec![],
    }
}

#[test]
fn sampled_data_loop_has_the_exact_discrete_characteristic_roots() {
    let (a, b, k, t) = (-1.5, 2.0, -0.8, 0.05);
    let plant = scalar_plant(a, b);
    let law = Lti::gain(mat(&[&[k]]));
    let e = (a * t).exp();
    let gamma = |tau: f64| b * (((a * tau).exp() - 1.0) / a);
    // No delay: z = e^{aT} + γ(T) k.
    let z = closed_loop_digital(&plant, &law, t, 0.0).unwrap();
    assert!((z[(0, 0)] - (e + gamma(t) * k)).abs() < 1e-14);
    // Delay τ: z² − (e^{aT} + Γ0 k) z − Γ1 k = 0 with Γ0 = γ(T − τ), Γ1 = e^{a(T−τ)} γ(τ).
    for tau in [0.02, 0.05] {
        let zm = closed_loop_digital(&plant, &law, t, tau).unwrap();
        let ev = zm.eigenvalues().unwrap();
        let (g0, g1) = (gamma(t - tau), (a * (t - tau)).exp() * gamma(tau));
        for z in ev {
            let r = z * z - z * (e + g0 * k) - c(g1 * k, 0.0);
            assert!(r.norm() < 1e-13, "τ = {tau}: residual {r:?}");
        }
    }
}

#[test]
fn digital_roots_approach_the_analog_ones_as_the_sample_time_shrinks() {
    let m = section(vec![Sensor::coordinate("theta", 2, 1, Measured::Displacement)]);
    let fp = FlightPoint { speed: 60.0, density: 1.2 };
    let law = Lti::proportional_integral(&mat(&[&[0.3]]), &mat(&[&[1.0]])).unwrap();
    let analog = m.eigenvalues(fp, &Controller::Analog(law.clone())).unwrap();
    // The flutter-relevant roots (|s| < 200 rad/s).
    let slow: Vec<c64> = analog.iter().copied().filter(|s| s.norm() < 200.0 && s.im >= 0.0).collect();
    let mut errs = Vec::new();
    for t in [4e-4, 2e-4, 1e-4] {
        let d = m.eigenvalues(fp, &Controller::digital_from_analog(&law, t, t).unwrap()).unwrap();
        let e = slow
            .iter()
            .map(|s| d.iter().map(|x| (x - s).norm()).fold(f64::INFINITY, f64::min) / s.norm().max(1.0))
            .fold(0.0, f64::max);
        errs.push(e);
    }
    // A one-sample delay and the hold are O(T): the error halves with T.
    assert!(errs[2] < 2e-3, "{errs:?}");
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!((1.7..2.3).contains(&ratio), "{errs:?}");
    }
}

#[test]
fn gain_margin_is_the_gain_factor_that_puts_a_root_on_the_imaginary_axis() {
    let m = section(vec![Sensor::coordinate("theta rate", 2, 1, Measured::Velocity)]);
    let fp = FlightPoint { speed: 50.0, density: 1.2 };
    let k0 = 0.05;
    let ctl = |k: f64| Controller::Analog(Lti::gain(mat(&[&[k]])));
    let omegas: Vec<f64> = (0..4000).map(|i| 1.0 * 1.002f64.powi(i)).collect();
    let lm = &loop_margins(&m, fp, &ctl(k0), &omegas).unwrap()[0];
    assert!(!lm.gain_margins.is_empty());
    // The open loop is stable here: the gain margin with the smallest |value| bounds stability.
    let gm = lm.gain_margins.iter().min_by(|a, b| a.value.abs().total_cmp(&b.value.abs())).unwrap();
    let factor = 10f64.powf(gm.value / 20.0);
    let roots = m.eigenvalues(fp, &ctl(k0 * factor)).unwrap();
    let near =
        roots.iter().min_by(|a, b| (*a - c(0.0, gm.omega)).norm().total_cmp(&(*b - c(0.0, gm.omega)).norm())).unwrap();
    assert!(near.re.abs() < 2e-3 * gm.omega && (near.im - gm.omega).abs() < 2e-3 * gm.omega, "{near:?} vs {gm:?}");
}

#[test]
fn simulation_of_the_linear_loop_equals_the_matrix_exponential() {
    let m = section(vec![Sensor::coordinate("theta", 2, 1, Measured::Displacement)]);
    let fp = FlightPoint { speed: 60.0, density: 1.2 };
    let law = Lti::proportional_integral(&mat(&[&[0.3]]), &mat(&[&[1.0]])).unwrap();
    let plant = m.plant(fp).unwrap();
    let acl = closed_loop_analog(&plant, &law).unwrap();
    let dim = acl.nrows();
    let t_end = 0.4;
    let (e, _) = zoh(&acl, &Mat::zeros(dim, 1), t_end);
    let mut x0 = vec![0.0; dim];
    x0[0] = 0.01;
    x0[1] = 0.02;
    let exact: Vec<f64> = (0..dim).map(|i| (0..dim).map(|j| e[(i, j)] * x0[j]).sum()).collect();
    for integrator in [Integrator::Explicit, Integrator::Implicit] {
        let o = SimulationOptions {
            duration: t_end,
            output_step: 0.01,
            integrator,
            rtol: 1e-9,
            atol: 1e-12,
            initial_q: vec![0.01, 0.02],
            ..Default::default()
        };
        let sim = simulate(&m, fp, &Controller::Analog(law.clone()), &o).unwrap();
        assert_eq!(sim.time.len(), 41);
        let q = sim.q.last().unwrap();
        for i in 0..2 {
            let err = (q[i] - exact[i]).abs() / 0.02;
            let tol = if integrator == Integrator::Explicit { 1e-7 } else { 1e-5 };
            assert!(err < tol, "{integrator:?} q{i}: {} vs {} ({err:e})", q[i], exact[i]);
        }
    }
}

#[test]
fn simulation_with_a_digital_law_equals_the_sampled_data_model_at_the_samples() {
    let m = section(vec![Sensor::coordinate("theta", 2, 1, Measured::Displacement)]);
    let fp = FlightPoint { speed: 60.0, density: 1.2 };
    let analog = Lti::proportional_integral(&mat(&[&[0.3]]), &mat(&[&[1.0]])).unwrap();
    let (t, tau) = (0.005, 0.002);
    let ctl = Controller::digital_from_analog(&analog, t, tau).unwrap();
    let Controller::Digital { law, .. } = &ctl else { unreachable!() };
    let plant = m.plant(fp).unwrap();
    let z = closed_loop_digital(&plant, law, t, tau).unwrap();
    let np = plant.a.nrows();
    let mut zstate = vec![0.0; z.nrows()];
    zstate[0] = 0.01;
    zstate[1] = 0.02;
    let steps = 60;
    for _ in 0..steps {
        zstate = (0..z.nrows()).map(|i| (0..z.nrows()).map(|j| z[(i, j)] * zstate[j]).sum()).collect();
    }
    let o = SimulationOptions {
        duration: steps as f64 * t,
        output_step: t,
        rtol: 1e-10,
        atol: 1e-13,
        initial_q: vec![0.01, 0.02],
        ..Default::default()
    };
    let sim = simulate(&m, fp, &ctl, &o).unwrap();
    let q = sim.q.last().unwrap();
    for i in 0..2 {
        assert!((q[i] - zstate[i]).abs() < 1e-7 * 0.02, "q{i}: {} vs {}", q[i], zstate[i]);
    }
    assert!(np > 2);
    // The command really is held: piecewise constant between the application instants.
    assert!(sim.command.windows(2).any(|w| w[0][0] != w[1][0]));
}

#[test]
fn actuator_limits_bound_the_surface_deflection_and_rate() {
    let fp = FlightPoint { speed: 60.0, density: 1.2 };
    // A large proportional gain: the linear law commands far more than the limits.
    let ctl = Controller::Analog(Lti::gain(mat(&[&[20.0]])));
    let o = SimulationOptions { duration: 0.3, output_step: 2e-4, initial_q: vec![0.0, 0.05], ..Default::default() };
    let run = |position: Option<f64>, rate: Option<f64>| {
        let mut m = section(vec![Sensor::coordinate("theta", 2, 1, Measured::Displacement)]);
        m.actuators_mut()[0] = Actuator::second_order("flap", 150.0, 0.6).unwrap().with_limits(position, rate).unwrap();
        let sim = simulate(&m, fp, &ctl, &o).unwrap();
        let max = |v: &Vec<Vec<f64>>| v.iter().map(|d| d[0].abs()).fold(0.0, f64::max);
        (max(&sim.delta), max(&sim.delta_dot), max(&sim.command))
    };
    let (pmax, rmax) = (0.05, 2.0);
    let (d, _, cmd) = run(Some(pmax), None);
    assert!(cmd > 5.0 * pmax, "the command must exceed the limit ({cmd})");
    assert!(d <= pmax * (1.0 + 1e-12) && d > 0.999 * pmax, "position limit: max |δ| = {d}");
    let (_, v, _) = run(None, Some(rmax));
    assert!(v <= rmax * (1.0 + 1e-12) && v > 0.99 * rmax, "rate limit: max |δ̇| = {v}");
    let (d, v, _) = run(Some(pmax), Some(rmax));
    assert!(d <= pmax * (1.0 + 1e-12) && v <= rmax * (1.0 + 1e-12), "both: {d}, {v}");
}

#[test]
fn freeplay_gives_the_piecewise_linear_oscillator_period() {
    // One coordinate, no aerodynamics (ρ = 0), all its stiffness through a gap ±g:
    // period = 4g/v₀ + 2π/ω with ω = √(k/m).
    let (mass, k, gap, v0) = (2.0, 800.0, 0.01, 0.5);
    let st = GeneralizedModel::new(vec!["q".into()], mat(&[&[mass]]), mat(&[&[0.0]]), mat(&[&[k]])).unwrap();
    let gaf = RationalGaf { a0: mat(&[&[0.0, 0.0]]), a1: mat(&[&[0.0, 0.0]]), a2: mat(&[&[0.0, 0.0]]), lags: vec![] };
    let m = AseModel::new(
        st,
        ControlAero { gaf, reference_length: 1.0 },
        mat(&[&[0.0]]),
        vec![Actuator::second_order("a", 100.0, 0.7).unwrap()],
        vec![],
    )
    .unwrap()
    .with_freeplay(vec![Freeplay { coordinate: 0, gap, stiffness: k }])
    .unwrap();
    let o = SimulationOptions {
        duration: 1.3,
        output_step: 1e-4,
        rtol: 1e-10,
        atol: 1e-13,
        initial_q_dot: vec![v0],
        ..Default::default()
    };
    let sim = simulate(&m, FlightPoint { speed: 10.0, density: 0.0 }, &Controller::Open, &o).unwrap();
    let ups: Vec<f64> = sim
        .q
        .windows(2)
        .zip(sim.time.windows(2))
        .filter(|(q, _)| q[0][0] < 0.0 && q[1][0] >= 0.0)
        .map(|(q, t)| t[0] + (t[1] - t[0]) * (-q[0][0]) / (q[1][0] - q[0][0]))
        .collect();
    let expected = 4.0 * gap / v0 + 2.0 * std::f64::consts::PI / (k / mass).sqrt();
    assert!(ups.len() >= 3, "{ups:?}");
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    assert!((period - expected).abs() < 1e-4 * expected, "{period} vs {expected}");
    // Kinetic energy at the centre is conserved.
    let vmax = sim.q_dot.iter().map(|v| v[0].abs()).fold(0.0, f64::max);
    assert!((vmax - v0).abs() < 1e-6, "{vmax}");
}

#[test]
fn bad_models_and_controllers_are_refused() {
    let st = || GeneralizedModel::new(vec!["q".into()], mat(&[&[1.0]]), mat(&[&[0.0]]), mat(&[&[100.0]])).unwrap();
    let act = || vec![Actuator::second_order("a", 100.0, 0.7).unwrap()];
    let gaf = |beta: f64| RationalGaf {
        a0: mat(&[&[0.0, 0.0]]),
        a1: mat(&[&[0.0, 0.0]]),
        a2: mat(&[&[0.0, 0.0]]),
        lags: vec![(beta, mat(&[&[0.0, 0.0]]))],
    };
    let aero = |beta| ControlAero { gaf: gaf(beta), reference_length: 1.0 };
    let e = AseModel::new(st(), aero(-0.2), mat(&[&[0.0]]), act(), vec![]).unwrap_err();
    assert!(e.to_string().contains("must be negative"), "{e}");
    assert!(AseModel::new(st(), aero(0.0), mat(&[&[0.0]]), act(), vec![]).is_err());
    // Aerodynamic matrices without the control column.
    let mut g = gaf(0.2);
    g.a0 = mat(&[&[0.0]]);
    let e =
        AseModel::new(st(), ControlAero { gaf: g, reference_length: 1.0 }, mat(&[&[0.0]]), act(), vec![]).unwrap_err();
    assert!(e.to_string().contains("must be 1×2"), "{e}");
    // A controller of the wrong size.
    let m = AseModel::new(
        st(),
        aero(0.2),
        mat(&[&[0.0]]),
        act(),
        vec![Sensor::coordinate("q", 1, 0, Measured::Displacement)],
    )
    .unwrap();
    let wrong = Controller::Analog(Lti::gain(mat(&[&[1.0, 2.0]])));
    let e = m.eigenvalues(FlightPoint { speed: 10.0, density: 1.0 }, &wrong).unwrap_err();
    assert!(e.to_string().contains("controller has 2 inputs"), "{e}");
    // Actuators: relative degree 1, unstable; a bad digital timing.
    assert!(Actuator::transfer_function("a", &[1.0, 1.0], &[1.0, 2.0, 3.0]).is_err());
    assert!(Actuator::transfer_function("a", &[1.0], &[1.0, -2.0, 3.0]).is_err());
    assert!(Actuator::transfer_function("a", &[6.0], &[1.0, 6.0, 11.0, 6.0]).is_ok());
    assert!(Controller::digital_from_analog(&Lti::gain(mat(&[&[1.0]])), 0.01, 0.02).is_err());
    // Algebraic loop in the time simulation: unfiltered accelerometer and a law with feedthrough.
    let m = AseModel::new(
        st(),
        ControlAero {
            gaf: RationalGaf {
                a0: mat(&[&[0.0, 1.0]]),
                a1: mat(&[&[0.0, 0.0]]),
                a2: mat(&[&[0.0, 0.0]]),
                lags: vec![],
            },
            reference_length: 1.0,
        },
        mat(&[&[0.1]]),
        act(),
        vec![Sensor::coordinate("a", 1, 0, Measured::Acceleration)],
    )
    .unwrap();
    let e = simulate(
        &m,
        FlightPoint { speed: 10.0, density: 1.0 },
        &Controller::Analog(Lti::gain(mat(&[&[0.1]]))),
        &SimulationOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("algebraic loop"), "{e}");
}
