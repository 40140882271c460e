//! `stickslip analyze CASE [--json]`: the paper's predictions of the stick-slip limit
//! cycle from the string and the survey alone (MODEL.md §6, paper section 4).

use super::CaseArgs;
use stickslip::analysis::Analysis;
use stickslip::{RPM, Regime};

/// Predict the stick-slip limit cycle without simulating it.
///
/// From the exact friction profile (not the simulation grid): the break-off torque
/// and twist (paper eqs. 26-29), the torque minimum and amplitude over a cycle
/// (eqs. 30, 39), the build-up time at the setpoint (eqs. 33-34), the fundamental
/// period of the string clamped at the top and free at the bit (first peak of the
/// frequency response, Fig. 8), the predicted period t_bu + t_fp (eq. 35) and the
/// regime (eqs. 36-37). The paper notes that simulated and real periods come out
/// somewhat shorter than eq. 35; docs/validation.md measures by how much.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip analyze examples/well-a.toml\n  \
    stickslip analyze examples/well-b-reference.toml --set top_drive.setpoint_rpm=20\n  \
    stickslip analyze examples/well-a.toml --json")]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,

    /// Print one JSON object (SI units, the keys of summary.json's `analysis`).
    #[arg(long)]
    pub json: bool,
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.case.load()?;
    let analysis = Analysis::new(&loaded.case.model);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&analysis)?);
    } else {
        println!("{}: {}", loaded.path.display(), loaded.case.title);
        print!("{}", report(&analysis));
    }
    Ok(())
}

/// A number with `decimals`, or "-" when there is none.
fn or_dash(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.decimals$}"))
}

/// The readable table.
pub fn report(a: &Analysis) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let rows: [(&str, &str, String, &str, &str); 13] = [
        (
            "break-off torque",
            "τ̄_m",
            format!("{:.2}", a.break_off_torque_nm / 1e3),
            "kN m",
            "eq. 27",
        ),
        (
            "break-off twist, top vs bit",
            "φ̄",
            format!("{:.2}", a.break_off_twist_rad),
            "rad",
            "eq. 29",
        ),
        (
            "",
            "",
            format!("{:.3}", a.break_off_twist_turns),
            "turns",
            "",
        ),
        (
            "dynamic/static friction",
            "f_rat",
            format!("{:.3}", a.dynamic_ratio),
            "",
            "",
        ),
        (
            "torque minimum",
            "τ_min",
            format!("{:.2}", a.min_torque_nm / 1e3),
            "kN m",
            "eq. 30",
        ),
        (
            "torque amplitude, max - min",
            "Δτ_m",
            format!("{:.2}", a.torque_amplitude_nm / 1e3),
            "kN m",
            "eq. 39",
        ),
        (
            "twist to rebuild",
            "Δφ",
            format!("{:.2}", a.rebuild_twist_rad),
            "rad",
            "eq. 33",
        ),
        (
            "setpoint",
            "ω_SP",
            format!("{:.1}", a.setpoint_rad_s / RPM),
            "rpm",
            "",
        ),
        (
            "build-up time",
            "t_bu",
            or_dash(a.buildup_time_s, 2),
            "s",
            "eq. 34",
        ),
        (
            "fundamental frequency",
            "f_1",
            or_dash(a.fundamental_frequency_hz, 4),
            "Hz",
            "Fig. 8",
        ),
        (
            "fundamental period",
            "t_fp",
            or_dash(a.fundamental_period_s, 2),
            "s",
            "",
        ),
        (
            "predicted period",
            "t_p",
            or_dash(a.predicted_period_s, 2),
            "s",
            "eq. 35",
        ),
        ("regime", "", a.regime.to_string(), "", "eqs. 36-37"),
    ];
    for (name, symbol, value, unit, eq) in rows {
        // Pad by what the terminal shows: a combining macron (τ̄, φ̄) takes no column.
        let shown = symbol
            .chars()
            .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
            .count();
        let pad = " ".repeat(6usize.saturating_sub(shown));
        let line = format!("  {name:<28} {symbol}{pad} {value:>17} {unit:<6} {eq}");
        let _ = writeln!(s, "{}", line.trim_end());
    }
    let why = match (a.regime, a.buildup_time_s, a.fundamental_period_s) {
        (Regime::InertiaDominated, Some(b), Some(f)) => {
            format!("t_bu {b:.3} s < t_fp {f:.3} s: free-oscillation-like torque")
        }
        (Regime::StickDominated, Some(b), Some(f)) => {
            format!("t_bu {b:.3} s > t_fp {f:.3} s: sawtooth torque, long stick phases")
        }
        _ => String::new(),
    };
    if !why.is_empty() {
        let _ = writeln!(s, "  ({why})");
    }
    for w in &a.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    s
}
