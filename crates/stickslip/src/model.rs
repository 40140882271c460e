//! The validated case: an immutable description of well, string, friction, top
//! drive, bit and initial state ([`Model`]), with the numerics ([`Numerics`]) and the
//! run settings ([`RunSettings`]) kept apart from the physics.

use crate::bit_rock::{BitRock, BitRockParameters, ContactArm};
use crate::coupled::{Axial, Bha, Compatibility, STEEL_YOUNGS_MODULUS_PA, TopBoundary};
use crate::error::{ModelError, finite, in_range, non_negative, positive};
use crate::friction::{Friction, FrictionProfile, NormalForce};
use crate::key::Path;
use crate::spec::{
    BitSpec, BitStateSpec, CaseSpec, CompatibilitySpec, HoistSpec, SchemeSpec, SectionSpec,
};
use crate::string::DrillString;
use crate::top_drive::{Setpoint, TopDrive, Tracking, Tuning};
use crate::well::Well;

/// Velocity-weakening bit-rock friction (after Brett 1992): the bit torque of a bit
/// turning at ω is sign(ω) μ_b(|ω|) W r with
///
/// ```text
/// μ_b(ω) = μ_d + (μ_s − μ_d) exp(−ω/ω_v)
/// ```
///
/// and a bit at rest holds any torque up to μ_s W r (a set-valued law, like the
/// along-string Coulomb inclusion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BitFriction {
    /// Weight on bit W \[N\].
    pub weight_on_bit_n: f64,
    /// Bit radius r \[m\].
    pub radius_m: f64,
    /// Static coefficient μ_s.
    pub static_coefficient: f64,
    /// Dynamic coefficient μ_d ≤ μ_s.
    pub dynamic_coefficient: f64,
    /// Decay speed ω_v [rad/s].
    pub decay_speed_rad_s: f64,
}

impl BitFriction {
    /// μ_b(|ω|).
    pub fn coefficient(&self, omega_rad_s: f64) -> f64 {
        let (s, d) = (self.static_coefficient, self.dynamic_coefficient);
        d + (s - d) * (-omega_rad_s.abs() / self.decay_speed_rad_s).exp()
    }
    /// The largest torque a bit at rest holds, μ_s W r [N m].
    pub fn static_torque_nm(&self) -> f64 {
        self.static_coefficient * self.weight_on_bit_n * self.radius_m
    }
    /// The torque of a sliding bit, sign(ω) μ_b(|ω|) W r [N m].
    pub fn sliding_torque_nm(&self, omega_rad_s: f64) -> f64 {
        (self.coefficient(omega_rad_s) * self.weight_on_bit_n * self.radius_m).copysign(omega_rad_s)
    }
    /// The steepest weakening of the sliding torque, (μ_s − μ_d) W r / ω_v [N m s/rad].
    pub fn weakening_slope_nm_s(&self) -> f64 {
        (self.static_coefficient - self.dynamic_coefficient) * self.weight_on_bit_n * self.radius_m
            / self.decay_speed_rad_s
    }
}

/// The bit boundary: the torque the rock (or nothing) applies at x = L.
///
/// The bit is a massless end: with α(L) arriving from above, speed and torque there
/// satisfy ω_b = α − τ_b/ζ, and the invariant sent back up is β(L) = α − 2 τ_b/ζ
/// (docs/model.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Bit {
    /// Off bottom: τ(L) = 0.
    #[default]
    OffBottom,
    /// A constant bit torque τ_b [N m], whatever the bit speed: τ(L) = τ_b. Not a
    /// bit-rock law (it turns a bit at rest backwards); it checks the boundary hook
    /// that one would use. Case files have no key for it.
    ConstantTorque(f64),
    /// On bottom, with a bit-rock friction law.
    OnBottom(BitFriction),
}

