//! Observed stick-slip metrics: a synthetic trend with a known period and chatter, the
//! authors' recorded reference trend, simulated trends with and without stick-slip.

use stickslip::metrics::MetricsError;
use stickslip::{Case, Metrics, RPM, Trend, samples, simulate};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A 6 s cycle sampled at 100 Hz: a 2.5 s half-sine slip to 10 rad/s with a 0.1 s
/// drop to rest in the middle (chatter of a moving bit), then 3.5 s at rest with a
/// 0.05 s blip to 1 rad/s (chatter of a stuck bit); the top drive at 4 rad/s (rest
/// below 0.2 rad/s, slip above 2 rad/s); a sawtooth surface torque.
fn synthetic() -> Trend {
    let mut tr = Trend::default();
    for i in 0..=6000 {
        let t = i as f64 * 0.01;
        let u = (i % 600) as f64 * 0.01;
        let bit = if (1.2..1.3).contains(&u) {
            0.0
        } else if u < 2.5 {
            10.0 * (std::f64::consts::PI * u / 2.5).sin()
        } else if (4.0..4.05).contains(&u) {
            1.0
        } else {
            0.0
        };
        let torque = if u < 2.5 {
            15e3 - 5e3 * u / 2.5
        } else {
            10e3 + 5e3 * (u - 2.5) / 3.5
        };
        tr.time_s.push(t);
        tr.top_drive_speed_rad_s.push(4.0);
        tr.motor_torque_nm.push(torque);
        tr.surface_torque_nm.push(torque);
        tr.bit_speed_rad_s.push(bit);
    }
    tr
}

#[test]
fn synthetic_cycle_period_events_and_severity() {
    let tr = synthetic();
    let m = Metrics::new(&tr).unwrap();
    println!("{m:#?}");
    assert!(m.stick_slip);
    // Stick events at 2.49 s into each cycle (the first sample below 0.2 rad/s);
    // the short rest inside the slip and the blip inside the stick are not events.
    assert_eq!(m.stick_times_s.len(), 5);
    for (k, t) in m.stick_times_s.iter().enumerate() {
        assert!((t - (32.49 + 6.0 * k as f64)).abs() < 1e-9, "{t}");
    }
    assert_eq!(m.release_times_s.len(), 4);
    // Releases at the last sample below 0.2 rad/s, 0.01 s into the next slip.
    assert!((m.release_times_s[0] - 36.01).abs() < 1e-9);
    assert!((m.period_events_s.unwrap() - 6.0).abs() < 1e-9);
    assert!(m.period_events_spread_s.unwrap() < 1e-9);
    assert!((m.period_autocorrelation_s.unwrap() - 6.0).abs() < 0.01);
    assert_eq!(m.motor_torque_amplitude_nm, 5e3);
    let w = &tr.bit_speed_rad_s[3000..];
    let mean = w.iter().sum::<f64>() / w.len() as f64;
    let max = w.iter().copied().fold(0.0, f64::max);
    assert!(rel(m.severity.unwrap(), max / (2.0 * mean)) < 1e-12);
    // At rest per cycle: 345 samples of the stick without the blip, 10 inside the
    // slip, 3 where the sine is below 0.2 rad/s; 5 cycles and the last sample.
    assert!((m.stuck_fraction - (5.0 * 358.0 + 1.0) / 3001.0).abs() < 1e-12);
}

