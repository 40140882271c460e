//! Why a fit cannot be made. Every message names the value and what is allowed.

use crate::parameter::Parameter;
use crate::problem::{MIN_DURATION_S, REST_SPAN_S};
use stickslip::ModelError;
use thiserror::Error;

/// A fit that cannot be set up or run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitError {
    /// The case with the fitted parameters set is not a valid case.
    #[error("the case with the trial parameters is not valid: {0}")]
    Model(#[from] ModelError),
    /// A record with too few rows to fit to.
    #[error("the record has {rows} rows; at least {min} are needed to fit to")]
    RecordTooShort {
        /// Rows in the record.
        rows: usize,
        /// Rows needed.
        min: usize,
    },
    /// A record whose top drive is not at rest at its start (the model starts from
    /// rest).
    #[error(
        "the record starts at {start_s} s with the top drive turning at {speed_rpm:.1} rpm \
         (mean over its first {REST_SPAN_S} s), above the {limit_rpm:.1} rpm taken as rest; \
         the model starts from rest, so the record must start before the top drive turns: \
         start the window earlier (--window FROM:TO)"
    )]
    NotFromRest {
        /// Record time of the first row \[s\].
        start_s: f64,
        /// Mean top-drive speed at the start \[rpm\].
        speed_rpm: f64,
        /// Largest speed taken as rest \[rpm\].
        limit_rpm: f64,
    },
    /// A record too short to hold the break-off and about one cycle after it.
    #[error(
        "the record from {start_s} s to {end_s} s {what}; a fit needs the build-up, the \
         break-off peak, the drop after it and about a cycle more (at least \
         {MIN_DURATION_S} s): give a longer window (--window FROM:TO)"
    )]
    TooShortToFit {
        /// Record time of the first row \[s\].
        start_s: f64,
        /// Record time of the last row \[s\].
        end_s: f64,
        /// What is missing.
        what: String,
    },
    /// A record column of another length than `time_s`.
    #[error("record column {column} has {len} rows, time_s has {expected}")]
    ColumnLength {
        /// Column name.
        column: &'static str,
        /// Its length.
        len: usize,
        /// Length of `time_s`.
        expected: usize,
    },
    /// Record times that do not increase, or a value that is not finite.
    #[error("record row {row}: {what}")]
    BadRecord {
        /// Row, 0-based.
        row: usize,
        /// What is wrong.
        what: String,
    },
    /// Bounds of a parameter that are empty or outside what the model allows.
    #[error("{parameter} bounds [{lower}, {upper}]: {reason}")]
    BadBounds {
        /// The parameter.
        parameter: Parameter,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// The same parameter asked for twice, or none at all.
    #[error("parameters to fit: {0}")]
    BadParameters(String),
    /// A setting outside its range.
    #[error("fit setting {name} = {value}: {allowed}")]
    BadSetting {
        /// Setting name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The optimiser failed.
    #[error("the optimiser failed: {0}")]
    Optimiser(String),
}
