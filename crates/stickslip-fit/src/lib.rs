//! # stickslip-fit: friction from a recorded start-up
//!
//! The paper's practical payoff (Aarsnes & Shor, section 5.2): the model's only tuning
//! variables are the static friction coefficient μ, the dynamic-to-static ratio f_rat
//! and the threshold speed ω_c, and a rotational start-up after a connection, bit off
//! bottom, pins them. This crate estimates them (and optionally the unknown locked-in
//! torque of section 5.5) by minimising the error between the recorded and the
//! simulated top-drive torque. No I/O: the record comes in as a [`stickslip::Trend`]
//! (the case crate reads record CSVs), results go out as serde structs.
//!
//! * [`Problem`]: base case + record + drive mode + the two error windows (first cycle
//!   and a half, subsequent cycles); [`Problem::evaluate`] is one simulation.
//! * [`fit`]: coarse grid, Nelder-Mead from its best points, local standard errors and the spread over the starts.
//! * [`refits()`]: the estimates' uncertainty from refits with the record's noise added again.
//! * [`error_map`]: the error over a (μ, f_rat) grid per threshold (paper Figs. 13-14).
//! * [`synthetic`]: records simulated with known friction plus noise, for tests.
//!
//! Simulations run in parallel on rayon's current thread pool.
//!
//! ```no_run
//! use stickslip_fit::{Problem, ProblemSettings, SearchSettings, default_parameters, fit};
//! # fn get() -> (stickslip::CaseSpec, stickslip::Trend) { unimplemented!() }
//! let (case, record) = get();
//! let problem = Problem::new(&case, &record, &default_parameters(false), &ProblemSettings::default())?;
//! let result = fit(&problem, &SearchSettings::default(), &|_| {})?;
//! for e in &result.estimates {
//!     println!("{} = {:.3} ± {:?}", e.parameter, e.value, e.local_standard_error);
//! }
//! # Ok::<(), stickslip_fit::FitError>(())
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod error;
pub mod map;
mod nelder_mead;
pub mod parameter;
pub mod problem;
pub mod refits;
pub mod report;
pub mod search;
pub mod synthetic;

pub use error::FitError;
pub use map::{ErrorMap, MapAxes, error_map};
pub use parameter::{Bounded, Parameter, linspace};
pub use problem::{DriveMode, Dropout, Evaluation, Problem, ProblemSettings, Windows};
pub use refits::{Refits, refits};
pub use search::{Estimate, FitResult, SearchProgress, SearchSettings, default_parameters, fit};
