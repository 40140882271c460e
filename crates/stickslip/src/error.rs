//! Typed errors of the model library. Every variant carries the data a user needs to
//! fix the input: the key (a dotted path into the case, e.g. `string[1].id_m`), the
//! value and what is allowed.
// The fields of each variant are the values its message names.
#![allow(missing_docs)]

use thiserror::Error;

/// An input the model cannot accept, or a run that failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A number that must be finite is NaN or infinite.
    #[error("{key} = {value}: must be a finite number")]
    NonFinite { key: String, value: f64 },
    /// A quantity that must be strictly positive is not.
    #[error("{key} = {value}: must be greater than 0")]
    NonPositive { key: String, value: f64 },
    /// A quantity that must not be negative is.
    #[error("{key} = {value}: must be 0 or more")]
    Negative { key: String, value: f64 },
    /// A quantity outside its closed interval.
    #[error("{key} = {value}: must lie in [{min}, {max}]")]
    OutOfRange {
        key: String,
        value: f64,
        min: f64,
        max: f64,
    },
    /// Inner diameter not smaller than outer diameter.
    #[error("{key}: id_m = {id_m} must be smaller than od_m = {od_m}")]
    IdNotBelowOd { key: String, id_m: f64, od_m: f64 },
    /// A section gives neither an inner diameter nor both explicit properties.
    #[error("{key}: no id_m; give id_m (0 for a solid bar), or both polar_moment_m4 and area_m2")]
    MissingInnerDiameter { key: String },
    /// No string sections at all.
    #[error("string: at least one section is needed")]
    NoSections,
    /// More than one section leaves its length open.
    #[error(
        "{key}: only one section may omit length_m (to fill up to surface); {first} already does"
    )]
    SeveralOpenLengths { key: String, first: String },
    /// The sections below the open one are as long as, or longer than, the hole.
    #[error(
        "string: the sections with a length add up to {fixed_m} m, which leaves no room for \
         '{open}' above them in a hole {bit_depth_m} m deep"
    )]
    StringLongerThanHole {
        open: String,
        fixed_m: f64,
        bit_depth_m: f64,
    },
    /// All lengths given, and they do not add up to the bit depth.
    #[error(
        "string: the section lengths add up to {total_m} m but well.bit_depth_m = {bit_depth_m} m; \
         leave length_m out of one section to fill up to surface"
    )]
    LengthMismatch { total_m: f64, bit_depth_m: f64 },
    /// A survey with fewer than two stations.
    #[error("well.survey: at least 2 stations are needed, got {count}")]
    SurveyTooShort { count: usize },
    /// Survey measured depth not strictly increasing.
    #[error(
        "well.survey row {row}: measured depth {md_m} m is not greater than the row before ({previous_m} m); \
         stations must be in increasing measured depth"
    )]
    SurveyNotIncreasing {
        row: usize,
        md_m: f64,
        previous_m: f64,
    },
    /// The survey does not start at the surface.
    #[error("well.survey row 0: the first station must be at measured depth 0 m, got {md_m} m")]
    SurveyNotFromSurface { md_m: f64 },
    /// The bit is deeper than the last survey station.
    #[error(
        "well.bit_depth_m = {bit_depth_m} m is deeper than the last survey station ({last_md_m} m)"
    )]
    BitBelowSurvey { bit_depth_m: f64, last_md_m: f64 },
    /// Courant number above the stability limit.
    #[error(
        "simulation.courant = {courant}: must lie in (0, 1] (the upwind scheme is unstable above 1)"
    )]
    CourantTooLarge { courant: f64 },
    /// Too few cells for the string: a section gets no cell.
    #[error("simulation.cells = {cells}: must be at least {min} (one per string section)")]
    TooFewCells { cells: usize, min: usize },
    /// An output period that is not a whole number of controller samples.
    #[error(
        "{key} = {value} s: must be a whole multiple of top_drive.controller_period_s = {period_s} s"
    )]
    NotMultipleOfSample {
        key: String,
        value: f64,
        period_s: f64,
    },
    /// A setpoint schedule that is empty or goes backwards in time.
    #[error("{key}: {reason}")]
    BadSchedule { key: String, reason: String },
    /// A friction interval whose top is not above its bottom.
    #[error("{key}: from_md_m = {from_md_m} m must be smaller than to_md_m = {to_md_m} m")]
    EmptyInterval {
        key: String,
        from_md_m: f64,
        to_md_m: f64,
    },
    /// A friction interval that reaches outside the well.
    #[error(
        "{key}: [{from_md_m}, {to_md_m}] m reaches outside the well, which runs from 0 to \
         the last survey station at {survey_end_md_m} m"
    )]
    IntervalOutsideWell {
        key: String,
        from_md_m: f64,
        to_md_m: f64,
        survey_end_md_m: f64,
    },
    /// Two friction intervals that overlap.
    #[error(
        "{key} overlaps {other} between {overlap_from_m} and {overlap_to_m} m; \
         friction intervals must not overlap"
    )]
    IntervalsOverlap {
        key: String,
        other: String,
        overlap_from_m: f64,
        overlap_to_m: f64,
    },
    /// The soft-string model without a mud density.
    #[error(
        "well.mud_density_kg_m3 is required with friction.normal_force = \"soft-string\" \
         (buoyed weight); give 0 for an empty or air-filled hole"
    )]
    MissingMudDensity,
    /// Mud as dense as the steel of a section, or denser: no buoyed weight left.
    #[error(
        "well.mud_density_kg_m3 = {mud_density_kg_m3} must be smaller than \
         {key}.density_kg_m3 = {density_kg_m3} (the string would float)"
    )]
    MudTooDense {
        key: String,
        mud_density_kg_m3: f64,
        density_kg_m3: f64,
    },
    /// A profile snapshot time outside the run.
    #[error(
        "simulation.profile_times_s[{index}] = {time_s} s: must lie in [0, {duration_s}] \
         (the run's duration_s); when shortening a run, drop or change the snapshot times \
         too, e.g. --set 'simulation.profile_times_s=[]' for the default ones"
    )]
    ProfileTimeOutsideRun {
        index: usize,
        time_s: f64,
        duration_s: f64,
    },
    /// A run shorter than one controller sample.
    #[error(
        "simulation.duration_s = {value} s: must be at least one controller period \
         (top_drive.controller_period_s = {period_s} s)"
    )]
    RunTooShort { value: f64, period_s: f64 },
    /// A trend period longer than the run: the trend would hold only its first row.
    #[error(
        "simulation.output_period_s = {value} s: must not be longer than simulation.duration_s \
         = {duration_s} s (the trend would hold only the first row)"
    )]
    OutputPeriodTooLong { value: f64, duration_s: f64 },
    /// A run (or a set of runs) that would exhaust the machine's memory or run for days.
    #[error("{what} would need {needs}; the limit is {limit}: {hint}")]
    TooLarge {
        what: String,
        needs: String,
        limit: String,
        hint: String,
    },
    /// A controller's table given with another controller.
    #[error(
        "{key} is given but top_drive.controller = \"{controller}\"; it applies only with \
         controller = \"{wants}\" (remove the table or change the controller)"
    )]
    ControllerTable {
        key: String,
        controller: &'static str,
        wants: String,
    },
    /// A tuning that needs the string's first resonance when the string has none.
    #[error(
        "{key}: the string has no torsional resonance below 100 quarter-wave frequencies \
         (damped past its first mode), so the frequency to absorb cannot be computed; \
         give it, in Hz, greater than 0"
    )]
    NoResonance { key: String },
    /// A bit-friction key with the bit off bottom.
    #[error(
        "{key} is given but bit.state is \"off-bottom\" (the default); set \
         bit.state = \"on-bottom\" for a bit on bottom, or remove the key"
    )]
    BitKeyOffBottom { key: String },
    /// A key the on-bottom bit needs and the case does not give.
    #[error("{key} is required with bit.state = \"on-bottom\" ({what})")]
    MissingBitKey { key: String, what: &'static str },
    /// A bit friction law that weakens faster than the string can carry away.
    #[error(
        "bit.decay_speed_rad_s = {value} rad/s: the bit friction would weaken with speed \
         at (mu_s - mu_d) W r / omega_v = {slope_nm_s:.1} N m s/rad, not less than the \
         impedance of the lowest section ({impedance_nm_s:.1} N m s/rad), which makes the \
         bit boundary ill-posed; it must be greater than {min:.4} rad/s"
    )]
    BitWeakensTooFast {
        value: f64,
        slope_nm_s: f64,
        impedance_nm_s: f64,
        min: f64,
    },
    /// A run whose state became NaN or infinite.
    #[error(
        "the simulation became non-finite at t = {time_s} s, measured depth {depth_m} m; \
         check the controller gains, the top-drive inertia and the time step"
    )]
    NonFiniteState { time_s: f64, depth_m: f64 },
}

/// Check that `value` is finite.
pub(crate) fn finite(key: impl Into<String>, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NonFinite {
            key: key.into(),
            value,
        })
    }
}

/// Check that `value` is finite and > 0.
pub(crate) fn positive(key: impl Into<String>, value: f64) -> Result<f64, ModelError> {
    let key = key.into();
    finite(key.clone(), value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::NonPositive { key, value })
    }
}

/// Check that `value` is finite and >= 0.
pub(crate) fn non_negative(key: impl Into<String>, value: f64) -> Result<f64, ModelError> {
    let key = key.into();
    finite(key.clone(), value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::Negative { key, value })
    }
}

/// Check that `value` is finite and in `[min, max]`.
pub(crate) fn in_range(
    key: impl Into<String>,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, ModelError> {
    let key = key.into();
    finite(key.clone(), value)?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(ModelError::OutOfRange {
            key,
            value,
            min,
            max,
        })
    }
}
