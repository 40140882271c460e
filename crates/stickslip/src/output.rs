//! Running a case and sampling it: the trend at an output period, depth profiles at
//! requested times, the final state. A loop around [`Simulator::advance_sample`].

use crate::error::ModelError;
use crate::model::{Case, Model, Numerics, RunSettings};
use crate::solver::{Simulator, State};

/// A sampled time series. Row i holds the state at `time_s[i]` and the motor torque
/// commanded at that time (held until the next controller sample).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trend {
    /// Time \[s\].
    pub time_s: Vec<f64>,
    /// Top-drive speed [rad/s].
    pub top_drive_speed_rad_s: Vec<f64>,
    /// Motor torque [N m].
    pub motor_torque_nm: Vec<f64>,
    /// String torque at the surface (first cell) [N m].
    pub surface_torque_nm: Vec<f64>,
    /// Bit speed (lowest cell) [rad/s].
    pub bit_speed_rad_s: Vec<f64>,
}

impl Trend {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }
    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }
    /// An empty trend with room for `rows` rows.
    pub fn with_capacity(rows: usize) -> Self {
        Self {
            time_s: Vec::with_capacity(rows),
            top_drive_speed_rad_s: Vec::with_capacity(rows),
            motor_torque_nm: Vec::with_capacity(rows),
            surface_torque_nm: Vec::with_capacity(rows),
            bit_speed_rad_s: Vec::with_capacity(rows),
        }
    }
    fn push(&mut self, sim: &Simulator) {
        self.time_s.push(sim.time_s());
        self.top_drive_speed_rad_s.push(sim.top_drive_speed());
        self.motor_torque_nm.push(sim.motor_torque_nm());
        self.surface_torque_nm.push(sim.surface_torque_nm());
        self.bit_speed_rad_s.push(sim.bit_speed());
    }
}

/// Torque and speed against measured depth at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Time of the snapshot \[s\].
    pub time_s: f64,
    /// Cell-centre measured depth \[m\].
    pub md_m: Vec<f64>,
    /// Torque [N m].
    pub torque_nm: Vec<f64>,
    /// Speed [rad/s].
    pub speed_rad_s: Vec<f64>,
}

/// Figures of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunStats {
    /// Cells on the grid.
    pub cells: usize,
    /// Time step \[s\].
    pub dt_s: f64,
    /// Steps per controller sample.
    pub substeps: usize,
    /// Steps taken.
    pub steps: u64,
    /// Largest Courant number.
    pub max_courant: f64,
}

/// Everything a run produces.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Sampled trend.
    pub trend: Trend,
    /// Profiles at the requested times, in time order.
    pub profiles: Vec<Profile>,
    /// State at the end.
    pub final_state: State,
    /// Run statistics.
    pub stats: RunStats,
}

/// Run a validated case.
pub fn simulate(case: &Case) -> Result<RunOutput, ModelError> {
    run(&case.model, &case.numerics, &case.run, |_| {})
}

/// Run `model` with `numerics` as `settings` say; `progress` is called now and then
/// with the fraction done.
pub fn run(
    model: &Model,
    numerics: &Numerics,
    settings: &RunSettings,
    mut progress: impl FnMut(f64),
) -> Result<RunOutput, ModelError> {
    let mut sim = Simulator::new(model, numerics);
    let ts = model.top_drive.controller_period_s;
    let samples = (settings.duration_s / ts).round() as u64;
    let every = ((settings.output_period_s / ts).round() as u64).max(1);
    let mut profile_samples: Vec<(u64, usize)> = settings
        .profile_times_s
        .iter()
        .enumerate()
        .map(|(i, t)| ((t / ts).round() as u64, i))
        .collect();
    profile_samples.sort_unstable();
    let mut next_profile = 0;
    let rows = (samples / every + 1) as usize;
    let mut trend = Trend::with_capacity(rows);
    let mut profiles = Vec::with_capacity(profile_samples.len());
    let report_every = (samples / 200).max(1);
    for k in 0..=samples {
        if k.is_multiple_of(every) {
            sim.check_finite()?;
            trend.push(&sim);
        }
        while next_profile < profile_samples.len() && profile_samples[next_profile].0 == k {
            profiles.push(Profile {
                time_s: sim.time_s(),
                md_m: sim.grid().cell_md_m.clone(),
                torque_nm: sim.torque_profile(),
                speed_rad_s: sim.speed_profile(),
            });
            next_profile += 1;
        }
        if k == samples {
            break;
        }
        sim.advance_sample()?;
        if k.is_multiple_of(report_every) {
            progress(k as f64 / samples as f64);
        }
    }
    progress(1.0);
    let grid = sim.grid();
    let stats = RunStats {
        cells: grid.cells(),
        dt_s: grid.dt_s,
        substeps: grid.substeps,
        steps: sim.state().steps,
        max_courant: grid.max_courant(),
    };
    Ok(RunOutput {
        trend,
        profiles,
        final_state: sim.state().clone(),
        stats,
    })
}
