//! The commands, one module each, and what they share: the case-file arguments and
//! the error report.

pub mod analyze;
pub mod bode;
pub mod fit;
pub mod merge;
pub mod scan;
pub mod simulate;
pub mod sweep;
pub mod validate;
pub mod validation;

use std::path::PathBuf;
use std::process::ExitCode;
use stickslip::resources::{DEFAULT_MAX_HOURS, Estimate, Limits};
use stickslip_case::{CaseError, LoadedCase, Override};

/// Exit code for bad input: a case file, a `--set`, an output folder (clap uses the
/// same for bad arguments).
pub const EXIT_BAD_INPUT: u8 = 2;

/// The case file and its overrides, shared by every command that reads a case.
#[derive(Debug, clap::Args)]
pub struct CaseArgs {
    /// The case file (TOML): well, string, friction, top drive, simulation.
    /// See docs/case-format.md and examples/.
    #[arg(value_name = "CASE")]
    pub case: PathBuf,

    /// Change one key of the case without editing the file, e.g.
    /// `--set friction.dynamic_ratio=0.5`, `--set string[1].length_m=200`,
    /// `--set top_drive.setpoint_rpm=80`, `--set simulation.scheme=characteristic`.
    /// The value is a TOML value (number, true/false, "text", [array]). Repeat for
    /// more keys; later ones win.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_override)]
    pub overrides: Vec<Override>,

    #[command(flatten)]
    pub limits: LimitArgs,
}

/// Where a command writes its results, and whether it reports on the terminal:
/// shared by every command that writes a folder.
#[derive(Debug, clap::Args)]
pub struct OutputArgs {
    /// Folder to write into: new, empty, or an earlier output of this command
    /// (replaced; a sweep's table of the same sweep is resumed); never a folder
    /// holding other files or an input.
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,

    /// No progress bar and no report on stdout; errors are still printed.
    #[arg(long, short)]
    pub quiet: bool,
}

/// What a command may use of the machine; checked on the estimate before a run.
#[derive(Debug, Clone, clap::Args)]
pub struct LimitArgs {
    /// Largest memory a run (or the runs at once) may need, e.g. 4G, 512M, 2.5GB or
    /// a number of bytes (default: half of this machine's memory). A case that needs
    /// more is refused before anything is allocated.
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub max_memory: Option<f64>,

    /// Longest estimated computing time, in hours (default 24): a run (or sweep) that
    /// would take longer is refused with the figures. The estimate assumes 3e8
    /// cell-updates per second per core.
    #[arg(long, value_name = "H", default_value_t = DEFAULT_MAX_HOURS, value_parser = positive_number)]
    pub max_hours: f64,
}

impl LimitArgs {
    /// The limits these options set ([`Limits::new`]).
    pub fn limits(&self) -> Limits {
        Limits::new(
            self.max_memory,
            "--max-memory",
            stickslip_case::machine_memory_bytes,
            self.max_hours,
        )
    }
}

/// `4G`, `512M`, `2.5GB`, `100k`, `1e10` → bytes (k, M, G, T are powers of 1000;
/// Ki, Mi, Gi, Ti of 1024).
pub fn parse_size(arg: &str) -> Result<f64, String> {
    let t = arg.trim();
    let split = t
        .find(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'E')
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let scale = match unit.trim().trim_end_matches(['B', 'b']) {
        "" => 1.0,
        "k" | "K" => 1e3,
        "M" | "m" => 1e6,
        "G" | "g" => 1e9,
        "T" | "t" => 1e12,
        "Ki" => 1024.0,
        "Mi" => 1024f64.powi(2),
        "Gi" => 1024f64.powi(3),
        "Ti" => 1024f64.powi(4),
        _ => {
            return Err(format!(
                "`{arg}`: unknown unit; use e.g. 4G, 512M, 2.5GB or bytes"
            ));
        }
    };
    match number.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v * scale),
        _ => Err(format!(
            "`{arg}`: expected a size greater than 0, e.g. 4G, 512M or 2.5GB"
        )),
    }
}

