//! Accuracy and cost of the two schemes on stick-slip runs, against a fine
//! characteristic solution: `cargo run --release -p stickslip --example scheme_study`.
//! The table it prints is the one in docs/numerics.md.

use std::time::Instant;
use stickslip::spec::{CaseSpec, SchemeSpec};
use stickslip::{Case, Trend, samples, simulate};

fn run(spec: &CaseSpec, scheme: SchemeSpec, cells: usize) -> (Trend, f64, usize) {
    let mut spec = spec.clone();
    spec.simulation.scheme = scheme;
    spec.simulation.cells = cells;
    let case = Case::new(&spec).expect("valid case");
    let start = Instant::now();
    let out = simulate(&case).expect("run");
    (out.trend, start.elapsed().as_secs_f64(), out.stats.cells)
}

/// RMS difference of motor torque over the whole run, relative to the fine run's peak.
fn rms_rel(a: &Trend, fine: &Trend) -> f64 {
    let peak = fine.motor_torque_nm.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let se: f64 = a
        .motor_torque_nm
        .iter()
        .zip(&fine.motor_torque_nm)
        .map(|(x, y)| (x - y).powi(2))
        .sum();
    (se / a.len() as f64).sqrt() / peak
}

fn main() {
    for (name, spec) in [
        ("Well B reference (40 rpm, f_rat 0.65)", samples::well_b_reference()),
        ("Well A (60 rpm, f_rat 0.7)", samples::well_a()),
    ] {
        let (fine, t_fine, n_fine) = run(&spec, SchemeSpec::Characteristic, 16000);
        println!("\n{name}: motor-torque RMS error vs characteristic at {n_fine} cells ({t_fine:.1} s)");
        println!("| scheme | cells | RMS error (% of peak) | wall time (s) |");
        println!("|---|---:|---:|---:|");
        for cells in [250, 500, 1000, 2000, 4000] {
            for scheme in [SchemeSpec::Upwind, SchemeSpec::Characteristic] {
                let (tr, t, n) = run(&spec, scheme, cells);
                println!(
                    "| {scheme:?} | {n} | {:.3} | {t:.3} |",
                    100.0 * rms_rel(&tr, &fine)
                );
            }
        }
    }
}
