//! The case as a user writes it: plain serde structs, SI units in every key.
//!
//! These are the *unvalidated* inputs. [`crate::Case::new`] checks them once and turns
//! them into the validated model types; nothing downstream sees a `*Spec`.
//! Defaults exist only where the paper or the authors' reference code gives a value;
//! each default's doc names its source.

use serde::{Deserialize, Serialize};

/// A whole case: well, string, friction, top drive, initial state and numerics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Free text shown in plots and summaries.
    pub title: String,
    /// Survey and bit depth.
    pub well: WellSpec,
    /// String sections from the top drive down to the bit.
    pub string: Vec<SectionSpec>,
    /// Coulomb and viscous friction.
    pub friction: FrictionSpec,
    /// Top-drive inertia and speed controller.
    #[serde(default)]
    pub top_drive: TopDriveSpec,
    /// The bit: off bottom (the paper's case, the default) or on bottom with a weight
    /// on bit and a bit-rock friction law.
    #[serde(default, skip_serializing_if = "BitSpec::is_off_bottom")]
    pub bit: BitSpec,
    /// The hoist (travelling block): when given, the axial motion of the string is
    /// simulated with the torsion (the coupled model, docs/model.md §9); when omitted
    /// the string moves only in rotation (the paper's model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hoist: Option<HoistSpec>,
    /// A bit drilling on bottom under Detournay's bit-rock law (docs/model.md §10);
    /// needs `[hoist]`, whose block then lowers the string onto the rock.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bit_rock: Option<BitRockSpec>,
    /// A BHA lumped at the bit, a rigid mass and inertia (docs/model.md §9.1); needs
    /// `[hoist]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bha: Option<BhaSpec>,
    /// The state at t = 0.
    #[serde(default)]
    pub initial: InitialSpec,
    /// Run length, output and numerics.
    pub simulation: SimulationSpec,
}

/// The well: survey stations and bit depth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WellSpec {
    /// Measured depth of the bit \[m\].
    pub bit_depth_m: f64,
    /// Survey stations `[MD m, inclination deg, azimuth deg]`, first at MD 0,
    /// strictly increasing in MD.
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        deserialize_with = "rows::exact"
    )]
    pub survey: Vec<[f64; 3]>,
    /// A CSV file with the same three columns. Read by the case loader (the library
    /// does no I/O), which fills `survey` from it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub survey_file: Option<String>,
    /// Density of the drilling fluid in the hole [kg/m³], for the buoyed weight
    /// W_b = g A (ρ − ρ_mud) of the soft-string normal force (docs/model.md §3). Required
    /// with `friction.normal_force = "soft-string"` (0 for an empty or air-filled
    /// hole); the gravity model (paper eq. 6) has no buoyancy and uses it only for
    /// the reported hook load and tension.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mud_density_kg_m3: Option<f64>,
}

/// One string section (drill pipe, heavy-weight, collars, BHA...).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    /// Name shown in tables and plots.
    #[serde(default)]
    pub name: String,
    /// Length \[m\]; omitted on exactly one section, which then fills up to surface.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Outer diameter \[m\].
    pub od_m: f64,
    /// Inner diameter \[m\] (0 for a solid bar). May be omitted when both
    /// `polar_moment_m4` and `area_m2` are given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id_m: Option<f64>,
    /// Shear modulus G \[Pa\].
    pub shear_modulus_pa: f64,
    /// Density of the steel ρ [kg/m³].
    pub density_kg_m3: f64,
    /// Polar moment J \[m⁴\]; replaces π/32 (OD⁴ − ID⁴) when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polar_moment_m4: Option<f64>,
    /// Steel cross-section A \[m²\]; replaces π/4 (OD² − ID²) when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_m2: Option<f64>,
    /// Contact radius r_o \[m\]; replaces OD/2 when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_radius_m: Option<f64>,
    /// Mass per metre m' [kg/m] for the weight, where it differs from ρ A (drill pipe
    /// with tool joints, a BHA with stabilisers); replaces ρ A in the weight and the
    /// normal force, not in the torsional inertia J ρ. The buoyed weight is then
    /// g m' (1 − ρ_mud/ρ) (docs/model.md §3): the extra mass is steel of density ρ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear_mass_kg_per_m: Option<f64>,
    /// Young's modulus E \[Pa\] of the axial waves, read only with `[hoist]`;
    /// default 207e9, drill-string steel (30 × 10⁶ psi, Bourgoyne et al., *Applied
    /// Drilling Engineering*, 1986).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_pa: Option<f64>,
}

