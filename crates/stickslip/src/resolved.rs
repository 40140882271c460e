//! What a case resolves to before any time step: the well, the sections with their
//! properties and cells, the break-off torque (paper eq. 27), the static loads, the
//! controller with its resolved gains (docs/controllers.md), the bit on bottom, the
//! grid and the snapshot times. `stickslip validate` prints it and `summary.json`
//! holds it under `resolved`.

use crate::friction::LoadFigures;
use crate::{Case, Grid};
use serde::Serialize;

/// What a case resolves to, before any time step.
#[derive(Debug, Clone, Serialize)]
pub struct Resolved {
    /// Well geometry.
    pub well: WellInfo,
    /// Sections, top to bit, with their lengths and properties.
    pub sections: Vec<SectionInfo>,
    /// String length \[m\] (= bit depth).
    pub string_length_m: f64,
    /// One-way travel time of a torsional wave from top drive to bit \[s\].
    pub travel_time_s: f64,
    /// Break-off torque τ̄(0) = ∫₀ᴸ F_c dx [N m] (paper eq. 27): the surface torque
    /// that frees the whole string from rest, bit off bottom; on bottom plus the bit's
    /// μ_s W r.
    pub break_off_torque_nm: f64,
    /// Static loads, bit off bottom: hook load, largest normal force and dogleg
    /// severity, rotating friction torque (docs/model.md §3).
    pub loads: LoadFigures,
    /// The top-drive controller with its resolved gains and filters.
    pub controller: ControllerInfo,
    /// The bit on bottom, if it is: its static and dynamic torque.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bit: Option<BitInfo>,
    /// The axial model of a case with `[hoist]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axial: Option<AxialInfo>,
    /// The computational grid (with `[hoist]` the coupled one: its time step keeps
    /// both Courant numbers within the one asked, and a cell-update counts both
    /// fields).
    pub grid: GridInfo,
    /// Times of the saved depth profiles \[s\].
    pub profile_times_s: Vec<f64>,
}

/// Well geometry figures.
#[derive(Debug, Clone, Serialize)]
pub struct WellInfo {
    /// Measured depth of the bit \[m\].
    pub bit_depth_m: f64,
    /// True vertical depth of the bit \[m\].
    pub bit_tvd_m: f64,
    /// Survey stations.
    pub stations: usize,
    /// Largest inclination along the string \[deg\].
    pub max_inclination_deg: f64,
}

/// One string section as resolved.
#[derive(Debug, Clone, Serialize)]
pub struct SectionInfo {
    /// Name.
    pub name: String,
    /// Top and bottom measured depth \[m\].
    pub top_md_m: f64,
    /// Bottom measured depth \[m\].
    pub bottom_md_m: f64,
    /// Length \[m\].
    pub length_m: f64,
    /// Outer diameter \[m\].
    pub od_m: f64,
    /// Polar moment J \[m⁴\].
    pub polar_moment_m4: f64,
    /// Steel area A \[m²\].
    pub area_m2: f64,
    /// Contact radius r_o \[m\].
    pub outer_radius_m: f64,
    /// Shear modulus G \[Pa\].
    pub shear_modulus_pa: f64,
    /// Density ρ \[kg/m³\].
    pub density_kg_m3: f64,
    /// Torsional wave speed √(G/ρ) \[m/s\].
    pub wave_speed_m_s: f64,
    /// Characteristic impedance J √(G ρ) [N m s/rad].
    pub impedance_nm_s_per_rad: f64,
    /// Cells on the grid.
    pub cells: usize,
    /// Cell size \[m\].
    pub dx_m: f64,
    /// Courant number c dt / dx.
    pub courant: f64,
}

