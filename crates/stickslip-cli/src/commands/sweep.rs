//! `stickslip sweep CASE --vary KEY=START:STOP:N ... --out DIR`: run the Cartesian
//! product of varied case keys in parallel, one `sweep.csv` row per run, appended as
//! runs finish, so that an interrupted sweep resumes where it stopped.
//!
//! The table's format ([`Table`]) is shared with `stickslip merge`.

use super::CaseArgs;
use crate::plots::{self, SweepPlot};
use crate::progress::Progress;
use anyhow::Context;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Mutex;
use std::time::Instant;
use stickslip::resources::Estimate;
use stickslip::{Analysis, Metrics, RPM};
use stickslip_case::folder::{WorkFolder, write_atomic};
use stickslip_case::{CaseError, KeyPath, Override};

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

    /// Folder for sweep.csv and the plots (created if missing; an existing sweep.csv
    /// of the same sweep is resumed).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,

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

    /// No progress bar and no report on stdout; errors are still printed.
    #[arg(long, short)]
    pub quiet: bool,
}

/// One `--vary`: a key and its values as TOML text.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The key as given.
    pub key: String,
    /// Its values, as TOML text.
    pub values: Vec<String>,
}

fn parse_vary(arg: &str) -> Result<Vary, String> {
    let (key, spec) = arg.split_once('=').ok_or(
        "expected KEY=START:STOP:N or KEY=V1,V2,..., e.g. friction.dynamic_ratio=0.5:1.0:6",
    )?;
    let key = key.trim();
    KeyPath::parse(key)?;
    let spec = spec.trim();
    let values: Vec<String> = if spec.contains(':') {
        let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
        let [a, b, n] = parts[..] else {
            return Err(format!("`{spec}`: a range is START:STOP:N, three parts"));
        };
        let number = |s: &str, what: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or(format!("`{s}`: {what} must be a number"))
        };
        let (a, b) = (number(a, "START")?, number(b, "STOP")?);
        let n: usize = n
            .parse()
            .ok()
            .filter(|&n| (1..=MAX_VALUES).contains(&n))
            .ok_or(format!(
                "`{n}`: N must be a whole number from 1 to {MAX_VALUES}"
            ))?;
        if n > 1 && a == b {
            return Err(format!(
                "`{spec}`: START = STOP gives the same value {n} times; give one value, or \
                 a range with STOP ≠ START"
            ));
        }
        stickslip_fit::linspace(a, b, n)
            .into_iter()
            .map(number_text)
            .collect()
    } else {
        spec.split(',').map(|v| v.trim().to_string()).collect()
    };
    if values.iter().any(String::is_empty) {
        return Err(format!("`{spec}`: an empty value"));
    }
    if values.len() > MAX_VALUES {
        return Err(format!(
            "{} values; at most {MAX_VALUES} per key",
            values.len()
        ));
    }
    if let Some(v) = values
        .iter()
        .enumerate()
        .find_map(|(i, v)| values[..i].contains(v).then_some(v))
    {
        return Err(format!(
            "`{spec}`: the value {v} is given twice; each run would be done twice"
        ));
    }
    Ok(Vary {
        key: key.to_string(),
        values,
    })
}

/// Most values of one --vary key.
const MAX_VALUES: usize = 10_000;

/// Most runs in one sweep (all shards): a million rows of sweep.csv, about 200 MB.
const MAX_RUNS: usize = 1_000_000;

