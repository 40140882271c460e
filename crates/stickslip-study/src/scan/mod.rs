//! A scan of a rig log: every rotational start-up from rest with the bit off bottom
//! found ([`detect`](mod@detect)), and each fitted at its own bit depth with the friction fit of
//! `stickslip-fit`, in parallel, resumably (`stickslip scan`).
//!
//! * [`Scan::new`] finds the candidates in the log and fingerprints the scan: the case
//!   as resolved, a digest of the log's values, the detection, fit and search
//!   settings and the stickslip version ([`crate::fingerprint`]).
//! * [`Scan::problem`] is the fit problem of one accepted start-up: the base case with
//!   `well.bit_depth_m` replaced by the median bit depth over the record (the string
//!   section without a length fills to surface, so the string follows), validated;
//!   the record cut from the log.
//! * [`Scan::fit`] fits one start-up into a typed [`FitRow`]; [`Scan::fit_parallel`]
//!   fits many on a pool, one start-up per task (each fit's simulations run on the
//!   same pool), handing each row to a callback as it finishes (the CLI appends it to
//!   the table of finished fits, `fits.csv`).
//! * [`Scan::resume`] reads that table back: which start-ups are done, with the checks
//!   of a sweep's resume (a table of another scan is refused; a cut-off last line or
//!   a row that does not match this scan's start-ups is fitted again).
//!
//! No I/O: the log comes in read ([`stickslip_case::log::read`]), tables go out as text.

pub mod detect;
pub mod synthetic;

pub use detect::{Candidate, DetectSettings, Reason, detect};

use crate::fingerprint::{Fingerprint, not_this_study, print_of, words_digest};
use crate::plan::Resume;
use crate::table::complete_len;
use rayon::prelude::*;
use std::io;
use std::path::{Path, PathBuf};
use std::time::Instant;
use stickslip::resources::Estimate;
use stickslip::{Case, CaseSpec};
use stickslip_case::log::RigLog;
use stickslip_case::output::Fixed;
use stickslip_case::{CaseError, Location, csv};
use stickslip_fit::{
    Parameter, Problem, ProblemSettings, SearchProgress, SearchSettings, default_parameters, fit,
    refits,
};

/// Most start-ups one scan fits.
pub const MAX_STARTUPS: usize = 10_000;

/// The fitted parameters, in the order of the table's columns.
pub const PARAMETERS: [Parameter; 3] = [
    Parameter::StaticCoefficient,
    Parameter::DynamicRatio,
    Parameter::ThresholdSpeed,
];

/// Columns of the table of finished fits (`fits.csv`), in order.
pub const FIT_COLUMNS: [&str; 24] = [
    "startup",
    "start_time_s",
    "end_time_s",
    "bit_depth_m",
    "status",
    "static_coefficient",
    "static_coefficient_se",
    "static_coefficient_spread",
    "static_coefficient_refit_uncertainty",
    "dynamic_ratio",
    "dynamic_ratio_se",
    "dynamic_ratio_spread",
    "dynamic_ratio_refit_uncertainty",
    "threshold_speed_rad_s",
    "threshold_speed_rad_s_se",
    "threshold_speed_rad_s_spread",
    "threshold_speed_rad_s_refit_uncertainty",
    "at_bound",
    "not_pinned",
    "rms_error_nm",
    "compared_until_s",
    "simulations",
    "wall_time_s",
    "error",
];

/// The columns of a fit's own cells (what a fitted row writes), in `fits.csv` and
/// `startups.csv`: from the estimates to the simulations.
pub const FIT_CELLS: std::ops::Range<usize> = 5..22;

/// What a scan does besides the case and the log.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanSettings {
    /// How start-ups are found and checked.
    pub detect: DetectSettings,
    /// The log column the bit depth was read from (for the record).
    pub depth_column: String,
    /// The fit problem of each start-up.
    pub problem: ProblemSettings,
    /// The search of each fit.
    pub search: SearchSettings,
    /// Refits of each fit with the record's noise added again, whose scatter is the
    /// estimates' uncertainty ([`stickslip_fit::refits()`]); 0 for none.
    pub refits: usize,
}

impl Default for ScanSettings {
    fn default() -> Self {
        Self {
            detect: DetectSettings::default(),
            depth_column: "bit_depth_m".into(),
            problem: ProblemSettings::default(),
            search: SearchSettings::default(),
            refits: 0,
        }
    }
}

