//! The soft-string normal force (issue #6, docs/model.md §3; Johancsik et al. 1984):
//! buoyancy, effective tension and the dogleg of the minimum-curvature survey;
//! friction coefficients by depth interval; minimum-curvature positions against a
//! published test well; the off-bottom rotating torque at steady rotation.

use stickslip::friction::GRAVITY_M_S2;
use stickslip::spec::{CaseSpec, IntervalSpec, NormalForceSpec};
use stickslip::well::Well;
use stickslip::{Case, ModelError, RPM, Simulator, samples, simulate};

const MUD: f64 = 1200.0;
const STEEL: f64 = 7850.0;

fn soft_string(mut spec: CaseSpec, mud_kg_m3: f64) -> CaseSpec {
    spec.friction.normal_force = NormalForceSpec::SoftString;
    spec.well.mud_density_kg_m3 = Some(mud_kg_m3);
    spec
}

/// One uniform pipe (the paper's drill pipe) in a well of the given survey, bit at
/// the last station.
fn pipe_in(survey: Vec<[f64; 3]>) -> CaseSpec {
    let mut spec = samples::uniform(1000.0, 0.0, 0.3);
    spec.well.bit_depth_m = survey.last().unwrap()[0];
    spec.well.survey = survey;
    soft_string(spec, MUD)
}

fn pipe_area_m2() -> f64 {
    std::f64::consts::PI / 4.0 * (samples::PIPE_OD_M.powi(2) - samples::PIPE_ID_M.powi(2))
}

