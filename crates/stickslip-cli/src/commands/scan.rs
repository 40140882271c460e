//! `stickslip scan CASE --data LOG --out DIR`: find every rotational start-up from rest
//! with the bit off bottom in a rig log of hours, and fit the wall friction of each at
//! its own bit depth, in parallel and resumably.
//!
//! Detection, the fits, the table of finished fits and its resume are
//! `stickslip_study::scan`'s; this module reads the log and writes the files.
//! The finished fits are appended, as they finish, to `fits.csv` in the folder
//! `.NAME.scan-fits` beside DIR (with its fingerprint), which survives an
//! interruption; DIR itself is written whole at the end (with a copy of that table,
//! so that a rerun into a finished DIR refits nothing), and the side folder removed.

use super::{BadOption, CaseArgs, OutputArgs, check_starts, counted};
use crate::plots::{self, FitPlot, FrictionTrendPlot, TrendPoint};
use crate::progress::Progress;
use anyhow::Context;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fs::{self, OpenOptions};
use std::io::{self, BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;
use stickslip::resources::Estimate;
use stickslip_case::folder::{MANIFEST, WorkFolder, write_atomic};
use stickslip_case::log::{self, LogFormat};
use stickslip_case::output::OutputDir;
use stickslip_case::record::{ExplicitUnits, SpeedUnit, TorqueUnit};
use stickslip_case::{CaseError, Location, csv};
use stickslip_fit::report;
use stickslip_fit::search::planned_fit_simulations;
use stickslip_fit::{DriveMode, ProblemSettings, SearchSettings};
use stickslip_study::scan::{
    Candidate, DetectSettings, FitRow, PARAMETERS, Scan, ScanError, ScanSettings, fits_header,
    table_error,
};
use stickslip_study::{Fingerprint, fingerprint_path, thread_pool};

/// Find the rotational start-ups in a rig log and fit the friction of each.
///
/// The log is a CSV of time, top-drive speed and torque, and where logged bit depth,
/// hole depth, block position and hook load (columns named by the options below).
/// A start-up is the top-drive speed rising from rest (at least --min-rest-s) to a
/// steady setpoint held for at least --min-hold-s; its record runs from --lead-s
/// before the rise to where the speed leaves the setpoint, at most --max-record-s.
/// A start-up with the bit within --on-bottom-tolerance-m of the hole depth, the bit
/// depth or block position moving more than --axial-tolerance-m, or the hook load
/// swinging more than --hook-load-tolerance-kn is rejected, with its reason. Each
/// accepted start-up is fitted as `stickslip fit` does (tracked-speed drive or
/// --drive, μ, f_rat, ω_c) with the case's bit depth replaced by the log's median bit depth over
/// the start-up. Writes DIR/startups.csv (every start-up found: status, times, depth,
/// estimates with their local standard errors, spread over starts and with --refits N
/// the refits' uncertainty, RMS error, reason), DIR/scan.json, DIR/startups/NNN.png (recorded against fitted torque and
/// speed) and DIR/friction-trend.png (μ and f_rat against bit depth). Finished fits
/// are kept as they finish: run the same command again after an interruption and
/// only the start-ups not yet fitted are fitted. DIR appears complete or not at all.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip scan examples/well-b-reference.toml --data examples/rig-log.csv --out out/scan\n  \
    stickslip scan case.toml --data rig.csv --out out/scan --depth-column DBTM --torque-unit kN.m\n  \
    stickslip scan case.toml --data rig.csv --out out/quick --set simulation.cells=250 --starts 4")]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,

    /// The rig log (CSV with a header line naming its columns).
    #[arg(long, value_name = "LOG.csv")]
    pub data: PathBuf,

    #[command(flatten)]
    pub output: OutputArgs,

    /// The log's time column, seconds or date-times (default: `time_s`, or a column
    /// named TIME, ETIM, DATETIME or TIMESTAMP, any case, with DATE beside a TIME of
    /// clock times).
    #[arg(long, value_name = "NAME")]
    pub time_column: Option<String>,
    /// The log's top-drive speed column (default: `top_drive_speed_rpm`, RPMA or SRPM).
    #[arg(long, value_name = "NAME")]
    pub speed_column: Option<String>,
    /// The log's top-drive torque column (default: `torque_nm`, TQA or STOR).
    #[arg(long, value_name = "NAME")]
    pub torque_column: Option<String>,
    /// Unit of the speed column, rpm or rad/s; wins over a unit in the log's header,
    /// units row or LAS curve (default: the log's unit, else rpm).
    #[arg(long, value_name = "UNIT", value_parser = parse_speed_unit)]
    pub speed_unit: Option<SpeedUnit>,
    /// Unit of the torque column, N.m, daN.m, kN.m, ft-lbf or kft-lbf; wins over a unit in
    /// the log (default: the log's unit, else N.m).
    #[arg(long, value_name = "UNIT", value_parser = parse_torque_unit)]
    pub torque_unit: Option<TorqueUnit>,
    /// The bit depth column (m, measured depth): each start-up is fitted at its median
    /// bit depth. Default `bit_depth_m`, read if present (without it every start-up is
    /// fitted at the case's bit depth); a column named here must exist.
    #[arg(long, value_name = "NAME")]
    pub depth_column: Option<String>,
    /// The hole depth column (m), read if present.
    #[arg(long, value_name = "NAME", default_value = "hole_depth_m")]
    pub hole_depth_column: String,
    /// The block position column (m), read if present.
    #[arg(long, value_name = "NAME", default_value = "block_position_m")]
    pub block_column: String,
    /// The hook load column (N), read if present.
    #[arg(long, value_name = "NAME", default_value = "hook_load_n")]
    pub hook_load_column: String,

    /// Largest (smoothed) top-drive speed taken as rest (rpm).
    #[arg(long, value_name = "RPM", default_value_t = 2.0)]
    pub rest_rpm: f64,
    /// Shortest rest before a rise for a start from rest (s).
    #[arg(long, value_name = "S", default_value_t = 2.0)]
    pub min_rest_s: f64,
    /// The record starts this long before the rise (s).
    #[arg(long, value_name = "S", default_value_t = 1.0)]
    pub lead_s: f64,
    /// Shortest time at the steady setpoint for a fit (s).
    #[arg(long, value_name = "S", default_value_t = 15.0)]
    pub min_hold_s: f64,
    /// Longest record of a start-up (s).
    #[arg(long, value_name = "S", default_value_t = 60.0)]
    pub max_record_s: f64,
    /// Closest the bit may come to the hole depth (m).
    #[arg(long, value_name = "M", default_value_t = 0.5)]
    pub on_bottom_tolerance_m: f64,
    /// Largest motion of the bit depth or block position during a start-up (m).
    #[arg(long, value_name = "M", default_value_t = 0.5)]
    pub axial_tolerance_m: f64,
    /// Largest swing of the hook load during a start-up (kN).
    #[arg(long, value_name = "KN", default_value_t = 50.0)]
    pub hook_load_tolerance_kn: f64,

    /// What drives each fit's model: `tracked-speed` (the log's torque, held on its
    /// speed by a feedback of --tracking-bandwidth-rad-s: the speed's noise reaches the
    /// string only low-passed) or `recorded-speed` (the log's top-drive speed,
    /// prescribed with its noise), as `stickslip fit --drive`.
    #[arg(long, value_name = "MODE", default_value = "tracked-speed", value_parser = parse_scan_drive)]
    pub drive: DriveMode,
    /// Bandwidth of the speed feedback of `--drive tracked-speed` (rad/s).
    #[arg(long, value_name = "RAD_S", default_value_t = ProblemSettings::default().tracking_bandwidth_rad_s, value_parser = super::positive_number, allow_hyphen_values = true)]
    pub tracking_bandwidth_rad_s: f64,
    /// Local searches of each fit, from the best coarse-grid points (default 12, 8
    /// with `--drive recorded-speed`).
    #[arg(long, value_name = "N")]
    pub starts: Option<usize>,
    /// Refit each start-up N times with the record's noise added again, and give the
    /// root mean square of the refits' departures as the estimates' uncertainty
    /// (startups.csv's `*_refit_uncertainty`, the error bars of friction-trend.png);
    /// 0: none, the error bars are the larger of the local standard error and the
    /// spread over the starts.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=64))]
    pub refits: u16,

    /// Simulations run at once (default: the available cores).
    #[arg(long, value_name = "N", value_parser = super::jobs_number)]
    pub jobs: Option<usize>,

    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
}