/// Why a scan cannot be set up.
#[derive(Debug, thiserror::Error)]
pub enum ScanError {
    /// A detection setting out of its range.
    #[error("scan setting {0}")]
    Setting(String),
    /// More start-ups than [`MAX_STARTUPS`].
    #[error(
        "the log holds {accepted} start-ups to fit; at most {MAX_STARTUPS} in one scan: \
         scan a part of the log at a time"
    )]
    TooMany {
        /// Start-ups accepted.
        accepted: usize,
    },
    /// The case could not be fingerprinted.
    #[error("fingerprinting the case: {0}")]
    Fingerprint(String),
}

/// One fitted parameter of a start-up.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterFit {
    /// The estimate.
    pub value: f64,
    /// Local standard error (curvature at the optimum); `None` if singular.
    pub local_standard_error: Option<f64>,
    /// Standard deviation over the converged local searches; `None` with fewer than
    /// two.
    pub start_spread: Option<f64>,
    /// The uncertainty from the refits with the record's noise added again
    /// ([`ScanSettings::refits`]); `None` without refits.
    pub refit_uncertainty: Option<f64>,
    /// On a search bound.
    pub at_bound: bool,
    /// Pinned by the record: a local standard error at most a quarter of the value
    /// ([`stickslip_fit::Estimate::pinned`]).
    pub pinned: bool,
}

impl ParameterFit {
    /// The error bar of the friction trend: the refits' uncertainty where there is
    /// one, or else the larger of the local standard error and the spread over the
    /// starts; `None` when none is known.
    pub fn error_bar(&self) -> Option<f64> {
        if let Some(u) = self.refit_uncertainty {
            return Some(u);
        }
        match (self.local_standard_error, self.start_spread) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        }
    }
}

/// What a fit of a start-up found.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// μ, f_rat, ω_c, in the order of [`PARAMETERS`].
    pub parameters: [ParameterFit; 3],
    /// The fit's objective at the estimates (RMS torque error over the windows) \[N m\].
    pub rms_error_nm: f64,
    /// Where the fit cut the windows, because the model stops predicting the record
    /// there (log time) \[s\]; `None` when it compared them whole
    /// ([`stickslip_fit::FitResult::compared_until_s`]).
    pub compared_until_s: Option<f64>,
    /// Simulations the fit ran, and its refits.
    pub simulations: usize,
    /// What the fit repaired in the record (its speed dropouts,
    /// [`stickslip_fit::Problem::speed_dropouts`]) and why its refits failed, if
    /// they did; empty when nothing. It fills the `reason` cell of a fitted row.
    pub note: String,
}

impl Fitted {
    /// The note as a CSV cell: empty, or quoted.
    fn note_cell(&self) -> String {
        if self.note.is_empty() {
            String::new()
        } else {
            csv::quote(&self.note)
        }
    }

    /// The cells of a fit in `fits.csv` and `startups.csv` (the columns
    /// [`FIT_CELLS`]): per parameter its value, local standard error, spread over the
    /// starts and refits' uncertainty, then the parameters at a
    /// bound, those the record does not pin, the RMS error, where the windows were
    /// cut (empty: not cut) and the simulations.
    fn push_cells(&self, cells: &mut Vec<String>) {
        let sci = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.4e}"));
        for p in &self.parameters {
            cells.push(Fixed(p.value, 6).to_string());
            cells.push(sci(p.local_standard_error));
            cells.push(sci(p.start_spread));
            cells.push(sci(p.refit_uncertainty));
        }
        let names = |which: &dyn Fn(&ParameterFit) -> bool| -> String {
            self.parameters_where(which)
                .map(Parameter::name)
                .collect::<Vec<_>>()
                .join(";")
        };
        cells.push(names(&|p| p.at_bound));
        cells.push(names(&|p| !p.pinned));
        cells.push(Fixed(self.rms_error_nm, 3).to_string());
        cells.push(
            self.compared_until_s
                .map_or(String::new(), |t| Fixed(t, 3).to_string()),
        );
        cells.push(self.simulations.to_string());
    }
}

impl Fitted {
    /// The parameters (in [`PARAMETERS`] order) whose fit satisfies `which`: e.g.
    /// those the record does not pin, `|p| !p.pinned`.
    pub fn parameters_where<'s>(
        &'s self,
        which: &'s dyn Fn(&ParameterFit) -> bool,
    ) -> impl Iterator<Item = Parameter> + 's {
        PARAMETERS
            .iter()
            .zip(&self.parameters)
            .filter(move |(_, p)| which(p))
            .map(|(&q, _)| q)
    }

    /// The estimates, in the order of [`PARAMETERS`].
    pub fn values(&self) -> [f64; 3] {
        [
            self.parameters[0].value,
            self.parameters[1].value,
            self.parameters[2].value,
        ]
    }
}