/// The controller as resolved (docs/controllers.md).
#[derive(Debug, Clone, Serialize)]
pub struct ControllerInfo {
    /// `pi`, `soft-speed` or `z-torque`.
    pub name: &'static str,
    /// Impedance ζ of the top section [N m s/rad], what the tunings scale with.
    pub top_impedance_nm_s_per_rad: f64,
    /// The string's first torsional resonance \[Hz\] (`null`: none found).
    pub first_resonance_hz: Option<f64>,
    /// Proportional gain k_p [N m s/rad].
    pub kp_nm_s_per_rad: f64,
    /// Integral gain k_i [N m/rad].
    pub ki_nm_per_rad: f64,
    /// Soft-speed: the frequency absorbed \[Hz\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub absorb_frequency_hz: Option<f64>,
    /// Z-Torque: impedance feedback gain Z [rad/s per N m].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub feedback_rad_per_nm_s: Option<f64>,
    /// Z-Torque: high-pass time constant \[s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub highpass_s: Option<f64>,
    /// Z-Torque: low-pass time constant \[s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lowpass_s: Option<f64>,
    /// Reflection coefficient |R| at the first resonance.
    pub reflection_at_first_resonance: Option<f64>,
}

/// The bit on bottom as resolved.
#[derive(Debug, Clone, Serialize)]
pub struct BitInfo {
    /// Largest torque the bit holds at rest, μ_s W r [N m].
    pub static_torque_nm: f64,
    /// Torque of a fast-sliding bit, μ_d W r [N m].
    pub dynamic_torque_nm: f64,
    /// Steepest weakening (μ_s − μ_d) W r / ω_v [N m s/rad], below ζ of the lowest
    /// section.
    pub weakening_slope_nm_s_per_rad: f64,
    /// ζ of the lowest section [N m s/rad].
    pub bottom_impedance_nm_s_per_rad: f64,
}

impl ControllerInfo {
    /// The controller of `case`.
    pub fn of(case: &Case) -> Self {
        use crate::top_drive::Controller;
        let model = &case.model;
        let td = &model.top_drive;
        let response = crate::Response::new(model);
        let f1 = response.first_resonance_hz();
        let (absorb, z) = match td.controller {
            Controller::Pi => (None, None),
            Controller::SoftSpeed {
                absorb_frequency_hz,
            } => (Some(absorb_frequency_hz), None),
            Controller::ZTorque(z) => (None, Some(z)),
        };
        Self {
            name: td.controller.name(),
            top_impedance_nm_s_per_rad: model.string.sections()[0].impedance(),
            first_resonance_hz: f1,
            kp_nm_s_per_rad: td.kp_nm_s_per_rad,
            ki_nm_per_rad: td.ki_nm_per_rad,
            absorb_frequency_hz: absorb,
            feedback_rad_per_nm_s: z.map(|z| z.gain_rad_per_nm_s),
            highpass_s: z.map(|z| z.highpass_s),
            lowpass_s: z.map(|z| z.lowpass_s),
            reflection_at_first_resonance: f1.map(|f| response.reflection(f)),
        }
    }
}

/// The axial model as resolved (docs/model.md §9).
#[derive(Debug, Clone, Serialize)]
pub struct AxialInfo {
    /// Block speed, downward positive: the constant one, or the schedule's rows
    /// `[time s, m/h]`; absent when the block holds a hook load.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub block_speed_m_per_h: Option<Vec<[f64; 2]>>,
    /// The hook load the block holds: the constant one, or the schedule's rows
    /// `[time s, N]`; absent when the block moves at a prescribed speed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hook_load_n: Option<Vec<[f64; 2]>>,
    /// Axial damping rate k_a \[1/s\].
    pub damping_per_s: f64,
    /// Per section, top to bit.
    pub sections: Vec<AxialSectionInfo>,
    /// The bit drilling on bottom (`[bit_rock]`), if it does.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bit_rock: Option<BitRockInfo>,
    /// The JSV19 compatibility mode (`hoist.compatibility = "jsv19"`), if on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jsv19: Option<Jsv19Info>,
    /// A BHA lumped at the bit (`[bha]`), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bha: Option<BhaInfo>,
}

