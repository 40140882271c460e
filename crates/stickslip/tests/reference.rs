//! Agreement with the authors' reference code (MATLAB, run under GNU Octave):
//! Well B, bit at 2500 m, 40 rpm start-up, 1000 cells, 60 s.

use stickslip::metrics::Metrics;
use stickslip::{Case, RPM, Trend, samples, simulate};

/// Columns of the reference trend: time, top-drive rpm, motor torque, bit rpm.
fn reference() -> Vec<[f64; 4]> {
    include_str!("data/well-b-2500m-40rpm-reference-trend.csv")
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

#[test]
fn reference_run_matches_motor_torque_and_period() {
    let case = Case::new(&samples::well_b_reference()).unwrap();
    let out = simulate(&case).unwrap();
    let r = reference();
    assert_eq!(out.trend.len(), r.len());
    let peak = r.iter().map(|x| x[2].abs()).fold(0.0, f64::max);
    let mut se = 0.0;
    let mut se_speed = 0.0;
    for (i, row) in r.iter().enumerate() {
        assert!((out.trend.time_s[i] - row[0]).abs() < 1e-9);
        se += (out.trend.motor_torque_nm[i] - row[2]).powi(2);
        se_speed += (out.trend.top_drive_speed_rad_s[i] / RPM - row[1]).powi(2);
    }
    let rms = (se / r.len() as f64).sqrt() / peak;
    let rms_speed = (se_speed / r.len() as f64).sqrt();
    println!(
        "motor torque RMS error {:.4} % of peak {peak:.0} N m; TD speed RMS {rms_speed:.4} rpm",
        rms * 100.0
    );
    assert!(
        rms < 0.005,
        "motor torque RMS error {:.3} % of peak",
        rms * 100.0
    );

    // The limit cycle, measured the same way on both trends (the reference has no
    // string-torque column; its motor torque stands in for it).
    let reference_trend = Trend {
        time_s: r.iter().map(|x| x[0]).collect(),
        top_drive_speed_rad_s: r.iter().map(|x| x[1] * RPM).collect(),
        motor_torque_nm: r.iter().map(|x| x[2]).collect(),
        surface_torque_nm: r.iter().map(|x| x[2]).collect(),
        bit_speed_rad_s: r.iter().map(|x| x[3] * RPM).collect(),
    };
    let ours = Metrics::new(&out.trend).unwrap();
    let theirs = Metrics::new(&reference_trend).unwrap();
    let (p_ours, p_ref) = (ours.period_s.unwrap(), theirs.period_s.unwrap());
    println!(
        "limit cycle: period {p_ours:.3} s (reference {p_ref:.3} s); motor torque {:.0} to {:.0} N m (reference {:.0} to {:.0} N m)",
        ours.motor_torque_min_nm,
        ours.motor_torque_max_nm,
        theirs.motor_torque_min_nm,
        theirs.motor_torque_max_nm
    );
    assert!(ours.stick_slip && theirs.stick_slip);
    assert!((p_ours - p_ref).abs() < 0.01 * p_ref);
    assert!((ours.motor_torque_max_nm - theirs.motor_torque_max_nm).abs() < 0.005 * peak);
    assert!((ours.motor_torque_min_nm - theirs.motor_torque_min_nm).abs() < 0.005 * peak);
}
