//! The validation of the paper's estimates (docs/model.md §6) against the simulator,
//! over a sweep of setpoint and dynamic ratio: for every case, setpoint and dynamic
//! ratio the analysis of `stickslip analyze` (period eq. 35, amplitude eq. 39,
//! break-off torque eq. 27, regime eqs. 36-37), then a simulation long enough for
//! eight predicted periods in its second half, and the metrics over that half.
//! Where the analysis expects stick-slip and the case's scheme finds none, the run is
//! done again with the characteristic scheme (no numerical diffusion).
//!
//! [`Validation::page`] writes the comparison as Markdown (docs/validation.md is
//! made from it by `stickslip validation`, see scripts/validation.sh),
//! [`Validation::csv`] as a table; [`Validation::points`] are what the plot shows.

use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use stickslip::frequency::Response;
use stickslip::metrics::{MetricsError, median};
use stickslip::spec::SchemeSpec;
use stickslip::{Analysis, Case, CaseSpec, Metrics, ModelError, Regime, simulate};
use stickslip_case::LoadedCase;

/// A case of the validation.
#[derive(Debug, Clone)]
pub struct ValidationCase {
    /// Short name: the file stem.
    pub name: String,
    /// The file as given.
    pub file: String,
    /// The case's title.
    pub title: String,
    /// The case as resolved; its setpoint and dynamic ratio are replaced by those of
    /// the sweep, its simulation settings (cells, scheme) kept.
    pub spec: CaseSpec,
    /// First resonance of the string \[Hz\] (independent of rpm and f_rat).
    pub first_resonance_hz: Option<f64>,
}

impl ValidationCase {
    /// The case of `loaded`, read from `path`.
    pub fn new(path: &Path, loaded: LoadedCase) -> Self {
        Self {
            name: path.file_stem().map_or_else(
                || path.display().to_string(),
                |s| s.to_string_lossy().into(),
            ),
            file: path.display().to_string(),
            title: loaded.case.title.clone(),
            first_resonance_hz: Response::new(&loaded.case.model).first_resonance_hz(),
            spec: loaded.spec,
        }
    }
}

/// One run of the validation: the prediction and what the simulation showed.
#[derive(Debug, Clone)]
pub struct Run {
    /// Index of its case.
    pub case: usize,
    /// Setpoint \[rpm\].
    pub rpm: f64,
    /// Dynamic ratio f_rat.
    pub dynamic_ratio: f64,
    /// Simulated time \[s\].
    pub duration_s: f64,
    /// The paper's estimates.
    pub analysis: Analysis,
    /// The metrics of the second half of the run.
    pub metrics: Metrics,
    /// For a run the analysis expects in stick-slip but that rotates steadily: whether
    /// the characteristic scheme (no numerical diffusion) finds stick-slip.
    pub characteristic_stick_slip: Option<bool>,
}

impl Run {
    fn predicted_period_s(&self) -> Option<f64> {
        self.analysis.predicted_period_s
    }
    /// Simulated over predicted period, for runs in stick-slip.
    pub fn period_ratio(&self) -> Option<f64> {
        self.metrics
            .stick_slip
            .then_some(())
            .and(self.metrics.period_events_s)
            .zip(self.predicted_period_s())
            .map(|(s, p)| s / p)
    }
    /// Simulated over predicted amplitude (motor torque max − min), in stick-slip.
    pub fn amplitude_ratio(&self) -> Option<f64> {
        (self.metrics.stick_slip && self.analysis.torque_amplitude_nm > 0.0)
            .then(|| self.metrics.motor_torque_amplitude_nm / self.analysis.torque_amplitude_nm)
    }
    /// (simulated − eq. 39 amplitude) / τ̄_m, in stick-slip.
    pub fn amplitude_miss(&self) -> Option<f64> {
        let a = &self.analysis;
        (self.metrics.stick_slip && a.break_off_torque_nm > 0.0).then(|| {
            (self.metrics.motor_torque_amplitude_nm - a.torque_amplitude_nm) / a.break_off_torque_nm
        })
    }
    /// (simulated − eq. 30 minimum) / τ̄_m, in stick-slip.
    pub fn minimum_miss(&self) -> Option<f64> {
        let a = &self.analysis;
        (self.metrics.stick_slip && a.break_off_torque_nm > 0.0)
            .then(|| (self.metrics.motor_torque_min_nm - a.min_torque_nm) / a.break_off_torque_nm)
    }
    /// The analysis expects stick-slip and the simulation rotates steadily.
    pub fn missed(&self) -> bool {
        self.analysis.regime != Regime::NoStickSlip && !self.metrics.stick_slip
    }
    /// Largest motor torque over the break-off torque, in stick-slip.
    pub fn peak_ratio(&self) -> Option<f64> {
        self.metrics
            .stick_slip
            .then(|| self.metrics.motor_torque_max_nm / self.analysis.break_off_torque_nm)
    }
}