/// A BHA lumped at the bit, as resolved.
#[derive(Debug, Clone, Serialize)]
pub struct BhaInfo {
    /// Mass M \[kg\].
    pub mass_kg: f64,
    /// Polar inertia I \[kg m²\].
    pub inertia_kg_m2: f64,
    /// Its buoyed weight along the string at the bit \[N\]: the static tension there.
    pub weight_along_string_n: f64,
}

/// What the JSV19 compatibility mode resolves to ([`crate::jsv19`]).
#[derive(Debug, Clone, Serialize)]
pub struct Jsv19Info {
    /// Cells P_l of the depth-of-cut transport.
    pub depth_of_cut_cells: usize,
    /// The bit speed above which that transport is unstable, 2π/(N Δt P_l) [rad/s].
    pub stable_below_rad_s: f64,
    /// The bit's switching speeds: axial [m/s] and angular [rad/s].
    pub axial_threshold_m_s: f64,
    /// See `axial_threshold_m_s`.
    pub torsional_threshold_rad_s: f64,
}

/// What Detournay's law of a drilling bit resolves to (docs/model.md §10).
#[derive(Debug, Clone, Serialize)]
pub struct BitRockInfo {
    /// Cutting weight per metre of depth of cut K_a = a ζ ε \[N/m\].
    pub cutting_weight_n_per_m: f64,
    /// Cutting torque per metre of depth of cut K_t = ½ a² ε \[N m/m\].
    pub cutting_torque_nm_per_m: f64,
    /// Full wear-flat contact force W̄_f = a l σ \[N\].
    pub full_contact_force_n: f64,
    /// Torque arm of the contact force A_f \[m\].
    pub contact_arm_m: f64,
    /// Blades N.
    pub blades: u32,
    /// Steady drilling at the block speed and the setpoint of the end of the run
    /// (when both are positive): depth of cut per revolution \[m\], weight on bit \[N\]
    /// and torque on bit \[N m\], the closed form. With a hook load held, the block
    /// speed is the one of the force balance on the whole string (docs/model.md §9.1,
    /// without wall friction).
    pub steady: Option<SteadyDrilling>,
}

/// Steady drilling (docs/model.md §10).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SteadyDrilling {
    /// Rate of penetration, the block speed \[m/h\] (with a hook load held, that of
    /// the force balance).
    pub rop_m_per_h: f64,
    /// Rotary speed \[rpm\].
    pub rpm: f64,
    /// Depth of cut per revolution d₀ = 2π V/ω \[m\].
    pub depth_of_cut_m: f64,
    /// Weight on bit K_a d₀ + W̄_f \[N\].
    pub weight_on_bit_n: f64,
    /// Torque on bit K_t d₀ + A_f W̄_f \[N m\].
    pub torque_on_bit_nm: f64,
}

/// One section's axial figures.
#[derive(Debug, Clone, Serialize)]
pub struct AxialSectionInfo {
    /// Young's modulus E \[Pa\].
    pub youngs_modulus_pa: f64,
    /// Axial wave speed √(E/ρ) \[m/s\].
    pub wave_speed_m_s: f64,
    /// Axial impedance A √(E ρ) \[N s/m\].
    pub impedance_n_s_per_m: f64,
    /// Axial Courant number c_a dt / dx on the coupled grid.
    pub courant: f64,
}

/// Grid figures.
#[derive(Debug, Clone, Serialize)]
pub struct GridInfo {
    /// Cells along the string.
    pub cells: usize,
    /// Time step \[s\].
    pub dt_s: f64,
    /// Time steps per controller sample.
    pub steps_per_controller_sample: usize,
    /// Largest Courant number.
    pub max_courant: f64,
    /// Time steps for the whole run.
    pub steps: u64,
    /// Cell updates for the whole run (cells × steps).
    pub cell_updates: f64,
}

