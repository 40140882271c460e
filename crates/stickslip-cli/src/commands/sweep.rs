//! `stickslip sweep CASE --vary KEY=START:STOP:N ... --out DIR`: run the Cartesian
//! product of varied case keys in parallel, one `sweep.csv` row per run, appended as
//! runs finish, so that an interrupted sweep resumes where it stopped.
//!
//! The plan, the rows, the table's format, the fingerprint and the resume are
//! `stickslip-study`'s; this module reads and writes the files.

use super::{BadOption, CaseArgs, OutputArgs, counted};
use crate::plots::{self, SweepPlot};
use crate::progress::Progress;
use anyhow::Context;
use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;
use stickslip::resources::Estimate;
use stickslip_case::CaseError;
use stickslip_case::folder::{WorkFolder, write_atomic};
use stickslip_study::{
    CaseSource, Fingerprint, Plan, PlanError, Shard, Status, Table, Vary, fingerprint_path,
    run_parallel, thread_pool,
};

/// Run a case over a grid of values of one or more of its keys (a stability map).
///
/// Every combination of the --vary values is a run: the case with those keys set
/// (as by --set), simulated, its trend's metrics over the second half (stick-slip,
/// period, torque extremes, severity) and the paper's predictions (break-off torque,
/// period, amplitude, regime) written as one row of DIR/sweep.csv as soon as the run
/// finishes. Run the same command again and the runs already in sweep.csv are
/// skipped: an interrupted sweep resumes. With one varied key DIR/sweep.png plots the
/// metrics against it; with two, a map coloured by stick-slip severity with the
/// stick-slip boundary drawn. A key of words (e.g. top_drive.controller=pi,soft-speed,
/// z-torque) gives a row of the map per value, or with two numeric keys a map per
/// value. With --shard I/N only every N-th run from the I-th is
/// done, into DIR/sweep-shard-I-of-N.csv; `stickslip merge` joins the shards.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip sweep examples/well-a.toml --vary friction.dynamic_ratio=0.5:1.0:6 --out out/fig10\n  \
    stickslip sweep examples/well-a.toml --vary top_drive.setpoint_rpm=20:120:11 \\\n    \
    --vary well.bit_depth_m=1500:2500:6 --out out/map --set simulation.cells=300\n  \
    stickslip sweep examples/bit-on-bottom.toml --vary top_drive.controller=pi,soft-speed,z-torque \\\n    \
    --vary top_drive.setpoint_rpm=20:200:10 --out out/controllers\n  \
    stickslip sweep case.toml --vary friction.dynamic_ratio=0.5,0.7,0.9 --shard 2/4 --out out/s")]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,

    /// A key to vary and its values: START:STOP:N (N evenly spaced numbers from START
    /// to STOP) or a comma-separated list of values (e.g. `simulation.scheme=upwind,
    /// characteristic`). Repeat for a product; the first --vary changes slowest.
    #[arg(long = "vary", value_name = "KEY=START:STOP:N", required = true, value_parser = parse_vary)]
    pub vary: Vec<Vary>,

    #[command(flatten)]
    pub output: OutputArgs,

    /// Run only the I-th of N interleaved slices of the runs (1 ≤ I ≤ N), for a job
    /// array on a cluster; writes sweep-shard-I-of-N.csv.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,

    /// Simulations run at once (default: the available cores).
    #[arg(long, value_name = "N", value_parser = super::jobs_number)]
    pub jobs: Option<usize>,

    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
}

fn parse_vary(arg: &str) -> Result<Vary, String> {
    Vary::parse(arg)
}

fn parse_shard(arg: &str) -> Result<Shard, String> {
    arg.parse()
}

/// The plan's errors of the command line as options (exit code 2), in the words of
/// the options.
fn plan_error(e: PlanError) -> anyhow::Error {
    match e {
        PlanError::KeyTwice { key, first } => BadOption {
            option: format!("--vary {key}"),
            message: format!(
                "the key is varied twice (also as --vary {first}); give all its values in \
                 one --vary"
            ),
        }
        .into(),
        PlanError::TooManyRuns { .. } => BadOption {
            option: "--vary".into(),
            message: e.to_string(),
        }
        .into(),
        PlanError::Case(e) => e.into(),
        other => other.into(),
    }
}

