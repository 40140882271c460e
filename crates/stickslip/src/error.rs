//! Typed errors of the model library. Every variant about an input carries its key
//! as data, a typed [`Path`] into the case (e.g. `string[1].id_m`, `well.survey[3]`;
//! [`ModelError::key`]), with the value and what is allowed; the message names the
//! same key in words.
// The fields of each variant are the values its message names.
#![allow(missing_docs)]

use crate::key::{Path, Segment};
use thiserror::Error;

/// An input the model cannot accept, or a run that failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A number that must be finite is NaN or infinite.
    #[error("{} = {value}: must be a finite number", shown(.key, *.column))]
    NonFinite {
        key: Path,
        column: Option<&'static str>,
        value: f64,
    },
    /// A quantity that must be strictly positive is not.
    #[error("{} = {value}: must be greater than 0", shown(.key, *.column))]
    NonPositive {
        key: Path,
        column: Option<&'static str>,
        value: f64,
    },
    /// A quantity that must not be negative is.
    #[error("{} = {value}: must be 0 or more", shown(.key, *.column))]
    Negative {
        key: Path,
        column: Option<&'static str>,
        value: f64,
    },
    /// A quantity outside its closed interval.
    #[error("{} = {value}: must lie in [{min}, {max}]", shown(.key, *.column))]
    OutOfRange {
        key: Path,
        column: Option<&'static str>,
        value: f64,
        min: f64,
        max: f64,
    },
    /// Inner diameter not smaller than outer diameter (`key` is the section's `id_m`).
    #[error("{} ({name}): id_m = {id_m} must be smaller than od_m = {od_m}", .key.parent())]
    IdNotBelowOd {
        key: Path,
        name: String,
        id_m: f64,
        od_m: f64,
    },
    /// A section gives neither an inner diameter nor both explicit properties (`key`
    /// is the section's `id_m`).
    #[error(
        "{} ({name}): no id_m; give id_m (0 for a solid bar), or both polar_moment_m4 and area_m2",
        .key.parent()
    )]
    MissingInnerDiameter { key: Path, name: String },
    /// No string sections at all.
    #[error("{key}: at least one section is needed")]
    NoSections { key: Path },
    /// More than one section leaves its length open (`key` is the second such
    /// section's `length_m`).
    #[error(
        "{} ({name}): only one section may omit length_m (to fill up to surface); {first} already does",
        .key.parent()
    )]
    SeveralOpenLengths {
        key: Path,
        name: String,
        first: String,
    },
    /// The sections below the open one are as long as, or longer than, the hole.
    #[error(
        "{key}: the sections with a length add up to {fixed_m} m, which leaves no room for \
         '{open}' above them in a hole {bit_depth_m} m deep"
    )]
    StringLongerThanHole {
        key: Path,
        open: String,
        fixed_m: f64,
        bit_depth_m: f64,
    },
    /// All lengths given, and they do not add up to the bit depth.
    #[error(
        "{key}: the section lengths add up to {total_m} m but well.bit_depth_m = {bit_depth_m} m; \
         leave length_m out of one section to fill up to surface"
    )]
    LengthMismatch {
        key: Path,
        total_m: f64,
        bit_depth_m: f64,
    },
    /// A survey with fewer than two stations.
    #[error("{key}: {}", survey_too_short(*count))]
    SurveyTooShort { key: Path, count: usize },
    /// Survey measured depth not strictly increasing (`key` is the station).
    #[error(
        "{}: measured depth {md_m} m is not greater than the row before ({previous_m} m); \
         stations must be in increasing measured depth",
        row(.key)
    )]
    SurveyNotIncreasing {
        key: Path,
        md_m: f64,
        previous_m: f64,
    },
    /// The survey does not start at the surface (`key` is the first station).
    #[error("{}: the first station must be at measured depth 0 m, got {md_m} m", row(.key))]
    SurveyNotFromSurface { key: Path, md_m: f64 },
    /// The bit is deeper than the last survey station.
    #[error("{key} = {bit_depth_m} m is deeper than the last survey station ({last_md_m} m)")]
    BitBelowSurvey {
        key: Path,
        bit_depth_m: f64,
        last_md_m: f64,
    },
    /// Courant number above the stability limit.
    #[error("{key} = {courant}: must lie in (0, 1] (the upwind scheme is unstable above 1)")]
    CourantTooLarge { key: Path, courant: f64 },
    /// Too few cells for the string: a section gets no cell.
    #[error("{key} = {cells}: must be at least {min} (one per string section)")]
    TooFewCells { key: Path, cells: usize, min: usize },
    /// An output period that is not a whole number of controller samples.
    #[error(
        "{key} = {value} s: must be a whole multiple of top_drive.controller_period_s = {period_s} s"
    )]
    NotMultipleOfSample {
        key: Path,
        value: f64,
        period_s: f64,
    },
    /// A setpoint schedule that is empty or goes backwards in time.
    #[error("{key}: {reason}")]
    BadSchedule { key: Path, reason: String },
    /// A friction interval whose top is not above its bottom.
    #[error("{key}: from_md_m = {from_md_m} m must be smaller than to_md_m = {to_md_m} m")]
    EmptyInterval {
        key: Path,
        from_md_m: f64,
        to_md_m: f64,
    },
    /// A friction interval that reaches outside the well.
    #[error(
        "{key}: [{from_md_m}, {to_md_m}] m reaches outside the well, which runs from 0 to \
         the last survey station at {survey_end_md_m} m"
    )]
    IntervalOutsideWell {
        key: Path,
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
        key: Path,
        other: Path,
        overlap_from_m: f64,
        overlap_to_m: f64,
    },
    /// The soft-string model without a mud density.
    #[error(
        "{key} is required with friction.normal_force = \"soft-string\" \
         (buoyed weight); give 0 for an empty or air-filled hole"
    )]
    MissingMudDensity { key: Path },
    /// Mud as dense as the steel of a section, or denser: no buoyed weight left
    /// (`key` is the mud density, `section` the string section).
    #[error(
        "{key} = {mud_density_kg_m3} must be smaller than \
         {section}.density_kg_m3 = {density_kg_m3} (the string would float)"
    )]
    MudTooDense {
        key: Path,
        section: Path,
        mud_density_kg_m3: f64,
        density_kg_m3: f64,
    },
    /// A profile snapshot time outside the run.
    #[error(
        "{key} = {time_s} s: must lie in [0, {duration_s}] \
         (the run's duration_s); when shortening a run, drop or change the snapshot times \
         too, e.g. --set 'simulation.profile_times_s=[]' for the default ones"
    )]
    ProfileTimeOutsideRun {
        key: Path,
        time_s: f64,
        duration_s: f64,
    },
    /// A run shorter than one controller sample.
    #[error(
        "{key} = {value} s: must be at least one controller period \
         (top_drive.controller_period_s = {period_s} s)"
    )]
    RunTooShort {
        key: Path,
        value: f64,
        period_s: f64,
    },
    /// A trend period longer than the run: the trend would hold only its first row.
    #[error(
        "{key} = {value} s: must not be longer than simulation.duration_s \
         = {duration_s} s (the trend would hold only the first row)"
    )]
    OutputPeriodTooLong {
        key: Path,
        value: f64,
        duration_s: f64,
    },
    /// A run (or a set of runs) that would exhaust the machine's memory or run for
    /// days: not about one key.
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
        key: Path,
        controller: &'static str,
        wants: String,
    },
    /// A tuning that needs the string's first resonance when the string has none.
    #[error(
        "{key}: the string has no torsional resonance below 100 quarter-wave frequencies \
         (damped past its first mode), so the frequency to absorb cannot be computed; \
         give it, in Hz, greater than 0"
    )]
    NoResonance { key: Path },
    /// A bit-friction key with the bit off bottom.
    #[error(
        "{key} is given but bit.state is \"off-bottom\" (the default); set \
         bit.state = \"on-bottom\" for a bit on bottom, or remove the key"
    )]
    BitKeyOffBottom { key: Path },
    /// A key the on-bottom bit needs and the case does not give.
    #[error("{key} is required with bit.state = \"on-bottom\" ({what})")]
    MissingBitKey { key: Path, what: &'static str },
    /// A bit friction law that weakens faster than the string can carry away.
    #[error(
        "{key} = {value} rad/s: the bit friction would weaken with speed \
         at (mu_s - mu_d) W r / omega_v = {slope_nm_s:.1} N m s/rad, not less than the \
         impedance of the lowest section ({impedance_nm_s:.1} N m s/rad), which makes the \
         bit boundary ill-posed; it must be greater than {min:.4} rad/s"
    )]
    BitWeakensTooFast {
        key: Path,
        value: f64,
        slope_nm_s: f64,
        impedance_nm_s: f64,
        min: f64,
    },
    /// The coupled axial-torsional model asked for with a scheme other than upwind.
    #[error(
        "{key} = \"characteristic\": the coupled axial-torsional model needs \"upwind\" \
         (the axial wave is faster than the torsional one, so both Courant numbers cannot be 1)"
    )]
    CoupledNeedsUpwind { key: Path },
    /// A key of the axial model in a case without `[hoist]`.
    #[error("{key}: read only by the axial model; add a [hoist] table, or remove the key")]
    AxialKeyWithoutHoist { key: Path },
    /// Both a bit-rock law and an on-bottom bit friction for the one bit.
    #[error(
        "{key}: the bit drills under Detournay's law here, and bit.state = \"on-bottom\" \
         gives it a second, torsional friction law; keep one (remove [bit_rock], or set \
         bit.state = \"off-bottom\")"
    )]
    TwoBitLaws { key: Path },
    /// A lumped BHA beside the bit's own torsional law on bottom.
    #[error(
        "{key}: a BHA lumped at the bit moves with it, and bit.state = \"on-bottom\" gives \
         the bit a torsional friction law for a massless bit; drill on bottom with \
         [bit_rock], or set bit.state = \"off-bottom\""
    )]
    BhaBesideBitFriction { key: Path },
    /// A case in the JSV19 compatibility mode that the public code could not run.
    #[error(
        "{key}: hoist.compatibility = \"jsv19\" reproduces the public code of Aarsnes & \
         van de Wouw (2019), which needs {what}"
    )]
    Jsv19Needs { key: Path, what: &'static str },
    /// A list of per-section values of the wrong length.
    #[error("{key}: {given} values of {what} for {sections} sections; give one per section")]
    OnePerSection {
        key: Path,
        what: &'static str,
        given: usize,
        sections: usize,
    },
    /// A run whose state became NaN or infinite: not about one key.
    #[error(
        "the simulation became non-finite at t = {time_s} s, measured depth {depth_m} m; \
         check the controller gains, the top-drive inertia and the time step"
    )]
    NonFiniteState { time_s: f64, depth_m: f64 },
    /// A coupled run whose top of the string rose by more than the bit's depth: the
    /// string would be out of the hole.
    #[error(
        "the hoist pulled the string {risen_m:.1} m up by t = {time_s:.2} s, more than the \
         bit's depth of {bit_depth_m} m: the bit would leave the hole; pick up less \
         (hoist.block_speed_m_per_h, block_speed_schedule, or a lighter hook load) or \
         shorten simulation.duration_s"
    )]
    OutOfHole {
        time_s: f64,
        risen_m: f64,
        bit_depth_m: f64,
    },
}

