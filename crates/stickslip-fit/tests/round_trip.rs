//! Round trip: a record simulated with known friction, plus noise, is fitted back.

use stickslip::samples;
use stickslip_fit::synthetic::noisy_record;
use stickslip_fit::{
    DriveMode, Parameter, Problem, ProblemSettings, SearchSettings, default_parameters, fit,
};

/// Well B (the authors' reference case) at 200 cells, `duration_s` long.
fn small_well_b(duration_s: f64) -> stickslip::CaseSpec {
    let mut spec = samples::well_b_reference();
    spec.simulation.cells = 200;
    spec.simulation.duration_s = duration_s;
    spec
}

/// The errors a round trip under `drive` (with its own search) must stay within:
/// μ, f_rat and ω_c, relative.
struct Limits {
    mu: f64,
    ratio: f64,
    threshold: f64,
}

#[test]
fn a_noisy_record_is_fitted_back_with_every_parameter_pinned() {
    // At about three times the errors achieved: +0.148 %, −0.113 %, −0.20 % since the
    // string torque's ends are held on every record (its mean after the break-off,
    // and so f_rat₀ and the grid, moved by 0.03 %, and the search ends at 63.8 N m
    // where it had found 62.5 N m at −0.040 %, +0.014 %, −0.19 %); 0.03 %, 0.09 %,
    // 0.27 % with the torques low-passed in one pass; before the polish on the case's
    // own cells, 0.31 %, 0.17 %, 0.41 %.
    round_trip(
        DriveMode::RecordedSpeed,
        Limits {
            mu: 0.004,
            ratio: 0.003,
            threshold: 0.012,
        },
    );
}

#[test]
fn a_noisy_record_is_fitted_back_under_the_default_tracked_drive() {
    // At about five times the errors achieved (+0.072 %, −0.054 %, −0.32 %; before
    // the string torque's ends were held on every record, +0.089 %, −0.057 %,
    // −0.37 %, when the recorded-speed drive did better on this 200-cell record).
    round_trip(
        DriveMode::default(),
        Limits {
            mu: 0.0045,
            ratio: 0.003,
            threshold: 0.018,
        },
    );
}

fn round_trip(drive: DriveMode, limits: Limits) {
    // 40 s: the start-up, the break-off peak near 9 s and about three 10 s cycles.
    let truth = small_well_b(40.0);
    let (mu, ratio, threshold) = (
        truth.friction.static_coefficient,
        truth.friction.dynamic_ratio,
        truth.friction.threshold_speed_rad_s,
    );
    // Torque noise 120 N m (0.6 % of the 20.5 kN m break-off torque), speed noise
    // 0.1 rpm, both white at the record's 100 Hz.
    let rec = noisy_record(&truth, 120.0, 0.1 * stickslip::RPM, 0x5eed_1234_abcd_0001).unwrap();
    // Start from a case that is wrong in all three.
    let mut base = truth.clone();
    base.friction.static_coefficient = 0.5;
    base.friction.dynamic_ratio = 0.9;
    base.friction.threshold_speed_rad_s = 0.5;
    let settings = ProblemSettings {
        drive,
        ..ProblemSettings::default()
    };
    let problem = Problem::new(&base, &rec, &default_parameters(false), &settings).unwrap();
    let w = problem.windows();
    println!(
        "windows: period {:?} s, peak at {:.2} s, initial {:?}, subsequent {:?}",
        w.period_s, w.peak_time_s, w.initial_s, w.subsequent_s
    );
    let result = fit(&problem, &SearchSettings::for_drive(drive), &|_| {}).unwrap();
    for e in &result.estimates {
        println!(
            "{} = {:.4}, local s.e. {:?}, spread over starts {:?} (bounds {}..{})",
            e.parameter, e.value, e.local_standard_error, e.start_spread, e.lower, e.upper
        );
    }
    println!(
        "error {:.1} N m (initial {:.1}, subsequent {:?}); {} simulations ({} on the grid), grid best {:?}",
        result.best.objective_nm,
        result.best.rms_initial_nm,
        result.best.rms_subsequent_nm,
        result.simulations,
        result.grid_simulations,
        result.grid_best.values
    );
    let estimate = |p: Parameter| result.estimates.iter().find(|e| e.parameter == p).unwrap();
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    let (mu_fit, ratio_fit, threshold_fit) = (
        estimate(Parameter::StaticCoefficient).value,
        estimate(Parameter::DynamicRatio).value,
        estimate(Parameter::ThresholdSpeed).value,
    );
    println!(
        "{drive}: true mu {mu}, ratio {ratio}, threshold {threshold}; fitted {mu_fit:.5}, \
         {ratio_fit:.5}, {threshold_fit:.5} ({:+.3} %, {:+.3} %, {:+.3} %)",
        100.0 * (mu_fit / mu - 1.0),
        100.0 * (ratio_fit / ratio - 1.0),
        100.0 * (threshold_fit / threshold - 1.0)
    );
    // Every parameter is pinned by this record: off its bounds, with a standard
    // error far below the estimate. So all three are asserted, ω_c too.
    for e in &result.estimates {
        assert!(!e.at_bound, "{} at a bound: {}", e.parameter, e.value);
        let se = e.local_standard_error.expect("a local standard error");
        assert!(
            se < 0.05 * e.value.abs(),
            "{} not pinned: s.e. {se}",
            e.parameter
        );
    }
    assert!(e_pinned(&result), "a parameter is reported as not pinned");
    assert!(rel(mu_fit, mu) < limits.mu, "mu {mu_fit} vs {mu}");
    assert!(
        rel(ratio_fit, ratio) < limits.ratio,
        "ratio {ratio_fit} vs {ratio}"
    );
    assert!(
        rel(threshold_fit, threshold) < limits.threshold,
        "threshold {threshold_fit} vs {threshold}"
    );
}

fn e_pinned(result: &stickslip_fit::FitResult) -> bool {
    result.estimates.iter().all(|e| e.pinned)
}
