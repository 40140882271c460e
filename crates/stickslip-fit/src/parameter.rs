//! The fitted parameters: what they are called in `fit.json` and in the case file,
//! how far they may go, and how a trial value is put into a case.

use crate::error::FitError;
use serde::Serialize;
use stickslip::CaseSpec;

/// A parameter the fit can estimate. The paper's tuning variables are the first three
/// (section 6); the locked-in torque is the unknown initial twist of section 5.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Parameter {
    /// Static friction coefficient μ (`friction.static_coefficient`).
    #[serde(rename = "static_coefficient")]
    StaticCoefficient,
    /// Dynamic-to-static ratio f_rat (`friction.dynamic_ratio`).
    #[serde(rename = "dynamic_ratio")]
    DynamicRatio,
    /// Threshold speed ω_c \[rad/s\] (`friction.threshold_speed_rad_s`).
    #[serde(rename = "threshold_speed_rad_s")]
    ThresholdSpeed,
    /// Locked-in torque at t = 0 as a fraction of the break-off profile
    /// (`initial.locked_torque_fraction`).
    #[serde(rename = "locked_torque_fraction")]
    LockedTorqueFraction,
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Parameter {
    /// All parameters, in the order they are reported.
    pub const ALL: [Parameter; 4] = [
        Parameter::StaticCoefficient,
        Parameter::DynamicRatio,
        Parameter::ThresholdSpeed,
        Parameter::LockedTorqueFraction,
    ];

    /// The name in `fit.json`: the last part of the case key.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::StaticCoefficient => "static_coefficient",
            Parameter::DynamicRatio => "dynamic_ratio",
            Parameter::ThresholdSpeed => "threshold_speed_rad_s",
            Parameter::LockedTorqueFraction => "locked_torque_fraction",
        }
    }

    /// The symbol in plot titles and tables: μ, f_rat, ω_c.
    pub fn symbol(self) -> &'static str {
        match self {
            Parameter::StaticCoefficient => "μ",
            Parameter::DynamicRatio => "f_rat",
            Parameter::ThresholdSpeed => "ω_c",
            Parameter::LockedTorqueFraction => "locked torque",
        }
    }

    /// The unit after a value in plot titles and tables: rad/s for ω_c, none for the
    /// ratios.
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::ThresholdSpeed => " rad/s",
            _ => "",
        }
    }

    /// `value` as plot titles show it: the symbol, three decimals and the unit
    /// (`ω_c = 1.217 rad/s`).
    pub fn titled(self, value: f64) -> String {
        format!("{} = {value:.3}{}", self.symbol(), self.unit())
    }

    /// The key of the case file (for `--set`).
    pub fn case_key(self) -> &'static str {
        match self {
            Parameter::StaticCoefficient => "friction.static_coefficient",
            Parameter::DynamicRatio => "friction.dynamic_ratio",
            Parameter::ThresholdSpeed => "friction.threshold_speed_rad_s",
            Parameter::LockedTorqueFraction => "initial.locked_torque_fraction",
        }
    }

    /// Whether the model accepts `value` for this parameter; if not, what it accepts
    /// (`must lie in [0, 1]`), for a message that names where the value came from.
    pub fn admits(self, value: f64) -> Result<(), &'static str> {
        let (lo, hi, text) = self.limits();
        if value.is_finite() && (lo..=hi).contains(&value) {
            Ok(())
        } else {
            Err(text)
        }
    }

    /// What the model accepts, `(lower, upper, text)`; bounds must lie inside.
    fn limits(self) -> (f64, f64, &'static str) {
        match self {
            Parameter::StaticCoefficient => (0.0, f64::INFINITY, "must lie in [0, ∞)"),
            Parameter::DynamicRatio => (0.0, 1.0, "must lie in [0, 1]"),
            Parameter::ThresholdSpeed => (1e-6, f64::INFINITY, "must be greater than 0"),
            Parameter::LockedTorqueFraction => (-1.0, 1.0, "must lie in [−1, 1]"),
        }
    }

    /// Default search bounds: wide enough for field data (the paper's maps span
    /// μ, f_rat ∈ \[0.2, 0.8\] and ω_c ∈ \[0.5, 2\] rad/s; its Well B fit has μ = 0.885).
    pub fn default_bounds(self) -> (f64, f64) {
        match self {
            Parameter::StaticCoefficient => (0.02, 2.0),
            Parameter::DynamicRatio => (0.1, 1.0),
            Parameter::ThresholdSpeed => (0.1, 3.0),
            Parameter::LockedTorqueFraction => (-1.0, 1.0),
        }
    }

    /// Default number of coarse-grid points: the friction coefficients matter most,
    /// the threshold speed and the initial twist less (paper Figs. 13-14).
    pub fn default_grid_points(self) -> usize {
        match self {
            Parameter::StaticCoefficient | Parameter::DynamicRatio => 6,
            Parameter::ThresholdSpeed => 5,
            Parameter::LockedTorqueFraction => 3,
        }
    }

    /// The value of this parameter in `spec`.
    pub fn get(self, spec: &CaseSpec) -> f64 {
        match self {
            Parameter::StaticCoefficient => spec.friction.static_coefficient,
            Parameter::DynamicRatio => spec.friction.dynamic_ratio,
            Parameter::ThresholdSpeed => spec.friction.threshold_speed_rad_s,
            Parameter::LockedTorqueFraction => spec.initial.locked_torque_fraction,
        }
    }

    /// Put `value` into `spec`. Friction intervals keep their own coefficients (a
    /// cased interval, say, is taken as known); an interval without its own ratio
    /// follows `friction.dynamic_ratio`, as in the case file.
    pub fn set(self, spec: &mut CaseSpec, value: f64) {
        match self {
            Parameter::StaticCoefficient => spec.friction.static_coefficient = value,
            Parameter::DynamicRatio => spec.friction.dynamic_ratio = value,
            Parameter::ThresholdSpeed => spec.friction.threshold_speed_rad_s = value,
            Parameter::LockedTorqueFraction => spec.initial.locked_torque_fraction = value,
        }
    }
}

