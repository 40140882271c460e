//! Agreement with the authors' reference code (MATLAB, run under GNU Octave):
//! Well B, bit at 2500 m, 40 rpm start-up, 1000 cells, 60 s.

use stickslip::{Case, RPM, samples, simulate};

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

/// Period from the upward zero crossings of the bit speed minus its mean, after `t0`.
fn period(t: &[f64], y: &[f64], t0: f64) -> f64 {
    let sel: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= t0).collect();
    let mean = sel.iter().map(|&i| y[i]).sum::<f64>() / sel.len() as f64;
    let mut ups = vec![];
    for w in sel.windows(2) {
        let (a, b) = (y[w[0]] - mean, y[w[1]] - mean);
        if a < 0.0 && b >= 0.0 {
            ups.push(t[w[0]] + (t[w[1]] - t[w[0]]) * (-a) / (b - a));
        }
    }
    // Skip chatter: keep crossings at least 2 s apart.
    let mut kept: Vec<f64> = vec![];
    for u in ups {
        if kept.last().is_none_or(|&k| u - k > 2.0) {
            kept.push(u);
        }
    }
    (kept[kept.len() - 1] - kept[0]) / (kept.len() - 1) as f64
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

    let t: Vec<f64> = r.iter().map(|x| x[0]).collect();
    let bit_ref: Vec<f64> = r.iter().map(|x| x[3]).collect();
    let bit_sim: Vec<f64> = out.trend.bit_speed_rad_s.iter().map(|w| w / RPM).collect();
    let (p_ref, p_sim) = (period(&t, &bit_ref, 15.0), period(&t, &bit_sim, 15.0));
    println!("limit-cycle period: reference {p_ref:.3} s, stickslip {p_sim:.3} s");
    assert!((p_ref - p_sim).abs() < 0.05 * p_ref);
}
