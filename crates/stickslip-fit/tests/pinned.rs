//! What the fit says it cannot pin, on records of the recovery benchmark under the
//! default (tracked-speed) drive: one given a case with the wrong bit depth, which
//! it does not reproduce and says so; one it fits exactly; those that only the
//! profile along ω_c, the windows cut at the late horizon, the continuation in the
//! windows' length or the search on the build-up bring to the truth (one of them
//! with coarse results that disagree on μ); and the ones at the record's ends and
//! at the bounds.

use std::sync::Mutex;
use stickslip_fit::fit;
use stickslip_fit::search::Unpinned;
use stickslip_fit::synthetic::benchmark_scenarios;
use stickslip_fit::{
    FitResult, Parameter, Problem, ProblemSettings, SearchProgress, SearchSettings,
};

/// Benchmark record `i` as a problem under the default drive, and the truth.
fn problem(i: usize) -> (Problem, [f64; 3]) {
    problem_of(&benchmark_scenarios(24).remove(i))
}

/// A scenario's record as a problem under the default drive, and the truth.
fn problem_of(scenario: &stickslip_fit::synthetic::Scenario) -> (Problem, [f64; 3]) {
    let problem = scenario.problem(&ProblemSettings::default()).unwrap();
    (problem, scenario.truth())
}

/// The default fit of `problem`. Its progress reports a plan that holds every
/// simulation run so far: the stages of search steps 4 and 5 add theirs when they
/// begin (before they did, `SEED=2`'s #15 went past its plan of 949 simulations).
fn fit_of(problem: &Problem) -> FitResult {
    let overrun = Mutex::new(None);
    let result = fit(problem, &SearchSettings::default(), &|p: SearchProgress| {
        if p.done > p.planned {
            overrun.lock().unwrap().get_or_insert(p);
        }
    })
    .unwrap();
    let overrun = overrun.into_inner().unwrap();
    assert!(overrun.is_none(), "progress beyond the plan: {overrun:?}");
    result
}

/// Benchmark record `i`'s scenario with its noise seed shifted by 1000 `k`.
fn with_noise(i: usize, k: u64) -> stickslip_fit::synthetic::Scenario {
    let mut scenario = benchmark_scenarios(24).remove(i);
    scenario.seed += 1000 * k;
    scenario
}

/// The default fit of benchmark record `i`, and the truth.
fn fitted(i: usize) -> (FitResult, [f64; 3]) {
    let (problem, truth) = problem(i);
    (fit_of(&problem), truth)
}

fn estimate(result: &FitResult, p: Parameter) -> &stickslip_fit::Estimate {
    result.estimates.iter().find(|e| e.parameter == p).unwrap()
}

#[test]
fn a_fit_far_above_the_noise_floor_says_it_does_not_reproduce_the_record() {
    // Record #16 (Well A, 2880 m, 72 rpm) given to a case whose bit is at 2300 m, as
    // a user who took the wrong depth would: no friction makes the shorter string's
    // period and slips those of the record, and every step of the search ends far
    // above the record's noise floor.
    let scenario = benchmark_scenarios(24).remove(16);
    let mut case = scenario.case();
    case.well.bit_depth_m = 2300.0;
    let problem = Problem::new(
        &case,
        &scenario.record().unwrap(),
        &stickslip_fit::default_parameters(false),
        &ProblemSettings::default(),
    )
    .unwrap();
    let result = fit_of(&problem);
    let floor = result.noise_floor_nm;
    println!(
        "{:?}, error {:.0} N m, noise floor {floor:.1} N m",
        result.estimates.iter().map(|e| e.value).collect::<Vec<_>>(),
        result.best.objective_nm
    );
    assert!((40.0..60.0).contains(&floor), "{floor}");
    assert!(result.best.objective_nm > 10.0 * floor);
    assert!(result.misfit);
    assert!(result.estimates.iter().all(|e| !e.pinned));
}

#[test]
fn a_misfit_on_the_build_up_is_led_to_the_truth_from_the_build_up() {
    // Record #20 (Well A, 3790 m, 36 rpm; chaotic: a 0.2 % change of μ moves a later
    // slip by 7 kN m) with its own noise and with another seed: the coarse results
    // agree on μ near 0.27-0.31 (−30 to −40 %), and every step before the search on
    // the build-up ends there, at 2022 and 1649 N m, 33-40 times the record's noise
    // floor of about 50 N m (the best within ±2 % of the truth 67 and 121 N m). Its
    // error on the build-up alone is 11 times that floor, so the search on the
    // build-up to the break-off, before any slip, goes first, and the continuation
    // from its best point ends within 2 % of μ and f_rat at 59 and 83 N m, below the
    // 1.8 times the floor that would continue the search (the exact truth gives
    // 2279 N m with the record's own noise: its slips are a lottery).
    for k in [0, 1] {
        let (_, result, values, truth) = fitted_with_noise(20, k);
        assert_friction_within(&values, truth, 0.025);
        assert!(result.best.objective_nm < 1.8 * result.noise_floor_nm);
        assert!(!result.misfit);
    }
}

