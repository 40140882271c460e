//! What a run will cost, estimated before anything is allocated: cells, steps,
//! cell-updates and memory, from the grid's [`Layout`] alone. Commands check the
//! estimate against [`Limits`] and refuse, with the figures, a run that would exhaust
//! the machine's memory or run for days.
//!
//! Memory: each cell holds five `f64` in the time loop (α, β, advanced in place, the
//! friction bounds and the cell depth), three per depth-profile snapshot,
//! and about a dozen more while the static loads along the string are sampled for the
//! output (tension, normal force, position, ...). The trend holds five `f64` a row, at
//! most [`crate::output::MAX_TREND_ROWS`] rows in each of its two bounded buffers
//! (longer runs stream their rows to the caller instead of holding them). The
//! estimate adds a quarter for allocator slack.

use crate::error::ModelError;
use crate::grid::Layout;
use crate::model::{Model, Numerics, RunSettings};
use crate::output::MAX_TREND_ROWS;

/// `f64` per cell while a run steps: α, β (with ghosts, advanced in place),
/// F_c/(Jρ), f_rat F_c/(Jρ), cell depth.
const F64_PER_CELL: f64 = 5.0;
/// `f64` per cell more with the axial model: α_a, β_a, the static tension and the
/// weight per cell.
const F64_PER_CELL_AXIAL: f64 = 4.0;
/// `f64` per cell per profile snapshot: depth, torque, speed (and the axial force
/// and speed with the axial model).
const F64_PER_CELL_SNAPSHOT: f64 = 3.0;
/// `f64` per cell for the static loads sampled along the string for the output.
const F64_PER_CELL_LOADS: f64 = 14.0;
/// `f64` per trend row.
const F64_PER_ROW: f64 = 5.0;
/// Allocator slack and small buffers.
const SLACK: f64 = 1.25;

/// Cell-updates per second assumed for time estimates: the speed of this crate's
/// time loop on one core of a machine of the 2020s without AVX2 (the README's
/// portable build, 3.2e8), rounded down, so that estimates err long.
pub const NOMINAL_CELL_UPDATES_PER_S: f64 = 3.0e8;

/// The estimated cost of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Cells on the grid.
    pub cells: usize,
    /// Time steps.
    pub steps: f64,
    /// Cells × steps.
    pub cell_updates: f64,
    /// Trend rows the run produces (streamed when more than fit in memory).
    pub trend_rows: f64,
    /// Peak memory of the run \[bytes\].
    pub memory_bytes: f64,
    /// Wall time at [`NOMINAL_CELL_UPDATES_PER_S`] on one core \[s\].
    pub time_s: f64,
}

impl Estimate {
    /// Estimate a run of `model` with `numerics` and `settings`, without building it.
    /// With the axial model on (`[hoist]`) the grid is the coupled one (its smaller
    /// time step) and a cell-update counts both fields, as the coupled benchmark does.
    pub fn of(model: &Model, numerics: &Numerics, settings: &RunSettings) -> Self {
        let fields = if model.axial().is_some() { 2.0 } else { 1.0 };
        let numerics = crate::coupled::run_numerics(model, numerics);
        let layout = Layout::of(model, &numerics);
        let cells = layout.total_cells();
        let ts = model.top_drive.controller_period_s;
        let samples = (settings.duration_s / ts).round();
        let substeps = (ts / layout.dt_s).round();
        let steps = samples * substeps;
        let trend_rows = (samples / (settings.output_period_s / ts).round()).floor() + 1.0;
        let kept_rows = trend_rows.min(2.0 * MAX_TREND_ROWS as f64);
        let snapshots = settings
            .profile_times_s
            .len()
            .max(crate::model::DEFAULT_SNAPSHOTS) as f64;
        let per_cell = F64_PER_CELL
            + F64_PER_CELL_LOADS
            + F64_PER_CELL_SNAPSHOT * fields * snapshots
            + F64_PER_CELL_AXIAL * (fields - 1.0);
        let memory_bytes = SLACK * 8.0 * (per_cell * cells as f64 + F64_PER_ROW * kept_rows);
        let cell_updates = fields * cells as f64 * steps;
        Self {
            cells,
            steps,
            cell_updates,
            trend_rows,
            memory_bytes,
            time_s: cell_updates / NOMINAL_CELL_UPDATES_PER_S,
        }
    }

