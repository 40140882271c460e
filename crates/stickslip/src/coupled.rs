//! The coupled axial-torsional model (docs/model.md §9): axial waves beside the
//! torsional ones, on the same cells, with the wall friction a Coulomb law on a disc.
//!
//! Per section (E, ρ, A, J, r_o), with v the downward axial speed and F the tension:
//!
//! ```text
//! ∂F/∂t − E A ∂v/∂x = 0
//! ρ A ∂v/∂t − ∂F/∂x = w_x − k_a ρ A v − f_a          w_x = W_b cos(inc)
//! c_a = √(E/ρ),   ζ_a = A √(E ρ)
//! ```
//!
//! The tension is carried as F = F_s(x) + F', with F_s the static tension of the
//! string hanging from the hook with the bit off bottom
//! ([`crate::friction::FrictionProfile::tension_n`], the one the analysis reports as
//! the hook load): F_s is an exact equilibrium of the gravity term, so F' obeys the
//! same equations without w_x, and a string started at v = 0, F' = 0 stays there
//! exactly. Its invariants α_a = v − F'/ζ_a, β_a = v + F'/ζ_a have the form of the
//! torsional ones (α = ω + τ/ζ with τ the torque the string above applies to the
//! string below, like the compression −F), so the boundaries and interfaces are the
//! functions of [`crate::kernel`]: v = V_block at the top, F' = 0 at a free bit,
//! v and F continuous across interfaces. A block holding a hook load F_hook instead
//! ([`TopBoundary::HookLoad`]) prescribes F' = F_hook − F_s(0) at the top, and its
//! speed v(0) = β_a − F'/ζ_a follows.
//!
//! The wall friction per metre (f_a, F_t / r_o) opposes the sliding velocity
//! (v, r_o ω): f_rat μ F_N along it when sliding, any force in the disc of radius
//! μ F_N when |(v, r_o ω)| < r_o ω_c (the torsional threshold's surface speed); the
//! kernel is [`crate::kernel::advance_section_coupled`]. The normal force F_N is the
//! static one of the case's normal-force model.
//!
//! **Time step.** Both Courant numbers must be ≤ the requested ν. The torsional grid
//! is built as for the torsion alone at ν r with r = min_i c_t,i / max(c_t,i, c_a,i),
//! so c_a,i dt/dx_i ≤ ν and c_t,i dt/dx_i ≤ ν in every section; for a string with one
//! ratio E/G (all steel) this is the largest such step. Only the upwind scheme: the
//! characteristic one needs ν = 1 for the torsion, which the faster axial wave exceeds.

use crate::bit_rock::{BitRock, BitState, DepthOfCut};
use crate::error::{At, ModelError, finite, non_negative, positive};
use crate::jsv19::{Jsv19Bit, Jsv19Run};
use crate::kernel::{
    CoupledSectionStep, CoupledSourceWork, Field, advance_section_coupled,
    advance_section_coupled_frictionless, interface, top_inflow,
};
use crate::key::Path;
use crate::model::{Model, Numerics, Scheme};
use crate::solver::{Energy, Simulator};
use crate::top_drive::Setpoint;

/// Young's modulus of drill-string steel \[Pa\]: 30 × 10⁶ psi = 206.8 GPa, the value
/// used for drill pipe and collars in Bourgoyne et al., *Applied Drilling
/// Engineering* (SPE Textbook Series 2, 1986), rounded.
pub const STEEL_YOUNGS_MODULUS_PA: f64 = 207e9;

/// Which equations a coupled run solves where the public JSV19 code and the
/// consistent model differ ([`crate::jsv19`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Compatibility {
    /// The consistent model of docs/model.md §9–§10.
    #[default]
    Consistent,
    /// The public code of Aarsnes & van de Wouw (J. Sound Vib. 2019), quirks
    /// included: its bit, depth of cut and state at t = 0 ([`crate::jsv19`]).
    Jsv19,
}

/// A BHA lumped at the bit (`[bha]`): a rigid mass and polar inertia below the
/// lowest section, which the string carries (its buoyed weight adds to every static
/// tension, [`crate::friction::FrictionProfile::with_lumped_mass`]) and whose motion
/// is the bit's (docs/model.md §9.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bha {
    mass_kg: f64,
    inertia_kg_m2: f64,
}

impl Bha {
    /// A validated BHA: mass \[kg\] and polar inertia \[kg m²\], each finite and 0 or
    /// more (errors name `bha.mass_kg`, `bha.inertia_kg_m2`).
    pub fn new(mass_kg: f64, inertia_kg_m2: f64) -> Result<Self, ModelError> {
        Ok(Self {
            mass_kg: non_negative("bha.mass_kg", mass_kg)?,
            inertia_kg_m2: non_negative("bha.inertia_kg_m2", inertia_kg_m2)?,
        })
    }
    /// Mass M \[kg\].
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }
    /// Polar moment of inertia I \[kg m²\].
    pub fn inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2
    }
}

/// The bit end of one field with a lumped inertia m (mass or polar inertia) moving
/// at `speed` at the step's start, implicit in time: m (u' − u)/Δt = ζ (α − u') − F
/// gives u' = α_e − F/ζ_e with ζ_e = m/Δt + ζ and α_e = (m u/Δt + ζ α)/ζ_e, the form of
/// a massless end, so that every bit law applies unchanged with (α_e, ζ_e).
#[inline]
fn with_inertia(alpha: f64, impedance: f64, inertia_per_dt: f64, speed: f64) -> (f64, f64) {
    let z = inertia_per_dt + impedance;
    ((inertia_per_dt * speed + impedance * alpha) / z, z)
}

