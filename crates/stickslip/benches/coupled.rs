//! Speed of the coupled axial-torsional step on the authors' reference case (1000
//! cells, 60 s simulated), beside the torsional time loop on the same case.
//!
//! `cargo bench -p stickslip --bench coupled` prints the median wall time of several
//! runs and the cell-updates per second. A coupled cell-update counts both fields
//! (2 × cells × steps); the torsional line counts one field at its own (larger) step.
//! Two runs of the coupled step: the block still (the torsion alone, the disc with
//! v = 0), and pulling out at 0.5 m/s while rotating (every cell sliding on the disc).
//! Then a run of the size of the public JSV19 code's default (2000 m vertical, no wall
//! friction, so the kernel without the disc), drilling under Detournay's law.

use std::time::Instant;
use stickslip::coupled::{Axial, CoupledSimulator, TopBoundary};
use stickslip::{Case, samples, simulate};

fn median(mut times: Vec<f64>) -> f64 {
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn coupled(label: &str, case: &Case, block_m_s: f64) {
    let axial = Axial::steel(&case.model, block_m_s);
    coupled_run(label, &case.model, case, &axial);
}

/// Median of 7 coupled runs of `model` (with the grid and duration of `case`).
fn coupled_run(label: &str, model: &stickslip::Model, case: &Case, axial: &Axial) {
    let samples = (case.run.duration_s() / 0.01).round() as u64;
    let mut times = Vec::new();
    let mut updates = 0.0;
    for _ in 0..7 {
        let start = Instant::now();
        let mut sim =
            CoupledSimulator::new(model, &case.numerics, axial.clone()).expect("the case couples");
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
    drilling();
}

/// The size of the public JSV19 code's default run: 2000 m of uniform pipe (its
/// r_o, r_i, E, G, ρ) in a vertical hole, 1000 cells, 25 s, the top turned at 30 rpm
/// and lowered at 30 m/h, the code's bit under Detournay's law with its contact arm
/// and its damping (2k = 2 1/s in both fields). Not its compatibility mode (initial
/// state, thresholds): the same work per step, for timing beside it under Octave.
fn drilling() {
    use stickslip::bit_rock::{BitRock, ContactArm};
    use stickslip::top_drive::Setpoint;
    let mut spec = samples::uniform(2000.0, 0.0, 0.0);
    spec.string[0].od_m = 0.127;
    spec.string[0].id_m = Some(0.108);
    spec.string[0].shear_modulus_pa = 77e9;
    spec.string[0].density_kg_m3 = 8000.0;
    spec.friction.viscous_damping_per_s = 2.0;
    spec.simulation.cells = 1000;
    spec.simulation.duration_s = 25.0;
    let case = Case::new(&spec).expect("valid");
    let model = case
        .model
        .with_prescribed_speed(Setpoint::Constant(std::f64::consts::PI))
        .expect("valid");
    let axial = Axial::new(
        &model,
        vec![200e9],
        2.0,
        TopBoundary::BlockSpeed(Setpoint::Constant(30.0 / 3600.0)),
    )
    .expect("valid")
    .with_bit_rock(BitRock::jsv19_default().with_arm(ContactArm::Jsv19));
    println!("JSV19 default run's size (2000 m vertical, 1000 cells, 25 s), no wall friction");
    coupled_run("coupled, drilling 30 rpm, 30 m/h", &model, &case, &axial);
}
