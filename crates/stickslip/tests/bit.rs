//! The bit on bottom: velocity-weakening bit-rock friction with sticking as a
//! set-valued law at the boundary. A stuck bit holds any torque below μ_s W r and
//! breaks free at it; in steady rotation the surface torque is the off-bottom torque
//! plus μ_b(ω) W r; the energy the bit takes closes the balance.

use stickslip::spec::{BitSpec, BitStateSpec, CaseSpec};
use stickslip::{Case, RPM, Simulator, samples, simulate};

/// W = 100 kN, r = 0.108 m (an 8½" bit), μ_s = 0.6, μ_d = 0.4, ω_v = 2 rad/s:
/// μ_s W r = 6480 N m, μ_d W r = 4320 N m.
fn on_bottom() -> BitSpec {
    BitSpec {
        state: BitStateSpec::OnBottom,
        weight_on_bit_n: Some(100e3),
        radius_m: Some(0.108),
        static_coefficient: Some(0.6),
        dynamic_coefficient: Some(0.4),
        decay_speed_rad_s: Some(2.0),
    }
}

/// The reference Well B with no friction along the string and stronger damping
/// (k_t = 0.5 1/s, so that the string settles), wound up slowly at 2 rpm with the
/// motor torque limited to `limit_nm`.
fn slow_wind_up(limit_nm: f64) -> CaseSpec {
    let mut spec = samples::well_b_reference();
    spec.friction.static_coefficient = 0.0;
    spec.friction.viscous_damping_per_s = 0.5;
    spec.bit = on_bottom();
    spec.top_drive.setpoint_rpm = Some(2.0);
    spec.top_drive.max_torque_nm = Some(limit_nm);
    spec.simulation.cells = 500;
    spec.simulation.duration_s = 80.0;
    spec
}

#[test]
fn a_stuck_bit_holds_any_torque_below_mu_s_w_r_and_breaks_free_at_it() {
    let static_nm = 0.6 * 100e3 * 0.108;
    // With the motor torque limited, the stalled top drive swings on the wound string
    // (about ±8 % of the limit at the bit): the bit must hold all of it.
    for fraction in [0.5, 0.85] {
        let case = Case::new(&slow_wind_up(fraction * static_nm)).unwrap();
        let mut sim = Simulator::new(&case.model, &case.numerics);
        let (mut speed, mut torque) = (0.0f64, 0.0f64);
        for _ in 0..8000 {
            sim.advance_sample().unwrap();
            speed = speed.max(sim.state().bit_boundary_speed_rad_s.abs());
            torque = torque.max(sim.state().bit_torque_nm.abs());
        }
        println!(
            "limit {fraction} x mu_s W r: largest bit torque held {torque:.1} N m ({:.4} of \
             mu_s W r); largest bit speed {speed:e} rad/s",
            torque / static_nm
        );
        assert_eq!(speed, 0.0, "the bit moved");
        assert!(torque > fraction * static_nm && torque < static_nm);
    }
    // With more, it breaks free when the torque at the bit reaches mu_s W r.
    let case = Case::new(&slow_wind_up(1.2 * static_nm)).unwrap();
    let mut sim = Simulator::new(&case.model, &case.numerics);
    let mut held = 0.0;
    while sim.state().bit_boundary_speed_rad_s == 0.0 {
        held = sim.state().bit_torque_nm;
        sim.step();
        assert!(sim.time_s() < 80.0, "the bit never broke free");
    }
    println!(
        "limit 1.2 x mu_s W r: bit breaks free at t = {:.3} s holding {held:.2} N m ({:.5} of \
         mu_s W r)",
        sim.time_s(),
        held / static_nm
    );
    assert!(held <= static_nm && held > 0.999 * static_nm);
}

/// Mean surface torque over the last 10 s of a 60 s run at 120 rpm, with no drop from
/// static to dynamic friction along the string (f_rat = 1: no off-bottom stick-slip),
/// and the mean bit speed.
fn steady_torque(spec: &CaseSpec) -> (f64, f64) {
    let case = Case::new(spec).unwrap();
    let out = simulate(&case).unwrap();
    let t = &out.trend;
    let from = t.time_s.partition_point(|&x| x < 50.0);
    let n = (t.time_s.len() - from) as f64;
    let torque = t.surface_torque_nm[from..].iter().sum::<f64>() / n;
    let bit = t.bit_speed_rad_s[from..].iter().sum::<f64>() / n;
    (torque, bit)
}

#[test]
fn steady_on_bottom_torque_is_the_off_bottom_torque_plus_the_bit_torque() {
    let mut spec = samples::well_b_reference();
    spec.friction.dynamic_ratio = 1.0;
    spec.top_drive.setpoint_rpm = Some(120.0);
    spec.simulation.cells = 500;
    let (off, _) = steady_torque(&spec);
    spec.bit = on_bottom();
    let (on, bit_speed) = steady_torque(&spec);
    let case = Case::new(&spec).unwrap();
    let law = case.model.bit().friction().unwrap();
    let bit_nm = law.sliding_torque_nm(bit_speed);
    let dynamic_nm = 0.4 * 100e3 * 0.108;
    println!(
        "off bottom {off:.1} N m, on bottom {on:.1} N m: difference {:.1} N m; \
         mu_b(omega_bit = {:.2} rpm) W r = {bit_nm:.1} N m, mu_d W r = {dynamic_nm:.1} N m",
        on - off,
        bit_speed / RPM
    );
    assert!(((on - off) / bit_nm - 1.0).abs() < 0.002);
    assert!(((on - off) / dynamic_nm - 1.0).abs() < 0.005);
}

