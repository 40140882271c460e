//! Physics checks of the model and its two schemes: wave travel, energy, interface
//! reflection, energy balance of a stick-slip run, break-off, the Fig. 10 bifurcation
//! and the order of accuracy.

use stickslip::spec::{CaseSpec, SchemeSpec};
use stickslip::{Case, RPM, Simulator, samples, simulate};

/// Hold the top still: a top drive of enormous inertia and no controller.
fn hold_top(spec: &mut CaseSpec) {
    spec.top_drive.inertia_kg_m2 = 1e30;
    spec.top_drive.kp_nm_s_per_rad = 0.0;
    spec.top_drive.ki_nm_per_rad = 0.0;
}

/// A frictionless, undamped uniform pipe with the top held still (a top drive of
/// enormous inertia and no controller), for wave tests.
fn free_pipe(length_m: f64, cells: usize, scheme: SchemeSpec, courant: f64) -> Case {
    let mut spec = samples::uniform(length_m, 30.0, 0.0);
    hold_top(&mut spec);
    spec.simulation.cells = cells;
    spec.simulation.scheme = scheme;
    spec.simulation.courant = courant;
    Case::new(&spec).unwrap()
}

/// A smooth downgoing pulse ω = g(x), τ = ζ g(x) (α = 2g, β = 0) centred at `x0_m`.
fn launch_pulse(sim: &mut Simulator, x0_m: f64, width_m: f64) {
    let md = sim.grid().cell_md_m.clone();
    let z: Vec<f64> = (0..md.len())
        .map(|j| sim.grid().section_of(j).impedance)
        .collect();
    let g: Vec<f64> = md
        .iter()
        .map(|x| (-((x - x0_m) / width_m).powi(2)).exp())
        .collect();
    let torque: Vec<f64> = g.iter().zip(&z).map(|(g, z)| g * z).collect();
    sim.set_profiles(&g, &torque);
}

#[test]
fn pulse_returns_to_the_top_after_two_transit_times() {
    let length = 2000.0;
    for scheme in [SchemeSpec::Characteristic, SchemeSpec::Upwind] {
        let case = free_pipe(length, 800, scheme, 0.9);
        let mut sim = Simulator::new(&case.model, &case.numerics);
        let x0 = 150.0;
        launch_pulse(&mut sim, x0, 30.0);
        let c = case.model.string.sections()[0].wave_speed_m_s();
        // Surface torque peaks when the reflected pulse arrives back at the top.
        let (mut t_peak, mut peak) = (0.0, 0.0);
        while sim.time_s() < 2.2 * length / c {
            sim.step();
            let tau = sim.surface_torque_nm().abs();
            if sim.time_s() > length / c && tau > peak {
                peak = tau;
                t_peak = sim.time_s();
            }
        }
        let expected = (2.0 * length - x0) / c;
        println!("{scheme:?}: pulse back at the top at {t_peak:.5} s, expected {expected:.5} s");
        assert!(
            (t_peak - expected).abs() < 3.0 * sim.grid().dt_s,
            "{scheme:?}: {t_peak} vs {expected}"
        );
    }
}

#[test]
fn frictionless_energy_is_conserved_exactly_by_characteristic_and_decays_under_upwind() {
    let length = 1000.0;
    let case = free_pipe(length, 400, SchemeSpec::Characteristic, 1.0);
    let mut sim = Simulator::new(&case.model, &case.numerics);
    launch_pulse(&mut sim, 300.0, 40.0);
    let e0 = sim.energy().total_j();
    let mut worst: f64 = 0.0;
    for _ in 0..5000 {
        sim.step();
        worst = worst.max((sim.energy().total_j() / e0 - 1.0).abs());
    }
    println!("characteristic: worst relative energy change {worst:.2e} over 5000 steps");
    assert!(worst < 1e-12, "characteristic energy drift {worst:e}");

    // Upwind at Courant < 1 only loses energy (numerical diffusion), less on finer grids.
    let mut losses = vec![];
    for cells in [200, 400, 800] {
        let case = free_pipe(length, cells, SchemeSpec::Upwind, 0.8);
        let mut sim = Simulator::new(&case.model, &case.numerics);
        launch_pulse(&mut sim, 300.0, 40.0);
        let e0 = sim.energy().total_j();
        let mut last = e0;
        while sim.time_s() < 1.0 {
            sim.step();
            let e = sim.energy().total_j();
            assert!(e <= last * (1.0 + 1e-12), "upwind energy grew");
            last = e;
        }
        losses.push(1.0 - last / e0);
    }
    println!("upwind, courant 0.8, energy lost in 1 s at 200/400/800 cells: {losses:?}");
    assert!(losses[0] > losses[1] && losses[1] > losses[2] && losses[2] > 0.0);
}

