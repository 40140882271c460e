//! The paper's analysis of the stick-slip limit cycle (docs/model.md §6, paper section 4):
//! what the string and the survey alone predict, without a simulation.
//!
//! All integrals run over the exact friction profile F_c(x) of
//! [`Model::friction_profile`] (Gauss quadrature between its breakpoints), not over the
//! simulation grid.
//!
//! ```text
//! τ̄(x) = ∫_x^L F_c(ξ) dξ,   τ̄_m = τ̄(0)                    break-off torque (eqs. 26-27)
//! φ̄ = ∫_0^L τ̄(ξ) / (J G)(ξ) dξ                            break-off twist, top vs bit (eq. 29)
//! τ_min ≈ τ̄_m (1 − 2 (1 − f_rat))                          torque minimum (eq. 30)
//! Δτ_m ≈ 2 (1 − f_rat) τ̄_m                                 torque amplitude, max − min (eq. 39)
//! Δφ = 2 (1 − f_rat) φ̄,   t_bu = Δφ / ω_SP                 build-up (eqs. 33-34)
//! t_fp = 1 / f₁                                            fundamental period (Fig. 8)
//! t_p ≈ t_bu + t_fp                                        period (eq. 35)
//! inertia dominated if t_bu < t_fp, stick dominated if t_bu > t_fp   (eqs. 36-37)
//! ```
//!
//! The twist is integrated with the order of integration swapped (Fubini),
//! φ̄ = ∫_0^L F_c(η) C(η) dη with the compliance C(η) = ∫_0^η dξ/(J G), which is linear in
//! each section: one quadrature that breaks at the section boundaries and survey
//! stations, each section with its own J G. (Eq. 29 as printed integrates from 0 to x
//! and so gives 0 at the top; the twist of the top relative to the bit is the whole
//! integral.)
//!
//! Where f_rat varies with depth (friction intervals), the drop from static to dynamic
//! friction is integrated the same way: with the sliding torque profile
//! τ̄_d(x) = ∫_x^L f_rat F_c dξ and its twist φ̄_d = ∫_0^L τ̄_d/(J G) dξ,
//!
//! ```text
//! τ_min ≈ τ̄_m − 2 (τ̄_m − τ̄_d(0)),   Δτ_m ≈ 2 (τ̄_m − τ̄_d(0)),   Δφ = 2 (φ̄ − φ̄_d)
//! ```
//!
//! which is the paper's form with the friction-weighted ratio f_rat = τ̄_d(0)/τ̄_m in
//! the torques; with one f_rat for the whole string both are exactly the paper's.
//!
//! With the bit on bottom (an extension of the paper's off-bottom analysis) the bit's
//! static torque μ_s W r is one more load below the whole string and its dynamic
//! torque μ_d W r the sliding one: τ̄(x) = ∫_x^L F_c dξ + μ_s W r, τ̄_d(x) likewise with
//! f_rat F_c and μ_d W r, and the twists include the bit torque over the whole
//! compliance C(L). Off bottom both bit torques are 0 and everything is the paper's.
//!
//! f₁ is the first resonance of the string clamped at the top and free at the bit, the
//! first peak of |Z_in| in [`crate::frequency`], with the model's damping k_t.
//! ω_SP is the setpoint of largest magnitude. With f_rat = 1 the analysis predicts no
//! stick-slip; the paper's Fig. 10 shows the limit cycle already gone somewhere between
//! f_rat = 0.7 and 1, which this heuristic does not capture.

use crate::frequency::Response;
use crate::friction::integrate_piecewise;
use crate::model::Model;
use serde::Serialize;
use std::f64::consts::TAU;

/// Which kind of oscillation the analysis expects (paper eqs. 36-37).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Regime {
    /// t_bu < t_fp: the torque trend resembles free oscillations.
    InertiaDominated,
    /// t_bu ≥ t_fp: a sawtooth torque, long stick phases.
    StickDominated,
    /// f_rat = 1 (no drop from static to dynamic friction), no friction, or no
    /// rotation at all.
    NoStickSlip,
}

impl Regime {
    /// The name used in output: `inertia-dominated`, `stick-dominated`, `no-stick-slip`.
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::InertiaDominated => "inertia-dominated",
            Regime::StickDominated => "stick-dominated",
            Regime::NoStickSlip => "no-stick-slip",
        }
    }
}