/// What the block prescribes at the top of the string (docs/model.md §9.1): its speed,
/// or the hook load it holds while it moves as it must.
#[derive(Debug, Clone, PartialEq)]
pub enum TopBoundary {
    /// The block moves at this speed, downward positive [m/s]: v(0) = V(t).
    BlockSpeed(Setpoint),
    /// The block holds this hook load \[N\] (0 or more): F(0) = F_hook(t), the driller
    /// or an auto-driller in weight-on-bit mode; the block speed is then an output.
    HookLoad(Setpoint),
}

impl TopBoundary {
    /// This boundary validated: a block speed finite, a hook load finite and 0 or
    /// more, a schedule's times increasing ([`Setpoint::Schedule`]). Errors name the
    /// case keys (`hoist.block_speed_m_per_h`, `hoist.block_speed_schedule[row]`,
    /// `hoist.hook_load_n`, `hoist.hook_load_schedule[row]`).
    fn validated(self) -> Result<Self, ModelError> {
        Ok(match self {
            TopBoundary::BlockSpeed(Setpoint::Constant(v)) => {
                TopBoundary::BlockSpeed(Setpoint::Constant(finite("hoist.block_speed_m_per_h", v)?))
            }
            TopBoundary::BlockSpeed(Setpoint::Schedule(rows)) => {
                TopBoundary::BlockSpeed(Setpoint::schedule(
                    &Path::of("hoist.block_speed_schedule"),
                    rows.into_iter(),
                    ["time", "speed"],
                    "m/s",
                    finite,
                )?)
            }
            TopBoundary::HookLoad(Setpoint::Constant(f)) => {
                TopBoundary::HookLoad(Setpoint::Constant(non_negative("hoist.hook_load_n", f)?))
            }
            TopBoundary::HookLoad(Setpoint::Schedule(rows)) => {
                let key = Path::of("hoist.hook_load_schedule");
                let checked =
                    Setpoint::schedule(&key, rows.into_iter(), ["time", "N"], "N", non_negative)?;
                if let Setpoint::Schedule(rows) = &checked {
                    for (i, &(_, f)) in rows.iter().enumerate() {
                        non_negative(At::column(key.clone().index(i), "N"), f)?;
                    }
                }
                TopBoundary::HookLoad(checked)
            }
        })
    }
}

/// The axial part of a coupled run: material, damping and the top boundary,
/// validated (built by [`Axial::new`] from code or by [`crate::Case::new`] from a
/// `[hoist]` table).
#[derive(Debug, Clone, PartialEq)]
pub struct Axial {
    youngs_modulus_pa: Vec<f64>,
    damping_per_s: f64,
    top: TopBoundary,
    bit_rock: Option<BitRock>,
    compatibility: Compatibility,
    bha: Option<Bha>,
}

impl Axial {
    /// Validate the axial part of `model`: Young's modulus E per string section, top
    /// to bit \[Pa\] (positive, one per section), the axial damping rate k_a \[1/s\]
    /// (0 or more) and the top boundary: the block speed, downward positive \[m/s\]
    /// (finite), or the hook load the block holds \[N\] (0 or more), either a schedule
    /// as [`Setpoint::Schedule`] with increasing times. Errors name the case keys
    /// (`string[i].youngs_modulus_pa`, `hoist.axial_damping_per_s`,
    /// `hoist.block_speed_schedule[row]`, `hoist.hook_load_n`, ...).
    pub fn new(
        model: &Model,
        youngs_modulus_pa: Vec<f64>,
        damping_per_s: f64,
        top: TopBoundary,
    ) -> Result<Self, ModelError> {
        let sections = model.string.sections().len();
        if youngs_modulus_pa.len() != sections {
            return Err(ModelError::OnePerSection {
                key: Path::of("string"),
                what: "Young's modulus",
                given: youngs_modulus_pa.len(),
                sections,
            });
        }
        for (i, &e) in youngs_modulus_pa.iter().enumerate() {
            positive(Path::of("string").index(i).key("youngs_modulus_pa"), e)?;
        }
        non_negative("hoist.axial_damping_per_s", damping_per_s)?;
        Ok(Self {
            youngs_modulus_pa,
            damping_per_s,
            top: top.validated()?,
            bit_rock: None,
            compatibility: Compatibility::Consistent,
            bha: None,
        })
    }

    /// This axial part with the top boundary `top` (validated as in [`Axial::new`]):
    /// e.g. `Axial::steel(model, 0.0).with_top(TopBoundary::HookLoad(..))`.
    pub fn with_top(&self, top: TopBoundary) -> Result<Self, ModelError> {
        Ok(Self {
            top: top.validated()?,
            ..self.clone()
        })
    }

    /// This axial part with the bit drilling on bottom under Detournay's law `law`
    /// (`[bit_rock]`; [`CoupledSimulator::with_bit_rock`]).
    pub fn with_bit_rock(&self, law: BitRock) -> Self {
        Self {
            bit_rock: Some(law),
            ..self.clone()
        }
    }

    /// This axial part solving the equations of `compatibility`; a run checks that
    /// the model suits it ([`crate::jsv19::requirements`]).
    pub fn with_compatibility(&self, compatibility: Compatibility) -> Self {
        Self {
            compatibility,
            ..self.clone()
        }
    }

    /// Which equations the run solves.
    pub fn compatibility(&self) -> Compatibility {
        self.compatibility
    }

    /// This axial part with a BHA lumped at the bit ([`Bha`]).
    pub fn with_bha(&self, bha: Bha) -> Self {
        Self {
            bha: Some(bha),
            ..self.clone()
        }
    }

    /// The BHA lumped at the bit, if any.
    pub fn bha(&self) -> Option<&Bha> {
        self.bha.as_ref()
    }

    /// The bit-rock law of a bit drilling on bottom, if any.
    pub fn bit_rock(&self) -> Option<&BitRock> {
        self.bit_rock.as_ref()
    }

