//! The stick-slip mitigation controllers (soft-speed, Z-Torque): their published
//! tuning, the reflection coefficient R(f) of the closed form against a pulse sent up
//! a friction-free string into the controlled top drive, the torque limit, and the
//! energy balance with the work of the motor.

use std::f64::consts::TAU;
use stickslip::spec::{CaseSpec, ControllerSpec, SchemeSpec, SoftSpeedSpec};
use stickslip::top_drive::Controller;
use stickslip::{Case, Response, Simulator, samples, simulate};

/// A long, friction-free, undamped pipe on the characteristic grid (exact transport,
/// one step per controller sample of `period_s`), the top drive at rest with setpoint 0.
fn long_pipe(controller: ControllerSpec, period_s: f64) -> CaseSpec {
    let length_m = 120_000.0;
    let mut spec = samples::uniform(length_m, 0.0, 0.0);
    spec.top_drive.controller = controller;
    if controller == ControllerSpec::SoftSpeed {
        // The pipe's own first mode is c/(4L) = 0.006 Hz; absorb at a drill string's.
        spec.top_drive.soft_speed = Some(SoftSpeedSpec {
            absorb_frequency_hz: Some(0.2),
            ..SoftSpeedSpec::default()
        });
    }
    spec.top_drive.controller_period_s = period_s;
    spec.simulation.output_period_s = period_s;
    spec.simulation.scheme = SchemeSpec::Characteristic;
    let c = (61e9f64 / 7850.0).sqrt();
    spec.simulation.cells = (length_m / (c * period_s)).round() as usize;
    spec
}

/// Send a Gaussian pulse (β only: travelling up, 2 km below the top, 0.1 s wide) into
/// the top drive; record the invariant arriving at the top cell (β) and the one
/// leaving it (α) until the wave reflected at the bit returns, and return
/// |DFT α / DFT β| at each frequency.
fn measured_reflection(case: &Case, frequencies_hz: &[f64]) -> Vec<f64> {
    let mut sim = Simulator::new(&case.model, &case.numerics);
    let md = sim.grid().cell_md_m().to_vec();
    let zeta = sim.grid().sections()[0].impedance();
    let c = sim.grid().sections()[0].wave_speed_m_s();
    let (x0, width) = (2000.0, 0.1 * c);
    let beta: Vec<f64> = md
        .iter()
        .map(|x| 0.1 * (-((x - x0) / width).powi(2)).exp())
        .collect();
    let omega: Vec<f64> = beta.iter().map(|b| 0.5 * b).collect();
    let torque: Vec<f64> = beta.iter().map(|b| -0.5 * zeta * b).collect();
    sim.set_profiles(&omega, &torque);
    let dt = sim.grid().dt_s();
    let length = md[md.len() - 1];
    let steps = ((2.0 * length - 2.0 * x0) / c / dt) as usize;
    let (mut up, mut down) = (vec![], vec![]);
    for _ in 0..steps {
        sim.step();
        let w = sim.speed_profile()[0];
        let t = sim.surface_torque_nm();
        up.push(w - t / zeta);
        down.push(w + t / zeta);
    }
    let dft = |x: &[f64], f: f64| {
        let (mut re, mut im) = (0.0, 0.0);
        for (n, v) in x.iter().enumerate() {
            let p = TAU * f * n as f64 * dt;
            re += v * p.cos();
            im -= v * p.sin();
        }
        re.hypot(im)
    };
    frequencies_hz
        .iter()
        .map(|&f| dft(&down, f) / dft(&up, f))
        .collect()
}

#[test]
fn reflection_of_a_pulse_matches_the_closed_form_for_every_controller() {
    let frequencies = [0.05, 0.1, 0.2, 0.4, 0.8];
    for controller in [
        ControllerSpec::Pi,
        ControllerSpec::SoftSpeed,
        ControllerSpec::ZTorque,
    ] {
        let case = Case::new(&long_pipe(controller, 0.01)).unwrap();
        let response = Response::new(&case.model);
        let measured = measured_reflection(&case, &frequencies);
        let mut worst = 0.0f64;
        for (f, m) in frequencies.iter().zip(&measured) {
            let r = response.reflection(*f);
            println!(
                "{}: f = {f:.2} Hz, R closed form {r:.4}, pulse {m:.4}, error {:+.4}",
                controller.as_str(),
                m - r
            );
            worst = worst.max((m - r).abs());
        }
        // 2 % of the incident amplitude.
        assert!(
            worst < 0.02,
            "{}: worst error {worst:.4}",
            controller.as_str()
        );
    }
}

