//! Write a synthetic start-up record (CSV on stdout) of the authors' Well B case
//! (`examples/well-b-reference.toml`) with chosen friction, as a rig would log it:
//! time, top-drive speed, top-drive torque and bit speed, with white noise.
//!
//! `cargo run --release -p stickslip-fit --example synthetic_record -- MU RATIO
//! THRESHOLD DURATION_S > record.csv`; `examples/well-b-startup-record.csv` is
//! `-- 0.35 0.6 1.2 45`.

use stickslip::{RPM, samples};
use stickslip_fit::synthetic::noisy_record;

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| {
            a.parse()
                .expect("arguments are numbers: MU RATIO THRESHOLD DURATION_S")
        })
        .collect();
    let [mu, ratio, threshold, duration] = args[..] else {
        eprintln!("usage: synthetic_record MU RATIO THRESHOLD DURATION_S");
        std::process::exit(2);
    };
    let mut spec = samples::well_b_reference();
    spec.friction.static_coefficient = mu;
    spec.friction.dynamic_ratio = ratio;
    spec.friction.threshold_speed_rad_s = threshold;
    spec.simulation.duration_s = duration;
    let (torque_noise, speed_noise) = (120.0, 0.1 * RPM);
    let record = noisy_record(&spec, torque_noise, speed_noise, 1).expect("the case runs");
    // The bit speed of the same run (noise-free; downhole tools log it filtered).
    let bit = stickslip::simulate(&stickslip::Case::new(&spec).expect("valid case"))
        .expect("the case runs")
        .trend
        .bit_speed_rad_s;
    println!(
        "# synthetic start-up of {}: static_coefficient {mu}, dynamic_ratio {ratio}, \
         threshold_speed_rad_s {threshold}; noise {torque_noise} N m on torque, 0.1 rpm on speed",
        spec.title
    );
    println!("time_s,top_drive_speed_rpm,torque_nm,bit_speed_rpm");
    for (i, w_bit) in bit.iter().enumerate() {
        println!(
            "{:.2},{:.3},{:.1},{:.3}",
            record.time_s[i],
            record.top_drive_speed_rad_s[i] / RPM,
            record.motor_torque_nm[i],
            w_bit / RPM
        );
    }
}