fn parse_speed_unit(arg: &str) -> Result<SpeedUnit, String> {
    arg.parse()
}

fn parse_torque_unit(arg: &str) -> Result<TorqueUnit, String> {
    arg.parse()
}

/// The header line of the log (its line number and column names), for a message
/// about a column it lacks; `None` if it cannot be read.
fn header_of(path: &Path) -> Option<(usize, Vec<String>)> {
    let file = fs::File::open(path).ok()?;
    for (i, line) in io::BufReader::new(file).lines().enumerate() {
        let line = line.ok()?;
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        return Some((
            i + 1,
            csv::split(&line).into_iter().map(csv::unquote).collect(),
        ));
    }
    None
}

/// `--drive` of a scan: as `fit`'s, but not `controller`, whose setpoint a log's
/// start-ups do not give.
fn parse_scan_drive(arg: &str) -> Result<DriveMode, String> {
    match super::fit::parse_drive(arg)? {
        DriveMode::Controller => Err(format!(
            "`{arg}`: a scan's start-ups have no setpoint in the case; use recorded-speed or tracked-speed"
        )),
        drive => Ok(drive),
    }
}

/// A detection setting refused by the library, in the words of its option.
fn setting_option(args: &Args, message: &str) -> BadOption {
    let (field, rest) = message.split_once(" = ").unwrap_or((message, ""));
    let why = rest.split_once(": ").map_or(rest, |(_, why)| why);
    let (option, value) = match field {
        "rest_rpm" => ("--rest-rpm", args.rest_rpm),
        "min_rest_s" => ("--min-rest-s", args.min_rest_s),
        "lead_s" => ("--lead-s", args.lead_s),
        "min_hold_s" => ("--min-hold-s", args.min_hold_s),
        "max_record_s" => ("--max-record-s", args.max_record_s),
        "on_bottom_m" => ("--on-bottom-tolerance-m", args.on_bottom_tolerance_m),
        "axial_m" => ("--axial-tolerance-m", args.axial_tolerance_m),
        "hook_load_n" => ("--hook-load-tolerance-kn", args.hook_load_tolerance_kn),
        _ => {
            return BadOption {
                option: "scan".into(),
                message: message.into(),
            };
        }
    };
    BadOption {
        option: format!("{option} {value}"),
        message: why.replace(
            "a fit needs at least 5 s",
            "a fit needs at least 5 s of record",
        ),
    }
}

