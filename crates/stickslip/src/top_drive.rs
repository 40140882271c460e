//! The top drive and its digital PI speed controller (paper eqs. 7-10, docs/model.md §4).
//!
//! ```text
//! I_TD dω_TD/dt = τ_m − τ(0),   e = ω_SP − ω_TD,   τ_m = k_p e + k_i ∫ e dt
//! ```
//!
//! The controller runs at its own sample period T_s and holds τ_m between samples.
//! Each sample, as in the reference code: move the filtered setpoint one step,
//! ω_SP += (target − ω_SP) T_s / T_f; command τ_m = τ_0 + k_p e + k_i I with the
//! integral from before the sample; then I += T_s e. With a torque limit the command
//! is clipped and the integral is frozen while the clip acts against the error
//! (conditional integration, so the integrator does not wind up).
//!
//! τ_0 is the torque locked into the string at t = 0 ([`ControllerState::hold_torque_nm`],
//! 0 for a start from rest): the controller starts holding it, with I = 0. For
//! k_i > 0 this is the same controller as one whose integral starts at τ_0 / k_i;
//! it also holds the string when k_i = 0, where a preset integral would be lost and
//! the first sample would command k_p e = 0 and let the wound string spin the top
//! drive back.
//!
//! Three controllers share this frame ([`Controller`], docs/controllers.md):
//!
//! * `pi`: the paper's stiff PI, gains from the case (default 38e3, 100e3);
//! * `soft-speed`: the same PI tuned to absorb torsional waves at f_c,
//!   k_p = 4 ζ, k_i = (2π f_c)² I_TD, so that C̄(j2πf_c) = k_p + k_i/(j2πf_c) +
//!   I_TD j2πf_c = k_p and the reflection there is (k_p − ζ)/(k_p + ζ) = 0.6;
//! * `z-torque`: a stiff PI (k_p = 100 ζ, k_i = 5 I_TD /s²) whose speed error is
//!   lowered by Z times the band-passed string-torque estimate:
//!
//! ```text
//! τ̂(0) = τ_m − I_TD Δω_TD/T_s                  string torque from motor torque and acceleration
//! e = ω_SP − ω_TD − Z BP(τ̂(0)),   BP(s) = s t_hp / ((1 + s t_hp)(1 + s t_lp)),   Z = 1/ζ
//! ```
//!
//! The acceleration is the change of the sampled speed over the last period, and
//! τ_m the torque held over it, so τ̂(0) is exactly the mean string torque of that
//! period. The band-pass is a first-order high-pass then low-pass, each by backward
//! Euler at T_s. Gains and filters default to the published tuning (Aarsnes, di
//! Meglio & Shor, IFAC-PapersOnLine 51(8), 2018, eqs. 8-15; t_hp, t_lp as in DrillPyze),
//! computed from the string: ζ = J √(G ρ) of the top section and f_c its first
//! torsional resonance ([`crate::frequency::Response::first_resonance_hz`]).

use crate::error::{At, ModelError, finite, non_negative, positive};
use crate::key::Path;
use crate::spec::{ControllerSpec, TopDriveSpec};
use std::f64::consts::TAU;

pub use crate::units::RPM;

/// Where the top drive is told to go.
#[derive(Debug, Clone, PartialEq)]
pub enum Setpoint {
    /// A constant speed [rad/s].
    Constant(f64),
    /// Piecewise-linear in time, `(time s, speed rad/s)`, times increasing; held
    /// constant before the first and after the last row.
    Schedule(Vec<(f64, f64)>),
}

impl Setpoint {
    /// The target speed at time `t_s` [rad/s].
    pub fn at(&self, t_s: f64) -> f64 {
        let mut cursor = 0;
        self.at_from(t_s, &mut cursor)
    }