/// A fitted start-up, or why the fit refused or failed.
#[derive(Debug, Clone, PartialEq)]
// At most MAX_STARTUPS rows of about 250 bytes: no need to box the fit.
#[allow(clippy::large_enum_variant)]
pub enum FitOutcome {
    /// Fitted.
    Fitted(Fitted),
    /// The case at the start-up's depth is invalid, the fit refused the record, or the
    /// search failed (one line).
    Failed(String),
}

/// One finished fit: a row of `fits.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct FitRow {
    /// The candidate's index ([`Candidate::index`]).
    pub startup: usize,
    /// The record's first time \[s\].
    pub start_time_s: f64,
    /// The record's last time \[s\].
    pub end_time_s: f64,
    /// The bit depth fitted at \[m\].
    pub bit_depth_m: f64,
    /// The estimates or the error.
    pub outcome: FitOutcome,
    /// Wall time of the fit \[s\].
    pub wall_time_s: f64,
}

impl FitRow {
    /// The fit, when it succeeded.
    pub fn fitted(&self) -> Option<&Fitted> {
        match &self.outcome {
            FitOutcome::Fitted(f) => Some(f),
            FitOutcome::Failed(_) => None,
        }
    }

    /// `fitted` or `failed`.
    pub fn status(&self) -> &'static str {
        match self.outcome {
            FitOutcome::Fitted(_) => "fitted",
            FitOutcome::Failed(_) => "failed",
        }
    }

    /// The line of `fits.csv` (without its line break); numbers at a fixed precision
    /// per column, so that a line read back and written again is the same text.
    pub fn csv_line(&self) -> String {
        let mut cells = vec![
            self.startup.to_string(),
            Fixed(self.start_time_s, 3).to_string(),
            Fixed(self.end_time_s, 3).to_string(),
            Fixed(self.bit_depth_m, 3).to_string(),
            self.status().to_string(),
        ];
        match &self.outcome {
            FitOutcome::Fitted(f) => {
                f.push_cells(&mut cells);
                cells.push(Fixed(self.wall_time_s, 3).to_string());
                cells.push(f.note_cell());
            }
            FitOutcome::Failed(e) => {
                cells.extend(std::iter::repeat_n(String::new(), FIT_CELLS.len()));
                cells.push(Fixed(self.wall_time_s, 3).to_string());
                cells.push(csv::quote(&e.replace(['\n', '\r'], " ")));
            }
        }
        cells.join(",")
    }

    /// Read a line of `fits.csv`.
    pub fn parse(line: &str) -> Result<Self, String> {
        let cells: Vec<String> = csv::split(line).into_iter().map(csv::unquote).collect();
        if cells.len() != FIT_COLUMNS.len() {
            return Err(format!(
                "{} cells, the header has {}",
                cells.len(),
                FIT_COLUMNS.len()
            ));
        }
        let number = |i: usize| -> Result<f64, String> {
            cells[i]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{} = `{}` is not a number", FIT_COLUMNS[i], cells[i]))
        };
        let optional = |i: usize| -> Result<Option<f64>, String> {
            if cells[i].is_empty() {
                Ok(None)
            } else {
                number(i).map(Some)
            }
        };
        let startup = cells[0]
            .parse::<usize>()
            .map_err(|_| format!("startup = `{}` is not a whole number", cells[0]))?;
        let outcome = match cells[4].as_str() {
            "fitted" => {
                let at_bound: Vec<&str> = cells[17].split(';').collect();
                let not_pinned: Vec<&str> = cells[18].split(';').collect();
                let mut parameters = Vec::with_capacity(3);
                for (k, p) in PARAMETERS.iter().enumerate() {
                    parameters.push(ParameterFit {
                        value: number(5 + 4 * k)?,
                        local_standard_error: optional(6 + 4 * k)?,
                        start_spread: optional(7 + 4 * k)?,
                        refit_uncertainty: optional(8 + 4 * k)?,
                        at_bound: at_bound.contains(&p.name()),
                        pinned: !not_pinned.contains(&p.name()),
                    });
                }
                let simulations = cells[21]
                    .parse::<usize>()
                    .map_err(|_| format!("simulations = `{}` is not a count", cells[21]))?;
                let parameters: [ParameterFit; 3] = parameters
                    .try_into()
                    .map_err(|_| "three parameters".to_string())?;
                FitOutcome::Fitted(Fitted {
                    parameters,
                    rms_error_nm: number(19)?,
                    compared_until_s: optional(20)?,
                    simulations,
                    note: cells[23].clone(),
                })
            }
            "failed" if !cells[23].is_empty() => FitOutcome::Failed(cells[23].clone()),
            "failed" => return Err("a failed fit without its error".into()),
            other => return Err(format!("status `{other}` is not fitted or failed")),
        };
        Ok(Self {
            startup,
            start_time_s: number(1)?,
            end_time_s: number(2)?,
            bit_depth_m: number(3)?,
            outcome,
            wall_time_s: number(22)?,
        })
    }
}

