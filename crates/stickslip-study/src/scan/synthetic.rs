//! Synthetic rig logs made by the simulator, for the example log
//! (`cargo run --release -p stickslip-study --example make-rig-log`), the tests and
//! the docs: rest at connections, string tripped in between, rotational start-ups
//! off bottom with their own friction, and drilling on bottom, with noise on every
//! channel, as a rig logs them.

use stickslip::spec::{BitSpec, BitStateSpec};
use stickslip::{Case, CaseSpec, ModelError, RPM, simulate};
use stickslip_case::log::RigLog;
use stickslip_case::output::Fixed;
use stickslip_fit::synthetic::Noise;

/// One stretch of the log.
#[derive(Debug, Clone, PartialEq)]
pub enum Piece {
    /// The top drive at rest (a connection), the bit at `bit_depth_m`, or moving
    /// linearly to `to_depth_m` (tripping in).
    Rest {
        /// Length \[s\].
        secs: f64,
        /// Bit depth at the start \[m\].
        bit_depth_m: f64,
        /// Bit depth at the end \[m\].
        to_depth_m: f64,
    },
    /// A start-up from rest off bottom, simulated with this friction: `lead_s` at
    /// rest, the setpoint for `turning_s`, then stopped (and `stop_s` to come to rest).
    StartUp {
        /// Bit depth \[m\].
        bit_depth_m: f64,
        /// μ.
        static_coefficient: f64,
        /// f_rat.
        dynamic_ratio: f64,
        /// ω_c \[rad/s\].
        threshold_speed_rad_s: f64,
        /// Setpoint \[rpm\].
        setpoint_rpm: f64,
        /// Rest before the setpoint is given \[s\].
        lead_s: f64,
        /// Turning time \[s\].
        turning_s: f64,
        /// Time to rest after the stop \[s\].
        stop_s: f64,
    },
    /// Drilling: the bit on bottom with `weight_on_bit_n`, turning at the setpoint,
    /// the hole deepened at `rate_m_per_h` (bit depth = hole depth).
    Drilling {
        /// Length \[s\].
        secs: f64,
        /// Bit (and hole) depth at the start \[m\].
        from_depth_m: f64,
        /// Rate of penetration \[m/h\].
        rate_m_per_h: f64,
        /// Setpoint \[rpm\].
        setpoint_rpm: f64,
        /// Weight on bit \[N\].
        weight_on_bit_n: f64,
    },
}

/// A synthetic log: the base case, the pieces, the sampling and the noise.
#[derive(Debug, Clone, PartialEq)]
pub struct LogPlan {
    /// The well and string (the bit depth and friction of each piece replace its own).
    pub base: CaseSpec,
    /// The pieces, in order.
    pub pieces: Vec<Piece>,
    /// Sample period \[s\], a whole multiple of the case's controller period.
    pub sample_period_s: f64,
    /// Hole depth before any drilling \[m\].
    pub hole_depth_m: f64,
    /// Hook load with the bit off bottom (held constant here) \[N\].
    pub hook_load_n: f64,
    /// Noise (standard deviation) on the top-drive speed \[rpm\].
    pub speed_noise_rpm: f64,
    /// Noise on the torque \[N m\].
    pub torque_noise_nm: f64,
    /// Noise on the depths and the block position \[m\].
    pub depth_noise_m: f64,
    /// Noise on the hook load \[N\].
    pub hook_load_noise_n: f64,
    /// Seed of the noise.
    pub seed: u64,
}

/// The truth of one start-up of a synthetic log.
#[derive(Debug, Clone, PartialEq)]
pub struct Truth {
    /// When the setpoint was given \[s, log time\].
    pub setpoint_time_s: f64,
    /// Bit depth \[m\].
    pub bit_depth_m: f64,
    /// μ, f_rat, ω_c.
    pub friction: [f64; 3],
}

/// A log being built.
struct Builder {
    log: RigLog,
    noise: Noise,
    dt: f64,
}

impl Builder {
    fn now(&self) -> f64 {
        self.log.time_s.len() as f64 * self.dt
    }

    fn push(&mut self, plan: &LogPlan, rpm: f64, torque: f64, bit: f64, hole: f64, hook: f64) {
        let n = &mut self.noise;
        let l = &mut self.log;
        l.time_s.push(l.time_s.len() as f64 * self.dt);
        l.top_drive_speed_rad_s
            .push((rpm + plan.speed_noise_rpm * n.normal()) * RPM);
        l.torque_nm.push(torque + plan.torque_noise_nm * n.normal());
        let bit_logged = bit + plan.depth_noise_m * n.normal();
        l.bit_depth_m.get_or_insert_with(Vec::new).push(bit_logged);
        l.hole_depth_m
            .get_or_insert_with(Vec::new)
            .push(hole + plan.depth_noise_m * n.normal());
        // A 30 m stand: the block is lowered as the bit goes down, raised at a
        // connection.
        l.block_position_m
            .get_or_insert_with(Vec::new)
            .push(32.0 - bit.rem_euclid(30.0) + plan.depth_noise_m * n.normal());
        l.hook_load_n
            .get_or_insert_with(Vec::new)
            .push(hook + plan.hook_load_noise_n * n.normal());
    }
}