#[test]
fn pipe_collar_interface_reflects_and_transmits_by_the_impedance_ratio() {
    // Pipe over a collar of four times the polar moment, same steel: Z = J_c/J_p.
    let mut spec = samples::uniform(2000.0, 30.0, 0.0);
    let mut collar = spec.string[0].clone();
    collar.name = "collar".into();
    collar.length_m = Some(1000.0);
    collar.id_m = None;
    collar.polar_moment_m4 =
        Some(4.0 * std::f64::consts::PI / 32.0 * (0.146529f64.powi(4) - 0.123024f64.powi(4)));
    collar.area_m2 = Some(0.01);
    spec.string.push(collar);
    hold_top(&mut spec);
    spec.simulation.cells = 1000;
    spec.simulation.scheme = SchemeSpec::Characteristic;
    let case = Case::new(&spec).unwrap();
    let z_ratio = {
        let s = case.model.string.sections();
        s[1].impedance() / s[0].impedance()
    };
    let mut sim = Simulator::new(&case.model, &case.numerics);
    launch_pulse(&mut sim, 400.0, 30.0);
    let c = case.model.string.sections()[0].wave_speed_m_s();
    // Run until the pulse has split at the interface (at 1000 m) and both parts are clear of it.
    while sim.time_s() < 850.0 / c {
        sim.step();
    }
    let (w, tau) = (sim.speed_profile(), sim.torque_profile());
    let md = &sim.grid().cell_md_m;
    let (mut reflected, mut transmitted) = (0.0f64, 0.0f64);
    for j in 0..md.len() {
        let z = sim.grid().section_of(j).impedance;
        let (alpha, beta) = (w[j] + tau[j] / z, w[j] - tau[j] / z);
        if md[j] < 1000.0 {
            if beta.abs() > reflected.abs() {
                reflected = beta;
            }
        } else if alpha.abs() > transmitted.abs() {
            transmitted = alpha;
        }
    }
    let incident = 2.0; // α amplitude of the launched pulse
    let r = reflected / incident;
    let t = transmitted / incident;
    let (r_exact, t_exact) = ((1.0 - z_ratio) / (1.0 + z_ratio), 2.0 / (1.0 + z_ratio));
    println!(
        "Z = {z_ratio:.3}: reflected {r:.5} (exact {r_exact:.5}), transmitted {t:.5} (exact {t_exact:.5})"
    );
    assert!((r - r_exact).abs() < 1e-3 && (t - t_exact).abs() < 1e-3);
}

/// Motor work against stored energy plus dissipation over the reference start-up.
fn energy_balance(scheme: SchemeSpec) -> f64 {
    let mut spec: CaseSpec = samples::well_b_reference();
    spec.simulation.scheme = scheme;
    let case = Case::new(&spec).unwrap();
    let mut sim = Simulator::new(&case.model, &case.numerics);
    sim.track_energy();
    let e0 = sim.energy().total_j();
    for _ in 0..6000 {
        sim.advance_sample().unwrap();
    }
    let l = sim.ledger().unwrap();
    let stored = sim.energy().total_j() - e0;
    let residual = l.motor_work_j - stored - l.coulomb_j - l.viscous_j;
    println!(
        "{scheme:?}: motor work {:.4e} J = stored {:.4e} + Coulomb {:.4e} + viscous {:.4e} + residual {:.3e} ({:.3} %)",
        l.motor_work_j,
        stored,
        l.coulomb_j,
        l.viscous_j,
        residual,
        100.0 * residual / l.motor_work_j
    );
    residual / l.motor_work_j
}

/// The ledger sums the source work with the mean speed over the source step, which is
/// the exact change of the discrete energy, so what is left over is the top drive's
/// explicit Euler step and, under upwind, the energy its numerical diffusion removes
/// (never adds). Limits at about five times the residual achieved.
#[test]
fn stick_slip_run_balances_motor_work_with_energy_and_dissipation() {
    // Characteristic: achieved −5.6e-6 of the motor work.
    let r = energy_balance(SchemeSpec::Characteristic);
    assert!(r.abs() < 3e-5, "characteristic: balance off by {r:.3e}");
    // Upwind at Courant 0.99: achieved +5.6e-4, the numerical diffusion.
    let r = energy_balance(SchemeSpec::Upwind);
    assert!(r > 0.0 && r < 2.8e-3, "upwind: balance off by {r:.3e}");
}

/// Slow wind-up (5 rpm, below the threshold speed everywhere): the whole string stays
/// in the static regime, so the bit cannot move before the surface torque reaches
/// the break-off torque ∫ F_c (paper eq. 27).
#[test]
fn slow_wind_up_breaks_off_at_the_break_off_torque() {
    let mut spec = samples::well_b_reference();
    spec.top_drive.setpoint_rpm = Some(5.0);
    spec.simulation.duration_s = 90.0;
    spec.simulation.cells = 500;
    let case = Case::new(&spec).unwrap();
    let break_off = case
        .model
        .friction_profile()
        .integral(0.0, case.model.string.length_m());
    let out = simulate(&case).unwrap();
    let tr = &out.trend;
    let first_move = tr
        .bit_speed_rad_s
        .iter()
        .position(|w| w.abs() > 0.01)
        .expect("the bit breaks free within 90 s");
    let max_before = tr.surface_torque_nm[..first_move]
        .iter()
        .fold(0.0f64, |m, t| m.max(*t));
    println!(
        "5 rpm: bit moves at {:.2} s; max surface torque before {:.0} N m = {:.4} x break-off {:.0} N m",
        tr.time_s[first_move],
        max_before,
        max_before / break_off,
        break_off
    );
    assert!((max_before / break_off - 1.0).abs() < 0.015);
}