#[test]
fn tuned_pi_reflects_kp_minus_zeta_over_kp_plus_zeta_at_its_frequency() {
    // The notch is where the discrete controller departs most from the continuous
    // closed form: at 100 Hz the pulse finds 0.5925 (1.2 % low), at 500 Hz within 1 %.
    let case = Case::new(&long_pipe(ControllerSpec::SoftSpeed, 0.002)).unwrap();
    let td = case.model.top_drive();
    let zeta = case.model.string().sections()[0].impedance();
    assert_eq!(
        td.controller(),
        Controller::SoftSpeed {
            absorb_frequency_hz: 0.2
        }
    );
    assert!((td.kp_nm_s_per_rad() / zeta - 4.0).abs() < 1e-12);
    assert!((td.ki_nm_per_rad() - (TAU * 0.2).powi(2) * td.inertia_kg_m2()).abs() < 1e-9);
    let expected = (td.kp_nm_s_per_rad() - zeta) / (td.kp_nm_s_per_rad() + zeta);
    let closed = Response::new(&case.model).reflection(0.2);
    let measured = measured_reflection(&case, &[0.2])[0];
    println!("R(f_c): expected {expected:.5}, closed form {closed:.5}, pulse {measured:.5}");
    assert!((closed - expected).abs() < 1e-9);
    assert!((measured / expected - 1.0).abs() < 0.01);
}

#[test]
fn default_tuning_comes_from_the_string_itself() {
    // Well A: ζ of the drill pipe, f_c its first torsional resonance (0.221 Hz).
    let mut spec = samples::well_a();
    spec.top_drive.controller = ControllerSpec::SoftSpeed;
    let case = Case::new(&spec).unwrap();
    let zeta = case.model.string().sections()[0].impedance();
    let f_c = Response::new(&case.model).first_resonance_hz().unwrap();
    let td = case.model.top_drive();
    assert!((td.kp_nm_s_per_rad() - 4.0 * zeta).abs() < 1e-9);
    assert!((td.ki_nm_per_rad() - (TAU * f_c).powi(2) * 2900.0).abs() < 1e-6);
    let (f_min, r_min) = Response::new(&case.model).least_reflection(2.0, 2000);
    println!("Well A soft-speed: f_c = {f_c:.4} Hz, least R {r_min:.4} at {f_min:.4} Hz");
    assert!((f_min / f_c - 1.0).abs() < 1e-4 && (r_min - 0.6).abs() < 1e-6);

    spec.top_drive.controller = ControllerSpec::ZTorque;
    let case = Case::new(&spec).unwrap();
    let td = case.model.top_drive();
    assert!((td.kp_nm_s_per_rad() - 100.0 * zeta).abs() < 1e-9);
    assert!((td.ki_nm_per_rad() - 5.0 * 2900.0).abs() < 1e-9);
    let Controller::ZTorque(z) = td.controller() else {
        panic!("not z-torque")
    };
    assert!((z.gain_rad_per_nm_s * zeta - 1.0).abs() < 1e-12);
    assert_eq!((z.highpass_s, z.lowpass_s), (10.0, 0.001));
    // The stiff PI reflects almost everything; impedance matching almost nothing
    // at f_c.
    let r = Response::new(&case.model).reflection(f_c);
    spec.top_drive.controller = ControllerSpec::Pi;
    let stiff = Response::new(&Case::new(&spec).unwrap().model).reflection(f_c);
    println!("Well A at f_c: R z-torque {r:.4}, pi {stiff:.4}");
    assert!(r < 0.05 && stiff > 0.95);
}

#[test]
fn a_controller_table_with_another_controller_is_refused_with_its_key() {
    let mut spec = samples::well_a();
    spec.top_drive.soft_speed = Some(SoftSpeedSpec::default());
    let e = Case::new(&spec).unwrap_err().to_string();
    assert!(e.starts_with("top_drive.soft_speed is given"), "{e}");
    spec.top_drive.controller = ControllerSpec::SoftSpeed;
    spec.top_drive.soft_speed = Some(SoftSpeedSpec {
        kp_nm_s_per_rad: Some(-1.0),
        ..SoftSpeedSpec::default()
    });
    let e = Case::new(&spec).unwrap_err().to_string();
    assert!(
        e.starts_with("top_drive.soft_speed.kp_nm_s_per_rad = -1"),
        "{e}"
    );
}

#[test]
fn every_controller_keeps_its_torque_within_the_limit_and_balances_energy() {
    for controller in [
        ControllerSpec::Pi,
        ControllerSpec::SoftSpeed,
        ControllerSpec::ZTorque,
    ] {
        let mut spec = samples::well_a();
        spec.top_drive.controller = controller;
        // Below the torques each controller asks for here (break-off 17.1 kN m).
        spec.top_drive.max_torque_nm = Some(18_000.0);
        spec.simulation.cells = 500;
        spec.simulation.duration_s = 60.0;
        let case = Case::new(&spec).unwrap();
        let out = simulate(&case).unwrap();
        let max = out
            .trend
            .motor_torque_nm
            .iter()
            .fold(0.0f64, |m, t| m.max(t.abs()));
        println!("{}: largest motor torque {max:.1} N m", controller.as_str());
        // Reached, and never exceeded.
        assert_eq!(max, 18_000.0, "{}", controller.as_str());

        let mut sim = Simulator::new(&case.model, &case.numerics);
        sim.track_energy();
        let e0 = sim.energy().total_j();
        for _ in 0..6000 {
            sim.advance_sample().unwrap();
        }
        let l = sim.ledger().unwrap();
        let residual = l.residual_j(sim.energy().total_j() - e0);
        println!(
            "{}: motor work {:.4e} J, residual {:.3} %",
            controller.as_str(),
            l.motor_work_j,
            100.0 * residual / l.motor_work_j
        );
        assert!((residual / l.motor_work_j).abs() < 0.01);
    }
}
