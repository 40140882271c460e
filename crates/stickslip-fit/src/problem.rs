//! One fitting problem: a base case, a record, how the model is driven, and the two
//! error windows of paper section 5.2. [`Problem::evaluate`] is the one simulation
//! every search is built on.
//!
//! The recorded torque is the top-drive (motor) torque τ_m as the rig logs it: the
//! drive's current, so it holds the top drive's inertia (paper section 5.1). It is
//! compared with the simulated τ_m = τ(0) + I_TD dω_TD/dt (paper eq. 10).
//!
//! **Drive** ([`DriveMode`]). By default the recorded torque drives the model's top
//! drive, held on the recorded speed by a slow feedback ([`DriveMode::TrackedSpeed`]),
//! so that the speed's measurement noise reaches the string only low-passed; the
//! recorded speed prescribed as it is ([`DriveMode::RecordedSpeed`]) and the case's
//! own controller ([`DriveMode::Controller`]) are the others.
//!
//! **Windows.** With P the limit-cycle period of the record (the autocorrelation of
//! its torque from the rise to the break-off peak on, [`stickslip::Metrics`]) and
//! t_pk the break-off peak (the largest string torque within one period of the
//! string torque first reaching half its [`BREAK_OFF_QUANTILE`], so that a short
//! spike elsewhere does not set it), the *initial* window runs from the start of the record to
//! t_pk + P (the build-up, the break-off peak, the drop-off and the next release: the
//! first cycle and a half) and the *subsequent* window from there to the end, or over
//! a given number of cycles. Without a period (no oscillation) the whole record is the
//! initial window.
//!
//! **Dropouts.** A log loses a sample now and then, and its speed reads zero (or
//! anything) for a row. That row would drive the model's top drive and set
//! I_TD dω/dt in the string torque by tens of kN m; a row whose speed departs from the
//! median of the five rows around it by more than [`DROPOUT_SIGMAS`] times the
//! speed's noise and at least [`DROPOUT_MIN_RPM`] is taken for one and replaced by
//! that median ([`Problem::speed_dropouts`] lists them). The torque is not repaired:
//! at 10 Hz a break-off peak may be one sample wide.
//!
//! **What a record must hold.** The model starts from rest, so the record must start
//! with the top drive at rest ([`REST_FRACTION`] of its top speed), be at least
//! [`MIN_DURATION_S`] long, and hold a break-off peak the torque drops from
//! ([`MIN_DROP_FRACTION`]); [`Problem::new`] rejects any other record, which would
//! fit to nonsense.
//!
//! **Smoothing.** Under [`DriveMode::RecordedSpeed`] the motor torque of the prescribed
//! speed holds I_TD dω/dt, which differentiates the record's speed noise: 0.3 rpm of
//! noise at 100 Hz is about 13 kN m of torque noise on a 2900 kg m² top drive. The
//! recorded speed is then prescribed as it is (the string is driven by the real
//! motion; smoothing it would change the friction's response, which is not linear),
//! and the simulated and the recorded torque are both passed through the same
//! low-pass filter before they are compared ([`low_pass`]: a centred moving average of `smoothing_s` applied
//! [`SMOOTHING_PASSES`] times, a bell-shaped kernel of zero phase; once for a record
//! sampled more coarsely than [`MIN_SAMPLES_PER_PASS`] samples a pass). A linear filter
//! commutes with d/dt, so the inertia terms of both stay alike, and what is left of
//! the differentiated noise is the same for every trial: it raises the floor of the
//! error and moves no optimum. Its size sets how sharply the error tells good
//! parameters from bad: for 0.3 rpm over 0.2 s about 0.6 kN m after one pass, 0.1 kN m
//! after three (the kernel's standard deviation grows only from 0.06 to 0.1 s: one
//! pass's sharp edges let through the noise's high frequencies, which
//! differentiation amplifies).
//!
//! **Error.** Per window the root-mean-square difference e_w = √(Σ (τ_sim − τ_rec)²/n_w)
//! \[N m\]; the objective is E = √((e_i² + e_s²)/2), so each window counts alike
//! whatever its length. The paper's colour axis is the L2 norm √Σ(τ_sim − τ_rec)²,
//! which is e_w √n_w and is reported too.

use crate::error::FitError;
use crate::parameter::{Bounded, Parameter};
use serde::Serialize;
use std::ops::Range;
use stickslip::top_drive::{Drive, Setpoint, Tracking};
use stickslip::{
    Case, CaseSpec, End, Flow, Metrics, MetricsSettings, ModelError, Observer, RPM, Simulator,
    Trend,
};

/// Fewest record rows a fit accepts.
pub const MIN_ROWS: usize = 20;

/// Rows between the lags of the alignment's first, sparse pass
/// (`Problem::aligned_sum_sq`): a speed-up only, every lag is tried.
const ALIGN_STRIDE: isize = 16;

/// Shortest record a fit accepts \[s\]: the build-up, the break-off and about a cycle
/// after it take longer than this on any real string.
pub const MIN_DURATION_S: f64 = 5.0;

/// The start of a record over which its top-drive speed is averaged to tell whether
/// the top drive starts at rest \[s\].
pub const REST_SPAN_S: f64 = 0.05;

/// The top drive is at rest at a record's start when its mean speed over the first
/// [`REST_SPAN_S`] is at most this fraction of the record's largest speed (and at
/// least [`REST_FLOOR_RPM`] is always allowed, for noise).
pub const REST_FRACTION: f64 = 0.05;

/// Speed always taken as rest at a record's start \[rpm\].
pub const REST_FLOOR_RPM: f64 = 0.5;

/// After the break-off peak the (smoothed) torque must fall by at least this
/// fraction of its rise to the peak, or the record holds no break-off.
pub const MIN_DROP_FRACTION: f64 = 0.1;

/// What sets the top-drive speed in the fitted simulations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum DriveMode {
    /// The recorded top-drive speed is prescribed (smoothed), the motor torque is what
    /// that motion takes. Needs no controller gains, setpoint filter or torque limit
    /// of the rig, which are seldom known, and the simulated surface boundary is the
    /// recorded one. But the speed's measurement noise is prescribed too, and while
    /// the string slips the velocity-weakening friction amplifies it and moves the
    /// later slips (docs/sweep-and-fit.md).
    RecordedSpeed,
    /// The case's top drive and PI controller, with the case's setpoint, as in a
    /// simulation. Only as good as the case's gains and setpoint.
    Controller,
    /// The default: the recorded motor torque drives the top drive, with a feedback
    /// that keeps it on the recorded speed at low frequencies
    /// ([`Drive::TrackedSpeed`]). Needs no controller gains either, and the speed's
    /// noise reaches the string only low-passed, so the best error near the truth is
    /// the noise floor (docs/sweep-and-fit.md).
    #[default]
    TrackedSpeed,
}

impl DriveMode {
    /// Every mode, in the order the options list them.
    pub const ALL: [DriveMode; 3] = [
        DriveMode::RecordedSpeed,
        DriveMode::TrackedSpeed,
        DriveMode::Controller,
    ];

    /// The mode named `name` ([`DriveMode::name`]).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The names of every mode, for an error message: `a, b or c`.
    pub fn names() -> String {
        let names: Vec<&str> = Self::ALL.iter().map(|m| m.name()).collect();
        format!(
            "{} or {}",
            names[..names.len() - 1].join(", "),
            names[names.len() - 1]
        )
    }

    /// The name of the mode, as `--drive` and `fit.json` spell it.
    pub fn name(self) -> &'static str {
        match self {
            DriveMode::RecordedSpeed => "recorded-speed",
            DriveMode::Controller => "controller",
            DriveMode::TrackedSpeed => "tracked-speed",
        }
    }

    /// Why this mode, for the record of a fit.
    pub fn reason(self) -> &'static str {
        match self {
            DriveMode::RecordedSpeed => {
                "the recorded top-drive speed is prescribed: the rig's controller gains, \
                 setpoint filter and torque limit are not needed, and the surface boundary \
                 of every simulation is the recorded one, so the torque error measures the \
                 string and its friction alone"
            }
            DriveMode::Controller => {
                "the case's PI controller drives the top drive with the case's setpoint: the \
                 simulated speed is compared with the recorded one, not imposed"
            }
            DriveMode::TrackedSpeed => {
                "the recorded motor torque drives the top drive, held on the recorded speed by \
                 a slow feedback: the speed's measurement noise reaches the string only \
                 low-passed, and no controller gains of the rig are needed"
            }
        }
    }
}