/// The header line of `fits.csv`, without its line break.
pub fn fits_header() -> String {
    FIT_COLUMNS.join(",")
}

/// A scan of one log with one case: the candidates and how each is fitted.
#[derive(Debug, Clone)]
pub struct Scan<'a> {
    case_path: PathBuf,
    spec: CaseSpec,
    log: &'a RigLog,
    settings: ScanSettings,
    candidates: Vec<Candidate>,
    fingerprint: String,
}

impl<'a> Scan<'a> {
    /// Find the start-ups of `log` and fingerprint the scan of them with `spec` (the
    /// case as resolved, from the file `case_path`).
    pub fn new(
        case_path: &Path,
        spec: &CaseSpec,
        log: &'a RigLog,
        settings: ScanSettings,
    ) -> Result<Self, ScanError> {
        settings.detect.validate().map_err(ScanError::Setting)?;
        let candidates = detect(log, &settings.detect);
        let accepted = candidates.iter().filter(|c| c.accepted()).count();
        if accepted > MAX_STARTUPS {
            return Err(ScanError::TooMany { accepted });
        }
        let case = serde_json::to_value(spec).map_err(|e| ScanError::Fingerprint(e.to_string()))?;
        let detect = serde_json::to_value(&settings.detect)
            .map_err(|e| ScanError::Fingerprint(e.to_string()))?;
        let definition = serde_json::json!({
            "case": case,
            "log": { "rows": log.len(), "values": log_digest(log) },
            "detect": detect,
            "depth_column": settings.depth_column,
            "problem": format!("{:?}", settings.problem),
            "search": format!("{:?}", settings.search),
            "refits": settings.refits,
            "version": env!("CARGO_PKG_VERSION"),
        });
        Ok(Self {
            case_path: case_path.to_path_buf(),
            spec: spec.clone(),
            log,
            settings,
            candidates,
            fingerprint: print_of(&definition),
        })
    }

    /// Every candidate, accepted or not, in log order.
    pub fn candidates(&self) -> &[Candidate] {
        &self.candidates
    }

    /// The indices of the accepted candidates.
    pub fn accepted(&self) -> Vec<usize> {
        self.candidates
            .iter()
            .filter(|c| c.accepted())
            .map(|c| c.index)
            .collect()
    }

    /// The log.
    pub fn log(&self) -> &RigLog {
        self.log
    }

    /// The settings.
    pub fn settings(&self) -> &ScanSettings {
        &self.settings
    }

    /// The fingerprint of the scan's definition.
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    /// What is stored beside a new table of this scan (`runs`: the start-ups to fit).
    pub fn fingerprint_file(&self) -> Fingerprint {
        Fingerprint {
            print: self.fingerprint.clone(),
            runs: Some(self.accepted().len()),
        }
    }

    /// The bit depth a candidate is fitted at: the log's median over its record, or
    /// the case's own when the log has no bit depth \[m\].
    pub fn depth_of(&self, c: &Candidate) -> f64 {
        c.bit_depth_m.unwrap_or(self.spec.well.bit_depth_m)
    }

    /// The case at the candidate's bit depth, validated; the error says the depth,
    /// where it comes from and what the case refuses.
    pub fn spec_at(&self, c: &Candidate) -> Result<CaseSpec, String> {
        let mut spec = self.spec.clone();
        spec.well.bit_depth_m = self.depth_of(c);
        Case::new(&spec).map_err(|e| {
            format!(
                "the case {} with well.bit_depth_m = {:.2} (the median of the log's {} over \
                 the start-up) is not valid: {e}",
                self.case_path.display(),
                spec.well.bit_depth_m,
                self.settings.depth_column
            )
        })?;
        Ok(spec)
    }

    /// The fit problem of candidate `c`: its case and its record.
    pub fn problem(&self, c: &Candidate) -> Result<Problem, String> {
        let spec = self.spec_at(c)?;
        let record = self.log.record(c.start_row..c.end_row);
        Problem::new(
            &spec,
            &record,
            &default_parameters(false),
            &self.settings.problem,
        )
        .map_err(|e| format!("the fit refuses the record: {e}"))
    }