impl Bit {
    /// Solve the bit boundary for the invariant `alpha` arriving from above, in a
    /// section of impedance `impedance`: returns (β entering from below, bit torque
    /// τ_b [N m], bit speed ω_b [rad/s]).
    ///
    /// On bottom the law is an inclusion: if the torque that holds the bit at rest,
    /// ζ α, is within ±μ_s W r, the bit sticks (ω_b = 0, τ_b = ζ α); otherwise it
    /// slides at the one ω_b > 0 (in the direction of α) with
    /// ω_b + μ_b(ω_b) W r / ζ = |α|. That root is unique when the weakening slope
    /// (μ_s − μ_d) W r / ω_v is below ζ (checked by [`Case::new`]); the left side is
    /// then increasing and convex, and Newton's method from ω = |α| − μ_d W r / ζ
    /// (right of the root) converges from above.
    #[inline]
    pub fn boundary(&self, alpha: f64, impedance: f64) -> (f64, f64, f64) {
        match self {
            Bit::OffBottom => (alpha, 0.0, alpha),
            Bit::ConstantTorque(t) => (
                crate::kernel::bit_inflow(alpha, *t, impedance),
                *t,
                alpha - t / impedance,
            ),
            Bit::OnBottom(f) => {
                let hold = impedance * alpha;
                if hold.abs() <= f.static_torque_nm() {
                    return (-alpha, hold, 0.0);
                }
                let a = alpha.abs();
                let k = f.weight_on_bit_n * f.radius_m / impedance;
                let delta = f.static_coefficient - f.dynamic_coefficient;
                let v = f.decay_speed_rad_s;
                let mut w = a - k * f.dynamic_coefficient;
                for _ in 0..60 {
                    let e = (-w / v).exp();
                    let g = w + k * (f.dynamic_coefficient + delta * e) - a;
                    let dg = 1.0 - k * delta / v * e;
                    let step = g / dg;
                    w -= step;
                    if step.abs() <= 1e-13 * (1.0 + w.abs()) {
                        break;
                    }
                }
                let w = w.max(0.0).copysign(alpha);
                let tau = f.sliding_torque_nm(w);
                (crate::kernel::bit_inflow(alpha, tau, impedance), tau, w)
            }
        }
    }

    /// The friction law, if on bottom.
    pub fn friction(&self) -> Option<&BitFriction> {
        match self {
            Bit::OffBottom | Bit::ConstantTorque(_) => None,
            Bit::OnBottom(f) => Some(f),
        }
    }

    /// Validate the `[bit]` table; `impedance` is ζ of the lowest section.
    pub fn new(spec: &BitSpec, impedance: f64) -> Result<Self, ModelError> {
        let given = [
            ("bit.weight_on_bit_n", spec.weight_on_bit_n),
            ("bit.radius_m", spec.radius_m),
            ("bit.static_coefficient", spec.static_coefficient),
            ("bit.dynamic_coefficient", spec.dynamic_coefficient),
            ("bit.decay_speed_rad_s", spec.decay_speed_rad_s),
        ];
        match spec.state {
            BitStateSpec::OffBottom => {
                if let Some((key, _)) = given.iter().find(|(_, v)| v.is_some()) {
                    return Err(ModelError::BitKeyOffBottom { key: Path::of(key) });
                }
                Ok(Bit::OffBottom)
            }
            BitStateSpec::OnBottom => {
                let need = |i: usize, what: &'static str| {
                    let (key, v) = given[i];
                    v.ok_or(ModelError::MissingBitKey {
                        key: Path::of(key),
                        what,
                    })
                };
                let w = non_negative(given[0].0, need(0, "weight on bit, N")?)?;
                let r = positive(given[1].0, need(1, "bit radius, m")?)?;
                let mu_s = non_negative(given[2].0, need(2, "static bit friction coefficient")?)?;
                let mu_d = in_range(
                    given[3].0,
                    need(
                        3,
                        "dynamic bit friction coefficient, at most the static one",
                    )?,
                    0.0,
                    mu_s,
                )?;
                let v = positive(
                    given[4].0,
                    need(4, "decay speed of the bit friction, rad/s")?,
                )?;
                let f = BitFriction {
                    weight_on_bit_n: w,
                    radius_m: r,
                    static_coefficient: mu_s,
                    dynamic_coefficient: mu_d,
                    decay_speed_rad_s: v,
                };
                f.check_weakening(impedance)?;
                Ok(Bit::OnBottom(f))
            }
        }
    }

    /// Check a bit built in code against the lowest section's impedance: a constant
    /// torque must be finite, a bit-rock law must hold the checks of [`Bit::new`]
    /// (errors name the `bit` keys).
    fn validated(self, impedance: f64) -> Result<Self, ModelError> {
        match self {
            Bit::OffBottom => {}
            Bit::ConstantTorque(t) => {
                crate::error::finite("bit", t)?;
            }
            Bit::OnBottom(f) => {
                non_negative("bit.weight_on_bit_n", f.weight_on_bit_n)?;
                positive("bit.radius_m", f.radius_m)?;
                non_negative("bit.static_coefficient", f.static_coefficient)?;
                in_range(
                    "bit.dynamic_coefficient",
                    f.dynamic_coefficient,
                    0.0,
                    f.static_coefficient,
                )?;
                positive("bit.decay_speed_rad_s", f.decay_speed_rad_s)?;
                f.check_weakening(impedance)?;
            }
        }
        Ok(self)
    }
}

