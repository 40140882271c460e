//! Running a case and sampling it: the trend at an output period, depth profiles at
//! requested times, the final state: the observers [`TrendObserver`] and
//! [`Snapshots`] in the one time loop ([`Simulator::run`], [`crate::observe`]).

use crate::coupled::CoupledSimulator;
use crate::error::ModelError;
use crate::model::{Case, Model, Numerics, RunSettings};
use crate::observe::{End, Flow, Observer, Progress};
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
    /// With the axial model on: the tension F along the string \[N\] (positive in
    /// tension) and the axial speed [m/s] (downward positive), per cell.
    pub axial: Option<AxialProfile>,
}

/// The axial part of a [`Profile`], per cell.
#[derive(Debug, Clone, PartialEq)]
pub struct AxialProfile {
    /// Tension F = F_s + F' \[N\], positive in tension.
    pub force_n: Vec<f64>,
    /// Axial speed, downward positive [m/s].
    pub speed_m_s: Vec<f64>,
}

/// The axial columns of a trend, present when the axial model is on: a row for
/// each row of the [`Trend`] beside them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxialTrend {
    /// Axial speed of the lowest cell, downward positive [m/s].
    pub bit_axial_speed_m_s: Vec<f64>,
    /// Hook load F(0) \[N\].
    pub hook_load_n: Vec<f64>,
    /// Weight on bit \[N\].
    pub weight_on_bit_n: Vec<f64>,
    /// Torque on bit [N m].
    pub torque_on_bit_nm: Vec<f64>,
    /// Depth of cut per revolution of a bit drilling on bottom \[m\] (0 off bottom).
    pub depth_of_cut_m: Vec<f64>,
    /// Block speed, downward positive [m/s]: the prescribed one, or with a hook load
    /// held the speed the top moves at ([`CoupledSimulator::block_speed_m_s`]).
    pub block_speed_m_s: Vec<f64>,
}

impl AxialTrend {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.hook_load_n.len()
    }
    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.hook_load_n.is_empty()
    }
    /// Append one row.
    pub fn push_row(&mut self, r: &AxialRow) {
        self.bit_axial_speed_m_s.push(r.bit_axial_speed_m_s);
        self.hook_load_n.push(r.hook_load_n);
        self.weight_on_bit_n.push(r.weight_on_bit_n);
        self.torque_on_bit_nm.push(r.torque_on_bit_nm);
        self.depth_of_cut_m.push(r.depth_of_cut_m);
        self.block_speed_m_s.push(r.block_speed_m_s);
    }
    /// Row `i`.
    pub fn row(&self, i: usize) -> AxialRow {
        AxialRow {
            bit_axial_speed_m_s: self.bit_axial_speed_m_s[i],
            hook_load_n: self.hook_load_n[i],
            weight_on_bit_n: self.weight_on_bit_n[i],
            torque_on_bit_nm: self.torque_on_bit_nm[i],
            depth_of_cut_m: self.depth_of_cut_m[i],
            block_speed_m_s: self.block_speed_m_s[i],
        }
    }
    fn columns_mut(&mut self) -> [&mut Vec<f64>; 6] {
        [
            &mut self.bit_axial_speed_m_s,
            &mut self.hook_load_n,
            &mut self.weight_on_bit_n,
            &mut self.torque_on_bit_nm,
            &mut self.depth_of_cut_m,
            &mut self.block_speed_m_s,
        ]
    }
}

/// The axial quantities of one trend row.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxialRow {
    /// Axial speed of the lowest cell, downward positive [m/s].
    pub bit_axial_speed_m_s: f64,
    /// Hook load F(0) \[N\].
    pub hook_load_n: f64,
    /// Weight on bit \[N\].
    pub weight_on_bit_n: f64,
    /// Torque on bit [N m].
    pub torque_on_bit_nm: f64,
    /// Depth of cut per revolution \[m\] (0 off bottom).
    pub depth_of_cut_m: f64,
    /// Block speed, downward positive [m/s].
    pub block_speed_m_s: f64,
}