/// What a survey of `count` stations (fewer than 2) lacks.
fn survey_too_short(count: usize) -> String {
    if count == 0 {
        "no survey: give `survey` (rows [MD m, inclination deg, azimuth deg], the first \
         at MD 0) or `survey_file`"
            .into()
    } else {
        format!("at least 2 stations are needed, got {count}")
    }
}

impl ModelError {
    /// The key of the case the error is about (`None` for a run that failed or is too
    /// large, which no one key causes).
    pub fn key(&self) -> Option<&Path> {
        use ModelError::*;
        match self {
            NonFinite { key, .. }
            | NonPositive { key, .. }
            | Negative { key, .. }
            | OutOfRange { key, .. }
            | IdNotBelowOd { key, .. }
            | MissingInnerDiameter { key, .. }
            | NoSections { key }
            | SeveralOpenLengths { key, .. }
            | StringLongerThanHole { key, .. }
            | LengthMismatch { key, .. }
            | SurveyTooShort { key, .. }
            | SurveyNotIncreasing { key, .. }
            | SurveyNotFromSurface { key, .. }
            | BitBelowSurvey { key, .. }
            | CourantTooLarge { key, .. }
            | CoupledNeedsUpwind { key }
            | OnePerSection { key, .. }
            | AxialKeyWithoutHoist { key }
            | TwoBitLaws { key }
            | BhaBesideBitFriction { key }
            | Jsv19Needs { key, .. }
            | TooFewCells { key, .. }
            | NotMultipleOfSample { key, .. }
            | BadSchedule { key, .. }
            | EmptyInterval { key, .. }
            | IntervalOutsideWell { key, .. }
            | IntervalsOverlap { key, .. }
            | MissingMudDensity { key }
            | MudTooDense { key, .. }
            | ProfileTimeOutsideRun { key, .. }
            | RunTooShort { key, .. }
            | OutputPeriodTooLong { key, .. }
            | ControllerTable { key, .. }
            | NoResonance { key }
            | BitKeyOffBottom { key }
            | MissingBitKey { key, .. }
            | BitWeakensTooFast { key, .. } => Some(key),
            TooLarge { .. } | NonFiniteState { .. } | OutOfHole { .. } => None,
        }
    }
}

