//! What the fit says it cannot pin, on two records of the recovery benchmark under the
//! default (tracked-speed) drive: one it fits far off, one it fits exactly.

use stickslip_fit::search::Unpinned;
use stickslip_fit::synthetic::benchmark_scenarios;
use stickslip_fit::{FitResult, Parameter, Problem, ProblemSettings, SearchSettings};
use stickslip_fit::{default_parameters, fit};

/// The default fit of benchmark record `i`, and the truth.
fn fitted(i: usize) -> (FitResult, [f64; 3]) {
    let scenario = benchmark_scenarios(24).remove(i);
    let record = scenario.record().unwrap();
    let problem = Problem::new(
        &scenario.case(),
        &record,
        &default_parameters(false),
        &ProblemSettings::default(),
    )
    .unwrap();
    let result = fit(&problem, &SearchSettings::default(), &|_| {}).unwrap();
    (result, scenario.truth())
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