impl std::fmt::Display for DriveMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How the problem is set up.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemSettings {
    /// What drives the top drive.
    pub drive: DriveMode,
    /// Width of each pass of the low-pass filter ([`low_pass`]) applied to the
    /// recorded and the simulated torque before they are compared \[s\]; 0 for none
    /// (module docs).
    pub smoothing_s: f64,
    /// Width of the centred moving average applied to the recorded speed before it
    /// drives the simulation \[s\]; 0 for none (module docs).
    pub speed_smoothing_s: f64,
    /// Limit-cycle period \[s\]; `None` to take it from the record.
    pub period_s: Option<f64>,
    /// Cycles in the subsequent window; `None` for the rest of the record.
    pub subsequent_cycles: Option<f64>,
    /// Bandwidth k of [`DriveMode::TrackedSpeed`]'s speed feedback \[rad/s\].
    pub tracking_bandwidth_rad_s: f64,
    /// Compare the subsequent window at the best shift of the simulation.
    pub align_subsequent: bool,
    /// Take the mean torque logged at rest before the start-up as the torque
    /// sensor's zero and remove it from the record (module docs). Not with the
    /// locked-in torque among the parameters, which that rest torque measures.
    pub remove_offset: bool,
}

impl ProblemSettings {
    /// The speed feedback's bandwidth when the drive is [`DriveMode::TrackedSpeed`]
    /// (the other drives have none) \[rad/s\].
    pub fn tracking_bandwidth(&self) -> Option<f64> {
        (self.drive == DriveMode::TrackedSpeed).then_some(self.tracking_bandwidth_rad_s)
    }
}

impl Default for ProblemSettings {
    fn default() -> Self {
        Self {
            drive: DriveMode::default(),
            smoothing_s: 0.2,
            speed_smoothing_s: 0.0,
            period_s: None,
            subsequent_cycles: Some(2.0),
            tracking_bandwidth_rad_s: 3.0,
            align_subsequent: true,
            remove_offset: true,
        }
    }
}

/// The two error windows, in record rows and record time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Windows {
    /// Limit-cycle period used \[s\]; `None` when the record shows none.
    pub period_s: Option<f64>,
    /// Time of the break-off peak \[s, record time\].
    pub peak_time_s: f64,
    /// Time the string torque first reaches half its [`BREAK_OFF_QUANTILE`]: the
    /// rise to the break-off \[s, record time\].
    pub rise_time_s: f64,
    /// Initial window `[start, end)` \[s, record time\].
    pub initial_s: (f64, f64),
    /// Subsequent window `[start, end)` \[s, record time\]; empty when start = end.
    pub subsequent_s: (f64, f64),
    /// Rows of the initial window.
    #[serde(skip)]
    pub initial: Range<usize>,
    /// Rows of the subsequent window.
    #[serde(skip)]
    pub subsequent: Range<usize>,
}

impl Windows {
    /// Find the windows of `record`, with `string_torque_nm` the record's torque
    /// without the top drive's inertia term ([`Problem::string_torque_nm`]), in
    /// which the break-off, not the top drive's start-up spike, is the peak: the
    /// largest torque within one period of the torque first reaching half its
    /// [`BREAK_OFF_QUANTILE`] (not half its maximum, which one spike of the record
    /// anywhere would set).
    pub fn find(record: &Trend, string_torque_nm: &[f64], settings: &ProblemSettings) -> Self {
        let t = &record.time_s;
        let tau = string_torque_nm;
        let n = t.len();
        let level = quantile(tau, BREAK_OFF_QUANTILE);
        let rise = tau.iter().position(|&x| x >= 0.5 * level).unwrap_or(0);
        let period_s = settings
            .period_s
            .or_else(|| record_period_s(record, t[rise]));
        let search_end = match period_s {
            Some(p) => t.partition_point(|&x| x < t[rise] + p),
            None => n,
        }
        .max(rise + 1);
        let peak = (rise..search_end)
            .max_by(|&a, &b| tau[a].total_cmp(&tau[b]).then(b.cmp(&a)))
            .unwrap_or(rise);
        let peak_time_s = t[peak];
        let split = period_s.map_or(n, |p| t.partition_point(|&x| x < peak_time_s + p));
        let end = match (period_s, settings.subsequent_cycles) {
            (Some(p), Some(c)) => t.partition_point(|&x| x < peak_time_s + p + c * p),
            _ => n,
        }
        .max(split);
        let time_at = |i: usize| if i < n { t[i] } else { t[n - 1] };
        Self {
            period_s,
            peak_time_s,
            rise_time_s: t[rise],
            initial_s: (t[0], time_at(split)),
            subsequent_s: (time_at(split), time_at(end)),
            initial: 0..split,
            subsequent: split..end,
        }
    }
}

/// The quantile of the string torque whose half marks the rise to the break-off
/// ([`Windows::find`]): the largest torque once the highest 1 % of rows (0.45 s of a
/// 45 s record) are set aside, so that a spike shorter than that moves neither the
/// rise nor the period taken from it. (One within a period after the rise is still
/// the largest torque there, and so the break-off; the record's speed dropouts are
/// repaired before, [`speed_dropouts`].)
pub const BREAK_OFF_QUANTILE: f64 = 0.99;

/// The `q`-quantile of `values`: the value of rank q (n − 1) rounded, counted from
/// 0 in increasing order (`values` not empty).
fn quantile(values: &[f64], q: f64) -> f64 {
    let mut v = values.to_vec();
    let k = ((q * (v.len() - 1) as f64).round() as usize).min(v.len() - 1);
    *v.select_nth_unstable_by(k, f64::total_cmp).1
}

/// The limit-cycle period of a record from the autocorrelation of its torque from
/// `from_s` (the rise to the break-off peak) to the end: the longest stretch that
/// holds cycles, so that periods up to half of it are found.
fn record_period_s(record: &Trend, from_s: f64) -> Option<f64> {
    // Metrics reads bit events from the bit speed; only the autocorrelation of the
    // torque is used here, so a record without bit speed lends the top-drive speed.
    let mut trend = record.clone();
    if trend.bit_speed_rad_s.len() != trend.time_s.len() {
        trend.bit_speed_rad_s = trend.top_drive_speed_rad_s.clone();
    }
    trend.surface_torque_nm.clear();
    let (t0, t1) = (trend.time_s[0], trend.time_s[trend.len() - 1]);
    let settings = MetricsSettings {
        window_fraction: ((t1 - from_s) / (t1 - t0)).clamp(0.05, 1.0),
        ..MetricsSettings::default()
    };
    Metrics::with_settings(&trend, &settings)
        .ok()
        .and_then(|m| m.period_autocorrelation_s)
}

/// The error of one simulation against the record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// The trial values, in the order of the problem's parameters.
    pub values: Vec<f64>,
    /// Objective E = √((e_i² + e_s²)/2) \[N m\] (module docs).
    pub objective_nm: f64,
    /// RMS torque error over the initial window \[N m\].
    pub rms_initial_nm: f64,
    /// RMS torque error over the subsequent window \[N m\]; `None` if it is empty.
    pub rms_subsequent_nm: Option<f64>,
    /// L2 norm of the error over the initial window \[N m\] (the paper's colour axis).
    pub l2_initial_nm: f64,
    /// L2 norm of the error over the subsequent window \[N m\].
    pub l2_subsequent_nm: Option<f64>,
    /// False when the simulation was stopped early (the objective is then a lower
    /// bound, see [`Problem::evaluate_within`]) or failed.
    pub complete: bool,
}

impl Evaluation {
    /// The score of a simulation that failed (blew up): `score` for every error.
    pub fn failed(values: &[f64], score: f64) -> Self {
        Self {
            values: values.to_vec(),
            objective_nm: score,
            rms_initial_nm: score,
            rms_subsequent_nm: None,
            l2_initial_nm: score,
            l2_subsequent_nm: None,
            complete: false,
        }
    }
}

