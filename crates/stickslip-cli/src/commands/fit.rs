//! `stickslip fit CASE --data RECORD.csv --out DIR`: estimate the static friction
//! coefficient, the dynamic ratio and the threshold speed (and optionally the
//! locked-in torque) from a recorded start-up (paper section 5.2).

use super::{BadOption, CaseArgs, check_starts, counted};
use crate::plots::{self, ErrorMapsPlot, FitPlot};
use crate::progress::Progress;
use anyhow::Context;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;
use stickslip_case::output::OutputDir;
use stickslip_case::record::{self, ExplicitUnits, RecordFormat, SpeedUnit, TorqueUnit};
use stickslip_case::{CaseError, Location};
use stickslip_fit::report::{self, Report, Warning};
use stickslip_fit::search::planned_fit_simulations;
use stickslip_fit::{
    Bounded, DriveMode, Evaluation, MapAxes, Parameter, Problem, ProblemSettings, SearchSettings,
    Windows, default_parameters, error_map, fit, refits,
};
use stickslip_study::thread_pool;

/// Fit the friction of a case to a recorded rotational start-up, bit off bottom.
///
/// The record is a CSV (or a LAS 2.0 file indexed by time) of time, top-drive speed
/// and top-drive torque as the rig logs it (optionally bit speed), under stickslip's
/// SI names or the rig mnemonics (TIME, RPMA/SRPM, TQA/STOR), in the units its header
/// or units row names (`TQA (kN.m)`); see docs/sweep-and-fit.md. By default the recorded
/// torque drives the model, held on the recorded speed by a slow feedback (--drive; no
/// controller gains needed), and the static
/// coefficient, the dynamic ratio and the threshold speed are found by minimising
/// the RMS error between recorded and simulated torque over the first cycle and a
/// half and over the two cycles after it (paper section 5.2): first guesses from the
/// record's break-off peak, a grid whose points match that peak and Nelder-Mead from
/// its best points on a coarse model (200 cells), then a polish and refinement on the
/// case's cells with a profile of the error along the threshold speed, whose quadratic
/// fit of the error gives standard errors and says which parameters the record does
/// not pin. When the coarse searches disagree on μ, the windows end where the model
/// stops predicting the record (a 0.2 % change of μ moves the simulated
/// torque by 5 % of its peak; a warning says so) and a profile along μ follows. The
/// torque logged at rest before the
/// start-up is taken as the sensor's zero. With --grid the
/// error is mapped over (μ, f_rat) for each threshold instead, as the paper's Figs.
/// 13-14. The case's numerics (scheme, cells) are used as given. Writes DIR/fit.json
/// (estimates, local standard errors, spread over starts, error, simulations, wall
/// time), DIR/fit.png
/// (recorded against fitted torque and speed), and with --grid DIR/error-map.csv and
/// DIR/error-maps.png. DIR appears complete or not at all. The record must start with
/// the top drive at rest and hold the break-off and about a cycle (at least 5 s).
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip fit examples/well-b-reference.toml --data examples/well-b-startup-record.csv --out out/fit\n  \
    stickslip fit case.toml --data rig.csv --out out/fit --torque-unit ft-lbf --time-column Time --window 120:170\n  \
    stickslip fit case.toml --data rig.las --out out/fit --window 3600:3650\n  \
    stickslip fit case.toml --data rig.csv --out out/maps --grid --grid-thresholds 0.5,1,1.5,2")]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,

    /// The recorded start-up (CSV with a header line).
    #[arg(long, value_name = "RECORD.csv")]
    pub data: PathBuf,

    #[command(flatten)]
    pub output: super::OutputArgs,

    /// The record's time column, seconds or date-times (default: `time_s`, or a
    /// column named TIME, ETIM, DATETIME or TIMESTAMP, any case, with DATE beside a
    /// TIME of clock times).
    #[arg(long, value_name = "NAME")]
    pub time_column: Option<String>,
    /// The record's top-drive speed column (default: `top_drive_speed_rpm`, RPMA or
    /// SRPM).
    #[arg(long, value_name = "NAME")]
    pub speed_column: Option<String>,
    /// The record's top-drive torque column (default: `torque_nm`, TQA or STOR).
    #[arg(long, value_name = "NAME")]
    pub torque_column: Option<String>,
    /// The record's bit speed column (read if present; an error if named and missing).
    #[arg(long, value_name = "NAME")]
    pub bit_speed_column: Option<String>,
    /// Unit of the speed columns, rpm or rad/s; wins over a unit in the record's
    /// header or units row (default: the record's unit, else rpm).
    #[arg(long, value_name = "UNIT", value_parser = clap::value_parser!(SpeedUnitArg))]
    pub speed_unit: Option<SpeedUnitArg>,
    /// Unit of the torque column, N.m, daN.m, kN.m, ft-lbf or kft-lbf; wins over a unit in the
    /// record's header or units row (default: the record's unit, else N.m).
    #[arg(long, value_name = "UNIT", value_parser = clap::value_parser!(TorqueUnitArg))]
    pub torque_unit: Option<TorqueUnitArg>,
    /// Use only the rows with FROM ≤ time ≤ TO (s, record time).
    #[arg(long, value_name = "FROM:TO", value_parser = parse_range, allow_hyphen_values = true)]
    pub window: Option<(f64, f64)>,

    /// What drives the model: `tracked-speed` (the record's motor torque, held on its
    /// speed by a feedback of --tracking-bandwidth-rad-s: the speed's noise reaches the
    /// string only low-passed; no controller gains needed), `recorded-speed` (the
    /// record's top-drive speed, prescribed with its noise) or `controller` (the case's
    /// PI controller and setpoint).
    #[arg(long, value_name = "MODE", default_value = "tracked-speed", value_parser = parse_drive)]
    pub drive: DriveMode,

    /// Also fit the locked-in torque at the start (initial.locked_torque_fraction).
    #[arg(long)]
    pub fit_locked_torque: bool,

    /// Bounds of the static coefficient μ.
    #[arg(long, value_name = "LO:HI", value_parser = parse_range, allow_hyphen_values = true)]
    pub mu_bounds: Option<(f64, f64)>,
    /// Bounds of the dynamic ratio f_rat.
    #[arg(long, value_name = "LO:HI", value_parser = parse_range, allow_hyphen_values = true)]
    pub ratio_bounds: Option<(f64, f64)>,
    /// Bounds of the threshold speed (rad/s).
    #[arg(long, value_name = "LO:HI", value_parser = parse_range, allow_hyphen_values = true)]
    pub threshold_bounds: Option<(f64, f64)>,

    /// Limit-cycle period (s) for the error windows (default: from the record).
    #[arg(long, value_name = "S")]
    pub period_s: Option<f64>,
    /// Cycles in the subsequent window, or `all` for the rest of the record.
    #[arg(long, value_name = "N", default_value = "2", value_parser = parse_cycles)]
    pub subsequent_cycles: Cycles,
    /// Compare the subsequent window at the same time, without the best shift of up
    /// to half a period.
    #[arg(long)]
    pub no_align: bool,
    /// Width of each of the three passes of the centred moving average applied to both
    /// torques before comparing (s).
    #[arg(long, value_name = "S", default_value_t = 0.2)]
    pub smoothing_s: f64,
    /// Moving-average width applied to the recorded speed that drives the model (s);
    /// 0, the default, drives it with the speed as recorded (smoothing moves the
    /// slips and with them the optimum; the speed's noise only raises the error's
    /// floor).
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub speed_smoothing_s: f64,
    /// Bandwidth of the speed feedback of `--drive tracked-speed` (rad/s): below it
    /// the model's top drive follows the recorded speed, above it the recorded torque.
    #[arg(long, value_name = "RAD_S", default_value_t = ProblemSettings::default().tracking_bandwidth_rad_s, value_parser = super::positive_number, allow_hyphen_values = true)]
    pub tracking_bandwidth_rad_s: f64,
    /// Keep the torque logged at rest before the start-up instead of taking it as the
    /// torque sensor's zero.
    #[arg(long)]
    pub keep_torque_offset: bool,
    /// Cells of the coarse model the global search runs on (the refinement runs on
    /// the case's cells); default 200, or the case's cells when fewer.
    #[arg(long, value_name = "N")]
    pub coarse_cells: Option<usize>,
    /// Local searches on the coarse model from the best grid points (default 12, 8
    /// with `--drive recorded-speed` or `controller`).
    #[arg(long, value_name = "N")]
    pub starts: Option<usize>,
    /// Measure the estimates' uncertainty by N refits, each on the record with fresh
    /// white noise of its own level added (0: only the local standard errors, which
    /// understate it; 8 give a figure good to about a quarter).
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=64), conflicts_with = "grid")]
    pub refits: u16,

    /// Map the error over a (μ, f_rat) grid per threshold (paper Figs. 13-14) instead
    /// of searching for the optimum.
    #[arg(long)]
    pub grid: bool,
    /// μ values of the map.
    #[arg(long, value_name = "START:STOP:N", default_value = "0.2:0.8:13", value_parser = parse_axis)]
    pub grid_mu: Axis,
    /// f_rat values of the map.
    #[arg(long, value_name = "START:STOP:N", default_value = "0.2:0.8:13", value_parser = parse_axis)]
    pub grid_ratio: Axis,
    /// Threshold speeds of the maps (rad/s), comma separated.
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        default_value = "0.5,1,1.5,2"
    )]
    pub grid_thresholds: Vec<f64>,

    /// Simulations run at once (default: the available cores).
    #[arg(long, value_name = "N", value_parser = super::jobs_number)]
    pub jobs: Option<usize>,
}