impl AxialRow {
    fn of(sim: &CoupledSimulator) -> Self {
        Self {
            bit_axial_speed_m_s: sim.bit_axial_speed_m_s(),
            hook_load_n: sim.hook_load_n(),
            weight_on_bit_n: sim.weight_on_bit_n(),
            torque_on_bit_nm: sim.torsion().state().bit_torque_nm,
            depth_of_cut_m: sim.depth_of_cut_m(),
            block_speed_m_s: sim.block_speed_m_s(),
        }
    }

    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Self {
            bit_axial_speed_m_s: f(self.bit_axial_speed_m_s, other.bit_axial_speed_m_s),
            hook_load_n: f(self.hook_load_n, other.hook_load_n),
            weight_on_bit_n: f(self.weight_on_bit_n, other.weight_on_bit_n),
            torque_on_bit_nm: f(self.torque_on_bit_nm, other.torque_on_bit_nm),
            depth_of_cut_m: f(self.depth_of_cut_m, other.depth_of_cut_m),
            block_speed_m_s: f(self.block_speed_m_s, other.block_speed_m_s),
        }
    }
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

/// Rows of the trend a run holds in memory in each of its two buffers (1 048 576
/// rows, 10 485 s at the default 0.01 s output period; 42 MB each). A longer run
/// keeps its last rows and a thinned overview, and streams every row to the caller
/// ([`run_streaming`]), so that its memory does not grow with its duration.
pub const MAX_TREND_ROWS: usize = 1 << 20;

/// One row of the trend.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrendRow {
    /// Time \[s\].
    pub time_s: f64,
    /// Top-drive speed [rad/s].
    pub top_drive_speed_rad_s: f64,
    /// Motor torque [N m].
    pub motor_torque_nm: f64,
    /// String torque at the surface [N m].
    pub surface_torque_nm: f64,
    /// Bit speed [rad/s].
    pub bit_speed_rad_s: f64,
    /// The axial quantities, when the axial model is on.
    pub axial: Option<AxialRow>,
}

impl TrendRow {
    fn of(sim: &Simulator) -> Self {
        Self {
            time_s: sim.time_s(),
            top_drive_speed_rad_s: sim.top_drive_speed(),
            motor_torque_nm: sim.motor_torque_nm(),
            surface_torque_nm: sim.surface_torque_nm(),
            bit_speed_rad_s: sim.bit_speed(),
            axial: None,
        }
    }

    fn of_coupled(sim: &CoupledSimulator) -> Self {
        Self {
            axial: Some(AxialRow::of(sim)),
            ..Self::of(sim.torsion())
        }
    }

    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Self {
            time_s: f(self.time_s, other.time_s),
            top_drive_speed_rad_s: f(self.top_drive_speed_rad_s, other.top_drive_speed_rad_s),
            motor_torque_nm: f(self.motor_torque_nm, other.motor_torque_nm),
            surface_torque_nm: f(self.surface_torque_nm, other.surface_torque_nm),
            bit_speed_rad_s: f(self.bit_speed_rad_s, other.bit_speed_rad_s),
            axial: match (self.axial, other.axial) {
                (Some(a), Some(b)) => Some(a.zip(b, f)),
                (a, b) => a.or(b),
            },
        }
    }
}

/// Smallest and largest value of each trend column over a whole run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrendExtremes {
    /// Column-wise minima.
    pub min: TrendRow,
    /// Column-wise maxima.
    pub max: TrendRow,
}

impl TrendExtremes {
    fn new() -> Self {
        let fill = |v: f64| TrendRow {
            time_s: v,
            top_drive_speed_rad_s: v,
            motor_torque_nm: v,
            surface_torque_nm: v,
            bit_speed_rad_s: v,
            axial: None,
        };
        Self {
            min: fill(f64::INFINITY),
            max: fill(f64::NEG_INFINITY),
        }
    }

    fn add(&mut self, row: TrendRow) {
        self.min = self.min.zip(row, f64::min);
        self.max = self.max.zip(row, f64::max);
    }
}

impl Trend {
    /// Append one row.
    pub fn push_row(&mut self, r: &TrendRow) {
        self.time_s.push(r.time_s);
        self.top_drive_speed_rad_s.push(r.top_drive_speed_rad_s);
        self.motor_torque_nm.push(r.motor_torque_nm);
        self.surface_torque_nm.push(r.surface_torque_nm);
        self.bit_speed_rad_s.push(r.bit_speed_rad_s);
    }