/// `scan.json`.
#[derive(Debug, Serialize)]
struct ScanJson<'a> {
    stickslip_version: &'static str,
    case_file: String,
    log_file: String,
    overrides: Vec<String>,
    depth_column: &'a str,
    log_rows: usize,
    log_duration_s: f64,
    candidates: usize,
    accepted: usize,
    fitted: usize,
    failed: usize,
    rejected: usize,
    /// Start-ups fitted by this run; the others were in the table of finished fits.
    fitted_this_run: usize,
    resumed: usize,
    wall_time_s: f64,
    threads: usize,
    cells: usize,
    scheme: String,
    fingerprint: &'a str,
    detect: &'a DetectSettings,
    /// What drove each fit's model (as `fit.json` names it).
    drive: DriveMode,
    /// The speed feedback's bandwidth of the tracked-speed drive \[rad/s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    tracking_bandwidth_rad_s: Option<f64>,
    startups: Vec<StartupJson>,
}

#[derive(Debug, Serialize)]
struct StartupJson {
    startup: usize,
    status: &'static str,
    rise_time_s: f64,
    start_time_s: f64,
    end_time_s: f64,
    setpoint_rpm: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    bit_depth_m: Option<f64>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    estimates: BTreeMap<&'static str, f64>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    local_standard_errors: BTreeMap<&'static str, f64>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    start_spread: BTreeMap<&'static str, f64>,
    /// With `--refits N`: the uncertainty from the refits, by parameter name.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    refit_uncertainty: BTreeMap<&'static str, f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    at_bound: Vec<&'static str>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    not_pinned: Vec<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rms_error_nm: Option<f64>,
    /// Where the fit cut its windows (the model stops predicting the record there).
    #[serde(skip_serializing_if = "Option::is_none")]
    compared_until_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    simulations: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    wall_time_s: Option<f64>,
    /// Why it was rejected (codes).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    reasons: Vec<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
}