    /// As [`Setpoint::at`], for a caller that reads a schedule at times close to
    /// each other (a run, step by step): the search for the row starts from
    /// `cursor`, the row found last, and leaves it at the row found now. The value
    /// is the one `at` gives, whatever the cursor.
    pub fn at_from(&self, t_s: f64, cursor: &mut usize) -> f64 {
        match self {
            Setpoint::Constant(w) => *w,
            Setpoint::Schedule(rows) => {
                // The first row after t_s (`partition_point`), walked to from the
                // cursor: a step moves it by a row at most.
                let mut i = (*cursor).min(rows.len());
                while i > 0 && rows[i - 1].0 > t_s {
                    i -= 1;
                }
                while i < rows.len() && rows[i].0 <= t_s {
                    i += 1;
                }
                *cursor = i;
                if i == 0 {
                    rows[0].1
                } else if i == rows.len() {
                    rows[rows.len() - 1].1
                } else {
                    let (t0, w0) = rows[i - 1];
                    let (t1, w1) = rows[i];
                    w0 + (w1 - w0) * (t_s - t0) / (t1 - t0)
                }
            }
        }
    }

    /// A validated schedule from rows `(time s, value)` of the key `key`: at least one
    /// row, finite values, times that pass `check_time` (finite, or 0 or more) and
    /// increase. `columns` names the two columns in errors, `unit` the value's unit in
    /// the message of an empty schedule. The one check of every schedule (the
    /// top-drive setpoint, a prescribed speed, the hoist's block speed).
    pub(crate) fn schedule(
        key: &Path,
        rows: impl Iterator<Item = (f64, f64)>,
        columns: [&'static str; 2],
        unit: &str,
        check_time: fn(At, f64) -> Result<f64, ModelError>,
    ) -> Result<Self, ModelError> {
        // A row's key is built only for the message of a row that fails: a fit
        // checks the recorded series of every trial, thousands of rows each.
        let check = |i: usize, column: usize, check: fn(At, f64) -> Result<f64, ModelError>, v| {
            check(At::from(Path::root()), v)
                .or_else(|_| check(At::column(key.clone().index(i), columns[column]), v))
        };
        let mut out: Vec<(f64, f64)> = Vec::with_capacity(rows.size_hint().0);
        for (i, (t, w)) in rows.enumerate() {
            let t = check(i, 0, check_time, t)?;
            let w = check(i, 1, finite, w)?;
            if let Some(&(tp, _)) = out.last()
                && t <= tp
            {
                return Err(ModelError::BadSchedule {
                    key: key.clone(),
                    reason: format!(
                        "row {i}: time {t} s is not after the row before ({tp} s); times must increase"
                    ),
                });
            }
            out.push((t, w));
        }
        if out.is_empty() {
            return Err(ModelError::BadSchedule {
                key: key.clone(),
                reason: format!("needs at least one row [time s, {unit}]"),
            });
        }
        Ok(Setpoint::Schedule(out))
    }

    /// The target speed of largest magnitude, with its sign [rad/s].
    pub fn largest_magnitude(&self) -> f64 {
        match self {
            Setpoint::Constant(w) => *w,
            Setpoint::Schedule(rows) => rows
                .iter()
                .map(|r| r.1)
                .fold(0.0, |m: f64, w| if w.abs() > m.abs() { w } else { m }),
        }
    }

    /// The largest target speed [rad/s].
    pub fn max(&self) -> f64 {
        match self {
            Setpoint::Constant(w) => *w,
            Setpoint::Schedule(rows) => rows.iter().map(|r| r.1).fold(f64::MIN, f64::max),
        }
    }
}

/// What sets the top-drive speed.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Drive {
    /// The PI controller drives the motor torque; the top drive follows
    /// I_TD dω_TD/dt = τ_m − τ(0) (paper eq. 10).
    #[default]
    Controller,
    /// The top-drive speed is prescribed (e.g. a recorded speed, for fitting friction
    /// to rig data): ω_TD(t) follows the schedule, and the motor torque is what that
    /// motion takes, τ_m = τ(0) + I_TD dω_TD/dt (eq. 10 solved for τ_m).
    PrescribedSpeed(Setpoint),
    /// The top drive follows a recorded motion the way the rig made it: the motor
    /// torque is the recorded one plus a feedback that keeps the top drive on the
    /// recorded speed at low frequencies,
    /// τ_m = τ_0 + Δτ_rec(t) + I_TD k (ω_rec(t) − ω_TD), held over each controller
    /// sample, with τ_0 the torque the string holds at the top at t = 0
    /// ([`ControllerState::hold_torque_nm`]) and Δτ_rec the recorded torque's change
    /// from rest; the top drive follows I_TD dω_TD/dt = τ_m − τ(0) as under the
    /// controller.
    /// Above k the motion is the model's own response to the recorded torque, below
    /// it the recorded speed: the speed's measurement noise reaches the string
    /// low-passed at k instead of whole (a complementary filter of the two records).
    TrackedSpeed(Tracking),
}

