//! `stickslip validation CASE... --out DIR`: the paper's estimates (docs/model.md §6)
//! against what the simulator does, over a sweep of setpoint and dynamic ratio;
//! writes the validation page (docs/validation.md is made by this command, see
//! scripts/validation.sh).

use crate::plots::{self, ValidationPlot, ValidationPoint};
use anyhow::Context;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;
use stickslip::frequency::Response;
use stickslip::metrics::median;
use stickslip::spec::SchemeSpec;
use stickslip::{Analysis, Case, CaseSpec, Metrics, Regime, simulate};
use stickslip_case::CaseError;
use stickslip_case::output::OutputDir;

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

    /// Folder for validation.md, validation.csv and img/ (created if missing).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,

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

    /// No report on stdout; errors are still printed.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A friction ratio in [0, 1].
fn ratio(arg: &str) -> Result<f64, String> {
    match arg.trim().parse::<f64>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("`{arg}`: ratios must be numbers in [0, 1]")),
    }
}

/// A case of the sweep, as loaded.
struct SweepCase {
    /// Short name: the file stem.
    name: String,
    /// The file as given.
    file: String,
    title: String,
    spec: CaseSpec,
    /// First resonance of the string \[Hz\] (independent of rpm and f_rat).
    first_resonance_hz: Option<f64>,
}

/// One run: the prediction and what the simulation showed.
struct Run {
    case: usize,
    rpm: f64,
    dynamic_ratio: f64,
    duration_s: f64,
    analysis: Analysis,
    metrics: Metrics,
    /// For a run the analysis expects in stick-slip but that rotates steadily: whether
    /// the characteristic scheme (no numerical diffusion) finds stick-slip.
    characteristic_stick_slip: Option<bool>,
}

impl Run {
    fn predicted_period_s(&self) -> Option<f64> {
        self.analysis.predicted_period_s
    }
    /// Simulated over predicted period, for runs in stick-slip.
    fn period_ratio(&self) -> Option<f64> {
        self.metrics
            .stick_slip
            .then_some(())
            .and(self.metrics.period_events_s)
            .zip(self.predicted_period_s())
            .map(|(s, p)| s / p)
    }
    /// Simulated over predicted amplitude (motor torque max − min), in stick-slip.
    fn amplitude_ratio(&self) -> Option<f64> {
        (self.metrics.stick_slip && self.analysis.torque_amplitude_nm > 0.0)
            .then(|| self.metrics.motor_torque_amplitude_nm / self.analysis.torque_amplitude_nm)
    }
    /// (simulated − eq. 39 amplitude) / τ̄_m, in stick-slip.
    fn amplitude_miss(&self) -> Option<f64> {
        let a = &self.analysis;
        (self.metrics.stick_slip && a.break_off_torque_nm > 0.0).then(|| {
            (self.metrics.motor_torque_amplitude_nm - a.torque_amplitude_nm) / a.break_off_torque_nm
        })
    }
    /// (simulated − eq. 30 minimum) / τ̄_m, in stick-slip.
    fn minimum_miss(&self) -> Option<f64> {
        let a = &self.analysis;
        (self.metrics.stick_slip && a.break_off_torque_nm > 0.0)
            .then(|| (self.metrics.motor_torque_min_nm - a.min_torque_nm) / a.break_off_torque_nm)
    }
    /// The analysis expects stick-slip and the simulation rotates steadily.
    fn missed(&self) -> bool {
        self.analysis.regime != Regime::NoStickSlip && !self.metrics.stick_slip
    }
    /// Largest motor torque over the break-off torque, in stick-slip.
    fn peak_ratio(&self) -> Option<f64> {
        self.metrics
            .stick_slip
            .then(|| self.metrics.motor_torque_max_nm / self.analysis.break_off_torque_nm)
    }
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut cases = Vec::with_capacity(args.cases.len());
    for path in &args.cases {
        let loaded = stickslip_case::load(path, &[])?;
        cases.push(SweepCase {
            name: path.file_stem().map_or_else(
                || path.display().to_string(),
                |s| s.to_string_lossy().into(),
            ),
            file: path.display().to_string(),
            title: loaded.case.title.clone(),
            first_resonance_hz: Response::new(&loaded.case.model).first_resonance_hz(),
            spec: loaded.spec,
        });
    }
    // The output folder is made (and tried) before the runs, not after them.
    let inputs: Vec<&Path> = args.cases.iter().map(PathBuf::as_path).collect();
    let out = OutputDir::create(&args.out, "validation", &inputs)?;
    let mut jobs = vec![];
    for case in 0..cases.len() {
        for &rpm in &args.rpm {
            for &dynamic_ratio in &args.dynamic_ratio {
                jobs.push(Job {
                    case,
                    rpm,
                    dynamic_ratio,
                    scheme: None,
                });
            }
        }
    }
    let start = Instant::now();
    let mut runs = run_all(&cases, &jobs, args.jobs, args.quiet)?;
    // Where the analysis expects stick-slip and the case's scheme finds none: again
    // without numerical diffusion.
    let missed: Vec<usize> = (0..runs.len()).filter(|&i| runs[i].missed()).collect();
    let recheck: Vec<Job> = missed
        .iter()
        .map(|&i| Job {
            scheme: Some(SchemeSpec::Characteristic),
            ..jobs[i]
        })
        .collect();
    let rechecked = run_all(&cases, &recheck, args.jobs, args.quiet)?;
    for (&i, r) in missed.iter().zip(&rechecked) {
        runs[i].characteristic_stick_slip = Some(r.metrics.stick_slip);
    }
    let wall_s = start.elapsed().as_secs_f64();