/// A base case, a record and the windows: everything a trial simulation needs.
#[derive(Debug, Clone)]
pub struct Problem {
    base: CaseSpec,
    record: Trend,
    parameters: Vec<Bounded>,
    settings: ProblemSettings,
    /// What drives the top drive of every trial, schedules in time since the record's
    /// start.
    drive: Drive,
    /// The recorded torque the simulations are compared with, offset removed and
    /// smoothed \[N m\].
    target_nm: Vec<f64>,
    /// The record's string torque at the surface (see [`Problem::string_torque_nm`]).
    string_torque_nm: Vec<f64>,
    /// The torque offset removed from the record \[N m\].
    offset_nm: Option<f64>,
    windows: Windows,
    duration_s: f64,
    /// The case's controller sample period, the step of every trial's output \[s\].
    sample_period_s: f64,
    /// See [`Problem::noise_floor_nm`].
    noise_floor_nm: f64,
    /// See [`Problem::speed_dropouts`].
    speed_dropouts: Vec<Dropout>,
}

impl Problem {
    /// Set up the problem of fitting `parameters` of `base` to `record` (a trend
    /// whose motor torque is the recorded torque; the bit speed may be empty).
    /// `base` is the case as given (its numerics are used as they are).
    pub fn new(
        base: &CaseSpec,
        record: &Trend,
        parameters: &[Bounded],
        settings: &ProblemSettings,
    ) -> Result<Self, FitError> {
        check_record(record)?;
        // A row whose speed the log lost (module docs, "Dropouts") would drive the
        // model and set the string torque: it is replaced by its neighbours' median.
        let speed_dropouts = speed_dropouts(record);
        let repaired;
        let record = if speed_dropouts.is_empty() {
            record
        } else {
            let mut r = record.clone();
            for d in &speed_dropouts {
                r.top_drive_speed_rad_s[d.row] = d.neighbours_rpm * RPM;
            }
            repaired = r;
            &repaired
        };
        if parameters.is_empty() {
            return Err(FitError::BadParameters("none given".into()));
        }
        for (i, p) in parameters.iter().enumerate() {
            p.validate()?;
            if parameters[..i].iter().any(|q| q.parameter == p.parameter) {
                return Err(FitError::BadParameters(format!(
                    "{} is given twice",
                    p.parameter
                )));
            }
        }
        let s = settings;
        if !(s.smoothing_s >= 0.0 && s.smoothing_s.is_finite()) {
            return Err(FitError::BadSetting {
                name: "smoothing_s",
                value: s.smoothing_s,
                allowed: "must be 0 (none) or a positive number of seconds",
            });
        }
        for (name, v) in [
            ("period_s", s.period_s),
            ("subsequent_cycles", s.subsequent_cycles),
            ("tracking_bandwidth_rad_s", Some(s.tracking_bandwidth_rad_s)),
        ] {
            if let Some(v) = v
                && !(v > 0.0 && v.is_finite())
            {
                return Err(FitError::BadSetting {
                    name,
                    value: v,
                    allowed: "must be greater than 0",
                });
            }
        }
        // Validate the base case once, so that a bad case fails here and not in a
        // worker thread.
        let case = Case::new(base)?;
        let ts = case.model.top_drive().controller_period_s();
        let t0 = record.time_s[0];
        let span = record.time_s[record.len() - 1] - t0;
        let duration_s = (span / ts).ceil().max(1.0) * ts;
        let fits_locked_torque = parameters
            .iter()
            .any(|b| b.parameter == Parameter::LockedTorqueFraction);
        let rest_nm = rest_offset_nm(record);
        let offset_nm = if s.remove_offset && !fits_locked_torque {
            rest_nm
        } else {
            None
        };
        let zeroed: Vec<f64> = record
            .motor_torque_nm
            .iter()
            .map(|x| x - offset_nm.unwrap_or(0.0))
            .collect();
        let schedule = |values: &[f64]| {
            Setpoint::Schedule(
                record
                    .time_s
                    .iter()
                    .map(|t| t - t0)
                    .zip(values.iter().copied())
                    .collect(),
            )
        };
        let recorded_speed = || {
            schedule(&moving_average(
                &record.time_s,
                &record.top_drive_speed_rad_s,
                s.speed_smoothing_s,
                Ends::Shrink,
            ))
        };
        let mut drive = match s.drive {
            DriveMode::RecordedSpeed => Drive::PrescribedSpeed(recorded_speed()),
            DriveMode::Controller => Drive::Controller,
            DriveMode::TrackedSpeed => {
                // The torque's change from its level at rest (the sensor's zero and
                // any torque the string holds): the model adds what its string holds.
                let from_rest: Vec<f64> = record
                    .motor_torque_nm
                    .iter()
                    .map(|x| x - rest_nm.unwrap_or(0.0))
                    .collect();
                Drive::TrackedSpeed(Tracking {
                    speed: recorded_speed(),
                    torque: schedule(&from_rest),
                    bandwidth_rad_s: s.tracking_bandwidth_rad_s,
                })
            }
        };
        let mut target_nm = low_pass(&record.time_s, &zeroed, s.smoothing_s);
        let width_s = s.smoothing_s.max(STRING_TORQUE_SMOOTHING_S);
        let mut string_torque_nm = string_torque(
            &record.time_s,
            &zeroed,
            &record.top_drive_speed_rad_s,
            case.model.top_drive().inertia_kg_m2(),
            width_s,
        );
        let windows = Windows::find(record, &string_torque_nm, settings);
        check_start_up(record, &target_nm, &windows)?;
        // Only the rows up to the end of the compared windows matter, with room for
        // the smoothing and the alignment's shift of half a period: a long record is
        // simulated only that far (every trial, so this is where a fit's time goes).
        let compared_end = windows.subsequent.end.max(windows.initial.end);
        let mut record = record.clone();
        let mut duration_s = duration_s;
        if compared_end < record.len() {
            let margin_s = 2.0 * low_pass_reach_s(&record.time_s, s.smoothing_s)
                + s.speed_smoothing_s
                + windows.period_s.unwrap_or(0.0)
                + 1.0;
            let keep_until = record.time_s[compared_end - 1] + margin_s;
            let keep = record.time_s.partition_point(|&t| t <= keep_until);
            if keep < record.len() {
                record.truncate(keep);
                target_nm.truncate(keep);
                string_torque_nm.truncate(keep);
                match &mut drive {
                    Drive::PrescribedSpeed(Setpoint::Schedule(rows)) => rows.truncate(keep),
                    Drive::TrackedSpeed(t) => {
                        for sp in [&mut t.speed, &mut t.torque] {
                            if let Setpoint::Schedule(rows) = sp {
                                rows.truncate(keep);
                            }
                        }
                    }
                    _ => {}
                }
                let span = record.time_s[keep - 1] - t0;
                duration_s = (span / ts).ceil().max(1.0) * ts;
            }
        }
        let noise_floor_nm = noise_floor_nm(&record, &windows, s.smoothing_s);
        Ok(Self {
            base: base.clone(),
            record,
            parameters: parameters.to_vec(),
            settings: settings.clone(),
            drive,
            target_nm,
            string_torque_nm,
            offset_nm,
            windows,
            duration_s,
            sample_period_s: ts,
            noise_floor_nm,
            speed_dropouts,
        })
    }

    /// The same problem simulated on `cells` cells (the record, windows and drive
    /// unchanged): the coarse model of a search.
    pub fn with_cells(&self, cells: usize) -> Result<Self, FitError> {
        let mut coarse = self.clone();
        coarse.base.simulation.cells = cells;
        Case::new(&coarse.base)?;
        Ok(coarse)
    }

    /// The same problem comparing the initial window alone: the subsequent window
    /// empty, the objective the initial window's error, and every trial simulated
    /// only as far as that window and its smoothing need ([`Problem::until`] its end).
    pub fn initial_window_only(&self) -> Self {
        self.until(self.windows.initial_s.1)
    }

    /// The same problem with both windows ending by `end_s` (record time): the
    /// initial window cut there, the subsequent window cut there too (empty if it
    /// would start after it), and every trial simulated only that far and the
    /// smoothing's reach beyond (and the alignment's half period either way, while a
    /// subsequent window is left).
    pub fn until(&self, end_s: f64) -> Self {
        let mut out = self.clone();
        let t = &self.record.time_s;
        let w = &mut out.windows;
        // The rows before `end_s`; all of them from the last row's time on.
        let cut = if end_s >= t[t.len() - 1] {
            t.len()
        } else {
            t.partition_point(|&x| x < end_s).max(1)
        };
        let time_at = |i: usize| if i < t.len() { t[i] } else { t[t.len() - 1] };
        w.initial = 0..w.initial.end.min(cut);
        w.initial_s.1 = time_at(w.initial.end);
        let sub_end = w.subsequent.end.min(cut).max(w.initial.end);
        w.subsequent = w.initial.end..sub_end;
        w.subsequent_s = (time_at(w.subsequent.start), time_at(sub_end));
        let ts = self.sample_period_s;
        let alignment_s = if w.subsequent.is_empty() {
            0.0
        } else {
            w.period_s.unwrap_or(0.0)
        };
        let end_s = time_at(w.initial.end.max(sub_end)) - t[0]
            + 2.0 * low_pass_reach_s(t, self.settings.smoothing_s)
            + alignment_s
            + 1.0;
        out.duration_s = self.duration_s.min((end_s / ts).ceil() * ts);
        out
    }