/// How the normal force between string and borehole wall is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum NormalForceSpec {
    /// Paper eq. 6: F_c = μ sin(inc) ρ g A r_o (gravity only, no buoyancy or tension).
    #[default]
    Gravity,
    /// Soft-string (Johancsik et al. 1984, docs/model.md §3): buoyed weight, the effective
    /// tension of the string hanging with the bit off bottom, and the dogleg of the
    /// minimum-curvature survey; F_c = μ r_o F_N. Needs `well.mud_density_kg_m3`.
    SoftString,
}

/// Coulomb friction (paper eqs. 4-6) and viscous damping (eq. 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionSpec {
    /// Normal-force model; default `"gravity"` (paper eq. 6).
    #[serde(default)]
    pub normal_force: NormalForceSpec,
    /// Static friction coefficient μ [-]; applies outside every `interval`.
    pub static_coefficient: f64,
    /// Dynamic-to-static ratio f_rat ∈ [0, 1] [-]; applies outside every `interval`.
    pub dynamic_ratio: f64,
    /// Friction coefficients by depth interval, written `[[friction.interval]]`:
    /// e.g. cased hole above the shoe, open hole below. Intervals must not overlap;
    /// where none applies, `static_coefficient` and `dynamic_ratio` do.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub interval: Vec<IntervalSpec>,
    /// Threshold speed ω_c below which the element may stick [rad/s].
    pub threshold_speed_rad_s: f64,
    /// Viscous damping rate k_t [1/s]: ω decays as exp(−k_t t) with nothing else acting.
    pub viscous_damping_per_s: f64,
}

/// Friction coefficients over one measured-depth interval [from, to).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntervalSpec {
    /// Top of the interval, measured depth \[m\].
    pub from_md_m: f64,
    /// Bottom of the interval, measured depth \[m\], greater than `from_md_m` and not
    /// below the last survey station.
    pub to_md_m: f64,
    /// Static friction coefficient μ in the interval [-].
    pub static_coefficient: f64,
    /// Dynamic-to-static ratio f_rat ∈ [0, 1] in the interval [-]; the top-level
    /// `friction.dynamic_ratio` when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamic_ratio: Option<f64>,
}

/// Top drive and its digital PI speed controller (paper eqs. 7-10).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TopDriveSpec {
    /// Top-drive inertia I_TD [kg m²]; default 2900, the measured value in the
    /// authors' reference code (`parameters_WellB.m`).
    #[serde(default = "default_inertia")]
    pub inertia_kg_m2: f64,
    /// Proportional gain k_p [N m s/rad]; default 38e3 (paper section 2.4).
    #[serde(default = "default_kp")]
    pub kp_nm_s_per_rad: f64,
    /// Integral gain k_i [N m/rad]; default 100e3 (paper section 2.4).
    #[serde(default = "default_ki")]
    pub ki_nm_per_rad: f64,
    /// Controller sample period T_s \[s\]; default 0.01 (100 Hz, reference code `MAIN.m`).
    #[serde(default = "default_controller_period")]
    pub controller_period_s: f64,
    /// Constant setpoint \[rpm\]. Exactly one of `setpoint_rpm` and `setpoint_schedule`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub setpoint_rpm: Option<f64>,
    /// Piecewise-linear setpoint, rows `[time s, rpm]`, held before the first and
    /// after the last row.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "rows::optional"
    )]
    pub setpoint_schedule: Option<Vec<[f64; 2]>>,
    /// Time constant of a first-order setpoint filter \[s\]; none when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub setpoint_filter_s: Option<f64>,
    /// Motor torque limit [N m], symmetric; none when omitted. Every controller
    /// clips its command to it and freezes its integral while clipped.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_torque_nm: Option<f64>,
    /// Which speed controller: `"pi"` (default: the paper's stiff PI with
    /// `kp_nm_s_per_rad`, `ki_nm_per_rad`), `"soft-speed"` or `"z-torque"`
    /// (docs/controllers.md).
    #[serde(default, skip_serializing_if = "ControllerSpec::is_pi")]
    pub controller: ControllerSpec,
    /// Overrides of the soft-speed tuning, `[top_drive.soft_speed]`; only with
    /// `controller = "soft-speed"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soft_speed: Option<SoftSpeedSpec>,
    /// Overrides of the Z-Torque tuning, `[top_drive.z_torque]`; only with
    /// `controller = "z-torque"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_torque: Option<ZTorqueSpec>,
}

