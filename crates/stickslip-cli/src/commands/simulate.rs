//! `stickslip simulate CASE --out DIR`: run a case, write the trend, the profiles,
//! the summary and the plots into DIR, all of them or none.

use super::CaseArgs;
use crate::plots::{self, ProfilesPlot, TrendPlot, WellPlot};
use crate::progress::Progress;
use crate::summary::Summary;
use anyhow::Context;
use std::io::Write;
use std::sync::mpsc::{Receiver, Sender};
use std::time::Instant;
use stickslip::friction::{FrictionProfile, LoadProfile, NormalForce};
use stickslip::grid::Grid;
use stickslip::output::{Profile, TrendRow};
use stickslip::resolved::Resolved;
use stickslip::resources::{Estimate, duration_text};
use stickslip::{Analysis, Metrics, Model, RunOutput, units};
use stickslip_case::CaseError;
use stickslip_case::output::{self, OutputDir};

/// Runs estimated longer than this \[s\] get a note before they start.
const LONG_RUN_S: f64 = 60.0;

/// Trend rows per batch sent to the writer thread.
const TREND_BATCH_ROWS: usize = 256;

/// Simulate a case: top-drive and bit speed, torques, depth profiles.
///
/// Writes into DIR: trend.csv (time series: top-drive speed, motor torque, surface
/// torque, bit speed), profiles.csv (torque and speed against measured depth at the
/// snapshot times), well.csv (the well path and the static loads along the string:
/// tension, normal force, dogleg severity), summary.json (the case as resolved and
/// the run's figures), and the plots trend.png / profiles.png / well.png (and .svg).
/// DIR appears complete or not at all. An existing DIR is replaced only when it
/// holds nothing but an earlier output of `stickslip simulate`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip simulate examples/well-a.toml --out out/well-a\n  \
    stickslip simulate examples/well-a.toml --out out/mu04 --set friction.static_coefficient=0.4\n  \
    stickslip simulate case.toml --out out/batch --no-plots --quiet")]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,

    #[command(flatten)]
    pub output: super::OutputArgs,

    /// Skip the plots (for batch runs): only trend.csv, profiles.csv, well.csv,
    /// summary.json.
    #[arg(long)]
    pub no_plots: bool,
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.case.load()?;
    let case = &loaded.case;
    let settings = case.run.with_default_snapshots();
    let out = OutputDir::create(&args.output.out, "simulate", &loaded.input_files())?;

    let estimate = Estimate::of(&case.model, &case.numerics, &settings);
    if !args.output.quiet && estimate.time_s > LONG_RUN_S {
        eprintln!(
            "note: this run is estimated at {} ({:.2e} cell-updates); progress is shown, \
             Ctrl-C stops it and leaves no output",
            duration_text(estimate.time_s),
            estimate.cell_updates
        );
    }
    // What does not depend on the run (the case as resolved, the analysis, the static
    // loads and well.csv) is prepared on a second thread while the time loop runs,
    // which then writes profiles.csv, each profile as the loop takes it: on a machine
    // with a free core this adds nothing to the wall time.
    let (prepared, run) = std::thread::scope(|scope| {
        let (profiles, taken) = std::sync::mpsc::channel::<Profile>();
        let prepared = scope.spawn(|| Prepared::of(case, &settings, &out, taken));
        let run = run_loop(args, case, &settings, &out, profiles);
        let prepared = prepared
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (prepared, run)
    });
    // A run that fails says first what in the case is unusual (it is most often why).
    let (result, wall, metrics) = run.inspect_err(|_| {
        for w in stickslip::analysis::unusual(&case.model) {
            eprintln!("warning: {w}");
        }
    })?;
    let Prepared {
        resolved,
        analysis,
        depths,
        loads,
        break_off_nm: break_off,
    } = prepared?;

    let summary = Summary::new(
        &loaded,
        args.case.override_args(),
        resolved,
        analysis,
        &result,
        wall,
        metrics,
    );
    out.write("summary.json", |w| {
        serde_json::to_writer_pretty(&mut *w, &summary)?;
        writeln!(w)
    })?;
    if !args.no_plots {
        // A long run plots its thinned overview (the whole run), a short one all rows.
        let plotted = result.overview.as_ref().unwrap_or(&result.trend);
        let plotted_axial = result
            .axial
            .as_ref()
            .map(|(trend, overview)| overview.as_ref().unwrap_or(trend));
        let setpoint_rpm: Vec<f64> = plotted
            .time_s
            .iter()
            .map(|&t| units::rpm(case.model.top_drive().setpoint().at(t)))
            .collect();
        let trend_plot = TrendPlot {
            title: &case.title,
            trend: plotted,
            setpoint_rpm: &setpoint_rpm,
            break_off_torque_nm: summary.resolved.break_off_torque_nm,
            axial: plotted_axial,
            static_hook_load_n: case.model.friction_profile().hook_load_n(),
        };
        plots::write_trend(
            &trend_plot,
            &out.path_of("trend.png"),
            &out.path_of("trend.svg"),
        )
        .context("drawing trend.png")?;
        let mut bo = vec![summary.resolved.break_off_torque_nm];
        bo.extend_from_slice(&break_off);
        bo.push(0.0);
        let profiles_plot = ProfilesPlot {
            title: &case.title,
            profiles: &result.profiles,
            break_off_md_m: &depths,
            break_off_nm: &bo,
            hanging_tension_n: &loads.tension_n,
        };
        plots::write_profiles(
            &profiles_plot,
            &out.path_of("profiles.png"),
            &out.path_of("profiles.svg"),
        )
        .context("drawing profiles.png")?;
        let gravity = gravity_normal_force(&case.model, &depths);
        let well_plot = WellPlot {
            title: &case.title,
            loads: &loads,
            model: &case.model.friction().normal_force().to_string(),
            mud_density_kg_m3: case.model.well().mud_density_kg_m3(),
            gravity_normal_force_n_per_m: gravity.as_deref(),
        };
        plots::write_well(
            &well_plot,
            &out.path_of("well.png"),
            &out.path_of("well.svg"),
        )
        .context("drawing well.png")?;
    }
    let dir = out.commit()?;
    if !args.output.quiet {
        let r = &summary.run;
        println!(
            "{}: {:.1} s simulated in {:.2} s ({} cells, dt = {:.3e} s, {:.3e} cell-updates/s)",
            case.title, r.simulated_s, r.wall_time_s, r.cells, r.dt_s, r.cell_updates_per_second
        );
        // To the tenth printed, a backspin that rounds to nothing is 0.0, not −0.0.
        let tenth = |x: f64| (x * 10.0).round() / 10.0 + 0.0;
        println!(
            "break-off torque {:.2} kN m; motor torque up to {:.2} kN m; bit speed {:.1} to {:.1} rpm",
            units::kilo(summary.resolved.break_off_torque_nm),
            units::kilo(summary.trend.max_motor_torque_nm),
            tenth(summary.trend.bit_speed_rpm[0]),
            tenth(summary.trend.bit_speed_rpm[1]),
        );
        print!("{}", limit_cycle_report(&summary));
        let files = if args.no_plots {
            "trend.csv, profiles.csv, well.csv, summary.json"
        } else {
            "trend.csv, profiles.csv, well.csv, summary.json; trend, profiles and well plots (PNG and SVG)"
        };
        println!("wrote {}/: {files}", dir.display());
    }
    Ok(())
}

