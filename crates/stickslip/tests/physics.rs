//! Physics checks of the model and its two schemes: wave travel, energy, interface
//! reflection, energy balance of a stick-slip run, break-off, the Fig. 10 bifurcation
//! and the order of accuracy.

use stickslip::spec::{CaseSpec, SchemeSpec, SectionSpec};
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
    let md = sim.grid().cell_md_m().to_vec();
    let z: Vec<f64> = (0..md.len())
        .map(|j| sim.grid().section_of(j).impedance())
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
        let c = case.model.string().sections()[0].wave_speed_m_s();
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
            (t_peak - expected).abs() < 3.0 * sim.grid().dt_s(),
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
        let s = case.model.string().sections();
        s[1].impedance() / s[0].impedance()
    };
    let mut sim = Simulator::new(&case.model, &case.numerics);
    launch_pulse(&mut sim, 400.0, 30.0);
    let c = case.model.string().sections()[0].wave_speed_m_s();
    // Run until the pulse has split at the interface (at 1000 m) and both parts are clear of it.
    while sim.time_s() < 850.0 / c {
        sim.step();
    }
    let (w, tau) = (sim.speed_profile(), sim.torque_profile());
    let md = sim.grid().cell_md_m();
    let (mut reflected, mut transmitted) = (0.0f64, 0.0f64);
    for j in 0..md.len() {
        let z = sim.grid().section_of(j).impedance();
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
    // Off bottom the bit does no work (bit_j = 0): the same balance.
    assert_eq!(l.bit_j, 0.0);
    let residual = l.residual_j(stored);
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
        .integral(0.0, case.model.string().length_m());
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
    let break_off = profile.integral(0.0, case.model.string().length_m());
    let out = simulate(&case).unwrap();
    let tr = &out.trend;
    // Broken free: the bit slides (faster than the threshold speed). Before that a
    // torque wave may make the lowest cells creep for a moment (the reference code
    // shows the same blip at 6.0 s), but friction holds them.
    let threshold = case.model.friction().threshold_speed_rad_s();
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
        let md = sim.grid().cell_md_m();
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

/// Riemann invariants (α, β) of every cell, top to bit.
fn invariants(sim: &Simulator) -> Vec<(f64, f64)> {
    let (w, tau) = (sim.speed_profile(), sim.torque_profile());
    (0..w.len())
        .map(|j| {
            let z = sim.grid().section_of(j).impedance();
            (w[j] + tau[j] / z, w[j] - tau[j] / z)
        })
        .collect()
}

/// A section of the given material and polar moment (area to match), `length_m` long.
fn section(name: &str, length_m: Option<f64>, g_pa: f64, rho: f64, j_m4: f64) -> SectionSpec {
    SectionSpec {
        name: name.into(),
        length_m,
        od_m: 0.2,
        id_m: None,
        shear_modulus_pa: g_pa,
        density_kg_m3: rho,
        polar_moment_m4: Some(j_m4),
        area_m2: Some(0.01),
        outer_radius_m: Some(0.1),
        linear_mass_kg_per_m: None,
        youngs_modulus_pa: None,
    }
}

/// Strings of three and four sections, of two materials (so two wave speeds): a pulse
/// launched downwards in the top section sends back one echo from each interface and
/// one from the bit. At the held top each echo is the incident pulse times
/// Π_{i<k} T_i↓ T_i↑ · R_k, with Z̄_i = ζ_{i+1}/ζ_i, T↓ = 2/(1+Z̄), T↑ = 2Z̄/(1+Z̄),
/// R = (1−Z̄)/(1+Z̄), and R = 1 at the free bit (docs/model.md §2); it arrives after
/// (2 L_1 − x_0)/c_1 + 2 Σ_{i=2..k} L_i/c_i. Each echo is measured as the area of β in a
/// window of the top section halfway up (area survives upwind's diffusion exactly) and
/// its centroid, for both schemes.
#[test]
fn echoes_of_three_and_four_sections_follow_the_impedance_formula_and_travel_times() {
    let j_pipe = std::f64::consts::PI / 32.0 * (0.146529f64.powi(4) - 0.123024f64.powi(4));
    let (steel_g, steel_rho) = (61e9, 7850.0);
    let (alu_g, alu_rho) = (26e9, 2800.0);
    let all = [
        section("steel pipe", None, steel_g, steel_rho, j_pipe),
        section("aluminium pipe", Some(500.0), alu_g, alu_rho, 2.0 * j_pipe),
        section("collar", Some(350.0), steel_g, steel_rho, 4.0 * j_pipe),
        section(
            "lighter collar",
            Some(250.0),
            steel_g,
            steel_rho,
            2.5 * j_pipe,
        ),
    ];
    let (top_length, x0, width) = (900.0, 300.0, 15.0);
    for n_sections in [3, 4] {
        // Limits at about five times the worst achieved: on the coefficient against the
        // grid's and the physical impedances, on the centroid [m].
        for (scheme, limits) in [
            // Exact transport: 4e-11; the wave-speed fit (up to 4.6e-4) moves the
            // coefficients by up to 3.6e-4 and the echoes by up to 0.61 m.
            (SchemeSpec::Characteristic, (2e-10, 1.8e-3, 3.0)),
            // Diffusion leaves up to 2.7e-6 of an echo outside its window; the
            // centroid moves at c to 7.7e-5 m.
            (SchemeSpec::Upwind, (1.4e-5, 1.4e-5, 4e-4)),
        ] {
            let string = all[..n_sections].to_vec();
            let length = top_length + string[1..].iter().map(|s| s.length_m.unwrap()).sum::<f64>();
            let mut spec = samples::uniform(length, 30.0, 0.0);
            spec.string = string;
            hold_top(&mut spec);
            spec.simulation.cells = 4000;
            spec.simulation.scheme = scheme;
            let case = Case::new(&spec).unwrap();
            let sections = case.model.string().sections();
            assert_eq!(sections.len(), n_sections);
            let mut sim = Simulator::new(&case.model, &case.numerics);
            launch_pulse(&mut sim, x0, width);
            let grid = sim.grid().clone();
            let dx1 = grid.sections()[0].dx_m();
            let top_cells = grid.sections()[0].cells();
            let incident: f64 = invariants(&sim)[..top_cells]
                .iter()
                .map(|(a, _)| a * dx1)
                .sum();
            // Echo coefficients from the impedances the grid uses (exact for upwind;
            // characteristic fits wave speeds, so its impedances differ by up to
            // `max_speed_fit`) and from the physical ones.
            let coefficients = |z: &[f64]| {
                let mut out = vec![];
                let mut through = 1.0;
                for w in z.windows(2) {
                    let r = w[1] / w[0];
                    out.push(through * (1.0 - r) / (1.0 + r));
                    through *= 4.0 * r / ((1.0 + r) * (1.0 + r));
                }
                out.push(through);
                out
            };
            let grid_z: Vec<f64> = grid.sections().iter().map(|s| s.impedance()).collect();
            let phys_z: Vec<f64> = sections.iter().map(|s| s.impedance()).collect();
            let (exact, physical) = (coefficients(&grid_z), coefficients(&phys_z));
            // Arrival times at the top, physical wave speeds.
            let c1 = sections[0].wave_speed_m_s();
            let mut arrivals = vec![];
            let mut t = (2.0 * top_length - x0) / c1;
            for s in &sections[1..] {
                arrivals.push(t);
                t += 2.0 * s.length_m() / s.wave_speed_m_s();
            }
            arrivals.push(t);
            // Watch each echo halfway up the top section, in a window of ±0.025 s of
            // travel (no other arrival comes within 0.06 s of a primary one here).
            let mid = top_length / 2.0;
            let half = 0.025 * c1;
            let md = grid.cell_md_m().to_vec();
            for (k, t_arrival) in arrivals.iter().enumerate() {
                let t_watch = t_arrival - mid / c1;
                while sim.time_s() + 0.5 * grid.dt_s() < t_watch {
                    sim.step();
                }
                let moved = c1 * (sim.time_s() - t_watch); // echo centre above `mid`
                let centre = mid - moved;
                let (mut area, mut moment) = (0.0, 0.0);
                for (j, (_, b)) in invariants(&sim)[..top_cells].iter().enumerate() {
                    if (md[j] - centre).abs() < half {
                        area += b * dx1;
                        moment += b * dx1 * md[j];
                    }
                }
                let coefficient = area / incident;
                let offset = moment / area - centre;
                let what = if k + 1 == n_sections {
                    "bit".to_string()
                } else {
                    format!("interface {}", k + 1)
                };
                println!(
                    "{n_sections} sections, {scheme:?}, echo of the {what}: {coefficient:.6} \
                     (impedance formula {:.6} on the grid's impedances, {:.6} physical), \
                     centroid {offset:+.3} m from c t",
                    exact[k], physical[k]
                );
                let (limit_exact, limit_physical, limit_offset) = limits;
                assert!(
                    (coefficient - exact[k]).abs() < limit_exact,
                    "{n_sections} sections, {scheme:?}, {what}: {coefficient} vs {}",
                    exact[k]
                );
                assert!(
                    (coefficient - physical[k]).abs() < limit_physical,
                    "{n_sections} sections, {scheme:?}, {what}: {coefficient} vs {}",
                    physical[k]
                );
                assert!(
                    offset.abs() < limit_offset,
                    "{n_sections} sections, {scheme:?}, {what}: {offset} m off"
                );
            }
        }
    }
}

/// A constant bit torque τ_b through the bit hook (`kernel::bit_inflow`): τ(L) = τ_b
/// resists the rotation. From rest, with the top held, a wave τ = τ_b,
/// ω = −τ_b/ζ runs up from the bit at c (the bit is decelerated backwards); in
/// steady rotation the surface and motor torque carry exactly τ_b more.
#[test]
fn bit_torque_decelerates_the_bit_and_adds_itself_at_the_surface() {
    let tau_b = 1500.0;
    // From rest: exact for the characteristic scheme.
    let mut case = free_pipe(2000.0, 400, SchemeSpec::Characteristic, 1.0);
    case.model = case
        .model
        .with_bit(stickslip::Bit::ConstantTorque(tau_b))
        .unwrap();
    let mut sim = Simulator::new(&case.model, &case.numerics);
    let z = sim.grid().sections()[0].impedance();
    let c = sim.grid().sections()[0].wave_speed_m_s();
    for _ in 0..150 {
        sim.step();
    }
    let front = 2000.0 - c * sim.time_s();
    let (tau, w) = (sim.torque_profile(), sim.speed_profile());
    let md = sim.grid().cell_md_m();
    println!(
        "bit speed {:.6e} rad/s (−τ_b/ζ = {:.6e}), bit torque {:.3} N m, front at {front:.1} m",
        sim.bit_speed(),
        -tau_b / z,
        tau[tau.len() - 1]
    );
    // Exact (achieved 0, up to rounding).
    assert!((sim.bit_speed() + tau_b / z).abs() < 1e-12 * tau_b / z);
    let dx = sim.grid().sections()[0].dx_m();
    for j in 0..md.len() {
        let (want_tau, want_w) = if md[j] > front + dx {
            (tau_b, -tau_b / z)
        } else if md[j] < front - dx {
            (0.0, 0.0)
        } else {
            continue;
        };
        assert!(
            (tau[j] - want_tau).abs() < 1e-12 * tau_b && (w[j] - want_w).abs() < 1e-12 * tau_b / z,
            "cell at {} m: τ {} ω {}",
            md[j],
            tau[j],
            w[j]
        );
    }

    // Steady rotation at 60 rpm of a pipe over a collar (so that the bit boundary takes
    // the lowest section's impedance) with friction at f_rat = 1 (no stick-slip) and
    // damping: the run with τ_b needs exactly τ_b more torque, at the same speed.
    let end = |tau_b: f64| {
        let mut spec = samples::uniform(2000.0, 30.0, 0.3);
        let j_pipe = std::f64::consts::PI / 32.0 * (0.146529f64.powi(4) - 0.123024f64.powi(4));
        spec.string
            .push(section("collar", Some(200.0), 61e9, 7850.0, 4.0 * j_pipe));
        spec.friction.viscous_damping_per_s = 1.0;
        spec.top_drive = stickslip::spec::TopDriveSpec {
            setpoint_rpm: Some(60.0),
            setpoint_filter_s: Some(1.0),
            ..Default::default()
        };
        spec.simulation.cells = 200;
        spec.simulation.duration_s = 40.0;
        let mut case = Case::new(&spec).unwrap();
        case.model = case
            .model
            .with_bit(stickslip::Bit::ConstantTorque(tau_b))
            .unwrap();
        let tr = simulate(&case).unwrap().trend;
        let i = tr.len() - 1;
        (
            tr.surface_torque_nm[i],
            tr.motor_torque_nm[i],
            tr.top_drive_speed_rad_s[i],
            tr.bit_speed_rad_s[i],
        )
    };
    let (s0, m0, w0, b0) = end(0.0);
    let (s1, m1, w1, b1) = end(tau_b);
    println!(
        "steady 60 rpm: surface torque {s0:.3} → {s1:.3} N m (+{:.4}), motor {m0:.3} → {m1:.3} \
         (+{:.4}), bit {:.5} → {:.5} rad/s",
        s1 - s0,
        m1 - m0,
        b0,
        b1
    );
    // The transient of the added load has decayed to 9.4e-11 of τ_b in the surface and
    // 2.5e-10 in the motor torque, 2.2e-11 and 2.6e-9 of the speed; limits at ~5x.
    assert!(((s1 - s0) / tau_b - 1.0).abs() < 5e-10);
    assert!(((m1 - m0) / tau_b - 1.0).abs() < 1.3e-9);
    assert!((w1 - w0).abs() < 1.1e-10 * w0 && (b1 - b0).abs() < 1.3e-8 * w0);
}

/// The energy ledger is a diagnostic: keeping it must not change the trajectory by a
/// single bit (the kernel's two instantiations compute the same cell values).
#[test]
fn energy_ledger_does_not_change_the_trajectory() {
    for scheme in [SchemeSpec::Characteristic, SchemeSpec::Upwind] {
        let mut spec = samples::well_b_reference();
        spec.simulation.scheme = scheme;
        spec.simulation.cells = 300;
        let case = Case::new(&spec).unwrap();
        let mut with = Simulator::new(&case.model, &case.numerics);
        with.track_energy();
        let mut without = Simulator::new(&case.model, &case.numerics);
        // 20 s: the start-up, the break-off and the first stick-slip cycles.
        for k in 0..2000 {
            with.advance_sample().unwrap();
            without.advance_sample().unwrap();
            assert!(
                with.state() == without.state(),
                "{scheme:?}: the runs part at sample {k}"
            );
        }
        assert!(with.ledger().unwrap().coulomb_j > 0.0 && without.ledger().is_none());
    }
}

/// |F| ≤ F_c at every cell and step of a stick-slip run (the inclusion's bound,
/// docs/model.md §3), and friction does reach the bound: the break-off saturates it.
#[test]
fn friction_never_exceeds_its_static_bound_in_a_stick_slip_run() {
    for scheme in [SchemeSpec::Characteristic, SchemeSpec::Upwind] {
        let mut spec = samples::well_b_reference();
        spec.simulation.scheme = scheme;
        let case = Case::new(&spec).unwrap();
        let mut sim = Simulator::new(&case.model, &case.numerics);
        sim.track_energy();
        for _ in 0..6000 {
            sim.advance_sample().unwrap();
        }
        let bound = sim
            .grid()
            .static_accel()
            .iter()
            .fold(0.0f64, |m, a| m.max(*a));
        let excess = sim.ledger().unwrap().max_friction_excess;
        println!(
            "{scheme:?}: largest |F| − F_c over 60 s: {excess:e} rad/s² (F_c up to {bound:.3} rad/s²)"
        );
        // |F| ≤ F_c (1 + 1e-12); achieved: exactly 0 (the clip returns F_c itself).
        assert!(
            excess <= 1e-12 * bound,
            "{scheme:?}: |F| − F_c reached {excess}"
        );
        assert!(
            excess >= -1e-12 * bound,
            "{scheme:?}: friction never saturated"
        );
    }
}