    /// The cost of one trial simulation of each of the accepted candidates whose case
    /// and record a fit takes (an invalid one is left out: its fit fails at once).
    pub fn estimates(&self, startups: &[usize]) -> Vec<Estimate> {
        startups
            .par_iter()
            .filter_map(|&i| {
                self.problem(&self.candidates[i])
                    .ok()?
                    .trial_estimate()
                    .ok()
            })
            .collect()
    }

    /// Fit candidate `index` (accepted or not: a rejected one is fitted all the same).
    /// A case or record the fit refuses, or a search that fails, is a failed row with
    /// the reason.
    pub fn fit(&self, index: usize, progress: &(impl Fn(SearchProgress) + Sync)) -> FitRow {
        let c = &self.candidates[index];
        let start = Instant::now();
        let outcome = self.problem(c).and_then(|p| {
            let r = fit(&p, &self.settings.search, progress)
                .map_err(|e| format!("the fit failed: {e}"))?;
            // A refit that fails leaves the fit as it is, without refits, and says so.
            let (refitted, refit_note) = match self.settings.refits {
                0 => (None, None),
                n => match refits(&p, &r, &self.settings.search, n, &|_| {}) {
                    Ok(f) => (Some(f), None),
                    Err(e) => (None, Some(format!("the refits failed: {e}"))),
                },
            };
            let mut parameters = Vec::with_capacity(3);
            for q in PARAMETERS {
                let e = r
                    .estimates
                    .iter()
                    .find(|e| e.parameter == q)
                    .ok_or_else(|| format!("the fit did not estimate {q}"))?;
                parameters.push(ParameterFit {
                    value: e.value,
                    local_standard_error: e.local_standard_error,
                    start_spread: e.start_spread,
                    refit_uncertainty: refitted.as_ref().and_then(|f| {
                        let j = r.estimates.iter().position(|x| x.parameter == q)?;
                        f.uncertainty.get(j).copied()
                    }),
                    at_bound: e.at_bound,
                    pinned: e.pinned,
                });
            }
            Ok(Fitted {
                parameters: parameters
                    .try_into()
                    .map_err(|_| "three parameters".to_string())?,
                rms_error_nm: r.best.objective_nm,
                compared_until_s: r.compared_until_s,
                simulations: r.simulations + refitted.as_ref().map_or(0, |f| f.simulations),
                note: stickslip_fit::report::Warning::of_slow_rotation(&p)
                    .map(|w| w.to_string())
                    .into_iter()
                    .chain(r.misfit.then(|| {
                        format!(
                            "{}; check the case against the well at this depth and the log's \
                             units",
                            stickslip_fit::report::misfit_finding(
                                r.best.objective_nm,
                                r.noise_floor_nm
                            )
                        )
                    }))
                    .chain(
                        stickslip_fit::report::Warning::of_dropouts(p.speed_dropouts())
                            .map(|w| w.to_string()),
                    )
                    .chain(refit_note)
                    .collect::<Vec<_>>()
                    .join("; "),
            })
        });
        FitRow {
            startup: index,
            start_time_s: c.start_time_s,
            end_time_s: c.end_time_s,
            bit_depth_m: self.depth_of(c),
            outcome: match outcome {
                Ok(f) => FitOutcome::Fitted(f),
                Err(e) => FitOutcome::Failed(e),
            },
            wall_time_s: start.elapsed().as_secs_f64(),
        }
    }

    /// Fit `startups` on `pool`, one start-up per task (each fit's simulations on the
    /// same pool), calling `on_row` with each row as it finishes. Stops at the first
    /// error of `on_row`.
    pub fn fit_parallel<E: Send>(
        &self,
        pool: &rayon::ThreadPool,
        startups: &[usize],
        on_row: impl Fn(FitRow) -> Result<(), E> + Sync,
    ) -> Result<(), E> {
        pool.install(|| {
            startups
                .par_iter()
                .try_for_each(|&i| on_row(self.fit(i, &|_| {})))
        })
    }