/// `--speed-unit`, parsed by the record module.
#[derive(Debug, Clone, Copy)]
pub struct SpeedUnitArg(SpeedUnit);
impl std::str::FromStr for SpeedUnitArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        s.parse().map(SpeedUnitArg)
    }
}
/// `--torque-unit`, parsed by the record module.
#[derive(Debug, Clone, Copy)]
pub struct TorqueUnitArg(TorqueUnit);
impl std::str::FromStr for TorqueUnitArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        s.parse().map(TorqueUnitArg)
    }
}

/// `--subsequent-cycles`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycles(Option<f64>);

fn parse_cycles(arg: &str) -> Result<Cycles, String> {
    if arg.trim() == "all" {
        return Ok(Cycles(None));
    }
    match arg.trim().parse::<f64>() {
        Ok(n) if n > 0.0 && n.is_finite() => Ok(Cycles(Some(n))),
        _ => Err(format!(
            "`{arg}`: a number of cycles greater than 0, or `all`"
        )),
    }
}

fn parse_range(arg: &str) -> Result<(f64, f64), String> {
    let bad = || format!("`{arg}`: expected two numbers A:B with A < B, e.g. 0.2:0.8");
    let (a, b) = arg.split_once(':').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a.is_finite() && b.is_finite() && a < b {
        Ok((a, b))
    } else {
        Err(bad())
    }
}

