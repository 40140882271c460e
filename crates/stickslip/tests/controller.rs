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

/// A proportional-only controller (k_i = 0) has no integral to preset, yet it must
/// hold the locked-in torque: at zero error the command is τ_0 = τ(0), not k_p e = 0
/// (which let the wound string spin the top drive back from the first sample: the
/// motor torque fell by all of τ_0 and the top drive reached −0.27 rad/s). What still
/// moves is the scheme's slow relaxation of torque in stuck regions (docs/numerics.md),
/// which the controller follows; it is the same with and without the integral.
#[test]
fn locked_in_torque_is_held_without_an_integral_gain() {
    // (k_i, limit on the motor-torque change as a fraction of τ_0, limit on the
    // top-drive speed [rad/s]), at about five times the figures achieved.
    for (ki, torque_limit, speed_limit) in [
        (100e3, 1.9e-2, 5e-4), // achieved 3.7e-3 and 9.9e-5 rad/s
        (0.0, 1.7e-2, 4.6e-3), // achieved 3.4e-3 and 9.1e-4 rad/s
    ] {
        let mut spec = samples::well_b_reference();
        spec.initial.locked_torque_fraction = 0.5;
        spec.top_drive.ki_nm_per_rad = ki;
        spec.top_drive.setpoint_rpm = Some(0.0);
        spec.top_drive.setpoint_filter_s = None;
        spec.simulation.duration_s = 5.0;
        spec.simulation.cells = 500;
        let case = Case::new(&spec).unwrap();
        let out = simulate(&case).unwrap();
        let tr = &out.trend;
        let tau0 = tr.surface_torque_nm[0];
        let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let motor_dev: Vec<f64> = tr.motor_torque_nm.iter().map(|t| t - tau0).collect();
        let (dev, speed) = (
            max_abs(&motor_dev) / tau0,
            max_abs(&tr.top_drive_speed_rad_s),
        );
        println!(
            "k_i = {ki}, locked {tau0:.0} N m: motor torque off by at most {dev:.3e} of it, \
             top drive at most {speed:.3e} rad/s, bit {:.3e} rad/s over 5 s",
            max_abs(&tr.bit_speed_rad_s)
        );
        assert!(
            tau0 > 5_000.0,
            "half the 20.5 kN m break-off torque: {tau0}"
        );
        assert_eq!(tr.motor_torque_nm[0], tau0, "k_i = {ki}: held at t = 0");
        assert!(
            dev < torque_limit,
            "k_i = {ki}: motor torque off by {dev:.3e}"
        );
        assert!(
            speed < speed_limit,
            "k_i = {ki}: top drive at {speed:.3e} rad/s"
        );
        assert!(
            max_abs(&tr.bit_speed_rad_s) < 1e-9,
            "k_i = {ki}: the bit moved"
        );
    }
}