    /// The start-ups already fitted in an existing table of this scan: `table` is the
    /// text of the file at `path` (`None`: no file), `stored` the fingerprint beside
    /// it. A table with rows and no fingerprint, or another one, is refused (it is of
    /// another scan); a row that is not one of this scan's start-ups, or is corrupt,
    /// or the cut-off last line, is dropped (`rewrite`) and fitted again.
    pub fn resume(
        &self,
        path: &Path,
        table: Option<&str>,
        stored: Option<&Fingerprint>,
    ) -> Result<Resume, CaseError> {
        let Some(text) = table else {
            return Ok(Resume::default());
        };
        let complete = &text[..complete_len(text)];
        let mut lines = complete.lines().enumerate();
        match lines.next() {
            None => return Ok(Resume::default()),
            Some((_, header)) if header == fits_header() => {}
            Some(_) => {
                return Err(CaseError::Record {
                    at: Box::new(Location::file_line(path.to_path_buf(), 1)),
                    message: format!(
                        "not a table of scan fits: the header must be {}",
                        fits_header()
                    ),
                });
            }
        }
        let rows: Vec<(usize, Result<FitRow, String>)> =
            lines.map(|(i, l)| (i + 1, FitRow::parse(l))).collect();
        if rows.iter().any(|(_, r)| r.is_ok()) {
            let stored = stored.map(|f| f.print.as_str());
            if stored != Some(self.fingerprint.as_str()) {
                return Err(not_this_study(
                    path,
                    stored,
                    &self.fingerprint,
                    &crate::fingerprint::Study::SCAN,
                ));
            }
        }
        let mut kept = vec![];
        let mut warnings = vec![];
        for (line, row) in rows {
            let why = match &row {
                Err(e) => Some(e.clone()),
                Ok(r) => match self.candidates.get(r.startup) {
                    None => Some(format!(
                        "start-up {} is not in this scan (it has {})",
                        r.startup,
                        self.candidates.len()
                    )),
                    Some(c) if !c.accepted() => Some(format!(
                        "start-up {} is not accepted by this scan",
                        r.startup
                    )),
                    Some(c)
                        if Fixed(c.start_time_s, 3).to_string()
                            != Fixed(r.start_time_s, 3).to_string() =>
                    {
                        Some(format!(
                            "start-up {} starts at {:.3} s, this scan's at {:.3} s",
                            r.startup, r.start_time_s, c.start_time_s
                        ))
                    }
                    Some(_) if kept.iter().any(|k: &FitRow| k.startup == r.startup) => {
                        Some(format!("start-up {} is in the table twice", r.startup))
                    }
                    Some(_) => None,
                },
            };
            match (why, row) {
                (None, Ok(r)) => kept.push(r),
                (Some(why), _) => warnings.push(format!(
                    "{}, line {line}: {why}; the start-up is fitted again",
                    path.display()
                )),
                (None, Err(_)) => {}
            }
        }
        let cut = complete.len() < text.len();
        if cut {
            warnings.push(format!(
                "{}: its last line is cut off (a fit stopped while it was written); that \
                 start-up is fitted again",
                path.display()
            ));
        }
        let rewrite = (cut || !warnings.is_empty()).then(|| {
            let mut s = fits_header();
            s.push('\n');
            for r in &kept {
                s.push_str(&r.csv_line());
                s.push('\n');
            }
            s
        });
        let mut done: Vec<usize> = kept.iter().map(|r| r.startup).collect();
        done.sort_unstable();
        Ok(Resume {
            done,
            warnings,
            rewrite,
        })
    }

    /// The rows of a table of this scan's fits (its text), by start-up: the rows
    /// [`Scan::resume`] keeps.
    pub fn rows(&self, text: &str) -> Vec<FitRow> {
        let mut rows: Vec<FitRow> = text[..complete_len(text)]
            .lines()
            .skip(1)
            .filter_map(|l| FitRow::parse(l).ok())
            .filter(|r| {
                self.candidates.get(r.startup).is_some_and(|c| {
                    c.accepted()
                        && Fixed(c.start_time_s, 3).to_string()
                            == Fixed(r.start_time_s, 3).to_string()
                })
            })
            .collect();
        rows.sort_by_key(|r| r.startup);
        rows.dedup_by_key(|r| r.startup);
        rows
    }

