//! Why a fit cannot be made. Every message names the value and what is allowed.

use crate::parameter::Parameter;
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