fn output_error(path: &Path, action: &str, source: io::Error) -> CaseError {
    CaseError::Output {
        path: path.to_path_buf(),
        action: format!("{action} the sweep table"),
        source,
    }
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let path = &args.case.case;
    let source = CaseSource::read(path)?;
    let plan =
        Plan::new(source, args.case.overrides.clone(), args.vary.clone()).map_err(plan_error)?;
    let mine: Vec<usize> = match args.shard {
        Some(s) => plan.shard(s),
        None => (0..plan.len()).collect(),
    };
    let (pool, threads) = thread_pool(args.jobs).context("starting the simulation threads")?;
    // Every run's case is validated, and what the sweep will cost estimated from all
    // of them (the largest run's memory on every thread, the sum of their times), on
    // the pool, before any run is done: a bad value or an absurd run fails now.
    let estimates = pool.install(|| plan.estimates(&mine)).map_err(plan_error)?;
    if let Some(worst) = Estimate::combine(&estimates) {
        worst
            .check(estimates.len(), threads, &args.case.limits.limits())
            .map_err(|source| CaseError::Model {
                at: Box::new(stickslip_case::Location::file(path)),
                source,
            })?;
    }

    let out = &args.output.out;
    let folder = WorkFolder::open(out, "sweep", &[path.as_path()])?;
    let table_path = folder.claim(&args.shard.map_or("sweep.csv".into(), Shard::table_name))?;
    let fingerprint_path = fingerprint_path(&table_path);
    folder.claim(
        &fingerprint_path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy(),
    )?;
    let existing = match fs::read_to_string(&table_path) {
        Ok(t) => Some(t),
        Err(e) if e.kind() == io::ErrorKind::NotFound => None,
        Err(source) => return Err(output_error(&table_path, "read", source).into()),
    };
    let stored = match &existing {
        Some(_) => read_fingerprint(&table_path)?,
        None => None,
    };
    let resume = plan.resume(&table_path, existing.as_deref(), stored.as_ref())?;
    for w in &resume.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(text) = &resume.rewrite {
        write_atomic(&table_path, text.as_bytes())?;
    }
    let done = resume.done;
    let pending: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|i| done.binary_search(i).is_err())
        .collect();

    if done.is_empty() {
        // A new table (or one without a finished run): its fingerprint first, so that
        // a row is never without one.
        write_atomic(&fingerprint_path, plan.fingerprint_file().text().as_bytes())?;
    }
    let mut file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&table_path)
        .map_err(|source| output_error(&table_path, "open", source))?;
    if done.is_empty() {
        // A header without rows is written again from the start, not repeated.
        file.set_len(0)
            .map_err(|source| output_error(&table_path, "truncate", source))?;
        writeln!(file, "{}", plan.header().join(","))
            .and_then(|()| file.flush())
            .map_err(|source| output_error(&table_path, "write", source))?;
    }
    let progress = Mutex::new((Progress::new("sweep", args.output.quiet), 0usize, file));
    let start = Instant::now();
    let written = run_parallel(&plan, &pool, &pending, |row| {
        let line = format!("{}\n", row.csv_line());
        let mut guard = progress
            .lock()
            .map_err(|_| io::Error::other("a sweep thread panicked"))?;
        let (bar, count, file) = &mut *guard;
        file.write_all(line.as_bytes())?;
        file.flush()?;
        *count += 1;
        bar.update(*count as f64 / pending.len().max(1) as f64);
        Ok::<(), io::Error>(())
    });
    let wall = start.elapsed().as_secs_f64();
    if let Ok(guard) = progress.lock() {
        guard.0.finish();
    }
    written.map_err(|source| output_error(&table_path, "append to", source))?;
    let table_text = fs::read_to_string(&table_path)
        .map_err(|source| output_error(&table_path, "read back", source))?;
    let table = Table::parse(&table_path, &table_text)?;
    // A shard's table is a slice of the sweep: `merge` draws the plots.
    let plot = if args.no_plots || args.shard.is_some() {
        None
    } else {
        write_plots(&table, &folder, args.case.case.display().to_string())?
    };
    if !args.output.quiet {
        let in_stick_slip = table
            .rows
            .iter()
            .filter(|r| r.observed().is_some_and(|o| o.stick_slip))
            .count();
        let failed = table
            .rows
            .iter()
            .filter(|r| r.status() != Status::Ok)
            .count();
        println!(
            "{} in {wall:.1} s on {} ({} already done); {} of {} rows in \
             stick-slip, {failed} failed",
            counted(pending.len(), "run", "runs"),
            counted(threads, "thread", "threads"),
            done.len(),
            in_stick_slip,
            table.rows.len()
        );
        println!(
            "wrote {}{}",
            table_path.display(),
            plot.map_or(String::new(), |p| format!(", {}", p.display()))
        );
    }
    Ok(())
}

/// The fingerprint stored beside a sweep table (`None` if there is none).
pub fn read_fingerprint(table: &Path) -> Result<Option<Fingerprint>, CaseError> {
    let path = fingerprint_path(table);
    match fs::read_to_string(&path) {
        Ok(t) => Ok(Some(Fingerprint::parse(&t))),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(CaseError::Read {
            path,
            what: "the sweep fingerprint",
            source,
        }),
    }
}

/// Draw `sweep.png` (and `.svg`) for one or two numeric varied keys, and at most one
/// key of words (a category: a row or a map per value, e.g. per controller); `None`
/// otherwise.
pub fn write_plots(
    table: &Table,
    folder: &WorkFolder,
    title: String,
) -> anyhow::Result<Option<PathBuf>> {
    let Some(plot) = SweepPlot::of(table, title) else {
        return Ok(None);
    };
    let png = folder.claim("sweep.png")?;
    let svg = folder.claim("sweep.svg")?;
    plots::write_sweep(&plot, &png, &svg).context("drawing sweep.png")?;
    Ok(Some(png))
}