/// A number as short as it is exact to 10 decimals: 0.30000000000000004 → 0.3.
fn number_text(v: f64) -> String {
    let s = format!("{v:.10}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// `--shard I/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, 1-based.
    pub index: usize,
    /// How many slices.
    pub count: usize,
}

fn parse_shard(arg: &str) -> Result<Shard, String> {
    let bad = || format!("`{arg}`: expected I/N with 1 ≤ I ≤ N, e.g. 3/8");
    let (i, n) = arg.split_once('/').ok_or_else(bad)?;
    let (index, count): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if index == 0 || index > count {
        return Err(bad());
    }
    Ok(Shard { index, count })
}

/// The result columns after the varied keys, in order.
pub const COLUMNS: [&str; 21] = [
    "status",
    "break_off_torque_nm",
    "predicted_min_torque_nm",
    "predicted_amplitude_nm",
    "buildup_time_s",
    "fundamental_period_s",
    "predicted_period_s",
    "regime",
    "stick_slip",
    "period_s",
    "motor_torque_max_nm",
    "motor_torque_min_nm",
    "motor_torque_amplitude_nm",
    "surface_torque_max_nm",
    "surface_torque_min_nm",
    "bit_speed_max_rpm",
    "bit_speed_min_rpm",
    "stuck_fraction",
    "severity",
    "wall_time_s",
    "error",
];

/// The values of the `regime` column.
const REGIMES: [&str; 3] = ["inertia-dominated", "stick-dominated", "no-stick-slip"];

/// A sweep table: `run`, a column per varied key, then [`COLUMNS`]. Cells are kept as
/// text; [`Table::number`] reads one as a number.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// The varied keys.
    pub keys: Vec<String>,
    /// Rows: the run index and its cells after `run`; only rows that pass the checks
    /// of a finished run.
    pub rows: Vec<(usize, Vec<String>)>,
    /// Rows that did not pass them: not runs that are done.
    pub defects: Vec<Defect>,
}

/// A row of a sweep table that is not a finished run (corrupt, cut, or of another
/// format).
#[derive(Debug, Clone, PartialEq)]
pub struct Defect {
    /// Line in the file, 1-based.
    pub line: usize,
    /// The run number, when it could be read.
    pub run: Option<usize>,
    /// What is wrong.
    pub why: String,
}

impl Table {
    /// The header line.
    pub fn header(keys: &[String]) -> String {
        let mut h = String::from("run");
        for k in keys.iter().map(String::as_str).chain(COLUMNS) {
            h.push(',');
            h.push_str(k);
        }
        h
    }

    /// Parse a sweep CSV; `path` names it in messages. A last line without its
    /// newline (a run cut off while it was written) is left out.
    pub fn parse(path: &Path, text: &str) -> Result<Self, CaseError> {
        let bad = |line: usize, message: String| CaseError::Record {
            at: Box::new(stickslip_case::Location::File {
                path: path.to_path_buf(),
                line: Some(line),
                column: None,
                text: None,
            }),
            message,
        };
        let complete = match text.rfind('\n') {
            Some(i) => &text[..=i],
            None => "",
        };
        let mut lines = complete.lines().enumerate();
        let Some((_, header)) = lines.next() else {
            return Ok(Self::default());
        };
        let names: Vec<&str> = header.split(',').collect();
        let n_keys = names.len().checked_sub(COLUMNS.len() + 1);
        let keys = match n_keys {
            Some(n) if names[0] == "run" && names[1 + n..] == COLUMNS => {
                names[1..=n].iter().map(|s| s.to_string()).collect()
            }
            _ => {
                return Err(bad(
                    1,
                    format!(
                        "not a sweep table: the header must be run, the varied keys, then {}",
                        COLUMNS.join(",")
                    ),
                ));
            }
        };
        let mut table = Self {
            keys,
            rows: Vec::new(),
            defects: Vec::new(),
        };
        for (i, line) in lines {
            let cells = split_csv(line);
            let defect = if cells.len() != names.len() {
                Some(format!(
                    "{} cells, the header has {}",
                    cells.len(),
                    names.len()
                ))
            } else {
                None
            };
            let run = cells[0].parse::<usize>().ok();
            let defect = defect
                .or_else(|| {
                    run.is_none()
                        .then(|| format!("run `{}` is not a run number", cells[0]))
                })
                .or_else(|| table.row_defect(&cells[1..]))
                .or_else(|| {
                    run.filter(|r| table.rows.iter().any(|(q, _)| q == r))
                        .map(|r| format!("run {r} is in the table twice"))
                });
            match (defect, run) {
                (None, Some(run)) => table.rows.push((run, cells[1..].to_vec())),
                (Some(why), _) => table.defects.push(Defect {
                    line: i + 1,
                    run,
                    why,
                }),
                (None, None) => unreachable!("a row without a run number is a defect"),
            }
        }
        Ok(table)
    }