/// `well.survey[3]` as the messages write a row: `well.survey row 3`.
fn row(key: &Path) -> String {
    match key.segments().last() {
        Some(Segment::Index(i)) => format!("{} row {i}", key.parent()),
        _ => key.to_string(),
    }
}

/// A key as a message names it: the path, or for a value in a row of a table of
/// rows (a survey station, a setpoint row), the row and the column's name.
fn shown(key: &Path, column: Option<&'static str>) -> String {
    match column {
        Some(c) => format!("{}, {c}", row(key)),
        None => key.to_string(),
    }
}

/// Where a checked value sits: a key, or a column of a row ([`At::column`]).
#[derive(Debug, Clone)]
pub(crate) struct At {
    key: Path,
    column: Option<&'static str>,
}

impl At {
    /// Column `column` of the row `row` (a path ending in the row's index).
    pub(crate) fn column(row: Path, column: &'static str) -> Self {
        Self {
            key: row,
            column: Some(column),
        }
    }
}

impl From<Path> for At {
    fn from(key: Path) -> Self {
        Self { key, column: None }
    }
}

impl From<&'static str> for At {
    fn from(key: &'static str) -> Self {
        Path::of(key).into()
    }
}

/// Check that `value` is finite.
pub(crate) fn finite(at: impl Into<At>, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        let At { key, column } = at.into();
        Err(ModelError::NonFinite { key, column, value })
    }
}

/// Check that `value` is finite and > 0.
pub(crate) fn positive(at: impl Into<At>, value: f64) -> Result<f64, ModelError> {
    let at = at.into();
    finite(at.clone(), value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        let At { key, column } = at;
        Err(ModelError::NonPositive { key, column, value })
    }
}

/// Check that `value` is finite and >= 0.
pub(crate) fn non_negative(at: impl Into<At>, value: f64) -> Result<f64, ModelError> {
    let at = at.into();
    finite(at.clone(), value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        let At { key, column } = at;
        Err(ModelError::Negative { key, column, value })
    }
}

/// Check that `value` is finite and in `[min, max]`.
pub(crate) fn in_range(
    at: impl Into<At>,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, ModelError> {
    let at = at.into();
    finite(at.clone(), value)?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        let At { key, column } = at;
        Err(ModelError::OutOfRange {
            key,
            column,
            value,
            min,
            max,
        })
    }
}