    let command = command_line(args);
    let page = page(&cases, &runs, &command);
    out.write("validation.md", |w| w.write_all(page.as_bytes()))?;
    let table = csv(&cases, &runs);
    out.write("validation.csv", |w| w.write_all(table.as_bytes()))?;
    let points: Vec<ValidationPoint> = runs
        .iter()
        .filter_map(|r| {
            Some(ValidationPoint {
                series: r.case,
                stick_dominated: r.analysis.regime == Regime::StickDominated,
                predicted_period_s: r.predicted_period_s()?,
                simulated_period_s: r.metrics.period_events_s.filter(|_| r.metrics.stick_slip)?,
                predicted_amplitude_nm: r.analysis.torque_amplitude_nm,
                simulated_amplitude_nm: r.metrics.motor_torque_amplitude_nm,
            })
        })
        .collect();
    let names: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
    let plot = ValidationPlot {
        series_names: &names,
        points: &points,
    };
    std::fs::create_dir_all(out.path_of("img")).map_err(|source| CaseError::Output {
        path: args.out.join("img"),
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
    if !args.quiet {
        println!(
            "{} runs in {wall_s:.1} s; wrote {}: validation.md, validation.csv, img/validation.png",
            runs.len(),
            args.out.display()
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
        args.out.display(),
        list(&args.rpm),
        list(&args.dynamic_ratio)
    )
}

/// One simulation to do.
#[derive(Debug, Clone, Copy)]
struct Job {
    case: usize,
    rpm: f64,
    dynamic_ratio: f64,
    /// Replace the case's scheme.
    scheme: Option<SchemeSpec>,
}

/// Simulate every job on `threads` threads.
fn run_all(
    cases: &[SweepCase],
    jobs: &[Job],
    threads: Option<usize>,
    quiet: bool,
) -> anyhow::Result<Vec<Run>> {
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, jobs.len().max(1));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<anyhow::Result<Run>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&Job {
                        case,
                        rpm,
                        dynamic_ratio: f,
                        scheme,
                    }) = jobs.get(i)
                    else {
                        break;
                    };
                    let result = one_run(&cases[case], case, rpm, f, scheme);
                    if !quiet && let Ok(r) = &result {
                        eprintln!(
                            "  {:<24} {rpm:>6} rpm  f_rat {f:.2}  {:>5.0} s simulated",
                            cases[case].name, r.duration_s
                        );
                    }
                    if let Ok(mut slots) = results.lock() {
                        slots[i] = Some(result);
                    }
                }
            });
        }
    });
    let slots = results
        .into_inner()
        .map_err(|_| anyhow::anyhow!("a simulation thread panicked"))?;
    slots
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(anyhow::anyhow!("a run was not done"))))
        .collect()
}