    /// The five columns, for changes that apply to each alike.
    fn columns_mut(&mut self) -> [&mut Vec<f64>; 5] {
        [
            &mut self.time_s,
            &mut self.top_drive_speed_rad_s,
            &mut self.motor_torque_nm,
            &mut self.surface_torque_nm,
            &mut self.bit_speed_rad_s,
        ]
    }

    /// Keep the first `rows` rows of every column (a column shorter than that, such
    /// as an empty one of a recording, is left as it is).
    pub fn truncate(&mut self, rows: usize) {
        for c in self.columns_mut() {
            c.truncate(rows);
        }
    }

    /// Drop the first `n` rows.
    fn drop_front(&mut self, n: usize) {
        for c in self.columns_mut() {
            c.drain(..n.min(c.len()));
        }
    }

    /// Keep every other row, from the first.
    fn thin(&mut self) {
        for c in self.columns_mut() {
            thin(c);
        }
    }
}

/// The rows a [`TrendKeeper`] holds: the trend and its axial columns (empty when the
/// axial model is off), changed alike.
#[derive(Debug, Clone, Default)]
struct Rows {
    trend: Trend,
    axial: AxialTrend,
}

impl Rows {
    fn with_capacity(rows: usize) -> Self {
        Self {
            trend: Trend::with_capacity(rows),
            axial: AxialTrend::default(),
        }
    }
    fn len(&self) -> usize {
        self.trend.len()
    }
    fn push_row(&mut self, r: &TrendRow) {
        self.trend.push_row(r);
        if let Some(a) = &r.axial {
            self.axial.push_row(a);
        }
    }
    fn drop_front(&mut self, n: usize) {
        self.trend.drop_front(n);
        for c in self.axial.columns_mut() {
            c.drain(..n.min(c.len()));
        }
    }
    fn thin(&mut self) {
        self.trend.thin();
        for c in self.axial.columns_mut() {
            thin(c);
        }
    }
}

/// Keep every other value, from the first.
fn thin(c: &mut Vec<f64>) {
    let mut i = 0;
    c.retain(|_| {
        i += 1;
        i % 2 == 1
    });
}

/// The trend of a run in bounded memory: all of it while it fits in `max_rows`, then
/// its last `max_rows` rows (between `max_rows` and twice that while running) and an
/// overview of every k-th row, k doubling whenever the overview fills.
#[derive(Debug)]
struct TrendKeeper {
    max_rows: usize,
    tail: Rows,
    overview: Rows,
    stride: u64,
    rows: u64,
    extremes: TrendExtremes,
}

impl TrendKeeper {
    fn new(max_rows: usize, expected_rows: u64) -> Self {
        let max_rows = max_rows.max(2);
        let capacity = (expected_rows as usize).min(2 * max_rows);
        Self {
            max_rows,
            tail: Rows::with_capacity(capacity),
            overview: Rows::default(),
            stride: 1,
            rows: 0,
            extremes: TrendExtremes::new(),
        }
    }

    fn push(&mut self, row: TrendRow) {
        self.extremes.add(row);
        // Until the run outgrows `max_rows` the tail is the whole trend and the
        // overview is not needed (nor allocated: the time loop of a run that fits
        // allocates nothing).
        if self.rows >= self.max_rows as u64 && self.rows.is_multiple_of(self.stride) {
            self.overview.push_row(&row);
            if self.overview.len() >= self.max_rows {
                self.overview.thin();
                self.stride *= 2;
            }
        }
        self.tail.push_row(&row);
        self.rows += 1;
        if self.rows == self.max_rows as u64 {
            self.overview = self.tail.clone();
            self.overview.thin();
            self.stride = 2;
        }
        if self.tail.len() >= 2 * self.max_rows {
            self.tail.drop_front(self.max_rows);
        }
    }

    /// The kept trend and, when it is not the whole run, the overview.
    fn finish(mut self) -> (Rows, Option<Rows>, TrendExtremes, u64) {
        if self.rows <= self.max_rows as u64 {
            return (self.tail, None, self.extremes, self.rows);
        }
        let extra = self.tail.len().saturating_sub(self.max_rows);
        self.tail.drop_front(extra);
        (self.tail, Some(self.overview), self.extremes, self.rows)
    }
}

