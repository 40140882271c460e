//! Accuracy and cost of the two schemes on stick-slip runs, against a fine
//! characteristic solution: `cargo run --release -p stickslip --example scheme_study`.
//! The table it prints is the one in docs/numerics.md.

use std::time::Instant;
use stickslip::spec::{CaseSpec, SchemeSpec};
use stickslip::{Case, Metrics, Trend, samples, simulate};

fn run(spec: &CaseSpec, scheme: SchemeSpec, cells: usize) -> (Trend, f64, usize) {
    let mut spec = spec.clone();
    spec.simulation.scheme = scheme;
    spec.simulation.cells = cells;
    let case = Case::new(&spec).expect("valid case");
    let start = Instant::now();
    let out = simulate(&case).expect("run");
    (out.trend, start.elapsed().as_secs_f64(), out.stats.cells)
}

/// RMS difference of motor torque up to `until_s`, relative to the fine run's peak.
fn rms_rel(a: &Trend, fine: &Trend, until_s: f64) -> f64 {
    let peak = fine
        .motor_torque_nm
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let n = a.time_s.iter().filter(|t| **t <= until_s).count();
    let se: f64 = a.motor_torque_nm[..n]
        .iter()
        .zip(&fine.motor_torque_nm)
        .map(|(x, y)| (x - y).powi(2))
        .sum();
    (se / n as f64).sqrt() / peak
}

/// Limit cycle over the last half of the run, as `stickslip::metrics` observes it:
/// period (NaN without stick-slip) and motor torque max / min.
fn cycle(a: &Trend) -> (f64, f64, f64) {
    let m = Metrics::new(a).expect("a long enough trend");
    (
        m.period_s.unwrap_or(f64::NAN),
        m.motor_torque_max_nm,
        m.motor_torque_min_nm,
    )
}

fn main() {
    for (name, spec) in [
        (
            "Well B reference (40 rpm, f_rat 0.65)",
            samples::well_b_reference(),
        ),
        ("Well A (60 rpm, f_rat 0.7)", samples::well_a()),
    ] {
        let mut spec = spec;
        spec.simulation.duration_s = 120.0;
        let (fine, t_fine, n_fine) = run(&spec, SchemeSpec::Characteristic, 16000);
        let (fine_up, _, _) = run(&spec, SchemeSpec::Upwind, 16000);
        let (pu, maxu, minu) = cycle(&fine_up);
        println!(
            "\n{name}: upwind at 16000 cells: period {pu:.3} s, torque {minu:.0} to {maxu:.0} N m, RMS 0-15 s vs characteristic {:.3} %",
            100.0 * rms_rel(&fine_up, &fine, 15.0)
        );
        let (p0, max0, min0) = cycle(&fine);
        println!(
            "\n{name}: against characteristic at {n_fine} cells ({t_fine:.1} s): period {p0:.3} s, torque {min0:.0} to {max0:.0} N m"
        );
        println!(
            "| scheme | cells | RMS error 0-15 s (% of peak) | period error (%) | max torque error (%) | min torque error (%) | wall time (s) |"
        );
        println!("|---|---:|---:|---:|---:|---:|---:|");
        for cells in [250, 500, 1000, 2000, 4000] {
            for scheme in [SchemeSpec::Upwind, SchemeSpec::Characteristic] {
                let (tr, t, n) = run(&spec, scheme, cells);
                let (p, max, min) = cycle(&tr);
                println!(
                    "| {scheme:?} | {n} | {:.3} | {:+.2} | {:+.2} | {:+.2} | {t:.3} |",
                    100.0 * rms_rel(&tr, &fine, 15.0),
                    100.0 * (p / p0 - 1.0),
                    100.0 * (max / max0 - 1.0),
                    100.0 * (min - min0) / max0,
                );
            }
        }
    }
}