/// What the output needs of the case alone, not of the run.
struct Prepared {
    resolved: Resolved,
    analysis: Analysis,
    /// The top, the cell centres and the bit \[m\].
    depths: Vec<f64>,
    /// The static loads at `depths`.
    loads: LoadProfile,
    /// The break-off torque at the cell centres \[N m\].
    break_off_nm: Vec<f64>,
}

impl Prepared {
    /// Resolve the case, analyse it and write well.csv; then write profiles.csv,
    /// each profile as it arrives from `taken` (until the loop drops its end).
    fn of(
        case: &stickslip::Case,
        settings: &stickslip::RunSettings,
        out: &OutputDir,
        taken: Receiver<Profile>,
    ) -> Result<Self, CaseError> {
        let resolved = Resolved::of(case, settings.profile_times_s());
        let analysis = Analysis::new(&case.model);
        // The grid of the run (with [hoist] the coupled one): its cell centres are the
        // profiles' depths.
        let grid = Grid::new(
            &case.model,
            &stickslip::coupled::run_numerics(&case.model, &case.numerics),
        );
        let md = grid.cell_md_m();
        let break_off_nm = stickslip::analysis::break_off_torques_nm(&case.model, md);
        let mut depths = Vec::with_capacity(md.len() + 2);
        depths.push(0.0);
        depths.extend_from_slice(md);
        depths.push(case.model.string().length_m());
        let loads = case.model.friction_profile().sample(&depths);
        out.write("well.csv", |w| output::write_well_csv(w, &loads))?;
        out.write("profiles.csv", |w| {
            output::write_profiles_header(&mut *w, case.model.axial().is_some())?;
            for profile in taken {
                output::write_profile(&mut *w, &profile, &break_off_nm)?;
            }
            Ok(())
        })?;
        Ok(Self {
            resolved,
            analysis,
            depths,
            loads,
            break_off_nm,
        })
    }
}