    /// Steel sections ([`STEEL_YOUNGS_MODULUS_PA`]), no axial damping, the block at
    /// the constant `block_speed_m_s` (downward positive; panics if not finite).
    pub fn steel(model: &Model, block_speed_m_s: f64) -> Self {
        let e = vec![STEEL_YOUNGS_MODULUS_PA; model.string.sections().len()];
        let top = TopBoundary::BlockSpeed(Setpoint::Constant(block_speed_m_s));
        Self::new(model, e, 0.0, top).expect("a finite block speed")
    }

    /// This axial part with the axial damping rate `damping_per_s` [1/s] (0 or more).
    pub fn with_damping_per_s(&self, damping_per_s: f64) -> Result<Self, ModelError> {
        Ok(Self {
            damping_per_s: non_negative("hoist.axial_damping_per_s", damping_per_s)?,
            ..self.clone()
        })
    }

    /// Young's modulus E per string section, top to bit \[Pa\].
    pub fn youngs_modulus_pa(&self) -> &[f64] {
        &self.youngs_modulus_pa
    }
    /// Axial viscous damping rate k_a [1/s]: ρ A ∂v/∂t gets −k_a ρ A v.
    pub fn damping_per_s(&self) -> f64 {
        self.damping_per_s
    }
    /// The top boundary: the block speed or the hook load it holds.
    pub fn top(&self) -> &TopBoundary {
        &self.top
    }
    /// Block speed, downward positive [m/s], constant or a schedule in time, if the
    /// block moves at a prescribed speed (`None` when it holds a hook load).
    pub fn block_speed(&self) -> Option<&Setpoint> {
        match &self.top {
            TopBoundary::BlockSpeed(v) => Some(v),
            TopBoundary::HookLoad(_) => None,
        }
    }
    /// The hook load the block holds \[N\], constant or a schedule in time, if it
    /// does (`None` when it moves at a prescribed speed).
    pub fn hook_load(&self) -> Option<&Setpoint> {
        match &self.top {
            TopBoundary::HookLoad(f) => Some(f),
            TopBoundary::BlockSpeed(_) => None,
        }
    }
}

/// The numerics of the grid a run of `model` takes: with the axial model on
/// (`[hoist]`) the coupled one (`torsion_numerics`; a case's scheme is upwind, which
/// `Case::new` checks), else `numerics` as given. The run, its cost estimate and its
/// resolved figures all read the grid of these.
pub fn run_numerics(model: &Model, numerics: &Numerics) -> Numerics {
    model
        .axial()
        .and_then(|a| torsion_numerics(model, numerics, a).ok())
        .unwrap_or(*numerics)
}

/// The numerics of the torsional grid of a coupled run: upwind at ν r with
/// r = min_i c_t,i / max(c_t,i, c_a,i), so that both Courant numbers stay ≤ ν (module
/// docs, "Time step"); the characteristic scheme is refused.
pub(crate) fn torsion_numerics(
    model: &Model,
    numerics: &Numerics,
    axial: &Axial,
) -> Result<Numerics, ModelError> {
    let courant = match numerics.scheme {
        Scheme::Upwind { courant } => courant,
        Scheme::Characteristic => {
            return Err(ModelError::CoupledNeedsUpwind {
                key: Path::of("simulation.scheme"),
            });
        }
    };
    let ratio = model
        .string
        .sections()
        .iter()
        .zip(&axial.youngs_modulus_pa)
        .map(|(s, &e)| {
            let c_t = s.wave_speed_m_s();
            c_t / c_t.max((e / s.density_kg_m3).sqrt())
        })
        .fold(1.0, f64::min);
    Ok(Numerics {
        cells: numerics.cells,
        scheme: Scheme::Upwind {
            courant: courant * ratio,
        },
    })
}

/// One section's axial properties on the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialSection {
    /// Axial wave speed c_a = √(E/ρ) [m/s].
    pub wave_speed_m_s: f64,
    /// Axial impedance ζ_a = A √(E ρ) [N s/m].
    pub impedance_n_s_per_m: f64,
    /// Axial stiffness E A \[N\].
    pub stiffness_n: f64,
    /// Mass per metre of the axial inertia ρ A [kg/m].
    pub mass_per_m: f64,
    /// Axial Courant number c_a dt / dx.
    pub courant: f64,
}

impl AxialSection {
    /// The axial figures of string section `s` of Young's modulus `e` \[Pa\] on cells
    /// of `dx_m` at the time step `dt_s`.
    pub(crate) fn new(s: &crate::string::Section, e: f64, dt_s: f64, dx_m: f64) -> Self {
        let c = (e / s.density_kg_m3).sqrt();
        Self {
            wave_speed_m_s: c,
            impedance_n_s_per_m: s.area_m2 * (e * s.density_kg_m3).sqrt(),
            stiffness_n: e * s.area_m2,
            mass_per_m: s.density_kg_m3 * s.area_m2,
            courant: c * dt_s / dx_m,
        }
    }
}

/// Energy bookkeeping of a coupled run \[J\], from when it was switched on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledLedger {
    /// Motor work ∫ τ_m ω_TD dt.
    pub motor_work_j: f64,
    /// Work of the hook on the string, −∫ F(0) V_block dt (the hook pulls up with
    /// the hook load F(0), the block moves down at V_block; with a hook load held,
    /// F(0) is the one held and V_block the speed the top moves at).
    pub hook_work_j: f64,
    /// Work of gravity Σ w_x dx ∫ v dt (buoyed, along the string).
    pub gravity_work_j: f64,
    /// Coulomb dissipation, both components of the disc.
    pub coulomb_j: f64,
    /// Viscous dissipation, torsional and axial.
    pub viscous_j: f64,
    /// Work of the bit (0 off bottom).
    pub bit_j: f64,
    /// Largest |friction| − F_c in torsional units [rad/s²] (at most 0 up to rounding).
    pub max_friction_excess: f64,
}