/// One simulation to do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Job {
    /// Index of the case.
    pub case: usize,
    /// Setpoint \[rpm\].
    pub rpm: f64,
    /// Dynamic ratio f_rat.
    pub dynamic_ratio: f64,
    /// Replace the case's scheme.
    pub scheme: Option<SchemeSpec>,
}

/// A run of the validation that could not be done.
#[derive(Debug, thiserror::Error)]
#[error("{file} at {rpm} rpm, f_rat {dynamic_ratio}")]
pub struct RunError {
    /// The case file.
    pub file: String,
    /// Setpoint \[rpm\].
    pub rpm: f64,
    /// Dynamic ratio.
    pub dynamic_ratio: f64,
    /// What failed.
    #[source]
    pub source: RunFailure,
}

/// What failed in a [`RunError`].
#[derive(Debug, thiserror::Error)]
pub enum RunFailure {
    /// The case with the sweep's values is refused, or its simulation failed.
    #[error(transparent)]
    Model(Box<ModelError>),
    /// The trend holds no metrics.
    #[error(transparent)]
    Metrics(Box<MetricsError>),
}

/// The validation: its cases and the runs done.
#[derive(Debug, Clone)]
pub struct Validation {
    /// The cases.
    pub cases: Vec<ValidationCase>,
    /// The runs, in the order of [`Validation::jobs`].
    pub runs: Vec<Run>,
}

impl Validation {
    /// Every case at every setpoint of `rpm` and every dynamic ratio of `ratios` (case
    /// slowest, then setpoint).
    pub fn jobs(cases: usize, rpm: &[f64], ratios: &[f64]) -> Vec<Job> {
        let mut jobs = vec![];
        for case in 0..cases {
            for &rpm in rpm {
                for &dynamic_ratio in ratios {
                    jobs.push(Job {
                        case,
                        rpm,
                        dynamic_ratio,
                        scheme: None,
                    });
                }
            }
        }
        jobs
    }

    /// Do the validation of `cases` over `rpm` × `ratios` in parallel on the current
    /// rayon pool (the caller's `pool.install`), then the re-runs with the
    /// characteristic scheme; `on_run` is called with each run as it finishes.
    pub fn run(
        cases: Vec<ValidationCase>,
        rpm: &[f64],
        ratios: &[f64],
        on_run: &(dyn Fn(&ValidationCase, &Run) + Sync),
    ) -> Result<Self, RunError> {
        let jobs = Self::jobs(cases.len(), rpm, ratios);
        let mut runs = run_all(&cases, &jobs, on_run)?;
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
        let rechecked = run_all(&cases, &recheck, on_run)?;
        for (&i, r) in missed.iter().zip(&rechecked) {
            runs[i].characteristic_stick_slip = Some(r.metrics.stick_slip);
        }
        Ok(Self { cases, runs })
    }

    /// The Markdown page; `command` is the command line that made it, for its header.
    pub fn page(&self, command: &str) -> String {
        page(&self.cases, &self.runs, command)
    }

