//! The commands, one module each, and what they share: the case-file arguments and
//! the error report.

pub mod analyze;
pub mod bode;
pub mod fit;
pub mod merge;
pub mod simulate;
pub mod sweep;
pub mod validate;
pub mod validation;

use std::path::PathBuf;
use std::process::ExitCode;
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
}

fn parse_override(arg: &str) -> Result<Override, String> {
    arg.parse::<Override>().map_err(|e| e.to_string())
}

impl CaseArgs {
    /// Read, resolve and validate the case.
    pub fn load(&self) -> anyhow::Result<LoadedCase> {
        Ok(stickslip_case::load(&self.case, &self.overrides)?)
    }

    /// The overrides as given, for the record.
    pub fn override_args(&self) -> Vec<String> {
        self.overrides.iter().map(|o| o.arg.clone()).collect()
    }
}

/// Is this error the user's input (exit code 2) rather than a failure of ours (1)?
fn is_bad_input(error: &anyhow::Error) -> bool {
    error.chain().any(|c| {
        c.is::<CaseError>() || c.is::<stickslip::ModelError>() || c.is::<stickslip_fit::FitError>()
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