impl CoupledLedger {
    /// Work not accounted for \[J\] given the change `stored_j` of the stored energy
    /// ([`CoupledEnergy::total_j`]).
    pub fn residual_j(&self, stored_j: f64) -> f64 {
        self.motor_work_j + self.hook_work_j + self.gravity_work_j
            - stored_j
            - self.coulomb_j
            - self.viscous_j
            - self.bit_j
    }
}

/// Stored energy of a coupled state \[J\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledEnergy {
    /// The torsional part (top drive, string kinetic, torsional strain).
    pub torsion: Energy,
    /// Σ ½ ρ A v² dx.
    pub axial_kinetic_j: f64,
    /// Σ ½ F² / (E A) dx with the whole tension F = F_s + F'.
    pub axial_strain_j: f64,
    /// ½ M v² + ½ I ω² of a BHA lumped at the bit (0 without).
    pub bha_kinetic_j: f64,
}

impl CoupledEnergy {
    /// All stored energy.
    pub fn total_j(&self) -> f64 {
        self.torsion.total_j() + self.axial_kinetic_j + self.axial_strain_j + self.bha_kinetic_j
    }
}

/// The time stepper of the coupled model: the torsional [`Simulator`] (top drive,
/// controller, bit, torsional invariants) and the axial invariants on the same cells.
#[derive(Debug, Clone)]
pub struct CoupledSimulator<'m> {
    torsion: Simulator<'m>,
    axial: Axial,
    sections: Vec<AxialSection>,
    steps: Vec<CoupledSectionStep>,
    /// Per section: no wall friction in any cell (F_c = 0), so the kernel skips the
    /// disc ([`advance_section_coupled_frictionless`]).
    frictionless: Vec<bool>,
    /// Axial impedance ratios at each interface.
    z_ratios: Vec<f64>,
    /// α_a, β_a in the torsion's layout (one ghost at each end of each section).
    alpha: Vec<f64>,
    beta: Vec<f64>,
    /// Static tension F_s at each cell centre \[N\].
    static_tension_n: Vec<f64>,
    /// w_x dx per cell \[N\]: the buoyed weight along the string.
    weight_n: Vec<f64>,
    /// F_s(0) \[N\].
    static_hook_load_n: f64,
    /// The bit on bottom with Detournay's law, or `None` for the free bit.
    on_bottom: Option<OnBottom>,
    /// A BHA lumped at the bit, and how it moves.
    lumped: Option<Lumped>,
    ledger: Option<CoupledLedger>,
    /// How far the top of the string has moved since the start, downward positive
    /// \[m\]: the string leaves the hole where it has risen by the bit's depth.
    top_travel_m: f64,
}

/// A lumped BHA in a run: its inertias over the time step, its weight along the
/// string, and its speeds (the bit's).
#[derive(Debug, Clone, Copy)]
struct Lumped {
    mass_kg: f64,
    inertia_kg_m2: f64,
    mass_per_dt: f64,
    inertia_per_dt: f64,
    weight_n: f64,
    speed_m_s: f64,
    speed_rad_s: f64,
}

impl Lumped {
    /// Take the speeds of the step's end. The implicit step dissipates
    /// ½ M Δv² + ½ I Δω² (its work F v' dt is the change of ½ M v² plus that), which
    /// the ledger counts with the viscous work.
    fn advance(&mut self, speed_m_s: f64, speed_rad_s: f64, ledger: Option<&mut CoupledLedger>) {
        if let Some(ledger) = ledger {
            let (dv, dw) = (speed_m_s - self.speed_m_s, speed_rad_s - self.speed_rad_s);
            ledger.viscous_j += 0.5 * (self.mass_kg * dv * dv + self.inertia_kg_m2 * dw * dw);
        }
        (self.speed_m_s, self.speed_rad_s) = (speed_m_s, speed_rad_s);
    }
}

/// A bit on bottom: Detournay's law ([`crate::bit_rock`]), the rock under the bit,
/// and where the bit is.
#[derive(Debug, Clone)]
struct OnBottom {
    law: BitRock,
    rock: Rock,
    /// Bit angle Θ_b \[rad\] and depth X_b below where it started \[m\]: the integrals
    /// of the bit speeds.
    angle_rad: f64,
    depth_m: f64,
    /// The depth of cut and the bit's state of the last step.
    depth_of_cut_m: f64,
    state: BitState,
}

/// How the depth of cut is found, and with it the bit's law.
#[derive(Debug, Clone)]
enum Rock {
    /// The rock surface the blades leave, the inclusion solved at the bit.
    Surface(DepthOfCut),
    /// The JSV19 code's transport of the depth of cut and its switching law; the
    /// lowest cell's speeds at the step's start, which advance the transport.
    Jsv19 { bit: Jsv19Bit, speeds: (f64, f64) },
}