impl std::fmt::Display for Regime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Something in the analysis a user should know about.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Warning {
    /// f_rat < 0.5: eq. 30 puts the torque minimum below zero, so the motor torque is
    /// expected to go negative during the cycle.
    NegativeMotorTorque {
        /// f_rat.
        dynamic_ratio: f64,
        /// The predicted minimum \[N m\].
        min_torque_nm: f64,
    },
    /// The setpoint is zero: the string is never wound up, no build-up time.
    NoRotation,
    /// |Z_in| has no peak (damping past the first mode): no fundamental period.
    NoResonance,
    /// A value far outside what drill strings and rigs have: most often a value in
    /// another unit than its key's (GPa as Pa, inches as metres, g/cm³ as kg/m³).
    /// The run is what the value says; the warning says what is usual.
    Unusual {
        /// The string section the key is of (`string[0]`), if any.
        section: Option<usize>,
        /// The key (`shear_modulus_pa`), within the section if any.
        key: &'static str,
        /// Its value, in the key's unit.
        value: f64,
        /// What drill strings have.
        usual: &'static str,
    },
    /// The setpoint is negative (the string turned backwards): the model is the
    /// same mirrored, so the figures are those of the speed's magnitude, with the
    /// torques' signs reversed in a simulation.
    ReverseRotation {
        /// The setpoint of largest magnitude [rad/s].
        setpoint_rad_s: f64,
    },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::NegativeMotorTorque {
                dynamic_ratio,
                min_torque_nm,
            } => write!(
                f,
                "dynamic ratio {dynamic_ratio:.3} is below 0.5: the torque minimum \
                 {:.1} kN m is negative, expect negative motor torque",
                min_torque_nm / 1e3
            ),
            Warning::NoRotation => write!(f, "the setpoint is 0: no build-up time or period"),
            Warning::Unusual {
                section,
                key,
                value,
                usual,
            } => write!(
                f,
                "{}{key} = {} lies far outside what drill strings have ({usual}): check the \
                 value and its unit",
                section.map_or(String::new(), |i| format!("string[{i}].")),
                if (1e-3..1e6).contains(&value.abs()) {
                    format!("{value}")
                } else {
                    format!("{value:e}")
                }
            ),
            Warning::ReverseRotation { setpoint_rad_s } => write!(
                f,
                "the setpoint {:.1} rpm is negative (reverse rotation): the figures are for its \
                 magnitude; torques in a simulation have the opposite sign",
                setpoint_rad_s / crate::RPM
            ),
            Warning::NoResonance => write!(
                f,
                "the string response has no resonance (overdamped): no fundamental period"
            ),
        }
    }
}

/// The break-off torque profile τ̄(x), sampled.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BreakOffProfile {
    /// Measured depth \[m\], increasing from 0 to L.
    pub md_m: Vec<f64>,
    /// τ̄(x) = ∫_x^L F_c \[N m\].
    pub torque_nm: Vec<f64>,
}

/// The paper's predictions for one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    /// Break-off torque τ̄_m = ∫_0^L F_c \[N m\] (eq. 27), plus μ_s W r with the bit
    /// on bottom.
    pub break_off_torque_nm: f64,
    /// Break-off twist of the top relative to the bit, φ̄ \[rad\] (eq. 29 over the string).
    pub break_off_twist_rad: f64,
    /// φ̄ in turns (φ̄ / 2π).
    pub break_off_twist_turns: f64,
    /// Dynamic-to-static ratio f_rat, friction-weighted over the string, τ̄_d(0)/τ̄_m
    /// (the case's f_rat when it is one for the whole string).
    pub dynamic_ratio: f64,
    /// Torque minimum over a cycle τ̄_m (1 − 2(1 − f_rat)) \[N m\] (eq. 30).
    pub min_torque_nm: f64,
    /// Torque amplitude, max − min over a cycle, 2 (1 − f_rat) τ̄_m \[N m\] (eq. 39).
    pub torque_amplitude_nm: f64,
    /// Twist to rebuild each cycle Δφ = 2 (1 − f_rat) φ̄ \[rad\] (eq. 33).
    pub rebuild_twist_rad: f64,
    /// Setpoint ω_SP used for the build-up time (the largest of the case) \[rad/s\].
    pub setpoint_rad_s: f64,
    /// Build-up time t_bu = Δφ / ω_SP \[s\] (eq. 34); `None` when ω_SP = 0.
    pub buildup_time_s: Option<f64>,
    /// First resonance f₁ of the string clamped at the top, free at the bit \[Hz\].
    pub fundamental_frequency_hz: Option<f64>,
    /// Fundamental period t_fp = 1/f₁ \[s\].
    pub fundamental_period_s: Option<f64>,
    /// Predicted limit-cycle period t_p = t_bu + t_fp \[s\] (eq. 35).
    pub predicted_period_s: Option<f64>,
    /// Regime (eqs. 36-37).
    pub regime: Regime,
    /// Warnings, in the order found.
    pub warnings: Vec<Warning>,
    /// τ̄(x) on a depth grid (breakpoints and about 100 even intervals).
    pub break_off_profile: BreakOffProfile,
}

