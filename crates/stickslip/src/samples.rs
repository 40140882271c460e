//! Reference problems shipped with the library, shared by tests, benchmarks and docs.
//!
//! * [`well_b_reference`]: the authors' reference run (Well B, bit at 2500 m,
//!   40 rpm start-up), written as the physically equivalent case of docs/model.md §8;
//!   identical to `examples/well-b-reference.toml`.
//! * [`well_a`]: the paper's synthetic Well A (Fig. 4): vertical to 1500 m, build
//!   3°/30 m to 60°, hold to 2500 m; μ = 0.5, f_rat = 0.7, 60 rpm; the BHA of the
//!   reference code's synthetic case, as one length-averaged section.
//! * [`uniform`]: one uniform pipe in a straight inclined hole, for analytic checks.
//! * [`well_3d_soft_string`]: a 3-D well (kick-off, build, hold, build and turn) with
//!   the soft-string normal force, mud, tool-joint mass and a cased interval above
//!   the shoe; identical to `examples/well-3d-soft-string.toml`.

use crate::spec::*;
use std::f64::consts::PI;

/// Drill-pipe OD and ID of the paper's wells \[m\] (5¾" pipe of the reference code).
pub const PIPE_OD_M: f64 = 0.146529;
/// Drill-pipe ID \[m\].
pub const PIPE_ID_M: f64 = 0.123024;

/// The paper's start-up: the default top drive and controller, the setpoint filtered
/// to `rpm` with T_f = 1 s.
fn start_up(rpm: f64) -> TopDriveSpec {
    TopDriveSpec {
        setpoint_rpm: Some(rpm),
        setpoint_filter_s: Some(1.0),
        ..TopDriveSpec::default()
    }
}

/// The reference code's numerics (upwind at Courant 0.99, 100 Hz trend) for a run of
/// `duration_s` on `cells` cells.
fn upwind_run(duration_s: f64, cells: usize) -> SimulationSpec {
    SimulationSpec {
        duration_s,
        output_period_s: 0.01,
        cells,
        scheme: SchemeSpec::Upwind,
        courant: 0.99,
        profile_times_s: vec![],
    }
}

fn pipe(name: &str, length_m: Option<f64>) -> SectionSpec {
    SectionSpec {
        name: name.into(),
        length_m,
        od_m: PIPE_OD_M,
        id_m: Some(PIPE_ID_M),
        shear_modulus_pa: 61e9,
        density_kg_m3: 7850.0,
        polar_moment_m4: None,
        area_m2: None,
        outer_radius_m: None,
        linear_mass_kg_per_m: None,
        youngs_modulus_pa: None,
    }
}

/// A BHA given as components (length, OD, ID), written as the reference code's one
/// length-averaged section, with the collar modulus G_c folded into an equivalent
/// section at the pipe modulus G_p (docs/model.md §8.1): J' = J G_c/G_p, A' = A G_c/G_p.
pub fn averaged_bha(name: &str, parts: &[(f64, f64, f64)], g_collar_pa: f64) -> SectionSpec {
    let g_pipe = 61e9;
    let length: f64 = parts.iter().map(|p| p.0).sum();
    let avg = |f: &dyn Fn(f64, f64) -> f64| {
        parts.iter().map(|&(l, od, id)| l * f(od, id)).sum::<f64>() / length
    };
    let j = avg(&|od, id| PI * (od.powi(4) - id.powi(4)) / 32.0);
    let a = avg(&|od, id| PI * (od * od - id * id) / 4.0);
    let r = avg(&|od, _| od / 2.0);
    SectionSpec {
        name: name.into(),
        length_m: Some(length),
        od_m: 2.0 * r,
        id_m: None,
        shear_modulus_pa: g_pipe,
        density_kg_m3: 7850.0,
        polar_moment_m4: Some(j * g_collar_pa / g_pipe),
        area_m2: Some(a * g_collar_pa / g_pipe),
        outer_radius_m: Some(r),
        linear_mass_kg_per_m: None,
        youngs_modulus_pa: None,
    }
}

/// The authors' reference case (see `examples/well-b-reference.toml`).
pub fn well_b_reference() -> CaseSpec {
    CaseSpec {
        title: "Well B, bit at 2500 m, 40 rpm start-up (authors' reference case)".into(),
        well: WellSpec {
            bit_depth_m: 2500.0,
            survey: vec![
                [0.0, 0.0, 0.0],
                [500.0, 0.0, 0.0],
                [1600.0, 60.0, 0.0],
                [4000.0, 60.0, 0.0],
            ],
            survey_file: None,
            mud_density_kg_m3: None,
        },
        string: vec![
            pipe("drill pipe", None),
            SectionSpec {
                name: "BHA (length-averaged, as in the reference code)".into(),
                length_m: Some(230.0),
                od_m: 0.19425788212135248,
                id_m: None,
                shear_modulus_pa: 61e9,
                density_kg_m3: 7850.0,
                polar_moment_m4: Some(0.0005169666634679985),
                area_m2: Some(0.02511532174851608),
                outer_radius_m: Some(0.09712894106067624),
                linear_mass_kg_per_m: None,
                youngs_modulus_pa: None,
            },
        ],
        friction: FrictionSpec {
            normal_force: NormalForceSpec::Gravity,
            static_coefficient: 0.3,
            dynamic_ratio: 0.65,
            interval: vec![],
            threshold_speed_rad_s: 1.5,
            viscous_damping_per_s: 0.08333333333333333,
        },
        top_drive: start_up(40.0),
        bit: BitSpec::default(),
        hoist: None,
        bit_rock: None,
        bha: None,
        initial: InitialSpec::default(),
        simulation: upwind_run(60.0, 1000),
    }
}