/// The analysis and one simulation at `rpm` and `f_rat`, long enough for eight
/// predicted periods in the second half of the run.
fn one_run(
    case: &SweepCase,
    index: usize,
    rpm: f64,
    f_rat: f64,
    scheme: Option<SchemeSpec>,
) -> anyhow::Result<Run> {
    let context = || format!("{} at {rpm} rpm, f_rat {f_rat}", case.file);
    let mut spec = case.spec.clone();
    if let Some(scheme) = scheme {
        spec.simulation.scheme = scheme;
    }
    spec.top_drive.setpoint_rpm = Some(rpm);
    spec.top_drive.setpoint_schedule = None;
    spec.friction.dynamic_ratio = f_rat;
    let analysis = Analysis::new(&Case::new(&spec).with_context(context)?.model);
    let t_p = analysis.predicted_period_s.unwrap_or(10.0);
    spec.simulation.duration_s = spec.simulation.duration_s.max((30.0 + 16.0 * t_p).ceil());
    spec.simulation.profile_times_s.clear();
    let sim_case = Case::new(&spec).with_context(context)?;
    let output = simulate(&sim_case).with_context(context)?;
    let metrics = Metrics::new(&output.trend).with_context(context)?;
    Ok(Run {
        case: index,
        rpm,
        dynamic_ratio: f_rat,
        duration_s: spec.simulation.duration_s,
        analysis,
        metrics,
        characteristic_stick_slip: None,
    })
}

/// Median and range of `v`; `None` if empty.
fn spread(mut v: Vec<f64>) -> Option<(f64, f64, f64)> {
    v.sort_by(f64::total_cmp);
    Some((median(&v)?, *v.first()?, *v.last()?))
}

/// "median 0.80 (0.72 to 0.88, 40 runs)".
fn describe(v: Vec<f64>) -> String {
    let n = v.len();
    match spread(v) {
        Some((m, lo, hi)) => format!("median {m:.2} ({lo:.2} to {hi:.2}, {n} runs)"),
        None => "no runs".into(),
    }
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.decimals$}"))
}

/// The page.
fn page(cases: &[SweepCase], runs: &[Run], command: &str) -> String {
    let mut s = String::new();
    let rechecks = runs
        .iter()
        .filter(|r| r.characteristic_stick_slip.is_some())
        .count();
    let _ = writeln!(
        s,
        "# Validation: the paper's estimates against the simulator\n\n\
         <!-- Generated by scripts/validation.sh; do not edit by hand. -->\n\n\
         Generated by `{command}` (stickslip {}; {} runs and {rechecks} re-runs).\n",
        env!("CARGO_PKG_VERSION"),
        runs.len()
    );
    let _ = writeln!(
        s,
        "**Predicted** is `stickslip analyze` (docs/model.md §6, paper section 4): the \
         break-off torque τ̄_m (eq. 27), the torque amplitude Δτ_m = 2 (1 − f_rat) τ̄_m \
         (eq. 39), the period t_p = t_bu + t_fp (eq. 35) with the build-up time t_bu \
         (eqs. 33-34) and the fundamental period t_fp of the string clamped at the top \
         and free at the bit (docs/model.md §7), and the regime (eqs. 36-37).\n\n\
         **Simulated** is `stickslip simulate` on the same case with the setpoint and the \
         dynamic ratio f_rat of the sweep, run long enough for eight predicted periods \
         in its second half, where the metrics are taken (`stickslip::metrics`): the \
         string is *in stick-slip* when the bit comes to rest (below 5 % of the mean \
         top-drive speed for at least 0.3 s) after a slip (above 50 %) at least twice and \
         is still doing so at the end; the period is the median interval between the \
         bit's arrivals at rest (the autocorrelation of the surface torque is given \
         beside it); the amplitude is the motor torque's max − min.\n"
    );
    findings(&mut s, cases, runs);
    let _ = writeln!(
        s,
        "![Simulated against predicted period and amplitude](img/validation.png)\n\n\
         Runs in stick-slip only; the dashed line is equality. Data: \
         [validation.csv](validation.csv).\n"
    );
    for (k, case) in cases.iter().enumerate() {
        table(&mut s, case, runs.iter().filter(|r| r.case == k));
    }
    s
}

