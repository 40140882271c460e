//! Synthetic records, shared by the tests, the benchmark, the examples and the docs:
//! a simulated start-up with known friction, plus white noise on the logged torque
//! and speed, as a rig would log it (no bit speed).

use crate::error::FitError;
use crate::{Problem, ProblemSettings, default_parameters};
use stickslip::{Case, CaseSpec, Trend, simulate};

/// Deterministic normal noise: xorshift64* uniforms through Box-Muller, so a record
/// made with the same seed is the same on every machine.
#[derive(Debug, Clone)]
pub struct Noise(u64);

impl Noise {
    /// A generator from `seed` (0 is replaced by a fixed non-zero seed).
    pub fn new(seed: u64) -> Self {
        Self(if seed == 0 {
            0x9e37_79b9_7f4a_7c15
        } else {
            seed
        })
    }

    /// A uniform number in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal number.
    pub fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

/// The "rig record" of `spec`: its simulated trend (the case's controller, sampled at
/// its output period) with white noise of `torque_noise_nm` on the motor torque and
/// `speed_noise_rad_s` on the top-drive speed; no surface torque, no bit speed.
pub fn noisy_record(
    spec: &CaseSpec,
    torque_noise_nm: f64,
    speed_noise_rad_s: f64,
    seed: u64,
) -> Result<Trend, FitError> {
    let out = simulate(&Case::new(spec)?)?.trend;
    let mut noise = Noise::new(seed);
    let top_drive_speed_rad_s = out
        .top_drive_speed_rad_s
        .iter()
        .map(|w| w + speed_noise_rad_s * noise.normal())
        .collect();
    let motor_torque_nm = out
        .motor_torque_nm
        .iter()
        .map(|t| t + torque_noise_nm * noise.normal())
        .collect();
    Ok(Trend {
        time_s: out.time_s,
        top_drive_speed_rad_s,
        motor_torque_nm,
        surface_torque_nm: vec![],
        bit_speed_rad_s: vec![],
    })
}

/// One synthetic rig record of the recovery benchmark: a start-up of a known string
/// with known friction, simulated with the case's PI controller, then logged as a rig
/// logs it: white noise on speed and torque, a constant torque-sensor offset, rest
/// before the start-up at an arbitrary clock time, and a stretch of rows missing.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Which of the paper's wells the string and survey come from: `"A"` or `"B"`.
    pub well: &'static str,
    /// Bit depth \[m\].
    pub bit_depth_m: f64,
    /// Setpoint \[rpm\].
    pub rpm: f64,
    /// True static friction coefficient μ.
    pub static_coefficient: f64,
    /// True dynamic ratio f_rat.
    pub dynamic_ratio: f64,
    /// True threshold speed ω_c \[rad/s\].
    pub threshold_speed_rad_s: f64,
    /// Torque noise (standard deviation, white at the record rate) \[N m\].
    pub torque_noise_nm: f64,
    /// Speed noise (standard deviation) \[rad/s\].
    pub speed_noise_rad_s: f64,
    /// Constant offset of the torque sensor \[N m\].
    pub torque_offset_nm: f64,
    /// Rest logged before the start-up \[s\].
    pub rest_s: f64,
    /// Clock time of the record's first row \[s\].
    pub clock_start_s: f64,
    /// Rows missing from `gap_s.0` to `gap_s.1` after the record's first row \[s\].
    pub gap_s: (f64, f64),
    /// Length of the simulated start-up (after the rest) \[s\].
    pub duration_s: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Scenario {
    /// The case that made the record: the well's string and survey (extended as a
    /// tangent to 4000 m), the bit at `bit_depth_m`, the true friction and setpoint,
    /// and the well's own numerics (1000 cells, upwind, 100 Hz).
    pub fn case(&self) -> CaseSpec {
        let mut spec = match self.well {
            "A" => stickslip::samples::well_a(),
            _ => stickslip::samples::well_b_reference(),
        };
        if let Some(last) = spec.well.survey.last().copied()
            && last[0] < 4000.0
        {
            spec.well.survey.push([4000.0, last[1], last[2]]);
        }
        spec.title = format!(
            "Well {} at {} m, {} rpm, mu {}, f_rat {}, omega_c {}",
            self.well,
            self.bit_depth_m,
            self.rpm,
            self.static_coefficient,
            self.dynamic_ratio,
            self.threshold_speed_rad_s
        );
        spec.well.bit_depth_m = self.bit_depth_m;
        spec.top_drive.setpoint_rpm = Some(self.rpm);
        spec.friction.static_coefficient = self.static_coefficient;
        spec.friction.dynamic_ratio = self.dynamic_ratio;
        spec.friction.threshold_speed_rad_s = self.threshold_speed_rad_s;
        spec.simulation.duration_s = self.duration_s;
        spec
    }

    /// The case as a fit with the controller drive needs it: [`Scenario::case`] with
    /// its setpoint stepping up when the record's start-up begins, after the rest
    /// logged before it (the record's rows from there on are the run of
    /// [`Scenario::case`], shifted).
    pub fn case_as_logged(&self) -> CaseSpec {
        let mut spec = self.case();
        let dt = spec.simulation.output_period_s;
        let start_s = (self.rest_s / dt).round() * dt;
        spec.top_drive.setpoint_rpm = None;
        spec.top_drive.setpoint_schedule =
            Some(vec![[0.0, 0.0], [start_s - 1e-6, 0.0], [start_s, self.rpm]]);
        spec.simulation.duration_s = self.duration_s + start_s;
        spec
    }

    /// The true values of the three friction parameters, in [`Parameter::ALL`] order.
    ///
    /// [`Parameter::ALL`]: crate::Parameter::ALL
    pub fn truth(&self) -> [f64; 3] {
        [
            self.static_coefficient,
            self.dynamic_ratio,
            self.threshold_speed_rad_s,
        ]
    }

    /// The problem of fitting μ, f_rat and ω_c of [`Scenario::case`] to
    /// [`Scenario::record`] from the default bounds, set up with `settings`.
    pub fn problem(&self, settings: &ProblemSettings) -> Result<Problem, FitError> {
        Problem::new(
            &self.case(),
            &self.record()?,
            &default_parameters(false),
            settings,
        )
    }

    /// The record as a rig would log it (type docs).
    pub fn record(&self) -> Result<Trend, FitError> {
        let clean = noisy_record(&self.case(), 0.0, 0.0, self.seed)?;
        let dt = clean.time_s[1] - clean.time_s[0];
        let lead = (self.rest_s / dt).round() as usize;
        let mut noise = Noise::new(self.seed);
        let mut out = Trend::default();
        let rows = (0..lead).map(|i| (i as f64 * dt, 0.0, 0.0)).chain(
            clean.time_s.iter().enumerate().map(|(i, &t)| {
                (
                    t + lead as f64 * dt,
                    clean.top_drive_speed_rad_s[i],
                    clean.motor_torque_nm[i],
                )
            }),
        );
        for (t, w, tau) in rows {
            let (nw, nt) = (noise.normal(), noise.normal());
            if t >= self.gap_s.0 && t < self.gap_s.1 {
                continue;
            }
            out.time_s.push(self.clock_start_s + t);
            out.top_drive_speed_rad_s
                .push(w + self.speed_noise_rad_s * nw);
            out.motor_torque_nm
                .push(tau + self.torque_offset_nm + self.torque_noise_nm * nt);
        }
        Ok(out)
    }
}

/// The recovery benchmark's records (docs/sweep-and-fit.md): `n` scenarios spread
/// over μ 0.15–0.6, f_rat 0.5–0.9, ω_c 0.5–2 rad/s, 30–120 rpm and bit depths of
/// 1500–4000 m by a Halton sequence (bases 2, 3, 5, 7, 11), alternating Wells A and B,
/// each with 0.3 rpm and 300 N m of noise, a torque offset of −800 to 800 N m, 1–3 s
/// of rest before the start-up, and half a second of rows missing after the
/// break-off.
pub fn benchmark_scenarios(n: usize) -> Vec<Scenario> {
    (0..n)
        .map(|i| {
            let k = i as u64 + 1;
            let h = |base: u64| halton(k, base);
            let lerp = |lo: f64, hi: f64, u: f64| lo + (hi - lo) * u;
            let round = |x: f64, step: f64| (x / step).round() * step;
            let rest_s = round(lerp(1.0, 3.0, h(13)), 0.01);
            Scenario {
                well: if i % 2 == 0 { "A" } else { "B" },
                bit_depth_m: round(lerp(1500.0, 4000.0, h(11)), 10.0),
                rpm: round(lerp(30.0, 120.0, h(7)), 1.0),
                static_coefficient: round(lerp(0.15, 0.6, h(2)), 0.001),
                dynamic_ratio: round(lerp(0.5, 0.9, h(3)), 0.001),
                threshold_speed_rad_s: round(lerp(0.5, 2.0, h(5)), 0.001),
                torque_noise_nm: 300.0,
                speed_noise_rad_s: 0.3 * stickslip::RPM,
                torque_offset_nm: round(lerp(-800.0, 800.0, h(17)), 1.0),
                rest_s,
                clock_start_s: 3600.0 * (i as f64 + 1.0),
                gap_s: (rest_s + 20.0, rest_s + 20.5),
                duration_s: 45.0,
                seed: 0x5eed_0000_0000_0000 + k,
            }
        })
        .collect()
}

/// The `k`-th element of the van der Corput sequence in `base`, in (0, 1).
fn halton(mut k: u64, base: u64) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= base as f64;
        r += f * (k % base) as f64;
        k /= base;
    }
    r
}