    /// `startups.csv`: every candidate, in log order, with its status (`fitted`,
    /// `failed` or `rejected`), its times, setpoint and depth, the estimates with
    /// their local standard errors and spread over the starts, the parameters at a
    /// bound and those the record does not pin, and the reason (for a fitted
    /// start-up, what the fit repaired in its record, [`Fitted::note`]).
    pub fn startups_csv(&self, rows: &[FitRow]) -> String {
        let mut s = format!(
            "startup,status,rise_time_s,start_time_s,end_time_s,setpoint_rpm,bit_depth_m,{},reason\n",
            FIT_COLUMNS[FIT_CELLS].join(",")
        );
        for c in &self.candidates {
            let row = rows.iter().find(|r| r.startup == c.index);
            let status = match row {
                Some(r) => r.status(),
                None if c.accepted() => "pending",
                None => "rejected",
            };
            let mut cells = vec![
                c.index.to_string(),
                status.to_string(),
                Fixed(c.rise_time_s, 3).to_string(),
                Fixed(c.start_time_s, 3).to_string(),
                Fixed(c.end_time_s, 3).to_string(),
                Fixed(c.setpoint_rpm, 3).to_string(),
                c.bit_depth_m
                    .map_or(String::new(), |d| Fixed(d, 3).to_string()),
            ];
            match row.and_then(FitRow::fitted) {
                Some(f) => {
                    f.push_cells(&mut cells);
                    cells.push(f.note_cell());
                }
                None => {
                    // The fit's cells (Fitted::push_cells), empty.
                    cells.extend(std::iter::repeat_n(String::new(), FIT_CELLS.len()));
                    let reason = match row.map(|r| &r.outcome) {
                        Some(FitOutcome::Failed(e)) => e.clone(),
                        _ => c.reason_text(),
                    };
                    cells.push(csv::quote(&reason));
                }
            }
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }
}

/// A digest of the log's values: FNV-1a 64 over the little-endian bytes of every
/// value of every channel it has, channel by channel (a missing channel hashes as a
/// marker), so that a changed log (or one read with other columns or units) is
/// another scan.
fn log_digest(log: &RigLog) -> String {
    let channels: [Option<&[f64]>; 7] = [
        Some(&log.time_s),
        Some(&log.top_drive_speed_rad_s),
        Some(&log.torque_nm),
        log.bit_depth_m.as_deref(),
        log.hole_depth_m.as_deref(),
        log.block_position_m.as_deref(),
        log.hook_load_n.as_deref(),
    ];
    let words = channels.iter().flat_map(|c| match c {
        Some(v) => Box::new(std::iter::once(v.len() as u64).chain(v.iter().map(|x| x.to_bits())))
            as Box<dyn Iterator<Item = u64>>,
        None => Box::new(std::iter::once(u64::MAX)),
    });
    format!("fnv1a64:{:016x}", words_digest(words))
}

/// An I/O error of the table of fits as a [`CaseError`] (for the caller).
pub fn table_error(path: &Path, action: &str, source: io::Error) -> CaseError {
    CaseError::Output {
        path: path.to_path_buf(),
        action: format!("{action} the table of scan fits"),
        source,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(startup: usize, failed: bool) -> FitRow {
        FitRow {
            startup,
            start_time_s: 10.0 * startup as f64 + 0.25,
            end_time_s: 10.0 * startup as f64 + 50.5,
            bit_depth_m: 2000.125,
            outcome: if failed {
                FitOutcome::Failed("the fit refuses the record: \"short\", really\nyes".into())
            } else {
                FitOutcome::Fitted(Fitted {
                    parameters: [
                        ParameterFit {
                            value: 0.3125,
                            local_standard_error: Some(1.25e-4),
                            start_spread: None,
                            refit_uncertainty: Some(2.5e-3),
                            at_bound: false,
                            pinned: true,
                        },
                        ParameterFit {
                            value: 0.65,
                            local_standard_error: None,
                            start_spread: Some(0.0125),
                            refit_uncertainty: None,
                            at_bound: true,
                            pinned: true,
                        },
                        ParameterFit {
                            value: 1.5,
                            local_standard_error: Some(2.5e-3),
                            start_spread: Some(0.25),
                            refit_uncertainty: Some(0.125),
                            at_bound: true,
                            pinned: false,
                        },
                    ],
                    rms_error_nm: 412.5,
                    compared_until_s: Some(1234.5),
                    simulations: 640,
                    note: String::new(),
                })
            },
            wall_time_s: 3.5,
        }
    }

    #[test]
    fn a_fit_row_formats_and_parses_back() {
        let r = row(3, false);
        let line = r.csv_line();
        assert_eq!(
            line,
            "3,30.250,80.500,2000.125,fitted,0.312500,1.2500e-4,,2.5000e-3,0.650000,,1.2500e-2,,\
             1.500000,2.5000e-3,2.5000e-1,1.2500e-1,dynamic_ratio;threshold_speed_rad_s,\
             threshold_speed_rad_s,412.500,1234.500,640,3.500,"
        );
        assert_eq!(FitRow::parse(&line).unwrap(), r);
        // A fit that repaired its record says so in the last cell, and reads back.
        let mut noted = r.clone();
        if let FitOutcome::Fitted(f) = &mut noted.outcome {
            f.note = "1 row repaired, \"a\"".into();
        }
        let line = noted.csv_line();
        assert!(
            line.ends_with(",3.500,\"1 row repaired, \"\"a\"\"\""),
            "{line}"
        );
        assert_eq!(FitRow::parse(&line).unwrap(), noted);
        let f = row(4, true);
        let line = f.csv_line();
        assert!(
            line.ends_with(",3.500,\"the fit refuses the record: \"\"short\"\", really yes\""),
            "{line}"
        );
        let back = FitRow::parse(&line).unwrap();
        assert_eq!(back.csv_line(), line);
        assert_eq!(back.status(), "failed");
        for (bad, why) in [
            (line.replacen(",failed,", ",done,", 1), "status `done`"),
            (line.replacen("4,", "x,", 1), "startup = `x`"),
            ("1,2,3".to_string(), "3 cells"),
        ] {
            let e = FitRow::parse(&bad).unwrap_err();
            assert!(e.contains(why), "{e} lacks {why}");
        }
    }

    /// A 10 Hz log with two start-ups from rest to 40 rpm (no friction behind it:
    /// enough for the detection and the table).
    fn two_start_ups() -> RigLog {
        let mut log = RigLog::default();
        for k in 0..2000 {
            let t = k as f64 * 0.1;
            let turning = (10.0..60.0).contains(&t) || (110.0..160.0).contains(&t);
            log.time_s.push(t);
            log.top_drive_speed_rad_s
                .push(if turning { 40.0 * stickslip::RPM } else { 0.0 });
            log.torque_nm.push(if turning { 1e4 } else { 0.0 });
        }
        log.lines = (2..2002).collect();
        log
    }

    #[test]
    fn a_table_of_this_scan_resumes_and_one_of_another_is_refused() {
        let log = two_start_ups();
        let spec = stickslip::samples::well_b_reference();
        let scan = Scan::new(Path::new("case.toml"), &spec, &log, ScanSettings::default()).unwrap();
        assert_eq!(scan.accepted(), [0, 1]);
        let path = Path::new("out/fits.csv");
        let mut first = row(0, false);
        first.start_time_s = scan.candidates()[0].start_time_s;
        let mut second = row(1, true);
        second.start_time_s = scan.candidates()[1].start_time_s;
        let mine = scan.fingerprint_file();
        // Both done; a cut-off third line is dropped.
        let text = format!(
            "{}\n{}\n{}\n2,30",
            fits_header(),
            first.csv_line(),
            second.csv_line()
        );
        let r = scan.resume(path, Some(&text), Some(&mine)).unwrap();
        assert_eq!(r.done, [0, 1]);
        assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
        assert!(r.warnings[0].contains("cut off"));
        assert_eq!(r.rewrite.as_deref(), Some(&text[..complete_len(&text)]));
        let back: Vec<String> = scan.rows(&text).iter().map(FitRow::csv_line).collect();
        assert_eq!(back, [first.csv_line(), second.csv_line()]);
        // A row of a start-up at another time is fitted again.
        let mut moved = first.clone();
        moved.start_time_s += 5.0;
        let text = format!("{}\n{}\n", fits_header(), moved.csv_line());
        let r = scan.resume(path, Some(&text), Some(&mine)).unwrap();
        assert!(r.done.is_empty());
        assert!(
            r.warnings[0].contains("start-up 0 starts at 13.800 s, this scan's at 8.800 s"),
            "{:?}",
            r.warnings
        );
        // Another scan's table (another fingerprint, or none) is refused.
        let text = format!("{}\n{}\n", fits_header(), first.csv_line());
        let other = Fingerprint {
            print: "fnv1a64:0000000000000000".into(),
            runs: Some(2),
        };
        let e = scan
            .resume(path, Some(&text), Some(&other))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("resume the scan") && e.contains("rather than mix fits"),
            "{e}"
        );
        let e = scan
            .resume(path, Some(&text), None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("fits.csv has finished fits but no fits.fingerprint"),
            "{e}"
        );
        // Another log is another scan.
        let mut changed = log.clone();
        changed.torque_nm[5] += 1.0;
        let again = Scan::new(
            Path::new("case.toml"),
            &spec,
            &changed,
            ScanSettings::default(),
        )
        .unwrap();
        assert_ne!(again.fingerprint(), scan.fingerprint());
        let same = Scan::new(Path::new("case.toml"), &spec, &log, ScanSettings::default()).unwrap();
        assert_eq!(same.fingerprint(), scan.fingerprint());
    }
}