impl Resolved {
    /// Resolve `case` with the profile times `profile_times_s`.
    pub fn of(case: &Case, profile_times_s: &[f64]) -> Self {
        let model = &case.model;
        // With [hoist] the coupled grid.
        let grid = Grid::new(model, &crate::coupled::run_numerics(model, &case.numerics));
        let axial = model
            .axial()
            .map(|a| AxialInfo::of(model, a, &grid, case.run.duration_s()));
        let fields = if axial.is_some() { 2.0 } else { 1.0 };
        let well = &model.well;
        let length = model.string.length_m();
        let profile = model.friction_profile();
        let max_inc = well
            .stations()
            .iter()
            .filter(|s| s.md_m <= length)
            .map(|s| s.inclination_rad)
            .chain(std::iter::once(well.inclination_at(length)))
            .fold(0.0, f64::max);
        let sections = model
            .string
            .sections()
            .iter()
            .zip(&grid.sections)
            .map(|(s, g)| SectionInfo {
                name: s.name.clone(),
                top_md_m: s.top_md_m,
                bottom_md_m: s.bottom_md_m(),
                length_m: s.length_m,
                od_m: s.od_m,
                polar_moment_m4: s.polar_moment_m4,
                area_m2: s.area_m2,
                outer_radius_m: s.outer_radius_m,
                shear_modulus_pa: s.shear_modulus_pa,
                density_kg_m3: s.density_kg_m3,
                wave_speed_m_s: s.wave_speed_m_s(),
                impedance_nm_s_per_rad: s.impedance(),
                cells: g.cells,
                dx_m: g.dx_m,
                courant: g.courant,
            })
            .collect();
        let samples = (case.run.duration_s / model.top_drive.controller_period_s).round() as u64;
        let steps = samples * grid.substeps as u64;
        Self {
            well: WellInfo {
                bit_depth_m: well.bit_depth_m(),
                bit_tvd_m: well.point_at(well.bit_depth_m()).tvd_m,
                stations: well.stations().len(),
                max_inclination_deg: max_inc.to_degrees(),
            },
            sections,
            string_length_m: length,
            travel_time_s: model
                .string
                .sections()
                .iter()
                .map(|s| s.travel_time_s())
                .sum(),
            break_off_torque_nm: crate::analysis::break_off_torque_nm(model, 0.0),
            loads: profile.figures(),
            controller: ControllerInfo::of(case),
            bit: model.bit.friction().map(|f| BitInfo {
                static_torque_nm: f.static_torque_nm(),
                dynamic_torque_nm: f.dynamic_coefficient * f.weight_on_bit_n * f.radius_m,
                weakening_slope_nm_s_per_rad: f.weakening_slope_nm_s(),
                bottom_impedance_nm_s_per_rad: model.string.sections()
                    [model.string.sections().len() - 1]
                    .impedance(),
            }),
            grid: GridInfo {
                cells: grid.cells(),
                dt_s: grid.dt_s,
                steps_per_controller_sample: grid.substeps,
                max_courant: (axial.iter().flat_map(|a| &a.sections))
                    .map(|a| a.courant)
                    .fold(grid.max_courant(), f64::max),
                steps,
                cell_updates: fields * grid.cells() as f64 * steps as f64,
            },
            axial,
            profile_times_s: profile_times_s.to_vec(),
        }
    }
}

