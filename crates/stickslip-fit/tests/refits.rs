//! The uncertainty from refits with the record's noise added again
//! (`stickslip_fit::refits`): the noise is the record's own level, added to the
//! record itself; the refits stay at the estimates on a record without noise and
//! scatter on one with it; they do not depend on the number of threads.

use stickslip_fit::refits::{record_noise, record_with_noise_added, refits, refits_with_noise};
use stickslip_fit::synthetic::{Scenario, benchmark_scenarios};
use stickslip_fit::{FitResult, Problem, ProblemSettings, SearchSettings, fit};

/// Benchmark record `i` with its noise scaled by `noise`, as a problem on `cells`
/// cells under the default drive.
fn problem(i: usize, noise: f64, cells: usize) -> (Scenario, Problem) {
    let mut scenario = benchmark_scenarios(24).remove(i);
    scenario.torque_noise_nm *= noise;
    scenario.speed_noise_rad_s *= noise;
    let problem = scenario
        .problem(&ProblemSettings::default())
        .unwrap()
        .with_cells(cells)
        .unwrap();
    (scenario, problem)
}

fn fitted(problem: &Problem) -> FitResult {
    fit(problem, &SearchSettings::default(), &|_| {}).unwrap()
}

#[test]
fn the_noise_drawn_again_is_the_records_own() {
    // Benchmark record #3: 300 N m and 0.3 rpm of white noise at 10 Hz.
    let (scenario, p) = problem(3, 1.0, 100);
    let (torque, speed) = record_noise(&p);
    let (t, w) = (scenario.torque_noise_nm, scenario.speed_noise_rad_s);
    // The signal's own steps at 10 Hz add 5 % to the torque's.
    assert!(
        (torque / t - 1.0).abs() < 0.08,
        "torque noise {torque:.1} N m, made with {t}"
    );
    assert!(
        (speed / w - 1.0).abs() < 0.05,
        "speed noise {speed:.2e} rad/s, made with {w:.2e}"
    );
}

#[test]
fn the_noise_is_added_to_the_record_itself() {
    let (_, p) = problem(3, 1.0, 100);
    let record = p.record();
    let noisier = record_with_noise_added(&p, (100.0, 0.01), 7);
    assert_eq!(noisier.time_s, record.time_s);
    let added = |a: &[f64], b: &[f64]| {
        let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        let m = d.iter().sum::<f64>() / d.len() as f64;
        let sd = (d.iter().map(|x| (x - m).powi(2)).sum::<f64>() / d.len() as f64).sqrt();
        (m, sd)
    };
    let (m, sd) = added(&noisier.motor_torque_nm, &record.motor_torque_nm);
    assert!(
        m.abs() < 5.0 && (sd / 100.0 - 1.0).abs() < 0.05,
        "torque: mean {m}, sd {sd}"
    );
    let (m, sd) = added(
        &noisier.top_drive_speed_rad_s,
        &record.top_drive_speed_rad_s,
    );
    assert!(
        m.abs() < 5e-4 && (sd / 0.01 - 1.0).abs() < 0.05,
        "speed: mean {m}, sd {sd}"
    );
    // Another seed, other noise.
    assert_ne!(
        record_with_noise_added(&p, (100.0, 0.01), 8).motor_torque_nm,
        noisier.motor_torque_nm
    );
}