/// Buoyed weight of the pipe per metre, W_b = g A (ρ − ρ_mud).
fn pipe_buoyed_weight() -> f64 {
    GRAVITY_M_S2 * pipe_area_m2() * (STEEL - MUD)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn vertical_well_has_no_coulomb_friction() {
    let case = Case::new(&soft_string(samples::uniform(2000.0, 0.0, 0.3), MUD)).unwrap();
    let profile = case.model.friction_profile();
    for md in [0.0, 1.0, 500.0, 1234.5, 1999.0, 2000.0] {
        assert_eq!(profile.normal_force_per_m(md), 0.0, "F_N at {md} m");
    }
    assert_eq!(profile.integral(0.0, 2000.0), 0.0);
    let sim = Simulator::new(&case.model, &case.numerics);
    assert!(sim.grid().static_accel().iter().all(|&a| a == 0.0));
    // The hook load is the buoyed weight of the whole string.
    assert!(rel(profile.hook_load_n(), pipe_buoyed_weight() * 2000.0) < 1e-12);
    let figures = profile.figures();
    assert!(
        rel(
            figures.hook_load_n,
            figures.weight_in_air_n * (1.0 - MUD / STEEL)
        ) < 1e-12
    );
    assert_eq!(figures.max_normal_force_n_per_m, 0.0);
    assert_eq!(figures.rotating_friction_torque_nm, 0.0);
}

#[test]
fn load_figures_of_the_3d_sample() {
    let case = Case::new(&samples::well_3d_soft_string()).unwrap();
    let profile = case.model.friction_profile();
    let well = case.model.well();
    let f = profile.figures();
    println!("{f:?}");
    assert_eq!(f.normal_force, stickslip::friction::NormalForce::SoftString);
    assert_eq!(f.hook_load_n, profile.hook_load_n());
    // The build-and-turn arc from 1700 m is the sharpest: 2.6 deg/30 m.
    assert_eq!(f.max_dogleg_severity_md_m, 1700.0);
    assert!(
        rel(
            f.max_dogleg_severity_deg_per_30m,
            well.dogleg_severity_deg_per_30m_at(2000.0)
        ) < 1e-12
    );
    assert!((f.max_dogleg_severity_deg_per_30m - 2.6).abs() < 0.05);
    // The collars on the 65° tangent carry the largest normal force, W_b sin 65°.
    let collars = &case.model.string().sections()[1];
    let w_b = collars.buoyed_weight_per_m(MUD);
    assert!(f.max_normal_force_md_m >= collars.top_md_m());
    assert!(rel(f.max_normal_force_n_per_m, w_b * 65f64.to_radians().sin()) < 1e-9);
    let l = case.model.string().length_m();
    assert_eq!(
        f.rotating_friction_torque_nm,
        profile.dynamic_integral(0.0, l)
    );
}

#[test]
fn straight_inclined_string_is_eq6_with_buoyancy() {
    let inc = 35.0f64;
    let gravity = Case::new(&samples::uniform(2000.0, inc, 0.3)).unwrap();
    let soft = Case::new(&soft_string(samples::uniform(2000.0, inc, 0.3), MUD)).unwrap();
    let (pg, ps) = (
        gravity.model.friction_profile(),
        soft.model.friction_profile(),
    );
    let buoyancy = 1.0 - MUD / STEEL;
    for md in [0.0, 10.0, 999.0, 1500.0, 2000.0] {
        assert!(
            rel(
                ps.normal_force_per_m(md),
                buoyancy * pg.normal_force_per_m(md)
            ) < 1e-12
        );
        assert!(
            rel(
                ps.static_torque_per_m(md),
                buoyancy * pg.static_torque_per_m(md)
            ) < 1e-12
        );
        let tension = pipe_buoyed_weight() * inc.to_radians().cos() * (2000.0 - md);
        assert!((ps.tension_n(md) - tension).abs() < 1e-9 * tension.max(1.0));
    }
    let (bg, bs) = (pg.integral(0.0, 2000.0), ps.integral(0.0, 2000.0));
    println!("straight 35 deg, 2000 m: break-off gravity {bg:.1} N m, soft-string {bs:.1} N m");
    assert!(rel(bs, buoyancy * bg) < 1e-12);
}

#[test]
fn linear_mass_scales_weight_not_inertia() {
    let mut spec = soft_string(samples::uniform(2000.0, 35.0, 0.3), MUD);
    let base = Case::new(&spec).unwrap();
    let rho_a = STEEL * pipe_area_m2();
    spec.string[0].linear_mass_kg_per_m = Some(1.08 * rho_a);
    let heavy = Case::new(&spec).unwrap();
    let (pb, ph) = (
        base.model.friction_profile(),
        heavy.model.friction_profile(),
    );
    assert!(rel(ph.hook_load_n(), 1.08 * pb.hook_load_n()) < 1e-12);
    assert!(
        rel(
            ph.normal_force_per_m(700.0),
            1.08 * pb.normal_force_per_m(700.0)
        ) < 1e-12
    );
    let (sb, sh) = (
        &base.model.string().sections()[0],
        &heavy.model.string().sections()[0],
    );
    assert_eq!(sb.inertia_per_m(), sh.inertia_per_m());
}

/// Hold at 30°, build to 45° at 3°/30 m, hold, drop back to 30° at 3°/30 m, near the
/// bit where the tension is small. At the same inclination (37.5°) the build lowers
/// the normal force below the straight-hole value W_b sin(inc) and the drop raises it
/// above: F_N = |W_b sin(inc) − σ_e inc'| with inc' = ±κ.
#[test]
fn build_and_drop_of_same_curvature_move_the_normal_force_oppositely() {
    let case = Case::new(&pipe_in(vec![
        [0.0, 30.0, 0.0],
        [2600.0, 30.0, 0.0],
        [2750.0, 45.0, 0.0],
        [2850.0, 45.0, 0.0],
        [3000.0, 30.0, 0.0],
    ]))
    .unwrap();
    let well = case.model.well();
    let profile = case.model.friction_profile();
    let kappa = 3f64.to_radians() / 30.0;
    let w_b = pipe_buoyed_weight();
    let (build, drop) = (2675.0, 2925.0);
    for (md, sign) in [(build, 1.0), (drop, -1.0)] {
        assert!((well.inclination_at(md).to_degrees() - 37.5).abs() < 1e-9);
        assert!(rel(well.dogleg_severity_at(md), kappa) < 1e-12);
        assert!(rel(well.dogleg_severity_deg_per_30m_at(md), 3.0) < 1e-12);
        // The curvature vector points to the high side in the build, the low side in
        // the drop: inc' = k · e_inc with e_inc = ∂t/∂inc.
        let inc = 37.5f64.to_radians();
        let e_inc = [inc.cos(), 0.0, -inc.sin()];
        let k = well.curvature_at(md);
        let inc_rate: f64 = k.iter().zip(e_inc).map(|(a, b)| a * b).sum();
        assert!(rel(inc_rate, sign * kappa) < 1e-9);
        let expected = (w_b * inc.sin() - profile.tension_n(md) * sign * kappa).abs();
        assert!(rel(profile.normal_force_per_m(md), expected) < 1e-9);
    }
    let straight = w_b * 37.5f64.to_radians().sin();
    let (f_build, f_drop) = (
        profile.normal_force_per_m(build),
        profile.normal_force_per_m(drop),
    );
    println!("37.5 deg: straight {straight:.1} N/m, build {f_build:.1} N/m, drop {f_drop:.1} N/m");
    assert!(f_build < straight && straight < f_drop);
}

/// A 3-D arc with build and turn: hold at 30° north to 1000 m, then one
/// minimum-curvature arc to 60° east at 1600 m (the bit). Worked by hand at the top
/// of the arc (f = 0, tangent t₁):
///
/// ```text
/// t₁ = (sin 30°, 0, cos 30°),  t₂ = (0, sin 60°, cos 60°)
/// cos β = t₁·t₂ = cos 30° cos 60° = 0.4330127,  β = 1.1229639 rad (64.341°)
/// κ = β / 600 m = 1.8716065e-3 1/m,   dt/ds = κ (t₂ − cos β t₁) / sin β
///   = (−4.4954535e-4, 1.7981814e-3, 2.5954513e-4) 1/m
/// ΔTVD = 300 m · (2/β) tan(β/2) · (cos 30° + cos 60°) = 459.09849 m
/// W_b = 9.81 · 4.9761597e-3 m² · (7850 − 1200) = 324.62724 N/m
/// σ_e = W_b ΔTVD = 149 035.88 N
/// W_b (e_z − cos 30° t₁) = W_b (−0.4330127, 0, 0.25)
/// F_N = |σ_e dt/ds + W_b (e_z − cos 30° t₁)| = 359.53505 N/m
/// ```
///
/// against 162.31 N/m for the straight hole at 30°. docs/model.md §3's form with the build
/// and turn rates of the arc, F_N² = (W_b sin i − σ_e i')² + (σ_e sin i a')², is
/// checked along the arc with i' and a' from central differences of the path.
#[test]
fn hand_checked_3d_build_and_turn() {
    let case = Case::new(&pipe_in(vec![
        [0.0, 30.0, 0.0],
        [1000.0, 30.0, 0.0],
        [1600.0, 60.0, 90.0],
    ]))
    .unwrap();
    let well = case.model.well();
    let profile = case.model.friction_profile();
    let w_b = pipe_buoyed_weight();
    assert!(rel(w_b, 324.62724) < 1e-7);
    assert!(rel(well.dogleg_severity_at(1000.0), 1.8716065e-3) < 1e-7);
    let k = well.curvature_at(1000.0);
    for (got, hand) in k.iter().zip([-4.4954535e-4, 1.7981814e-3, 2.5954513e-4]) {
        assert!(rel(*got, hand) < 1e-7, "dt/ds {got} vs {hand}");
    }
    assert!(rel(profile.tension_n(1000.0), 149_035.88) < 1e-7);
    assert!(rel(profile.normal_force_per_m(1000.0), 359.53505) < 1e-7);
    let hook = 149_035.88 + w_b * 1000.0 * 30f64.to_radians().cos();
    assert!(rel(profile.hook_load_n(), hook) < 1e-7);

    let h = 1e-3;
    for md in [1050.0, 1200.0, 1300.0, 1450.0, 1590.0] {
        let p = well.point_at(md);
        let (lo, hi) = (well.point_at(md - h), well.point_at(md + h));
        let inc_rate = (hi.inclination_rad - lo.inclination_rad) / (2.0 * h);
        let azi_rate = (hi.azimuth_rad - lo.azimuth_rad) / (2.0 * h);
        let sigma = profile.tension_n(md);
        let (si, turn) = (
            p.inclination_rad.sin(),
            sigma * p.inclination_rad.sin() * azi_rate,
        );
        let model_md = ((w_b * si - sigma * inc_rate).powi(2) + turn.powi(2)).sqrt();
        let got = profile.normal_force_per_m(md);
        assert!(
            rel(got, model_md) < 1e-6,
            "{md} m: {got} vs docs/model.md {model_md}"
        );
        // Tension is the integral of W_b cos(inc), here by the trapezoid rule.
        let n = 4000;
        let dx = (1600.0 - md) / n as f64;
        let trapezoid: f64 = (0..=n)
            .map(|j| {
                let c = well.point_at(md + j as f64 * dx).inclination_rad.cos();
                if j == 0 || j == n { c / 2.0 } else { c }
            })
            .sum::<f64>()
            * dx
            * w_b;
        assert!(rel(sigma, trapezoid) < 1e-7);
    }
}

/// ISCWSA error-model test well #1 (Williamson, "Accuracy prediction for directional
/// measurement while drilling", SPE 67616, 2000; the ISCWSA MWD error-model example):
/// vertical to 1200 m, build 2°/30 m at 75° azimuth to 60° at 2100 m, hold to 5100 m,
/// build 3°/30 m to 90° at 5400 m, hold to 8000 m, surveyed every 30 m. Positions are
/// published to the millimetre (north, east, TVD at the listed stations).
#[test]
fn minimum_curvature_matches_iscwsa_test_well_1() {
    let mut survey = vec![];
    for j in 0..=266 {
        let md = 30.0 * j as f64;
        let inc = match md {
            md if md <= 1200.0 => 0.0,
            md if md <= 2100.0 => (md - 1200.0) / 30.0 * 2.0,
            md if md <= 5100.0 => 60.0,
            md if md <= 5400.0 => 60.0 + (md - 5100.0) / 30.0 * 3.0,
            _ => 90.0,
        };
        survey.push([md, inc, if md <= 1200.0 { 0.0 } else { 75.0 }]);
    }
    survey.push([8000.0, 90.0, 75.0]);
    let well = Well::new(&survey, 8000.0).unwrap();
    let published = [
        // MD, north, east, TVD [m]
        [1230.0, 0.136, 0.506, 1229.994],
        [1500.0, 13.415, 50.064, 1493.945],
        [2100.0, 111.219, 415.076, 1944.294],
        [3000.0, 312.949, 1167.941, 2394.294],
        [5100.0, 783.651, 2924.625, 3444.294],
        [5250.0, 819.416, 3058.103, 3501.533],
        [5400.0, 857.797, 3201.342, 3521.056],
        [8000.0, 1530.727, 5712.749, 3521.056],
    ];
    for [md, n, e, tvd] in published {
        let p = well.point_at(md);
        for (got, want) in [(p.north_m, n), (p.east_m, e), (p.tvd_m, tvd)] {
            assert!(
                (got - want).abs() <= 0.0005 + 1e-9,
                "ISCWSA #1 at {md} m: {got:.4} vs published {want:.3}"
            );
        }
    }
    // Between stations the arc is exact: a station every 30 m or none in a build.
    let sparse = Well::new(
        &[
            [0.0, 0.0, 0.0],
            [1200.0, 0.0, 75.0],
            [2100.0, 60.0, 75.0],
            [5100.0, 60.0, 75.0],
            [5400.0, 90.0, 75.0],
            [8000.0, 90.0, 75.0],
        ],
        8000.0,
    )
    .unwrap();
    for md in [1500.0, 5250.0, 8000.0] {
        let (a, b) = (well.point_at(md), sparse.point_at(md));
        assert!((a.north_m - b.north_m).abs() + (a.tvd_m - b.tvd_m).abs() < 1e-8);
    }
}

#[test]
fn friction_coefficients_follow_the_depth_intervals() {
    let case = Case::new(&samples::well_3d_soft_string()).unwrap();
    let friction = case.model.friction();
    assert_eq!(friction.coefficients_at(0.0), (0.2, 0.75));
    assert_eq!(friction.coefficients_at(1499.9), (0.2, 0.75));
    assert_eq!(friction.coefficients_at(1500.0), (0.3, 0.65));
    let profile = case.model.friction_profile();
    for md in [1000.0, 1499.0, 1501.0, 2500.0] {
        let (mu, f_rat) = friction.coefficients_at(md);
        let r_o = case.model.string().section_at(md).outer_radius_m();
        let f_c = profile.static_torque_per_m(md);
        assert!(rel(f_c, mu * r_o * profile.normal_force_per_m(md)) < 1e-15);
        assert!(rel(profile.dynamic_torque_per_m(md), f_rat * f_c) < 1e-15);
    }
    // The grid samples both per cell.
    let sim = Simulator::new(&case.model, &case.numerics);
    let g = sim.grid();
    for (j, &md) in g.cell_md_m().iter().enumerate() {
        if g.static_accel()[j] > 0.0 {
            let ratio = g.dynamic_accel()[j] / g.static_accel()[j];
            let want = if md < 1500.0 { 0.75 } else { 0.65 };
            assert!((ratio - want).abs() < 1e-12, "cell {j} at {md} m");
        }
    }
    // The dynamic integral weights each interval with its own ratio.
    let l = case.model.string().length_m();
    let expected = 0.75 * profile.integral(0.0, 1500.0) + 0.65 * profile.integral(1500.0, l);
    assert!(rel(profile.dynamic_integral(0.0, l), expected) < 1e-12);
}

/// Steady rotation at 150 rpm, above the threshold speed everywhere: every element
/// slides, so the surface torque is the sliding friction of the whole string plus
/// the viscous torque, τ(0) = ∫ f_rat F_c dx + k_t Σ J ρ ω L (with one f_rat, f_rat
/// times the soft-string break-off torque). The start-up transient decays as
/// exp(−k_t t/2), to 0.4 % by 110 s.
#[test]
fn off_bottom_rotating_torque_is_dynamic_break_off_plus_viscous() {
    let mut spec = samples::well_3d_soft_string();
    spec.top_drive.setpoint_rpm = Some(150.0);
    spec.simulation.duration_s = 120.0;
    spec.simulation.cells = 600;
    spec.friction.interval[0].dynamic_ratio = None;
    let case = Case::new(&spec).unwrap();
    let profile = case.model.friction_profile();
    let l = case.model.string().length_m();
    let omega = 150.0 * RPM;
    let viscous: f64 = case
        .model
        .string()
        .sections()
        .iter()
        .map(|s| {
            case.model.friction().viscous_damping_per_s() * s.inertia_per_m() * omega * s.length_m()
        })
        .sum();
    let sliding = profile.dynamic_integral(0.0, l);
    assert!(rel(sliding, 0.65 * profile.integral(0.0, l)) < 1e-12);
    let out = simulate(&case).unwrap();
    let tr = &out.trend;
    let tail: Vec<usize> = (0..tr.len()).filter(|&i| tr.time_s[i] >= 110.0).collect();
    let mean = tail.iter().map(|&i| tr.surface_torque_nm[i]).sum::<f64>() / tail.len() as f64;
    let slowest_bit = tail
        .iter()
        .map(|&i| tr.bit_speed_rad_s[i])
        .fold(f64::INFINITY, f64::min);
    let expected = sliding + viscous;
    println!(
        "150 rpm: surface torque {mean:.1} N m; f_rat x break-off {sliding:.1} + viscous \
         {viscous:.1} = {expected:.1} N m ({:+.3} %); slowest bit {:.1} rpm",
        (mean / expected - 1.0) * 100.0,
        slowest_bit / RPM
    );
    assert!(slowest_bit > 0.98 * omega, "not in steady rotation");
    assert!(rel(mean, expected) < 5e-4);
}

/// Well B (the authors' reference case) with mud of 1200 kg/m³: eq. 6 against the
/// soft-string break-off torque, and the off-bottom hook load. Pinned figures.
#[test]
fn well_b_break_off_gravity_and_soft_string() {
    let gravity = Case::new(&samples::well_b_reference()).unwrap();
    let soft = Case::new(&soft_string(samples::well_b_reference(), MUD)).unwrap();
    let l = gravity.model.string().length_m();
    let bg = gravity.model.friction_profile().integral(0.0, l);
    let ps = soft.model.friction_profile();
    let bs = ps.integral(0.0, l);
    let hook = ps.hook_load_n();
    println!(
        "Well B 2500 m: break-off gravity (eq. 6) {bg:.0} N m, soft-string (mud 1200) {bs:.3} N m \
         ({:+.1} %); hook load {:.4} kN",
        (bs / bg - 1.0) * 100.0,
        hook / 1e3
    );
    assert!(rel(bg, 20_536.29) < 1e-6);
    assert!(rel(bs, 19_791.66) < 1e-6);
    assert!(rel(hook, 754_794.9) < 1e-6);
}

#[test]
fn invalid_soft_string_inputs_name_the_key() {
    let mut spec = samples::well_3d_soft_string();
    spec.well.mud_density_kg_m3 = None;
    assert_eq!(
        Case::new(&spec),
        Err(ModelError::MissingMudDensity {
            key: "well.mud_density_kg_m3".into()
        })
    );

    let mut spec = samples::well_3d_soft_string();
    spec.well.mud_density_kg_m3 = Some(8000.0);
    assert!(matches!(
        Case::new(&spec),
        Err(ModelError::MudTooDense { ref key, ref section, .. })
            if key == "well.mud_density_kg_m3" && section == "string[0]"
    ));

    let mut spec = samples::well_3d_soft_string();
    spec.well.mud_density_kg_m3 = Some(-1.0);
    assert!(matches!(
        Case::new(&spec),
        Err(ModelError::Negative { ref key, .. }) if key == "well.mud_density_kg_m3"
    ));

    let interval = |from_md_m: f64, to_md_m: f64| IntervalSpec {
        from_md_m,
        to_md_m,
        static_coefficient: 0.25,
        dynamic_ratio: None,
    };
    let mut spec = samples::well_3d_soft_string();
    spec.friction.interval.push(interval(1400.0, 2000.0));
    assert!(matches!(
        Case::new(&spec),
        Err(ModelError::IntervalsOverlap { ref key, ref other, overlap_from_m, overlap_to_m })
            if key == "friction.interval[1]" && other == "friction.interval[0]"
                && overlap_from_m == 1400.0 && overlap_to_m == 1500.0
    ));
    // Touching intervals are fine.
    let mut spec = samples::well_3d_soft_string();
    spec.friction.interval.push(interval(1500.0, 3000.0));
    assert!(Case::new(&spec).is_ok());

    let mut spec = samples::well_3d_soft_string();
    spec.friction.interval.push(interval(2000.0, 1800.0));
    assert!(matches!(
        Case::new(&spec),
        Err(ModelError::EmptyInterval { ref key, .. }) if key == "friction.interval[1]"
    ));
    let mut spec = samples::well_3d_soft_string();
    spec.friction.interval.push(interval(2000.0, 3500.0));
    assert!(matches!(
        Case::new(&spec),
        Err(ModelError::IntervalOutsideWell { survey_end_md_m, .. }) if survey_end_md_m == 3000.0
    ));
    let mut spec = samples::well_3d_soft_string();
    spec.friction.interval[0].dynamic_ratio = Some(1.5);
    assert!(matches!(
        Case::new(&spec),
        Err(ModelError::OutOfRange { ref key, .. }) if key == "friction.interval[0].dynamic_ratio"
    ));
    let mut spec = samples::well_3d_soft_string();
    spec.string[0].linear_mass_kg_per_m = Some(0.0);
    assert!(matches!(
        Case::new(&spec),
        Err(ModelError::NonPositive { ref key, .. }) if key == "string[0].linear_mass_kg_per_m"
    ));
    let e = ModelError::MissingMudDensity {
        key: "well.mud_density_kg_m3".into(),
    }
    .to_string();
    assert!(e.contains("well.mud_density_kg_m3") && e.contains("soft-string"));
}
