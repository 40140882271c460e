//! Benchmark (not a timed test): a 3-parameter fit of a 45 s start-up record of the
//! authors' Well B case at its own numerics (1000 cells, upwind), on all cores.
//!
//! `cargo bench -p stickslip-fit` prints the wall time, the simulations run and the
//! fitted against the true parameters. The record is the controller-driven run with
//! the case's friction, torque noise of 120 N m and speed noise of 0.1 rpm (white,
//! 100 Hz); the fit starts from nothing but the default bounds.

use std::time::Instant;
use stickslip::{RPM, samples};
use stickslip_fit::synthetic::noisy_record;
use stickslip_fit::{Problem, ProblemSettings, SearchSettings, default_parameters, fit};

/// Seed of the record's noise.
const SEED: u64 = 0x5eed_1234_abcd_0001;

fn main() {
    let mut truth = samples::well_b_reference();
    truth.simulation.duration_s = 45.0;
    let record = noisy_record(&truth, 120.0, 0.1 * RPM, SEED).expect("the sample case runs");
    let problem = Problem::new(
        &truth,
        &record,
        &default_parameters(false),
        &ProblemSettings::default(),
    )
    .expect("the problem is valid");
    let start = Instant::now();
    let result = fit(&problem, &SearchSettings::default(), &|_| {}).expect("the fit runs");
    let wall = start.elapsed().as_secs_f64();
    println!(
        "fit of a 45 s record, {} cells, {} threads: {wall:.1} s wall, {} simulations \
         ({} on the coarse grid), {:.1} ms per simulation and thread",
        truth.simulation.cells,
        rayon::current_num_threads(),
        result.simulations,
        result.grid_simulations,
        1e3 * wall * rayon::current_num_threads() as f64 / result.simulations as f64
    );
    let truth_values = [
        truth.friction.static_coefficient,
        truth.friction.dynamic_ratio,
        truth.friction.threshold_speed_rad_s,
    ];
    for (e, t) in result.estimates.iter().zip(truth_values) {
        println!(
            "  {:<22} true {t:<6} fitted {:.4} ({:+.2} %), local standard error {:.2e}",
            e.parameter.name(),
            e.value,
            100.0 * (e.value - t) / t,
            e.local_standard_error.unwrap_or(f64::NAN)
        );
    }
    let at_truth = result
        .compared_problem(&problem)
        .evaluate(&truth_values)
        .expect("the true parameters run");
    println!(
        "  error {:.0} N m RMS (initial window {:.0}, subsequent {:.0}); at the true \
         parameters {:.0} N m",
        result.best.objective_nm,
        result.best.rms_initial_nm,
        result.best.rms_subsequent_nm.unwrap_or(f64::NAN),
        at_truth.objective_nm
    );
}