impl AxialInfo {
    fn of(model: &crate::Model, axial: &crate::Axial, grid: &Grid, run_s: f64) -> Self {
        use crate::coupled::TopBoundary;
        use crate::top_drive::Setpoint;
        let m_per_h = |v: f64| v * 3600.0;
        let rows = |s: &Setpoint, unit: f64| match s {
            Setpoint::Constant(v) => vec![[0.0, v * unit]],
            Setpoint::Schedule(rows) => rows.iter().map(|&(t, v)| [t, v * unit]).collect(),
        };
        let sections = model
            .string
            .sections()
            .iter()
            .zip(axial.youngs_modulus_pa())
            .zip(&grid.sections)
            .map(|((s, &e), g)| {
                let a = crate::coupled::AxialSection::new(s, e, grid.dt_s, g.dx_m);
                AxialSectionInfo {
                    youngs_modulus_pa: e,
                    wave_speed_m_s: a.wave_speed_m_s,
                    impedance_n_s_per_m: a.impedance_n_s_per_m,
                    courant: a.courant,
                }
            })
            .collect();
        let end_s = run_s;
        let bit_rock = axial.bit_rock().map(|law| {
            let w = model.top_drive.setpoint.at(end_s);
            let v = match axial.top() {
                TopBoundary::BlockSpeed(v) => v.at(end_s),
                TopBoundary::HookLoad(f) => {
                    steady_rop_under_hook_load_m_s(model, axial, law, f.at(end_s), w)
                }
            };
            BitRockInfo {
                cutting_weight_n_per_m: law.cutting_weight_per_m(),
                cutting_torque_nm_per_m: law.cutting_torque_per_m(),
                full_contact_force_n: law.full_contact_force_n(),
                contact_arm_m: law.contact_arm_m(),
                blades: law.blades(),
                steady: (v > 0.0 && w > 0.0).then(|| {
                    let (d, wob, tob) = law.steady(v, w);
                    SteadyDrilling {
                        rop_m_per_h: m_per_h(v),
                        rpm: crate::units::rpm(w),
                        depth_of_cut_m: d,
                        weight_on_bit_n: wob,
                        torque_on_bit_nm: tob,
                    }
                }),
            }
        });
        let jsv19 = (axial.compatibility() == crate::coupled::Compatibility::Jsv19)
            .then(|| crate::jsv19::requirements(model, axial).ok())
            .flatten()
            .map(|run| {
                let bit = crate::jsv19::Jsv19Bit::new(
                    run.law.blades(),
                    grid.dt_s,
                    run.omega0_rad_s,
                    run.rop_m_s,
                );
                Jsv19Info {
                    depth_of_cut_cells: bit.cells(),
                    stable_below_rad_s: bit.stable_below_rad_s(grid.dt_s),
                    axial_threshold_m_s: crate::jsv19::AXIAL_THRESHOLD_M_S,
                    torsional_threshold_rad_s: crate::jsv19::TORSIONAL_THRESHOLD_RAD_S,
                }
            });
        Self {
            block_speed_m_per_h: axial.block_speed().map(|v| rows(v, 3600.0)),
            hook_load_n: axial.hook_load().map(|f| rows(f, 1.0)),
            damping_per_s: axial.damping_per_s(),
            sections,
            bit_rock,
            jsv19,
            bha: axial.bha().map(|b| BhaInfo {
                mass_kg: b.mass_kg(),
                inertia_kg_m2: b.inertia_kg_m2(),
                weight_along_string_n: model.friction_profile().tension_n(model.string.length_m()),
            }),
        }
    }
}

/// The steady rate of penetration \[m/s\] of a bit drilling under `law` at `omega`
/// \[rad/s\] while the block holds the hook load `hook_load_n`: the force balance of
/// the whole string moving down at V, F_s(0) = F_hook + W + k_a Σ ρ A L V, with
/// W = K_a d₀ + W̄_f and d₀ = 2π V/ω (no wall friction), so
/// V = (F_s(0) − F_hook − W̄_f) / (2π K_a/ω + k_a Σ ρ A L); 0 or less when the weight
/// slacked off does not exceed the wear flats' contact force.
fn steady_rop_under_hook_load_m_s(
    model: &crate::Model,
    axial: &crate::Axial,
    law: &crate::bit_rock::BitRock,
    hook_load_n: f64,
    omega: f64,
) -> f64 {
    let mass_kg: f64 = (model.string.sections().iter())
        .map(|s| s.density_kg_m3 * s.area_m2 * s.length_m)
        .sum();
    let slacked_off = model.friction_profile().hook_load_n() - hook_load_n;
    (slacked_off - law.full_contact_force_n())
        / (std::f64::consts::TAU * law.cutting_weight_per_m() / omega
            + axial.damping_per_s() * mass_kg)
}
