//! The validated case: an immutable description of well, string, friction, top
//! drive, bit and initial state ([`Model`]), with the numerics ([`Numerics`]) and the
//! run settings ([`RunSettings`]) kept apart from the physics.

use crate::error::{ModelError, in_range, positive};
use crate::friction::{Friction, FrictionProfile, NormalForce};
use crate::spec::{CaseSpec, SchemeSpec};
use crate::string::DrillString;
use crate::top_drive::TopDrive;
use crate::well::Well;

/// The bit boundary: the torque the rock (or nothing) applies at x = L.
///
/// The boundary is a function of the state, so a bit-rock law can be added as a
/// variant: the outgoing invariant is β(L) = α(L) − 2 τ_b / ζ (docs/model.md §2), with
/// τ_b > 0 the torque the string delivers to the rock, which resists positive
/// rotation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Bit {
    /// Off bottom: τ(L) = 0.
    #[default]
    OffBottom,
    /// A constant bit torque τ_b [N m], whatever the bit speed: τ(L) = τ_b. Not a
    /// bit-rock law (it turns a bit at rest backwards); it checks the boundary hook
    /// that one would use. Case files have no key for it.
    ConstantTorque(f64),
}

impl Bit {
    /// Bit torque τ_b [N m] at bit speed `omega_bit` [rad/s] and time `t_s`.
    pub fn torque_nm(&self, _omega_bit: f64, _t_s: f64) -> f64 {
        match self {
            Bit::OffBottom => 0.0,
            Bit::ConstantTorque(t) => *t,
        }
    }
}

/// The physics of one case, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Well path and bit depth.
    pub well: Well,
    /// String sections.
    pub string: DrillString,
    /// Coulomb and viscous friction.
    pub friction: Friction,
    /// Top drive and controller.
    pub top_drive: TopDrive,
    /// Bit boundary.
    pub bit: Bit,
    /// Locked-in torque at t = 0 as a fraction of the break-off profile, in [−1, 1].
    pub locked_torque_fraction: f64,
}

impl Model {
    /// The exact static friction profile F_c(x) of this model.
    pub fn friction_profile(&self) -> FrictionProfile<'_> {
        FrictionProfile::new(&self.string, &self.well, &self.friction)
    }
}

/// Which transport scheme, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scheme {
    /// First-order upwind at Courant number ≤ `courant` (the paper's, MODEL.md §5).
    Upwind {
        /// Largest Courant number c dt / dx over the sections, in (0, 1].
        courant: f64,
    },
    /// Courant number exactly 1 in every section (see [`crate::grid`]).
    Characteristic,
}

/// Numerical settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Numerics {
    /// Cells along the whole string (requested; `characteristic` may differ by a few).
    pub cells: usize,
    /// Transport scheme.
    pub scheme: Scheme,
}

/// What to run and what to record.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// Simulated time \[s\].
    pub duration_s: f64,
    /// Trend sample period \[s\], a whole multiple of the controller period.
    pub output_period_s: f64,
    /// Times \[s\] at which depth profiles are saved (rounded to the nearest
    /// controller sample).
    pub profile_times_s: Vec<f64>,
}

/// A whole validated case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Title from the case file.
    pub title: String,
    /// The physics.
    pub model: Model,
    /// The numerics.
    pub numerics: Numerics,
    /// The run.
    pub run: RunSettings,
}

impl Case {
    /// Validate a case specification once, into types that cannot hold nonsense.
    /// `spec.well.survey` must be filled (a `survey_file` is read by the loader).
    pub fn new(spec: &CaseSpec) -> Result<Self, ModelError> {
        let mut well = Well::new(&spec.well.survey, spec.well.bit_depth_m)?;
        if let Some(rho) = spec.well.mud_density_kg_m3 {
            well = well.with_mud_density(rho)?;
        }
        let string = DrillString::new(&spec.string, well.bit_depth_m())?;
        let friction = Friction::new(&spec.friction, &well)?;
        if friction.normal_force == NormalForce::SoftString && spec.well.mud_density_kg_m3.is_none()
        {
            return Err(ModelError::MissingMudDensity);
        }
        let mud = well.mud_density_kg_m3();
        if let Some((i, s)) = string
            .sections()
            .iter()
            .enumerate()
            .find(|(_, s)| mud >= s.density_kg_m3)
        {
            return Err(ModelError::MudTooDense {
                key: format!("string[{i}]"),
                mud_density_kg_m3: mud,
                density_kg_m3: s.density_kg_m3,
            });
        }
        let top_drive = TopDrive::new(&spec.top_drive)?;
        let locked_torque_fraction = in_range(
            "initial.locked_torque_fraction",
            spec.initial.locked_torque_fraction,
            -1.0,
            1.0,
        )?;
        let sim = &spec.simulation;
        let scheme = match sim.scheme {
            SchemeSpec::Upwind => {
                let c = crate::error::finite("simulation.courant", sim.courant)?;
                if !(c > 0.0 && c <= 1.0) {
                    return Err(ModelError::CourantTooLarge { courant: c });
                }
                Scheme::Upwind { courant: c }
            }
            SchemeSpec::Characteristic => Scheme::Characteristic,
        };
        let min_cells = string.sections().len();
        if sim.cells < min_cells {
            return Err(ModelError::TooFewCells {
                cells: sim.cells,
                min: min_cells,
            });
        }
        let duration_s = positive("simulation.duration_s", sim.duration_s)?;
        let output_period_s = positive("simulation.output_period_s", sim.output_period_s)?;
        let ts = top_drive.controller_period_s;
        if duration_s < ts * (1.0 - 1e-9) {
            return Err(ModelError::RunTooShort {
                value: duration_s,
                period_s: ts,
            });
        }
        if output_period_s > duration_s * (1.0 + 1e-9) {
            return Err(ModelError::OutputPeriodTooLong {
                value: output_period_s,
                duration_s,
            });
        }
        let ratio = output_period_s / ts;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(ModelError::NotMultipleOfSample {
                key: "simulation.output_period_s".into(),
                value: output_period_s,
                period_s: ts,
            });
        }
        let mut profile_times_s = Vec::with_capacity(sim.profile_times_s.len());
        for (i, &t) in sim.profile_times_s.iter().enumerate() {
            let t = crate::error::finite(format!("simulation.profile_times_s[{i}]"), t)?;
            if !(0.0..=duration_s).contains(&t) {
                return Err(ModelError::ProfileTimeOutsideRun {
                    index: i,
                    time_s: t,
                    duration_s,
                });
            }
            profile_times_s.push(t);
        }
        Ok(Self {
            title: spec.title.clone(),
            model: Model {
                well,
                string,
                friction,
                top_drive,
                bit: Bit::OffBottom,
                locked_torque_fraction,
            },
            numerics: Numerics {
                cells: sim.cells,
                scheme,
            },
            run: RunSettings {
                duration_s,
                output_period_s,
                profile_times_s,
            },
        })
    }
}