    /// Why a row (its cells after `run`) is not a finished run as `sweep` writes
    /// one: a status of `ok` with every figure a number where one belongs, or
    /// `failed` with its reason. `None` for a good row.
    fn row_defect(&self, cells: &[String]) -> Option<String> {
        let n = self.keys.len();
        let cell = |name: &str| {
            let i = n + COLUMNS.iter().position(|c| *c == name).unwrap_or(0);
            cells.get(i).map_or("", String::as_str)
        };
        let number = |name: &str, required: bool| -> Option<String> {
            let c = cell(name);
            if c.is_empty() {
                return required.then(|| format!("{name} is empty"));
            }
            match c.parse::<f64>() {
                Ok(v) if v.is_finite() => None,
                _ => Some(format!("{name} = `{c}` is not a number")),
            }
        };
        match cell("status") {
            "ok" => {
                const REQUIRED: [&str; 12] = [
                    "break_off_torque_nm",
                    "predicted_min_torque_nm",
                    "predicted_amplitude_nm",
                    "motor_torque_max_nm",
                    "motor_torque_min_nm",
                    "motor_torque_amplitude_nm",
                    "surface_torque_max_nm",
                    "surface_torque_min_nm",
                    "bit_speed_max_rpm",
                    "bit_speed_min_rpm",
                    "stuck_fraction",
                    "wall_time_s",
                ];
                const OPTIONAL: [&str; 5] = [
                    "buildup_time_s",
                    "fundamental_period_s",
                    "predicted_period_s",
                    "period_s",
                    "severity",
                ];
                REQUIRED
                    .iter()
                    .find_map(|c| number(c, true))
                    .or_else(|| OPTIONAL.iter().find_map(|c| number(c, false)))
                    .or_else(|| {
                        (!matches!(cell("stick_slip"), "true" | "false")).then(|| {
                            format!("stick_slip = `{}` is not true or false", cell("stick_slip"))
                        })
                    })
                    .or_else(|| {
                        (!REGIMES.contains(&cell("regime"))).then(|| {
                            format!(
                                "regime = `{}` is not one of {}",
                                cell("regime"),
                                REGIMES.join(", ")
                            )
                        })
                    })
            }
            "failed" => cell("error")
                .is_empty()
                .then(|| "a failed run without its error".to_string()),
            other => Some(format!("status `{other}` is not ok or failed")),
        }
    }

    /// Column `name` of a row as a number (`None` if empty or not a number).
    pub fn number(&self, row: &[String], name: &str) -> Option<f64> {
        self.cell(row, name).and_then(|c| c.parse().ok())
    }

    /// Column `name` of a row.
    pub fn cell<'r>(&self, row: &'r [String], name: &str) -> Option<&'r str> {
        let i = self.keys.iter().position(|k| k == name).or_else(|| {
            COLUMNS
                .iter()
                .position(|c| *c == name)
                .map(|c| c + self.keys.len())
        })?;
        row.get(i).map(String::as_str).filter(|c| !c.is_empty())
    }

    /// The text of the table, rows in run order.
    pub fn to_csv(&self) -> String {
        let mut rows: Vec<&(usize, Vec<String>)> = self.rows.iter().collect();
        rows.sort_by_key(|r| r.0);
        let mut s = Table::header(&self.keys);
        s.push('\n');
        for (run, cells) in rows {
            let _ = writeln!(s, "{run},{}", cells.join(","));
        }
        s
    }
}

