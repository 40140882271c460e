//! Synthetic records, shared by the tests, the benchmark, the examples and the docs:
//! a simulated start-up with known friction, plus white noise on the logged torque
//! and speed, as a rig would log it (no bit speed).

use crate::error::FitError;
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