#[test]
fn energy_balance_closes_with_the_work_of_the_bit() {
    // Well B on bottom at 40 rpm with its along-string stick-slip: the bit sticks and
    // slips too.
    let mut spec = samples::well_b_reference();
    spec.bit = on_bottom();
    let case = Case::new(&spec).unwrap();
    let mut sim = Simulator::new(&case.model, &case.numerics);
    sim.track_energy();
    let e0 = sim.energy().total_j();
    for _ in 0..6000 {
        sim.advance_sample().unwrap();
    }
    let l = sim.ledger().unwrap();
    let stored = sim.energy().total_j() - e0;
    let residual = l.residual_j(stored);
    println!(
        "motor work {:.4e} J = stored {stored:.4e} + Coulomb {:.4e} + viscous {:.4e} + bit \
         {:.4e} + residual {residual:.3e} ({:.3} %)",
        l.motor_work_j,
        l.coulomb_j,
        l.viscous_j,
        l.bit_j,
        100.0 * residual / l.motor_work_j
    );
    assert!(l.bit_j > 0.1 * l.motor_work_j);
    assert!((residual / l.motor_work_j).abs() < 0.01);
}

#[test]
fn bit_keys_are_checked_with_their_names() {
    let mut spec = samples::well_b_reference();
    spec.bit = BitSpec {
        state: BitStateSpec::OffBottom,
        weight_on_bit_n: Some(1.0),
        ..BitSpec::default()
    };
    let e = Case::new(&spec).unwrap_err().to_string();
    assert!(e.starts_with("bit.weight_on_bit_n is given"), "{e}");
    spec.bit = BitSpec {
        radius_m: None,
        ..on_bottom()
    };
    let e = Case::new(&spec).unwrap_err().to_string();
    assert!(e.starts_with("bit.radius_m is required"), "{e}");
    spec.bit = BitSpec {
        dynamic_coefficient: Some(0.7),
        ..on_bottom()
    };
    let e = Case::new(&spec).unwrap_err().to_string();
    assert!(
        e.starts_with("bit.dynamic_coefficient = 0.7: must lie in [0, 0.6]"),
        "{e}"
    );
    spec.bit = BitSpec {
        decay_speed_rad_s: Some(0.01),
        ..on_bottom()
    };
    let e = Case::new(&spec).unwrap_err().to_string();
    assert!(e.starts_with("bit.decay_speed_rad_s = 0.01 rad/s"), "{e}");
}

/// Surface torque when a bit on bottom, wound up slowly at 5 rpm (below the threshold
/// speed: the string stays in the static regime), first moves, on `cells` cells.
fn surface_torque_when_the_bit_moves(cells: usize) -> f64 {
    let mut spec = samples::well_b_reference();
    spec.bit = on_bottom();
    spec.top_drive.setpoint_rpm = Some(5.0);
    spec.simulation.cells = cells;
    let case = Case::new(&spec).unwrap();
    let mut sim = Simulator::new(&case.model, &case.numerics);
    let mut max_before = 0.0f64;
    while sim.state().bit_boundary_speed_rad_s == 0.0 {
        max_before = max_before.max(sim.surface_torque_nm());
        sim.advance_sample().unwrap();
        assert!(sim.time_s() < 120.0, "the bit never broke free");
    }
    max_before
}

/// Physically the torque reaches the bit only once the whole string has been wound
/// free, so the bit moves at the string's break-off torque plus μ_s W r, the analysis'
/// break-off torque on bottom. The scheme lets torque diffuse into the stuck string
/// below the winding front (docs/numerics.md, torque relaxation in stuck regions), so
/// on a grid the bit moves earlier, and converges to that value at first order.
#[test]
fn slow_wind_up_frees_the_bit_towards_the_break_off_torque_plus_mu_s_w_r() {
    let mut spec = samples::well_b_reference();
    spec.bit = on_bottom();
    let case = Case::new(&spec).unwrap();
    let predicted = stickslip::Analysis::new(&case.model).break_off_torque_nm;
    let string = case.model.friction_profile().integral(0.0, 2500.0);
    assert!((predicted - string - 6480.0).abs() < 1e-6);
    let ratios: Vec<f64> = [2000, 4000]
        .iter()
        .map(|&n| surface_torque_when_the_bit_moves(n) / predicted)
        .collect();
    println!(
        "5 rpm on bottom: the bit moves at {:.4} (2000 cells), {:.4} (4000 cells) of the \
         break-off torque {predicted:.0} N m (string {string:.0} + bit 6480)",
        ratios[0], ratios[1]
    );
    assert!(ratios.iter().all(|r| *r < 1.0));
    assert!(1.0 - ratios[1] < 0.6 * (1.0 - ratios[0]));
    assert!(ratios[1] > 0.8);
}