/// Split one CSV line; a cell in double quotes may hold commas. Cells are kept as
/// written, quotes and all, so that a table is written back unchanged.
fn split_csv(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => {
                quoted = !quoted;
                cell.push(c);
            }
            ',' if !quoted => cells.push(std::mem::take(&mut cell)),
            _ => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

/// A cell for free text: quoted, quotes doubled.
fn quoted(text: &str) -> String {
    format!(
        "\"{}\"",
        text.replace('"', "\"\"").replace(['\n', '\r'], " ")
    )
}

/// The values of run `i` of the product of `vary` (first key slowest).
fn run_values(vary: &[Vary], mut i: usize) -> Vec<&str> {
    let mut out = vec![""; vary.len()];
    for (k, v) in vary.iter().enumerate().rev() {
        out[k] = &v.values[i % v.values.len()];
        i /= v.values.len();
    }
    out
}

/// The `--set` overrides of a run: the command's, then the varied keys'.
fn run_overrides(
    base: &[Override],
    vary: &[Vary],
    values: &[&str],
) -> Result<Vec<Override>, CaseError> {
    let mut out = base.to_vec();
    for (v, value) in vary.iter().zip(values) {
        let mut o = Override::from_str(&format!("{}={value}", v.key))?;
        o.arg = format!("{} (from --vary)", o.arg);
        out.push(o);
    }
    Ok(out)
}

/// Simulate one run and format its row (after `run` and the varied values).
fn run_row(path: &Path, text: &str, overrides: &[Override]) -> Result<String, CaseError> {
    let loaded = stickslip_case::load_str(path, text.to_string(), overrides)?;
    let case = &loaded.case;
    let analysis = Analysis::new(&case.model);
    let start = Instant::now();
    let out = stickslip::simulate(case);
    let wall = start.elapsed().as_secs_f64();
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.6}"));
    let mut row = format!(
        "{:.3},{:.3},{:.3},{},{},{},{}",
        analysis.break_off_torque_nm,
        analysis.min_torque_nm,
        analysis.torque_amplitude_nm,
        opt(analysis.buildup_time_s),
        opt(analysis.fundamental_period_s),
        opt(analysis.predicted_period_s),
        analysis.regime,
    );
    let metrics = out
        .map_err(|e| e.to_string())
        .and_then(|o| Metrics::new(&o.trend).map_err(|e| e.to_string()));
    match metrics {
        Ok(m) => {
            let _ = write!(
                row,
                ",{},{},{:.3},{:.3},{:.3},{:.3},{:.3},{:.4},{:.4},{:.4},{},{wall:.4},",
                m.stick_slip,
                opt(m.period_s),
                m.motor_torque_max_nm,
                m.motor_torque_min_nm,
                m.motor_torque_amplitude_nm,
                m.surface_torque_max_nm,
                m.surface_torque_min_nm,
                m.bit_speed_max_rad_s / RPM,
                m.bit_speed_min_rad_s / RPM,
                m.stuck_fraction,
                opt(m.severity),
            );
            Ok(format!("ok,{row}"))
        }
        Err(e) => Ok(format!("failed,{row},,,,,,,,,,,,{wall:.4},{}", quoted(&e))),
    }
}