/// Everything a run produces.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Sampled trend: all of it, or for a run of more than [`MAX_TREND_ROWS`] rows
    /// its last [`MAX_TREND_ROWS`] rows (the metrics' window).
    pub trend: Trend,
    /// For a run whose `trend` is only its end: every k-th row of the whole run (k a
    /// power of two, at most [`MAX_TREND_ROWS`] rows), for plots. `None` otherwise.
    pub overview: Option<Trend>,
    /// Extremes of each column over the whole run.
    pub extremes: TrendExtremes,
    /// Trend rows of the whole run (all passed to the sink of [`run_streaming`]).
    pub trend_rows: u64,
    /// With the axial model on, the axial columns beside `trend` (and beside
    /// `overview`, the second); `None` for torsion alone.
    pub axial: Option<(AxialTrend, Option<AxialTrend>)>,
    /// Profiles at the requested times, in time order.
    pub profiles: Vec<Profile>,
    /// State at the end.
    pub final_state: State,
    /// Run statistics.
    pub stats: RunStats,
    /// Whether the run went to its end or an observer stopped it.
    pub end: End,
}

/// Samples the trend every `every` controller samples into bounded buffers
/// ([`MAX_TREND_ROWS`]), passing each row to a sink as it is sampled; checks at each
/// row that every cell is finite ([`Simulator::check_finite`]).
#[derive(Debug)]
pub struct TrendObserver<S: FnMut(&TrendRow)> {
    every: u64,
    keeper: TrendKeeper,
    sink: S,
}

impl<S: FnMut(&TrendRow)> TrendObserver<S> {
    /// A row every `every` controller samples (at least 1), at most `max_rows` rows
    /// held per buffer, each row passed to `sink`.
    pub fn new(every: u64, max_rows: usize, sink: S) -> Self {
        Self {
            every: every.max(1),
            keeper: TrendKeeper::new(max_rows, 0),
            sink,
        }
    }

    /// The kept trend, the overview of a long run (or `None`), the extremes of every
    /// column and the number of rows sampled.
    pub fn into_parts(self) -> (Trend, Option<Trend>, TrendExtremes, u64) {
        let (tail, overview, extremes, rows) = self.keeper.finish();
        (tail.trend, overview.map(|o| o.trend), extremes, rows)
    }

    /// As [`TrendObserver::into_parts`], with the axial columns of the kept trend
    /// and of the overview (empty for torsion alone).
    pub fn into_parts_with_axial(
        self,
    ) -> (
        Trend,
        Option<Trend>,
        AxialTrend,
        Option<AxialTrend>,
        TrendExtremes,
        u64,
    ) {
        let (tail, overview, extremes, rows) = self.keeper.finish();
        let (overview, axial_overview) = match overview {
            Some(o) => (Some(o.trend), Some(o.axial)),
            None => (None, None),
        };
        (
            tail.trend,
            overview,
            tail.axial,
            axial_overview,
            extremes,
            rows,
        )
    }

    fn sample(
        &mut self,
        sample: u64,
        row: impl FnOnce() -> Result<TrendRow, ModelError>,
    ) -> Result<Flow, ModelError> {
        if sample.is_multiple_of(self.every) {
            let row = row()?;
            (self.sink)(&row);
            self.keeper.push(row);
        }
        Ok(Flow::Continue)
    }
}

impl<S: FnMut(&TrendRow)> Observer for TrendObserver<S> {
    fn start(&mut self, _: &mut Simulator, samples: u64) {
        if self.keeper.rows == 0 {
            self.keeper = TrendKeeper::new(self.keeper.max_rows, samples / self.every + 1);
        }
    }
    fn observe(&mut self, sim: &Simulator, sample: u64) -> Result<Flow, ModelError> {
        self.sample(sample, || {
            sim.check_finite()?;
            Ok(TrendRow::of(sim))
        })
    }
    fn observe_coupled(&mut self, sim: &CoupledSimulator, sample: u64) -> Result<Flow, ModelError> {
        self.sample(sample, || {
            sim.check_finite()?;
            Ok(TrendRow::of_coupled(sim))
        })
    }
}

