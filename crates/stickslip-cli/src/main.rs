//! `stickslip`: simulate torsional stick-slip of a drill string from a case file.
//!
//! One module per command under [`commands`]; to add a command, add a module there
//! with an `Args` struct (clap derive) and a `run(&Args) -> anyhow::Result<()>`, and
//! one variant to [`Command`] with its line in `main`'s dispatch.
#![forbid(unsafe_code)]

mod commands;
mod plots;
mod progress;
mod summary;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;

/// Torsional stick-slip vibrations of a drill string with the bit off bottom.
///
/// The model of Aarsnes & Shor (2018): the string as a torsional wave guide, Coulomb
/// friction against the borehole wall along its whole length, a top drive with a PI
/// speed controller. Describe the well, the string, the friction and the top drive
/// in a TOML case file (see docs/case-format.md and the files in examples/), then
/// run `stickslip simulate CASE --out DIR`.
#[derive(Debug, Parser)]
#[command(
    name = "stickslip",
    version,
    propagate_version = true,
    after_help = "Examples:\n  \
        stickslip validate examples/well-a.toml\n  \
        stickslip simulate examples/well-a.toml --out out/well-a\n  \
        stickslip simulate examples/well-a.toml --out out/mu04 --set friction.static_coefficient=0.4\n\n\
        Exit codes: 0 done; 2 bad input (case file, --set, output folder), with a message \
        naming the file, line and key; 1 any other failure."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Simulate(commands::simulate::Args),
    Validate(commands::validate::Args),
    Sweep(commands::sweep::Args),
    Merge(commands::merge::Args),
    Fit(Box<commands::fit::Args>),
    Scan(Box<commands::scan::Args>),
    Analyze(commands::analyze::Args),
    Bode(commands::bode::Args),
    Validation(commands::validation::Args),
}

/// Exit code after SIGINT or SIGTERM (128 + SIGINT, as shells report it).
const EXIT_INTERRUPTED: i32 = 130;

fn main() -> ExitCode {
    // Stopped by Ctrl-C or SIGTERM: remove the partial output folders and files, so
    // that an interrupted run leaves nothing behind (a sweep's table stays resumable).
    let _ = ctrlc::set_handler(|| {
        stickslip_case::folder::remove_partials();
        // Not eprintln!, which panics when stderr is a pipe whose reader is gone (a
        // `| tail` stopped by the same signal): the handler's thread then died before
        // the exit, and a sweep ran on, deaf to every later signal.
        let _ = writeln!(
            std::io::stderr(),
            "stickslip: interrupted; partial output removed (a sweep keeps the rows of its \
             finished runs and a scan its finished fits, so that they resume)"
        );
        std::process::exit(EXIT_INTERRUPTED);
    });
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Simulate(args) => commands::simulate::run(args),
        Command::Validate(args) => commands::validate::run(args),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::Merge(args) => commands::merge::run(args),
        Command::Fit(args) => commands::fit::run(args),
        Command::Scan(args) => commands::scan::run(args),
        Command::Analyze(args) => commands::analyze::run(args),
        Command::Bode(args) => commands::bode::run(args),
        Command::Validation(args) => commands::validation::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => commands::report(&error),
    }
}
