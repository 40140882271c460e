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

/// Limits at about five times the agreement achieved (figures in the comments, as
/// fractions); a period from the stick events is counted in whole trend samples
/// (0.01 s), so its limit is at least one sample. Where five times the achieved error
/// would be looser than the limits these tests had before (RMS 0.5 %, extremes 1 % of
/// the peak), the old limit stays.
#[test]
fn reference_run_matches_motor_torque_and_period() {
    let a = agreement(&samples::well_b_reference(), &reference());
    check(
        "Well B at 2500 m (shared reference run)",
        &a,
        &Agreement {
            rms: 3e-4,                    // achieved 5.6e-5
            rms_speed: 3e-5,              // 6.3e-6
            period_events: 1.2e-3,        // 0 (one sample is 1.0e-3)
            period_autocorrelation: 6e-5, // 1.1e-5
            torque_max: 1e-4,             // 2.0e-5
            torque_min: 3.3e-4,           // 6.6e-5
        },
    );
}

/// Two more runs of the authors' code (their `MAIN.m` loop and `parameters_WellB.m`
/// under GNU Octave 7.3, 1000 cells, 60 s; the same script reproduces the shared
/// reference run bit for bit), with other depths, friction, threshold and speed. The
/// case is the shared one with those keys changed; the damping is the reference
/// code's k_t = 50 as the physical rate 2 · 50 · dt of its sub-step (docs/model.md §8.3),
/// dt = 0.01 s / 15 at 2000 m and 0.01 s / 10 at 3000 m. Limits as for the shared run.
#[test]
fn other_runs_of_the_reference_code_match_to_their_own_tolerances() {
    for (depth, mu, f_rat, threshold, rpm, substeps, csv, limits) in [
        (
            2000.0,
            0.35,
            0.5,
            1.0,
            60.0,
            15,
            include_str!("data/well-b-2000m-60rpm-mu0.35-frat0.5-reference-trend.csv"),
            Agreement {
                rms: 5e-3,                      // achieved 3.54e-3 (5x would be looser than before)
                rms_speed: 1.7e-3,              // 3.3e-4
                period_events: 1.4e-3,          // 0 (one sample is 1.2e-3)
                period_autocorrelation: 4.7e-3, // 9.4e-4
                torque_max: 2e-5,               // 3.9e-6
                torque_min: 2e-3,               // 4.1e-4
            },
        ),
        (
            3000.0,
            0.25,
            0.8,
            1.5,
            30.0,
            10,
            include_str!("data/well-b-3000m-30rpm-mu0.25-frat0.8-reference-trend.csv"),
            Agreement {
                rms: 5e-3,                      // achieved 1.82e-3 (5x would be looser than before)
                rms_speed: 1.4e-3,              // 2.8e-4
                period_events: 9.5e-3,          // 1.9e-3 (two samples)
                period_autocorrelation: 2.7e-3, // 5.4e-4
                torque_max: 5.5e-3,             // 1.1e-3
                torque_min: 1e-2,               // 5.5e-3 (5x would be looser than before)
            },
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
            stickslip::Grid::new(&case.model, &case.numerics).substeps(),
            substeps
        );
        let name = format!("Well B at {depth} m, {rpm} rpm, mu {mu}, f_rat {f_rat}");
        check(&name, &agreement(&spec, &parse(csv)), &limits);
    }
}

/// How far a run is from the reference trend (all as fractions).
#[derive(Debug, Clone, Copy)]
struct Agreement {
    /// Motor-torque RMS error over the whole run, of the reference peak.
    rms: f64,
    /// Top-drive speed RMS error over the whole run, of the setpoint.
    rms_speed: f64,
    /// Period from the stick events, relative error.
    period_events: f64,
    /// Period from the autocorrelation of the motor torque, relative error.
    period_autocorrelation: f64,
    /// Largest motor torque of the limit cycle, error of the reference peak.
    torque_max: f64,
    /// Smallest motor torque of the limit cycle, error of the reference peak.
    torque_min: f64,
}

/// The same trend with its motor torque in the surface-torque column, as the reference
/// trend has to be (it has no string-torque column), so that both autocorrelations
/// are of the same signal.
fn motor_as_surface(t: &Trend) -> Trend {
    Trend {
        surface_torque_nm: t.motor_torque_nm.clone(),
        ..t.clone()
    }
}