    /// `validation.csv`: one row per run.
    pub fn csv(&self) -> String {
        csv(&self.cases, &self.runs)
    }

    /// The runs in stick-slip with a predicted and a simulated period, for the plot.
    pub fn points(&self) -> Vec<ValidationPoint> {
        self.runs
            .iter()
            .filter_map(|r| {
                Some(ValidationPoint {
                    series: r.case,
                    stick_dominated: r.analysis.regime == Regime::StickDominated,
                    predicted_period_s: r.predicted_period_s()?,
                    simulated_period_s: r
                        .metrics
                        .period_events_s
                        .filter(|_| r.metrics.stick_slip)?,
                    predicted_amplitude_nm: r.analysis.torque_amplitude_nm,
                    simulated_amplitude_nm: r.metrics.motor_torque_amplitude_nm,
                })
            })
            .collect()
    }
}

/// One run in stick-slip, as the validation plot shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationPoint {
    /// Index of its case.
    pub series: usize,
    /// The analysis calls it stick-dominated (else inertia-dominated).
    pub stick_dominated: bool,
    /// Eq. 35 \[s\].
    pub predicted_period_s: f64,
    /// Simulated period \[s\].
    pub simulated_period_s: f64,
    /// Eq. 39 \[N m\].
    pub predicted_amplitude_nm: f64,
    /// Simulated motor torque max − min \[N m\].
    pub simulated_amplitude_nm: f64,
}

/// Simulate every job in parallel, results in the order of `jobs`.
fn run_all(
    cases: &[ValidationCase],
    jobs: &[Job],
    on_run: &(dyn Fn(&ValidationCase, &Run) + Sync),
) -> Result<Vec<Run>, RunError> {
    jobs.par_iter()
        .map(|job| {
            let case = &cases[job.case];
            let run = one_run(case, job)?;
            on_run(case, &run);
            Ok(run)
        })
        .collect()
}

/// The analysis and one simulation of `job`, long enough for eight predicted periods
/// in the second half of the run.
fn one_run(case: &ValidationCase, job: &Job) -> Result<Run, RunError> {
    let fail = |source: RunFailure| RunError {
        file: case.file.clone(),
        rpm: job.rpm,
        dynamic_ratio: job.dynamic_ratio,
        source,
    };
    let mut spec = case.spec.clone();
    if let Some(scheme) = job.scheme {
        spec.simulation.scheme = scheme;
    }
    spec.top_drive.setpoint_rpm = Some(job.rpm);
    spec.top_drive.setpoint_schedule = None;
    spec.friction.dynamic_ratio = job.dynamic_ratio;
    let model = |spec: &CaseSpec| Case::new(spec).map_err(|e| fail(RunFailure::Model(Box::new(e))));
    let analysis = Analysis::new(&model(&spec)?.model);
    let t_p = analysis.predicted_period_s.unwrap_or(10.0);
    spec.simulation.duration_s = spec.simulation.duration_s.max((30.0 + 16.0 * t_p).ceil());
    spec.simulation.profile_times_s.clear();
    let sim_case = model(&spec)?;
    let output = simulate(&sim_case).map_err(|e| fail(RunFailure::Model(Box::new(e))))?;
    let metrics =
        Metrics::new(&output.trend).map_err(|e| fail(RunFailure::Metrics(Box::new(e))))?;
    Ok(Run {
        case: job.case,
        rpm: job.rpm,
        dynamic_ratio: job.dynamic_ratio,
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
fn page(cases: &[ValidationCase], runs: &[Run], command: &str) -> String {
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
fn findings(s: &mut String, cases: &[ValidationCase], runs: &[Run]) {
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
fn table<'a>(s: &mut String, case: &ValidationCase, runs: impl Iterator<Item = &'a Run>) {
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
fn csv(cases: &[ValidationCase], runs: &[Run]) -> String {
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