/// At 40 rpm the upper string slides (dynamic friction) while the lower part is
/// still stuck, so the bit breaks free a little below the static break-off torque.
#[test]
fn bit_stays_stuck_until_the_surface_torque_nears_break_off() {
    let case = Case::new(&samples::well_b_reference()).unwrap();
    let profile = case.model.friction_profile();
    let break_off = profile.integral(0.0, case.model.string.length_m());
    let out = simulate(&case).unwrap();
    let tr = &out.trend;
    // Broken free: the bit slides (faster than the threshold speed). Before that a
    // torque wave may make the lowest cells creep for a moment (the reference code
    // shows the same blip at 6.0 s), but friction holds them.
    let threshold = case.model.friction.threshold_speed_rad_s;
    let first_move = tr
        .bit_speed_rad_s
        .iter()
        .position(|w| w.abs() > threshold)
        .unwrap();
    let max_before = tr.surface_torque_nm[..first_move]
        .iter()
        .fold(0.0f64, |m, t| m.max(*t));
    println!(
        "bit first moves at {:.2} s; surface torque then {:.0} N m, max before {:.0} N m, break-off {:.0} N m",
        tr.time_s[first_move], tr.surface_torque_nm[first_move], max_before, break_off
    );
    assert!(max_before <= break_off * 1.005);
    assert!(max_before >= break_off * 0.9);
}

/// Fraction of the last 20 s in which the bit is (nearly) at rest.
fn stuck_fraction_at_end(dynamic_ratio: f64) -> f64 {
    let mut spec = samples::well_a();
    spec.friction.dynamic_ratio = dynamic_ratio;
    spec.simulation.duration_s = 80.0;
    spec.simulation.cells = 500;
    let case = Case::new(&spec).unwrap();
    let out = simulate(&case).unwrap();
    let tr = &out.trend;
    let tail: Vec<f64> = tr
        .time_s
        .iter()
        .zip(&tr.bit_speed_rad_s)
        .filter(|(t, _)| **t >= 60.0)
        .map(|(_, w)| *w)
        .collect();
    tail.iter().filter(|w| w.abs() < 0.1 * RPM).count() as f64 / tail.len() as f64
}

#[test]
fn fig10_bifurcation_stick_slip_at_0_7_none_at_1_0() {
    let at_07 = stuck_fraction_at_end(0.7);
    let at_10 = stuck_fraction_at_end(1.0);
    println!(
        "Well A, 60 rpm: bit stuck {:.1} % of the last 20 s at f_rat 0.7, {:.1} % at 1.0",
        100.0 * at_07,
        100.0 * at_10
    );
    assert!(at_07 > 0.05);
    assert_eq!(at_10, 0.0);
}

/// Max error of the surface torque over 0.5 s of a damped smooth pulse, against a
/// fine grid, sampled every controller period.
fn smooth_error(scheme: SchemeSpec, cells: usize, fine: &[f64]) -> (f64, Vec<f64>) {
    // Length = 100 wave-travel steps of one controller period, so that every grid
    // here has a whole number of cells per travel time (no wave-speed fit).
    let c = (61e9f64 / 7850.0).sqrt();
    let mut spec = samples::uniform(100.0 * c * 0.01, 30.0, 0.0);
    spec.friction.viscous_damping_per_s = 0.5;
    hold_top(&mut spec);
    spec.simulation.cells = cells;
    spec.simulation.scheme = scheme;
    spec.simulation.courant = 0.8;
    let case = Case::new(&spec).unwrap();
    let mut sim = Simulator::new(&case.model, &case.numerics);
    launch_pulse(&mut sim, 1300.0, 80.0);
    let mut series = vec![];
    for _ in 0..50 {
        sim.advance_sample().unwrap();
        // Torque at a fixed depth (2000 m), interpolated between cell centres.
        let md = &sim.grid().cell_md_m;
        let tau = sim.torque_profile();
        let j = md.partition_point(|x| *x < 2000.0);
        let f = (2000.0 - md[j - 1]) / (md[j] - md[j - 1]);
        series.push(tau[j - 1] + f * (tau[j] - tau[j - 1]));
    }
    let err = if fine.is_empty() {
        0.0
    } else {
        series
            .iter()
            .zip(fine)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    (err, series)
}

#[test]
fn first_order_convergence_on_a_smooth_case() {
    for scheme in [SchemeSpec::Upwind, SchemeSpec::Characteristic] {
        let (_, fine) = smooth_error(scheme, 25600, &[]);
        let errs: Vec<f64> = [200, 400, 800, 1600]
            .iter()
            .map(|&n| smooth_error(scheme, n, &fine).0)
            .collect();
        let rates: Vec<f64> = errs.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        println!("{scheme:?}: errors {errs:?}, observed orders {rates:.2?}");
        for r in &rates {
            assert!(*r > 0.8, "{scheme:?}: order {r}");
        }
    }
}