impl BitFriction {
    /// The sliding bit's root is unique only if the weakening slope is below the
    /// impedance ζ of the lowest section ([`Bit::boundary`]).
    fn check_weakening(&self, impedance: f64) -> Result<(), ModelError> {
        let slope = self.weakening_slope_nm_s();
        if slope >= impedance {
            let v = self.decay_speed_rad_s;
            return Err(ModelError::BitWeakensTooFast {
                key: Path::of("bit.decay_speed_rad_s"),
                value: v,
                slope_nm_s: slope,
                impedance_nm_s: impedance,
                min: v * slope / impedance,
            });
        }
        Ok(())
    }
}

/// The physics of one case, validated: built by [`Case::new`] and changed only
/// through the checked `with_*` methods, so it never holds a value the case file
/// would refuse.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub(crate) well: Well,
    pub(crate) string: DrillString,
    pub(crate) friction: Friction,
    pub(crate) top_drive: TopDrive,
    pub(crate) bit: Bit,
    pub(crate) locked_torque_fraction: f64,
    pub(crate) axial: Option<Axial>,
}

impl Model {
    /// Well path and bit depth.
    pub fn well(&self) -> &Well {
        &self.well
    }
    /// String sections, top to bit.
    pub fn string(&self) -> &DrillString {
        &self.string
    }
    /// Coulomb and viscous friction.
    pub fn friction(&self) -> &Friction {
        &self.friction
    }
    /// Top drive and controller.
    pub fn top_drive(&self) -> &TopDrive {
        &self.top_drive
    }
    /// Bit boundary.
    pub fn bit(&self) -> &Bit {
        &self.bit
    }
    /// Locked-in torque at t = 0 as a fraction of the break-off profile, in [−1, 1].
    pub fn locked_torque_fraction(&self) -> f64 {
        self.locked_torque_fraction
    }

    /// The axial model of a case with `[hoist]` (the coupled axial-torsional run,
    /// [`crate::coupled`]); `None` for torsion alone.
    pub fn axial(&self) -> Option<&Axial> {
        self.axial.as_ref()
    }

    /// This model with the axial model on (`Some`, an [`Axial`] of this model, which
    /// [`Axial::new`] validated) or off (`None`).
    pub fn with_axial(&self, axial: Option<Axial>) -> Result<Self, ModelError> {
        if let Some(a) = &axial
            && a.youngs_modulus_pa().len() != self.string.sections().len()
        {
            return Err(ModelError::OnePerSection {
                key: Path::of("string"),
                what: "Young's modulus",
                given: a.youngs_modulus_pa().len(),
                sections: self.string.sections().len(),
            });
        }
        Ok(Self {
            axial,
            ..self.clone()
        })
    }

    /// The exact static friction profile F_c(x) of this model.
    pub fn friction_profile(&self) -> FrictionProfile<'_> {
        let profile = FrictionProfile::new(&self.string, &self.well, &self.friction);
        match self.axial.as_ref().and_then(Axial::bha) {
            Some(bha) => profile.with_lumped_mass(bha.mass_kg()),
            None => profile,
        }
    }

    /// This model with the top-drive speed prescribed by `speed`
    /// ([`TopDrive::with_prescribed_speed`], which validates it).
    pub fn with_prescribed_speed(&self, speed: Setpoint) -> Result<Self, ModelError> {
        Ok(Self {
            top_drive: self.top_drive.with_prescribed_speed(speed)?,
            ..self.clone()
        })
    }

    /// This model with its top drive following a recorded motion
    /// ([`TopDrive::with_tracked_speed`], which validates it).
    pub fn with_tracked_speed(&self, tracking: Tracking) -> Result<Self, ModelError> {
        Ok(Self {
            top_drive: self.top_drive.with_tracked_speed(tracking)?,
            ..self.clone()
        })
    }

    /// This model with another bit boundary, validated as [`Bit::new`] validates the
    /// `[bit]` table (a [`Bit::ConstantTorque`] must be finite).
    pub fn with_bit(&self, bit: Bit) -> Result<Self, ModelError> {
        let sections = self.string.sections();
        let impedance = sections[sections.len() - 1].impedance();
        Ok(Self {
            bit: bit.validated(impedance)?,
            ..self.clone()
        })
    }
}