/// Takes a depth [`Profile`] at each of the given samples, and passes each to its
/// sink as it is taken (to write it out while the run goes on).
pub struct Snapshots<S> {
    /// `(sample, index in the request)`, in sample order.
    schedule: Vec<(u64, usize)>,
    next: usize,
    profiles: Vec<Profile>,
    sink: S,
}

impl<S: FnMut(&Profile)> Snapshots<S> {
    /// Snapshots at `times_s` (any order), each at the nearest controller sample of
    /// period `controller_period_s`, each passed to `sink` as it is taken; the
    /// profiles come out in time order.
    pub fn at_times(times_s: &[f64], controller_period_s: f64, sink: S) -> Self {
        let mut schedule: Vec<(u64, usize)> = times_s
            .iter()
            .enumerate()
            .map(|(i, t)| ((t / controller_period_s).round() as u64, i))
            .collect();
        schedule.sort_unstable();
        Self {
            profiles: Vec::with_capacity(schedule.len()),
            schedule,
            next: 0,
            sink,
        }
    }

    /// The profiles taken, in time order.
    pub fn into_profiles(self) -> Vec<Profile> {
        self.profiles
    }

    fn take(&mut self, sim: &Simulator, sample: u64, axial: impl Fn() -> Option<AxialProfile>) {
        while self.next < self.schedule.len() && self.schedule[self.next].0 == sample {
            let profile = Profile {
                time_s: sim.time_s(),
                md_m: sim.grid().cell_md_m.clone(),
                torque_nm: sim.torque_profile(),
                speed_rad_s: sim.speed_profile(),
                axial: axial(),
            };
            (self.sink)(&profile);
            self.profiles.push(profile);
            self.next += 1;
        }
    }
}

impl<S: FnMut(&Profile)> Observer for Snapshots<S> {
    fn observe(&mut self, sim: &Simulator, sample: u64) -> Result<Flow, ModelError> {
        self.take(sim, sample, || None);
        Ok(Flow::Continue)
    }
    fn observe_coupled(&mut self, sim: &CoupledSimulator, sample: u64) -> Result<Flow, ModelError> {
        self.take(sim.torsion(), sample, || {
            Some(AxialProfile {
                force_n: sim.axial_force_profile(),
                speed_m_s: sim.axial_speed_profile(),
            })
        });
        Ok(Flow::Continue)
    }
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
    progress: impl FnMut(f64),
) -> Result<RunOutput, ModelError> {
    run_streaming(model, numerics, settings, progress, |_| {})
}

/// As [`run`], and every trend row is passed to `sink` as it is sampled (to write it
/// out); the output holds at most [`MAX_TREND_ROWS`] of them in each of its buffers.
pub fn run_streaming(
    model: &Model,
    numerics: &Numerics,
    settings: &RunSettings,
    progress: impl FnMut(f64),
    sink: impl FnMut(&TrendRow),
) -> Result<RunOutput, ModelError> {
    run_bounded(model, numerics, settings, MAX_TREND_ROWS, progress, sink)
}

/// As [`run_streaming`], keeping at most `max_rows` trend rows per buffer.
#[doc(hidden)]
pub fn run_bounded(
    model: &Model,
    numerics: &Numerics,
    settings: &RunSettings,
    max_rows: usize,
    progress: impl FnMut(f64),
    sink: impl FnMut(&TrendRow),
) -> Result<RunOutput, ModelError> {
    run_observed(
        model,
        numerics,
        settings,
        max_rows,
        sink,
        |_| {},
        &mut Progress::new(progress),
    )
}