/// The findings, each with the numbers it rests on.
fn findings(s: &mut String, cases: &[SweepCase], runs: &[Run]) {
    let _ = writeln!(s, "## Findings\n");
    summary(s, runs);
    // Fundamental period and Fig. 8.
    let resonances: Vec<String> = cases
        .iter()
        .filter_map(|c| {
            let f = c.first_resonance_hz?;
            Some(format!("{} {f:.4} Hz, t_fp = {:.2} s", c.name, 1.0 / f))
        })
        .collect();
    let _ = writeln!(
        s,
        "- **Fundamental period.** First resonance of the string clamped at the top, \
         free at the bit: {} (paper Fig. 8 for Well A: 0.22 Hz, 4.5 s).",
        resonances.join("; ")
    );
    let ringing: Vec<f64> = runs
        .iter()
        .filter(|r| !r.metrics.stick_slip && r.analysis.regime == Regime::NoStickSlip)
        .filter_map(|r| {
            Some(r.metrics.period_autocorrelation_s? / r.analysis.fundamental_period_s?)
        })
        .collect();
    if !ringing.is_empty() {
        let _ = writeln!(
            s,
            "  With f_rat = 1 there is no stick-slip and the start-up transient rings \
             down at the fundamental period: surface-torque period / t_fp {}. This part \
             of the estimate holds.",
            describe(ringing)
        );
    }
    // Period.
    let ratios = |regime: Option<Regime>| -> Vec<f64> {
        runs.iter()
            .filter(|r| regime.is_none_or(|g| r.analysis.regime == g))
            .filter_map(Run::period_ratio)
            .collect()
    };
    let all = ratios(None);
    let shorter = all.iter().filter(|&&x| x < 1.0).count();
    let _ = writeln!(
        s,
        "- **Period.** In stick-slip the simulated period over eq. 35 is {}; it is \
         shorter than eq. 35 in {shorter} of {} runs, as the paper says (\"actual \
         observed period of oscillations will be slightly lower than this \
         approximation\"). Stick-dominated runs: {}; inertia-dominated runs: {}.",
        describe(all.clone()),
        all.len(),
        describe(ratios(Some(Regime::StickDominated))),
        describe(ratios(Some(Regime::InertiaDominated))),
    );
    let buildup: Vec<f64> = runs
        .iter()
        .filter(|r| r.period_ratio().is_some())
        .filter_map(|r| {
            let a = &r.analysis;
            Some((r.metrics.period_events_s? - a.fundamental_period_s?) / a.buildup_time_s?)
        })
        .filter(|x| x.is_finite())
        .collect();
    let _ = writeln!(
        s,
        "  Read as t_fp plus a build-up, the simulated build-up (period − t_fp) over \
         eq. 34's t_bu is {}: the string breaks free before the whole break-off \
         profile is reached and does not swing all the way back (the paper's \
         explanation).",
        describe(buildup)
    );
    // Amplitude and peak torque, by setpoint.
    let mut rpms: Vec<f64> = runs.iter().map(|r| r.rpm).collect();
    rpms.sort_by(f64::total_cmp);
    rpms.dedup();
    let _ = writeln!(
        s,
        "- **Amplitude, peak and minimum torque**, in stick-slip, by setpoint: the motor \
         torque's max − min over eq. 39's Δτ_m and its miss in units of the break-off \
         torque τ̄_m, its maximum over τ̄_m (eq. 27 as the peak of the cycle), and the \
         miss of its minimum against eq. 30 in units of τ̄_m:\n\n\
         | setpoint (rpm) | amplitude / eq. 39 | (amplitude − eq. 39) / τ̄_m | max / τ̄_m | \
         (min − eq. 30) / τ̄_m |\n|---:|---|---|---|---|"
    );
    let by_rpm = |rpm: f64, f: fn(&Run) -> Option<f64>| -> Vec<f64> {
        runs.iter().filter(|r| r.rpm == rpm).filter_map(f).collect()
    };
    for &rpm in &rpms {
        let _ = writeln!(
            s,
            "| {rpm} | {} | {} | {} | {} |",
            describe(by_rpm(rpm, Run::amplitude_ratio)),
            describe(by_rpm(rpm, Run::amplitude_miss)),
            describe(by_rpm(rpm, Run::peak_ratio)),
            describe(by_rpm(rpm, Run::minimum_miss)),
        );
    }
    let peaks: Vec<(f64, f64)> = rpms
        .iter()
        .filter_map(|&rpm| Some((rpm, spread(by_rpm(rpm, Run::peak_ratio))?.0)))
        .collect();
    if let (Some(&(lo_rpm, lo)), Some(&(hi_rpm, hi))) = (peaks.first(), peaks.last()) {
        let rising = peaks.windows(2).all(|w| w[1].1 >= w[0].1);
        let amp = |rpm: f64| spread(by_rpm(rpm, Run::amplitude_miss)).map_or(0.0, |x| x.0);
        let _ = writeln!(
            s,
            "\n  At {lo_rpm} rpm the cycle's peak motor torque is the break-off torque to \
             within a median {:.0} % and the swing misses eq. 39 by a median {:+.2} τ̄_m; \
             at {hi_rpm} rpm the peak is {:.0} % above τ̄_m and the swing misses by \
             {:+.2} τ̄_m.{}",
            100.0 * (lo - 1.0).abs(),
            amp(lo_rpm),
            100.0 * (hi - 1.0),
            amp(hi_rpm),
            if rising {
                " The faster the top drive, the further the torque overshoots the \
                 break-off torque as the string lets go (the top drive's inertia and \
                 controller are not in the estimate), and the more eq. 39 \
                 underestimates the swing."
            } else {
                ""
            }
        );
    }
    // Where the estimate says stick-slip and the simulator does not.
    let missed: Vec<&Run> = runs.iter().filter(|r| r.missed()).collect();
    let predicted = runs
        .iter()
        .filter(|r| r.analysis.regime != Regime::NoStickSlip)
        .count();
    let list = |rs: &[&Run]| {
        rs.iter()
            .map(|r| {
                format!(
                    "{} {} rpm f_rat {}",
                    cases[r.case].name, r.rpm, r.dynamic_ratio
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let flipped: Vec<&Run> = missed
        .iter()
        .copied()
        .filter(|r| r.characteristic_stick_slip == Some(true))
        .collect();
    let _ = writeln!(
        s,
        "- **Whether there is stick-slip.** The estimate expects stick-slip whenever \
         f_rat < 1; the simulator settles into steady rotation instead in {} of those \
         {predicted} runs{}.",
        missed.len(),
        if missed.is_empty() {
            String::new()
        } else {
            format!(" ({})", list(&missed))
        }
    );
    if !missed.is_empty() {
        let _ = writeln!(
            s,
            "  Run again with the `characteristic` scheme (no numerical diffusion, \
             docs/numerics.md), {} of these {} show stick-slip after all{}: near the \
             boundary, whether the string settles into stick-slip or steady rotation \
             depends on the numerics (docs/numerics.md finds Well A at 60 rpm \
             sensitive in the same way). The paper's Fig. 10 shows the limit cycle disappearing between \
             f_rat = 0.7 and 1 at 60 rpm; the estimates say nothing about where.\n",
            flipped.len(),
            missed.len(),
            if flipped.is_empty() {
                String::new()
            } else {
                format!(" ({})", list(&flipped))
            }
        );
    }
}

/// The findings in a few sentences, from the same figures as the bullets below.
fn summary(s: &mut String, runs: &[Run]) {
    let mid = |v: Vec<f64>| spread(v).map(|x| x.0);
    let pct = |v: Option<f64>| v.map_or_else(|| "-".into(), |v| format!("{:.0} %", 100.0 * v));
    let ringing = mid(runs
        .iter()
        .filter(|r| !r.metrics.stick_slip && r.analysis.regime == Regime::NoStickSlip)
        .filter_map(|r| {
            Some(r.metrics.period_autocorrelation_s? / r.analysis.fundamental_period_s?)
        })
        .collect());
    let periods = spread(runs.iter().filter_map(Run::period_ratio).collect());
    let mut rpms: Vec<f64> = runs.iter().map(|r| r.rpm).collect();
    rpms.sort_by(f64::total_cmp);
    rpms.dedup();
    let at = |rpm: f64, f: fn(&Run) -> Option<f64>| {
        mid(runs.iter().filter(|r| r.rpm == rpm).filter_map(f).collect())
    };
    let missed = runs.iter().filter(|r| r.missed()).count();
    let predicted = runs
        .iter()
        .filter(|r| r.analysis.regime != Regime::NoStickSlip)
        .count();
    let _ = write!(s, "In short: ");
    if let Some(r) = ringing {
        let _ = write!(
            s,
            "the fundamental period holds (the free string rings at {:.2} t_fp). ",
            r
        );
    }
    if let Some((m, lo, hi)) = periods {
        let (verb, side) = if m < 1.0 {
            ("overestimates", "shorter")
        } else {
            ("underestimates", "longer")
        };
        let _ = write!(
            s,
            "Eq. 35 {verb} the stick-slip period: the simulated period is {} {side} \
             in the median (ratio {lo:.2} to {hi:.2}). ",
            pct(Some((1.0 - m).abs())),
        );
    }
    if let (Some(&lo), Some(&hi)) = (rpms.first(), rpms.last()) {
        let _ = write!(
            s,
            "The break-off torque is the cycle's peak motor torque to {} at {lo} rpm \
             but is exceeded by {} at {hi} rpm, and eq. 39's amplitude misses by a \
             median {:+.2} τ̄_m at {lo} rpm and {:+.2} τ̄_m at {hi} rpm. ",
            pct(at(lo, Run::peak_ratio).map(|x| (x - 1.0).abs())),
            pct(at(hi, Run::peak_ratio).map(|x| x - 1.0)),
            at(lo, Run::amplitude_miss).unwrap_or(f64::NAN),
            at(hi, Run::amplitude_miss).unwrap_or(f64::NAN),
        );
    }
    let _ = writeln!(
        s,
        "Whether there is stick-slip at all is not predicted: {missed} of the {predicted} \
         runs the analysis expects in stick-slip rotate steadily.\n"
    );
}

/// One table: a row per run of `case`.
fn table<'a>(s: &mut String, case: &SweepCase, runs: impl Iterator<Item = &'a Run>) {
    let _ = writeln!(
        s,
        "## {}\n\n`{}`: {}\n\n\
         | rpm | f_rat | regime | t_bu (s) | t_fp (s) | t_p eq. 35 (s) | stick-slip | \
         period, events (s) | period, autocorr. (s) | sim / eq. 35 | Δτ eq. 39 (kN m) | \
         Δτ sim (kN m) | max / τ̄_m | stuck |\n\
         |---:|---:|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|",
        case.name, case.file, case.title
    );
    for r in runs {
        let a = &r.analysis;
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "| {} | {:.2} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1} | {:.1} | {} | {:.0} % |",
            r.rpm,
            r.dynamic_ratio,
            a.regime,
            opt(a.buildup_time_s, 2),
            opt(a.fundamental_period_s, 2),
            opt(a.predicted_period_s, 2),
            match (m.stick_slip, r.characteristic_stick_slip) {
                (true, _) => "yes",
                (false, Some(true)) => "no (yes with characteristic)",
                (false, _) => "no",
            },
            opt(m.period_events_s.filter(|_| m.stick_slip), 2),
            opt(m.period_autocorrelation_s, 2),
            opt(r.period_ratio(), 2),
            a.torque_amplitude_nm / 1e3,
            m.motor_torque_amplitude_nm / 1e3,
            opt(r.peak_ratio(), 2),
            100.0 * m.stuck_fraction,
        );
    }
    let _ = writeln!(s);
}

/// validation.csv: one row per run.
fn csv(cases: &[SweepCase], runs: &[Run]) -> String {
    let mut s = String::from(
        "case,rpm,dynamic_ratio,duration_s,regime,break_off_torque_nm,min_torque_nm,\
         torque_amplitude_nm,buildup_time_s,fundamental_period_s,predicted_period_s,\
         stick_slip,period_events_s,period_autocorrelation_s,motor_torque_max_nm,\
         motor_torque_min_nm,motor_torque_amplitude_nm,stuck_fraction,severity\n",
    );
    let o = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v:.6}"));
    for r in runs {
        let a = &r.analysis;
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{:.3},{:.3},{:.3},{},{},{},{},{},{},{:.3},{:.3},{:.3},{:.6},{}",
            cases[r.case].name,
            r.rpm,
            r.dynamic_ratio,
            r.duration_s,
            a.regime,
            a.break_off_torque_nm,
            a.min_torque_nm,
            a.torque_amplitude_nm,
            o(a.buildup_time_s),
            o(a.fundamental_period_s),
            o(a.predicted_period_s),
            m.stick_slip,
            o(m.period_events_s),
            o(m.period_autocorrelation_s),
            m.motor_torque_max_nm,
            m.motor_torque_min_nm,
            m.motor_torque_amplitude_nm,
            m.stuck_fraction,
            o(m.severity),
        );
    }
    s
}