/// A map axis, START:STOP:N.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis(Vec<f64>);

fn parse_axis(arg: &str) -> Result<Axis, String> {
    super::range_values(arg).map(Axis)
}

pub(crate) fn parse_drive(arg: &str) -> Result<DriveMode, String> {
    DriveMode::parse(arg).ok_or_else(|| format!("`{arg}`: use {}", DriveMode::names()))
}

/// `fit.json`.
#[derive(Debug, Serialize)]
struct FitJson<'a> {
    stickslip_version: &'static str,
    case_file: String,
    record_file: String,
    overrides: Vec<String>,
    /// `optimise` or `grid`.
    mode: &'static str,
    drive: DriveMode,
    drive_reason: &'static str,
    /// The speed feedback's bandwidth of the tracked-speed drive \[rad/s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    tracking_bandwidth_rad_s: Option<f64>,
    /// The estimates, by parameter name.
    estimates: BTreeMap<&'static str, f64>,
    /// Local standard errors by parameter name: from the curvature of the error at
    /// the estimates (Gauss-Newton), a local sensitivity that understates the actual
    /// error several times even on an exact record; not a confidence interval.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    local_standard_errors: BTreeMap<&'static str, f64>,
    /// With `--refits N`: the N refits on the record with fresh white noise of its own
    /// level added (`stickslip_fit::refits`), and by parameter name the root mean
    /// square of their departures from the estimates: the uncertainty the record's
    /// noise gives the estimates. A bias the record has without noise is not in it.
    #[serde(skip_serializing_if = "Option::is_none")]
    refits: Option<RefitsJson>,
    /// Standard deviation of each estimate over the local searches that ended within
    /// 10 % of the best error (`converged_starts` of them), by parameter name: a more
    /// honest spread than the local standard errors. Empty with fewer than two.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    start_spread: BTreeMap<&'static str, f64>,
    /// Converged local searches: within 10 % of the best error on the coarse model
    /// (or, under the tracked-speed drive, their result within 20 % of the best on the
    /// case's cells).
    #[serde(skip_serializing_if = "Option::is_none")]
    converged_starts: Option<usize>,
    /// Parameters whose estimate lies within 1 % of the range of a search bound
    /// (always written; empty when none is).
    at_bound: Vec<&'static str>,
    /// `--set` arguments that put the estimates into the case.
    set: Vec<String>,
    /// The error at the estimates.
    error: &'a Evaluation,
    windows: &'a Windows,
    /// Where the fit cut both windows because the model stops predicting the record
    /// there (record time, s); absent when they are the record's own.
    #[serde(skip_serializing_if = "Option::is_none")]
    compared_until_s: Option<f64>,
    /// Rows whose top-drive speed was taken for dropouts of the log and replaced by
    /// the median of the rows around them (`stickslip_fit::problem::speed_dropouts`);
    /// absent when there are none.
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    speed_dropouts: &'a [stickslip_fit::Dropout],
    /// The error the record's torque noise alone leaves after the smoothing, N m
    /// (search only).
    #[serde(skip_serializing_if = "Option::is_none")]
    noise_floor_nm: Option<f64>,
    /// The error exceeds 10 times that floor: the fit does not reproduce the record
    /// and no estimate is pinned (search only; not under the recorded-speed drive).
    #[serde(skip_serializing_if = "Option::is_none")]
    misfit: Option<bool>,
    bounds: &'a [Bounded],
    /// Parameters the record does not pin (`stickslip_fit::search::Unpinned`:
    /// standard error above 25 % of the estimate, spread over the converged starts
    /// above 10 % of it, or no upward curvature of the error along it); search only.
    #[serde(skip_serializing_if = "Option::is_none")]
    not_pinned: Option<Vec<&'static str>>,
    /// The first guesses from the record's physics (search only).
    #[serde(skip_serializing_if = "Option::is_none")]
    first_guess: Option<&'a stickslip_fit::search::FirstGuess>,
    /// Cells of the coarse model of the global search (search only).
    #[serde(skip_serializing_if = "Option::is_none")]
    coarse_cells: Option<usize>,
    /// The torque logged at rest before the start-up, taken as the sensor's zero and
    /// removed from the record \[N m\]; absent when none was removed.
    #[serde(skip_serializing_if = "Option::is_none")]
    torque_offset_nm: Option<f64>,
    /// Correlation of the estimates, rows and columns in the order of `bounds`.
    #[serde(skip_serializing_if = "Option::is_none")]
    correlation: Option<&'a Vec<Vec<f64>>>,
    simulations: usize,
    grid_simulations: usize,
    failed_simulations: usize,
    wall_time_s: f64,
    threads: usize,
    cells: usize,
    scheme: String,
}