    /// The error that the record's torque noise alone leaves after this problem's
    /// smoothing \[N m\]: its standard deviation σ, from the median absolute deviation
    /// of the recorded torque's first differences over the compared rows
    /// (1.4826 MAD/√2, which white noise dominates at 10-100 Hz; at coarser rates the
    /// signal's own steps raise it), times the low pass's gain on white noise,
    /// √Σh² of its kernel h. A model that reproduces the record leaves about this
    /// much under the tracked-speed and the controller drives (docs/sweep-and-fit.md,
    /// 45-54 N m on the recovery benchmark's records of 300 N m noise, where the fits'
    /// errors are 0.9-1.6 times it and 7.1 on one); under the recorded-speed drive the
    /// prescribed speed's noise adds far more.
    pub fn noise_floor_nm(&self) -> f64 {
        self.noise_floor_nm
    }

    /// The rows of the record whose top-drive speed was taken as a dropout and
    /// replaced by the median of its neighbours (module docs, "Dropouts"); empty for
    /// most records.
    pub fn speed_dropouts(&self) -> &[Dropout] {
        &self.speed_dropouts
    }

    /// The record's top-drive speed at its top \[rpm\]: the 99th percentile of its
    /// magnitude (one row of noise or a dropout does not set it).
    pub fn top_speed_rpm(&self) -> f64 {
        let speed: Vec<f64> = self
            .record
            .top_drive_speed_rad_s
            .iter()
            .map(|w| w.abs())
            .collect();
        quantile(&speed, BREAK_OFF_QUANTILE) / RPM
    }

    /// Cells of the simulations.
    pub fn cells(&self) -> usize {
        self.base.simulation.cells
    }

    /// The torque sensor's offset removed from the record \[N m\]: the mean torque
    /// logged at rest before the start-up; `None` when none was removed (module docs).
    pub fn torque_offset_nm(&self) -> Option<f64> {
        self.offset_nm
    }

    /// The record's torque in the string at the surface: the logged torque, its
    /// offset removed, smoothed over [`STRING_TORQUE_SMOOTHING_S`] (or the comparison's
    /// smoothing if wider), less the top drive's inertia times its acceleration,
    /// I_TD dω/dt \[N m\]. Its largest value is the break-off, where the logged torque's
    /// is often the top drive's start-up spike.
    pub fn string_torque_nm(&self) -> &[f64] {
        &self.string_torque_nm
    }

    /// Simulated time of each trial \[s\]: the record up to the end of its compared
    /// windows.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// The parameters being fitted, with their bounds.
    pub fn parameters(&self) -> &[Bounded] {
        &self.parameters
    }
    /// The record.
    pub fn record(&self) -> &Trend {
        &self.record
    }
    /// The recorded torque the simulations are compared with, smoothed (module
    /// docs) \[N m\].
    pub fn target_torque_nm(&self) -> &[f64] {
        &self.target_nm
    }
    /// The error windows.
    pub fn windows(&self) -> &Windows {
        &self.windows
    }
    /// The settings.
    pub fn settings(&self) -> &ProblemSettings {
        &self.settings
    }
    /// The base case as given.
    pub fn base(&self) -> &CaseSpec {
        &self.base
    }

    /// The base case with `values` (one per parameter, clipped to the bounds) set.
    pub fn spec_with(&self, values: &[f64]) -> CaseSpec {
        let mut spec = self.base.clone();
        for (b, &v) in self.parameters.iter().zip(values) {
            b.parameter.set(&mut spec, b.clamp(v));
        }
        spec.simulation.duration_s = self.duration_s;
        spec.simulation.profile_times_s.clear();
        spec
    }

    /// The case of a trial: the base case with `values`, its drive, the output at
    /// every controller sample.
    fn case_with(&self, values: &[f64]) -> Result<Case, FitError> {
        let mut case = Case::new(&self.spec_with(values))?;
        let ts = case.model.top_drive().controller_period_s();
        case.run = case.run.with_output_period_s(ts, ts)?;
        match &self.drive {
            Drive::Controller => {}
            Drive::PrescribedSpeed(speed) => {
                case.model = case.model.with_prescribed_speed(speed.clone())?;
            }
            Drive::TrackedSpeed(tracking) => {
                case.model = case.model.with_tracked_speed(tracking.clone())?;
            }
        }
        Ok(case)
    }

    /// What one trial simulation costs (cells × steps, memory: the base case's
    /// friction, this problem's drive and duration, the output at every controller
    /// sample), for the check of a fit's work before it starts
    /// ([`crate::search::PLANNED_SIMULATIONS`] of them). Allocates nothing of the
    /// grid.
    pub fn trial_estimate(&self) -> Result<stickslip::resources::Estimate, FitError> {
        let base: Vec<f64> = self
            .parameters
            .iter()
            .map(|b| self.base_value(b.parameter))
            .collect();
        let c = self.case_with(&base)?;
        Ok(stickslip::resources::Estimate::of(
            &c.model,
            &c.numerics,
            &c.run,
        ))
    }

    /// Simulate the record with `values`: the trend, its times shifted to record time,
    /// sampled every controller period.
    pub fn simulate(&self, values: &[f64]) -> Result<Trend, FitError> {
        let mut trend = stickslip::simulate(&self.case_with(values)?)?.trend;
        let t0 = self.record.time_s[0];
        trend.time_s.iter_mut().for_each(|t| *t += t0);
        Ok(trend)
    }

    /// Simulate with `values` in full: the compared torque ([`Problem::compared_torque`])
    /// at the record's rows, as the windows' error measures it.
    pub fn compared_run(&self, values: &[f64]) -> Result<Vec<f64>, FitError> {
        let trial = self.run_trial(values, f64::INFINITY)?;
        Ok(self.compared_torque(&trial.time_s, &trial.torque_nm))
    }

    /// Simulate with `values` and measure the error against the record.
    pub fn evaluate(&self, values: &[f64]) -> Result<Evaluation, FitError> {
        self.evaluate_within(values, f64::INFINITY)
    }

    /// As [`Problem::evaluate`], but stop the simulation once the initial window is
    /// past if its error alone puts the objective above `limit_nm`: the evaluation is
    /// then incomplete, its objective a lower bound (√(e_i²/2)) and no subsequent
    /// error. Searches use this to spend little on hopeless trial points.
    pub fn evaluate_within(&self, values: &[f64], limit_nm: f64) -> Result<Evaluation, FitError> {
        let trial = self.run_trial(values, limit_nm)?;
        if let Some(bound) = trial.stopped {
            return Ok(bound);
        }
        let simulated = self.compared_torque(&trial.time_s, &trial.torque_nm);
        Ok(self.evaluation(values, &simulated))
    }

    /// One trial simulation with `values`, sampled every controller period, stopped
    /// after the initial window when that window alone puts it above `limit_nm`.
    fn run_trial<'a>(&'a self, values: &'a [f64], limit_nm: f64) -> Result<Trial<'a>, FitError> {
        let case = self.case_with(values)?;
        let mut sim = Simulator::new(&case.model, &case.numerics);
        let ts = case.model.top_drive().controller_period_s();
        let samples = (self.duration_s / ts).round() as usize;
        let t0 = self.record.time_s[0];
        let mut trial = Trial {
            problem: self,
            values,
            limit_nm,
            ts,
            t0,
            // The initial window is known once the low pass past its end is.
            check_s: self.windows.initial_s.1 - t0
                + low_pass_reach_s(&self.record.time_s, self.settings.smoothing_s),
            checked: !self.stops_against(limit_nm),
            time_s: Vec::with_capacity(samples + 1),
            torque_nm: Vec::with_capacity(samples + 1),
            stopped: None,
        };
        sim.run(samples as u64, &mut trial)?;
        Ok(trial)
    }