/// A parameter to fit, its search bounds and its coarse-grid points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bounded {
    /// The parameter.
    pub parameter: Parameter,
    /// Lowest value searched.
    pub lower: f64,
    /// Highest value searched.
    pub upper: f64,
    /// Points of the coarse grid across the bounds (≥ 1).
    pub grid_points: usize,
}

impl Bounded {
    /// The parameter with its default bounds and grid.
    pub fn new(parameter: Parameter) -> Self {
        let (lower, upper) = parameter.default_bounds();
        Self {
            parameter,
            lower,
            upper,
            grid_points: parameter.default_grid_points(),
        }
    }

    /// The same with other bounds.
    pub fn with_bounds(self, lower: f64, upper: f64) -> Self {
        Self {
            lower,
            upper,
            ..self
        }
    }

    /// Check the bounds against what the model accepts.
    pub fn validate(&self) -> Result<(), FitError> {
        let (lo, hi, text) = self.parameter.limits();
        let bad = |reason: String| FitError::BadBounds {
            parameter: self.parameter,
            lower: self.lower,
            upper: self.upper,
            reason,
        };
        if !(self.lower.is_finite() && self.upper.is_finite()) {
            return Err(bad("bounds must be finite numbers".into()));
        }
        if self.lower >= self.upper {
            return Err(bad("the lower bound must be below the upper".into()));
        }
        if self.lower < lo || self.upper > hi {
            return Err(bad(format!("the {} {text}", self.parameter)));
        }
        if self.grid_points == 0 {
            return Err(bad("the coarse grid needs at least 1 point".into()));
        }
        Ok(())
    }

    /// Width of the bounds.
    pub fn range(&self) -> f64 {
        self.upper - self.lower
    }

    /// `value` clipped to the bounds.
    pub fn clamp(&self, value: f64) -> f64 {
        value.clamp(self.lower, self.upper)
    }
}

/// `n` values from `a` to `b` evenly spaced in their logarithm, or evenly spaced
/// ([`linspace`]) where `a` is not positive.
pub fn log_spaced(a: f64, b: f64, n: usize) -> Vec<f64> {
    if a > 0.0 {
        linspace(a.ln(), b.ln(), n)
            .into_iter()
            .map(f64::exp)
            .collect()
    } else {
        linspace(a, b, n)
    }
}

/// `n` evenly spaced values from `a` to `b` (`a` alone for `n = 1`).
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => vec![],
        1 => vec![a],
        _ => (0..n)
            .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
            .collect(),
    }
}