/// The synthetic Well A of the paper (Fig. 4), with the reference code's synthetic BHA
/// (six components, 230 m; docs/model.md §8) and physical damping k_t = 0.1 1/s.
pub fn well_a() -> CaseSpec {
    let bha = averaged_bha(
        "BHA (length-averaged)",
        &[
            (19.080, 0.150167, 0.096799),
            (10.240, 0.206375, 0.076200),
            (57.240, 0.150167, 0.096799),
            (9.750, 0.206248, 0.069850),
            (95.400, 0.150167, 0.096799),
            (38.750, 0.222392, 0.095964),
        ],
        67e9,
    );
    CaseSpec {
        title: "Well A (paper Fig. 4): 60 deg tangent to 2500 m, 60 rpm start-up".into(),
        well: WellSpec {
            bit_depth_m: 2500.0,
            survey: vec![
                [0.0, 0.0, 0.0],
                [1500.0, 0.0, 0.0],
                [2100.0, 60.0, 0.0],
                [2500.0, 60.0, 0.0],
            ],
            survey_file: None,
            mud_density_kg_m3: None,
        },
        string: vec![pipe("drill pipe", None), bha],
        friction: FrictionSpec {
            normal_force: NormalForceSpec::Gravity,
            static_coefficient: 0.5,
            dynamic_ratio: 0.7,
            interval: vec![],
            threshold_speed_rad_s: 1.0,
            viscous_damping_per_s: 0.1,
        },
        top_drive: start_up(60.0),
        bit: BitSpec::default(),
        hoist: None,
        bit_rock: None,
        bha: None,
        initial: InitialSpec::default(),
        simulation: upwind_run(60.0, 1000),
    }
}

/// One uniform drill pipe of length `length_m` in a straight hole at
/// `inclination_deg`, frictionless unless `mu > 0`, no damping.
pub fn uniform(length_m: f64, inclination_deg: f64, mu: f64) -> CaseSpec {
    CaseSpec {
        title: format!("uniform pipe, {length_m} m at {inclination_deg} deg"),
        well: WellSpec {
            bit_depth_m: length_m,
            survey: vec![
                [0.0, inclination_deg, 0.0],
                [length_m, inclination_deg, 0.0],
            ],
            survey_file: None,
            mud_density_kg_m3: None,
        },
        string: vec![pipe("drill pipe", None)],
        friction: FrictionSpec {
            normal_force: NormalForceSpec::Gravity,
            static_coefficient: mu,
            dynamic_ratio: 1.0,
            interval: vec![],
            threshold_speed_rad_s: 0.1,
            viscous_damping_per_s: 0.0,
        },
        top_drive: TopDriveSpec {
            setpoint_rpm: Some(0.0),
            ..TopDriveSpec::default()
        },
        bit: BitSpec::default(),
        hoist: None,
        bit_rock: None,
        bha: None,
        initial: InitialSpec::default(),
        simulation: upwind_run(10.0, 500),
    }
}

/// A 3-D well for the soft-string normal force (docs/model.md §3): vertical to 600 m,
/// kick-off and build to 40° at 30° azimuth by 1100 m (2.4°/30 m), hold to 1700 m,
/// build and turn to 65° at 90° azimuth by 2300 m (about 3.2°/30 m), hold to the bit at
/// 3000 m. Mud 1200 kg/m³; 9⅝" casing shoe at 1500 m, with μ = 0.20 and f_rat = 0.75
/// inside the casing and μ = 0.30, f_rat = 0.65 in open hole below. The drill pipe
/// (the paper's 5¾" pipe) weighs 42 kg/m with its tool joints against 39.1 kg/m for
/// ρ A; 200 m of 6½" × 2.8125" collars. 60 rpm start-up, k_t = 0.1 1/s.
pub fn well_3d_soft_string() -> CaseSpec {
    CaseSpec {
        title: "3-D well, soft-string normal force, cased to 1500 m, 60 rpm start-up".into(),
        well: WellSpec {
            bit_depth_m: 3000.0,
            survey: vec![
                [0.0, 0.0, 0.0],
                [600.0, 0.0, 0.0],
                [1100.0, 40.0, 30.0],
                [1700.0, 40.0, 30.0],
                [2300.0, 65.0, 90.0],
                [3000.0, 65.0, 90.0],
            ],
            survey_file: None,
            mud_density_kg_m3: Some(1200.0),
        },
        string: vec![
            SectionSpec {
                linear_mass_kg_per_m: Some(42.0),
                ..pipe("drill pipe with tool joints", None)
            },
            SectionSpec {
                name: "drill collars 6 1/2 x 2 13/16".into(),
                length_m: Some(200.0),
                od_m: 0.1651,
                id_m: Some(0.0714375),
                shear_modulus_pa: 61e9,
                density_kg_m3: 7850.0,
                polar_moment_m4: None,
                area_m2: None,
                outer_radius_m: None,
                linear_mass_kg_per_m: None,
                youngs_modulus_pa: None,
            },
        ],
        friction: FrictionSpec {
            normal_force: NormalForceSpec::SoftString,
            static_coefficient: 0.3,
            dynamic_ratio: 0.65,
            interval: vec![IntervalSpec {
                from_md_m: 0.0,
                to_md_m: 1500.0,
                static_coefficient: 0.2,
                dynamic_ratio: Some(0.75),
            }],
            threshold_speed_rad_s: 1.0,
            viscous_damping_per_s: 0.1,
        },
        top_drive: start_up(60.0),
        bit: BitSpec::default(),
        hoist: None,
        bit_rock: None,
        bha: None,
        initial: InitialSpec::default(),
        simulation: upwind_run(60.0, 1000),
    }
}