/// The run of `settings` in the one time loop ([`Simulator::run`]): the trend
/// ([`TrendObserver`], at most `max_rows` rows per buffer, each row passed to
/// `row_sink`) and the profile snapshots ([`Snapshots`], each passed to
/// `profile_sink`) are recorded, and `observer`
/// (progress, the energy ledger, an early stop; `&mut ()` for none) sees every
/// sample after them. A run stopped by `observer` returns what was recorded up to
/// the stop, with [`RunOutput::end`] saying so.
pub fn run_observed(
    model: &Model,
    numerics: &Numerics,
    settings: &RunSettings,
    max_rows: usize,
    row_sink: impl FnMut(&TrendRow),
    profile_sink: impl FnMut(&Profile),
    observer: &mut impl Observer,
) -> Result<RunOutput, ModelError> {
    let ts = model.top_drive.controller_period_s;
    let samples = (settings.duration_s / ts).round() as u64;
    let every = ((settings.output_period_s / ts).round() as u64).max(1);
    let mut observers = (
        TrendObserver::new(every, max_rows, row_sink),
        Snapshots::at_times(&settings.profile_times_s, ts, profile_sink),
        observer,
    );
    // Torsion alone, or the coupled model when the case has a `[hoist]`: the same
    // loop and observers, and the torsional part gives the run's figures.
    let (end, final_state, stats) = match model.axial() {
        None => {
            let mut sim = Simulator::new(model, numerics);
            let end = sim.run(samples, &mut observers)?;
            (end, sim.state().clone(), RunStats::of(&sim))
        }
        Some(axial) => {
            let mut sim = CoupledSimulator::new(model, numerics, axial.clone())?;
            let end = sim.run(samples, &mut observers)?;
            let torsion = sim.torsion();
            let mut stats = RunStats::of(torsion);
            stats.max_courant = (sim.axial_sections().iter())
                .map(|a| a.courant)
                .fold(stats.max_courant, f64::max);
            (end, torsion.state().clone(), stats)
        }
    };
    let (trend, snapshots, _) = observers;
    let (trend, overview, axial_trend, axial_overview, extremes, trend_rows) =
        trend.into_parts_with_axial();
    Ok(RunOutput {
        trend,
        overview,
        axial: model.axial().map(|_| (axial_trend, axial_overview)),
        extremes,
        trend_rows,
        profiles: snapshots.into_profiles(),
        final_state,
        stats,
        end,
    })
}

impl RunStats {
    fn of(sim: &Simulator) -> Self {
        let grid = sim.grid();
        Self {
            cells: grid.cells(),
            dt_s: grid.dt_s,
            substeps: grid.substeps,
            steps: sim.state().steps,
            max_courant: grid.max_courant(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samples;

    /// A long run in bounded memory gives the same rows to its sink, the same end and
    /// extremes, and an overview that is every k-th row of the whole trend.
    #[test]
    fn a_long_run_keeps_its_end_an_overview_and_streams_every_row() {
        let mut spec = samples::uniform(1000.0, 60.0, 0.3);
        spec.simulation.cells = 100;
        spec.simulation.duration_s = 10.0;
        let case = Case::new(&spec).unwrap();
        let full = run(&case.model, &case.numerics, &case.run, |_| {}).unwrap();
        let n = full.trend.len();
        assert!(full.overview.is_none());
        let max = 64;
        assert!(n > 4 * max, "{n} rows");
        let mut streamed = Trend::default();
        let bounded = run_bounded(
            &case.model,
            &case.numerics,
            &case.run,
            max,
            |_| {},
            |r| streamed.push_row(r),
        )
        .unwrap();
        assert_eq!(streamed, full.trend, "every row streamed, in order");
        assert_eq!(bounded.trend_rows, n as u64);
        assert_eq!(bounded.trend.len(), max);
        assert_eq!(bounded.trend.time_s[..], full.trend.time_s[n - max..]);
        assert_eq!(
            bounded.trend.bit_speed_rad_s[..],
            full.trend.bit_speed_rad_s[n - max..]
        );
        assert_eq!(bounded.extremes, full.extremes);
        let ov = bounded.overview.unwrap();
        assert!(ov.len() <= max && ov.len() >= max / 4, "{}", ov.len());
        let stride = (ov.time_s[1] - ov.time_s[0]) / (full.trend.time_s[1] - full.trend.time_s[0]);
        let k = stride.round() as usize;
        assert!(k.is_power_of_two() && (stride - k as f64).abs() < 1e-6);
        for (i, &t) in ov.time_s.iter().enumerate() {
            assert_eq!(t, full.trend.time_s[i * k]);
        }
        assert_eq!(full.extremes.max.motor_torque_nm, {
            full.trend
                .motor_torque_nm
                .iter()
                .copied()
                .fold(f64::MIN, f64::max)
        });
    }
}