/// Run `spec` and measure its agreement with the reference trend `r`.
fn agreement(spec: &stickslip::CaseSpec, r: &[[f64; 4]]) -> Agreement {
    let case = Case::new(spec).unwrap();
    let out = simulate(&case).unwrap();
    assert_eq!(out.trend.len(), r.len());
    let peak = r.iter().map(|x| x[2].abs()).fold(0.0, f64::max);
    let setpoint = spec.top_drive.setpoint_rpm.unwrap();
    let mut se = 0.0;
    let mut se_speed = 0.0;
    for (i, row) in r.iter().enumerate() {
        assert!((out.trend.time_s[i] - row[0]).abs() < 1e-9);
        se += (out.trend.motor_torque_nm[i] - row[2]).powi(2);
        se_speed += (out.trend.top_drive_speed_rad_s[i] / RPM - row[1]).powi(2);
    }
    let reference_trend = Trend {
        time_s: r.iter().map(|x| x[0]).collect(),
        top_drive_speed_rad_s: r.iter().map(|x| x[1] * RPM).collect(),
        motor_torque_nm: r.iter().map(|x| x[2]).collect(),
        surface_torque_nm: r.iter().map(|x| x[2]).collect(),
        bit_speed_rad_s: r.iter().map(|x| x[3] * RPM).collect(),
    };
    let ours = Metrics::new(&motor_as_surface(&out.trend)).unwrap();
    let theirs = Metrics::new(&reference_trend).unwrap();
    // Every reference run here is in stick-slip, and so must this run be.
    assert!(theirs.stick_slip, "the reference run is in stick-slip");
    assert!(ours.stick_slip, "no stick-slip where the reference has it");
    let rel = |a: Option<f64>, b: Option<f64>| {
        let (a, b) = (a.unwrap(), b.unwrap());
        (a - b).abs() / b
    };
    let a = Agreement {
        rms: (se / r.len() as f64).sqrt() / peak,
        rms_speed: (se_speed / r.len() as f64).sqrt() / setpoint,
        period_events: rel(ours.period_events_s, theirs.period_events_s),
        period_autocorrelation: rel(
            ours.period_autocorrelation_s,
            theirs.period_autocorrelation_s,
        ),
        torque_max: (ours.motor_torque_max_nm - theirs.motor_torque_max_nm).abs() / peak,
        torque_min: (ours.motor_torque_min_nm - theirs.motor_torque_min_nm).abs() / peak,
    };
    println!(
        "motor torque RMS {:.4} % of peak {peak:.0} N m; TD speed RMS {:.4} % of setpoint; \
         period (events) {:.3} s vs {:.3} s: {:.4} %; period (autocorrelation) {:.4} s vs \
         {:.4} s: {:.4} %; max torque {:.0} vs {:.0} N m: {:.4} %; min torque {:.0} vs {:.0} \
         N m: {:.4} %",
        100.0 * a.rms,
        100.0 * a.rms_speed,
        ours.period_events_s.unwrap(),
        theirs.period_events_s.unwrap(),
        100.0 * a.period_events,
        ours.period_autocorrelation_s.unwrap(),
        theirs.period_autocorrelation_s.unwrap(),
        100.0 * a.period_autocorrelation,
        ours.motor_torque_max_nm,
        theirs.motor_torque_max_nm,
        100.0 * a.torque_max,
        ours.motor_torque_min_nm,
        theirs.motor_torque_min_nm,
        100.0 * a.torque_min,
    );
    a
}

/// Every figure of `a` within its limit in `limits`.
fn check(name: &str, a: &Agreement, limits: &Agreement) {
    let figures = [
        ("motor torque RMS", a.rms, limits.rms),
        ("top-drive speed RMS", a.rms_speed, limits.rms_speed),
        (
            "period (stick events)",
            a.period_events,
            limits.period_events,
        ),
        (
            "period (autocorrelation)",
            a.period_autocorrelation,
            limits.period_autocorrelation,
        ),
        ("largest motor torque", a.torque_max, limits.torque_max),
        ("smallest motor torque", a.torque_min, limits.torque_min),
    ];
    let failed: Vec<String> = figures
        .iter()
        .filter(|(_, got, limit)| got.is_nan() || got > limit)
        .map(|(what, got, limit)| format!("{what}: {got:.3e} over its limit {limit:.1e}"))
        .collect();
    assert!(failed.is_empty(), "{name}: {}", failed.join("; "));
}