/// Which transport scheme, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scheme {
    /// First-order upwind at Courant number ≤ `courant` (the paper's, docs/model.md §5).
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

/// What to run and what to record, validated against the controller period by
/// [`RunSettings::new`] (which [`Case::new`] calls) and changed only through the
/// checked `with_*` methods.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    pub(crate) duration_s: f64,
    pub(crate) output_period_s: f64,
    pub(crate) profile_times_s: Vec<f64>,
}

/// Depth-profile snapshots taken when a case gives no `simulation.profile_times_s`:
/// six, evenly spaced to the end of the run.
pub const DEFAULT_SNAPSHOTS: usize = 6;

impl RunSettings {
    /// Validate the run of a case with controller period `controller_period_s`: a
    /// positive duration of at least one controller sample, an output period that is
    /// a whole multiple of the controller period and no longer than the run, profile
    /// times within the run (errors name the `simulation` keys).
    pub fn new(
        duration_s: f64,
        output_period_s: f64,
        profile_times_s: &[f64],
        controller_period_s: f64,
    ) -> Result<Self, ModelError> {
        let duration_s = positive("simulation.duration_s", duration_s)?;
        let output_period_s = positive("simulation.output_period_s", output_period_s)?;
        let ts = controller_period_s;
        if duration_s < ts * (1.0 - 1e-9) {
            return Err(ModelError::RunTooShort {
                key: Path::of("simulation.duration_s"),
                value: duration_s,
                period_s: ts,
            });
        }
        if output_period_s > duration_s * (1.0 + 1e-9) {
            return Err(ModelError::OutputPeriodTooLong {
                key: Path::of("simulation.output_period_s"),
                value: output_period_s,
                duration_s,
            });
        }
        let ratio = output_period_s / ts;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(ModelError::NotMultipleOfSample {
                key: Path::of("simulation.output_period_s"),
                value: output_period_s,
                period_s: ts,
            });
        }
        let mut times = Vec::with_capacity(profile_times_s.len());
        for (i, &t) in profile_times_s.iter().enumerate() {
            let key = Path::of("simulation.profile_times_s").index(i);
            let t = crate::error::finite(key.clone(), t)?;
            if !(0.0..=duration_s).contains(&t) {
                return Err(ModelError::ProfileTimeOutsideRun {
                    key,
                    time_s: t,
                    duration_s,
                });
            }
            times.push(t);
        }
        Ok(Self {
            duration_s,
            output_period_s,
            profile_times_s: times,
        })
    }

    /// Simulated time \[s\].
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }
    /// Trend sample period \[s\], a whole multiple of the controller period.
    pub fn output_period_s(&self) -> f64 {
        self.output_period_s
    }
    /// Times \[s\] at which depth profiles are saved (rounded to the nearest
    /// controller sample).
    pub fn profile_times_s(&self) -> &[f64] {
        &self.profile_times_s
    }

    /// These settings with the trend sampled every `output_period_s`, validated as
    /// [`RunSettings::new`] validates them (the fit records every controller sample).
    pub fn with_output_period_s(
        &self,
        output_period_s: f64,
        controller_period_s: f64,
    ) -> Result<Self, ModelError> {
        Self::new(
            self.duration_s,
            output_period_s,
            &self.profile_times_s,
            controller_period_s,
        )
    }

    /// These settings with the [`DEFAULT_SNAPSHOTS`] snapshot times when none are
    /// given.
    pub fn with_default_snapshots(&self) -> Self {
        let mut s = self.clone();
        if s.profile_times_s.is_empty() {
            s.profile_times_s = (1..=DEFAULT_SNAPSHOTS)
                .map(|k| s.duration_s * k as f64 / DEFAULT_SNAPSHOTS as f64)
                .collect();
        }
        s
    }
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
        if friction.normal_force() == NormalForce::SoftString
            && spec.well.mud_density_kg_m3.is_none()
        {
            return Err(ModelError::MissingMudDensity {
                key: Path::of("well.mud_density_kg_m3"),
            });
        }
        let mud = well.mud_density_kg_m3();
        if let Some((i, s)) = string
            .sections()
            .iter()
            .enumerate()
            .find(|(_, s)| mud >= s.density_kg_m3)
        {
            return Err(ModelError::MudTooDense {
                key: Path::of("well.mud_density_kg_m3"),
                section: Path::of("string").index(i),
                mud_density_kg_m3: mud,
                density_kg_m3: s.density_kg_m3,
            });
        }
        let sections = string.sections();
        let tuning = Tuning {
            impedance_nm_s_per_rad: sections[0].impedance(),
            first_resonance_hz: crate::frequency::Response::of_string(
                &string,
                friction.viscous_damping_per_s(),
            )
            .first_resonance_hz(),
        };
        let top_drive = TopDrive::new(&spec.top_drive, tuning)?;
        let bit = Bit::new(&spec.bit, sections[sections.len() - 1].impedance())?;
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
                    return Err(ModelError::CourantTooLarge {
                        key: Path::of("simulation.courant"),
                        courant: c,
                    });
                }
                Scheme::Upwind { courant: c }
            }
            SchemeSpec::Characteristic => Scheme::Characteristic,
        };
        let min_cells = string.sections().len();
        if sim.cells < min_cells {
            return Err(ModelError::TooFewCells {
                key: Path::of("simulation.cells"),
                cells: sim.cells,
                min: min_cells,
            });
        }
        let run = RunSettings::new(
            sim.duration_s,
            sim.output_period_s,
            &sim.profile_times_s,
            top_drive.controller_period_s,
        )?;
        let mut model = Model {
            well,
            string,
            friction,
            top_drive,
            bit,
            locked_torque_fraction,
            axial: None,
        };
        for (given, key) in [
            (spec.bit_rock.is_some(), "bit_rock"),
            (spec.bha.is_some(), "bha"),
        ] {
            if given && spec.hoist.is_none() {
                return Err(ModelError::AxialKeyWithoutHoist { key: Path::of(key) });
            }
        }
        match &spec.hoist {
            None => {
                if let Some(i) = spec
                    .string
                    .iter()
                    .position(|s| s.youngs_modulus_pa.is_some())
                {
                    return Err(ModelError::AxialKeyWithoutHoist {
                        key: Path::of("string").index(i).key("youngs_modulus_pa"),
                    });
                }
            }
            Some(hoist) => {
                if scheme == Scheme::Characteristic {
                    return Err(ModelError::CoupledNeedsUpwind {
                        key: Path::of("simulation.scheme"),
                    });
                }
                let mut axial = axial_of(&model, hoist, &spec.string)?;
                let jsv19 = hoist.compatibility == Some(CompatibilitySpec::Jsv19);
                if jsv19 {
                    // The code's velocity equations damp at twice its rates k_a,
                    // k_t, and its top turns at the prescribed speed.
                    axial = axial
                        .with_damping_per_s(2.0 * axial.damping_per_s())?
                        .with_compatibility(Compatibility::Jsv19);
                    model.friction = model
                        .friction
                        .with_viscous_damping_per_s(2.0 * model.friction.viscous_damping_per_s());
                    model.top_drive = model
                        .top_drive
                        .with_prescribed_speed(model.top_drive.setpoint().clone())?;
                }
                if let Some(b) = &spec.bha {
                    if model.bit.friction().is_some() {
                        return Err(ModelError::BhaBesideBitFriction {
                            key: Path::of("bha"),
                        });
                    }
                    axial = axial.with_bha(Bha::new(b.mass_kg, b.inertia_kg_m2)?);
                }
                model.axial = Some(match &spec.bit_rock {
                    None => axial,
                    Some(b) => {
                        if model.bit.friction().is_some() {
                            return Err(ModelError::TwoBitLaws {
                                key: Path::of("bit_rock"),
                            });
                        }
                        axial.with_bit_rock(bit_rock_of(b)?)
                    }
                });
                if jsv19 {
                    let axial = model.axial.as_ref().expect("set above");
                    crate::jsv19::requirements(&model, axial)?;
                }
            }
        }
        Ok(Self {
            title: spec.title.clone(),
            model,
            numerics: Numerics {
                cells: sim.cells,
                scheme,
            },
            run,
        })
    }
}

