//! # stickslip-study: many runs of a case, as a library
//!
//! What the `stickslip sweep`, `merge` and `validation` commands do, without the
//! terminal: the CLI, the Python package and anything else call the same code.
//!
//! * [`Plan`]: a case ([`CaseSource`]), overrides for every run, and the varied keys
//!   ([`Vary`]: `START:STOP:N` or a list of numbers or words). Run `i` is the `i`-th
//!   combination of the Cartesian product, the first key changing slowest;
//!   [`Plan::shard`] gives the runs of one of N interleaved [`Shard`]s;
//!   [`Plan::fingerprint`] identifies the sweep's definition ([`fingerprint`]); and
//!   [`Plan::resume`] reads an existing table to tell which runs are done.
//! * [`run`] does one run into a typed [`Row`] (the paper's [`Estimates`], the
//!   [`Observed`] metrics or the error, the wall time); [`Row::csv_line`] is its line
//!   of `sweep.csv` and [`Row::parse`] reads one back. [`Table`] is a whole table.
//! * [`run_parallel`] does many runs on a worker pool ([`thread_pool`]) and hands
//!   each row to a callback as it finishes (the CLI appends it to the table).
//! * [`validation`]: the paper's estimates against simulations over setpoint and
//!   dynamic ratio, and the page that reports it.
//! * [`range`]: the `START:STOP:N` parser used by every command.
//!
//! The crate reads the case file (and its survey) when asked to
//! ([`CaseSource::read`], [`Plan::load`]); tables and fingerprints come in and go out
//! as text, and writing them is the caller's.
//!
//! ```
//! use stickslip_study::{CaseSource, Plan, Status, Vary, run};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let case = CaseSource::text("well.toml".as_ref(), stickslip_study::EXAMPLE_CASE.into());
//! let base = vec!["simulation.duration_s=4".parse()?, "simulation.cells=20".parse()?];
//! let vary = vec![
//!     Vary::new("friction.dynamic_ratio", vec!["0.6".into(), "1.0".into()])?,
//!     Vary::parse("top_drive.setpoint_rpm=40:80:3")?,
//! ];
//! let plan = Plan::new(case, base, vary)?;
//! assert_eq!(plan.len(), 6);
//! assert_eq!(plan.values(4), ["1.0", "60"]);
//! assert_eq!(&plan.header()[..3], ["run", "friction.dynamic_ratio", "top_drive.setpoint_rpm"]);
//! let row = run(&plan, 4)?;
//! assert_eq!(row.status(), Status::Ok);
//! assert!(row.csv_line().starts_with("4,1.0,60,ok,"));
//! # Ok(())
//! # }
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod fingerprint;
mod plan;
pub mod range;
mod row;
mod run;
pub mod scan;
mod table;
pub mod validation;

pub use fingerprint::{Fingerprint, fingerprint_path};
pub use plan::{CaseSource, MAX_RUNS, Plan, PlanError, Resume, Shard, Vary};
pub use row::{COLUMNS, Cell, Estimates, Observed, Outcome, Row, Status, Value};
pub use run::{run, run_or_failed, run_parallel, thread_pool};
pub use table::{Defect, Table, complete_len};

/// A small case (a 1000 m vertical well, one pipe section, the paper's friction) for
/// examples and tests: a run of it with 20 cells and 4 s takes milliseconds.
pub const EXAMPLE_CASE: &str = r#"title = "stickslip-study example"

[well]
bit_depth_m = 1000.0
survey = [[0.0, 0.0, 0.0], [200.0, 0.0, 0.0], [1000.0, 60.0, 0.0]]

[[string]]
name = "drill pipe"
od_m = 0.127
id_m = 0.1086
shear_modulus_pa = 79.3e9
density_kg_m3 = 7850.0

[friction]
static_coefficient = 0.5
dynamic_ratio = 0.7
threshold_speed_rad_s = 1.0
viscous_damping_per_s = 0.1

[top_drive]
setpoint_rpm = 60.0

[simulation]
duration_s = 10.0
"#;