/// Simulate `plan` into a log, and the truth of each start-up.
pub fn make_log(plan: &LogPlan) -> Result<(RigLog, Vec<Truth>), ModelError> {
    let dt = plan.sample_period_s;
    let mut b = Builder {
        log: RigLog::default(),
        noise: Noise::new(plan.seed),
        dt,
    };
    let mut hole = plan.hole_depth_m;
    let mut truths = vec![];
    for piece in &plan.pieces {
        match *piece {
            Piece::Rest {
                secs,
                bit_depth_m,
                to_depth_m,
            } => {
                let rows = (secs / dt).round() as usize;
                for k in 0..rows {
                    let f = k as f64 / rows.max(1) as f64;
                    let bit = bit_depth_m + f * (to_depth_m - bit_depth_m);
                    b.push(plan, 0.0, 0.0, bit, hole, plan.hook_load_n);
                }
            }
            Piece::StartUp {
                bit_depth_m,
                static_coefficient,
                dynamic_ratio,
                threshold_speed_rad_s,
                setpoint_rpm,
                lead_s,
                turning_s,
                stop_s,
            } => {
                let mut spec = plan.base.clone();
                spec.well.bit_depth_m = bit_depth_m;
                spec.friction.static_coefficient = static_coefficient;
                spec.friction.dynamic_ratio = dynamic_ratio;
                spec.friction.threshold_speed_rad_s = threshold_speed_rad_s;
                let step = spec.top_drive.controller_period_s;
                spec.top_drive.setpoint_rpm = None;
                spec.top_drive.setpoint_schedule = Some(vec![
                    [0.0, 0.0],
                    [lead_s, 0.0],
                    [lead_s + step, setpoint_rpm],
                    [lead_s + turning_s, setpoint_rpm],
                    [lead_s + turning_s + step, 0.0],
                ]);
                spec.simulation.duration_s = lead_s + turning_s + stop_s;
                spec.simulation.output_period_s = dt;
                spec.simulation.profile_times_s.clear();
                truths.push(Truth {
                    setpoint_time_s: b.now() + lead_s,
                    bit_depth_m,
                    friction: [static_coefficient, dynamic_ratio, threshold_speed_rad_s],
                });
                let trend = simulate(&Case::new(&spec)?)?.trend;
                for i in 0..trend.len() {
                    b.push(
                        plan,
                        trend.top_drive_speed_rad_s[i] / RPM,
                        trend.motor_torque_nm[i],
                        bit_depth_m,
                        hole,
                        plan.hook_load_n,
                    );
                }
            }
            Piece::Drilling {
                secs,
                from_depth_m,
                rate_m_per_h,
                setpoint_rpm,
                weight_on_bit_n,
            } => {
                let mut spec = plan.base.clone();
                spec.well.bit_depth_m = from_depth_m;
                spec.bit = BitSpec {
                    state: BitStateSpec::OnBottom,
                    weight_on_bit_n: Some(weight_on_bit_n),
                    radius_m: Some(0.108),
                    static_coefficient: Some(0.6),
                    dynamic_coefficient: Some(0.4),
                    decay_speed_rad_s: Some(4.0),
                };
                spec.top_drive.setpoint_rpm = Some(setpoint_rpm);
                spec.top_drive.setpoint_schedule = None;
                spec.simulation.duration_s = secs;
                spec.simulation.output_period_s = dt;
                spec.simulation.profile_times_s.clear();
                let trend = simulate(&Case::new(&spec)?)?.trend;
                for i in 0..trend.len() {
                    let depth = from_depth_m + trend.time_s[i] * rate_m_per_h / 3600.0;
                    hole = hole.max(depth);
                    b.push(
                        plan,
                        trend.top_drive_speed_rad_s[i] / RPM,
                        trend.motor_torque_nm[i],
                        depth,
                        hole,
                        plan.hook_load_n - weight_on_bit_n,
                    );
                }
            }
        }
    }
    b.log.lines = (2..b.log.time_s.len() + 2).collect();
    Ok((b.log, truths))
}

/// The header of [`log_csv`].
pub const LOG_HEADER: &str =
    "time_s,top_drive_speed_rpm,torque_nm,bit_depth_m,hole_depth_m,block_position_m,hook_load_n";

/// `log` as CSV with the default column names of [`stickslip_case::log::LogFormat`],
/// speeds in rpm; `comment` lines (without `#`) first.
pub fn log_csv(log: &RigLog, comment: &[String]) -> String {
    let mut s = String::new();
    for c in comment {
        s.push_str("# ");
        s.push_str(c);
        s.push('\n');
    }
    s.push_str(LOG_HEADER);
    s.push('\n');
    let channel = |v: &Option<Vec<f64>>, i: usize, d: usize| {
        v.as_ref()
            .map_or(String::new(), |v| Fixed(v[i], d).to_string())
    };
    for i in 0..log.len() {
        s.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            Fixed(log.time_s[i], 2),
            Fixed(log.top_drive_speed_rad_s[i] / RPM, 2),
            Fixed(log.torque_nm[i], 0),
            channel(&log.bit_depth_m, i, 3),
            channel(&log.hole_depth_m, i, 3),
            channel(&log.block_position_m, i, 3),
            channel(&log.hook_load_n, i, 0),
        ));
    }
    s
}

/// The mean of `v` over a centred window (for checks of a synthetic log).
pub fn smoothed(t: &[f64], v: &[f64], width_s: f64) -> Vec<f64> {
    stickslip_fit::problem::moving_average(t, v, width_s, stickslip_fit::problem::Ends::Truncate)
}