/// The top-drive speed controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerSpec {
    /// The paper's digital PI speed controller (eqs. 7-10), gains `kp_nm_s_per_rad`
    /// and `ki_nm_per_rad` of `[top_drive]`.
    #[default]
    Pi,
    /// A PI tuned to absorb torsional waves at one frequency (Shell's soft-torque /
    /// SoftSpeed): k_p = 4 ζ, k_i = (2π f_c)² I_TD (Aarsnes, di Meglio & Shor 2018,
    /// eqs. 11-12).
    SoftSpeed,
    /// A stiff PI with impedance feedback of the band-passed string-torque estimate
    /// (Z-Torque): k_p = 100 ζ, k_i = 5 I_TD /s², Z = 1/ζ (ibid., eqs. 14-15).
    ZTorque,
}

impl ControllerSpec {
    /// The default, `"pi"` (left out when a case is written back).
    pub fn is_pi(&self) -> bool {
        *self == ControllerSpec::Pi
    }
    /// The name in a case file.
    pub fn as_str(self) -> &'static str {
        match self {
            ControllerSpec::Pi => "pi",
            ControllerSpec::SoftSpeed => "soft-speed",
            ControllerSpec::ZTorque => "z-torque",
        }
    }
}

/// `[top_drive.soft_speed]`: each key replaces one value of the published tuning,
/// which is computed from the string (ζ of the top section, its first torsional
/// resonance f_c) and I_TD.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoftSpeedSpec {
    /// Proportional gain k_p [N m s/rad]; default 4 ζ (R(f_c) = 0.6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp_nm_s_per_rad: Option<f64>,
    /// Integral gain k_i [N m/rad]; default (2π f_c)² I_TD, which cancels the
    /// top-drive inertia at f_c.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ki_nm_per_rad: Option<f64>,
    /// The frequency to absorb f_c \[Hz\]; default the string's first torsional
    /// resonance (the first peak of |Z_in|, `stickslip bode`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub absorb_frequency_hz: Option<f64>,
}

/// `[top_drive.z_torque]`: each key replaces one value of the published tuning.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZTorqueSpec {
    /// Proportional gain k_p [N m s/rad]; default 100 ζ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp_nm_s_per_rad: Option<f64>,
    /// Integral gain k_i [N m/rad]; default 5 I_TD (in 1/s² times kg m²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ki_nm_per_rad: Option<f64>,
    /// Impedance feedback gain Z [rad/s per N m]: the speed command is lowered by Z
    /// times the band-passed string-torque estimate; default 1/ζ (impedance matching).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feedback_rad_per_nm_s: Option<f64>,
    /// High-pass time constant t_hp of the band-pass \[s\]; default 10 (DrillPyze).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub highpass_s: Option<f64>,
    /// Low-pass time constant t_lp of the band-pass \[s\], 0 for none; default 0.001
    /// (DrillPyze).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lowpass_s: Option<f64>,
}