/// A recorded motion for [`Drive::TrackedSpeed`].
#[derive(Debug, Clone, PartialEq)]
pub struct Tracking {
    /// Recorded top-drive speed ω_rec [rad/s].
    pub speed: Setpoint,
    /// Recorded motor torque less its level at rest, Δτ_rec [N m] (the string's
    /// initial holding torque τ_0 is added to it).
    pub torque: Setpoint,
    /// Bandwidth k of the speed feedback [rad/s], > 0.
    pub bandwidth_rad_s: f64,
}

/// The string figures the published tunings are computed from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// Characteristic impedance ζ = J √(G ρ) of the top section [N m s/rad].
    pub impedance_nm_s_per_rad: f64,
    /// The string's first torsional resonance f_c \[Hz\], if it has one.
    pub first_resonance_hz: Option<f64>,
}

/// The impedance feedback of Z-Torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceFeedback {
    /// Z [rad/s per N m].
    pub gain_rad_per_nm_s: f64,
    /// High-pass time constant t_hp \[s\], > 0.
    pub highpass_s: f64,
    /// Low-pass time constant t_lp \[s\], ≥ 0 (0: none).
    pub lowpass_s: f64,
}

/// Which controller, with what only it needs; the PI gains of every controller are
/// in [`TopDrive::kp_nm_s_per_rad`] and [`TopDrive::ki_nm_per_rad`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Controller {
    /// The paper's PI.
    #[default]
    Pi,
    /// The tuned PI; the frequency it absorbs \[Hz\].
    SoftSpeed {
        /// f_c \[Hz\].
        absorb_frequency_hz: f64,
    },
    /// The PI with impedance feedback.
    ZTorque(ImpedanceFeedback),
}

impl Controller {
    /// The name in a case file.
    pub fn name(&self) -> &'static str {
        match self {
            Controller::Pi => "pi",
            Controller::SoftSpeed { .. } => "soft-speed",
            Controller::ZTorque(_) => "z-torque",
        }
    }
}

/// Validated top drive and controller: built by [`TopDrive::new`] from a case and
/// changed only through [`TopDrive::with_prescribed_speed`] and
/// [`TopDrive::with_tracked_speed`], all of which validate.
#[derive(Debug, Clone, PartialEq)]
pub struct TopDrive {
    pub(crate) drive: Drive,
    pub(crate) inertia_kg_m2: f64,
    pub(crate) kp_nm_s_per_rad: f64,
    pub(crate) ki_nm_per_rad: f64,
    pub(crate) controller_period_s: f64,
    pub(crate) setpoint: Setpoint,
    pub(crate) setpoint_filter_s: Option<f64>,
    pub(crate) max_torque_nm: Option<f64>,
    pub(crate) controller: Controller,
}

impl TopDrive {
    /// What sets the speed: the controller (from a case file), a prescribed speed or
    /// a tracked recorded motion.
    pub fn drive(&self) -> &Drive {
        &self.drive
    }
    /// Inertia I_TD [kg m²].
    pub fn inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2
    }
    /// Proportional gain k_p [N m s/rad].
    pub fn kp_nm_s_per_rad(&self) -> f64 {
        self.kp_nm_s_per_rad
    }
    /// Integral gain k_i [N m/rad].
    pub fn ki_nm_per_rad(&self) -> f64 {
        self.ki_nm_per_rad
    }
    /// Controller sample period T_s \[s\].
    pub fn controller_period_s(&self) -> f64 {
        self.controller_period_s
    }
    /// Setpoint.
    pub fn setpoint(&self) -> &Setpoint {
        &self.setpoint
    }
    /// First-order setpoint filter time constant T_f \[s\], if any.
    pub fn setpoint_filter_s(&self) -> Option<f64> {
        self.setpoint_filter_s
    }
    /// Symmetric motor torque limit [N m], if any.
    pub fn max_torque_nm(&self) -> Option<f64> {
        self.max_torque_nm
    }
    /// Which controller.
    pub fn controller(&self) -> Controller {
        self.controller
    }
}