/// A finite number greater than 0 (for options).
pub fn positive_number(arg: &str) -> Result<f64, String> {
    match arg.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{arg}`: expected a number greater than 0")),
    }
}

/// `START:STOP:N` (for options), N numbers from START to STOP.
pub fn range_values(arg: &str) -> Result<Vec<f64>, String> {
    stickslip_study::range::parse_range(arg)
}

/// A whole number from 1 to 1024 (threads).
pub fn jobs_number(arg: &str) -> Result<usize, String> {
    match arg.trim().parse::<usize>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n),
        _ => Err(format!(
            "`{arg}`: expected a whole number of threads from 1 to 1024"
        )),
    }
}

/// `n` and its noun, singular for one: `counted(1, "thread", "threads")` is
/// "1 thread".
pub fn counted(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// `--starts`, which a fit's search needs at least one of (`fit`, `scan`).
pub fn check_starts(starts: Option<usize>) -> Result<(), BadOption> {
    match starts {
        Some(0) => Err(BadOption {
            option: "--starts 0".into(),
            message: "a fit needs at least 1 local search".into(),
        }),
        _ => Ok(()),
    }
}

/// A bad command-line option found after parsing: exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{option}: {message}")]
pub struct BadOption {
    /// The option as the user wrote it, e.g. `--rpm 0`.
    pub option: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

fn parse_override(arg: &str) -> Result<Override, String> {
    arg.parse::<Override>().map_err(|e| e.to_string())
}

impl CaseArgs {
    /// Read, resolve and validate the case, and refuse it (with the figures) when
    /// one run of it would need more memory or time than the limits allow.
    pub fn load(&self) -> anyhow::Result<LoadedCase> {
        let loaded = stickslip_case::load(&self.case, &self.overrides)?;
        self.check(&loaded, 1, 1)?;
        Ok(loaded)
    }

    /// Read, resolve and validate the case without checking a run of it as written:
    /// for `fit` and `scan`, which never run it so but check the trials they run
    /// (the record's length, not the case's `simulation.duration_s`).
    pub fn load_unchecked(&self) -> anyhow::Result<LoadedCase> {
        Ok(stickslip_case::load(&self.case, &self.overrides)?)
    }

    /// Check `runs` runs of `loaded`, `parallel` at a time, against the limits; the
    /// estimate.
    pub fn check(
        &self,
        loaded: &LoadedCase,
        runs: usize,
        parallel: usize,
    ) -> Result<Estimate, CaseError> {
        let c = &loaded.case;
        let estimate = Estimate::of(&c.model, &c.numerics, &c.run);
        estimate
            .check(runs, parallel, &self.limits.limits())
            .map_err(|source| CaseError::Model {
                at: Box::new(stickslip_case::Location::file(&loaded.path)),
                source,
            })?;
        Ok(estimate)
    }

    /// The overrides as given, for the record.
    pub fn override_args(&self) -> Vec<String> {
        self.overrides.iter().map(|o| o.arg.clone()).collect()
    }
}

/// Is this error the user's input (exit code 2) rather than a failure of ours (1)?
fn is_bad_input(error: &anyhow::Error) -> bool {
    error.chain().any(|c| {
        c.is::<CaseError>()
            || c.is::<stickslip::ModelError>()
            || c.is::<BadOption>()
            || c.downcast_ref::<stickslip_study::PlanError>()
                .is_some_and(|e| !matches!(e, stickslip_study::PlanError::NoSuchRun { .. }))
            || c.is::<stickslip_study::scan::ScanError>()
            || c.downcast_ref::<stickslip_study::validation::RunFailure>()
                .is_some_and(|e| matches!(e, stickslip_study::validation::RunFailure::Model(_)))
            || c.downcast_ref::<stickslip_fit::FitError>()
                .is_some_and(|e| !matches!(e, stickslip_fit::FitError::Optimiser(_)))
    })
}

/// Print `error` on stderr, each cause once, and give the exit code.
pub fn report(error: &anyhow::Error) -> ExitCode {
    let mut shown = String::new();
    for (i, cause) in error.chain().enumerate() {
        let text = cause.to_string();
        if shown.contains(&text) {
            continue;
        }
        if i == 0 {
            eprintln!("error: {text}");
        } else {
            eprintln!("  caused by: {text}");
        }
        shown.push_str(&text);
    }
    if is_bad_input(error) {
        ExitCode::from(EXIT_BAD_INPUT)
    } else {
        ExitCode::FAILURE
    }
}
