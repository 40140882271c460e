//! `stickslip bode CASE --out DIR`: the linear frequency response of the string
//! (docs/model.md §7, paper Fig. 8).

use super::CaseArgs;
use crate::plots::{self, BodePlot};
use anyhow::Context;
use serde::Serialize;
use std::io::Write;
use stickslip::Response;
use stickslip::frequency::{Extremum, Sweep};
use stickslip_case::output::OutputDir;

/// Header of `bode.csv`.
pub const BODE_HEADER: &str = "frequency_hz,magnitude_db,phase_deg,bit_to_top_db,\
bit_to_top_phase_deg,closed_loop_db,closed_loop_phase_deg,reflection";

/// Frequency response of the string without Coulomb friction (paper Fig. 8).
///
/// The driving-point impedance Z_in = τ(0)/ω(0) at the top drive, as magnitude in dB
/// re 1 N m s/rad and phase in degrees: its peaks (resonances) are the modes of the
/// string clamped at the top and free at the bit, the first one giving the
/// fundamental period t_fp; its dips (anti-resonances) are the free-free modes. Also
/// the bit-to-top speed ratio ω(L)/ω(0) and the closed loop with the top drive and its
/// PI controller, ω(0)/ω_SP = C/(I_TD s + C + Z_in), C = k_p + k_i/s, and the
/// reflection coefficient |R| of a torsional wave arriving at the top drive under the
/// case's controller (`top_drive.controller`; docs/controllers.md): 1 reflects the
/// whole wave, 0 absorbs it.
///
/// Writes into DIR: bode.csv (one row per frequency; the refined peaks and dips are
/// among the rows), bode.json (resonances, anti-resonances and the least reflection)
/// and bode.png / .svg (magnitude and phase, laid out like Fig. 8, and the reflection
/// coefficient).
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip bode examples/well-a.toml --out out/bode-a\n  \
    stickslip bode examples/well-b-reference.toml --out out/bode-b --max-frequency-hz 5")]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,

    #[command(flatten)]
    pub output: super::OutputArgs,

    /// Highest frequency of the sweep, in Hz.
    #[arg(long, default_value_t = 2.0, value_name = "HZ", value_parser = super::positive_number, allow_hyphen_values = true)]
    pub max_frequency_hz: f64,

    /// Frequencies in the sweep, evenly spaced from 0 (default: a step of a tenth of
    /// a resonance's half-power width, so that every peak is resolved).
    #[arg(long, value_name = "N", value_parser = points)]
    pub points: Option<usize>,

    /// Skip the plot: only bode.csv and bode.json.
    #[arg(long)]
    pub no_plots: bool,
}

/// Most frequencies in a sweep: a million points (8 MB a column) resolve any peak
/// of a drill string below 100 Hz; more would only fill the disk.
const MAX_POINTS: usize = 1_000_000;

/// `--points`: from 3 to [`MAX_POINTS`].
fn points(arg: &str) -> Result<usize, String> {
    match arg.trim().parse::<usize>() {
        Ok(n) if (3..=MAX_POINTS).contains(&n) => Ok(n),
        _ => Err(format!(
            "`{arg}`: expected a whole number of frequencies from 3 to {MAX_POINTS}"
        )),
    }
}

/// What `bode.json` holds.
#[derive(Debug, Serialize)]
struct BodeSummary<'a> {
    title: &'a str,
    case_file: String,
    overrides: Vec<String>,
    /// Viscous damping rate k_t used [1/s].
    viscous_damping_per_s: f64,
    max_frequency_hz: f64,
    points: usize,
    /// The first resonance \[Hz\] and the fundamental period t_fp = 1/f₁ \[s\].
    fundamental_frequency_hz: Option<f64>,
    fundamental_period_s: Option<f64>,
    /// Peaks of |Z_in|: clamped-top, free-bit modes.
    resonances: &'a [Extremum],
    /// Dips of |Z_in|: free-free modes.
    anti_resonances: &'a [Extremum],
    /// The top-drive controller (`pi`, `soft-speed`, `z-torque`).
    controller: &'static str,
    /// Reflection coefficient |R| at the first resonance.
    reflection_at_fundamental: Option<f64>,
    /// The least reflection in (0, max_frequency_hz]: where and how much.
    least_reflection: LeastReflection,
}

