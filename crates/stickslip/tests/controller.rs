//! Top drive, controller and initial state: schedules, torque limit, locked-in torque,
//! and the error of a run that blows up.

use stickslip::{Case, ModelError, RPM, Simulator, samples, simulate};

#[test]
fn locked_in_torque_starts_at_the_given_fraction_of_break_off_and_is_held() {
    let mut spec = samples::well_b_reference();
    spec.initial.locked_torque_fraction = 0.5;
    spec.top_drive.setpoint_rpm = Some(0.0);
    spec.top_drive.setpoint_filter_s = None;
    spec.simulation.duration_s = 5.0;
    let case = Case::new(&spec).unwrap();
    let break_off = case.model.friction_profile().integral(0.0, 2500.0);
    let out = simulate(&case).unwrap();
    let tau0 = out.trend.surface_torque_nm[0];
    println!(
        "locked-in surface torque {tau0:.1} N m = {:.5} x break-off",
        tau0 / break_off
    );
    assert!((tau0 / break_off - 0.5).abs() < 2e-3);
    // The motor holds it at t = 0 (no kick), and the bit stays stuck.
    assert!((out.trend.motor_torque_nm[0] - tau0).abs() < 1e-6 * break_off);
    let max_bit = out
        .trend
        .bit_speed_rad_s
        .iter()
        .fold(0.0f64, |m, w| m.max(w.abs()));
    assert!(max_bit < 1e-9, "bit moved: {max_bit}");
}

#[test]
fn stop_and_restart_schedule_is_followed() {
    let mut spec = samples::well_b_reference();
    spec.top_drive.setpoint_rpm = None;
    spec.top_drive.setpoint_filter_s = None;
    spec.top_drive.setpoint_schedule = Some(vec![
        [0.0, 0.0],
        [2.0, 40.0],
        [30.0, 40.0],
        [32.0, 0.0],
        [40.0, 0.0],
        [42.0, 60.0],
    ]);
    spec.simulation.duration_s = 50.0;
    spec.simulation.cells = 500;
    let case = Case::new(&spec).unwrap();
    let out = simulate(&case).unwrap();
    let at = |t: f64| {
        let i = out.trend.time_s.partition_point(|x| *x < t);
        out.trend.top_drive_speed_rad_s[i] / RPM
    };
    println!(
        "top drive at 1, 20, 38, 49 s: {:.2} {:.2} {:.2} {:.2} rpm",
        at(1.0),
        at(20.0),
        at(38.0),
        at(49.0)
    );
    assert!((at(1.0) - 20.0).abs() < 5.0);
    assert!((at(38.0)).abs() < 2.0);
    assert!((at(49.0) - 60.0).abs() < 6.0);
}

#[test]
fn torque_limit_caps_the_motor_and_the_integrator_does_not_wind_up() {
    let mut spec = samples::well_b_reference();
    spec.top_drive.max_torque_nm = Some(12_000.0);
    spec.simulation.duration_s = 30.0;
    spec.simulation.cells = 500;
    let case = Case::new(&spec).unwrap();
    let out = simulate(&case).unwrap();
    let max = out
        .trend
        .motor_torque_nm
        .iter()
        .fold(0.0f64, |m, t| m.max(t.abs()));
    assert!(max <= 12_000.0 + 1e-9);
    // 12 kN m is below the break-off torque (20.5 kN m): the bit never breaks free,
    // and the top drive stalls against the wound string instead of oscillating.
    let bit = out
        .trend
        .bit_speed_rad_s
        .iter()
        .fold(0.0f64, |m, w| m.max(w.abs()));
    assert!(bit < case.model.friction.threshold_speed_rad_s);
    // Without windup the integral stays near what holds the limit: once the limit is
    // lifted the command returns below it within one sample of a speed error change.
    let state = out.final_state.controller;
    assert!(state.integral_rad * case.model.top_drive.ki_nm_per_rad < 1.5 * 12_000.0);
}

#[test]
fn a_run_that_blows_up_stops_with_the_time_and_depth() {
    // A top drive far too light for its gains at this sample rate: explicit Euler
    // and the PI loop go unstable.
    let mut spec = samples::well_b_reference();
    spec.top_drive.inertia_kg_m2 = 0.01;
    spec.top_drive.kp_nm_s_per_rad = 1e9;
    spec.simulation.cells = 200;
    let case = Case::new(&spec).unwrap();
    match simulate(&case) {
        Err(ModelError::NonFiniteState { time_s, depth_m }) => {
            println!("non-finite at t = {time_s} s, {depth_m} m");
            assert!(time_s > 0.0 && time_s < 60.0 && depth_m >= 0.0);
        }
        other => panic!("expected a non-finite error, got {other:?}"),
    }
}

#[test]
fn state_saved_and_restored_replays_the_same_run() {
    let mut spec = samples::well_b_reference();
    spec.simulation.cells = 300;
    let case = Case::new(&spec).unwrap();
    let mut sim = Simulator::new(&case.model, &case.numerics);
    for _ in 0..500 {
        sim.advance_sample().unwrap();
    }
    let saved = sim.state().clone();
    for _ in 0..500 {
        sim.advance_sample().unwrap();
    }
    let first = (sim.surface_torque_nm(), sim.bit_speed());
    sim.set_state(saved);
    for _ in 0..500 {
        sim.advance_sample().unwrap();
    }
    assert_eq!(first, (sim.surface_torque_nm(), sim.bit_speed()));
}

#[test]
fn prescribed_recorded_speed_reproduces_the_motor_torque() {
    // Record the top-drive speed of a controller run, then drive the model by it:
    // the torque the motion takes must be the controller's torque.
    let mut spec = samples::well_b_reference();
    spec.simulation.cells = 500;
    spec.simulation.duration_s = 30.0;
    let case = Case::new(&spec).unwrap();
    let recorded = simulate(&case).unwrap().trend;
    let mut replay = case.clone();
    replay.model.top_drive.drive =
        stickslip::top_drive::Drive::PrescribedSpeed(stickslip::top_drive::Setpoint::Schedule(
            recorded
                .time_s
                .iter()
                .copied()
                .zip(recorded.top_drive_speed_rad_s.iter().copied())
                .collect(),
        ));
    let out = simulate(&replay).unwrap().trend;
    let peak = recorded
        .motor_torque_nm
        .iter()
        .fold(0.0f64, |m, t| m.max(t.abs()));
    let rms = (recorded
        .motor_torque_nm
        .iter()
        .zip(&out.motor_torque_nm)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / recorded.len() as f64)
        .sqrt();
    println!(
        "prescribed-speed replay: motor torque RMS difference {:.3} % of peak",
        100.0 * rms / peak
    );
    assert!(rms / peak < 0.01);
}