/// The file of this sweep or shard.
fn table_name(shard: Option<Shard>) -> String {
    match shard {
        Some(s) => format!("sweep-shard-{}-of-{}.csv", s.index, s.count),
        None => "sweep.csv".into(),
    }
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let path = &args.case.case;
    let text = fs::read_to_string(path).map_err(|source| CaseError::Read {
        path: path.clone(),
        what: "the case file",
        source,
    })?;
    let vary = &args.vary;
    for (i, v) in vary.iter().enumerate() {
        let key = KeyPath::parse(&v.key).map_err(anyhow::Error::msg)?;
        if let Some(w) = vary[..i]
            .iter()
            .find(|w| KeyPath::parse(&w.key).is_ok_and(|k| k == key))
        {
            return Err(super::BadOption {
                option: format!("--vary {}", v.key),
                message: format!(
                    "the key is varied twice (also as --vary {}); give all its values in one \
                     --vary",
                    w.key
                ),
            }
            .into());
        }
    }
    let total = vary
        .iter()
        .try_fold(1usize, |n, v| n.checked_mul(v.values.len()))
        .filter(|&n| n <= MAX_RUNS)
        .ok_or_else(|| super::BadOption {
            option: "--vary".into(),
            message: format!(
                "the product of the values is {} runs; at most {MAX_RUNS} in one sweep: vary \
                 fewer values, or split the study into several sweeps",
                vary.iter()
                    .map(|v| v.values.len().to_string())
                    .collect::<Vec<_>>()
                    .join(" × ")
            ),
        })?;
    let mine: Vec<usize> = (0..total)
        .filter(|i| args.shard.is_none_or(|s| i % s.count == s.index - 1))
        .collect();
    // Every run's case is checked before any is simulated: a bad value fails now.
    let overrides: Vec<Vec<Override>> = mine
        .iter()
        .map(|&i| run_overrides(&args.case.overrides, vary, &run_values(vary, i)))
        .collect::<Result<_, _>>()?;
    let (pool, threads) = thread_pool(args.jobs)?;
    // Every run's case is validated, and what the sweep will cost estimated from all
    // of them (the largest run's memory on every thread, the sum of their times), on
    // the pool, before any run is done: a bad value or an absurd run fails now.
    let estimates = pool.install(|| {
        overrides
            .par_iter()
            .map(|o| {
                let c = stickslip_case::load_str(path, text.clone(), o)?.case;
                Ok(Estimate::of(&c.model, &c.numerics, &c.run))
            })
            .collect::<Result<Vec<Estimate>, CaseError>>()
    })?;
    if let Some(worst) = Estimate::combine(&estimates) {
        worst
            .check(estimates.len(), threads, &args.case.limits.limits())
            .map_err(|source| CaseError::Model {
                at: Box::new(stickslip_case::Location::file(path)),
                source,
            })?;
    }

    let folder = WorkFolder::open(&args.out, "sweep", &[path.as_path()])?;
    let keys: Vec<String> = vary.iter().map(|v| v.key.clone()).collect();
    let table_path = folder.claim(&table_name(args.shard))?;
    let fingerprint = fingerprint(path, &text, &args.case.overrides, vary)?;
    let fingerprint_path = fingerprint_file(&table_path);
    folder.claim(
        &fingerprint_path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy(),
    )?;
    let done = resume(&table_path, &keys, vary, &fingerprint)?;
    let pending: Vec<(usize, &Vec<Override>)> = mine
        .iter()
        .copied()
        .zip(&overrides)
        .filter(|(i, _)| !done.contains(i))
        .collect();

    if done.is_empty() {
        // A new table (or one without a finished run): its fingerprint first, so that
        // a row is never without one.
        let stored = Fingerprint {
            print: fingerprint.clone(),
            runs: Some(total),
        };
        write_atomic(&fingerprint_path, stored.text().as_bytes())?;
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
        writeln!(file, "{}", Table::header(&keys))
            .and_then(|()| file.flush())
            .map_err(|source| output_error(&table_path, "write", source))?;
    }
    let progress = Mutex::new((Progress::new("sweep", args.quiet), 0usize, file));
    let start = Instant::now();
    let written: Vec<Result<(), io::Error>> = pool.install(|| {
        pending
            .par_iter()
            .map(|&(i, o)| {
                let values = run_values(vary, i);
                let row = match run_row(path, &text, o) {
                    Ok(r) => r,
                    Err(e) => format!(
                        "failed{},{}",
                        ",".repeat(COLUMNS.len() - 2),
                        quoted(&e.to_string())
                    ),
                };
                let line = format!("{i},{},{row}\n", values.join(","));
                let mut guard = progress
                    .lock()
                    .map_err(|_| io::Error::other("a sweep thread panicked"))?;
                let (bar, count, file) = &mut *guard;
                file.write_all(line.as_bytes())?;
                file.flush()?;
                *count += 1;
                bar.update(*count as f64 / pending.len().max(1) as f64);
                Ok(())
            })
            .collect()
    });
    let wall = start.elapsed().as_secs_f64();
    if let Ok(guard) = progress.lock() {
        guard.0.finish();
    }
    for w in written {
        w.map_err(|source| output_error(&table_path, "append to", source))?;
    }
    let table_text = fs::read_to_string(&table_path)
        .map_err(|source| output_error(&table_path, "read back", source))?;
    let table = Table::parse(&table_path, &table_text)?;
    // A shard's table is a slice of the sweep: `merge` draws the plots.
    let plot = if args.no_plots || args.shard.is_some() {
        None
    } else {
        write_plots(&table, &folder, args.case.case.display().to_string())?
    };
    if !args.quiet {
        let in_stick_slip = table
            .rows
            .iter()
            .filter(|(_, r)| table.cell(r, "stick_slip") == Some("true"))
            .count();
        let failed = table
            .rows
            .iter()
            .filter(|(_, r)| table.cell(r, "status") != Some("ok"))
            .count();
        println!(
            "{} runs in {wall:.1} s on {threads} threads ({} were already done); {} of {} rows in \
             stick-slip, {failed} failed",
            pending.len(),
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

/// A pool of `jobs` simulation threads (default: the available cores), and its size.
pub fn thread_pool(jobs: Option<usize>) -> anyhow::Result<(rayon::ThreadPool, usize)> {
    let threads = jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the simulation threads")?;
    Ok((pool, threads))
}

fn output_error(path: &Path, action: &str, source: io::Error) -> CaseError {
    CaseError::Output {
        path: path.to_path_buf(),
        action: format!("{action} the sweep table"),
        source,
    }
}

/// The file beside a sweep table holding its fingerprint: `sweep.fingerprint` for
/// `sweep.csv`, `sweep-shard-I-of-N.fingerprint` for a shard.
pub fn fingerprint_file(table: &Path) -> PathBuf {
    table.with_extension("fingerprint")
}

/// What is stored beside a sweep table: the fingerprint of its definition and the
/// number of runs of the whole sweep (all shards).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Fingerprint {
    /// `fnv1a64:` and 16 hex digits.
    pub print: String,
    /// Runs in the whole sweep.
    pub runs: Option<usize>,
}

/// The text of a fingerprint file.
pub fn fingerprint_text(f: &Fingerprint) -> String {
    f.text()
}

impl Fingerprint {
    /// The file's text.
    fn text(&self) -> String {
        match self.runs {
            Some(n) => format!("{}\nruns {n}\n", self.print),
            None => format!("{}\n", self.print),
        }
    }
}

/// The fingerprint stored beside a sweep table (`None` if there is none).
pub fn read_fingerprint(table: &Path) -> Result<Option<Fingerprint>, CaseError> {
    let path = fingerprint_file(table);
    match fs::read_to_string(&path) {
        Ok(t) => {
            let mut lines = t.lines().map(str::trim);
            let print = lines.next().unwrap_or("").to_string();
            let runs = lines
                .find_map(|l| l.strip_prefix("runs "))
                .and_then(|n| n.trim().parse().ok());
            Ok(Some(Fingerprint { print, runs }))
        }
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(CaseError::Read {
            path,
            what: "the sweep fingerprint",
            source,
        }),
    }
}

/// The fingerprint of a sweep's definition: FNV-1a 64 of the canonical JSON (keys
/// sorted) of the resolved case after `--set`, the `--vary` keys and values and the
/// stickslip version. The shard is left out, so that the shards of one sweep share
/// it. The case is taken with the varied keys at their first values (run 0): the
/// base's own values of those keys reach no run, and this case is valid whenever
/// the sweep is.
fn fingerprint(
    path: &Path,
    text: &str,
    overrides: &[Override],
    vary: &[Vary],
) -> Result<String, CaseError> {
    let run0 = run_overrides(overrides, vary, &run_values(vary, 0))?;
    let loaded = stickslip_case::load_str(path, text.to_string(), &run0)?;
    let spec = serde_json::to_value(&loaded.spec).map_err(|e| CaseError::Output {
        path: path.to_path_buf(),
        action: "fingerprint the case".into(),
        source: io::Error::other(e),
    })?;
    let definition = serde_json::json!({
        "case": spec,
        "vary": vary
            .iter()
            .map(|v| serde_json::json!({ "key": v.key, "values": v.values }))
            .collect::<Vec<_>>(),
        "version": env!("CARGO_PKG_VERSION"),
    });
    let mut canonical = String::new();
    canonical_json(&definition, &mut canonical);
    Ok(format!("fnv1a64:{:016x}", fnv1a_64(canonical.as_bytes())))
}

/// JSON text with object keys sorted, whatever order the map keeps them in.
fn canonical_json(value: &serde_json::Value, out: &mut String) {
    use serde_json::Value;
    match value {
        Value::Object(map) => {
            let mut entries: Vec<_> = map.iter().collect();
            entries.sort_by(|a, b| a.0.cmp(b.0));
            out.push('{');
            for (i, (k, v)) in entries.into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String(k.clone()).to_string());
                out.push(':');
                canonical_json(v, out);
            }
            out.push('}');
        }
        Value::Array(items) => {
            out.push('[');
            for (i, v) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                canonical_json(v, out);
            }
            out.push(']');
        }
        scalar => out.push_str(&scalar.to_string()),
    }
}