fn startup_json(c: &Candidate, row: Option<&FitRow>) -> StartupJson {
    let mut j = StartupJson {
        startup: c.index,
        status: row.map_or("rejected", FitRow::status),
        rise_time_s: c.rise_time_s,
        start_time_s: c.start_time_s,
        end_time_s: c.end_time_s,
        // To the 0.001 rpm of startups.csv: a median of averaged rows, whose last
        // digits are the averages' rounding.
        setpoint_rpm: stickslip_case::output::Fixed(c.setpoint_rpm, 3)
            .to_string()
            .parse()
            .unwrap_or(c.setpoint_rpm),
        bit_depth_m: row.map(|r| r.bit_depth_m).or(c.bit_depth_m),
        estimates: BTreeMap::new(),
        local_standard_errors: BTreeMap::new(),
        start_spread: BTreeMap::new(),
        refit_uncertainty: BTreeMap::new(),
        at_bound: vec![],
        not_pinned: vec![],
        rms_error_nm: None,
        compared_until_s: None,
        simulations: None,
        wall_time_s: row.map(|r| r.wall_time_s),
        reasons: c.reasons.iter().map(|r| r.code()).collect(),
        reason: (!c.accepted()).then(|| c.reason_text()),
    };
    match row.map(|r| (r, r.fitted())) {
        Some((_, Some(f))) => {
            for (q, p) in PARAMETERS.iter().zip(&f.parameters) {
                j.estimates.insert(q.name(), p.value);
                if let Some(se) = p.local_standard_error {
                    j.local_standard_errors.insert(q.name(), se);
                }
                if let Some(s) = p.start_spread {
                    j.start_spread.insert(q.name(), s);
                }
                if let Some(u) = p.refit_uncertainty {
                    j.refit_uncertainty.insert(q.name(), u);
                }
                if p.at_bound {
                    j.at_bound.push(q.name());
                }
                if !p.pinned {
                    j.not_pinned.push(q.name());
                }
            }
            j.rms_error_nm = Some(f.rms_error_nm);
            j.compared_until_s = f.compared_until_s;
            j.simulations = Some(f.simulations);
        }
        Some((r, None)) => {
            if let stickslip_study::scan::FitOutcome::Failed(e) = &r.outcome {
                j.reason = Some(e.clone());
            }
        }
        None => {}
    }
    j
}

/// The folder beside `out` that holds the finished fits while a scan runs.
fn side_folder(out: &Path) -> PathBuf {
    let name = out
        .file_name()
        .map_or_else(|| "scan".into(), |n| n.to_string_lossy().into_owned());
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    parent.join(format!(".{name}.scan-fits"))
}