impl<'m> CoupledSimulator<'m> {
    /// A coupled simulator at t = 0: the torsion as [`Simulator::new`] makes it, the
    /// string at rest axially, hanging from the hook in static equilibrium.
    pub fn new(model: &'m Model, numerics: &Numerics, axial: Axial) -> Result<Self, ModelError> {
        let string = model.string.sections();
        assert_eq!(
            axial.youngs_modulus_pa.len(),
            string.len(),
            "an Axial of another model"
        );
        let torsion_numerics = torsion_numerics(model, numerics, &axial)?;
        let torsion = Simulator::new(model, &torsion_numerics);
        let grid = &torsion.grid;
        let dt = grid.dt_s;
        let mut sections = Vec::with_capacity(string.len());
        let mut steps = Vec::with_capacity(string.len());
        for ((s, sg), (&e, ts)) in string
            .iter()
            .zip(&grid.sections)
            .zip(axial.youngs_modulus_pa.iter().zip(&torsion.steps))
        {
            let a = AxialSection::new(s, e, dt, sg.dx_m);
            steps.push(CoupledSectionStep {
                torsion: *ts,
                axial_courant: a.courant,
                axial_damping_per_s: axial.damping_per_s,
                inv_radius_per_m: 1.0 / s.outer_radius_m,
                kappa_per_m: s.area_m2 * s.outer_radius_m / s.polar_moment_m4,
            });
            sections.push(a);
        }
        let z_ratios = sections
            .windows(2)
            .map(|w| w[1].impedance_n_s_per_m / w[0].impedance_n_s_per_m)
            .collect();
        let frictionless = grid
            .sections
            .iter()
            .map(|sg| {
                let cells = sg.first_cell..sg.first_cell + sg.cells;
                grid.static_accel[cells.clone()].iter().all(|&f| f == 0.0)
                    && grid.dynamic_accel[cells].iter().all(|&f| f == 0.0)
            })
            .collect();
        let profile = model.friction_profile();
        let mud = model.well.mud_density_kg_m3();
        let mut static_tension_n = Vec::with_capacity(grid.cells());
        let mut weight_n = Vec::with_capacity(grid.cells());
        for (s, sg) in string.iter().zip(&grid.sections) {
            for &md in &grid.cell_md_m[sg.first_cell..sg.first_cell + sg.cells] {
                static_tension_n.push(profile.tension_n(md));
                weight_n.push(
                    s.buoyed_weight_per_m(mud) * model.well.inclination_at(md).cos() * sg.dx_m,
                );
            }
        }
        let total = torsion.state.alpha.len();
        // A BHA lumped at the bit hangs at rest like the string; the profile's tension
        // at the bit is its weight along the string.
        let lumped = axial.bha.map(|b| Lumped {
            mass_kg: b.mass_kg,
            inertia_kg_m2: b.inertia_kg_m2,
            mass_per_dt: b.mass_kg / dt,
            inertia_per_dt: b.inertia_kg_m2 / dt,
            weight_n: profile.tension_n(model.string.length_m()),
            speed_m_s: 0.0,
            speed_rad_s: 0.0,
        });
        if lumped.is_some() && model.bit().friction().is_some() {
            return Err(ModelError::BhaBesideBitFriction {
                key: Path::of("bha"),
            });
        }
        let sim = Self {
            static_hook_load_n: profile.hook_load_n(),
            torsion,
            axial,
            sections,
            frictionless,
            steps,
            z_ratios,
            alpha: vec![0.0; total],
            beta: vec![0.0; total],
            static_tension_n,
            weight_n,
            on_bottom: None,
            lumped,
            ledger: None,
            top_travel_m: 0.0,
        };
        // A bit drilling on bottom ([`Axial::with_bit_rock`]), which replaces the
        // model's bit: that must be off bottom.
        if sim.axial.bit_rock.is_some() && model.bit().friction().is_some() {
            return Err(ModelError::TwoBitLaws {
                key: Path::of("bit_rock"),
            });
        }
        match (sim.axial.compatibility, sim.axial.bit_rock) {
            (Compatibility::Jsv19, _) => {
                let run = crate::jsv19::requirements(model, &sim.axial)?;
                Ok(sim.with_jsv19(run))
            }
            (Compatibility::Consistent, Some(law)) => Ok(sim.with_bit_rock(law)),
            (Compatibility::Consistent, None) => Ok(sim),
        }
    }

    /// This simulator in the JSV19 code's state at t = 0 with its bit
    /// ([`crate::jsv19`]): one uniform section, as [`crate::jsv19::requirements`]
    /// checked.
    fn with_jsv19(mut self, run: Jsv19Run) -> Self {
        let sg = self.torsion.grid.sections[0].clone();
        let (n, length) = (sg.cells, sg.dx_m * sg.cells as f64);
        let inertia = (sg.inertia_per_m, self.steps[0].torsion.damping_per_s);
        let a = self.sections[0];
        let start = crate::jsv19::initial_state(
            &run.law,
            n,
            length,
            run.rop_m_s,
            run.omega0_rad_s,
            (a.mass_per_m, self.axial.damping_per_s),
            inertia,
        );
        let z = a.impedance_n_s_per_m;
        for (j, ((v, f), _)) in start.iter().enumerate() {
            self.alpha[j + 1] = v - f / z;
            self.beta[j + 1] = v + f / z;
        }
        let (omega, torque): (Vec<f64>, Vec<f64>) = start.iter().map(|(_, t)| *t).unzip();
        self.torsion.set_profiles(&omega, &torque);
        self.torsion.sample_controller();
        let bit = Jsv19Bit::new(
            run.law.blades(),
            self.torsion.grid.dt_s,
            run.omega0_rad_s,
            run.rop_m_s,
        );
        let last = self.alpha.len() - 2;
        let state = bit.boundary(
            &run.law,
            (self.alpha[last], self.beta[last]),
            (
                self.torsion.state.alpha[last],
                self.torsion.state.beta[last],
            ),
            z,
            sg.impedance,
        );
        self.on_bottom = Some(OnBottom {
            law: run.law,
            depth_of_cut_m: bit.depth_of_cut_m(),
            rock: Rock::Jsv19 {
                bit,
                speeds: (0.0, 0.0),
            },
            angle_rad: 0.0,
            depth_m: 0.0,
            state,
        });
        self
    }

    /// This simulator with the bit on bottom under Detournay's law `law` (docs/model.md
    /// §10), on a flat bottom it just touches: the string hangs with no weight on
    /// bit at t = 0, and the bit cuts from the rock surface its own blades leave
    /// ([`DepthOfCut`]). The bit boundary of both fields is then [`BitRock::boundary`];
    /// the model's own bit must be off bottom (panics otherwise), since this law
    /// replaces it.
    pub fn with_bit_rock(mut self, law: BitRock) -> Self {
        assert!(
            self.torsion.model().bit().friction().is_none(),
            "the model's bit must be off bottom: the bit-rock law replaces it"
        );
        self.on_bottom = Some(OnBottom {
            law,
            rock: Rock::Surface(DepthOfCut::new(law.blades(), 0.0, 0.0, 0.0)),
            angle_rad: 0.0,
            depth_m: 0.0,
            depth_of_cut_m: 0.0,
            state: law.boundary(0.0, 0.0, 1.0, 1.0, 0.0),
        });
        self
    }