#[test]
fn a_start_that_the_coarse_model_misranks_is_not_continued() {
    // Record #9 (Well B, 3770 m, 70 rpm) with its own noise: the tracked drive's
    // bias keeps the fit at 4.9 times the floor after the continuation, μ −0.8 %, so
    // the search on the build-up runs. Its grid's best point on the coarse model, at
    // μ 0.58 and ω_c 0.15, fits the build-up on the case's cells 2.8 times worse than
    // the result does (273 N m against 97): the fit does not continue it, 5158
    // simulations instead of 5558 (measured with the admission switched off), and
    // ends where it would have.
    let (result, truth) = fitted(9);
    let values: Vec<f64> = result.estimates.iter().map(|e| e.value).collect();
    assert_friction_within(&values, truth, 0.015);
    assert!(
        result.simulations < 5350,
        "{} simulations",
        result.simulations
    );
}

#[test]
fn a_start_that_comes_back_to_the_result_is_not_continued_further() {
    // Record #13 (Well B, 2200 m, 34 rpm) with another noise seed: steps 1-4 end at
    // μ −0.0 %, f_rat +0.4 %, but at 98 N m, twice the floor (the best error within
    // ±2 % of the truth is 147 N m), so the continuation and the search on the
    // build-up both run. The build-up's start comes back within 1 % of the result's
    // μ and f_rat after two of its seven stages: the fit stops it there, 4569
    // simulations instead of 4924, and ends where it did.
    let (_, result, values, truth) = fitted_with_noise(13, 1);
    assert_friction_within(&values, truth, 0.006);
    assert!(
        (4400..4750).contains(&result.simulations),
        "{} simulations",
        result.simulations
    );
}