fn read_optional(path: &Path) -> Result<Option<String>, CaseError> {
    match fs::read_to_string(path) {
        Ok(t) => Ok(Some(t)),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(table_error(path, "read", source)),
    }
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let started = Instant::now();
    // Checked below against the trials it runs.
    let loaded = args.case.load_unchecked()?;
    let limits = args.case.limits.limits();
    // The log's memory, from its size, before it is read.
    log::check_size(
        &args.data,
        &limits,
        "scan a part of the log at a time, or raise the limit with --max-memory",
    )?;
    let default = LogFormat::default();
    let depth_column = args
        .depth_column
        .clone()
        .unwrap_or_else(|| default.bit_depth_column.clone());
    let format = LogFormat {
        time_column: args.time_column.clone().unwrap_or(default.time_column),
        speed_column: args.speed_column.clone().unwrap_or(default.speed_column),
        torque_column: args.torque_column.clone().unwrap_or(default.torque_column),
        bit_depth_column: depth_column.clone(),
        hole_depth_column: args.hole_depth_column.clone(),
        block_position_column: args.block_column.clone(),
        hook_load_column: args.hook_load_column.clone(),
        explicit_units: ExplicitUnits {
            speed: args.speed_unit,
            torque: args.torque_unit,
            ..ExplicitUnits::default()
        },
        ..default
    };
    let log = log::read(&args.data, &format)?;
    if !log.null_lines.is_empty() {
        let shown: Vec<String> = log
            .null_lines
            .iter()
            .take(10)
            .map(|l| l.to_string())
            .collect();
        let n = log.null_lines.len();
        let s = if n > 1 { "s" } else { "" };
        eprintln!(
            "warning: {}: {n} row{s} left out for a NULL value, each a gap in time: line{s} {}{}",
            args.data.display(),
            shown.join(", "),
            if n > 10 { ", ..." } else { "" }
        );
    }
    if log.bit_depth_m.is_none() {
        if args.depth_column.is_some() {
            let (line, names) = header_of(&args.data).unwrap_or((1, vec![]));
            return Err(CaseError::Record {
                at: Box::new(Location::file_line(args.data.clone(), line)),
                message: format!(
                    "no column `{depth_column}` (the header has {}); --depth-column names the \
                     bit depth column (m)",
                    names.join(", ")
                ),
            }
            .into());
        }
        eprintln!(
            "warning: {} has no bit depth column (looked for {}): every start-up is fitted at \
             the case's bit depth, {} m (name the bit depth column with --depth-column)",
            args.data.display(),
            stickslip_case::columns::Channel::BitDepth.recognised(),
            loaded.spec.well.bit_depth_m
        );
    }
    let settings = ScanSettings {
        detect: DetectSettings {
            rest_rpm: args.rest_rpm,
            min_rest_s: args.min_rest_s,
            lead_s: args.lead_s,
            min_hold_s: args.min_hold_s,
            max_record_s: args.max_record_s,
            on_bottom_m: args.on_bottom_tolerance_m,
            axial_m: args.axial_tolerance_m,
            hook_load_n: args.hook_load_tolerance_kn * 1e3,
            ..DetectSettings::default()
        },
        depth_column: depth_column.clone(),
        problem: ProblemSettings {
            drive: args.drive,
            tracking_bandwidth_rad_s: args.tracking_bandwidth_rad_s,
            ..ProblemSettings::default()
        },
        search: SearchSettings::for_drive_with_starts(args.drive, args.starts),
        refits: usize::from(args.refits),
    };
    // The work of each start-up: its search, and its refits at the case's cells.
    let per_startup = planned_fit_simulations(&settings.search, PARAMETERS.len(), settings.refits);
    check_starts(args.starts)?;
    let scan = Scan::new(&loaded.path, &loaded.spec, &log, settings).map_err(|e| match e {
        ScanError::Setting(s) => anyhow::Error::from(setting_option(args, &s)),
        other => other.into(),
    })?;
    let accepted = scan.accepted();
    let candidates = scan.candidates();
    let (pool, threads) = thread_pool(args.jobs).context("starting the simulation threads")?;
    // The work: every accepted start-up's trial simulation, per_startup of each.
    let estimates = pool.install(|| scan.estimates(&accepted));
    let combined = Estimate::combine(&estimates);
    let duration = log.time_s.last().copied().unwrap_or(0.0) - log.time_s[0];
    if !args.output.quiet {
        println!(
            "{}: {} over {:.1} h; {} start-ups from rest found, {} accepted, {} rejected",
            args.data.display(),
            counted(log.len(), "row", "rows"),
            duration / 3600.0,
            candidates.len(),
            accepted.len(),
            candidates.len() - accepted.len()
        );
        if let Some(e) = &combined {
            let mean_s = accepted
                .iter()
                .map(|&i| candidates[i].end_time_s - candidates[i].start_time_s)
                .sum::<f64>()
                / accepted.len().max(1) as f64;
            println!(
                "  at most the work of {} simulations at {} cells ({per_startup} per \
                 start-up, most of the search's run on a coarse model at a fraction of the \
                 cost; records of {mean_s:.0} s on average, each trial simulating up to the \
                 end of its error windows): at most {:.1e} cell-updates",
                estimates.len() * per_startup,
                e.cells,
                e.cell_updates * (estimates.len() * per_startup) as f64
            );
        }
        for c in candidates.iter().filter(|c| !c.accepted()) {
            println!(
                "  rejected start-up {} at {:.1} s: {}",
                c.index,
                c.rise_time_s,
                c.reason_text()
            );
        }
    }

    if let Some(worst) = &combined {
        worst
            .check(estimates.len() * per_startup, threads, &limits)
            .map_err(|source| CaseError::Model {
                at: Box::new(Location::file(&args.data)),
                source,
            })?;
    }
    let mut inputs = loaded.input_files();
    inputs.push(&args.data);
    let out = OutputDir::create(&args.output.out, "scan", &inputs)?;
    let side = side_folder(&args.output.out);
    let table_path = side.join("fits.csv");
    let print_path = fingerprint_path(&table_path);
    // What is done: read before the side folder is made, so that a scan refused here
    // (a table of another scan) leaves nothing behind.
    let mut existing = read_optional(&table_path)?;
    let mut stored = read_optional(&print_path)?.map(|t| Fingerprint::parse(&t));
    if existing.is_none() {
        // A finished scan in DIR: its table of fits is where this one resumes from.
        let old = args.output.out.join("fits.csv");
        if args.output.out.join(MANIFEST).is_file()
            && let Some(text) = read_optional(&old)?
        {
            existing = Some(text);
            stored = read_optional(&fingerprint_path(&old))?.map(|t| Fingerprint::parse(&t));
        }
    }
    let resume = scan.resume(&table_path, existing.as_deref(), stored.as_ref())?;
    let folder = WorkFolder::open(&side, "scan-fits", &inputs).with_context(|| {
        format!(
            "a scan keeps its finished fits in {} beside --out {} while it runs, and cannot \
             use that folder: move what is in it, or give --out another name",
            side.display(),
            args.output.out.display()
        )
    })?;
    folder.claim("fits.csv")?;
    folder.claim("fits.fingerprint")?;
    for w in &resume.warnings {
        eprintln!("warning: {w}");
    }
    let done = resume.done;
    let pending: Vec<usize> = accepted
        .iter()
        .copied()
        .filter(|i| done.binary_search(i).is_err())
        .collect();
    // The side table: its fingerprint first, so that a row is never without one, then
    // the header and the rows kept.
    write_atomic(&print_path, scan.fingerprint_file().text().as_bytes())?;
    let kept = match (&resume.rewrite, &existing) {
        (Some(text), _) => text.clone(),
        (None, Some(text)) if !done.is_empty() => text.clone(),
        _ => format!("{}\n", fits_header()),
    };
    write_atomic(&table_path, kept.as_bytes())?;
    let file = OpenOptions::new()
        .append(true)
        .open(&table_path)
        .map_err(|source| table_error(&table_path, "open", source))?;
    if !args.output.quiet && !done.is_empty() {
        println!(
            "  {} already fitted, {} to fit",
            counted(done.len(), "start-up", "start-ups"),
            pending.len()
        );
    }
    let progress = Mutex::new((Progress::new("scan", args.output.quiet), 0usize, file));
    let fit_start = Instant::now();
    let written = scan.fit_parallel(&pool, &pending, |row| {
        let line = format!("{}\n", row.csv_line());
        let mut guard = progress
            .lock()
            .map_err(|_| io::Error::other("a scan thread panicked"))?;
        let (bar, count, file) = &mut *guard;
        file.write_all(line.as_bytes())?;
        file.flush()?;
        *count += 1;
        bar.update(*count as f64 / pending.len().max(1) as f64);
        Ok::<(), io::Error>(())
    });
    let fit_wall = fit_start.elapsed().as_secs_f64();
    if let Ok(guard) = progress.lock() {
        guard.0.finish();
    }
    written.map_err(|source| table_error(&table_path, "append to", source))?;
    let table_text = fs::read_to_string(&table_path)
        .map_err(|source| table_error(&table_path, "read back", source))?;
    let fits = scan.rows(&table_text);

    // Plots: each fitted start-up simulated once more with its estimates.
    let mut plotted = 0;
    if !args.no_plots {
        let shown: Vec<_> = pool.install(|| {
            fits.par_iter()
                .filter_map(|r| {
                    let f = r.fitted()?;
                    let p = scan.problem(&candidates[r.startup]).ok()?;
                    let fitted = p.simulate(&f.values()).ok()?;
                    Some((r, report::compared_run(&p, &fitted), p))
                })
                .collect()
        });
        if !shown.is_empty() {
            fs::create_dir_all(out.path_of("startups")).map_err(|source| CaseError::Output {
                path: args.output.out.join("startups"),
                action: "create the folder of start-up plots".into(),
                source,
            })?;
        }
        for (r, fitted, p) in &shown {
            let v = r.fitted().map(|f| f.values()).unwrap_or_default();
            let estimates: Vec<String> = PARAMETERS
                .iter()
                .zip(&v)
                .map(|(p, &x)| p.titled(x))
                .collect();
            let title = format!(
                "Start-up {} at {:.1} s, bit {:.0} m: {}",
                r.startup,
                candidates[r.startup].rise_time_s,
                r.bit_depth_m,
                estimates.join(", ")
            );
            // The windows as the fit compared them (cut where the model stops
            // predicting the record, if the fit cut them).
            let compared = r
                .fitted()
                .and_then(|f| f.compared_until_s)
                .map(|t| p.until(t));
            let marks = report::window_marks_s(compared.as_ref().unwrap_or(p));
            let plot = FitPlot {
                title: &title,
                record: p.record(),
                fitted,
                window_marks_s: &marks,
                drive: p.settings().drive,
            };
            let name = format!("startups/{:03}", r.startup);
            plots::write_fit(
                &plot,
                &out.path_of(&format!("{name}.png")),
                &out.path_of(&format!("{name}.svg")),
            )
            .with_context(|| format!("drawing {name}.png"))?;
            plotted += 1;
        }
        let points: Vec<TrendPoint> = fits
            .iter()
            .filter_map(|r| {
                let f = r.fitted()?;
                Some(TrendPoint {
                    depth_m: r.bit_depth_m,
                    mu: (
                        f.parameters[0].value,
                        f.parameters[0].error_bar(),
                        f.parameters[0].pinned,
                    ),
                    ratio: (
                        f.parameters[1].value,
                        f.parameters[1].error_bar(),
                        f.parameters[1].pinned,
                    ),
                })
            })
            .collect();
        let title = format!(
            "Friction by depth: {} ({} start-ups), case {}",
            args.data.display(),
            points.len(),
            args.case.case.display()
        );
        plots::write_friction_trend(
            &FrictionTrendPlot {
                title: &title,
                points: &points,
                bars: &match args.refits {
                    0 => "larger of local s.e. and spread over starts".to_string(),
                    n => format!("uncertainty of {n} refits"),
                },
            },
            &out.path_of("friction-trend.png"),
            &out.path_of("friction-trend.svg"),
        )
        .context("drawing friction-trend.png")?;
    }

    let json = ScanJson {
        stickslip_version: env!("CARGO_PKG_VERSION"),
        case_file: args.case.case.display().to_string(),
        log_file: args.data.display().to_string(),
        overrides: args.case.override_args(),
        depth_column: &depth_column,
        log_rows: log.len(),
        log_duration_s: duration,
        candidates: candidates.len(),
        accepted: accepted.len(),
        fitted: fits.iter().filter(|r| r.fitted().is_some()).count(),
        failed: fits.iter().filter(|r| r.fitted().is_none()).count(),
        rejected: candidates.len() - accepted.len(),
        fitted_this_run: pending.len(),
        resumed: done.len(),
        wall_time_s: started.elapsed().as_secs_f64(),
        threads,
        cells: loaded.spec.simulation.cells,
        scheme: format!("{:?}", loaded.spec.simulation.scheme).to_lowercase(),
        fingerprint: scan.fingerprint(),
        detect: &scan.settings().detect,
        drive: scan.settings().problem.drive,
        tracking_bandwidth_rad_s: scan.settings().problem.tracking_bandwidth(),
        startups: candidates
            .iter()
            .map(|c| startup_json(c, fits.iter().find(|r| r.startup == c.index)))
            .collect(),
    };
    out.write("startups.csv", |w| {
        w.write_all(scan.startups_csv(&fits).as_bytes())
    })?;
    out.write("scan.json", |w| {
        serde_json::to_writer_pretty(&mut *w, &json)?;
        writeln!(w)
    })?;
    out.write("fits.csv", |w| w.write_all(table_text.as_bytes()))?;
    out.write("fits.fingerprint", |w| {
        w.write_all(scan.fingerprint_file().text().as_bytes())
    })?;
    let dir = out.commit()?;
    // The side folder held only this scan's table, its fingerprint and manifest.
    let ours = ["fits.csv", "fits.fingerprint", MANIFEST];
    let only_ours = fs::read_dir(&side).is_ok_and(|entries| {
        entries
            .filter_map(Result::ok)
            .all(|e| ours.contains(&e.file_name().to_string_lossy().as_ref()))
    });
    if only_ours {
        let _ = fs::remove_dir_all(&side);
    }
    if !args.output.quiet {
        println!(
            "{} fitted in {fit_wall:.1} s on {} ({} already done; \
             {} cells)",
            counted(pending.len(), "start-up", "start-ups"),
            counted(threads, "thread", "threads"),
            done.len(),
            loaded.spec.simulation.cells
        );
        println!(
            "  start-up   time (s)  depth (m)      μ      f_rat  ω_c (rad/s)  RMS (N m)  not pinned"
        );
        for r in &fits {
            match r.fitted() {
                Some(f) => {
                    let v = f.values();
                    let loose: Vec<&str> = f
                        .parameters_where(&|p| !p.pinned)
                        .map(|p| p.symbol())
                        .collect();
                    let line = format!(
                        "  {:>8}  {:>9.1}  {:>9.1}  {:.4}  {:.4}  {:>11.3}  {:>9.0}  {}",
                        r.startup,
                        candidates[r.startup].rise_time_s,
                        r.bit_depth_m,
                        v[0],
                        v[1],
                        v[2],
                        f.rms_error_nm,
                        loose.join(", ")
                    );
                    println!("{}", line.trim_end());
                    if !f.note.is_empty() {
                        println!("  {:>8}  {}", "", f.note);
                    }
                }
                None => println!(
                    "  {:>8}  {:>9.1}  failed: {}",
                    r.startup,
                    candidates[r.startup].rise_time_s,
                    match &r.outcome {
                        stickslip_study::scan::FitOutcome::Failed(e) => e.as_str(),
                        _ => "",
                    }
                ),
            }
        }
        println!(
            "wrote {}/: startups.csv, scan.json, fits.csv{}",
            dir.display(),
            if args.no_plots {
                String::new()
            } else {
                format!(", friction-trend.png, {plotted} plots in startups/")
            }
        );
    }
    Ok(())
}