    /// What [`Problem::evaluate_within`] with `limit_nm` gives, from the complete
    /// evaluation `e` of the same values: `e` itself, or the lower bound the trial
    /// would have been stopped with. A search that ran a trial against a higher
    /// limit (side by side with others, before a better point lowered it) brings the
    /// trial to what its own turn would have given.
    pub fn stopped_at(&self, e: &Evaluation, limit_nm: f64) -> Evaluation {
        if !e.complete || !self.stops_against(limit_nm) {
            return e.clone();
        }
        let bound = self.initial_bound_nm(e.rms_initial_nm);
        if bound > limit_nm {
            Evaluation {
                objective_nm: bound,
                rms_subsequent_nm: None,
                l2_subsequent_nm: None,
                complete: false,
                ..e.clone()
            }
        } else {
            e.clone()
        }
    }

    /// Whether a trial against `limit_nm` is checked after its initial window (and
    /// stopped there when that window alone puts it above the limit): a finite limit
    /// and a subsequent window to spare.
    fn stops_against(&self, limit_nm: f64) -> bool {
        limit_nm.is_finite() && !self.windows.subsequent.is_empty()
    }

    /// The lower bound of the objective that the initial window's error `rms_i_nm`
    /// alone sets: √(e_i²/2), or e_i without a subsequent window.
    fn initial_bound_nm(&self, rms_i_nm: f64) -> f64 {
        if self.windows.subsequent.is_empty() {
            rms_i_nm
        } else {
            rms_i_nm / std::f64::consts::SQRT_2
        }
    }

    /// The simulated motor torque (`torque_nm` at the record-time `time_s`) as it is
    /// compared with the record: at each record time (linear interpolation), smoothed
    /// as the record is.
    pub fn compared_torque(&self, time_s: &[f64], torque_nm: &[f64]) -> Vec<f64> {
        let at_record: Vec<f64> = self
            .record
            .time_s
            .iter()
            .scan(0, |cursor, &t| {
                Some(interpolate_from(time_s, torque_nm, t, cursor))
            })
            .collect();
        low_pass(&self.record.time_s, &at_record, self.settings.smoothing_s)
    }

    /// The error of `simulated` (at the record's times) over the windows.
    pub fn evaluation(&self, values: &[f64], simulated: &[f64]) -> Evaluation {
        let sum_sq = |rows: &Range<usize>| -> f64 {
            rows.clone()
                .map(|i| (simulated[i] - self.target_nm[i]).powi(2))
                .sum()
        };
        let w = &self.windows;
        let initial = self.initial_evaluation(values, simulated);
        let rms_i = initial.rms_initial_nm;
        let (rms_s, l2_s) = if w.subsequent.is_empty() {
            (None, None)
        } else {
            let ss = if self.settings.align_subsequent {
                self.aligned_sum_sq(simulated)
            } else {
                sum_sq(&w.subsequent)
            };
            (
                Some((ss / w.subsequent.len() as f64).sqrt()),
                Some(ss.sqrt()),
            )
        };
        let objective_nm = match rms_s {
            Some(e_s) => (0.5 * (rms_i * rms_i + e_s * e_s)).sqrt(),
            None => rms_i,
        };
        Evaluation {
            objective_nm,
            rms_subsequent_nm: rms_s,
            l2_subsequent_nm: l2_s,
            complete: true,
            ..initial
        }
    }

    /// The error of `simulated` over the initial window alone: an incomplete
    /// evaluation whose objective is the lower bound of the whole one
    /// ([`Problem::initial_bound_nm`]).
    fn initial_evaluation(&self, values: &[f64], simulated: &[f64]) -> Evaluation {
        let rows = self.windows.initial.clone();
        let ss_i: f64 = rows
            .clone()
            .map(|i| (simulated[i] - self.target_nm[i]).powi(2))
            .sum();
        let rms_i = (ss_i / rows.len().max(1) as f64).sqrt();
        Evaluation {
            values: values.to_vec(),
            objective_nm: self.initial_bound_nm(rms_i),
            rms_initial_nm: rms_i,
            rms_subsequent_nm: None,
            l2_initial_nm: ss_i.sqrt(),
            l2_subsequent_nm: None,
            complete: false,
        }
    }

    /// The least mean-square error over the subsequent window with the simulation
    /// shifted by up to half a period either way, times the window's rows.
    fn aligned_sum_sq(&self, simulated: &[f64]) -> f64 {
        let w = &self.windows;
        let n = simulated.len() as isize;
        let rows = w.subsequent.len();
        let dt = (self.record.time_s[self.record.len() - 1] - self.record.time_s[0])
            / (self.record.len() - 1) as f64;
        let max_lag = (0.5 * w.period_s.unwrap_or(0.0) / dt).round() as isize;
        let (start, end) = (w.subsequent.start as isize, w.subsequent.end as isize);
        // The mean square at `lag`, or None when it exceeds `best` (its sum stops
        // there: the terms are not negative) or too few rows overlap.
        let mean_sq = |lag: isize, best: f64| -> Option<f64> {
            // The rows whose shifted row lies inside the simulation.
            let (lo, hi) = (start.max(-lag), end.min(n - lag));
            let count = (hi - lo).max(0) as usize;
            if count == 0 || count * 2 < rows {
                return None;
            }
            let limit = best * count as f64;
            let target = &self.target_nm[lo as usize..hi as usize];
            let shifted = &simulated[(lo + lag) as usize..(hi + lag) as usize];
            let mut ss = 0.0;
            for (chunk_t, chunk_s) in target.chunks(64).zip(shifted.chunks(64)) {
                for (r, s) in chunk_t.iter().zip(chunk_s) {
                    ss += (s - r).powi(2);
                }
                if ss > limit {
                    return None;
                }
            }
            Some(ss / count as f64)
        };
        // Every lag is tried, the least kept; the order only makes it fast: a sparse
        // pass finds a lag near the best, and the rest, nearest to it first, mostly
        // stop early against it.
        let (mut best, mut best_lag) = (f64::INFINITY, 0);
        let stride = ALIGN_STRIDE.min(max_lag.max(1));
        let sparse = (-max_lag..=max_lag).filter(|l| l % stride == 0);
        for lag in sparse {
            if let Some(e) = mean_sq(lag, best)
                && e < best
            {
                (best, best_lag) = (e, lag);
            }
        }
        for d in 1..=2 * max_lag {
            for lag in [best_lag - d, best_lag + d] {
                if lag.abs() <= max_lag
                    && lag % stride != 0
                    && let Some(e) = mean_sq(lag, best)
                {
                    best = best.min(e);
                }
            }
        }
        best * rows as f64
    }

    /// Residual weights: each row's residual times its weight, squared and summed, is
    /// E² (so each window counts alike).
    pub fn residual_weights(&self) -> Vec<f64> {
        let w = &self.windows;
        let n = self.record.len();
        let mut out = vec![0.0; n];
        let parts = if w.subsequent.is_empty() { 1.0 } else { 2.0 };
        for rows in [&w.initial, &w.subsequent] {
            let wt = (1.0 / (parts * rows.len().max(1) as f64)).sqrt();
            for i in rows.clone() {
                out[i] = wt;
            }
        }
        out
    }

    /// The value of `parameter` in the base case.
    pub fn base_value(&self, parameter: Parameter) -> f64 {
        parameter.get(&self.base)
    }
}

/// The observer of one trial simulation: records the motor torque at every
/// controller sample (at record time) and, once the initial window is past, stops
/// the run if its error alone puts the objective above the limit
/// ([`Problem::evaluate_within`]).
struct Trial<'a> {
    problem: &'a Problem,
    values: &'a [f64],
    limit_nm: f64,
    /// Controller period \[s\].
    ts: f64,
    /// Record time of the run's start \[s\].
    t0: f64,
    /// Run time at which the initial window's error is known \[s\].
    check_s: f64,
    checked: bool,
    time_s: Vec<f64>,
    torque_nm: Vec<f64>,
    /// The lower-bound evaluation the run was stopped with.
    stopped: Option<Evaluation>,
}