/// Metres per hour in metres per second.
const M_PER_H: f64 = 1.0 / 3600.0;

/// Validate `[hoist]` and the sections' Young's moduli into the [`Axial`] of `model`
/// (errors name the keys of the case file, values in its units): exactly one of the
/// block speed and the hook load keys.
fn axial_of(
    model: &Model,
    hoist: &HoistSpec,
    sections: &[SectionSpec],
) -> Result<Axial, ModelError> {
    let given: Vec<&str> = [
        ("block_speed_m_per_h", hoist.block_speed_m_per_h.is_some()),
        ("block_speed_schedule", hoist.block_speed_schedule.is_some()),
        ("hook_load_n", hoist.hook_load_n.is_some()),
        ("hook_load_schedule", hoist.hook_load_schedule.is_some()),
    ]
    .into_iter()
    .filter_map(|(key, some)| some.then_some(key))
    .collect();
    if given.len() != 1 {
        let reason = if given.is_empty() {
            "no top boundary: give the block speed (block_speed_m_per_h, 0 to hold the \
             block, or block_speed_schedule) or the hook load the block holds \
             (hook_load_n or hook_load_schedule)"
                .to_string()
        } else {
            format!(
                "give one of block_speed_m_per_h, block_speed_schedule, hook_load_n and \
                 hook_load_schedule, not both: {} are given",
                given.join(" and ")
            )
        };
        return Err(ModelError::BadSchedule {
            key: Path::of("hoist"),
            reason,
        });
    }
    let top = if let Some(v) = hoist.block_speed_m_per_h {
        TopBoundary::BlockSpeed(Setpoint::Constant(
            finite("hoist.block_speed_m_per_h", v)? * M_PER_H,
        ))
    } else if let Some(rows) = &hoist.block_speed_schedule {
        // Checked in the file's units (m/h), so that a message shows the value
        // written; the same check as every schedule.
        let checked = Setpoint::schedule(
            &Path::of("hoist.block_speed_schedule"),
            rows.iter().map(|r| (r[0], r[1])),
            ["time", "m/h"],
            "m/h",
            non_negative,
        )?;
        TopBoundary::BlockSpeed(match checked {
            Setpoint::Schedule(rows) => {
                Setpoint::Schedule(rows.into_iter().map(|(t, v)| (t, v * M_PER_H)).collect())
            }
            constant => constant,
        })
    } else if let Some(f) = hoist.hook_load_n {
        // In newtons, the file's unit: `Axial::new` checks it.
        TopBoundary::HookLoad(Setpoint::Constant(f))
    } else {
        let rows = hoist.hook_load_schedule.as_ref().expect("one key given");
        TopBoundary::HookLoad(Setpoint::Schedule(
            rows.iter().map(|r| (r[0], r[1])).collect(),
        ))
    };
    let youngs = sections
        .iter()
        .map(|s| s.youngs_modulus_pa.unwrap_or(STEEL_YOUNGS_MODULUS_PA))
        .collect();
    Axial::new(model, youngs, hoist.axial_damping_per_s, top)
}

