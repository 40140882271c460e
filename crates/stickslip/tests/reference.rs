//! Agreement with the authors' reference code (MATLAB, run under GNU Octave):
//! Well B, bit at 2500 m, 40 rpm start-up, 1000 cells, 60 s.

use stickslip::metrics::Metrics;
use stickslip::{Case, RPM, Trend, samples, simulate};

/// Columns of a reference trend: time, top-drive rpm, motor torque, bit rpm.
fn parse(csv: &str) -> Vec<[f64; 4]> {
    csv.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

fn reference() -> Vec<[f64; 4]> {
    parse(include_str!("data/well-b-2500m-40rpm-reference-trend.csv"))
}

#[test]
fn reference_run_matches_motor_torque_and_period() {
    compare(&samples::well_b_reference(), &reference());
}

/// Two more runs of the authors' code (their `MAIN.m` loop and `parameters_WellB.m`
/// under GNU Octave 7.3, 1000 cells, 60 s; the same script reproduces the shared
/// reference run bit for bit), with other depths, friction, threshold and speed. The
/// case is the shared one with those keys changed; the damping is the reference
/// code's k_t = 50 as the physical rate 2 · 50 · dt of its sub-step (MODEL.md §8.3),
/// dt = 0.01 s / 15 at 2000 m and 0.01 s / 10 at 3000 m.
#[test]
fn other_runs_of_the_reference_code_match_to_the_same_tolerance() {
    for (depth, mu, f_rat, threshold, rpm, substeps, csv) in [
        (
            2000.0,
            0.35,
            0.5,
            1.0,
            60.0,
            15,
            include_str!("data/well-b-2000m-60rpm-mu0.35-frat0.5-reference-trend.csv"),
        ),
        (
            3000.0,
            0.25,
            0.8,
            1.5,
            30.0,
            10,
            include_str!("data/well-b-3000m-30rpm-mu0.25-frat0.8-reference-trend.csv"),
        ),
    ] {
        let mut spec = samples::well_b_reference();
        spec.well.bit_depth_m = depth;
        spec.friction.static_coefficient = mu;
        spec.friction.dynamic_ratio = f_rat;
        spec.friction.threshold_speed_rad_s = threshold;
        spec.friction.viscous_damping_per_s = 2.0 * 50.0 * 0.01 / substeps as f64;
        spec.top_drive.setpoint_rpm = Some(rpm);
        let case = Case::new(&spec).unwrap();
        assert_eq!(
            stickslip::Grid::new(&case.model, &case.numerics).substeps,
            substeps
        );
        println!("Well B at {depth} m, {rpm} rpm, mu {mu}, f_rat {f_rat}:");
        compare(&spec, &parse(csv));
    }
}

/// Run `spec` and compare with the reference trend `r`: motor torque RMS error under
/// 0.5 % of the peak over the whole run, and the same limit cycle.
fn compare(spec: &stickslip::CaseSpec, r: &[[f64; 4]]) {
    let case = Case::new(spec).unwrap();
    let out = simulate(&case).unwrap();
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
    assert_eq!(ours.stick_slip, theirs.stick_slip);
    if !theirs.stick_slip {
        println!("no stick-slip limit cycle in either run");
        return;
    }
    let (p_ours, p_ref) = (ours.period_s.unwrap(), theirs.period_s.unwrap());
    println!(
        "limit cycle: period {p_ours:.3} s (reference {p_ref:.3} s); motor torque {:.0} to {:.0} N m (reference {:.0} to {:.0} N m)",
        ours.motor_torque_min_nm,
        ours.motor_torque_max_nm,
        theirs.motor_torque_min_nm,
        theirs.motor_torque_max_nm
    );
    assert!((p_ours - p_ref).abs() < 0.01 * p_ref);
    assert!((ours.motor_torque_max_nm - theirs.motor_torque_max_nm).abs() < 0.01 * peak);
    assert!((ours.motor_torque_min_nm - theirs.motor_torque_min_nm).abs() < 0.01 * peak);
}