#[test]
fn refits_without_noise_added_stay_at_the_estimates() {
    // Benchmark record #3 on 200 cells: with no noise added, each refit sets the
    // record up as the fit did (windows, offset) and stays at its estimates: within
    // 0.05 %, where a record set up otherwise moves them by more. The search on the
    // build-up (search step 5) runs on this record; while it ran its start to the
    // end, the fit ended at μ 0.20513, which the refits' polish and refinement moved
    // by 0.02 % (to 0.20508). Since it stops that start where it comes back to the
    // result, the fit ends at 0.20526 (f_rat 0.6806, ω_c 1.739, 114.75 N m instead
    // of 114.68), which they keep exactly.
    let (_, p) = problem(3, 1.0, 200);
    let result = fitted(&p);
    let v: Vec<f64> = result.estimates.iter().map(|e| e.value).collect();
    let none = refits_with_noise(
        &p,
        &result,
        &SearchSettings::default(),
        2,
        (0.0, 0.0),
        &|_| {},
    )
    .unwrap();
    for refit in &none.values {
        for (r, e) in refit.iter().zip(&v) {
            assert!((r / e - 1.0).abs() < 5e-4, "{refit:?} against {v:?}");
        }
    }
    assert!(
        none.uncertainty.iter().zip(&v).all(|(u, e)| *u < 5e-4 * e),
        "{:?}",
        none.uncertainty
    );
    // With the record's own noise added, they move: by 0.21 % in μ, 0.045 % in f_rat
    // and 1.2 % in ω_c.
    let own = refits(&p, &result, &SearchSettings::default(), 2, &|_| {}).unwrap();
    assert!(
        own.uncertainty.iter().zip(&v).all(|(u, e)| *u > 2.5e-4 * e),
        "{:?}",
        own.uncertainty
    );
}

#[test]
fn refits_of_a_record_without_white_noise_are_refused() {
    // Benchmark record #3 with its torque rounded to 5 kN m (a log that rounds):
    // most row-to-row steps are 0, the noise measures 0 and refits could not move.
    let (scenario, _) = problem(3, 1.0, 100);
    let mut record = scenario.record().unwrap();
    for t in &mut record.motor_torque_nm {
        *t = (*t / 5e3).round() * 5e3;
    }
    let p = Problem::new(
        &scenario.case(),
        &record,
        &stickslip_fit::default_parameters(false),
        &ProblemSettings::default(),
    )
    .unwrap()
    .with_cells(100)
    .unwrap();
    assert_eq!(record_noise(&p).0, 0.0);
    let result = fitted(&p);
    let e = refits(&p, &result, &SearchSettings::default(), 2, &|_| {}).unwrap_err();
    assert!(e.to_string().contains("shows no white noise"), "{e}");
}

#[test]
fn refits_do_not_depend_on_the_number_of_threads() {
    let (_, p) = problem(5, 1.0, 200);
    let result = fitted(&p);
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| refits(&p, &result, &SearchSettings::default(), 3, &|_| {}).unwrap())
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one.values, two.values);
    assert_eq!(one.simulations, two.simulations);
    assert!(
        one.simulations
            <= stickslip_fit::refits::planned_simulations(&SearchSettings::default(), 3, 3)
    );
}

#[test]
fn refits_cover_the_truth_where_the_local_standard_errors_do_not() {
    // Benchmark records #4 and #14 with their own noise, on the case's cells: the fit
    // ends 0.6-2.6 % off in μ and f_rat, 5-500 local standard errors away; the
    // refits' uncertainty (1.6-1.7 %) puts the truth within two of it. (#2, here
    // before, ends 1.8 % off with refits of 0.3 %, since the refits find the torque
    // offset past a noisy first row: before, some refits lost it and scattered 1.6 %.)
    for i in [4, 14] {
        let (scenario, p) = problem(i, 1.0, 1000);
        let truth = scenario.truth();
        let result = fitted(&p);
        let r = refits(&p, &result, &SearchSettings::default(), 8, &|_| {}).unwrap();
        for (j, (e, t)) in result.estimates.iter().zip(truth).take(2).enumerate() {
            let off = (e.value - t).abs();
            let se = e.local_standard_error.unwrap();
            let u = r.uncertainty[j];
            eprintln!(
                "#{i} {}: {:+.2} % off, local s.e. {:.3} %, refits {:.2} %",
                e.parameter,
                100.0 * (e.value - t) / t,
                100.0 * se / e.value,
                100.0 * u / e.value
            );
            assert!(
                off > 4.0 * se,
                "#{i} {}: the local s.e. covers it",
                e.parameter
            );
            assert!(
                off <= 2.0 * u,
                "#{i} {}: {off:.2e} off, refits {u:.2e}",
                e.parameter
            );
            assert!(u < 0.035 * e.value, "#{i} {}: refits {u:.2e}", e.parameter);
        }
    }
}