/// The authors' reference trend (MATLAB code under Octave): the limit cycle has a
/// period of about 10.0 s and the motor torque swings between about 6 and 25 kN m
/// (reference README). Upward crossings of the mean bit speed give 8.0 s here: the
/// decelerating bit crosses its mean twice in one cycle.
#[test]
fn recorded_reference_trend_period_is_ten_seconds() {
    let mut tr = Trend::default();
    for l in include_str!("data/well-b-2500m-40rpm-reference-trend.csv")
        .lines()
        .skip(1)
    {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        tr.time_s.push(v[0]);
        tr.top_drive_speed_rad_s.push(v[1] * RPM);
        tr.motor_torque_nm.push(v[2]);
        tr.bit_speed_rad_s.push(v[3] * RPM);
    }
    // No surface torque in a recording: the autocorrelation uses motor torque.
    let m = Metrics::new(&tr).unwrap();
    println!(
        "reference: sticks {:?}, releases {:?}, period events {:?}, autocorrelation {:?}",
        m.stick_times_s, m.release_times_s, m.period_events_s, m.period_autocorrelation_s
    );
    assert!(m.stick_slip);
    assert!((m.period_events_s.unwrap() - 10.0).abs() < 0.1);
    assert!((m.period_autocorrelation_s.unwrap() - 10.0).abs() < 0.2);
    assert!((m.motor_torque_min_nm - 6e3).abs() < 0.5e3);
    assert!((m.motor_torque_max_nm - 25e3).abs() < 0.5e3);
}

/// The simulated reference case: the same limit cycle (measured: 9.999 s from events,
/// 9.97 s from the autocorrelation; motor torque 6.13 to 24.93 kN m).
#[test]
fn simulated_reference_case_metrics() {
    let case = Case::new(&samples::well_b_reference()).unwrap();
    let m = Metrics::new(&simulate(&case).unwrap().trend).unwrap();
    println!("{m:#?}");
    assert!(m.stick_slip);
    assert!((m.period_events_s.unwrap() - 10.0).abs() < 0.1);
    assert!(
        rel(
            m.period_autocorrelation_s.unwrap(),
            m.period_events_s.unwrap()
        ) < 0.02
    );
    assert!((m.motor_torque_min_nm - 6.1e3).abs() < 0.3e3);
    assert!((m.motor_torque_max_nm - 24.9e3).abs() < 0.3e3);
    assert!((0.35..0.5).contains(&m.stuck_fraction));
    assert!(m.severity.unwrap() > 1.0);
}

/// Well A with f_rat = 1: the bit never sticks after the start-up; what is left of
/// the start-up transient rings down (severity 0.23 over 30-60 s, 0.08 over 51-102 s).
#[test]
fn no_stick_slip_without_friction_drop() {
    let mut spec = samples::well_a();
    spec.friction.dynamic_ratio = 1.0;
    let case = Case::new(&spec).unwrap();
    let m = Metrics::new(&simulate(&case).unwrap().trend).unwrap();
    println!("{m:#?}");
    assert!(!m.stick_slip);
    assert!(m.stick_times_s.is_empty());
    assert_eq!(m.stuck_fraction, 0.0);
    assert!(m.severity.unwrap() < 0.3);
    assert_eq!(m.period_s, m.period_autocorrelation_s);
}

#[test]
fn malformed_trends_are_rejected_with_their_data() {
    let mut tr = synthetic();
    tr.bit_speed_rad_s.pop();
    assert!(matches!(
        Metrics::new(&tr),
        Err(MetricsError::ColumnLength {
            column: "bit_speed_rad_s",
            len: 6000,
            expected: 6001
        })
    ));
    let short = Trend {
        time_s: vec![0.0, 1.0],
        top_drive_speed_rad_s: vec![0.0; 2],
        motor_torque_nm: vec![0.0; 2],
        surface_torque_nm: vec![],
        bit_speed_rad_s: vec![0.0; 2],
    };
    assert!(matches!(
        Metrics::new(&short),
        Err(MetricsError::TooShort { rows: 1, .. })
    ));
}

/// Before the string breaks free the bit barely creeps: no severity is reported
/// (the ratio of a range to a near-zero mean would be meaningless).
#[test]
fn no_severity_while_the_bit_has_not_broken_free() {
    let mut spec = samples::well_a();
    spec.simulation.duration_s = 5.0;
    spec.simulation.cells = 300;
    let out = simulate(&Case::new(&spec).unwrap()).unwrap();
    let m = Metrics::new(&out.trend).unwrap();
    assert!(!m.stick_slip);
    assert!(m.stuck_fraction > 0.9);
    assert_eq!(m.severity, None);
}
