//! Make `examples/rig-log.csv`: a synthetic rig log of Well B (the authors'
//! reference case, `examples/well-b-reference.toml`) tripped in to a hole of 3005 m
//! with a rotational start-up off bottom at 1800, 2200, 2600 and 3000 m, the wall
//! friction rising with depth (μ 0.25 → 0.40, f_rat 0.70 → 0.55, ω_c 1.2 rad/s),
//! the string at rest at the connections between them, then 2 min of drilling on
//! bottom at 3005 m; 10 Hz, with 0.3 rpm of noise on the speed, 300 N m on the torque,
//! 1 cm on the depths and 2 kN on the hook load.
//!
//! ```sh
//! cargo run --release -p stickslip-study --example make-rig-log [OUT.csv [PERIOD_S [CELLS]]]
//! ```
//!
//! (`PERIOD_S`: the sample period, default 0.1; `CELLS`: the simulations' cells,
//! default the case's 1000.)
//!
//! Prints the truth of each start-up (time, depth, friction).

use std::path::Path;
use stickslip_study::scan::synthetic::{LogPlan, Piece, log_csv, make_log};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::env::args()
        .nth(1)
        .map_or_else(|| root.join("examples/rig-log.csv"), Into::into);
    let mut case = stickslip_case::load(&root.join("examples/well-b-reference.toml"), &[])?;
    let period_s: f64 = std::env::args().nth(2).map_or(Ok(0.1), |a| a.parse())?;
    if let Some(cells) = std::env::args().nth(3) {
        case.spec.simulation.cells = cells.parse()?;
    }
    let depths = [1800.0, 2200.0, 2600.0, 3000.0];
    let mut pieces = vec![];
    for (k, &d) in depths.iter().enumerate() {
        let f = k as f64 / (depths.len() - 1) as f64;
        pieces.push(Piece::Rest {
            secs: 20.0,
            bit_depth_m: d,
            to_depth_m: d,
        });
        pieces.push(Piece::StartUp {
            bit_depth_m: d,
            static_coefficient: 0.25 + 0.15 * f,
            dynamic_ratio: 0.70 - 0.15 * f,
            threshold_speed_rad_s: 1.2,
            setpoint_rpm: 40.0,
            lead_s: 5.0,
            turning_s: 50.0,
            stop_s: 10.0,
        });
        // The connection, then the string tripped in to the next depth at rest.
        let next = depths.get(k + 1).copied().unwrap_or(3005.0);
        pieces.push(Piece::Rest {
            secs: 30.0,
            bit_depth_m: d,
            to_depth_m: d,
        });
        pieces.push(Piece::Rest {
            secs: 60.0,
            bit_depth_m: d,
            to_depth_m: next,
        });
    }
    pieces.push(Piece::Drilling {
        secs: 120.0,
        from_depth_m: 3005.0,
        rate_m_per_h: 30.0,
        setpoint_rpm: 60.0,
        weight_on_bit_n: 100e3,
    });
    pieces.push(Piece::Rest {
        secs: 20.0,
        bit_depth_m: 3006.0,
        to_depth_m: 3006.0,
    });
    let plan = LogPlan {
        base: case.spec.clone(),
        pieces,
        sample_period_s: period_s,
        hole_depth_m: 3005.0,
        hook_load_n: 1.05e6,
        speed_noise_rpm: 0.3,
        torque_noise_nm: 300.0,
        depth_noise_m: 0.01,
        hook_load_noise_n: 2e3,
        seed: 11,
    };
    let (log, truths) = make_log(&plan)?;
    let mut comment = vec![
        "Synthetic rig log of Well B (examples/well-b-reference.toml), made by".to_string(),
        "cargo run --release -p stickslip-study --example make-rig-log".to_string(),
        format!(
            "{:.0} Hz, {} cells; noise 0.3 rpm, 300 N m, 0.01 m, 2 kN. The truth of each start-up:",
            1.0 / period_s,
            case.spec.simulation.cells
        ),
    ];
    println!("setpoint_time_s,bit_depth_m,static_coefficient,dynamic_ratio,threshold_speed_rad_s");
    for t in &truths {
        let line = format!(
            "{:.1},{:.1},{:.4},{:.4},{:.2}",
            t.setpoint_time_s, t.bit_depth_m, t.friction[0], t.friction[1], t.friction[2]
        );
        println!("{line}");
        comment.push(format!(
            "start-up at {:.1} s, bit {:.0} m: mu {:.4}, f_rat {:.4}, omega_c {:.2} rad/s",
            t.setpoint_time_s, t.bit_depth_m, t.friction[0], t.friction[1], t.friction[2]
        ));
    }
    comment.push("Then drilling on bottom from 3005 m at 30 m/h, 60 rpm, 100 kN.".into());
    let text = log_csv(&log, &comment);
    std::fs::write(&out, &text)?;
    eprintln!(
        "wrote {} ({} rows, {:.0} s, {:.0} kB)",
        out.display(),
        log.len(),
        log.time_s.last().copied().unwrap_or(0.0),
        text.len() as f64 / 1e3
    );
    Ok(())
}
