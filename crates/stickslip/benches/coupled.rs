//! Speed of the coupled axial-torsional step on the authors' reference case (1000
//! cells, 60 s simulated), beside the torsional time loop on the same case.
//!
//! `cargo bench -p stickslip --bench coupled` prints the median wall time of several
//! runs and the cell-updates per second. A coupled cell-update counts both fields
//! (2 × cells × steps); the torsional line counts one field at its own (larger) step.
//! Two runs of the coupled step: the block still (the torsion alone, the disc with
//! v = 0), and pulling out at 0.5 m/s while rotating (every cell sliding on the disc).

use std::time::Instant;
use stickslip::coupled::{Axial, CoupledSimulator};
use stickslip::{Case, samples, simulate};

fn median(mut times: Vec<f64>) -> f64 {
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn coupled(label: &str, case: &Case, block_m_s: f64) {
    let samples = (case.run.duration_s() / 0.01).round() as u64;
    let mut times = Vec::new();
    let mut updates = 0.0;
    for _ in 0..7 {
        let start = Instant::now();
        let mut sim = CoupledSimulator::new(
            &case.model,
            &case.numerics,
            Axial::steel(&case.model, block_m_s),
        )
        .expect("reference case couples");
        for _ in 0..samples {
            sim.advance_sample().expect("finite");
        }
        times.push(start.elapsed().as_secs_f64());
        let t = sim.torsion();
        updates = 2.0 * t.grid().cells() as f64 * t.state().steps as f64;
    }
    let m = median(times);
    println!(
        "{label:<40} {:>8.1} ms  {:>6.3}e9 cell-updates/s  ({:.0} cell-updates, both fields)",
        m * 1e3,
        updates / m / 1e9,
        updates
    );
}

fn main() {
    let case = Case::new(&samples::well_b_reference()).expect("reference case is valid");
    println!("reference case (well-b-reference), 60 s simulated, median of 7 runs, one core");
    let mut times = Vec::new();
    let mut updates = 0.0;
    for _ in 0..7 {
        let start = Instant::now();
        let out = simulate(&case).expect("reference case runs");
        times.push(start.elapsed().as_secs_f64());
        updates = out.stats.cells as f64 * out.stats.steps as f64;
    }
    let m = median(times);
    println!(
        "{:<40} {:>8.1} ms  {:>6.3}e9 cell-updates/s  ({updates:.0} cell-updates)",
        "torsional, upwind 0.99 (trend observed)",
        m * 1e3,
        updates / m / 1e9
    );
    coupled("coupled, block still", &case, 0.0);
    coupled("coupled, pulling out 0.5 m/s, rotating", &case, -0.5);
}