/// Whether the bit is on bottom.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BitStateSpec {
    /// Off bottom: no torque at the bit (the paper's case).
    #[default]
    OffBottom,
    /// On bottom: the bit-rock friction torque of `[bit]`.
    OnBottom,
}

/// `[bit]`: off bottom (default) or on bottom with a velocity-weakening bit-rock
/// friction, μ_b(ω) = μ_d + (μ_s − μ_d) exp(−|ω|/ω_v) (after Brett 1992), bit torque
/// μ_b W r; a bit turning at 0 holds any torque up to μ_s W r (docs/controllers.md).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BitSpec {
    /// `"off-bottom"` (default) or `"on-bottom"`.
    #[serde(default)]
    pub state: BitStateSpec,
    /// Weight on bit W \[N\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight_on_bit_n: Option<f64>,
    /// Bit radius r \[m\] (the torque arm of the bit friction).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// Static bit friction coefficient μ_s [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub static_coefficient: Option<f64>,
    /// Dynamic bit friction coefficient μ_d [-], at most μ_s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamic_coefficient: Option<f64>,
    /// Decay speed ω_v of the velocity weakening [rad/s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decay_speed_rad_s: Option<f64>,
}

impl BitSpec {
    /// Off bottom with no other key: left out when a case is written back.
    pub fn is_off_bottom(&self) -> bool {
        *self == BitSpec::default()
    }
}

fn default_inertia() -> f64 {
    2900.0
}
fn default_kp() -> f64 {
    38e3
}
fn default_ki() -> f64 {
    100e3
}
fn default_controller_period() -> f64 {
    0.01
}

impl Default for TopDriveSpec {
    fn default() -> Self {
        Self {
            inertia_kg_m2: default_inertia(),
            kp_nm_s_per_rad: default_kp(),
            ki_nm_per_rad: default_ki(),
            controller_period_s: default_controller_period(),
            setpoint_rpm: None,
            setpoint_schedule: None,
            setpoint_filter_s: None,
            max_torque_nm: None,
            controller: ControllerSpec::Pi,
            soft_speed: None,
            z_torque: None,
        }
    }
}

/// `[hoist]`: the travelling block, which moves the top of the string axially. The
/// block speed is downward positive (slacking off, running in, drilling ahead);
/// negative picks the string up (pulling out of hole). Or the block holds a hook
/// load and moves as it must (drilling at a constant weight on bit). Exactly one of
/// `block_speed_m_per_h`, `block_speed_schedule`, `hook_load_n` and
/// `hook_load_schedule`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoistSpec {
    /// Constant block speed, downward positive [m/h] (the nominal rate of
    /// penetration of drilling ahead is some 10 to 50 m/h; a pick-up at 0.1 m/s is
    /// −360 m/h).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub block_speed_m_per_h: Option<f64>,
    /// Piecewise-linear block speed, rows `[time s, m/h]` downward positive, held
    /// before the first and after the last row (as `top_drive.setpoint_schedule`):
    /// a sequence of operations, e.g. at rest, pick up, stop, slack off.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "rows::optional"
    )]
    pub block_speed_schedule: Option<Vec<[f64; 2]>>,
    /// Constant hook load the block holds \[N\] (0 or more): at the static off-bottom
    /// hook load of `analyze` a hanging string stays at rest; less slacks off weight
    /// onto the bit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hook_load_n: Option<f64>,
    /// Piecewise-linear hook load, rows `[time s, N]`, held before the first and
    /// after the last row (as `block_speed_schedule`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "rows::optional"
    )]
    pub hook_load_schedule: Option<Vec<[f64; 2]>>,
    /// Axial viscous damping rate k_a [1/s]: the axial speed decays as exp(−k_a t)
    /// with nothing else acting; default 0 (none; the wall friction still acts).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub axial_damping_per_s: f64,
    /// `"jsv19"`: solve the equations of the public code of Aarsnes & van de Wouw
    /// (J. Sound Vib. 2019) instead of the consistent model, to compare with it
    /// (docs/model.md §11): its bit, depth of cut and state at t = 0, the top speed
    /// prescribed at `top_drive.setpoint_rpm`, and `friction.viscous_damping_per_s`
    /// and `axial_damping_per_s` read as the code's k_t, k_a, which damp the speeds
    /// at twice those rates. Omitted: the consistent model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compatibility: Option<CompatibilitySpec>,
}