/// Where the controller absorbs most.
#[derive(Debug, Serialize)]
struct LeastReflection {
    frequency_hz: f64,
    reflection: f64,
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.case.load()?;
    let case = &loaded.case;
    let response = Response::new(&case.model);
    let n = args.points.map_or_else(
        || response.default_points(args.max_frequency_hz),
        |n| n as f64,
    );
    if n > MAX_POINTS as f64 {
        return Err(super::BadOption {
            option: format!("--max-frequency-hz {}", args.max_frequency_hz),
            message: format!(
                "resolving every resonance up to there takes {n:.3e} frequencies, more than \
                 {MAX_POINTS}: give a lower --max-frequency-hz, or --points N"
            ),
        }
        .into());
    }
    let sweep = response.sweep(args.max_frequency_hz, args.points);
    let first = sweep.resonances.first().map(|e| e.frequency_hz);
    let (least_hz, least) = response.least_reflection(args.max_frequency_hz, 2000);
    let summary = BodeSummary {
        title: &case.title,
        case_file: loaded.path.display().to_string(),
        overrides: args.case.override_args(),
        viscous_damping_per_s: case.model.friction().viscous_damping_per_s(),
        max_frequency_hz: args.max_frequency_hz,
        points: sweep.points.len(),
        fundamental_frequency_hz: first,
        fundamental_period_s: first.map(|f| 1.0 / f),
        resonances: &sweep.resonances,
        anti_resonances: &sweep.anti_resonances,
        controller: case.model.top_drive().controller().name(),
        reflection_at_fundamental: first.map(|f| response.reflection(f)),
        least_reflection: LeastReflection {
            frequency_hz: least_hz,
            reflection: least,
        },
    };
    let out = OutputDir::create(&args.output.out, "bode", &loaded.input_files())?;
    out.write("bode.csv", |w| write_bode_csv(w, &sweep))?;
    out.write("bode.json", |w| {
        serde_json::to_writer_pretty(&mut *w, &summary)?;
        writeln!(w)
    })?;
    if !args.no_plots {
        let plot = BodePlot {
            title: &case.title,
            sweep: &sweep,
            max_frequency_hz: args.max_frequency_hz,
            controller: summary.controller,
            least_reflection: (least_hz, least),
        };
        plots::write_bode(&plot, &out.path_of("bode.png"), &out.path_of("bode.svg"))
            .context("drawing bode.png")?;
    }
    let dir = out.commit()?;
    if !args.output.quiet {
        println!(
            "{}: frequency response 0 to {} Hz, {} points, k_t = {} 1/s",
            case.title,
            args.max_frequency_hz,
            sweep.points.len(),
            summary.viscous_damping_per_s
        );
        for (name, list) in [
            ("resonances", &sweep.resonances),
            ("anti-resonances", &sweep.anti_resonances),
        ] {
            let figures: Vec<String> = list
                .iter()
                .map(|e| format!("{:.4} Hz ({:.1} dB)", e.frequency_hz, e.magnitude_db))
                .collect();
            println!("  {name}: {}", figures.join(", "));
        }
        if let Some(f) = first {
            println!("  fundamental period t_fp = 1/{f:.4} Hz = {:.3} s", 1.0 / f);
        }
        println!(
            "  reflection at the top drive ({}): |R| = {} at the first resonance, least {least:.3} \
             at {least_hz:.4} Hz",
            summary.controller,
            summary
                .reflection_at_fundamental
                .map_or("-".to_string(), |r| format!("{r:.3}"))
        );
        let files = if args.no_plots {
            "bode.csv, bode.json"
        } else {
            "bode.csv, bode.json, bode.png"
        };
        println!("wrote {}/: {files}", dir.display());
    }
    Ok(())
}

/// `bode.csv`: header [`BODE_HEADER`], one row per frequency.
fn write_bode_csv(mut w: impl Write, sweep: &Sweep) -> std::io::Result<()> {
    writeln!(w, "{BODE_HEADER}")?;
    for p in &sweep.points {
        writeln!(
            w,
            "{:.9},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            p.frequency_hz,
            p.impedance.db(),
            p.impedance.phase_deg(),
            p.bit_to_top.db(),
            p.bit_to_top.phase_deg(),
            p.closed_loop.db(),
            p.closed_loop.phase_deg(),
            p.reflection
        )?;
    }
    Ok(())
}
