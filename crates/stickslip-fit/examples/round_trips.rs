//! Round trips over four friction settings of Well B (inertia- and stick-dominated):
//! a controller-driven run with noise on torque and speed is fitted back from the
//! default bounds. `cargo run --release -p stickslip-fit --example round_trips
//! [STARTS] [CELLS]` prints the true and fitted parameters, the error at each and the
//! simulations used, under the default drive and search (STARTS: its 12 local searches
//! by default).

use std::time::Instant;
use stickslip::{RPM, samples};
use stickslip_fit::synthetic::noisy_record;
use stickslip_fit::{DriveMode, Problem, ProblemSettings, SearchSettings, default_parameters, fit};

fn main() {
    let mut args = std::env::args().skip(1);
    let starts: Option<usize> = args.next().and_then(|s| s.parse().ok());
    let cells: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(250);
    let settings = SearchSettings::for_drive_with_starts(DriveMode::default(), starts);
    println!(
        "{} local searches, {cells} cells, 60 s records, noise 120 N m and 0.1 rpm",
        settings.starts
    );
    for (mu, ratio, threshold) in [
        (0.3, 0.65, 1.5),
        (0.4, 0.5, 1.0),
        (0.25, 0.8, 0.8),
        (0.5, 0.6, 2.0),
    ] {
        let mut truth = samples::well_b_reference();
        truth.simulation.cells = cells;
        truth.friction.static_coefficient = mu;
        truth.friction.dynamic_ratio = ratio;
        truth.friction.threshold_speed_rad_s = threshold;
        let record =
            noisy_record(&truth, 120.0, 0.1 * RPM, 0x5eed_1234_abcd_0001).expect("the case runs");
        let problem = Problem::new(
            &truth,
            &record,
            &default_parameters(false),
            &ProblemSettings::default(),
        )
        .expect("valid problem");
        let start = Instant::now();
        let result = fit(&problem, &settings, &|_| {}).expect("the fit runs");
        let at_truth = problem
            .evaluate(&[mu, ratio, threshold])
            .expect("the true case runs");
        let fitted: Vec<String> = result
            .estimates
            .iter()
            .map(|e| format!("{:.3}", e.value))
            .collect();
        println!(
            "| {mu} | {ratio} | {threshold} | {} | {:.0} | {:.0} | {} | {:.1} |",
            fitted.join(" | "),
            at_truth.objective_nm,
            result.best.objective_nm,
            result.simulations,
            start.elapsed().as_secs_f64()
        );
    }
}