/// `fit.json`'s `refits`.
#[derive(Debug, Serialize)]
struct RefitsJson {
    count: usize,
    uncertainty: BTreeMap<&'static str, f64>,
    /// The white noise added for each refit: torque N m, speed rad/s.
    torque_noise_nm: f64,
    speed_noise_rad_s: f64,
    /// The refits' estimates, a row each in the order of `bounds`.
    values: Vec<Vec<f64>>,
    simulations: usize,
    wall_time_s: f64,
}

/// The search's options, in the user's words, before any file is read (the search
/// checks its settings again in its own).
fn check_options(args: &Args) -> Result<(), BadOption> {
    let bad = |option: String, message: &str| {
        Err(BadOption {
            option,
            message: message.into(),
        })
    };
    check_starts(args.starts)?;
    if let Some(c) = args.coarse_cells.filter(|&c| c < 10) {
        return bad(
            format!("--coarse-cells {c}"),
            "the coarse model needs at least 10 cells",
        );
    }
    let axes = [
        ("--grid-mu", &args.grid_mu.0, Parameter::StaticCoefficient),
        ("--grid-ratio", &args.grid_ratio.0, Parameter::DynamicRatio),
        (
            "--grid-thresholds",
            &args.grid_thresholds,
            Parameter::ThresholdSpeed,
        ),
    ];
    for (option, values, parameter) in axes {
        for &x in values {
            if let Err(allowed) = parameter.admits(x) {
                return Err(BadOption {
                    option: format!("{option} value {x}"),
                    message: format!("the {parameter} {allowed}"),
                });
            }
        }
    }
    if let Some(p) = args.period_s.filter(|p| !(p.is_finite() && *p > 0.0)) {
        return bad(
            format!("--period-s {p}"),
            "must be a number of seconds greater than 0",
        );
    }
    Ok(())
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    check_options(args)?;
    // Checked below against the trials it runs.
    let loaded = args.case.load_unchecked()?;
    let default = RecordFormat::default();
    let format = RecordFormat {
        time_column: args.time_column.clone().unwrap_or(default.time_column),
        speed_column: args.speed_column.clone().unwrap_or(default.speed_column),
        torque_column: args.torque_column.clone().unwrap_or(default.torque_column),
        explicit_units: ExplicitUnits {
            speed: args.speed_unit.map(|u| u.0),
            torque: args.torque_unit.map(|u| u.0),
            ..ExplicitUnits::default()
        },
        bit_speed_column: args
            .bit_speed_column
            .clone()
            .unwrap_or_else(|| RecordFormat::default().bit_speed_column),
        bit_speed_required: args.bit_speed_column.is_some(),
        window_s: args.window,
        ..RecordFormat::default()
    };
    let rec = record::read(&args.data, &format)?;
    let settings = ProblemSettings {
        drive: args.drive,
        smoothing_s: args.smoothing_s,
        speed_smoothing_s: args.speed_smoothing_s,
        tracking_bandwidth_rad_s: args.tracking_bandwidth_rad_s,
        period_s: args.period_s,
        subsequent_cycles: args.subsequent_cycles.0,
        align_subsequent: !args.no_align,
        remove_offset: !args.keep_torque_offset,
    };
    let map_axes = MapAxes {
        static_coefficient: args.grid_mu.0.clone(),
        dynamic_ratio: args.grid_ratio.0.clone(),
        threshold_speed_rad_s: args.grid_thresholds.clone(),
    };
    let parameters = if args.grid {
        map_axes.parameters()?
    } else {
        let mut p = default_parameters(args.fit_locked_torque);
        for b in &mut p {
            let given = match b.parameter {
                Parameter::StaticCoefficient => args.mu_bounds,
                Parameter::DynamicRatio => args.ratio_bounds,
                Parameter::ThresholdSpeed => args.threshold_bounds,
                Parameter::LockedTorqueFraction => None,
            };
            if let Some((lo, hi)) = given {
                *b = b.with_bounds(lo, hi);
            }
        }
        p
    };
    let problem =
        Problem::new(&loaded.spec, &rec.trend, &parameters, &settings).with_context(|| {
            format!(
                "cannot fit to the record {}{}",
                args.data.display(),
                args.window
                    .map_or(String::new(), |(a, b)| format!(" with --window {a}:{b}"))
            )
        })?;
    let mut inputs = loaded.input_files();
    inputs.push(&args.data);
    let out = OutputDir::create(&args.output.out, "fit", &inputs)?;
    let (pool, threads) = thread_pool(args.jobs).context("starting the simulation threads")?;
    // What the fit will cost: each trial simulates the record up to the end of its
    // compared windows, recording every controller sample and no profiles; a search
    // takes at most the work of PLANNED_SIMULATIONS such trials, a map one per point.
    let trial = problem.trial_estimate()?;
    let search_settings = SearchSettings {
        coarse_cells: args.coarse_cells,
        ..SearchSettings::for_drive_with_starts(args.drive, args.starts)
    };
    let refit_count = usize::from(args.refits);
    let runs = if args.grid {
        map_axes.points()
    } else {
        planned_fit_simulations(&search_settings, parameters.len(), refit_count)
    };
    trial
        .check(runs, threads, &args.case.limits.limits())
        .map_err(|source| CaseError::Model {
            at: Box::new(Location::file(&loaded.path)),
            source,
        })?;
    let progress = Mutex::new(Progress::new(
        if args.grid { "mapping" } else { "fitting" },
        args.output.quiet,
    ));
    let report = |done: usize, planned: usize| {
        if let Ok(mut p) = progress.lock() {
            p.update(done as f64 / planned.max(1) as f64);
        }
    };
    let start = Instant::now();
    let (best, search, map) = if args.grid {
        let map = pool.install(|| error_map(&problem, &map_axes, &report))?;
        let best = map
            .best()
            .cloned()
            .context("every simulation of the map failed")?;
        (best, None, Some(map))
    } else {
        let result =
            pool.install(|| fit(&problem, &search_settings, &|p| report(p.done, p.planned)))?;
        (result.best.clone(), Some(result), None)
    };
    let wall = start.elapsed().as_secs_f64();
    if let Ok(p) = progress.lock() {
        p.finish();
    }
    let refitted = match (&search, refit_count) {
        (Some(result), n) if n > 0 => {
            let progress = Mutex::new(Progress::new("refitting", args.output.quiet));
            let start = Instant::now();
            let r = pool.install(|| {
                refits(&problem, result, &search_settings, n, &|p| {
                    if let Ok(mut bar) = progress.lock() {
                        bar.update(p.done as f64 / p.planned.max(1) as f64);
                    }
                })
            });
            if let Ok(p) = progress.lock() {
                p.finish();
            }
            // A refit that fails leaves the fit as it is, without refits.
            match r {
                Ok(r) => Some((r, start.elapsed().as_secs_f64())),
                Err(e) => {
                    eprintln!("warning: the refits failed, fit.json has none: {e}");
                    None
                }
            }
        }
        _ => None,
    };
    let fitted = problem
        .simulate(&best.values)
        .context("simulating the fitted case")?;
    // The windows as the search compared them: cut where the model stops predicting
    // the record, if it does before their end (the plot shows the whole record).
    let compared = search
        .as_ref()
        .map_or_else(|| problem.clone(), |r| r.compared_problem(&problem));

    let names: Vec<&'static str> = parameters.iter().map(|b| b.parameter.name()).collect();
    let report = Report::new(&problem, &best, search.as_ref(), map.as_ref());
    for w in &report.warnings {
        let option = match w {
            Warning::AtBound { parameter, .. } => match parameter {
                Parameter::StaticCoefficient => "; widen --mu-bounds",
                Parameter::DynamicRatio => "; widen --ratio-bounds",
                Parameter::ThresholdSpeed => "; widen --threshold-bounds",
                Parameter::LockedTorqueFraction => "",
            },
            Warning::SpeedDropouts { .. } => " (fit.json, speed_dropouts)",
            _ => "",
        };
        eprintln!("warning: {w}{option}");
    }
    let spec = &loaded.spec.simulation;
    let json = FitJson {
        stickslip_version: env!("CARGO_PKG_VERSION"),
        case_file: args.case.case.display().to_string(),
        record_file: args.data.display().to_string(),
        overrides: args.case.override_args(),
        mode: if args.grid { "grid" } else { "optimise" },
        drive: args.drive,
        drive_reason: args.drive.reason(),
        tracking_bandwidth_rad_s: settings.tracking_bandwidth(),
        estimates: report.estimates.clone(),
        local_standard_errors: report.local_standard_errors.clone(),
        refits: refitted.as_ref().map(|(r, wall_time_s)| RefitsJson {
            count: r.values.len(),
            uncertainty: names
                .iter()
                .copied()
                .zip(r.uncertainty.iter().copied())
                .collect(),
            torque_noise_nm: r.noise.0,
            speed_noise_rad_s: r.noise.1,
            values: r.values.clone(),
            simulations: r.simulations,
            wall_time_s: *wall_time_s,
        }),
        start_spread: report.start_spread.clone(),
        converged_starts: report.converged_starts,
        at_bound: report.at_bound.clone(),
        set: report.set.clone(),
        error: &best,
        windows: compared.windows(),
        compared_until_s: search.as_ref().and_then(|r| r.compared_until_s),
        speed_dropouts: problem.speed_dropouts(),
        noise_floor_nm: search.as_ref().map(|r| r.noise_floor_nm),
        misfit: search.as_ref().map(|r| r.misfit),
        bounds: problem.parameters(),
        not_pinned: search.as_ref().map(|r| {
            r.estimates
                .iter()
                .filter(|e| !e.pinned)
                .map(|e| e.parameter.name())
                .collect()
        }),
        first_guess: search.as_ref().map(|r| &r.first_guess),
        coarse_cells: search.as_ref().map(|r| r.coarse_cells),
        torque_offset_nm: problem.torque_offset_nm(),
        correlation: search.as_ref().and_then(|r| r.correlation.as_ref()),
        simulations: report.simulations,
        grid_simulations: report.grid_simulations,
        failed_simulations: report.failed_simulations,
        wall_time_s: wall,
        threads,
        cells: spec.cells,
        scheme: format!("{:?}", spec.scheme).to_lowercase(),
    };
    out.write("fit.json", |w| {
        serde_json::to_writer_pretty(&mut *w, &json)?;
        writeln!(w)
    })?;
    // The record as compared: up to the end of the error windows (a long record is
    // cut there, so the plot shows what was fitted).
    let recorded = problem.record();
    let marks = report::window_marks_s(&compared);
    let record_name = args.data.file_name().map_or_else(
        || args.data.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let estimates: Vec<String> = parameters
        .iter()
        .zip(&best.values)
        .map(|(b, &v)| b.parameter.titled(v))
        .collect();
    let title = format!("Fitted to {record_name}: {}", estimates.join(", "));
    // The torque as compared: the fitted run smoothed as the record is.
    let shown = report::compared_run(&problem, &fitted);
    let plot = FitPlot {
        title: &title,
        record: recorded,
        fitted: &shown,
        window_marks_s: &marks,
        drive: args.drive,
    };
    plots::write_fit(&plot, &out.path_of("fit.png"), &out.path_of("fit.svg"))
        .context("drawing fit.png")?;
    if let Some(map) = &map {
        out.write("error-map.csv", |w| {
            w.write_all(report::error_map_csv(map).as_bytes())
        })?;
        plots::write_error_maps(
            &ErrorMapsPlot { map },
            &out.path_of("error-maps.png"),
            &out.path_of("error-maps.svg"),
        )
        .context("drawing error-maps.png")?;
    }
    let dir = out.commit()?;
    if !args.output.quiet {
        println!(
            "{} in {wall:.1} s on {} ({} cells, {} drive); error {:.0} N m RMS \
             (initial {:.0}, subsequent {})",
            counted(json.simulations, "simulation", "simulations"),
            counted(threads, "thread", "threads"),
            spec.cells,
            args.drive,
            best.objective_nm,
            best.rms_initial_nm,
            best.rms_subsequent_nm
                .map_or("-".into(), |v| format!("{v:.0}"))
        );
        for (j, (n, v)) in names.iter().zip(&best.values).enumerate() {
            let refit = refitted.as_ref().map_or(String::new(), |(r, _)| {
                format!(
                    " ± {:.2e} (from {} refits with the record's noise added again)",
                    r.uncertainty[j],
                    r.values.len()
                )
            });
            let se = json
                .local_standard_errors
                .get(n)
                .map_or(String::new(), |s| match refitted {
                    Some(_) => format!(" (local standard error {s:.2e})"),
                    None => format!(
                        " (local standard error {s:.2e}, which understates its uncertainty: \
                         --refits 8 measures it)"
                    ),
                });
            let spread = json.start_spread.get(n).map_or(String::new(), |s| {
                format!(
                    ", spread {s:.2e} over {} converged starts",
                    json.converged_starts.unwrap_or(0)
                )
            });
            println!("  {n} = {v:.4}{refit}{se}{spread}");
        }
        if refitted.is_some() && json.misfit == Some(true) {
            println!(
                "  (the fit does not reproduce the record: the refits' scatter is the noise's \
                 alone, not the estimates' error)"
            );
        }
        if let Some(c) = json.converged_starts
            && c < 2
        {
            println!(
                "  ({c} local search converged, near the best error on the coarse model or on the case's cells: no spread over starts)"
            );
        }
        println!("rerun the case with: --set {}", report.set.join(" --set "));
        println!(
            "wrote {}/: fit.json, fit.png{}",
            dir.display(),
            if map.is_some() {
                ", error-map.csv, error-maps.png"
            } else {
                ""
            }
        );
    }
    Ok(())
}