/// `[bha]`: a BHA lumped at the bit, below the lowest string section: a rigid body
/// whose mass the string carries and whose motion is the bit's.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BhaSpec {
    /// Mass M \[kg\]; its buoyed weight (steel of the lowest section's density) adds to
    /// the hook load and every static tension.
    pub mass_kg: f64,
    /// Polar moment of inertia I \[kg m²\].
    pub inertia_kg_m2: f64,
}

/// `hoist.compatibility`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CompatibilitySpec {
    /// The public code of Aarsnes & van de Wouw (2019), `Coupled/` folder.
    Jsv19,
}

/// `[bit_rock]`: a PDC bit drilling on bottom under Detournay's law (docs/model.md
/// §10). Every key defaults to the bit of the public code of Aarsnes & van de Wouw
/// (J. Sound Vib. 2019), after Richard, Germay & Detournay (J. Sound Vib. 2007).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BitRockSpec {
    /// Bit radius a \[m\]; default 0.108.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// Intrinsic specific energy ε of the rock \[Pa\]; default 60e6.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intrinsic_specific_energy_pa: Option<f64>,
    /// Ratio ζ of the vertical to the horizontal cutting force \[-\]; default 0.6.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cutting_force_ratio: Option<f64>,
    /// Contact stress σ on the wear flats \[Pa\]; default 60e6.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_stress_pa: Option<f64>,
    /// Wear-flat length l \[m\]; default 0.011.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wear_flat_length_m: Option<f64>,
    /// Bit geometry factor γ \[-\]; default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry_factor: Option<f64>,
    /// Friction coefficient μ of the wear-flat contact \[-\]; default 0.6.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_coefficient: Option<f64>,
    /// Number of blades N; default 4.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "whole::optional"
    )]
    pub blades: Option<u32>,
    /// Torque arm of the wear-flat contact: `"detournay"` (½ μ γ a, the default) or
    /// `"jsv19"` (μ γ a, the public code's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_arm: Option<ContactArmSpec>,
}

/// `bit_rock.contact_arm`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactArmSpec {
    /// ½ μ γ a (Detournay's E–S diagram).
    Detournay,
    /// μ γ a (the public JSV19 code).
    Jsv19,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The state at t = 0: at rest, with an optional locked-in torque.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Locked-in torque as a fraction of the break-off torque profile, in [−1, 1];
    /// 0 (default) is a string at rest with zero twist. The paper names unknown
    /// initial twist as a main cause of mismatch with field data (section 5.5).
    #[serde(default)]
    pub locked_torque_fraction: f64,
}

/// The numerical scheme for the transport of the Riemann invariants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SchemeSpec {
    /// The paper's first-order upwind scheme at a Courant number ≤ 1 (section 3.4).
    #[default]
    Upwind,
    /// Courant number exactly 1 in every section: each invariant moves one cell per
    /// step, no numerical diffusion. Section wave speeds are fitted to whole cells.
    Characteristic,
}

/// Run length, outputs and numerics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time \[s\].
    pub duration_s: f64,
    /// Trend sample period \[s\], a whole multiple of the controller period; default
    /// 0.01 (the reference run's and the paper's field data rate, 100 Hz).
    #[serde(default = "default_output_period")]
    pub output_period_s: f64,
    /// Number of cells along the string; default 500 (paper section 3.1).
    #[serde(default = "default_cells", deserialize_with = "whole::exact")]
    pub cells: usize,
    /// `"upwind"` (default, the paper's) or `"characteristic"`.
    #[serde(default)]
    pub scheme: SchemeSpec,
    /// Courant number for `upwind`, in (0, 1]; default 0.99 (reference code).
    #[serde(default = "default_courant")]
    pub courant: f64,
    /// Times \[s\] at which depth profiles of torque and speed are saved.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub profile_times_s: Vec<f64>,
}