/// The ranges outside which a value is warned of ([`Warning::Unusual`]), wide enough
/// for every drill string material (composite pipe to tungsten-weighted collars) and
/// size (coiled tubing to the largest collars), and for scaled laboratory rigs' sizes.
const USUAL_SHEAR_MODULUS_PA: (f64, f64, &str) = (
    5e9,
    2.5e11,
    "5 to 250 GPa: steel about 80, titanium 44, aluminium 27, composites from 5",
);
const USUAL_DENSITY_KG_M3: (f64, f64, &str) = (
    1000.0,
    20000.0,
    "1000 to 20000 kg/m³: steel 7850, aluminium 2800, tungsten alloys up to 18000",
);
const USUAL_OD_M: (f64, f64, &str) = (
    0.005,
    1.0,
    "5 mm to 1 m: drill pipe 0.06-0.17 m, collars up to 0.28 m",
);
const USUAL_SETPOINT_RPM: (f64, f64, &str) =
    (0.0, 1000.0, "top drives turn up to a few hundred rpm");

/// The values of `model` outside their usual ranges (also [`Analysis::warnings`]),
/// for a command to show when a run fails.
pub fn unusual(model: &Model) -> Vec<Warning> {
    let mut out = vec![];
    let mut check = |section, key, value: f64, (lo, hi, usual): (f64, f64, &'static str)| {
        if !(lo..=hi).contains(&value) {
            out.push(Warning::Unusual {
                section,
                key,
                value,
                usual,
            });
        }
    };
    for (i, s) in model.string.sections().iter().enumerate() {
        let at = Some(i);
        check(
            at,
            "shear_modulus_pa",
            s.shear_modulus_pa(),
            USUAL_SHEAR_MODULUS_PA,
        );
        check(at, "density_kg_m3", s.density_kg_m3(), USUAL_DENSITY_KG_M3);
        check(at, "od_m", s.od_m(), USUAL_OD_M);
    }
    let rpm = model.top_drive.setpoint.largest_magnitude().abs() / crate::RPM;
    check(None, "top_drive.setpoint_rpm", rpm, USUAL_SETPOINT_RPM);
    out
}

impl Analysis {
    /// Analyse `model`.
    pub fn new(model: &Model) -> Self {
        let profile = model.friction_profile();
        let length = model.string.length_m();
        let (bit_static_nm, bit_dynamic_nm) = bit_torques_nm(model);
        let string_compliance = compliance_to(model, length);
        let string_break_off_nm = profile.integral(0.0, length);
        let string_twist_rad = break_off_twist_rad(model);
        // One f_rat for the whole string: the paper's forms, exactly.
        let uniform = model.friction.intervals().is_empty();
        let f_case = model.friction.dynamic_ratio();
        let (string_sliding_nm, string_sliding_twist_rad) = if uniform {
            (f_case * string_break_off_nm, f_case * string_twist_rad)
        } else {
            (
                profile.dynamic_integral(0.0, length),
                twist_rad(model, |x| profile.dynamic_torque_per_m(x)),
            )
        };
        let uniform = uniform && model.bit.friction().is_none();
        let break_off_torque_nm = string_break_off_nm + bit_static_nm;
        let break_off_twist_rad = string_twist_rad + bit_static_nm * string_compliance;
        let sliding_torque_nm = string_sliding_nm + bit_dynamic_nm;
        let sliding_twist_rad = string_sliding_twist_rad + bit_dynamic_nm * string_compliance;
        let f_rat = if uniform || break_off_torque_nm <= 0.0 {
            f_case
        } else {
            sliding_torque_nm / break_off_torque_nm
        };
        let torque_amplitude_nm = 2.0 * (break_off_torque_nm - sliding_torque_nm);
        let min_torque_nm = break_off_torque_nm - torque_amplitude_nm;
        let rebuild_twist_rad = 2.0 * (break_off_twist_rad - sliding_twist_rad);
        // The model is symmetric under ω → −ω: a string turned backwards winds up and
        // slips alike, so the analysis takes the setpoint's magnitude.
        let signed = model.top_drive.setpoint.largest_magnitude();
        let setpoint_rad_s = signed.abs();
        let mut warnings = unusual(model);
        if signed < 0.0 {
            warnings.push(Warning::ReverseRotation {
                setpoint_rad_s: signed,
            });
        }
        if min_torque_nm < 0.0 {
            warnings.push(Warning::NegativeMotorTorque {
                dynamic_ratio: f_rat,
                min_torque_nm,
            });
        }
        let buildup_time_s = if setpoint_rad_s > 0.0 {
            Some(rebuild_twist_rad / setpoint_rad_s)
        } else {
            warnings.push(Warning::NoRotation);
            None
        };
        let fundamental_frequency_hz = Response::new(model).first_resonance_hz();
        if fundamental_frequency_hz.is_none() {
            warnings.push(Warning::NoResonance);
        }
        let fundamental_period_s = fundamental_frequency_hz.map(|f| 1.0 / f);
        let predicted_period_s = buildup_time_s.zip(fundamental_period_s).map(|(a, b)| a + b);
        let regime = match (buildup_time_s, fundamental_period_s) {
            _ if torque_amplitude_nm <= 1e-12 * break_off_torque_nm => Regime::NoStickSlip,
            (None, _) => Regime::NoStickSlip,
            (Some(t_bu), Some(t_fp)) if t_bu < t_fp => Regime::InertiaDominated,
            (Some(_), _) => Regime::StickDominated,
        };
        Self {
            break_off_torque_nm,
            break_off_twist_rad,
            break_off_twist_turns: break_off_twist_rad / TAU,
            dynamic_ratio: f_rat,
            min_torque_nm,
            torque_amplitude_nm,
            rebuild_twist_rad,
            setpoint_rad_s,
            buildup_time_s,
            fundamental_frequency_hz,
            fundamental_period_s,
            predicted_period_s,
            regime,
            warnings,
            break_off_profile: break_off_profile(model, 100),
        }
    }
}