impl Observer for Trial<'_> {
    fn observe(&mut self, sim: &Simulator, sample: u64) -> Result<Flow, ModelError> {
        let run_s = sample as f64 * self.ts;
        self.time_s.push(self.t0 + run_s);
        self.torque_nm.push(sim.motor_torque_nm());
        if !self.checked && run_s >= self.check_s {
            self.checked = true;
            let p = self.problem;
            let partial = p.initial_evaluation(
                self.values,
                &p.compared_torque(&self.time_s, &self.torque_nm),
            );
            if partial.objective_nm > self.limit_nm {
                self.stopped = Some(partial);
                return Ok(Flow::Stop);
            }
        }
        Ok(Flow::Continue)
    }

    fn finish(&mut self, sim: &Simulator, end: End) -> Result<(), ModelError> {
        match end {
            End::Completed => sim.check_finite(),
            End::Stopped { .. } => Ok(()),
        }
    }
}

/// [`Problem::noise_floor_nm`] of `record` over the compared rows of `windows`, with
/// the low pass of `smoothing_s`.
fn noise_floor_nm(record: &Trend, windows: &Windows, smoothing_s: f64) -> f64 {
    let end = windows
        .initial
        .end
        .max(windows.subsequent.end)
        .min(record.len());
    let sigma = white_noise_sigma(&record.motor_torque_nm[..end]);
    // The kernel: the low pass of a unit impulse, on the record's own times around
    // its middle (far enough from the ends for the whole kernel).
    let t = &record.time_s;
    let mid = t.len() / 2;
    let reach = low_pass_reach_s(t, smoothing_s);
    let (lo, hi) = (
        t.partition_point(|&x| x < t[mid] - 2.0 * reach - 1.0),
        t.partition_point(|&x| x <= t[mid] + 2.0 * reach + 1.0),
    );
    let mut impulse = vec![0.0; hi - lo];
    impulse[mid - lo] = 1.0;
    let kernel = low_pass(&t[lo..hi], &impulse, smoothing_s);
    sigma * kernel.iter().map(|h| h * h).sum::<f64>().sqrt()
}

fn check_record(record: &Trend) -> Result<(), FitError> {
    let n = record.time_s.len();
    if n < MIN_ROWS {
        return Err(FitError::RecordTooShort {
            rows: n,
            min: MIN_ROWS,
        });
    }
    let columns: [(&'static str, &Vec<f64>); 2] = [
        ("top_drive_speed_rad_s", &record.top_drive_speed_rad_s),
        ("motor_torque_nm", &record.motor_torque_nm),
    ];
    for (column, v) in columns {
        if v.len() != n {
            return Err(FitError::ColumnLength {
                column,
                len: v.len(),
                expected: n,
            });
        }
    }
    for i in 0..n {
        let cells = [
            ("time_s", record.time_s[i]),
            ("top_drive_speed_rpm", record.top_drive_speed_rad_s[i]),
            ("torque_nm", record.motor_torque_nm[i]),
        ];
        if let Some((column, v)) = cells.iter().find(|(_, v)| !v.is_finite()) {
            return Err(FitError::BadRecord {
                row: i,
                what: format!("its {column} is {v}, not a finite number"),
            });
        }
        if i > 0 && record.time_s[i] <= record.time_s[i - 1] {
            return Err(FitError::BadRecord {
                row: i,
                what: format!(
                    "time {} s is not after the row before ({} s)",
                    record.time_s[i],
                    record.time_s[i - 1]
                ),
            });
        }
    }
    Ok(())
}

/// A row of a record whose top-drive speed the log lost: it departs from the median
/// of the [`DROPOUT_ROWS`] rows around it by more than [`DROPOUT_SIGMAS`] times the
/// speed's noise and at least [`DROPOUT_MIN_RPM`] (not looked for in the first and
/// last two rows, which have no rows on one side).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Dropout {
    /// Row of the record (from 0, the record as given).
    pub row: usize,
    /// Its time \[s, record time\].
    pub time_s: f64,
    /// The speed the row reads \[rpm\].
    pub read_rpm: f64,
    /// The median of the rows around it, which replaces it \[rpm\].
    pub neighbours_rpm: f64,
}

/// Rows of the median a row's speed is compared with (itself and two either side,
/// so that two lost rows in a row are found too).
pub const DROPOUT_ROWS: usize = 5;

/// A speed this many times the record's speed noise from its neighbours' median is
/// a dropout (with at least [`DROPOUT_MIN_RPM`]): for Gaussian noise a false alarm
/// far below once in 10¹⁰ rows.
pub const DROPOUT_SIGMAS: f64 = 10.0;

/// The least departure from the neighbours' median taken for a dropout \[rpm\]: a
/// top drive of a few tonnes m² does not change its speed by that within a sample
/// and back (a monotone change, however fast, is its own median).
pub const DROPOUT_MIN_RPM: f64 = 5.0;

/// The rows of `record` whose top-drive speed is a dropout ([`Dropout`]), the speed's
/// noise taken from its differences from row to row (`white_noise_sigma`).
pub fn speed_dropouts(record: &Trend) -> Vec<Dropout> {
    let w = &record.top_drive_speed_rad_s;
    dropouts(w, DROPOUT_MIN_RPM * RPM)
        .into_iter()
        .map(|(row, m)| Dropout {
            row,
            time_s: record.time_s[row],
            read_rpm: w[row] / RPM,
            neighbours_rpm: m / RPM,
        })
        .collect()
}

/// The rows of a series `values` (a speed, in any unit) that depart from the median
/// of the [`DROPOUT_ROWS`] rows around them by more than [`DROPOUT_SIGMAS`] times its
/// noise and `min_jump` (in its unit), with that median; the rule of [`Dropout`].
pub fn dropouts(values: &[f64], min_jump: f64) -> Vec<(usize, f64)> {
    let n = values.len();
    if n < DROPOUT_ROWS {
        return Vec::new();
    }
    let limit = (DROPOUT_SIGMAS * white_noise_sigma(values)).max(min_jump);
    // Only rows with their whole window: at a record's first and last rows a speed
    // that starts to change (a top drive being stopped) cannot be told from a lost
    // sample.
    let half = DROPOUT_ROWS / 2;
    (half..n - half)
        .filter_map(|i| {
            let m = median(&mut values[i - half..=i + half].to_vec());
            ((values[i] - m).abs() > limit).then_some((i, m))
        })
        .collect()
}

/// The median of `v` (the upper one of an even count; 0 for none), sorting it.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// The standard deviation of the white noise on a sampled signal `values`, from its
/// differences from row to row (the signal changes little over one sample, white
/// noise by √2 σ): σ = 1.4826 MAD(Δ)/√2, robust to the signal's own jumps.
pub(crate) fn white_noise_sigma(values: &[f64]) -> f64 {
    let mut steps: Vec<f64> = values.windows(2).map(|x| x[1] - x[0]).collect();
    let centre = median(&mut steps);
    let mut deviations: Vec<f64> = steps.iter().map(|x| (x - centre).abs()).collect();
    1.4826 * median(&mut deviations) / 2f64.sqrt()
}

/// A record the model can be fitted to starts with the top drive at rest (the model
/// starts from rest), is at least [`MIN_DURATION_S`] long, and holds a break-off:
/// a torque peak that the smoothed torque `target_nm` falls from afterwards by at
/// least [`MIN_DROP_FRACTION`] of its rise.
fn check_start_up(record: &Trend, target_nm: &[f64], windows: &Windows) -> Result<(), FitError> {
    let t = &record.time_s;
    let n = t.len();
    let (start_s, end_s) = (t[0], t[n - 1]);
    let w = &record.top_drive_speed_rad_s;
    let first = t.partition_point(|&x| x <= start_s + REST_SPAN_S).max(1);
    let start_rpm = (w[..first].iter().sum::<f64>() / first as f64).abs() / RPM;
    let top_rpm = w.iter().fold(0.0_f64, |m, v| m.max(v.abs())) / RPM;
    let limit_rpm = (REST_FRACTION * top_rpm).max(REST_FLOOR_RPM);
    if start_rpm > limit_rpm {
        return Err(FitError::NotFromRest {
            start_s,
            speed_rpm: start_rpm,
            limit_rpm,
        });
    }
    if end_s - start_s < MIN_DURATION_S {
        return Err(FitError::TooShortToFit {
            start_s,
            end_s,
            what: format!("is {:.2} s long", end_s - start_s),
        });
    }
    let peak = t.partition_point(|&x| x < windows.peak_time_s).min(n - 1);
    let peak_nm = target_nm[peak];
    let before = target_nm[..=peak]
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let after = target_nm[peak..]
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let rise = peak_nm - before;
    if !(rise > 0.0 && peak_nm - after >= MIN_DROP_FRACTION * rise) {
        return Err(FitError::TooShortToFit {
            start_s,
            end_s,
            what: format!(
                "has no torque peak followed by a drop (its break-off peak, {:.0} N m at \
                 {:.2} s, rises {:.0} N m and falls by {:.0} N m after it, less than {:.0} % \
                 of the rise)",
                peak_nm,
                t[peak],
                rise.max(0.0),
                (peak_nm - after).max(0.0),
                100.0 * MIN_DROP_FRACTION
            ),
        });
    }
    Ok(())
}

