//! What the fit says it cannot pin, on two records of the recovery benchmark under the
//! default (tracked-speed) drive: one it fits far off, one it fits exactly; and two
//! that only the profile along ω_c brings to the truth.

use stickslip_fit::search::Unpinned;
use stickslip_fit::synthetic::benchmark_scenarios;
use stickslip_fit::{FitResult, Parameter, Problem, ProblemSettings, SearchSettings};
use stickslip_fit::{default_parameters, fit};

/// Benchmark record `i` as a problem under the default drive, and the truth.
fn problem(i: usize) -> (Problem, [f64; 3]) {
    let scenario = benchmark_scenarios(24).remove(i);
    let record = scenario.record().unwrap();
    let problem = Problem::new(
        &scenario.case(),
        &record,
        &default_parameters(false),
        &ProblemSettings::default(),
    )
    .unwrap();
    (problem, scenario.truth())
}

/// The default fit of benchmark record `i`, and the truth.
fn fitted(i: usize) -> (FitResult, [f64; 3]) {
    let (problem, truth) = problem(i);
    let result = fit(&problem, &SearchSettings::default(), &|_| {}).unwrap();
    (result, truth)
}

fn estimate(result: &FitResult, p: Parameter) -> &stickslip_fit::Estimate {
    result.estimates.iter().find(|e| e.parameter == p).unwrap()
}

#[test]
fn a_fit_far_off_the_truth_says_the_record_does_not_pin_mu() {
    // Record #20 (Well A, 3790 m, 36 rpm): the search ends at μ −30 %, where the
    // local standard error is 0.1 % of μ. Its 12 coarse results lie within 19 % of
    // each other on the case's cells with μ from 0.28 to 0.46, a spread of about 19 %
    // of the estimate: μ is not pinned. Counting only the coarse model's converged
    // searches, μ was reported pinned.
    let (result, truth) = fitted(20);
    let mu = estimate(&result, Parameter::StaticCoefficient);
    println!(
        "mu {} (true {}), s.e. {:?}, spread {:?}, {} converged",
        mu.value, truth[0], mu.local_standard_error, mu.start_spread, result.converged_starts
    );
    assert!((mu.value / truth[0] - 1.0).abs() > 0.2, "{}", mu.value);
    assert!(!mu.pinned);
    let why = Unpinned::of(mu.value, mu.local_standard_error, mu.start_spread);
    assert!(
        matches!(why, Some(Unpinned::Spread { spread, .. }) if spread > 0.15 * mu.value),
        "{why:?}"
    );
    assert!(result.converged_starts >= 10, "{}", result.converged_starts);
}

#[test]
fn a_fit_at_the_truth_says_the_record_pins_mu_and_the_ratio() {
    // Record #6 (Well A, 3090 m, 32 rpm): μ +0.02 %, f_rat +0.01 %.
    let (result, truth) = fitted(6);
    for (p, t) in [
        (Parameter::StaticCoefficient, truth[0]),
        (Parameter::DynamicRatio, truth[1]),
    ] {
        let e = estimate(&result, p);
        println!("{p}: {} (true {t}), spread {:?}", e.value, e.start_spread);
        assert!((e.value / t - 1.0).abs() < 0.005, "{p}: {} vs {t}", e.value);
        assert!(
            e.pinned,
            "{p} reported not pinned: spread {:?}",
            e.start_spread
        );
    }
}

/// The default fit of benchmark record `i` against the truth: each of μ, f_rat and
/// ω_c within its fraction of the truth (`within`), and the error found below 1.1
/// times the error at the truth.
fn recovers(i: usize, within: [f64; 3]) {
    let (problem, truth) = problem(i);
    let result = fit(&problem, &SearchSettings::default(), &|_| {}).unwrap();
    let at_truth = problem.evaluate(&truth).unwrap().objective_nm;
    let values: Vec<f64> = result.estimates.iter().map(|e| e.value).collect();
    println!(
        "#{i}: {values:?} (true {truth:?}), error {:.0} N m, at the truth {at_truth:.0}",
        result.best.objective_nm
    );
    for ((v, t), w) in values.iter().zip(truth).zip(within) {
        assert!((v / t - 1.0).abs() < w, "#{i}: {v} vs {t}");
    }
    assert!(result.best.objective_nm < 1.1 * at_truth);
}

#[test]
fn the_profile_along_the_threshold_speed_finds_its_lower_valley() {
    // Record #5 (Well B, 2860 m, 107 rpm): the error along ω_c has several valleys
    // (at the fitted μ and f_rat: 185, 306, 476, 418, 389, 318, 127, 441, 581 N m from
    // ω_c 0.51 to 0.86). The refinement stops in the one at ω_c 0.51 (the truth 0.86)
    // with 184 N m; the profile's point at 1.25 times (156 N m) leads the refinement
    // to ω_c 0.826 (−4 %) at 84 N m, μ +0.12 % and f_rat −0.56 %. The exact truth
    // gives 85 N m, the best of the ±2 % neighbourhood.
    recovers(5, [0.02, 0.02, 0.1]);
}

#[test]
fn the_profile_along_the_threshold_speed_gives_the_polish_a_rival_valley() {
    // Record #15 (Well B, 2660 m, 59 rpm): the low errors lie on a strip about 0.5 %
    // wide in ω_c beside a cliff (850 N m on its other side), and the coarse results
    // all lead to one place on it, μ +5.1 % at 164 N m. The profile along ω_c from
    // the polish's seed gives a rival, polished beside it, that ends at μ +0.76 %,
    // f_rat −0.34 % and ω_c −2.4 % at 56 N m, below the truth's 64 N m.
    recovers(15, [0.02, 0.015, 0.1]);
}