/// Starting up from a locked-in torque, the first command (at t = 0, the setpoint
/// filter's first step e_0 = ω_target T_s / T_f) is τ_0 + k_p e_0 with or without an
/// integral gain, and the command never falls below τ_0 while the top drive winds up.
#[test]
fn start_up_from_a_locked_in_torque_does_not_kick_with_or_without_an_integral() {
    let run = |ki: f64| {
        let mut spec = samples::well_b_reference();
        spec.initial.locked_torque_fraction = 0.5;
        spec.top_drive.ki_nm_per_rad = ki;
        spec.simulation.duration_s = 0.5;
        spec.simulation.cells = 500;
        let case = Case::new(&spec).unwrap();
        (
            simulate(&case).unwrap().trend,
            case.model.top_drive().clone(),
        )
    };
    for ki in [100e3, 0.0] {
        let (tr, td) = run(ki);
        let tau0 = tr.surface_torque_nm[0];
        let e0 = 40.0 * RPM * td.controller_period_s() / td.setpoint_filter_s().unwrap();
        let first = tau0 + td.kp_nm_s_per_rad() * e0;
        assert!(
            (tr.motor_torque_nm[0] - first).abs() < 1e-9 * first,
            "k_i = {ki}: first command {} N m, expected τ_0 + k_p e_0 = {first} N m",
            tr.motor_torque_nm[0]
        );
        let lowest = tr
            .motor_torque_nm
            .iter()
            .fold(f64::INFINITY, |m, t| m.min(*t));
        println!(
            "k_i = {ki}: motor torque from {first:.1} N m, lowest {lowest:.1} N m (τ_0 {tau0:.1})"
        );
        assert!(
            lowest >= tau0,
            "k_i = {ki}: the command fell to {lowest} N m"
        );
    }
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
    // The 40 rpm hold from 2 to 30 s is a stick-slip cycle; the integral action makes
    // the mean error over it vanish up to the part of a cycle the window cuts.
    let hold: Vec<f64> = out
        .trend
        .time_s
        .iter()
        .zip(&out.trend.top_drive_speed_rad_s)
        .filter(|(t, _)| (10.0..30.0).contains(*t))
        .map(|(_, w)| w / RPM)
        .collect();
    let mean = hold.iter().sum::<f64>() / hold.len() as f64;
    println!(
        "top drive at 1, 20, 38, 49 s: {:.5} {:.5} {:.5} {:.5} rpm; mean over the hold \
         10-30 s {mean:.5} rpm",
        at(1.0),
        at(20.0),
        at(38.0),
        at(49.0)
    );
    // Limits at about five times the errors achieved (in the comments, rpm).
    assert!((at(1.0) - 20.0).abs() < 1.4, "ramp: {}", at(1.0)); // 0.28 off
    assert!((at(20.0) - 40.0).abs() < 2.4, "hold: {}", at(20.0)); // 0.48
    assert!((mean - 40.0).abs() < 2.5e-3, "hold mean: {mean}"); // 5e-4
    assert!(at(38.0).abs() < 2.5e-3, "stopped: {}", at(38.0)); // 4.3e-4
    assert!((at(49.0) - 60.0).abs() < 2.2, "restart: {}", at(49.0)); // 0.44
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
    assert!(bit < case.model.friction().threshold_speed_rad_s());
    // Without windup the integral stays near what holds the limit: once the limit is
    // lifted the command returns below it within one sample of a speed error change.
    let state = out.final_state.controller;
    assert!(state.integral_rad * case.model.top_drive().ki_nm_per_rad() < 1.5 * 12_000.0);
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
            // The top drive's speed is what overflows (about 1e9 times per sample):
            // within a second (achieved 0.25 s), at the top (depth 0).
            assert!(time_s > 0.0 && time_s < 1.0, "t = {time_s} s");
            assert_eq!(depth_m, 0.0, "the top drive fails first");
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
    replay.model = replay
        .model
        .with_prescribed_speed(stickslip::top_drive::Setpoint::Schedule(
            recorded
                .time_s
                .iter()
                .copied()
                .zip(recorded.top_drive_speed_rad_s.iter().copied())
                .collect(),
        ))
        .unwrap();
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

#[test]
fn tracked_recorded_motion_replays_the_controller_run_and_filters_speed_noise() {
    // Record speed and motor torque of a controller run, then drive the model by the
    // recorded torque with the speed feedback (`Drive::TrackedSpeed`).
    let mut spec = samples::well_b_reference();
    spec.simulation.cells = 500;
    spec.simulation.duration_s = 30.0;
    let case = Case::new(&spec).unwrap();
    let recorded = simulate(&case).unwrap().trend;
    let schedule = |values: &[f64]| {
        stickslip::top_drive::Setpoint::Schedule(
            recorded
                .time_s
                .iter()
                .copied()
                .zip(values.iter().copied())
                .collect(),
        )
    };
    let tracked = |speed: &[f64]| {
        let mut replay = case.clone();
        replay.model = replay
            .model
            .with_tracked_speed(stickslip::top_drive::Tracking {
                speed: schedule(speed),
                torque: schedule(&recorded.motor_torque_nm),
                bandwidth_rad_s: 3.0,
            })
            .unwrap();
        simulate(&replay).unwrap().trend
    };
    let prescribed = |speed: &[f64]| {
        let mut replay = case.clone();
        replay.model = replay.model.with_prescribed_speed(schedule(speed)).unwrap();
        simulate(&replay).unwrap().trend
    };
    let rms = |a: &[f64], b: &[f64]| {
        (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
    };
    // Without noise the top drive follows the recorded speed at every sample, the
    // feedback adds nothing, and the run is the controller's own, to rounding.
    let exact = tracked(&recorded.top_drive_speed_rad_s);
    let torque = rms(&recorded.motor_torque_nm, &exact.motor_torque_nm);
    let bit = rms(&recorded.bit_speed_rad_s, &exact.bit_speed_rad_s);
    println!(
        "tracked replay: RMS difference {torque:.1e} N m (motor torque), {bit:.1e} rad/s (bit)"
    );
    assert!(torque < 1e-6 && bit < 1e-9);
    // So too from a string holding half its break-off torque at rest: the recorded
    // torque's change from rest is fed on top of the torque the string holds. Fed
    // whole, the locked torque counts twice and the top drive runs ahead.
    let mut locked_spec = spec.clone();
    locked_spec.initial.locked_torque_fraction = 0.5;
    let locked_case = Case::new(&locked_spec).unwrap();
    let locked = simulate(&locked_case).unwrap().trend;
    // What the string holds at rest, as a log shows it before the start-up (here the
    // setpoint rises at t = 0, and the first command already adds k_p e).
    let rest = locked.surface_torque_nm[0];
    assert!(rest > 1e3, "locked torque {rest} N m");
    let at = |values: &[f64]| {
        stickslip::top_drive::Setpoint::Schedule(
            locked
                .time_s
                .iter()
                .copied()
                .zip(values.iter().copied())
                .collect(),
        )
    };
    let change: Vec<f64> = locked.motor_torque_nm.iter().map(|t| t - rest).collect();
    let mut replay = locked_case.clone();
    replay.model = replay
        .model
        .with_tracked_speed(stickslip::top_drive::Tracking {
            speed: at(&locked.top_drive_speed_rad_s),
            torque: at(&change),
            bandwidth_rad_s: 3.0,
        })
        .unwrap();
    let again = simulate(&replay).unwrap().trend;
    let torque = rms(&locked.motor_torque_nm, &again.motor_torque_nm);
    println!("locked tracked replay ({rest:.0} N m held at rest): RMS difference {torque:.1e} N m");
    assert!(torque < 1e-6);
    // With 0.3 rpm of white noise on the recorded speed, the tracked top drive takes
    // the noise low-passed at k = 3 rad/s: sigma sqrt(k T_s / 2) = 0.12 sigma. A
    // wrong sign of the feedback runs away; prescribing the noisy speed passes it
    // whole, and the string's velocity-weakening friction amplifies it.
    let sigma = 0.3 * stickslip::RPM;
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let noisy: Vec<f64> = recorded
        .top_drive_speed_rad_s
        .iter()
        .map(|w| {
            // xorshift64*, uniform on (-0.5, 0.5) scaled to the standard deviation.
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            let u = (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
            w + sigma * 12f64.sqrt() * (u - 0.5)
        })
        .collect();
    let t = tracked(&noisy);
    let p = prescribed(&noisy);
    let td_t = rms(&recorded.top_drive_speed_rad_s, &t.top_drive_speed_rad_s);
    let bit_t = rms(&recorded.bit_speed_rad_s, &t.bit_speed_rad_s);
    let bit_p = rms(&recorded.bit_speed_rad_s, &p.bit_speed_rad_s);
    println!(
        "0.3 rpm of speed noise: tracked top drive {:.3} of sigma off the run, bit {bit_t:.2e} rad/s; \
         prescribed bit {bit_p:.2e} rad/s",
        td_t / sigma
    );
    assert!(
        td_t < 0.3 * sigma,
        "tracked top drive {td_t} rad/s off the run"
    );
    assert!(
        bit_t < 0.2 * bit_p,
        "tracked bit {bit_t}, prescribed {bit_p}"
    );
}