/// Smoothing of the record's string torque (wider than the comparison's, since it
/// differentiates the speed's noise) \[s\].
pub const STRING_TORQUE_SMOOTHING_S: f64 = 0.5;

/// Rest logged before the start-up shorter than this gives no offset \[s\].
pub const MIN_REST_FOR_OFFSET_S: f64 = 0.2;

/// Margin before the speed leaves rest that the torque offset leaves out (the motor
/// torque rises before the speed does) \[s\].
pub const OFFSET_MARGIN_S: f64 = 0.2;

/// Width of the average of the top-drive speed that tells rest from rotation for the
/// torque offset \[s\].
pub const REST_SPEED_AVERAGE_S: f64 = 0.1;

/// The mean torque logged at rest before the start-up: over the rows before the
/// top-drive speed, averaged over [`REST_SPEED_AVERAGE_S`], first exceeds
/// [`REST_FLOOR_RPM`], less [`OFFSET_MARGIN_S`]; `None` when that rest is shorter than
/// [`MIN_REST_FOR_OFFSET_S`].
///
/// The rise is looked for from the first row whose whole average fits in the record.
/// Before it, [`moving_average`] narrows to the first row alone, whose noise exceeds
/// the floor on one record in ten at 0.3 rpm: on the recovery benchmark that left
/// the offset in 8 of the 96 records of its four noises, among them #20 of `SEED=3`,
/// a misfit with 418 N m of offset left, and #0 of `SEED=2`, 26 % off in μ.
pub fn rest_offset_nm(record: &Trend) -> Option<f64> {
    let t = &record.time_s;
    let w = &record.top_drive_speed_rad_s;
    let smooth = moving_average(t, w, REST_SPEED_AVERAGE_S, Ends::Shrink);
    let limit = REST_FLOOR_RPM * RPM;
    let t0 = *t.first()?;
    let first_whole_s = t0 + 0.5 * REST_SPEED_AVERAGE_S - edge_tolerance_s(t);
    let whole = t.partition_point(|&x| x < first_whole_s);
    let rise = whole + smooth[whole..].iter().position(|v| v.abs() > limit)?;
    let end_s = t[rise] - OFFSET_MARGIN_S;
    let rows = t.partition_point(|&x| x < end_s);
    (rows >= 5 && end_s - t0 >= MIN_REST_FOR_OFFSET_S)
        .then(|| record.motor_torque_nm[..rows].iter().sum::<f64>() / rows as f64)
}

/// τ − I_TD dω/dt of a record, both smoothed over `width_s` first (a linear filter
/// commutes with d/dt, so this is the smoothed string torque), the derivative by
/// central differences. Within half the width of either end the moving average
/// narrows to the row itself, and its difference quotient would be the speed's
/// noise over one sample time (0.3 rpm at 100 Hz on 2900 kg m²: ±9 kN m, more than
/// many a break-off); there the acceleration is held from the nearest row whose
/// whole window fits.
pub fn string_torque(
    t: &[f64],
    torque_nm: &[f64],
    speed_rad_s: &[f64],
    inertia_kg_m2: f64,
    width_s: f64,
) -> Vec<f64> {
    let tau = moving_average(t, torque_nm, width_s, Ends::Shrink);
    let w = moving_average(t, speed_rad_s, width_s, Ends::Shrink);
    let n = t.len();
    let half = 0.5 * width_s;
    let first = t.partition_point(|&x| x < t[0] + half);
    let last = t.partition_point(|&x| x <= t[n - 1] - half);
    // Rows [first, last) have the whole window, and the differences between rows
    // first + 1 and last - 2 use only those; a record too short for that keeps the
    // plain differences.
    let (first, last) = if first + 3 <= last {
        (first + 1, last - 2)
    } else {
        (0, n - 1)
    };
    (0..n)
        .map(|i| {
            let j = i.clamp(first, last);
            let (a, b) = (j.saturating_sub(1), (j + 1).min(n - 1));
            let dwdt = if b > a {
                (w[b] - w[a]) / (t[b] - t[a])
            } else {
                0.0
            };
            tau[i] - inertia_kg_m2 * dwdt
        })
        .collect()
}

/// `y` at `t` by linear interpolation in the increasing `ts`, held at the ends.
pub fn interpolate(ts: &[f64], y: &[f64], t: f64) -> f64 {
    interpolate_from(ts, y, t, &mut 0)
}

/// As [`interpolate`], for times close to each other: the search for the interval
/// starts from `cursor` (the one found last) and leaves it at the one found now.
fn interpolate_from(ts: &[f64], y: &[f64], t: f64, cursor: &mut usize) -> f64 {
    let i = if *cursor == 0 {
        ts.partition_point(|&x| x <= t)
    } else {
        partition_from(ts, *cursor, |x| x <= t)
    };
    *cursor = i;
    if i == 0 {
        return y[0];
    }
    if i == ts.len() {
        return y[ts.len() - 1];
    }
    let f = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
    y[i - 1] + f * (y[i] - y[i - 1])
}

/// Passes of the moving average in [`low_pass`] for a record sampled finely enough
/// ([`MIN_SAMPLES_PER_PASS`]); one pass otherwise.
pub const SMOOTHING_PASSES: usize = 3;

/// Sample intervals a pass of the moving average must span for [`low_pass`] to take
/// [`SMOOTHING_PASSES`] passes: at 100 Hz and 0.2 s, 20. A coarser record (10 Hz:
/// 2) holds less of the differentiated noise the passes are there to remove, while
/// three passes of a few samples blur the slips (on the example log at 10 Hz three
/// passes moved μ of two start-ups by 1.4 and 4.5 %, one pass by 0.9 and 0.0 %).
pub const MIN_SAMPLES_PER_PASS: f64 = 10.0;

/// Passes of the moving average of `width_s` over a record sampled at the times `t`
/// (module docs).
pub fn smoothing_passes(t: &[f64], width_s: f64) -> usize {
    let n = t.len();
    if n < 2 {
        return 1;
    }
    let interval = (t[n - 1] - t[0]) / (n - 1) as f64;
    if width_s >= MIN_SAMPLES_PER_PASS * interval {
        SMOOTHING_PASSES
    } else {
        1
    }
}

/// The comparison's low-pass filter (module docs): [`moving_average`] of `width_s`
/// applied [`smoothing_passes`] times, a kernel that many times `width_s` wide.
pub fn low_pass(t: &[f64], y: &[f64], width_s: f64) -> Vec<f64> {
    let mut out = moving_average(t, y, width_s, Ends::Shrink);
    for _ in 1..smoothing_passes(t, width_s) {
        out = moving_average(t, &out, width_s, Ends::Shrink);
    }
    out
}

/// Half the width of [`low_pass`]'s kernel for `width_s` over the times `t` \[s\]:
/// how far past a time the filtered value reaches.
pub fn low_pass_reach_s(t: &[f64], width_s: f64) -> f64 {
    0.5 * smoothing_passes(t, width_s) as f64 * width_s
}

/// How a centred moving average meets the ends of a record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ends {
    /// The window shrinks to the half width that fits on both sides of the row, so a
    /// ramp keeps its shape and a start from rest stays at rest (the fit's records and
    /// drive).
    Shrink,
    /// The window keeps its width and averages what of it lies in the record (the
    /// scan's detection, which looks at levels, not at shapes).
    Truncate,
}

/// Rows this close to the edge of a window in time count as on it, as a fraction of
/// the record's mean sample interval ([`edge_tolerance_s`]).
pub const EDGE_TOLERANCE: f64 = 1e-3;

