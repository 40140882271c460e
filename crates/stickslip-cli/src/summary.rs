//! `summary.json`, built from one serde struct: [`Summary`]. Commands that add
//! figures (analysis, fits) add a field here; everything else about a case that is
//! printed or saved comes from [`stickslip::resolved::Resolved`], which `validate`
//! prints as well.

use serde::Serialize;
use std::time::Duration;
use stickslip::resolved::Resolved;
use stickslip::{Analysis, CaseSpec, Metrics, RunOutput, units};
use stickslip_case::LoadedCase;

/// Everything `simulate` records about a run.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Version of the program that made the run.
    pub stickslip_version: &'static str,
    /// Case title.
    pub title: String,
    /// The case file, as given.
    pub case_file: String,
    /// The survey file the stations were read from, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub survey_file: Option<String>,
    /// `--set` arguments, in order.
    pub overrides: Vec<String>,
    /// The case as resolved: overrides applied, survey stations filled in. Running
    /// this as a case file gives the same run.
    pub case: CaseSpec,
    /// What the case resolves to: sections, grid, break-off torque.
    pub resolved: Resolved,
    /// Run statistics.
    pub run: RunStatistics,
    /// Extremes of the trend.
    pub trend: TrendFigures,
    /// The paper's predictions of the limit cycle (docs/model.md §6), from the case alone.
    pub analysis: Analysis,
    /// Stick-slip metrics observed in the trend (its second half); `null` when the
    /// trend is too short to hold any.
    pub metrics: Option<Metrics>,
}

/// Figures of a finished run.
#[derive(Debug, Clone, Serialize)]
pub struct RunStatistics {
    /// Simulated time \[s\].
    pub simulated_s: f64,
    /// Cells on the grid.
    pub cells: usize,
    /// Time step \[s\].
    pub dt_s: f64,
    /// Time steps taken.
    pub steps: u64,
    /// Wall-clock time of the time loop \[s\].
    pub wall_time_s: f64,
    /// Cell updates per second of wall time, counting both fields of a coupled run
    /// (as `resolved.grid.cell_updates` and the benchmarks do).
    pub cell_updates_per_second: f64,
    /// Simulated seconds per wall-clock second.
    pub realtime_factor: f64,
}

/// Extremes of the trend.
#[derive(Debug, Clone, Serialize)]
pub struct TrendFigures {
    /// Largest motor torque [N m].
    pub max_motor_torque_nm: f64,
    /// Largest surface string torque [N m].
    pub max_surface_torque_nm: f64,
    /// Smallest and largest top-drive speed \[rpm\].
    pub top_drive_speed_rpm: [f64; 2],
    /// Smallest and largest bit speed \[rpm\].
    pub bit_speed_rpm: [f64; 2],
    /// Rows of trend.csv.
    pub rows: u64,
}

impl Summary {
    /// The summary of `output`, a run of `loaded` that took `wall` in its time loop,
    /// with `metrics` of its trend ([`Metrics::new`]; `None` for a trend too short).
    pub fn new(
        loaded: &LoadedCase,
        overrides: Vec<String>,
        resolved: Resolved,
        analysis: Analysis,
        output: &RunOutput,
        wall: Duration,
        metrics: Option<Metrics>,
    ) -> Self {
        // From the steps taken: the trend's last row is the last whole output period,
        // which may fall short of the end of the run.
        let simulated_s = output.stats.steps as f64 * output.stats.dt_s;
        let wall_s = wall.as_secs_f64().max(1e-9);
        let stats = &output.stats;
        // Extremes over the whole run, also when only its end is held in memory.
        let x = &output.extremes;
        let fields = if resolved.axial.is_some() { 2.0 } else { 1.0 };
        Self {
            stickslip_version: env!("CARGO_PKG_VERSION"),
            title: loaded.spec.title.clone(),
            case_file: loaded.path.display().to_string(),
            survey_file: loaded.survey_file.as_ref().map(|p| p.display().to_string()),
            overrides,
            case: loaded.spec.clone(),
            run: RunStatistics {
                simulated_s,
                cells: stats.cells,
                dt_s: stats.dt_s,
                steps: stats.steps,
                wall_time_s: wall_s,
                cell_updates_per_second: fields * stats.cells as f64 * stats.steps as f64 / wall_s,
                realtime_factor: simulated_s / wall_s,
            },
            resolved,
            trend: TrendFigures {
                max_motor_torque_nm: x.max.motor_torque_nm,
                max_surface_torque_nm: x.max.surface_torque_nm,
                top_drive_speed_rpm: [
                    units::rpm(x.min.top_drive_speed_rad_s),
                    units::rpm(x.max.top_drive_speed_rad_s),
                ],
                bit_speed_rpm: [
                    units::rpm(x.min.bit_speed_rad_s),
                    units::rpm(x.max.bit_speed_rad_s),
                ],
                rows: output.trend_rows,
            },
            analysis,
            metrics,
        }
    }
}
