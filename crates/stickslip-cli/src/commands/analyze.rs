//! `stickslip analyze CASE [--json]`: the paper's predictions of the stick-slip limit
//! cycle from the string and the survey alone (docs/model.md §6, paper section 4).

use super::CaseArgs;
use serde::Serialize;
use stickslip::analysis::Analysis;
use stickslip::friction::{LoadFigures, LoadProfile};
use stickslip::{Regime, units};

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

/// What `analyze --json` prints: the analysis, then the static loads (docs/model.md §3).
#[derive(Serialize)]
struct Json<'a> {
    #[serde(flatten)]
    analysis: &'a Analysis,
    /// Hook load, largest normal force and dogleg severity, rotating friction torque.
    loads: LoadFigures,
    /// Path, tension, normal force and dogleg severity at the depths of
    /// `break_off_profile`.
    load_profile: LoadProfile,
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.case.load()?;
    let model = &loaded.case.model;
    let analysis = Analysis::new(model);
    let profile = model.friction_profile();
    if args.json {
        let json = Json {
            analysis: &analysis,
            loads: profile.figures(),
            load_profile: profile.sample(&analysis.break_off_profile.md_m),
        };
        println!("{}", serde_json::to_string_pretty(&json)?);
    } else {
        println!("{}: {}", loaded.path.display(), loaded.case.title);
        print!("{}", report(&analysis));
        let at_breakpoints = profile.sample(&profile.breakpoints_m());
        print!("{}", loads_report(&profile.figures(), &at_breakpoints));
    }
    Ok(())
}

/// The static loads: figures, then a table at the depths of `rows` (the friction
/// profile's breakpoints: survey stations, section ends, friction-interval edges),
/// each row holding the values of the interval below its depth.
pub fn loads_report(f: &LoadFigures, rows: &LoadProfile) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nStatic loads, bit off bottom: {} normal force, mud {} kg/m^3 (docs/model.md §3)",
        f.normal_force, f.mud_density_kg_m3
    );
    let rows_of_figures = [
        (
            "hook load",
            "σ_e(0)",
            format!("{:.1}", units::kilo(f.hook_load_n)),
            "kN",
            format!("string in air {:.1} kN", units::kilo(f.weight_in_air_n)),
        ),
        (
            "rotating friction torque",
            "",
            format!("{:.2}", units::kilo(f.rotating_friction_torque_nm)),
            "kN m",
            "∫ f_rat F_c: steady rotation less viscous torque".into(),
        ),
        (
            "largest normal force",
            "F_N",
            format!("{:.1}", f.max_normal_force_n_per_m),
            "N/m",
            format!("at {:.0} m", f.max_normal_force_md_m),
        ),
        (
            "largest dogleg severity",
            "DLS",
            format!("{:.2}", f.max_dogleg_severity_deg_per_30m),
            "°/30m",
            format!("from {:.0} m", f.max_dogleg_severity_md_m),
        ),
    ];
    for (name, symbol, value, unit, note) in rows_of_figures {
        let _ = writeln!(s, "{}", table_row(name, symbol, &value, unit, &note));
    }
    let _ = writeln!(
        s,
        "\n  {:>8} {:>8} {:>7} {:>7} {:>9} {:>10} {:>9} {:>9}",
        "MD m", "TVD m", "inc deg", "azi deg", "DLS d/30m", "tension kN", "F_N N/m", "F_c Nm/m"
    );
    for j in 0..rows.len() {
        let _ = writeln!(
            s,
            "  {:>8.1} {:>8.1} {:>7.2} {:>7.2} {:>9.2} {:>10.1} {:>9.1} {:>9.2}",
            rows.md_m[j],
            rows.tvd_m[j],
            rows.inclination_deg[j],
            rows.azimuth_deg[j],
            rows.dogleg_severity_deg_per_30m[j],
            units::kilo(rows.tension_n[j]),
            rows.normal_force_n_per_m[j],
            rows.static_torque_nm_per_m[j],
        );
    }
    s
}

/// One row of the tables: name, symbol, value, unit and a note (an equation).
fn table_row(name: &str, symbol: &str, value: &str, unit: &str, note: &str) -> String {
    // Pad by what the terminal shows: a combining macron (τ̄, φ̄) takes no column.
    let shown = symbol
        .chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count();
    let pad = " ".repeat(6usize.saturating_sub(shown));
    let line = format!("  {name:<28} {symbol}{pad} {value:>17} {unit:<6} {note}");
    line.trim_end().to_string()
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
            format!("{:.2}", units::kilo(a.break_off_torque_nm)),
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
            format!("{:.2}", units::kilo(a.min_torque_nm)),
            "kN m",
            "eq. 30",
        ),
        (
            "torque amplitude, max - min",
            "Δτ_m",
            format!("{:.2}", units::kilo(a.torque_amplitude_nm)),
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
            format!("{:.1}", units::rpm(a.setpoint_rad_s)),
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
        let _ = writeln!(s, "{}", table_row(name, symbol, &value, unit, eq));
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
