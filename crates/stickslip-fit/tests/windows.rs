//! Where a fit finds a record's break-off and period (`Windows::find`), on the
//! recovery benchmark's records: the same with noise as without it, after the bit
//! has broken free, and not moved by a glitch of the log; and the glitch itself,
//! a row whose speed the log lost, found and repaired (`speed_dropouts`).

use rayon::prelude::*;
use stickslip::{Case, RPM, simulate};
use stickslip_fit::problem::speed_dropouts;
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

/// `record` with the top-drive speed of `rows` rows from `from_s` into the start-up
/// of `scenario` reading zero.
fn with_dropout(
    scenario: &Scenario,
    record: &stickslip::Trend,
    from_s: f64,
    rows: usize,
) -> (stickslip::Trend, usize) {
    let mut dropped = record.clone();
    let row = dropped
        .time_s
        .partition_point(|&t| t < record.time_s[0] + scenario.rest_s + from_s);
    for r in row..row + rows {
        dropped.top_drive_speed_rad_s[r] = 0.0;
    }
    (dropped, row)
}

#[test]
fn a_speed_dropout_is_repaired_and_moves_no_window() {
    // A log's speed reads zero for one row, or two, 30 s into the start-up (a
    // dropout): the string torque τ − I_TD dω/dt would swing by tens of kN m for the
    // rows around it, more than any break-off, and the tracked-speed drive would
    // take the zero in. The rows are found, replaced by their neighbours' median,
    // and the windows stay where they are without them (to the row), on a record
    // fitted whole (#0) and on the chaotic #20, whose torque climbs in steps to its
    // largest values late in the record; the error at the truth is the one without
    // the dropout. Without the repair, measured from the record's largest string
    // torque, the rise and the break-off were both found at the dropout; with the
    // 99th percentile alone the windows held (the error at the truth moves little
    // on these records; on the CLI's example record it does, next test).
    for (i, rows) in [(0, 1), (20, 2)] {
        let sc = benchmark_scenarios(24).remove(i);
        let record = sc.record().unwrap();
        let (dropped, row) = with_dropout(&sc, &record, 30.0, rows);
        let found: Vec<usize> = speed_dropouts(&dropped).iter().map(|d| d.row).collect();
        assert_eq!(found, (row..row + rows).collect::<Vec<_>>(), "#{i}");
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
        let at_truth = |r: &stickslip::Trend| {
            Problem::new(
                &sc.case(),
                r,
                &default_parameters(false),
                &ProblemSettings::default(),
            )
            .unwrap()
            .evaluate(&sc.truth())
            .unwrap()
            .objective_nm
        };
        let (clean, repaired) = (at_truth(&record), at_truth(&dropped));
        println!(
            "#{i}: error at the truth {clean:.1} N m, with the dropout repaired {repaired:.1}"
        );
        assert!(
            (repaired / clean - 1.0).abs() < 0.02,
            "#{i}: {repaired} vs {clean}"
        );
    }
}

#[test]
fn a_repaired_speed_dropout_leaves_the_error_at_the_truth_as_it_was() {
    // The CLI's example record (examples/well-b-startup-record.csv: Well B, μ 0.35,
    // f_rat 0.6, ω_c 1.2, 120 N m and 0.1 rpm of noise) with its speed reading zero
    // for one row at 30 s. The tracked-speed drive holds the model on the recorded
    // speed, and the lost row kicks it: unrepaired, the error at the truth rises
    // from 156 to 169 N m, and the fit of that record ended at 68 N m instead of 21,
    // after 1073 simulations instead of 791.
    let mut spec = stickslip::samples::well_b_reference();
    spec.friction.static_coefficient = 0.35;
    spec.friction.dynamic_ratio = 0.6;
    spec.friction.threshold_speed_rad_s = 1.2;
    spec.simulation.duration_s = 45.0;
    let record = stickslip_fit::synthetic::noisy_record(&spec, 120.0, 0.1 * RPM, 1).unwrap();
    let mut dropped = record.clone();
    let row = record.time_s.partition_point(|&t| t < 30.0);
    dropped.top_drive_speed_rad_s[row] = 0.0;
    let problem = |r: &stickslip::Trend| {
        Problem::new(
            &spec,
            r,
            &default_parameters(false),
            &ProblemSettings::default(),
        )
        .unwrap()
    };
    let repaired = problem(&dropped);
    assert_eq!(repaired.speed_dropouts().len(), 1);
    assert_eq!(repaired.speed_dropouts()[0].row, row);
    let truth = [0.35, 0.6, 1.2];
    let clean = problem(&record).evaluate(&truth).unwrap().objective_nm;
    let fixed = repaired.evaluate(&truth).unwrap().objective_nm;
    println!("error at the truth {clean:.1} N m, with the dropout repaired {fixed:.1}");
    assert!((fixed / clean - 1.0).abs() < 0.02, "{fixed} vs {clean}");
}

#[test]
fn no_row_of_a_noisy_record_is_taken_for_a_dropout() {
    // The 24 benchmark records with four noises each (0.3 rpm at 100 Hz: the
    // threshold is the 5 rpm floor, 17 times the noise), about 470 000 rows: none.
    let found: usize = benchmark_scenarios(24)
        .into_par_iter()
        .map(|sc| {
            (0..4)
                .map(|k| {
                    let sc = Scenario {
                        seed: sc.seed + 1000 * k,
                        ..sc.clone()
                    };
                    speed_dropouts(&sc.record().unwrap()).len()
                })
                .sum::<usize>()
        })
        .sum();
    assert_eq!(found, 0);
}