    /// One estimate standing for all of `estimates` (runs of a sweep): the largest
    /// memory, cells and trend of any, the mean steps, cell-updates and time, so that
    /// [`Estimate::check`] with `runs = estimates.len()` checks the largest run on
    /// every thread and the total time. `None` for no runs.
    pub fn combine(estimates: &[Estimate]) -> Option<Estimate> {
        let n = estimates.len() as f64;
        let first = *estimates.first()?;
        let mean = |f: fn(&Estimate) -> f64| estimates.iter().map(f).sum::<f64>() / n;
        let max = |f: fn(&Estimate) -> f64| estimates.iter().map(f).fold(f64::MIN, f64::max);
        Some(Estimate {
            cells: estimates
                .iter()
                .map(|e| e.cells)
                .max()
                .unwrap_or(first.cells),
            steps: mean(|e| e.steps),
            cell_updates: mean(|e| e.cell_updates),
            trend_rows: max(|e| e.trend_rows),
            memory_bytes: max(|e| e.memory_bytes),
            time_s: mean(|e| e.time_s),
        })
    }

    /// Check the estimate of `runs` such runs, `parallel` at a time, against
    /// `limits`. A refusal names every limit exceeded, memory and time, so that
    /// raising one does not only bring the other's refusal.
    pub fn check(&self, runs: usize, parallel: usize, limits: &Limits) -> Result<(), ModelError> {
        let parallel = parallel.clamp(1, runs.max(1));
        let memory = self.memory_bytes * parallel as f64;
        let time = self.time_s * runs as f64 / parallel as f64;
        let (over_memory, over_time) = (memory > limits.max_memory_bytes, time > limits.max_time_s);
        if !over_memory && !over_time {
            return Ok(());
        }
        let both = over_memory && over_time;
        // What is needed, the limit and its option, of each limit exceeded.
        let mut exceeded: Vec<(String, String, &str)> = Vec::new();
        if over_memory {
            exceeded.push((
                format!(
                    "about {} of memory ({} cells{}, {} trend rows)",
                    bytes_text(memory),
                    self.cells,
                    if parallel > 1 { " each" } else { "" },
                    count_text(self.trend_rows.min(2.0 * MAX_TREND_ROWS as f64)),
                ),
                format!(
                    "{} ({}){}",
                    bytes_text(limits.max_memory_bytes),
                    limits.memory_source,
                    if both { " of memory" } else { "" }
                ),
                "--max-memory",
            ));
        }
        if over_time {
            exceeded.push((
                format!(
                    "about {} of computing ({:.3e} cell-updates{} at {:.0e} per second per core)",
                    duration_text(time),
                    self.cell_updates * runs as f64,
                    if runs > 1 {
                        format!(" on {parallel} threads")
                    } else {
                        String::new()
                    },
                    NOMINAL_CELL_UPDATES_PER_S
                ),
                format!(
                    "{}{}",
                    duration_text(limits.max_time_s),
                    if both { " of computing" } else { "" }
                ),
                "--max-hours",
            ));
        }
        let what = match (over_memory, over_time) {
            (true, false) if parallel > 1 => format!("{parallel} runs at once"),
            (true, true) if parallel > 1 => format!("{runs} runs, {parallel} at a time,"),
            (_, true) if runs > 1 => format!("{runs} runs"),
            _ => "this run".into(),
        };
        let joined = |f: fn(&(String, String, &str)) -> String| {
            exceeded.iter().map(f).collect::<Vec<_>>().join(" and ")
        };
        let options = joined(|e| e.2.to_string());
        // Fewer cells bring both down; time alone also by a shorter run or fewer runs.
        let fewer = if over_memory {
            "use fewer cells (simulation.cells)"
        } else {
            "use fewer cells, a shorter simulation.duration_s or fewer runs"
        };
        Err(ModelError::TooLarge {
            what,
            needs: joined(|e| e.0.clone()),
            limit: joined(|e| e.1.clone()),
            hint: format!(
                "{fewer}, or raise the limit{} with {options}",
                if both { "s" } else { "" }
            ),
        })
    }
}

/// What a command may use.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Memory \[bytes\].
    pub max_memory_bytes: f64,
    /// Where the memory limit comes from, for the message ("half of this machine's
    /// 24 GiB", "--max-memory").
    pub memory_source: String,
    /// Estimated wall time \[s\].
    pub max_time_s: f64,
}

/// Longest estimated computing time a command allows by default \[h\].
pub const DEFAULT_MAX_HOURS: f64 = 24.0;