/// The controller's memory: filtered setpoint, integral of the error, held command.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerState {
    /// Filtered setpoint ω_SP [rad/s].
    pub setpoint_rad_s: f64,
    /// ∫ e dt \[rad\].
    pub integral_rad: f64,
    /// The locked-in string torque at the top at t = 0, a constant term of the
    /// command τ_m = τ_0 + k_p e + k_i I [N m] (module docs).
    pub hold_torque_nm: f64,
    /// Motor torque commanded at the last sample, held until the next [N m].
    pub motor_torque_nm: f64,
    /// Z-Torque: the top-drive speed at the last sample [rad/s].
    pub last_speed_rad_s: f64,
    /// Z-Torque: the string-torque estimate τ̂(0) at the last sample [N m].
    pub torque_estimate_nm: f64,
    /// Z-Torque: the high-passed estimate [N m].
    pub highpassed_nm: f64,
    /// Z-Torque: the band-passed estimate BP(τ̂(0)) [N m].
    pub bandpassed_nm: f64,
}

impl TopDrive {
    /// This top drive with its speed prescribed by `speed` instead of set by the
    /// controller ([`Drive::PrescribedSpeed`]), validated: a finite speed, or a
    /// schedule of at least one row with finite values and increasing times (errors
    /// name `top_drive.prescribed_speed[row]`).
    pub fn with_prescribed_speed(&self, speed: Setpoint) -> Result<Self, ModelError> {
        recorded_series(
            "top_drive.prescribed_speed",
            ["time", "speed"],
            "rad/s",
            &speed,
        )?;
        Ok(Self {
            drive: Drive::PrescribedSpeed(speed),
            ..self.clone()
        })
    }

    /// This top drive following a recorded motion ([`Drive::TrackedSpeed`]),
    /// validated as [`TopDrive::with_prescribed_speed`] validates a speed (errors name
    /// `top_drive.tracked_speed[row]`, `top_drive.tracked_torque[row]` and
    /// `top_drive.tracking_bandwidth_rad_s`).
    pub fn with_tracked_speed(&self, tracking: Tracking) -> Result<Self, ModelError> {
        let speed = ["time", "speed"];
        recorded_series("top_drive.tracked_speed", speed, "rad/s", &tracking.speed)?;
        let torque = ["time", "torque"];
        recorded_series("top_drive.tracked_torque", torque, "N m", &tracking.torque)?;
        positive(
            "top_drive.tracking_bandwidth_rad_s",
            tracking.bandwidth_rad_s,
        )?;
        Ok(Self {
            drive: Drive::TrackedSpeed(tracking),
            ..self.clone()
        })
    }

    /// Validate the top-drive part of a case; `tuning` gives the string figures the
    /// controllers' default gains are computed from.
    pub fn new(spec: &TopDriveSpec, tuning: Tuning) -> Result<Self, ModelError> {
        let setpoint = match (&spec.setpoint_rpm, &spec.setpoint_schedule) {
            (Some(rpm), None) => Setpoint::Constant(finite("top_drive.setpoint_rpm", *rpm)? * RPM),
            (None, Some(rows)) => Setpoint::schedule(
                &Path::of("top_drive.setpoint_schedule"),
                rows.iter().map(|r| (r[0], r[1] * RPM)),
                ["time", "rpm"],
                "rpm",
                non_negative,
            )?,
            (Some(_), Some(_)) => {
                return Err(ModelError::BadSchedule {
                    key: Path::of("top_drive"),
                    reason: "give setpoint_rpm or setpoint_schedule, not both".into(),
                });
            }
            (None, None) => {
                return Err(ModelError::BadSchedule {
                    key: Path::of("top_drive"),
                    reason: "no setpoint: give setpoint_rpm or setpoint_schedule".into(),
                });
            }
        };
        let inertia_kg_m2 = positive("top_drive.inertia_kg_m2", spec.inertia_kg_m2)?;
        let (kp_nm_s_per_rad, ki_nm_per_rad, controller) =
            resolve_controller(spec, tuning, inertia_kg_m2)?;
        Ok(Self {
            drive: Drive::Controller,
            inertia_kg_m2,
            kp_nm_s_per_rad,
            ki_nm_per_rad,
            controller,
            controller_period_s: positive(
                "top_drive.controller_period_s",
                spec.controller_period_s,
            )?,
            setpoint,
            setpoint_filter_s: spec
                .setpoint_filter_s
                .map(|t| positive("top_drive.setpoint_filter_s", t))
                .transpose()?,
            max_torque_nm: spec
                .max_torque_nm
                .map(|t| positive("top_drive.max_torque_nm", t))
                .transpose()?,
        })
    }