/// The bit-rock law of `[bit_rock]`, its defaults those of [`BitRockParameters`].
fn bit_rock_of(spec: &crate::spec::BitRockSpec) -> Result<BitRock, ModelError> {
    let d = BitRockParameters::default();
    BitRock::new(BitRockParameters {
        radius_m: spec.radius_m.unwrap_or(d.radius_m),
        intrinsic_specific_energy_pa: spec
            .intrinsic_specific_energy_pa
            .unwrap_or(d.intrinsic_specific_energy_pa),
        cutting_force_ratio: spec.cutting_force_ratio.unwrap_or(d.cutting_force_ratio),
        contact_stress_pa: spec.contact_stress_pa.unwrap_or(d.contact_stress_pa),
        wear_flat_length_m: spec.wear_flat_length_m.unwrap_or(d.wear_flat_length_m),
        geometry_factor: spec.geometry_factor.unwrap_or(d.geometry_factor),
        friction_coefficient: spec.friction_coefficient.unwrap_or(d.friction_coefficient),
        blades: spec.blades.unwrap_or(d.blades),
        arm: match spec.contact_arm {
            None => d.arm,
            Some(crate::spec::ContactArmSpec::Detournay) => ContactArm::Detournay,
            Some(crate::spec::ContactArmSpec::Jsv19) => ContactArm::Jsv19,
        },
    })
}