fn default_output_period() -> f64 {
    0.01
}
fn default_cells() -> usize {
    500
}
fn default_courant() -> f64 {
    0.99
}

/// Rows of a fixed number of values (`[MD, inclination, azimuth]`, `[time, rpm]`):
/// serde's arrays take the first N values of a longer row and say nothing, so a row
/// of one value too many, a typo as likely as one too few, is refused as that is.
mod rows {
    use serde::de::{self, Deserialize, Deserializer, IgnoredAny, SeqAccess, Visitor};
    use std::fmt;

    /// One row of exactly `N` numbers.
    struct Exact<const N: usize>([f64; N]);

    struct RowVisitor<const N: usize>;

    impl<'de, const N: usize> Visitor<'de> for RowVisitor<N> {
        type Value = Exact<N>;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "an array of {N} numbers")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Exact<N>, A::Error> {
            let mut row = [0.0; N];
            for (i, slot) in row.iter_mut().enumerate() {
                *slot = seq
                    .next_element()?
                    .ok_or_else(|| de::Error::invalid_length(i, &self))?;
            }
            let mut n = N;
            while seq.next_element::<IgnoredAny>()?.is_some() {
                n += 1;
            }
            if n > N {
                return Err(de::Error::invalid_length(n, &self));
            }
            Ok(Exact(row))
        }
    }

    impl<'de, const N: usize> Deserialize<'de> for Exact<N> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_seq(RowVisitor::<N>)
        }
    }

    /// Rows of exactly `N` numbers each.
    pub fn exact<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<Vec<[f64; N]>, D::Error> {
        Ok(Vec::<Exact<N>>::deserialize(d)?
            .into_iter()
            .map(|r| r.0)
            .collect())
    }

    /// As [`exact`], for a key that may be left out.
    pub fn optional<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<Option<Vec<[f64; N]>>, D::Error> {
        exact(d).map(Some)
    }
}

/// A whole number, written as one (`1000`) or as a float without a fraction
/// (`1000.0`, `1e3`, what a Python `np.linspace` or a sweep range gives), as every
/// other number of a case may be; a fraction or a negative is refused as before.
mod whole {
    use serde::de::{self, Deserializer, Visitor};
    use std::fmt;
    use std::marker::PhantomData;

    struct WholeVisitor<T>(PhantomData<T>);

    impl<T: TryFrom<u64>> WholeVisitor<T> {
        fn of<E: de::Error>(self, v: u64) -> Result<T, E> {
            T::try_from(v).map_err(|_| E::invalid_value(de::Unexpected::Unsigned(v), &self))
        }
    }

    impl<T: TryFrom<u64>> Visitor<'_> for WholeVisitor<T> {
        type Value = T;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "a whole number")
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<T, E> {
            self.of(v)
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<T, E> {
            match u64::try_from(v) {
                Ok(v) => self.of(v),
                Err(_) => Err(E::invalid_value(de::Unexpected::Signed(v), &self)),
            }
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<T, E> {
            // Below 2^53 every whole float is exact.
            if v.fract() == 0.0 && (0.0..9.0e15).contains(&v) {
                self.of(v as u64)
            } else {
                Err(E::invalid_value(de::Unexpected::Float(v), &self))
            }
        }
    }

    /// A whole number.
    pub fn exact<'de, D: Deserializer<'de>, T: TryFrom<u64>>(d: D) -> Result<T, D::Error> {
        d.deserialize_any(WholeVisitor(PhantomData))
    }

    /// As [`exact`], for a key that may be left out.
    pub fn optional<'de, D: Deserializer<'de>, T: TryFrom<u64>>(
        d: D,
    ) -> Result<Option<T>, D::Error> {
        exact(d).map(Some)
    }
}