    /// Depth of cut per revolution of the last step \[m\] (0 for the free bit).
    pub fn depth_of_cut_m(&self) -> f64 {
        self.on_bottom.as_ref().map_or(0.0, |b| b.depth_of_cut_m)
    }

    /// The torsional part (top drive, controller, torque and speed).
    pub fn torsion(&self) -> &Simulator<'m> {
        &self.torsion
    }
    /// The torsional part, to change (an observer's start switching on a ledger).
    pub(crate) fn torsion_mut(&mut self) -> &mut Simulator<'m> {
        &mut self.torsion
    }
    /// The axial settings.
    pub fn axial(&self) -> &Axial {
        &self.axial
    }
    /// The axial properties per section.
    pub fn axial_sections(&self) -> &[AxialSection] {
        &self.sections
    }
    /// Current time \[s\].
    pub fn time_s(&self) -> f64 {
        self.torsion.time_s()
    }
    /// Surface torque of the string [N m] (first cell).
    pub fn surface_torque_nm(&self) -> f64 {
        self.torsion.surface_torque_nm()
    }

    /// Start keeping a [`CoupledLedger`] from now on.
    pub fn track_energy(&mut self) {
        self.torsion.track_energy();
        self.ledger = Some(CoupledLedger {
            motor_work_j: 0.0,
            hook_work_j: 0.0,
            gravity_work_j: 0.0,
            coulomb_j: 0.0,
            viscous_j: 0.0,
            bit_j: 0.0,
            max_friction_excess: f64::NEG_INFINITY,
        });
    }

    /// The ledger, if kept.
    pub fn ledger(&self) -> Option<CoupledLedger> {
        let torsion = self.torsion.ledger()?;
        self.ledger.map(|l| CoupledLedger {
            motor_work_j: torsion.motor_work_j,
            bit_j: torsion.bit_j + l.bit_j,
            ..l
        })
    }

    /// Axial (v, F') of every cell, top to bit, with the section of each.
    fn axial_cells(&self) -> impl Iterator<Item = (&AxialSection, f64, f64)> + '_ {
        let grid = &self.torsion.grid;
        grid.sections.iter().enumerate().flat_map(move |(s, sg)| {
            let off = self.torsion.offsets[s] + 1;
            let sec = &self.sections[s];
            (off..off + sg.cells).map(move |i| {
                let (a, b) = (self.alpha[i], self.beta[i]);
                (sec, 0.5 * (a + b), 0.5 * sec.impedance_n_s_per_m * (b - a))
            })
        })
    }

    /// Axial speed per cell, downward positive [m/s], top to bit.
    pub fn axial_speed_profile(&self) -> Vec<f64> {
        self.axial_cells().map(|(_, v, _)| v).collect()
    }
    /// Tension per cell F = F_s + F' \[N\], top to bit (positive in tension).
    pub fn axial_force_profile(&self) -> Vec<f64> {
        self.axial_cells()
            .zip(&self.static_tension_n)
            .map(|((_, _, f), fs)| fs + f)
            .collect()
    }
    /// Hook load F_s(0) + F' of the first cell \[N\]: the static off-bottom hook load
    /// of the analysis plus the dynamic tension at the top.
    pub fn hook_load_n(&self) -> f64 {
        let (a, b) = (self.alpha[1], self.beta[1]);
        self.static_hook_load_n + 0.5 * self.sections[0].impedance_n_s_per_m * (b - a)
    }
    /// Weight on bit \[N\], the compression at the bit boundary in the last step:
    /// that of the bit-rock law on bottom ([`CoupledSimulator::with_bit_rock`]), 0 for
    /// the free bit (F(L) = 0).
    pub fn weight_on_bit_n(&self) -> f64 {
        self.on_bottom
            .as_ref()
            .map_or(0.0, |b| b.state.weight_on_bit_n)
    }
    /// Check every cell of both fields; the error names the time and the
    /// shallowest bad depth of the torsion, or the surface for the axial field.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        self.torsion.check_finite()?;
        // Wall friction acts on a string in the hole: one pulled out of it is no run.
        let bit_depth_m = self.torsion.model().string().length_m();
        if -self.top_travel_m > bit_depth_m {
            return Err(ModelError::OutOfHole {
                time_s: self.time_s(),
                risen_m: -self.top_travel_m,
                bit_depth_m,
            });
        }
        if !(crate::solver::all_finite(&self.alpha) && crate::solver::all_finite(&self.beta)) {
            let md = self.torsion.grid.cell_md_m.iter();
            let depth_m = self
                .axial_cells()
                .zip(md)
                .find(|((_, v, f), _)| !(v.is_finite() && f.is_finite()))
                .map_or(0.0, |(_, md)| *md);
            return Err(ModelError::NonFiniteState {
                time_s: self.time_s(),
                depth_m,
            });
        }
        Ok(())
    }
    /// The block speed now, downward positive [m/s]: the prescribed one, or, with
    /// the block holding a hook load, the speed the top of the string moves at,
    /// v(0) = ½(α_a(0) + β_a(1)) with the ghost α_a(0) the hook load gives (the speed
    /// of the next step).
    pub fn block_speed_m_s(&self) -> f64 {
        self.top_speed_and_force(self.top_setpoint()).0
    }

    /// The top boundary's prescribed value now: the block speed [m/s] or the hook
    /// load \[N\] (a schedule taken at the time now, and held through the next step).
    fn top_setpoint(&self) -> f64 {
        match &self.axial.top {
            TopBoundary::BlockSpeed(v) | TopBoundary::HookLoad(v) => v.at(self.time_s()),
        }
    }

    /// The speed [m/s] and tension \[N\] at the top of the string under the top
    /// boundary's value `setpoint` ([`CoupledSimulator::top_setpoint`]): the block
    /// speed V and the hook load of the first cell, or for a hook load F_hook held,
    /// v(0) = β_a(1) − F′/ζ_a with F′ = F_hook − F_s(0) and F_hook.
    fn top_speed_and_force(&self, setpoint: f64) -> (f64, f64) {
        match self.axial.top {
            TopBoundary::BlockSpeed(_) => (setpoint, self.hook_load_n()),
            TopBoundary::HookLoad(_) => {
                let dynamic = setpoint - self.static_hook_load_n;
                let v = self.beta[1] - dynamic / self.sections[0].impedance_n_s_per_m;
                (v, setpoint)
            }
        }
    }
    /// Axial speed of the bit end of the string in the last step, downward positive
    /// [m/s]: a lumped BHA's, the bit's on bottom, or the free end's.
    pub fn bit_boundary_axial_speed_m_s(&self) -> f64 {
        let last = self.alpha.len() - 2;
        match (&self.lumped, &self.on_bottom) {
            (Some(l), _) => l.speed_m_s,
            (None, Some(b)) => b.state.axial_speed_m_s,
            (None, None) => 0.5 * (self.alpha[last] + self.beta[last + 1]),
        }
    }
    /// Axial speed of the lowest cell [m/s].
    pub fn bit_axial_speed_m_s(&self) -> f64 {
        let i = self.alpha.len() - 2;
        0.5 * (self.alpha[i] + self.beta[i])
    }

    /// Stored energy of the current state.
    pub fn energy(&self) -> CoupledEnergy {
        let (mut kinetic, mut strain) = (0.0, 0.0);
        let dx = self
            .torsion
            .grid
            .sections
            .iter()
            .flat_map(|s| std::iter::repeat_n(s.dx_m, s.cells));
        for (((sec, v, f), fs), dx) in self.axial_cells().zip(&self.static_tension_n).zip(dx) {
            kinetic += 0.5 * sec.mass_per_m * dx * v * v;
            strain += 0.5 * dx * (fs + f) * (fs + f) / sec.stiffness_n;
        }
        CoupledEnergy {
            torsion: self.torsion.energy(),
            axial_kinetic_j: kinetic,
            axial_strain_j: strain,
            bha_kinetic_j: self.lumped.map_or(0.0, |l| {
                0.5 * (l.mass_kg * l.speed_m_s * l.speed_m_s
                    + l.inertia_kg_m2 * l.speed_rad_s * l.speed_rad_s)
            }),
        }
    }

    /// Σ w_x dx v over the cells \[W\], and the lumped BHA's weight along the string
    /// times its speed: the power of gravity.
    fn gravity_power_w(&self) -> f64 {
        let bha = self
            .lumped
            .as_ref()
            .map_or(0.0, |l| l.weight_n * l.speed_m_s);
        bha + self
            .axial_cells()
            .zip(&self.weight_n)
            .map(|((_, v, _), w)| w * v)
            .sum::<f64>()
    }

    /// Advance one time step: the torsion's ghosts, the axial ghosts (block speed at
    /// the top, interfaces, F' = 0 at the free bit), the coupled kernel on every
    /// section, then the top drive and controller as in [`Simulator::step`].
    pub fn step(&mut self) {
        self.torsion.fill_ghosts();
        let n_sec = self.sections.len();
        let offsets = &self.torsion.offsets;
        let grid = &self.torsion.grid;
        // The block speed or hook load of this step: at its start (a schedule is
        // piecewise linear). The ghost is α_a(0) = 2 v(0) − β_a(1), for a hook load
        // held β_a(1) − 2 F′/ζ_a (F′ = F_hook − F_s(0) = ζ_a (β_a − α_a)/2).
        let setpoint = self.top_setpoint();
        let top_speed_m_s = self.top_speed_and_force(setpoint).0;
        self.top_travel_m += top_speed_m_s * self.torsion.grid.dt_s;
        self.alpha[0] = top_inflow(top_speed_m_s, self.beta[1]);
        for s in 0..n_sec - 1 {
            let last_above = offsets[s] + grid.sections[s].cells;
            let first_below = offsets[s + 1] + 1;
            let (a_in, b_in) = interface(
                self.alpha[last_above],
                self.beta[first_below],
                self.z_ratios[s],
            );
            self.alpha[first_below - 1] = a_in;
            self.beta[last_above + 1] = b_in;
        }
        let last = self.alpha.len() - 2;
        let z_a = self.sections[n_sec - 1].impedance_n_s_per_m;
        let z_t = grid.sections[n_sec - 1].impedance;
        // The invariants arriving at the bit and the impedances it sees: with a lumped
        // BHA, those of its implicit step ([`with_inertia`]).
        let (alpha_a, alpha_t) = (self.alpha[last], self.torsion.state.alpha[last]);
        let ((ea, za), (et, zt)) = match &self.lumped {
            None => ((alpha_a, z_a), (alpha_t, z_t)),
            Some(l) => (
                with_inertia(alpha_a, z_a, l.mass_per_dt, l.speed_m_s),
                with_inertia(alpha_t, z_t, l.inertia_per_dt, l.speed_rad_s),
            ),
        };
        match self.on_bottom.as_mut() {
            None => match self.lumped.as_mut() {
                None => self.beta[last + 1] = self.alpha[last],
                Some(l) => {
                    // A free BHA: no force at the bit, the string's end moves with it.
                    l.advance(ea, et, self.ledger.as_mut());
                    self.beta[last + 1] = 2.0 * ea - alpha_a;
                    let ts = &mut self.torsion.state;
                    ts.beta[last + 1] = 2.0 * et - alpha_t;
                    ts.bit_boundary_speed_rad_s = et;
                }
            },
            Some(b) => {
                // Both fields' bit boundary from the law, replacing the torsion's
                // free bit of `fill_ghosts`.
                let ts = &self.torsion.state;
                let (mut st, d) = match &mut b.rock {
                    Rock::Surface(rock) => {
                        let d = rock.depth_of_cut_m(b.angle_rad, b.depth_m);
                        (b.law.boundary(ea, et, za, zt, d), d)
                    }
                    Rock::Jsv19 { bit, speeds } => {
                        let axial = (self.alpha[last], self.beta[last]);
                        let torsion = (ts.alpha[last], ts.beta[last]);
                        *speeds = (0.5 * (axial.0 + axial.1), 0.5 * (torsion.0 + torsion.1));
                        let d = bit.depth_of_cut_m();
                        (bit.boundary(&b.law, axial, torsion, z_a, z_t), d)
                    }
                };
                if let Some(l) = self.lumped.as_mut() {
                    // The law saw the BHA's implicit step; the string's end moves at
                    // the bit's speeds.
                    l.advance(st.axial_speed_m_s, st.speed_rad_s, self.ledger.as_mut());
                    st.beta_axial = 2.0 * st.axial_speed_m_s - alpha_a;
                    st.beta_torsion = 2.0 * st.speed_rad_s - alpha_t;
                }
                self.beta[last + 1] = st.beta_axial;
                let ts = &mut self.torsion.state;
                ts.beta[last + 1] = st.beta_torsion;
                ts.bit_torque_nm = st.torque_on_bit_nm;
                ts.bit_boundary_speed_rad_s = st.speed_rad_s;
                b.depth_of_cut_m = d;
                b.state = st;
            }
        }

        let before = self
            .ledger
            .map(|_| (self.gravity_power_w(), self.top_speed_and_force(setpoint)));
        let dt = grid.dt_s;
        let torsion = &mut self.torsion;
        for (s, sg) in torsion.grid.sections.iter().enumerate() {
            let off = torsion.offsets[s];
            let n = sg.cells;
            let cells = sg.first_cell..sg.first_cell + n;
            let t_field = Field {
                alpha: &mut torsion.state.alpha[off..off + n + 2],
                beta: &mut torsion.state.beta[off..off + n + 2],
            };
            let a_field = Field {
                alpha: &mut self.alpha[off..off + n + 2],
                beta: &mut self.beta[off..off + n + 2],
            };
            let fs = &torsion.grid.static_accel[cells.clone()];
            let fd = &torsion.grid.dynamic_accel[cells];
            let (frictionless, step) = (self.frictionless[s], self.steps[s]);
            if let Some(ledger) = self.ledger.as_mut() {
                let w = section_step::<true>(frictionless, t_field, a_field, fs, fd, step);
                let m_t = sg.inertia_per_m * sg.dx_m;
                let m_a = self.sections[s].mass_per_m * sg.dx_m;
                ledger.coulomb_j += m_t * w.coulomb_torsion + m_a * w.coulomb_axial;
                ledger.viscous_j += m_t * w.viscous_torsion + m_a * w.viscous_axial;
                ledger.max_friction_excess = ledger.max_friction_excess.max(w.max_friction_excess);
            } else {
                section_step::<false>(frictionless, t_field, a_field, fs, fd, step);
            }
        }
        if let Some(b) = self.on_bottom.as_mut() {
            let st = b.state;
            b.angle_rad += st.speed_rad_s * dt;
            b.depth_m += st.axial_speed_m_s * dt;
            match &mut b.rock {
                Rock::Surface(rock) => rock.record(b.angle_rad, b.depth_m),
                Rock::Jsv19 { bit, speeds } => bit.advance(dt, speeds.0, speeds.1),
            }
            if let Some(ledger) = self.ledger.as_mut() {
                ledger.bit_j += (st.weight_on_bit_n * st.axial_speed_m_s
                    + st.torque_on_bit_nm * st.speed_rad_s)
                    * dt;
            }
        }
        if let Some((gravity, (v, hook))) = before {
            // Trapezoidal in time: the mean of the powers before and after the step,
            // the block speed or hook load held at that of the step.
            let gravity_after = self.gravity_power_w();
            let (v_after, hook_after) = self.top_speed_and_force(setpoint);
            if let Some(ledger) = self.ledger.as_mut() {
                ledger.gravity_work_j += 0.5 * (gravity + gravity_after) * dt;
                ledger.hook_work_j -= 0.5 * (hook * v + hook_after * v_after) * dt;
            }
        }
        self.torsion.advance_top_drive();
    }

    /// Advance one controller sample period, then check the top drive, the surface
    /// torque and the hook load are finite.
    pub fn advance_sample(&mut self) -> Result<(), ModelError> {
        for _ in 0..self.torsion.grid.substeps {
            self.step();
        }
        if self.torsion.top_drive_speed().is_finite()
            && self.surface_torque_nm().is_finite()
            && self.hook_load_n().is_finite()
        {
            Ok(())
        } else {
            Err(ModelError::NonFiniteState {
                time_s: self.time_s(),
                depth_m: 0.0,
            })
        }
    }
}

/// One section's coupled step: the kernel without the disc where the section has no
/// wall friction, the general one elsewhere.
#[allow(clippy::too_many_arguments)]
#[inline]
fn section_step<const ENERGY: bool>(
    frictionless: bool,
    torsion: Field<'_>,
    axial: Field<'_>,
    static_accel: &[f64],
    dynamic_accel: &[f64],
    step: CoupledSectionStep,
) -> CoupledSourceWork {
    if frictionless {
        advance_section_coupled_frictionless::<ENERGY>(torsion, axial, step)
    } else {
        advance_section_coupled::<ENERGY>(torsion, axial, static_accel, dynamic_accel, step)
    }
}