    /// The controller state at t = 0 that holds a string torque `tau0` at the top
    /// with the top drive at rest: τ_0 = τ(0), no integral, so that τ_m = τ(0) at
    /// zero error whatever the gains (also with k_i = 0).
    pub fn initial_controller(&self, tau0_nm: f64) -> ControllerState {
        ControllerState {
            setpoint_rad_s: 0.0,
            integral_rad: 0.0,
            hold_torque_nm: tau0_nm,
            motor_torque_nm: tau0_nm,
            last_speed_rad_s: 0.0,
            torque_estimate_nm: tau0_nm,
            highpassed_nm: 0.0,
            bandpassed_nm: 0.0,
        }
    }

    /// One controller sample at time `t_s` with top-drive speed `omega_td`: updates
    /// `state` and returns the motor torque to hold until the next sample.
    pub fn sample(&self, state: &mut ControllerState, t_s: f64, omega_td: f64) -> f64 {
        let target = self.setpoint.at(t_s);
        state.setpoint_rad_s = match self.setpoint_filter_s {
            Some(tf) => {
                state.setpoint_rad_s
                    + (target - state.setpoint_rad_s) * (self.controller_period_s / tf).min(1.0)
            }
            None => target,
        };
        let mut e = state.setpoint_rad_s - omega_td;
        if let Controller::ZTorque(z) = &self.controller {
            e -= z.gain_rad_per_nm_s * self.impedance_feedback(z, state, omega_td);
        }
        let raw = state.hold_torque_nm
            + self.kp_nm_s_per_rad * e
            + self.ki_nm_per_rad * state.integral_rad;
        let torque = match self.max_torque_nm {
            Some(m) => raw.clamp(-m, m),
            None => raw,
        };
        let saturated_against = torque != raw && (raw - torque).signum() == e.signum();
        if !saturated_against {
            state.integral_rad += self.controller_period_s * e;
        }
        state.motor_torque_nm = torque;
        torque
    }
}

impl TopDrive {
    /// Z-Torque's band-passed string-torque estimate at this sample, with the filter
    /// states moved on: τ̂(0) from the torque held over the last period and the
    /// speed change over it, then high-pass and low-pass by backward Euler.
    fn impedance_feedback(
        &self,
        z: &ImpedanceFeedback,
        state: &mut ControllerState,
        omega_td: f64,
    ) -> f64 {
        let ts = self.controller_period_s;
        let accel = (omega_td - state.last_speed_rad_s) / ts;
        let estimate = state.motor_torque_nm - self.inertia_kg_m2 * accel;
        let a = z.highpass_s / (z.highpass_s + ts);
        state.highpassed_nm = a * (state.highpassed_nm + estimate - state.torque_estimate_nm);
        let b = ts / (z.lowpass_s + ts);
        state.bandpassed_nm += b * (state.highpassed_nm - state.bandpassed_nm);
        state.torque_estimate_nm = estimate;
        state.last_speed_rad_s = omega_td;
        state.bandpassed_nm
    }
}