/// FNV-1a, 64 bits: stable across Rust releases, unlike `DefaultHasher`.
fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The runs already in an existing table of this sweep; an error if the table is of
/// another sweep, or has rows and no fingerprint or another one. A cut-off last line
/// is removed from the file.
fn resume(
    path: &Path,
    keys: &[String],
    vary: &[Vary],
    fingerprint: &str,
) -> Result<Vec<usize>, CaseError> {
    let text = match fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(vec![]),
        Err(source) => return Err(output_error(path, "read", source)),
    };
    let table = Table::parse(path, &text)?;
    let other = |why: String| {
        output_error(
            path,
            "resume",
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{why}; it is of another sweep: use another --out, or remove the file"),
            ),
        )
    };
    if table.keys != keys && !text.trim().is_empty() {
        return Err(other(format!(
            "its varied keys are {}, this sweep's {}",
            table.keys.join(", "),
            keys.join(", ")
        )));
    }
    // A table with finished runs is resumed only by the sweep that made it: checked
    // before any row is dropped, so that another sweep's runs are never rewritten.
    if !table.rows.is_empty() {
        let stored = read_fingerprint(path)?.map(|f| f.print);
        if stored.as_deref() != Some(fingerprint) {
            let dir = path.parent().unwrap_or(Path::new("."));
            let file = fingerprint_file(path);
            let name = file.file_name().map_or_else(
                || file.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            let why = match stored {
                None => format!(
                    "{} has finished runs but no {name}, so it is not known which case, \
                     --set and --vary made them",
                    path.file_name().map_or_else(
                        || path.display().to_string(),
                        |n| n.to_string_lossy().into_owned()
                    ),
                ),
                Some(s) => format!(
                    "its runs were made with another case, --set, --vary or stickslip \
                     version ({name} is {s}, this sweep's {fingerprint}); what changed is \
                     not known"
                ),
            };
            return Err(CaseError::Output {
                path: dir.to_path_buf(),
                action: "resume the sweep".into(),
                source: io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!("{why}: use a new --out (or remove the table) rather than mix runs"),
                ),
            });
        }
    }
    let total: usize = vary.iter().map(|v| v.values.len()).product();
    let mut done = Vec::with_capacity(table.rows.len());
    let mut table = table;
    let mut foreign = Vec::new();
    table.rows.retain(|(run, cells)| {
        let ok = *run < total && cells[..keys.len()] == run_values(vary, *run);
        if ok {
            done.push(*run);
        } else {
            foreign.push(format!(
                "run {run} has the values {}, not this sweep's{}",
                cells[..keys.len()].join(", "),
                if *run < total {
                    format!(" {}", run_values(vary, *run).join(", "))
                } else {
                    format!(" (it has {total} runs)")
                }
            ));
        }
        ok
    });
    for d in &table.defects {
        let what = match d.run {
            Some(r) if done.contains(&r) => "the first copy is kept",
            _ => "the run is done again",
        };
        eprintln!(
            "warning: {}, line {}: {}{}; {what}",
            path.display(),
            d.line,
            d.run.map_or(String::new(), |r| format!("run {r}: ")),
            d.why
        );
    }
    for f in &foreign {
        eprintln!("warning: {}: {f}; the run is done again", path.display());
    }
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    if complete < text.len() {
        eprintln!(
            "warning: {}: its last line is cut off (a run stopped while it was written); \
             that run is done again",
            path.display()
        );
    }
    if complete < text.len() || !table.defects.is_empty() || !foreign.is_empty() {
        // Keep the finished runs only: a cut-off last line or a corrupt row is run again.
        write_atomic(path, table.to_csv().as_bytes())?;
    }
    done.sort_unstable();
    Ok(done)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_ranges_lists_and_shards() {
        let v = parse_vary("friction.dynamic_ratio=0.5:1.0:6").unwrap();
        assert_eq!(v.values, ["0.5", "0.6", "0.7", "0.8", "0.9", "1"]);
        let v = parse_vary("simulation.scheme=upwind, characteristic").unwrap();
        assert_eq!(v.values, ["upwind", "characteristic"]);
        assert!(parse_vary("a=1:2").is_err());
        assert!(parse_vary("a=1:2:0").is_err());
        assert!(parse_vary("a..b=1").is_err());
        assert_eq!(parse_shard("2/4"), Ok(Shard { index: 2, count: 4 }));
        assert!(parse_shard("0/4").is_err() && parse_shard("5/4").is_err());
    }

    #[test]
    fn runs_the_first_key_slowest() {
        let vary = [parse_vary("a=1,2").unwrap(), parse_vary("b=x,y,z").unwrap()];
        assert_eq!(run_values(&vary, 0), ["1", "x"]);
        assert_eq!(run_values(&vary, 2), ["1", "z"]);
        assert_eq!(run_values(&vary, 4), ["2", "y"]);
    }

    /// A finished `ok` row's cells after `run` for one varied key of value `v`.
    fn ok_row(v: &str) -> String {
        format!(
            "{v},ok,17000,5000,12000,2.5,4.5,7.1,inertia-dominated,true,6.9,20000,4000,16000,\
             19000,3500,180,0,0.4,1.8,0.05,"
        )
    }

    #[test]
    fn a_table_reads_back_without_its_cut_off_line() {
        let keys = vec!["a".to_string()];
        let empty = ",".repeat(COLUMNS.len() - 2);
        let text = format!(
            "{}\n0,{}\n1,2,failed{empty},{}\n2,3,ok",
            Table::header(&keys),
            ok_row("1"),
            quoted("boom, it \"failed\"")
        );
        let t = Table::parse(Path::new("s.csv"), &text).unwrap();
        assert_eq!(t.keys, keys);
        assert_eq!(t.rows.len(), 2);
        assert!(t.defects.is_empty(), "{:?}", t.defects);
        assert_eq!(t.cell(&t.rows[0].1, "status"), Some("ok"));
        assert_eq!(
            t.cell(&t.rows[1].1, "error"),
            Some("\"boom, it \"\"failed\"\"\"")
        );
        assert_eq!(t.to_csv(), text[..text.rfind('\n').unwrap() + 1]);
    }

    #[test]
    fn corrupt_rows_are_not_done() {
        let keys = vec!["a".to_string()];
        let good = ok_row("1");
        let cases = [
            (
                good.replacen("17000", "1.2.3", 1),
                "break_off_torque_nm = `1.2.3`",
            ),
            (good.replacen(",6.9,", ",NaN,", 1), "period_s = `NaN`"),
            (good.replacen(",true,", ",yes,", 1), "stick_slip = `yes`"),
            (
                good.replacen("inertia-dominated", "sideways", 1),
                "regime = `sideways`",
            ),
            (good.replacen(",ok,", ",done,", 1), "status `done`"),
            (good.replacen("17000,", "", 1), "cells, the header has"),
            (
                format!("1,failed{}", ",".repeat(COLUMNS.len() - 1)),
                "without its error",
            ),
        ];
        for (row, why) in cases {
            let text = format!("{}\n0,{good}\n1,{row}\n", Table::header(&keys));
            let t = Table::parse(Path::new("s.csv"), &text).unwrap();
            assert_eq!(t.rows.len(), 1, "{row}");
            assert_eq!(t.defects.len(), 1, "{row}");
            assert_eq!(t.defects[0].line, 3);
            assert!(
                t.defects[0].why.contains(why),
                "{} lacks {why}",
                t.defects[0].why
            );
        }
        let twice = format!("{}\n0,{good}\n0,{good}\n", Table::header(&keys));
        let t = Table::parse(Path::new("s.csv"), &twice).unwrap();
        assert_eq!((t.rows.len(), t.defects.len()), (1, 1));
        assert!(t.defects[0].why.contains("twice"));
    }
}