/// How close to a window's edge a row of the times `t` counts as on it \[s\]:
/// [`EDGE_TOLERANCE`] of the mean sample interval. A window as wide as a whole number
/// of intervals has rows on its edges, and a time index read from date-times (their
/// fractions held to about 2e-7 s in 1.7e9 s since 1970) or written with rounding
/// (0.10000000000582077) puts them a hair inside or outside: with a fixed 1e-12 s, a
/// 10 Hz log whose times were 1e-11 s off had the 0.2 s average of 3 rows on some rows
/// and 2 on others, and the scan of the example log fitted μ 3 % off.
pub fn edge_tolerance_s(t: &[f64]) -> f64 {
    match t {
        [first, .., last] => EDGE_TOLERANCE * (last - first) / (t.len() - 1) as f64,
        _ => 0.0,
    }
}

/// Centred moving average of `y` over a window `width_s` wide, at the times `t`
/// (increasing), with the ends treated as `ends` says; rows within
/// [`edge_tolerance_s`] of a window's edge are in it. Prefix sums keep it linear in
/// the length.
pub fn moving_average(t: &[f64], y: &[f64], width_s: f64, ends: Ends) -> Vec<f64> {
    if width_s <= 0.0 || t.len() < 3 {
        return y.to_vec();
    }
    let n = t.len();
    let eps = edge_tolerance_s(t);
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for v in y {
        prefix.push(prefix[prefix.len() - 1] + v);
    }
    let half = 0.5 * width_s;
    // Both ends of the window move forward with i, so each is walked to from where
    // it was for the row before.
    let (mut lo, mut hi) = (0, 0);
    (0..n)
        .map(|i| {
            let h = match ends {
                // The half width that fits on both sides of row i.
                Ends::Shrink => half.min(t[i] - t[0]).min(t[n - 1] - t[i]),
                Ends::Truncate => half,
            };
            lo = partition_from(t, lo, |x| x < t[i] - h - eps);
            hi = partition_from(t, hi, |x| x <= t[i] + h + eps);
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

/// `ts.partition_point(below)` for sorted `ts`, found by walking from `from`: as
/// fast as the distance walked, for callers whose points move a little at a time.
fn partition_from(ts: &[f64], from: usize, below: impl Fn(f64) -> bool) -> usize {
    let mut i = from.min(ts.len());
    while i > 0 && !below(ts[i - 1]) {
        i -= 1;
    }
    while i < ts.len() && below(ts[i]) {
        i += 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quantile_is_the_value_of_the_rounded_rank() {
        let v: Vec<f64> = (0..101).rev().map(f64::from).collect();
        assert_eq!(quantile(&v, 0.99), 99.0);
        assert_eq!(quantile(&v, 1.0), 100.0);
        assert_eq!(quantile(&v, 0.0), 0.0);
        assert_eq!(quantile(&[7.0], 0.99), 7.0);
        // One spike of 201 rows is set aside; 3 of them are not.
        let mut spiky = vec![1.0; 201];
        spiky[100] = 1e6;
        assert_eq!(quantile(&spiky, 0.99), 1.0);
        spiky[101] = 1e6;
        spiky[102] = 1e6;
        assert_eq!(quantile(&spiky, 0.99), 1e6);
    }

    #[test]
    fn the_string_torque_at_the_records_ends_is_not_the_speed_noise_over_one_sample() {
        // 100 Hz, a steady 4.5 rad/s with ±0.03 rad/s of noise alternating from row
        // to row, 1000 N m: the string torque is 1000 N m wherever the window fits;
        // with the ends differenced it would become ±0.06/0.01 × 2900 ≈ 17 kN m in
        // the last rows, where the window narrows to the row itself (which put the
        // "break-off" of a noisy record at its first or last row).
        let n = 2000;
        let t: Vec<f64> = (0..n).map(|i| 0.01 * i as f64).collect();
        let w: Vec<f64> = (0..n)
            .map(|i| 4.5 + if i % 2 == 0 { 0.03 } else { -0.03 })
            .collect();
        let tau = vec![1000.0; n];
        let worst = string_torque(&t, &tau, &w, 2900.0, 0.5)
            .iter()
            .map(|x| (x - 1000.0).abs())
            .fold(0.0, f64::max);
        assert!(worst < 20.0, "{worst}");
    }

    #[test]
    fn moving_average_keeps_a_ramp_and_its_ends() {
        let t: Vec<f64> = (0..101).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = t.iter().map(|x| 3.0 * x).collect();
        let s = moving_average(&t, &y, 0.2, Ends::Shrink);
        for (a, b) in s.iter().zip(&y) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        let rest = moving_average(&t, &vec![0.0; 101], 0.2, Ends::Shrink);
        assert!(rest.iter().all(|&v| v == 0.0));
    }

    #[test]
    fn a_window_as_wide_as_whole_intervals_keeps_its_edge_rows_on_times_a_hair_off() {
        // A 10 Hz record and the 0.2 s average: three rows a window. Times 1e-11 s
        // off their tenths, either way, average the same rows.
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let off: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, x)| x + if i % 2 == 0 { 5.8e-12 } else { -2.9e-12 })
            .collect();
        let y: Vec<f64> = (0..50).map(|i| ((i * 7) % 11) as f64).collect();
        for ends in [Ends::Shrink, Ends::Truncate] {
            let a = moving_average(&t, &y, 0.2, ends);
            let b = moving_average(&off, &y, 0.2, ends);
            assert_eq!(a, b, "{ends:?}");
        }
        let mid = moving_average(&off, &y, 0.2, Ends::Shrink);
        assert_eq!(mid[10], (y[9] + y[10] + y[11]) / 3.0);
    }

    #[test]
    fn the_truncated_moving_average_averages_what_is_there_at_the_ends() {
        let t: Vec<f64> = (0..11).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = t.iter().map(|x| 3.0 * x).collect();
        let s = moving_average(&t, &y, 0.2, Ends::Truncate);
        // Inside: the mean of three rows of a ramp is the middle one.
        for i in 1..10 {
            assert!((s[i] - y[i]).abs() < 1e-12, "{i}: {} vs {}", s[i], y[i]);
        }
        // At the ends the window holds the two rows there.
        assert!((s[0] - 0.15).abs() < 1e-12);
        assert!((s[10] - 2.85).abs() < 1e-12);
    }

    /// RMS of the low-passed and of the once-averaged derivative of white noise, the
    /// noise that I_TD dω/dt takes from a recorded speed, sampled every `dt_s`.
    fn differentiated_noise(dt_s: f64) -> (f64, f64) {
        let mut noise = crate::synthetic::Noise::new(7);
        let n = (200.0 / dt_s) as usize;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt_s).collect();
        let w: Vec<f64> = (0..n).map(|_| noise.normal()).collect();
        let d: Vec<f64> = (0..n)
            .map(|i| (w[(i + 1).min(n - 1)] - w[i]) / dt_s)
            .collect();
        let rms = |y: Vec<f64>| {
            let inner = &y[n / 10..n - n / 10];
            (inner.iter().map(|v| v * v).sum::<f64>() / inner.len() as f64).sqrt()
        };
        (
            rms(low_pass(&t, &d, 0.2)),
            rms(moving_average(&t, &d, 0.2, Ends::Shrink)),
        )
    }

    #[test]
    fn the_low_pass_removes_most_of_the_differentiated_noise_at_100_hz_only() {
        // At 100 Hz three passes of 0.2 s leave 0.16 of what one pass leaves (95 of
        // 614 N m for 0.3 rpm on 2900 kg m²), a ratio a single pass or two would
        // miss (two: 0.22).
        let (three, one) = differentiated_noise(0.01);
        let ratio = three / one;
        assert!(ratio > 0.12 && ratio < 0.19, "ratio {ratio}");
        // At 10 Hz a pass spans two samples: one pass, the moving average itself.
        let (low, one) = differentiated_noise(0.1);
        assert_eq!(low, one);
        // Zero phase and unit gain: a ramp is kept, as by one pass.
        let t: Vec<f64> = (0..1001).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = t.iter().map(|x| 3.0 * x - 1.0).collect();
        for (a, b) in low_pass(&t, &y, 0.2).iter().zip(&y) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }

    #[test]
    fn interpolates_and_holds_at_the_ends() {
        let ts = [0.0, 1.0, 2.0];
        let y = [0.0, 10.0, 30.0];
        assert_eq!(interpolate(&ts, &y, -1.0), 0.0);
        assert_eq!(interpolate(&ts, &y, 0.5), 5.0);
        assert_eq!(interpolate(&ts, &y, 1.5), 20.0);
        assert_eq!(interpolate(&ts, &y, 9.0), 30.0);
    }
}