/// Check a recorded series that drives the top drive: a finite value, or a schedule
/// of at least one row with finite values and increasing times.
fn recorded_series(
    name: &'static str,
    columns: [&'static str; 2],
    unit: &'static str,
    series: &Setpoint,
) -> Result<(), ModelError> {
    let key = Path::of(name);
    match series {
        Setpoint::Constant(w) => {
            finite(key, *w)?;
        }
        Setpoint::Schedule(rows) => {
            Setpoint::schedule(&key, rows.iter().copied(), columns, unit, finite)?;
        }
    }
    Ok(())
}

/// The PI gains and the controller of a case: the published tuning from `tuning`
/// and I_TD, each value replaced by its key where given.
fn resolve_controller(
    spec: &TopDriveSpec,
    tuning: Tuning,
    inertia_kg_m2: f64,
) -> Result<(f64, f64, Controller), ModelError> {
    let zeta = tuning.impedance_nm_s_per_rad;
    let misplaced = |table: &'static str, wants: &str| ModelError::ControllerTable {
        key: Path::of("top_drive").key(table),
        controller: spec.controller.as_str(),
        wants: wants.into(),
    };
    if spec.soft_speed.is_some() && spec.controller != ControllerSpec::SoftSpeed {
        return Err(misplaced("soft_speed", "soft-speed"));
    }
    if spec.z_torque.is_some() && spec.controller != ControllerSpec::ZTorque {
        return Err(misplaced("z_torque", "z-torque"));
    }
    let or = |key: &'static str, v: Option<f64>, default: f64| match v {
        Some(v) => non_negative(key, v),
        None => Ok(default),
    };
    match spec.controller {
        ControllerSpec::Pi => Ok((
            non_negative("top_drive.kp_nm_s_per_rad", spec.kp_nm_s_per_rad)?,
            non_negative("top_drive.ki_nm_per_rad", spec.ki_nm_per_rad)?,
            Controller::Pi,
        )),
        ControllerSpec::SoftSpeed => {
            let o = spec.soft_speed.clone().unwrap_or_default();
            let key = "top_drive.soft_speed.absorb_frequency_hz";
            let f = match (o.absorb_frequency_hz, tuning.first_resonance_hz) {
                (Some(f), _) => positive(key, f)?,
                (None, Some(f)) => f,
                (None, None) => return Err(ModelError::NoResonance { key: Path::of(key) }),
            };
            let w = TAU * f;
            Ok((
                or(
                    "top_drive.soft_speed.kp_nm_s_per_rad",
                    o.kp_nm_s_per_rad,
                    4.0 * zeta,
                )?,
                or(
                    "top_drive.soft_speed.ki_nm_per_rad",
                    o.ki_nm_per_rad,
                    w * w * inertia_kg_m2,
                )?,
                Controller::SoftSpeed {
                    absorb_frequency_hz: f,
                },
            ))
        }
        ControllerSpec::ZTorque => {
            let o = spec.z_torque.clone().unwrap_or_default();
            let highpass_s = match o.highpass_s {
                Some(t) => positive("top_drive.z_torque.highpass_s", t)?,
                None => 10.0,
            };
            Ok((
                or(
                    "top_drive.z_torque.kp_nm_s_per_rad",
                    o.kp_nm_s_per_rad,
                    100.0 * zeta,
                )?,
                or(
                    "top_drive.z_torque.ki_nm_per_rad",
                    o.ki_nm_per_rad,
                    5.0 * inertia_kg_m2,
                )?,
                Controller::ZTorque(ImpedanceFeedback {
                    gain_rad_per_nm_s: or(
                        "top_drive.z_torque.feedback_rad_per_nm_s",
                        o.feedback_rad_per_nm_s,
                        1.0 / zeta,
                    )?,
                    highpass_s,
                    lowpass_s: or("top_drive.z_torque.lowpass_s", o.lowpass_s, 0.001)?,
                }),
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_schedule_read_from_a_cursor_gives_what_it_gives_without() {
        let s = Setpoint::Schedule(vec![(0.0, 1.0), (0.5, 3.0), (1.0, 2.0), (2.5, 7.0)]);
        let mut cursor = 0;
        // Forwards in small steps, backwards, a jump and out of both ends.
        let times = (0..70)
            .map(|k| -0.2 + 0.04 * k as f64)
            .chain([1.2, 0.1, 3.0, -1.0, 0.75]);
        for t in times {
            assert_eq!(s.at_from(t, &mut cursor), s.at(t), "t = {t}");
        }
    }
}