/// The memory limit when none is given and the machine's memory is not known
/// \[bytes\].
pub const UNKNOWN_MACHINE_MAX_MEMORY_BYTES: f64 = 8e9;

impl Limits {
    /// The limits of a command (the CLI's `--max-memory` and `--max-hours`, the Python
    /// package's `max_memory=` and `max_hours=`): `max_memory_bytes` where given,
    /// its source named `given_as`; otherwise half of `machine_memory_bytes()` (the
    /// machine's total memory, read only then), or
    /// [`UNKNOWN_MACHINE_MAX_MEMORY_BYTES`] where that is not known; `max_hours`
    /// \[h\] of estimated computing ([`DEFAULT_MAX_HOURS`] by default).
    pub fn new(
        max_memory_bytes: Option<f64>,
        given_as: &str,
        machine_memory_bytes: impl FnOnce() -> Option<f64>,
        max_hours: f64,
    ) -> Self {
        let (max_memory_bytes, memory_source) = match max_memory_bytes {
            Some(b) => (b, given_as.to_string()),
            None => match machine_memory_bytes() {
                Some(total) => (
                    0.5 * total,
                    format!("half of this machine's {}", bytes_text(total)),
                ),
                None => (
                    UNKNOWN_MACHINE_MAX_MEMORY_BYTES,
                    "a default; this machine's memory is not known".into(),
                ),
            },
        };
        Limits {
            max_memory_bytes,
            memory_source,
            max_time_s: max_hours * 3600.0,
        }
    }
}

/// `bytes` as `12.3 GB` / `456 MB` / `789 kB` (SI units).
pub fn bytes_text(bytes: f64) -> String {
    match bytes {
        b if b >= 1e12 => format!("{:.1} TB", b / 1e12),
        b if b >= 1e9 => format!("{:.1} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.0} MB", b / 1e6),
        b if b >= 1e3 => format!("{:.0} kB", b / 1e3),
        // A limit of a few bytes (`--max-memory 10`) was shown as 0 kB.
        b => format!("{b:.0} bytes"),
    }
}

/// `seconds` as `3.2 s`, `4.5 min`, `7.0 h`, `12 days`.
pub fn duration_text(seconds: f64) -> String {
    match seconds {
        s if s >= 365.25 * 86400.0 * 1e4 => format!("{:.1e} years", s / (365.25 * 86400.0)),
        s if s >= 2.0 * 365.25 * 86400.0 => format!("{:.0} years", s / (365.25 * 86400.0)),
        s if s >= 2.0 * 86400.0 => format!("{:.0} days", s / 86400.0),
        s if s >= 3600.0 => format!("{:.1} h", s / 3600.0),
        s if s >= 120.0 => format!("{:.1} min", s / 60.0),
        s if s >= 0.1 => format!("{s:.1} s"),
        // A limit of 1e-9 h was shown as 0.0 s.
        s => format!("{s:.1e} s"),
    }
}

