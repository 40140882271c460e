//! `stickslip validation CASE... --out DIR`: the paper's estimates (docs/model.md §6)
//! against what the simulator does, over a sweep of setpoint and dynamic ratio;
//! writes the validation page (docs/validation.md is made by this command, see
//! scripts/validation.sh). The study and the page's text are
//! `stickslip_study::validation`'s; this module writes the files and the plot.

use crate::plots::{self, ValidationPlot};
use anyhow::Context;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use stickslip_case::CaseError;
use stickslip_case::output::OutputDir;
use stickslip_study::thread_pool;
use stickslip_study::validation::{Validation, ValidationCase};

/// Compare the paper's estimates with simulations over a sweep (the validation page).
///
/// For every case, every setpoint of --rpm and every dynamic ratio of
/// --dynamic-ratio: the analysis of `stickslip analyze` (period eq. 35, amplitude
/// eq. 39, break-off torque eq. 27, regime eqs. 36-37), then a simulation long
/// enough for eight predicted periods in its second half, and the metrics of
/// `stickslip simulate` over that half. Writes DIR/validation.md (tables and the
/// findings with their numbers), DIR/validation.csv (one row per run) and
/// DIR/img/validation.png / .svg (simulated against predicted period and amplitude).
/// Other files in DIR are left alone.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip validation examples/well-a.toml examples/well-b-reference.toml --out docs\n  \
    stickslip validation examples/well-a.toml --out out/val --rpm 30,60 --dynamic-ratio 0.6,0.8")]
pub struct Args {
    /// The case files (TOML). Their setpoint and dynamic ratio are replaced by those of
    /// the sweep; a case's simulation settings (cells, scheme) are kept.
    #[arg(value_name = "CASE", required = true)]
    pub cases: Vec<PathBuf>,

    #[command(flatten)]
    pub output: super::OutputArgs,

    /// Setpoints of the sweep in rpm, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "20,40,60,80,120", value_parser = super::positive_number)]
    pub rpm: Vec<f64>,

    /// Dynamic-to-static friction ratios of the sweep, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.4,0.5,0.6,0.7,0.8,0.9,1.0",
        value_parser = ratio
    )]
    pub dynamic_ratio: Vec<f64>,

    /// Simulations run at once (default: the available cores).
    #[arg(long, value_name = "N", value_parser = super::jobs_number)]
    pub jobs: Option<usize>,
}

/// A friction ratio in [0, 1].
fn ratio(arg: &str) -> Result<f64, String> {
    match arg.trim().parse::<f64>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("`{arg}`: ratios must be numbers in [0, 1]")),
    }
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut cases = Vec::with_capacity(args.cases.len());
    for path in &args.cases {
        cases.push(ValidationCase::new(path, stickslip_case::load(path, &[])?));
    }
    // The output folder is made (and tried) before the runs, not after them.
    let inputs: Vec<&Path> = args.cases.iter().map(PathBuf::as_path).collect();
    let out = OutputDir::create(&args.output.out, "validation", &inputs)?;
    let start = Instant::now();
    let (pool, _) = thread_pool(args.jobs).context("starting the simulation threads")?;
    let quiet = args.output.quiet;
    let report = |case: &ValidationCase, r: &stickslip_study::validation::Run| {
        if !quiet {
            eprintln!(
                "  {:<24} {:>6} rpm  f_rat {:.2}  {:>5.0} s simulated",
                case.name, r.rpm, r.dynamic_ratio, r.duration_s
            );
        }
    };
    let validation =
        pool.install(|| Validation::run(cases, &args.rpm, &args.dynamic_ratio, &report))?;
    let wall_s = start.elapsed().as_secs_f64();

    let page = validation.page(&command_line(args));
    out.write("validation.md", |w| w.write_all(page.as_bytes()))?;
    let table = validation.csv();
    out.write("validation.csv", |w| w.write_all(table.as_bytes()))?;
    let points = validation.points();
    let names: Vec<&str> = validation.cases.iter().map(|c| c.name.as_str()).collect();
    let plot = ValidationPlot {
        series_names: &names,
        points: &points,
    };
    std::fs::create_dir_all(out.path_of("img")).map_err(|source| CaseError::Output {
        path: args.output.out.join("img"),
        action: "create the output folder".into(),
        source,
    })?;
    plots::write_validation(
        &plot,
        &out.path_of("img/validation.png"),
        &out.path_of("img/validation.svg"),
    )
    .context("drawing validation.png")?;
    out.commit()?;
    if !quiet {
        println!(
            "{} runs in {wall_s:.1} s; wrote {}: validation.md, validation.csv, img/validation.png",
            validation.runs.len(),
            args.output.out.display()
        );
    }
    Ok(())
}

/// The command line that makes this page, for its header.
fn command_line(args: &Args) -> String {
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let cases: Vec<String> = args.cases.iter().map(|p| p.display().to_string()).collect();
    format!(
        "stickslip validation {} --out {} --rpm {} --dynamic-ratio {}",
        cases.join(" "),
        args.output.out.display(),
        list(&args.rpm),
        list(&args.dynamic_ratio)
    )
}
