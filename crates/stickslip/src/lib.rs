//! # stickslip: torsional drill-string dynamics with distributed Coulomb friction
//!
//! The model of Aarsnes & Shor, *Torsional vibrations with bit off bottom*, J. Petroleum
//! Sci. Eng. 163 (2018), in the corrected form written out in the repository's
//! `docs/model.md`. Position x is measured depth, 0 at the top drive, L
//! at the bit; ω(t, x) is angular speed, τ(t, x) torque. Per section (J, G, ρ):
//!
//! ```text
//! ∂τ/∂t + J G ∂ω/∂x = 0                                   (paper eq. 1)
//! J ρ ∂ω/∂t + ∂τ/∂x = −k_t ρ J ω − F(ω, x)                 (paper eqs. 2-3)
//! F ∈ [−F_c, F_c] if |ω| < ω_c,  F = sign(ω) f_rat F_c otherwise   (eq. 4)
//! F_c = μ sin(inc) ρ g A r_o                               (eq. 6, gravity)
//! F_c = μ r_o |σ_e dt/dx + W_b (e_z − cos(inc) t)|          (soft-string, docs/model.md §3)
//! I_TD dω_TD/dt = τ_m − τ(0),  τ_m = k_p e + k_i ∫e dt     (eqs. 7-10)
//! ```
//!
//! solved in Riemann invariants α = ω + τ/ζ, β = ω − τ/ζ with the paper's first-order
//! upwind scheme ([`kernel`]).
//!
//! The crate does no file or terminal I/O. Its parts:
//! * [`spec`]: the case as written (serde structs), validated once by [`Case::new`]
//!   into [`Model`], [`Numerics`], [`RunSettings`];
//! * [`string`], [`well`], [`friction`], [`top_drive`], [`model`]: the physics;
//! * [`grid`], [`kernel`], [`solver`]: the numerics; [`Simulator::step`] is the primitive;
//! * [`observe`]: the one time loop, [`Simulator::run`], and the [`Observer`]s it shows
//!   each controller sample to (progress, energy ledger, early stop);
//! * [`output`]: the trend and profile observers, and [`simulate`];
//! * [`view`]: a run as the Python package and the web page show it ([`view::RunView`]);
//! * [`resolved`]: what a case resolves to before any step (sections, grid, gains);
//! * [`units`]: the unit conversions at the edges (rpm, kN m, ft lbf);
//! * [`analysis`], [`frequency`], [`metrics`]: the paper's predictions of the limit
//!   cycle (break-off torque, amplitude, period, regime), the linear frequency response
//!   of the string (paper Fig. 8), and the metrics observed in a trend.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analysis;
pub mod bit_rock;
pub mod coupled;
pub mod error;
pub mod frequency;
pub mod friction;
pub mod grid;
pub mod jsv19;
pub mod kernel;
pub mod key;
pub mod metrics;
pub mod model;
pub mod observe;
pub mod output;
pub mod resolved;
pub mod resources;
pub mod samples;
pub mod solver;
pub mod spec;
pub mod string;
pub mod top_drive;
pub mod units;
pub mod view;
pub mod well;

pub use analysis::{Analysis, Regime};
pub use coupled::{Axial, CoupledSimulator, TopBoundary};
pub use error::ModelError;
pub use frequency::Response;
pub use grid::Grid;
pub use metrics::{Metrics, MetricsSettings};
pub use model::{Bit, Case, Model, Numerics, RunSettings, Scheme};
pub use observe::{End, Flow, Observer};
pub use output::{Profile, RunOutput, RunStats, Trend, run, simulate};
pub use solver::{Energy, EnergyLedger, Simulator, State};
pub use spec::CaseSpec;
pub use units::RPM;
