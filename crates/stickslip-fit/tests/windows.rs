//! Where a fit finds a record's break-off and period (`Windows::find`), on the
//! recovery benchmark's records: the same with noise as without it, after the bit
//! has broken free, and not moved by a glitch of the log.

use rayon::prelude::*;
use stickslip::{Case, RPM, simulate};
use stickslip_fit::synthetic::{Scenario, benchmark_scenarios};
use stickslip_fit::{Problem, ProblemSettings, Windows, default_parameters};

/// The windows of `record`, a record of `scenario`, under the default drive, in
/// seconds from the record's first row.
fn windows_of(scenario: &Scenario, record: &stickslip::Trend) -> Windows {
    let problem = Problem::new(
        &scenario.case(),
        record,
        &default_parameters(false),
        &ProblemSettings::default(),
    )
    .unwrap();
    let t0 = record.time_s[0];
    let mut w = problem.windows().clone();
    w.peak_time_s -= t0;
    w.initial_s = (w.initial_s.0 - t0, w.initial_s.1 - t0);
    w.subsequent_s = (w.subsequent_s.0 - t0, w.subsequent_s.1 - t0);
    w
}

/// `scenario` without its noise (the same start-up, offset, rest and gap).
fn noise_free(scenario: &Scenario) -> Scenario {
    Scenario {
        torque_noise_nm: 0.0,
        speed_noise_rad_s: 0.0,
        ..scenario.clone()
    }
}

/// When the bit of `scenario` first turns faster than a tenth of the setpoint, in
/// seconds from the record's first row (the rest logged before the start-up added).
fn bit_breaks_free_s(scenario: &Scenario) -> f64 {
    let case = scenario.case();
    let dt = case.simulation.output_period_s;
    let trend = simulate(&Case::new(&case).unwrap()).unwrap().trend;
    let i = trend
        .bit_speed_rad_s
        .iter()
        .position(|&w| w > 0.1 * scenario.rpm * RPM)
        .expect("the bit breaks free");
    trend.time_s[i] + (scenario.rest_s / dt).round() * dt
}

#[test]
fn a_noisy_records_break_off_and_period_are_those_of_its_start_up_without_noise() {
    // Each of the 24 records with four realisations of its noise (0.3 rpm, 300 N m):
    // the break-off peak found on the noisy record lies within 0.6 s of the one found
    // without noise (the largest distance is 0.56 s, #1: a flat peak), and that one
    // 0.2-3.4 s after the bit first turns (the release travels up the string and the
    // string unwinds before the surface torque drops). The period is within 2 % of
    // the noise-free one on all but a few (#14's autocorrelation has two peaks 7 %
    // apart), within 10 % on all. Before the rise to the break-off was measured from
    // the record's largest torque, #20 with the benchmark's own noise put its
    // break-off at 20.5 s instead of 14.9 s (the string torque's last row, ±9 kN m
    // of differenced speed noise, was its largest); SEED=3's #10 at 3.6 s for 4.0 s.
    let found: Vec<(usize, f64, Windows, Vec<Windows>)> = benchmark_scenarios(24)
        .into_par_iter()
        .enumerate()
        .map(|(i, sc)| {
            let clean = noise_free(&sc);
            let reference = windows_of(&clean, &clean.record().unwrap());
            let noisy = (0..4)
                .map(|k| {
                    let sc = Scenario {
                        seed: sc.seed + 1000 * k,
                        ..sc.clone()
                    };
                    windows_of(&sc, &sc.record().unwrap())
                })
                .collect();
            (i, bit_breaks_free_s(&sc), reference, noisy)
        })
        .collect();
    let (mut within_2_percent, mut all) = (0, 0);
    for (i, bit_s, reference, noisy) in &found {
        let lag = reference.peak_time_s - bit_s;
        assert!(
            (0.1..3.5).contains(&lag),
            "#{i}: the break-off {:.2} s is {lag:.2} s after the bit turns",
            reference.peak_time_s
        );
        let period = reference.period_s.expect("a period");
        for (k, w) in noisy.iter().enumerate() {
            let shift = w.peak_time_s - reference.peak_time_s;
            assert!(
                shift.abs() < 0.6,
                "#{i} SEED={k}: break-off at {:.2} s, {:.2} s without noise",
                w.peak_time_s,
                reference.peak_time_s
            );
            let off = (w.period_s.expect("a period") / period - 1.0).abs();
            assert!(
                off < 0.1,
                "#{i} SEED={k}: period {:?} for {period:.2} s",
                w.period_s
            );
            within_2_percent += usize::from(off < 0.02);
            all += 1;
        }
    }
    assert!(
        within_2_percent >= 90,
        "{within_2_percent} of {all} periods within 2 %"
    );
}

#[test]
fn a_speed_dropout_of_one_row_moves_no_window() {
    // A log's speed reads zero for one row, 30 s into the start-up (a dropout): the
    // string torque τ − I_TD dω/dt swings by tens of kN m for the rows around it,
    // more than any break-off. The windows stay where they are without it (to the
    // row), on a record fitted whole (#0) and on the chaotic #20, whose torque climbs
    // in steps to its largest values late in the record. Measured from the record's
    // largest torque, the rise and the break-off were both found at the dropout.
    for i in [0, 20] {
        let sc = benchmark_scenarios(24).remove(i);
        let record = sc.record().unwrap();
        let mut dropped = record.clone();
        let row = dropped
            .time_s
            .partition_point(|&t| t < record.time_s[0] + sc.rest_s + 30.0);
        dropped.top_drive_speed_rad_s[row] = 0.0;
        let (before, after) = (windows_of(&sc, &record), windows_of(&sc, &dropped));
        for (a, b, what) in [
            (before.peak_time_s, after.peak_time_s, "break-off"),
            (
                before.initial_s.1,
                after.initial_s.1,
                "initial window's end",
            ),
            (
                before.subsequent_s.1,
                after.subsequent_s.1,
                "subsequent window's end",
            ),
        ] {
            assert!(
                (a - b).abs() <= 0.011,
                "#{i}: the {what} at {a:.2} s moves to {b:.2} s with the dropout"
            );
        }
    }
}