/// The bit's static and dynamic torque, μ_s W r and μ_d W r \[N m\] (0 off bottom).
pub fn bit_torques_nm(model: &Model) -> (f64, f64) {
    model.bit.friction().map_or((0.0, 0.0), |f| {
        (
            f.static_torque_nm(),
            f.dynamic_coefficient * f.weight_on_bit_n * f.radius_m,
        )
    })
}

/// τ̄(x) = ∫_x^L F_c dξ (+ μ_s W r on bottom) \[N m\] at measured depth `md_m` (eq. 26).
pub fn break_off_torque_nm(model: &Model, md_m: f64) -> f64 {
    model
        .friction_profile()
        .integral(md_m, model.string.length_m())
        + bit_torques_nm(model).0
}

/// τ̄ on the friction profile's breakpoints merged with `intervals` even intervals of
/// \[0, L\].
pub fn break_off_profile(model: &Model, intervals: usize) -> BreakOffProfile {
    let length = model.string.length_m();
    let n = intervals.max(1);
    let mut md_m: Vec<f64> = (0..=n)
        .map(|i| length * i as f64 / n as f64)
        .chain(model.friction_profile().breakpoints_m())
        .collect();
    md_m.sort_by(f64::total_cmp);
    md_m.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * length.max(1.0));
    let torque_nm = break_off_torques_nm(model, &md_m);
    BreakOffProfile { md_m, torque_nm }
}

/// τ̄(x) \[N m\] at the increasing depths `md_m`, summed upwards from the bit (starting
/// from the bit's static torque μ_s W r on bottom, 0 off bottom) one interval at a time
/// (each interval an exact quadrature).
pub fn break_off_torques_nm(model: &Model, md_m: &[f64]) -> Vec<f64> {
    let profile = model.friction_profile();
    let mut below = model.string.length_m();
    let mut acc = bit_torques_nm(model).0;
    let mut out = vec![0.0; md_m.len()];
    for (j, &x) in md_m.iter().enumerate().rev() {
        acc += profile.integral(x, below);
        out[j] = acc;
        below = x;
    }
    out
}

/// Torsional compliance from the top down to `md_m`, C = ∫_0^x dξ/(J G) \[rad/(N m)\].
pub fn compliance_to(model: &Model, md_m: f64) -> f64 {
    model
        .string
        .sections()
        .iter()
        .map(|s| (md_m.min(s.bottom_md_m()) - s.top_md_m).max(0.0) / s.torsional_stiffness())
        .sum()
}

/// Break-off twist of the top relative to the bit, φ̄ = ∫_0^L τ̄/(J G) \[rad\] (eq. 29),
/// computed as ∫_0^L F_c(η) C(η) dη (see the module docs).
pub fn break_off_twist_rad(model: &Model) -> f64 {
    let profile = model.friction_profile();
    twist_rad(model, |x| profile.static_torque_per_m(x))
}

/// Twist of the top relative to the bit held by a torque profile τ(x) = ∫_x^L q with
/// `torque_per_m` q(x) \[N m/m\], at rest: ∫_0^L τ/(J G) dx = ∫_0^L q C dx \[rad\].
fn twist_rad(model: &Model, torque_per_m: impl Fn(f64) -> f64) -> f64 {
    integrate_piecewise(
        &model.friction_profile().breakpoints_m(),
        0.0,
        model.string.length_m(),
        |x| torque_per_m(x) * compliance_to(model, x),
    )
}