fn count_text(n: f64) -> String {
    if n >= 1e6 {
        format!("{:.1e}", n)
    } else {
        format!("{n:.0}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samples;

    #[test]
    fn limits_default_to_half_the_machine_and_name_their_source() {
        let given = Limits::new(Some(4e9), "--max-memory", || panic!("not read"), 2.0);
        assert_eq!(given.max_memory_bytes, 4e9);
        assert_eq!(given.memory_source, "--max-memory");
        assert_eq!(given.max_time_s, 7200.0);
        let half = Limits::new(None, "--max-memory", || Some(24e9), DEFAULT_MAX_HOURS);
        assert_eq!(half.max_memory_bytes, 12e9);
        assert_eq!(half.memory_source, "half of this machine's 24.0 GB");
        assert_eq!(half.max_time_s, 86400.0);
        let unknown = Limits::new(None, "max_memory=", || None, 1.0);
        assert_eq!(unknown.max_memory_bytes, UNKNOWN_MACHINE_MAX_MEMORY_BYTES);
        assert_eq!(
            unknown.memory_source,
            "a default; this machine's memory is not known"
        );
    }

    #[test]
    fn estimates_follow_the_grid_and_grow_with_cells_not_duration() {
        let case = crate::Case::new(&samples::well_b_reference()).unwrap();
        let e = Estimate::of(&case.model, &case.numerics, &case.run);
        let grid = crate::Grid::new(&case.model, &case.numerics);
        assert_eq!(e.cells, grid.cells());
        let samples = (case.run.duration_s / case.model.top_drive.controller_period_s).round();
        assert_eq!(e.steps, samples * grid.substeps as f64);
        assert_eq!(e.cell_updates, e.cells as f64 * e.steps);
        // 60 s at 0.01 s: 6001 rows.
        assert_eq!(e.trend_rows, 6001.0);
        // A 1000-cell run: well under 10 MB.
        assert!(e.memory_bytes < 10e6, "{}", e.memory_bytes);
        // A run a million times longer holds no more than the bounded trend buffers.
        let mut long = case.run.clone();
        long.duration_s *= 1e6;
        let l = Estimate::of(&case.model, &case.numerics, &long);
        assert!(l.memory_bytes < e.memory_bytes + 1.3 * 8.0 * 5.0 * 2.0 * MAX_TREND_ROWS as f64);
        assert!((l.cell_updates / e.cell_updates - 1e6).abs() < 1.0);
        // A billion cells: about 2 × 10¹¹ bytes, refused under a 12 GB limit.
        let mut numerics = case.numerics;
        numerics.cells = 1_000_000_000;
        let big = Estimate::of(&case.model, &numerics, &case.run);
        assert!(big.memory_bytes > 1e11, "{}", big.memory_bytes);
        let limits = Limits {
            max_memory_bytes: 12e9,
            memory_source: "test".into(),
            max_time_s: 86400.0,
        };
        let err = big.check(1, 1, &limits).unwrap_err().to_string();
        assert!(
            err.contains("memory") && err.contains("--max-memory"),
            "{err}"
        );
        assert!(e.check(1, 1, &limits).is_ok());
        // Ten million cells fit in memory but take months.
        numerics.cells = 10_000_000;
        let slow = Estimate::of(&case.model, &numerics, &case.run);
        let err = slow.check(1, 1, &limits).unwrap_err().to_string();
        assert!(err.contains("days") && err.contains("--max-hours"), "{err}");
        assert!(!err.contains("memory"), "{err}");
        // A billion cells for a long run exceed both, and the refusal names both.
        let mut long_run = case.run.clone();
        long_run.duration_s *= 1000.0;
        numerics.cells = 1_000_000_000;
        let both = Estimate::of(&case.model, &numerics, &long_run);
        let err = both.check(1, 1, &limits).unwrap_err().to_string();
        assert!(
            err.contains("of memory")
                && err.contains("of computing")
                && err.contains("raise the limits with --max-memory and --max-hours"),
            "{err}"
        );
        // Memory counts the runs in parallel, time the runs over the threads.
        let limits = Limits {
            max_memory_bytes: 1.5 * e.memory_bytes,
            ..limits
        };
        assert!(e.check(2, 2, &limits).is_err());
        assert!(e.check(2, 1, &limits).is_ok());
    }

    #[test]
    fn a_sweep_is_as_large_as_its_largest_run_and_as_long_as_all() {
        let case = crate::Case::new(&samples::well_b_reference()).unwrap();
        let small = Estimate::of(&case.model, &case.numerics, &case.run);
        let mut numerics = case.numerics;
        numerics.cells = 500_000_000;
        let big = Estimate::of(&case.model, &numerics, &case.run);
        let both = Estimate::combine(&[small, big]).unwrap();
        assert_eq!(both.memory_bytes, big.memory_bytes);
        assert_eq!(both.cells, big.cells);
        assert!((both.time_s * 2.0 - (small.time_s + big.time_s)).abs() < 1e-6 * big.time_s);
        let limits = Limits {
            max_memory_bytes: 12e9,
            memory_source: "test".into(),
            max_time_s: 86400.0,
        };
        assert!(both.check(2, 2, &limits).is_err(), "the big run is caught");
        assert!(Estimate::combine(&[]).is_none());
    }

    #[test]
    fn texts_read_well() {
        assert_eq!(bytes_text(2.5e10), "25.0 GB");
        assert_eq!(bytes_text(8.4e6), "8 MB");
        assert_eq!(bytes_text(670e3), "670 kB");
        assert_eq!(bytes_text(10.0), "10 bytes");
        assert_eq!(duration_text(0.2), "0.2 s");
        assert_eq!(duration_text(3.6e-6), "3.6e-6 s");
        assert_eq!(duration_text(90.0), "90.0 s");
        assert_eq!(duration_text(7200.0), "2.0 h");
        assert_eq!(duration_text(86400.0 * 30.0), "30 days");
        assert_eq!(duration_text(86400.0 * 700.0), "700 days");
        assert_eq!(duration_text(86400.0 * 2607181.0), "7138 years");
    }
}