#[test]
fn a_fit_at_the_truth_says_the_record_pins_mu_and_the_ratio() {
    // Record #16 (Well A, 2880 m, 72 rpm): μ +0.07 %, f_rat −0.24 %, the windows
    // compared whole.
    let (result, truth) = fitted(16);
    assert_eq!(result.compared_until_s, None);
    // At the record's noise floor: it reproduces the record.
    println!(
        "error {:.0} N m, noise floor {:.1} N m",
        result.best.objective_nm, result.noise_floor_nm
    );
    assert!(!result.misfit);
    assert!(result.best.objective_nm < 1.3 * result.noise_floor_nm);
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
fn recovers(i: usize, within: [f64; 3]) -> FitResult {
    recovers_with_noise(i, 0, within)
}

/// [`recovers`] on benchmark record `i` made with its noise seed shifted by 1000 `k`
/// (the recovery benchmark's `SEED=k`).
fn recovers_with_noise(i: usize, k: u64, within: [f64; 3]) -> FitResult {
    let (problem, truth) = problem_of(&with_noise(i, k));
    let result = fit_of(&problem);
    let at_truth = result
        .compared_problem(&problem)
        .evaluate(&truth)
        .unwrap()
        .objective_nm;
    let values: Vec<f64> = result.estimates.iter().map(|e| e.value).collect();
    println!(
        "#{i}: {values:?} (true {truth:?}), error {:.0} N m, at the truth {at_truth:.0}",
        result.best.objective_nm
    );
    for ((v, t), w) in values.iter().zip(truth).zip(within) {
        assert!((v / t - 1.0).abs() < w, "#{i}: {v} vs {t}");
    }
    assert!(result.best.objective_nm < 1.1 * at_truth);
    result
}

#[test]
fn a_fit_far_above_the_noise_floor_is_compared_where_the_model_predicts_it_near_its_result() {
    // Record #6 (Well A, 3090 m, 32 rpm) with another noise seed: a 0.2 % change of μ
    // moves the slips from half a period after the break-off on, so the windows end
    // there (4.1 s after the break-off, 20.7 s before the windows' end), and on what
    // is left the fit ended at μ −0.70 %, f_rat +0.62 %, ω_c −0.68 % at 45 N m (the
    // truth 46). Since the moving average's edges hold rows a hair off them
    // (docs/fit-history.md, 2026-12-25) it ends at μ +2.6 %, f_rat −2.6 %, ω_c +0.9 %
    // at 48 N m, the truth 45. With `SEED=1` (here until its torque offset was found
    // past a noisy first row) its windows are now cut only 9.4 s before their end.
    let result = recovers_with_noise(6, 3, [0.04, 0.04, 0.05]);
    let (problem, _) = problem_of(&with_noise(6, 3));
    let w = problem.windows();
    let until = result.compared_until_s.expect("the windows are cut");
    println!(
        "compared until {until:.2} s, break-off {:.2} s, period {:?}",
        w.peak_time_s, w.period_s
    );
    assert!(until < w.subsequent_s.1 - 10.0);
    assert!(!result.misfit);
}

#[test]
fn the_profile_along_the_threshold_speed_finds_its_lower_valley() {
    // Record #5 (Well B, 2860 m, 107 rpm): the error along ω_c has several valleys
    // (at the fitted μ and f_rat: 185, 306, 476, 418, 389, 318, 127, 441, 581 N m from
    // ω_c 0.51 to 0.86). The refinement stops in the one at ω_c 0.51 (the truth 0.86)
    // with 184 N m; the profile's point at 1.25 times (156 N m) leads the refinement
    // to ω_c 0.826 (−4 %) at 84 N m, μ +0.12 % and f_rat −0.56 %, where the exact
    // truth gives 85 N m, the best of the ±2 % neighbourhood (on the windows before
    // the break-off was found from the 99th percentile; on today's the continuation
    // takes it on to ω_c 0.830 at 62 N m, μ +0.48 %, f_rat −0.56 %).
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

/// The default fit of benchmark record `i` made with its noise seed shifted by
/// 1000 `k` (the recovery benchmark's `SEED=k`): the problem, the result, its μ,
/// f_rat and ω_c, and the truth.
fn fitted_with_noise(i: usize, k: u64) -> (Problem, FitResult, Vec<f64>, [f64; 3]) {
    let (problem, truth) = problem_of(&with_noise(i, k));
    let result = fit_of(&problem);
    let values: Vec<f64> = result.estimates.iter().map(|e| e.value).collect();
    println!(
        "#{i}, SEED={k}: {values:?} (true {truth:?}), error {:.0} N m, floor {:.0}, \
         compared until {:?}",
        result.best.objective_nm, result.noise_floor_nm, result.compared_until_s
    );
    (problem, result, values, truth)
}

/// μ and f_rat of `values` within `within` (a fraction) of the truth.
fn assert_friction_within(values: &[f64], truth: [f64; 3], within: f64) {
    for (v, t) in values.iter().zip(truth).take(2) {
        assert!((v / t - 1.0).abs() < within, "{v} vs {t}");
    }
}

#[test]
fn a_fit_far_above_the_noise_floor_that_the_model_predicts_is_led_to_the_truth_by_growing_windows()
{
    // Record #14 (Well A, 2430 m, 47 rpm) with another noise seed: the search ends at
    // μ −6.9 %, f_rat +8.1 % at 379 N m, 7 times the record's noise floor, and the
    // model predicts the record there (no horizon). On the line from there to the
    // truth the initial window's error falls smoothly from 193 to 56 N m, while the
    // whole windows' error jumps between 85 and 1420 N m; the initial window alone has
    // a valley along which μ and ω_c trade off (its polish ends at 52 N m, ω_c +3 %,
    // μ −6.4 %). Polished on it, then on windows half a period longer at a time, each
    // from the last, the fit comes to μ −0.8 % at 122 N m, 2.3 times the floor of
    // 53 N m (1.44 times the best error within ±2 % of the truth), and the search on
    // the build-up took it on to μ +0.1 %, f_rat +0.2 % at 68 N m. Since the moving
    // average's edges hold rows a hair off them (docs/fit-history.md, 2026-12-25) the
    // continuation ends at μ −1.9 %, f_rat +2.1 % at 50 N m, below the floor of 52 and
    // the truth's 84 N m, and the search on the build-up does not run.
    let (problem, result, values, truth) = fitted_with_noise(14, 1);
    let at_truth = problem.evaluate(&truth).unwrap().objective_nm;
    println!("at the truth {at_truth:.0} N m");
    assert!(result.compared_until_s.is_none());
    assert_friction_within(&values, truth, 0.03);
    assert!(result.best.objective_nm < 1.5 * result.noise_floor_nm);
    assert!(result.best.objective_nm < at_truth);
    assert!(!result.misfit);
}

#[test]
fn a_fit_whose_windows_end_at_the_first_horizon_is_led_by_growing_windows_too() {
    // Record #14 (Well A, 2430 m, 47 rpm) with a third noise seed: its coarse results
    // disagree on μ, so both windows end at the horizon of search step 4, and the
    // search ends at μ +23.6 %, f_rat −19.1 % at 336 N m, 6.8 times the floor, on the
    // valley μ f_rat ≈ constant. While the continuation ran on whole windows alone the
    // fit stopped there (the search on the build-up admitted no start). Continued on
    // its cut windows, then searched on the build-up from there, it ends at μ +1.3 %,
    // f_rat −1.6 % at 191 N m.
    let (_, result, values, truth) = fitted_with_noise(14, 2);
    assert!(result.compared_until_s.is_some(), "the windows are cut");
    assert_friction_within(&values, truth, 0.03);
    assert!(!result.misfit);
}

#[test]
fn a_fit_led_by_growing_windows_may_start_on_windows_cut_at_its_horizon() {
    // Record #8 (Well A, 3550 m, 58 rpm) with another noise seed: the search ends at
    // μ −3.3 % at 539 N m, 7.9 times its best error within ±2 % of the truth; the
    // windows cut at the late horizon leave it at 296 N m, still 5.8 times the noise
    // floor of 51 N m there. The continuation in the windows' length on the cut
    // windows brings it to μ +0.2 %, f_rat −0.3 %.
    let (_, result, values, truth) = fitted_with_noise(8, 2);
    assert!(result.compared_until_s.is_some());
    assert_friction_within(&values, truth, 0.01);
    assert!(result.best.objective_nm < 1.2 * result.noise_floor_nm);
}

#[test]
fn a_fit_twice_the_noise_floor_is_led_to_the_truth_by_growing_windows() {
    // Record #15 (Well B, 2660 m, 59 rpm) with another noise seed: the search ended
    // at μ −4.1 %, f_rat +3.5 % at 121 N m, 1.9 times the record's noise floor of
    // 63 N m (on the benchmark's own noise the fits end at 0.9-1.6 times it; measured
    // before the break-off was found from the 99th percentile). Above 1.8 times the
    // continuation in the windows' length runs, and ends within 0.1 % of μ and f_rat
    // at 46 N m, below the truth's 47. The coarse results that converged spread over
    // μ by more than 10 % of it, so the search also looked for a horizon (there is
    // none: the windows stay whole) and profiled along μ, and the fit still says that
    // μ is not pinned: on this record too cautious.
    let (problem, result, values, truth) = fitted_with_noise(15, 2);
    assert!(result.compared_until_s.is_none());
    assert_friction_within(&values, truth, 0.005);
    assert!(result.best.objective_nm < result.noise_floor_nm);
    let at_truth = result
        .compared_problem(&problem)
        .evaluate(&truth)
        .unwrap()
        .objective_nm;
    assert!(result.best.objective_nm < 1.05 * at_truth, "{at_truth}");
    let mu = estimate(&result, Parameter::StaticCoefficient);
    assert!(!mu.pinned);
    let why = Unpinned::of(mu.value, mu.local_standard_error, mu.start_spread);
    assert!(
        matches!(why, Some(Unpinned::Spread { spread, .. }) if spread > 0.1 * mu.value),
        "{why:?}"
    );
}

#[test]
fn a_record_whose_string_torque_spiked_at_its_end_is_fitted() {
    // Record #22 (Well A, 1770 m, 61 rpm): in the last row the moving average of the
    // speed narrows to the row itself, and I_TD times its noise over one sample made
    // the string torque's largest value there. Taken for the break-off, it refused the
    // record ("no torque peak followed by a drop"); with the acceleration held at the
    // ends the break-off is found after the rise, and μ and f_rat come within 0.4 %.
    let (result, truth) = fitted(22);
    let values: Vec<f64> = result.estimates.iter().map(|e| e.value).collect();
    println!(
        "{values:?} (true {truth:?}), error {:.0} N m",
        result.best.objective_nm
    );
    assert_friction_within(&values, truth, 0.015);
    assert!(result.best.objective_nm < 1.2 * result.noise_floor_nm);
}

#[test]
fn a_fit_that_the_record_does_not_pin_stays_inside_its_bounds() {
    // Record #10 (Well A, 1520 m, 83 rpm): the string hangs almost vertical (the
    // build starts at 1500 m), and the error is at the record's noise floor from μ 0.7
    // to 2 (the truth 0.52). The search ends at ω_c's upper bound of 3 rad/s, where
    // the refinement's quadratic has its minimum beyond the bound (at 3.32, once
    // reported as the estimate). Every estimate is inside its bounds, and none is
    // reported pinned.
    let (problem, truth) = problem(10);
    let result = fit_of(&problem);
    let values: Vec<f64> = result.estimates.iter().map(|e| e.value).collect();
    println!(
        "{values:?} (true {truth:?}), error {:.0} N m",
        result.best.objective_nm
    );
    for (e, b) in result.estimates.iter().zip(problem.parameters()) {
        assert!(
            (b.lower..=b.upper).contains(&e.value),
            "{}: {} outside {}..{}",
            e.parameter,
            e.value,
            b.lower,
            b.upper
        );
        assert!(!e.pinned, "{} reported pinned", e.parameter);
    }
}