/// The one time loop with the trend streamed to trend.csv, each profile sent to
/// `profiles` as it is taken, and the progress bar; returns the run, the loop's wall
/// time and the metrics of its trend (computed while the writer finishes).
fn run_loop(
    args: &Args,
    case: &stickslip::Case,
    settings: &stickslip::RunSettings,
    out: &OutputDir,
    profiles: Sender<Profile>,
) -> anyhow::Result<(RunOutput, std::time::Duration, Option<Metrics>)> {
    // The trend is written as it is sampled, so that a long run does not hold it.
    let trend_path = out.path_of("trend.csv");
    let mut trend_csv = std::fs::File::create(&trend_path)
        .map(std::io::BufWriter::new)
        .map_err(|source| CaseError::Output {
            path: args.output.out.join("trend.csv"),
            action: "write trend.csv".into(),
            source,
        })?;
    let decimals = output::time_decimals(settings.output_period_s());
    let header = output::trend_header(case.model.axial().is_some());
    let mut progress = Progress::new("simulating", args.output.quiet);
    // The one time loop: the trend (its rows written as they are sampled) and the
    // snapshots, with the progress bar as a further observer. The rows go in batches
    // to a writer thread, which formats them while the loop runs on (formatting took
    // some 10 ms of a 65 ms loop at 8334 rows of eleven columns).
    let (result, wall, written, metrics) = std::thread::scope(|scope| {
        let (batches, received) = std::sync::mpsc::sync_channel::<Vec<TrendRow>>(4);
        let writer = scope.spawn(move || -> std::io::Result<()> {
            writeln!(trend_csv, "{header}")?;
            for batch in received {
                for row in &batch {
                    output::write_trend_row(&mut trend_csv, row, decimals)?;
                }
            }
            trend_csv.flush()
        });
        let mut batch = Vec::with_capacity(TREND_BATCH_ROWS);
        let mut open = true;
        let start = Instant::now();
        let result = stickslip::output::run_observed(
            &case.model,
            &case.numerics,
            settings,
            stickslip::output::MAX_TREND_ROWS,
            |row| {
                batch.push(*row);
                if batch.len() == TREND_BATCH_ROWS && open {
                    let full = std::mem::replace(&mut batch, Vec::with_capacity(TREND_BATCH_ROWS));
                    // A writer that failed has stopped receiving; its error is reported below.
                    open = batches.send(full).is_ok();
                }
            },
            // Preparation that failed has stopped receiving; its error is reported after.
            |profile| {
                let _ = profiles.send(profile.clone());
            },
            &mut stickslip::observe::Progress::new(|f| progress.update(f)),
        );
        let wall = start.elapsed();
        drop(profiles);
        if open && !batch.is_empty() {
            let _ = batches.send(batch);
        }
        drop(batches);
        let metrics = result
            .as_ref()
            .ok()
            .and_then(|r| Metrics::new(&r.trend).ok());
        let written = writer
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (result, wall, written, metrics)
    });
    progress.finish();
    let result = result?;
    if let Some(source) = written.err() {
        return Err(CaseError::Output {
            path: args.output.out.join("trend.csv"),
            action: "write trend.csv".into(),
            source,
        }
        .into());
    }
    Ok((result, wall, metrics))
}

/// The observed limit cycle against the paper's predictions, a few lines.
fn limit_cycle_report(summary: &Summary) -> String {
    let a = &summary.analysis;
    let seconds = |v: Option<f64>| v.map_or_else(|| "-".into(), |v| format!("{v:.2} s"));
    let predicted = format!(
        "predicted {} (eq. 35), {}",
        seconds(a.predicted_period_s),
        a.regime
    );
    let Some(m) = &summary.metrics else {
        return format!("limit cycle: trend too short for metrics; {predicted}\n");
    };
    let mut s = format!(
        "limit cycle over {:.1}-{:.1} s: {}; period {} (torque cycles), {} (bit events); \
         {predicted}\n",
        m.window_start_s,
        m.window_end_s,
        if m.stick_slip {
            "stick-slip"
        } else {
            "no stick-slip"
        },
        seconds(m.period_autocorrelation_s),
        seconds(m.period_events_s),
    );
    if m.periods_disagree {
        s += "  note: the two periods disagree: in some cycles the bit stops for less than \
              0.3 s, which the bit events do not count; the torque cycles count every cycle\n";
    }
    s += &format!(
        "  motor torque {:.2} to {:.2} kN m, amplitude {:.2} kN m (predicted {:.2}, eq. 39); \
         peak bit speed {:.1} rpm; stuck {:.0} % of the time; severity {}\n",
        units::kilo(m.motor_torque_min_nm),
        units::kilo(m.motor_torque_max_nm),
        units::kilo(m.motor_torque_amplitude_nm),
        units::kilo(a.torque_amplitude_nm),
        units::rpm(m.bit_speed_max_rad_s),
        100.0 * m.stuck_fraction,
        m.severity.map_or_else(|| "-".into(), |v| format!("{v:.2}")),
    );
    for w in &a.warnings {
        s += &format!("  warning: {w}\n");
    }
    s
}

/// The normal force of paper eq. 6 at `md_m`, for comparison, when `model` uses
/// another normal-force model.
fn gravity_normal_force(model: &Model, md_m: &[f64]) -> Option<Vec<f64>> {
    if model.friction().normal_force() == NormalForce::Gravity {
        return None;
    }
    let friction = model.friction().with_normal_force(NormalForce::Gravity);
    let profile = FrictionProfile::new(model.string(), model.well(), &friction);
    Some(
        md_m.iter()
            .map(|&x| profile.normal_force_per_m(x))
            .collect(),
    )
}
