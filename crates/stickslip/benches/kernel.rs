//! Speed of the time loop on the authors' reference case (1000 cells, 60 s simulated).
//!
//! `cargo bench -p stickslip --bench kernel` prints, per scheme, the median wall time
//! of several runs and the cell-updates per second (cells × steps / time).

use std::time::Instant;
use stickslip::spec::SchemeSpec;
use stickslip::{Case, samples, simulate};

fn measure(label: &str, scheme: SchemeSpec, energy: bool) {
    let mut spec = samples::well_b_reference();
    spec.simulation.scheme = scheme;
    let case = Case::new(&spec).expect("reference case is valid");
    let mut times = Vec::new();
    let mut updates = 0.0;
    for _ in 0..7 {
        let start = Instant::now();
        if energy {
            let mut sim = stickslip::Simulator::new(&case.model, &case.numerics);
            let samples = (case.run.duration_s() / 0.01).round() as u64;
            let mut energy = stickslip::observe::EnergyWatch::new();
            sim.run(samples, &mut energy).expect("finite");
            assert!(energy.residual_j().is_some());
            updates = sim.grid().cells() as f64 * sim.state().steps as f64;
        } else {
            let out = simulate(&case).expect("reference case runs");
            updates = out.stats.cells as f64 * out.stats.steps as f64;
        }
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    println!(
        "{label:<34} {:>8.1} ms  {:>6.3}e9 cell-updates/s  ({:.0} cell-updates)",
        median * 1e3,
        updates / median / 1e9,
        updates
    );
}

fn main() {
    println!("reference case (well-b-reference), 60 s simulated, median of 7 runs, one core");
    measure("upwind, courant 0.99", SchemeSpec::Upwind, false);
    measure("characteristic", SchemeSpec::Characteristic, false);
    measure("upwind + energy ledger", SchemeSpec::Upwind, true);
}
