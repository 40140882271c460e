//! The paper's analysis (docs/model.md §6): closed forms on straight strings, the
//! quadrature against a nested form on a curved well, and the predictions against
//! what the simulator does where the measured agreement is known.

use stickslip::analysis::{self, Warning};
use stickslip::friction::{GRAVITY_M_S2, integrate_piecewise};
use stickslip::spec::{CaseSpec, IntervalSpec, SectionSpec};
use stickslip::{Analysis, Case, Metrics, Regime, samples, simulate};

fn model(spec: &CaseSpec) -> stickslip::Model {
    Case::new(spec).unwrap().model
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// F_c = μ sin(inc) ρ g A r_o of the first section of a straight hole (eq. 6).
fn straight_fc(m: &stickslip::Model, section: usize, inc_deg: f64, mu: f64) -> f64 {
    let s = &m.string().sections()[section];
    mu * inc_deg.to_radians().sin()
        * s.density_kg_m3()
        * GRAVITY_M_S2
        * s.area_m2()
        * s.outer_radius_m()
}

#[test]
fn straight_string_break_off_torque_and_twist_closed_form() {
    let (length, inc, mu) = (3000.0, 50.0, 0.3);
    let m = model(&samples::uniform(length, inc, mu));
    let fc = straight_fc(&m, 0, inc, mu);
    let jg = m.string().sections()[0].torsional_stiffness();
    let a = Analysis::new(&m);
    // τ̄_m = F_c L, φ̄ = F_c L² / (2 J G).
    assert!(rel(a.break_off_torque_nm, fc * length) < 1e-12);
    assert!(rel(a.break_off_twist_rad, fc * length * length / (2.0 * jg)) < 1e-12);
    // τ̄(x) = F_c (L − x) along the profile.
    let p = &a.break_off_profile;
    assert_eq!(p.md_m.first(), Some(&0.0));
    assert_eq!(p.md_m.last(), Some(&length));
    for (x, t) in p.md_m.iter().zip(&p.torque_nm) {
        assert!((t - fc * (length - x)).abs() < 1e-9 * fc * length);
    }
}

/// A pipe above a heavier, stiffer section in a straight hole: each section's J G.
#[test]
fn two_section_twist_uses_each_sections_stiffness() {
    let (length, inc, mu, l2) = (2500.0, 60.0, 0.4, 300.0);
    let mut spec = samples::uniform(length, inc, mu);
    spec.string.push(SectionSpec {
        name: "collar".into(),
        length_m: Some(l2),
        od_m: 0.2032,
        id_m: Some(0.0714),
        ..spec.string[0].clone()
    });
    let m = model(&spec);
    let (f1, f2) = (straight_fc(&m, 0, inc, mu), straight_fc(&m, 1, inc, mu));
    let [k1, k2] = [0, 1].map(|i| m.string().sections()[i].torsional_stiffness());
    let l1 = length - l2;
    // τ̄ = f2 (L − x) in the collar, f2 l2 + f1 (l1 − x) above it.
    let tau_m = f1 * l1 + f2 * l2;
    let phi = (f2 * l2 * l1 + f1 * l1 * l1 / 2.0) / k1 + f2 * l2 * l2 / (2.0 * k2);
    let a = Analysis::new(&m);
    assert!(rel(a.break_off_torque_nm, tau_m) < 1e-12);
    assert!(rel(a.break_off_twist_rad, phi) < 1e-12);
    assert!(rel(analysis::break_off_torque_nm(&m, l1), f2 * l2) < 1e-12);
}

/// f_rat by depth interval: 0.8 above 2000 m, 0.5 below, on a straight string with
/// one F_c. Sliding torque τ̄_d(0) = F_c (0.8 · 2000 + 0.5 · 1000) = 2100 F_c, so
/// Δτ_m = 2 (3000 − 2100) F_c and the friction-weighted f_rat is 0.7; the sliding
/// twist is (F_c / J G) (0.8 · 2000²/2 + 0.5 (3000² − 2000²)/2).
#[test]
fn depth_varying_dynamic_ratio_integrates_the_friction_drop() {
    let (length, inc, mu) = (3000.0, 50.0, 0.3);
    let mut spec = samples::uniform(length, inc, mu);
    spec.friction.dynamic_ratio = 0.8;
    spec.friction.interval.push(IntervalSpec {
        from_md_m: 2000.0,
        to_md_m: 3000.0,
        static_coefficient: mu,
        dynamic_ratio: Some(0.5),
    });
    spec.top_drive.setpoint_rpm = Some(60.0);
    let m = model(&spec);
    let fc = straight_fc(&m, 0, inc, mu);
    let jg = m.string().sections()[0].torsional_stiffness();
    let a = Analysis::new(&m);
    assert!(rel(a.dynamic_ratio, 0.7) < 1e-12);
    assert!(rel(a.torque_amplitude_nm, 1800.0 * fc) < 1e-12);
    assert!(rel(a.min_torque_nm, 1200.0 * fc) < 1e-12);
    let sliding_twist = fc / jg * (0.8 * 2000.0_f64.powi(2) + 0.5 * (9e6 - 4e6)) / 2.0;
    let rebuild = 2.0 * (a.break_off_twist_rad - sliding_twist);
    assert!(rel(a.rebuild_twist_rad, rebuild) < 1e-12);
    assert!(rel(a.buildup_time_s.unwrap(), rebuild / (60.0 * stickslip::RPM)) < 1e-12);
}

/// On the curved Well A the swapped-order quadrature equals the nested form
/// ∫ τ̄(x)/(J G) dx with τ̄ itself a quadrature.
#[test]
fn twist_quadrature_equals_nested_form_on_curved_well() {
    let m = model(&samples::well_a());
    let breaks = m.friction_profile().breakpoints_m();
    let nested = integrate_piecewise(&breaks, 0.0, m.string().length_m(), |x| {
        analysis::break_off_torque_nm(&m, x) / m.string().section_at(x).torsional_stiffness()
    });
    let swapped = analysis::break_off_twist_rad(&m);
    println!("Well A twist: swapped {swapped:.9} rad, nested {nested:.9} rad");
    assert!(rel(swapped, nested) < 1e-9);
}

#[test]
fn amplitude_minimum_buildup_and_regime_follow_the_equations() {
    let m = model(&samples::well_b_reference());
    let a = Analysis::new(&m);
    let f = m.friction().dynamic_ratio();
    println!("{a:#?}");
    // The reference README: break-off torque ≈ 20.5 kN m for this case.
    assert!((a.break_off_torque_nm - 20.5e3).abs() < 0.05e3);
    assert!(
        rel(
            a.min_torque_nm,
            a.break_off_torque_nm * (1.0 - 2.0 * (1.0 - f))
        ) < 1e-12
    );
    assert!(
        rel(
            a.torque_amplitude_nm,
            2.0 * (1.0 - f) * a.break_off_torque_nm
        ) < 1e-12
    );
    let t_bu = 2.0 * (1.0 - f) * a.break_off_twist_rad / (40.0 * stickslip::RPM);
    assert!(rel(a.buildup_time_s.unwrap(), t_bu) < 1e-12);
    let t_fp = a.fundamental_period_s.unwrap();
    assert!(rel(a.predicted_period_s.unwrap(), t_bu + t_fp) < 1e-12);
    assert_eq!(a.regime, Regime::InertiaDominated);
    assert!(a.warnings.is_empty());

    // Slow rotation: the build-up outlasts the fundamental period.
    let mut slow = samples::well_b_reference();
    slow.top_drive.setpoint_rpm = Some(10.0);
    assert_eq!(Analysis::new(&model(&slow)).regime, Regime::StickDominated);
    // f_rat = 1: no drop from static to dynamic friction, no stick-slip.
    let mut equal = samples::well_b_reference();
    equal.friction.dynamic_ratio = 1.0;
    let a1 = Analysis::new(&model(&equal));
    assert_eq!(a1.regime, Regime::NoStickSlip);
    assert_eq!(a1.torque_amplitude_nm, 0.0);
    // f_rat < 0.5: negative motor torque expected.
    let mut low = samples::well_b_reference();
    low.friction.dynamic_ratio = 0.4;
    let a4 = Analysis::new(&model(&low));
    assert!(a4.min_torque_nm < 0.0);
    assert!(matches!(
        a4.warnings.as_slice(),
        [Warning::NegativeMotorTorque { .. }]
    ));
    // No rotation: no build-up time, no period.
    let mut still = samples::well_b_reference();
    still.top_drive.setpoint_rpm = Some(0.0);
    let a0 = Analysis::new(&model(&still));
    assert_eq!(a0.buildup_time_s, None);
    assert_eq!(a0.predicted_period_s, None);
    assert!(a0.warnings.contains(&Warning::NoRotation));
}

#[test]
fn values_in_another_unit_than_their_keys_are_warned_of_by_key() {
    // The paper's cases have none.
    for spec in [samples::well_a(), samples::well_b_reference()] {
        assert_eq!(analysis::unusual(&model(&spec)), vec![]);
    }
    // GPa typed as Pa, g/cm³ as kg/m³, the BHA's OD in inches: each is named.
    let mut odd = samples::well_b_reference();
    odd.string[0].shear_modulus_pa = 61.0;
    odd.string[1].density_kg_m3 = 7.85;
    let m = model(&odd);
    let shown: Vec<String> = analysis::unusual(&m)
        .iter()
        .map(|w| w.to_string())
        .collect();
    assert_eq!(shown.len(), 2, "{shown:?}");
    assert!(shown[0].starts_with("string[0].shear_modulus_pa = 61 lies far outside"));
    assert!(shown[1].starts_with("string[1].density_kg_m3 = 7.85 lies far outside"));
    assert!(
        Analysis::new(&m)
            .warnings
            .iter()
            .filter(|w| matches!(w, Warning::Unusual { .. }))
            .count()
            == 2
    );
}

/// Where the estimates hold (measured on the validation sweep, docs/validation.md):
/// Well A at 20 rpm, f_rat = 0.7, stick-dominated. The motor torque peaks at the
/// break-off torque (measured 0.7 % below), swings down to eq. 30's minimum
/// (measured 4.7 % below) with eq. 39's amplitude (measured 2.0 % above), and the
/// period comes out shorter than eq. 35, as the paper says (measured 0.72 of it).
#[test]
fn slow_well_a_torque_swing_matches_break_off_and_minimum() {
    let mut spec = samples::well_a();
    spec.top_drive.setpoint_rpm = Some(20.0);
    spec.simulation.duration_s = 180.0;
    let case = Case::new(&spec).unwrap();
    let a = Analysis::new(&case.model);
    let m = Metrics::new(&simulate(&case).unwrap().trend).unwrap();
    let period = m.period_s.unwrap();
    let t_p = a.predicted_period_s.unwrap();
    println!(
        "max {:.0} / {:.0} N m, min {:.0} / {:.0} N m, amplitude {:.0} / {:.0} N m, \
         period {period:.2} / {t_p:.2} s ({:.3}), regime {}",
        m.motor_torque_max_nm,
        a.break_off_torque_nm,
        m.motor_torque_min_nm,
        a.min_torque_nm,
        m.motor_torque_amplitude_nm,
        a.torque_amplitude_nm,
        period / t_p,
        a.regime
    );
    assert!(m.stick_slip);
    assert_eq!(a.regime, Regime::StickDominated);
    assert!(rel(m.motor_torque_max_nm, a.break_off_torque_nm) < 0.03);
    assert!(rel(m.motor_torque_min_nm, a.min_torque_nm) < 0.05);
    assert!(rel(m.motor_torque_amplitude_nm, a.torque_amplitude_nm) < 0.03);
    assert!((0.65..0.8).contains(&(period / t_p)));
}

/// With f_rat = 1 the string does not stick-slip, and what rings after the start-up
/// is the fundamental mode: its period (surface-torque autocorrelation) is t_fp
/// within 1 % (measured 0.2 %).
#[test]
fn without_stick_slip_the_string_rings_at_the_fundamental_period() {
    let mut spec = samples::well_a();
    spec.friction.dynamic_ratio = 1.0;
    let case = Case::new(&spec).unwrap();
    let a = Analysis::new(&case.model);
    let m = Metrics::new(&simulate(&case).unwrap().trend).unwrap();
    let (p, t_fp) = (
        m.period_autocorrelation_s.unwrap(),
        a.fundamental_period_s.unwrap(),
    );
    println!("ringing period {p:.3} s, t_fp {t_fp:.3} s");
    assert_eq!(a.regime, Regime::NoStickSlip);
    assert!(!m.stick_slip);
    assert!(rel(p, t_fp) < 0.01);
}
