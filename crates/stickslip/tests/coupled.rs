//! The coupled axial-torsional model (docs/model.md §9): axial waves against closed
//! forms, the static hook load, the reduction to the torsional model, the energy
//! balance with both fields and the wall friction on a disc.
//!
//! Limits sit at a few times the error each test achieves (in the comments).

use std::f64::consts::TAU;
use stickslip::coupled::{Axial, CoupledSimulator, TopBoundary};
use stickslip::spec::{CaseSpec, SectionSpec};
use stickslip::top_drive::Setpoint;
use stickslip::{Case, Numerics, Scheme, Simulator, samples};

fn case(spec: &CaseSpec) -> Case {
    Case::new(spec).expect("valid case")
}

/// A uniform pipe hanging in a vertical hole (no wall friction under eq. 6).
fn vertical(length_m: f64, cells: usize) -> CaseSpec {
    let mut spec = samples::uniform(length_m, 0.0, 0.0);
    spec.simulation.cells = cells;
    spec
}

/// Pipe over `collars_m` of collars, `length_m` in all, in a vertical hole.
fn pipe_over_collars(length_m: f64, collars_m: f64, cells: usize) -> CaseSpec {
    let mut spec = vertical(length_m, cells);
    spec.string[0].length_m = None;
    spec.string.push(collars(collars_m));
    spec
}

fn collars(length_m: f64) -> SectionSpec {
    SectionSpec {
        name: "collars".into(),
        length_m: Some(length_m),
        od_m: 0.1651,
        id_m: Some(0.0714375),
        ..samples::uniform(1.0, 0.0, 0.0).string[0].clone()
    }
}

#[test]
fn axial_wave_returns_to_the_top_after_2l_over_c() {
    // Pulling at the block sends a tension step down; the free bit reflects it with
    // the speed doubled and F' = 0; back at the top (v = V) the hook load drops from
    // F_s − ζ V to F_s + ζ V. Its mid-crossing is at 2L/c_a (less the half cell
    // between the boundary and the first cell's centre).
    let c = case(&vertical(2000.0, 1000));
    let v_block = -0.1;
    let mut sim =
        CoupledSimulator::new(&c.model, &c.numerics, Axial::steel(&c.model, v_block)).unwrap();
    let a = sim.axial_sections()[0];
    let static_hook = sim.hook_load_n();
    let jump = -a.impedance_n_s_per_m * v_block;
    let dt = sim.torsion().grid().dt_s();
    let dx = 2000.0 / 1000.0;
    let mut crossing = None;
    let mut first = None;
    let mut prev = (0.0, static_hook);
    while sim.time_s() < 1.2 {
        sim.step();
        let (t, h) = (sim.time_s(), sim.hook_load_n());
        if first.is_none() && t > 0.01 {
            first = Some(h - static_hook);
        }
        if t > 0.1 && prev.1 > static_hook && h <= static_hook {
            // Linear interpolation between the two steps.
            crossing = Some(prev.0 + (t - prev.0) * (prev.1 - static_hook) / (prev.1 - h));
            break;
        }
        prev = (t, h);
    }
    let expected = (2.0 * 2000.0 - dx / 2.0) / a.wave_speed_m_s;
    let crossing = crossing.expect("the reflection arrives");
    let first = first.unwrap();
    println!(
        "c_a {:.1} m/s, 2L/c_a {:.6} s, hook-load mid-crossing at {crossing:.6} s \
         (expected {expected:.6} s, error {:.2e} s = {:.3} dt); first jump {first:.2} N vs ζV {jump:.2} N",
        a.wave_speed_m_s,
        2.0 * 2000.0 / a.wave_speed_m_s,
        crossing - expected,
        (crossing - expected) / dt
    );
    assert!(((a.wave_speed_m_s / (207e9f64 / 7850.0).sqrt()) - 1.0).abs() < 1e-15);
    // Achieved: 0.34 dt.
    assert!((crossing - expected).abs() < 1.0 * dt);
    // Achieved: to rounding.
    assert!((first / jump - 1.0).abs() < 1e-12);
}

#[test]
fn axial_step_is_transmitted_and_reflected_at_an_interface_as_the_impedances_say() {
    // 1000 m of pipe over 1000 m of collars; a speed step V from the block. Between the
    // interface's reflection and the bit's echo, both sides move at 2V/(1 + Z) and the
    // upper side carries the reflected (1 − Z)/(1 + Z) V, Z = ζ_collars/ζ_pipe.
    let c = case(&pipe_over_collars(2000.0, 1000.0, 1000));
    let v_block = 0.2;
    let mut sim =
        CoupledSimulator::new(&c.model, &c.numerics, Axial::steel(&c.model, v_block)).unwrap();
    let z =
        sim.axial_sections()[1].impedance_n_s_per_m / sim.axial_sections()[0].impedance_n_s_per_m;
    while sim.time_s() < 0.40 {
        sim.step();
    }
    let v = sim.axial_speed_profile();
    let f = sim.axial_force_profile();
    let static_f: Vec<f64> = {
        let fresh =
            CoupledSimulator::new(&c.model, &c.numerics, Axial::steel(&c.model, 0.0)).unwrap();
        fresh.axial_force_profile()
    };
    let (upper, lower) = (250, 750); // cells at 500 m and 1500 m
    let transmitted = 2.0 / (1.0 + z);
    let reflected = (1.0 - z) / (1.0 + z);
    let za = sim.axial_sections()[0].impedance_n_s_per_m;
    let zb = sim.axial_sections()[1].impedance_n_s_per_m;
    let errors = [
        v[lower] / v_block / transmitted - 1.0,
        (v[upper] / v_block - 1.0) / reflected - 1.0,
        (f[lower] - static_f[lower]) / (-zb * transmitted * v_block) - 1.0,
        (f[upper] - static_f[upper]) / (-za * v_block * (1.0 - reflected)) - 1.0,
    ];
    println!(
        "Z = {z:.4}: transmitted {:.6} (closed form {transmitted:.6}), reflected {:.6} \
         ({reflected:.6}); relative errors {errors:?}",
        v[lower] / v_block,
        v[upper] / v_block - 1.0
    );
    // Achieved: 4.4e-16 (rounding: the plateaus are reached exactly).
    for e in errors {
        assert!(e.abs() < 1e-14, "{errors:?}");
    }
}

#[test]
fn hangs_from_the_hook_with_the_analysis_hook_load_and_does_not_drift() {
    // The 3-D soft-string well (mud, tool-joint mass, a cased interval, build, turn
    // and wall friction): the coupled string starts at the analysis' off-bottom hook
    // load and stays at rest axially, exactly, also while the top drive starts it
    // rotating: with the block held, and with the block holding that hook load. 1 N
    // less held and the block moves down at once at 1 N/ζ_a (the top section's
    // impedance).
    let mut spec = samples::well_3d_soft_string();
    spec.simulation.cells = 600;
    let c = case(&spec);
    let analysis_hook = c.model.friction_profile().figures().hook_load_n;
    let started = |top: TopBoundary| {
        let axial = Axial::steel(&c.model, 0.0).with_top(top).unwrap();
        CoupledSimulator::new(&c.model, &c.numerics, axial).unwrap()
    };
    let block_held = TopBoundary::BlockSpeed(Setpoint::Constant(0.0));
    for top in [block_held, hook_load(analysis_hook)] {
        let mut sim = started(top.clone());
        let start = sim.hook_load_n();
        let forces = sim.axial_force_profile();
        for _ in 0..500 {
            sim.advance_sample().unwrap();
        }
        let drift = (sim.axial_speed_profile().iter()).fold(0.0f64, |m, v| m.max(v.abs()));
        let moved = (sim.axial_force_profile().iter().zip(&forces))
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "{top:?}: hook load {start:.3} N, analysis {analysis_hook:.3} N; after 5 s \
             rotating: hook {:.3} N, block speed {:e} m/s, largest |v| {drift:e} m/s, largest \
             tension change {moved:e} N, surface torque {:.0} N m",
            sim.hook_load_n(),
            sim.block_speed_m_s(),
            sim.surface_torque_nm()
        );
        assert_eq!(start, analysis_hook);
        assert_eq!(sim.hook_load_n(), analysis_hook);
        assert_eq!((drift, moved, sim.block_speed_m_s()), (0.0, 0.0, 0.0));
        assert!(sim.surface_torque_nm() > 1e3, "the string is rotating");
    }
    let mut slacked = started(hook_load(analysis_hook - 1.0));
    let zeta = slacked.axial_sections()[0].impedance_n_s_per_m;
    slacked.step();
    let v = slacked.block_speed_m_s();
    println!(
        "1 N slacked off: block speed {v:e} m/s, 1 N/ζ_a = {:e} m/s",
        1.0 / zeta
    );
    // Achieved: to rounding (the top cell has not yet felt the wall).
    assert!((v * zeta - 1.0).abs() < 1e-12, "{v} m/s");
}

#[test]
fn with_the_axial_field_at_rest_it_is_the_torsional_model_bit_for_bit() {
    // The reference Well B and the paper's Well A, start-ups through the coupled path
    // with the block still, against the torsional simulator on the same grid (upwind
    // at the torsional Courant number the coupled step uses).
    for (name, spec) in [
        ("Well B reference", samples::well_b_reference()),
        ("Well A", samples::well_a()),
    ] {
        let c = case(&spec);
        let mut coupled =
            CoupledSimulator::new(&c.model, &c.numerics, Axial::steel(&c.model, 0.0)).unwrap();
        let ratio = coupled.torsion().grid().max_courant() / 0.99;
        let torsional = Numerics {
            cells: c.numerics.cells,
            scheme: Scheme::Upwind {
                courant: 0.99 * (61e9f64 / 207e9).sqrt(),
            },
        };
        let mut plain = Simulator::new(&c.model, &torsional);
        assert_eq!(plain.grid(), coupled.torsion().grid(), "{name}: same grid");
        let mut worst = 0.0f64;
        let mut samples = 0;
        while coupled.time_s() < 30.0 {
            coupled.advance_sample().unwrap();
            plain.advance_sample().unwrap();
            let t = coupled.torsion();
            for (a, b) in [
                (t.surface_torque_nm(), plain.surface_torque_nm()),
                (t.top_drive_speed(), plain.top_drive_speed()),
                (t.bit_speed(), plain.bit_speed()),
                (t.motor_torque_nm(), plain.motor_torque_nm()),
            ] {
                worst = worst.max((a - b).abs());
            }
            samples += 1;
        }
        let profiles_equal = coupled.torsion().speed_profile() == plain.speed_profile()
            && coupled.torsion().torque_profile() == plain.torque_profile();
        println!(
            "{name}: {samples} samples over 30 s, torsional Courant {:.4} (ratio {ratio:.4}), \
             largest difference in torque, speeds, motor torque: {worst:e}; profiles equal: \
             {profiles_equal}; largest |v| {:e}",
            coupled.torsion().grid().max_courant(),
            coupled
                .axial_speed_profile()
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
        );
        assert_eq!(worst, 0.0, "{name}");
        assert!(profiles_equal, "{name}");
        assert!(coupled.axial_speed_profile().iter().all(|&v| v == 0.0));
    }
}

/// A uniform pipe in a straight hole at 60°, μ = 0.3 (f_rat 1), the top drive at a
/// prescribed `rpm`, the block at `block_m_s`; mean hook load and surface torque over
/// the last `window_s` of `duration_s`.
fn pull_and_rotate(block_m_s: f64, rpm: f64, duration_s: f64, window_s: f64) -> (f64, f64, f64) {
    let mut spec = samples::uniform(3000.0, 60.0, 0.3);
    spec.simulation.cells = 600;
    let c = case(&spec);
    let model = c
        .model
        .with_prescribed_speed(Setpoint::Constant(rpm * TAU / 60.0))
        .unwrap();
    let mut sim =
        CoupledSimulator::new(&model, &c.numerics, Axial::steel(&model, block_m_s)).unwrap();
    let static_hook = sim.hook_load_n();
    let (mut hook, mut torque, mut n) = (0.0, 0.0, 0.0);
    while sim.time_s() < duration_s - 1e-9 {
        sim.advance_sample().unwrap();
        if sim.time_s() > duration_s - window_s {
            hook += sim.hook_load_n();
            torque += sim.surface_torque_nm();
            n += 1.0;
        }
    }
    (hook / n - static_hook, torque / n, static_hook)
}

#[test]
fn rotating_while_pulling_out_lowers_the_drag_and_pulling_lowers_the_torque() {
    // The driller's facts, with the closed forms of sliding on a disc: friction μ F_N
    // along the sliding velocity (v, r_o ω), so the axial drag is μ F_N L times
    // |v|/|(v, r_o ω)| and the torque μ r_o F_N L times r_o ω/|(v, r_o ω)|.
    let (v, rpm): (f64, f64) = (-0.5, 60.0);
    let spec = samples::uniform(3000.0, 60.0, 0.3);
    let c = case(&spec);
    let s = &c.model.string().sections()[0];
    let normal = s.mass_per_m() * 9.81 * 60f64.to_radians().sin();
    let drag_closed = 0.3 * normal * 3000.0;
    let torque_closed = drag_closed * s.outer_radius_m();
    let surface = s.outer_radius_m() * rpm * TAU / 60.0;
    let share_axial = v.abs() / (v * v + surface * surface).sqrt();
    let share_torsion = surface / (v * v + surface * surface).sqrt();
    let (drag_still, _, static_hook) = pull_and_rotate(v, 0.0, 20.0, 10.0);
    let (drag_rotating, torque_pulling, _) = pull_and_rotate(v, rpm, 20.0, 10.0);
    let (_, torque_still, _) = pull_and_rotate(0.0, rpm, 20.0, 10.0);
    println!(
        "static hook load {:.1} kN; pulling out at {:.2} m/s: drag {:.1} kN without rotation \
         (closed form {:.1}), {:.1} kN rotating at {rpm} rpm (closed form {:.1}, ratio {:.3} vs {:.3}); \
         surface torque rotating {:.2} kN m (closed form {:.2}), {:.2} kN m while pulling \
         (closed form {:.2}, ratio {:.3} vs {:.3})",
        static_hook / 1e3,
        -v,
        drag_still / 1e3,
        drag_closed / 1e3,
        drag_rotating / 1e3,
        drag_closed * share_axial / 1e3,
        drag_rotating / drag_still,
        share_axial,
        torque_still / 1e3,
        torque_closed / 1e3,
        torque_pulling / 1e3,
        torque_closed * share_torsion / 1e3,
        torque_pulling / torque_still,
        share_torsion
    );
    assert!(drag_rotating < 0.8 * drag_still);
    assert!(torque_pulling < 0.8 * torque_still);
    // Achieved: +0.47 % and −0.64 % on the drag, −0.96 % and −0.34 % on the torque
    // (the means of the waves left in an undamped string over 10 s).
    for (got, want) in [
        (drag_still, drag_closed),
        (drag_rotating, drag_closed * share_axial),
        (torque_still, torque_closed),
        (torque_pulling, torque_closed * share_torsion),
    ] {
        assert!((got / want - 1.0).abs() < 0.025, "{got} vs {want}");
    }
}

#[test]
fn energy_balance_closes_with_both_fields() {
    // The 3-D soft-string well, PI start-up to 60 rpm while the block pulls out at
    // 0.3 m/s from 0 s: motor, hook and gravity work against the stored energy of
    // both fields and the disc's Coulomb and the viscous dissipation. Then the same
    // with the block holding the hook load: 1 s at the hanging load, up to 150 kN over
    // it by 3 s (picking up against the drag), held, then down to 100 kN under it by
    // 12 s (slacking off): the hook's work −∫ F_hook v(0) dt with the top speed the
    // boundary gives.
    let mut spec = samples::well_3d_soft_string();
    spec.simulation.cells = 600;
    let c = case(&spec);
    let f0 = c.model.friction_profile().hook_load_n();
    let schedule = vec![
        (0.0, f0),
        (1.0, f0),
        (3.0, f0 + 150e3),
        (8.0, f0 + 150e3),
        (12.0, f0 - 100e3),
    ];
    let pulling = TopBoundary::BlockSpeed(Setpoint::Constant(-0.3));
    for top in [pulling, TopBoundary::HookLoad(Setpoint::Schedule(schedule))] {
        let axial = Axial::steel(&c.model, 0.0)
            .with_damping_per_s(0.2)
            .unwrap()
            .with_top(top.clone())
            .unwrap();
        let mut sim = CoupledSimulator::new(&c.model, &c.numerics, axial).unwrap();
        sim.track_energy();
        let e0 = sim.energy().total_j();
        let (mut lowest, mut highest) = (f64::MAX, f64::MIN);
        for _ in 0..2000 {
            sim.advance_sample().unwrap();
            lowest = lowest.min(sim.block_speed_m_s());
            highest = highest.max(sim.block_speed_m_s());
        }
        let l = sim.ledger().unwrap();
        let stored = sim.energy().total_j() - e0;
        let residual = l.residual_j(stored);
        let scale = l.motor_work_j.abs() + l.hook_work_j.abs() + l.gravity_work_j.abs();
        println!(
            "{}, 20 s: block speed {lowest:.3} to {highest:.3} m/s; motor {:.1} kJ, hook {:.1} \
             kJ, gravity {:.1} kJ, stored {:.1} kJ, Coulomb {:.1} kJ, viscous {:.1} kJ; residual \
             {:.2} kJ = {:.3e} of the work in; largest friction excess {:e}",
            if sim.axial().hook_load().is_some() {
                "hook load held"
            } else {
                "pulling out"
            },
            l.motor_work_j / 1e3,
            l.hook_work_j / 1e3,
            l.gravity_work_j / 1e3,
            stored / 1e3,
            l.coulomb_j / 1e3,
            l.viscous_j / 1e3,
            residual / 1e3,
            residual / scale,
            l.max_friction_excess
        );
        assert!(l.coulomb_j > 0.0 && l.viscous_j > 0.0);
        // The block moved (both ways with the hook load held), and the hook did work.
        assert!(lowest < -0.05 && (highest > 0.05 || sim.axial().hook_load().is_none()));
        assert!(l.hook_work_j.abs() > 0.1 * scale);
        // Achieved: 1.4e-14 (rounding of the projection); 7.4e-4 pulling out, 1.07e-3
        // with the hook load held (the transport's numerical dissipation).
        assert!(l.max_friction_excess <= 1e-12);
        assert!((residual / scale).abs() < 3e-3);
    }
}

#[test]
fn characteristic_scheme_is_refused() {
    let mut spec = vertical(1000.0, 100);
    spec.simulation.scheme = stickslip::spec::SchemeSpec::Characteristic;
    let c = case(&spec);
    let err =
        CoupledSimulator::new(&c.model, &c.numerics, Axial::steel(&c.model, 0.0)).unwrap_err();
    assert_eq!(err.key().unwrap().to_string(), "simulation.scheme");
}

/// A case with `[hoist]`: the 3-D soft-string well, 200 cells, pulling out at
/// 0.3 m/s (−1080 m/h) after 1 s while starting up to 60 rpm.
fn hoisted(duration_s: f64) -> Case {
    let mut spec = samples::well_3d_soft_string();
    spec.simulation.cells = 200;
    spec.simulation.duration_s = duration_s;
    spec.simulation.profile_times_s = vec![0.0, duration_s];
    spec.hoist = Some(stickslip::spec::HoistSpec {
        block_speed_schedule: Some(vec![[0.0, 0.0], [1.0, 0.0], [2.0, -1080.0]]),
        ..Default::default()
    });
    case(&spec)
}

#[test]
fn a_case_with_hoist_runs_the_coupled_model_in_the_one_loop_with_its_observers() {
    use stickslip::observe::{End, StopWhen};
    use stickslip::output::{MAX_TREND_ROWS, run, run_observed};
    let c = hoisted(4.0);
    let axial = c
        .model
        .axial()
        .expect("[hoist] switches the axial model on");
    assert_eq!(axial.youngs_modulus_pa(), &[207e9, 207e9]);
    assert_eq!(axial.block_speed().unwrap().at(1.5), -1080.0 / 3600.0 / 2.0);
    assert!(axial.hook_load().is_none());
    let out = run(&c.model, &c.numerics, &c.run, |_| {}).unwrap();
    let (axial_trend, overview) = out.axial.as_ref().expect("axial columns");
    assert!(overview.is_none());
    assert_eq!(axial_trend.len(), out.trend.len());
    // The same run stepped by hand: every trend row is the simulator's state at that
    // sample (the loop drives the coupled simulator, not the torsional one).
    let mut sim =
        CoupledSimulator::new(&c.model, &c.numerics, axial.clone()).expect("coupled simulator");
    let static_hook = sim.hook_load_n();
    for k in 0..out.trend.len() {
        assert_eq!(out.trend.time_s[k], sim.time_s());
        assert_eq!(out.trend.surface_torque_nm[k], sim.surface_torque_nm());
        assert_eq!(axial_trend.hook_load_n[k], sim.hook_load_n());
        assert_eq!(
            axial_trend.bit_axial_speed_m_s[k],
            sim.bit_axial_speed_m_s()
        );
        if k + 1 < out.trend.len() {
            sim.advance_sample().unwrap();
        }
    }
    assert_eq!(out.stats.dt_s, sim.torsion().grid().dt_s());
    // The cost estimate knows the coupled grid: its steps, and both fields per cell.
    let estimate = stickslip::resources::Estimate::of(&c.model, &c.numerics, &c.run);
    assert_eq!(estimate.steps, out.stats.steps as f64);
    assert_eq!(
        estimate.cell_updates,
        2.0 * out.stats.cells as f64 * out.stats.steps as f64
    );
    // The largest Courant number is the faster, axial wave's, within the ν asked.
    let axial_courant = (sim.axial_sections().iter())
        .map(|a| a.courant)
        .fold(0.0, f64::max);
    assert_eq!(out.stats.max_courant, axial_courant);
    assert!(axial_courant > sim.torsion().grid().max_courant() && axial_courant <= 0.99);
    // The block pulls the string up: the hook load rises above the hanging load, and
    // the profiles carry the tension: at t = 0 the analysis' hanging tension at each
    // cell centre, exactly.
    assert!(axial_trend.hook_load_n.last().unwrap() > &(static_hook + 10e3));
    let first = out.profiles[0].axial.as_ref().expect("axial profile");
    let profile = c.model.friction_profile();
    for (f, &md) in first.force_n.iter().zip(&out.profiles[0].md_m) {
        assert_eq!(*f, profile.tension_n(md));
    }
    assert!(first.speed_m_s.iter().all(|&v| v == 0.0));
    let last = out.profiles[1].axial.as_ref().unwrap();
    assert!(last.speed_m_s[0] < -0.29 && last.speed_m_s[0] > -0.31);
    // An early stop ends the coupled run where it asked, with what was recorded.
    let mut stop = StopWhen(|_: &Simulator, k| k == 150);
    let mut streamed = Vec::new();
    let stopped = run_observed(
        &c.model,
        &c.numerics,
        &c.run,
        MAX_TREND_ROWS,
        |_| {},
        |p| streamed.push(p.clone()),
        &mut stop,
    )
    .unwrap();
    assert_eq!(stopped.end, End::Stopped { sample: 150 });
    // Each profile reached the sink as it was taken: those of the stopped run.
    assert_eq!(streamed.len(), stopped.profiles.len());
    assert!(!streamed.is_empty());
    for (s, p) in streamed.iter().zip(&stopped.profiles) {
        assert_eq!(
            (s.time_s, &s.torque_nm, &s.speed_rad_s),
            (p.time_s, &p.torque_nm, &p.speed_rad_s)
        );
        assert_eq!(
            s.axial.as_ref().unwrap().force_n,
            p.axial.as_ref().unwrap().force_n
        );
    }
    assert_eq!(stopped.trend.len(), 151);
    assert_eq!(
        stopped.axial.unwrap().0.hook_load_n[..],
        axial_trend.hook_load_n[..151]
    );
}

/// Drilling on bottom with Detournay's law (docs/model.md §10) at the bit of the
/// coupled model: 1000 m of pipe in a vertical hole (no wall friction), the top turned
/// at 60 rpm and the block lowered at 30 m/h, the public JSV19 code's bit. With the
/// axial damping at 10 1/s the regenerative vibration of the depth of cut dies out
/// (at 0-1 1/s it keeps the weight on bit oscillating some 5 % about the steady value).
fn drilling(track_energy: bool) -> (CoupledSimulator<'static>, f64, f64) {
    drilling_with(track_energy, None)
}

/// [`drilling`], or with `slack_off_n` the block holding the hook load F_s(0) less
/// that (drilling at a constant weight on bit) instead of lowering the string at
/// 30 m/h.
fn drilling_with(
    track_energy: bool,
    slack_off_n: Option<f64>,
) -> (CoupledSimulator<'static>, f64, f64) {
    use stickslip::bit_rock::BitRock;
    let mut spec = samples::uniform(1000.0, 0.0, 0.0);
    spec.simulation.cells = 200;
    spec.friction.viscous_damping_per_s = 1.0;
    let c = Box::leak(Box::new(case(&spec)));
    let omega = 60.0 * TAU / 60.0;
    let rop = 30.0 / 3600.0;
    let model = Box::leak(Box::new(
        c.model
            .with_prescribed_speed(Setpoint::Constant(omega))
            .unwrap(),
    ));
    let mut axial = Axial::steel(model, rop).with_damping_per_s(10.0).unwrap();
    if let Some(slack) = slack_off_n {
        let hook = model.friction_profile().hook_load_n() - slack;
        axial = axial.with_top(hook_load(hook)).unwrap();
    }
    let mut sim = CoupledSimulator::new(model, &c.numerics, axial)
        .unwrap()
        .with_bit_rock(BitRock::jsv19_default());
    if track_energy {
        sim.track_energy();
    }
    (sim, omega, rop)
}

#[test]
fn drilling_on_bottom_settles_to_detournays_steady_weight_and_torque_on_bit() {
    use stickslip::bit_rock::BitRock;
    let (mut sim, omega, rop) = drilling(false);
    let law = BitRock::jsv19_default();
    let (d0, w0, t0) = law.steady(rop, omega);
    // At t = 0 the string hangs on a flat bottom it just touches: no weight on bit.
    let hanging = sim.hook_load_n();
    assert_eq!(sim.weight_on_bit_n(), 0.0);
    while sim.time_s() < 60.0 - 1e-9 {
        sim.advance_sample().unwrap();
    }
    let (w, t, d) = (
        sim.weight_on_bit_n(),
        sim.torsion().state().bit_torque_nm,
        sim.depth_of_cut_m(),
    );
    let err = |x: f64, y: f64| (x - y).abs() / y;
    eprintln!(
        "steady: wob {w} ({w0}) {:.2e}, tob {t} ({t0}) {:.2e}, d {d} ({d0}) {:.2e}",
        err(w, w0),
        err(t, t0),
        err(d, d0)
    );
    // The closed form W = K_a d₀ + W̄_f, T = K_t d₀ + A_f W̄_f, d₀ = 2π V/ω.
    // Achieved after 60 s: 9.2e-7, 2.9e-7, 5.1e-7 (the last of the transient).
    assert!(err(d, d0) < 5e-6, "depth of cut {d} against {d0}");
    assert!(err(w, w0) < 5e-6, "weight on bit {w} against {w0}");
    assert!(err(t, t0) < 5e-6, "torque on bit {t} against {t0}");
    // The bit follows the block and the top: ω_b = ω at the boundary (and v_b/ω_b =
    // V/ω, which the depth of cut above checks). The lowest cell, half a cell above,
    // is within 0.5 % (axial) and 0.09 % (torsion) of them: the damping's gradient
    // of the load along the string under the upwind scheme.
    let omega_b = sim.torsion().state().bit_boundary_speed_rad_s;
    assert!((omega_b - omega).abs() < 1e-5 * omega, "{omega_b}");
    assert!((sim.bit_axial_speed_m_s() - rop).abs() < 0.015 * rop);
    assert!((sim.torsion().bit_speed() - omega).abs() < 0.003 * omega);
    // The hook carries the hanging weight less the weight on bit and the axial
    // damping of the string moving down at V: k_a ρ A V L.
    let s = &sim.torsion().model().string().sections()[0];
    let damping = 10.0 * s.density_kg_m3() * s.area_m2() * rop * 1000.0;
    let hook = hanging - w0 - damping;
    // Achieved: 2.3e-4 of the weight on bit (the first cell is half a cell down).
    assert!(
        (sim.hook_load_n() - hook).abs() < 1e-3 * w0,
        "hook load {} against {hook}",
        sim.hook_load_n()
    );
}

#[test]
fn energy_balance_closes_with_the_bit_cutting_rock() {
    // The block lowering the string at 30 m/h, or holding the hook load 120 kN under
    // the hanging one. Achieved: 8.4e-4 and 1.5e-4 of the work put in (the
    // transport's numerical dissipation, as in `energy_balance_closes_with_both_fields`).
    for (slack_off_n, tolerance) in [(None, 3e-3), (Some(120e3), 5e-4)] {
        let (mut sim, ..) = drilling_with(true, slack_off_n);
        let start = sim.energy();
        while sim.time_s() < 20.0 - 1e-9 {
            sim.advance_sample().unwrap();
        }
        let ledger = sim.ledger().unwrap();
        let residual = ledger.residual_j(sim.energy().total_j() - start.total_j());
        let scale =
            ledger.motor_work_j.abs() + ledger.hook_work_j.abs() + ledger.gravity_work_j.abs();
        eprintln!(
            "slack-off {slack_off_n:?}: bit work {} J of {scale} J in; residual {residual} J \
             ({:.2e})",
            ledger.bit_j,
            residual / scale
        );
        assert!(ledger.bit_j > 0.1 * ledger.motor_work_j);
        assert!(
            residual.abs() < tolerance * scale,
            "{residual} J of {scale} J"
        );
    }
}

/// The block holding the constant hook load `hook_n`.
fn hook_load(hook_n: f64) -> TopBoundary {
    TopBoundary::HookLoad(Setpoint::Constant(hook_n))
}

/// Total axial inertia Σ ρ A L of the string of `sim` \[kg\].
fn axial_mass_kg(sim: &CoupledSimulator) -> f64 {
    (sim.torsion().model().string().sections().iter())
        .map(|s| s.density_kg_m3() * s.area_m2() * s.length_m())
        .sum()
}

#[test]
fn slacking_off_a_free_string_accelerates_it_at_the_weight_slacked_off_over_its_mass() {
    // 800 m of pipe over 200 m of collars in a vertical hole (no wall friction), the
    // bit free: the block holds 20 kN less than the hanging weight. Nothing else acts
    // along the string, so its momentum grows at ΔF: the mean speed is ΔF t / M with
    // M = Σ ρ A L, whatever the waves do; the top moves with it, about the same mean.
    let c = case(&pipe_over_collars(1000.0, 200.0, 500));
    let slack = 20e3;
    let hook = c.model.friction_profile().hook_load_n();
    let axial = Axial::steel(&c.model, 0.0).with_top(hook_load(hook - slack));
    let mut sim = CoupledSimulator::new(&c.model, &c.numerics, axial.unwrap()).unwrap();
    let mass = axial_mass_kg(&sim);
    let accel = slack / mass;
    let dt = sim.torsion().grid().dt_s();
    let (mut block_m, mut worst) = (0.0, 0.0f64);
    while sim.time_s() < 5.0 - 1e-9 {
        let v_block = sim.block_speed_m_s();
        sim.step();
        block_m += v_block * dt;
        // Momentum Σ ρ A dx v over the mass: the mean speed.
        let v = sim.axial_speed_profile();
        let momentum: f64 = (sim.torsion().model().string().sections().iter())
            .zip(sim.torsion().grid().sections())
            .map(|(s, g)| {
                let cells = &v[g.first_cell()..g.first_cell() + g.cells()];
                s.density_kg_m3() * s.area_m2() * g.dx_m() * cells.iter().sum::<f64>()
            })
            .sum();
        let mean = momentum / mass;
        worst = worst.max((mean / (accel * sim.time_s()) - 1.0).abs());
    }
    let t = sim.time_s();
    let block_accel = 2.0 * block_m / (t * t);
    println!(
        "ΔF {slack} N on M {mass:.0} kg: ΔF/M = {accel:.6} m/s²; mean speed against ΔF t/M: \
         largest relative error {worst:.2e}; block moved {block_m:.4} m in {t} s, \
         2 x/t² = {block_accel:.6} m/s² ({:+.2e})",
        block_accel / accel - 1.0
    );
    // Achieved: 1.0e-14 (rounding: the transport, the interface and the free bit
    // conserve momentum exactly) and +3.6e-3 for the block (its speed carries the
    // waves and the change of stretch of a string no longer hanging still).
    assert!(worst < 5e-14, "{worst}");
    assert!((block_accel / accel - 1.0).abs() < 1.5e-2);
}

#[test]
fn drilling_at_a_constant_hook_load_settles_where_the_weight_slacked_off_drills() {
    // The drilling case of `drilling_on_bottom_settles...`, the block holding
    // F_s(0) − 120 kN: steady, the whole string moves down at V, and the force balance
    // F_s(0) = F_hook + W + k_a M V with Detournay's W = K_a 2π V/ω + W̄_f gives
    // V = (ΔF − W̄_f)/(2π K_a/ω + k_a M) and W = ΔF − k_a M V.
    use stickslip::bit_rock::BitRock;
    let slack = 120e3;
    let (mut sim, omega, _) = drilling_with(false, Some(slack));
    let law = BitRock::jsv19_default();
    let damping = 10.0 * axial_mass_kg(&sim);
    let rop =
        (slack - law.full_contact_force_n()) / (TAU * law.cutting_weight_per_m() / omega + damping);
    let (d0, w0, t0) = law.steady(rop, omega);
    assert!((w0 - (slack - damping * rop)).abs() < 1e-9 * w0);
    while sim.time_s() < 60.0 - 1e-9 {
        sim.advance_sample().unwrap();
    }
    let err = |x: f64, y: f64| (x - y).abs() / y;
    let (w, t, d, v) = (
        sim.weight_on_bit_n(),
        sim.torsion().state().bit_torque_nm,
        sim.depth_of_cut_m(),
        sim.block_speed_m_s(),
    );
    println!(
        "hook load F_s(0) − {slack} N: ROP {:.3} m/h (closed form {:.3}) {:.2e}, wob {w:.1} N \
         ({w0:.1}) {:.2e}, tob {t:.1} N m ({t0:.1}) {:.2e}, d {d:.6e} ({d0:.6e}) {:.2e}; bit \
         axial speed {:.2e} off",
        v * 3600.0,
        rop * 3600.0,
        err(v, rop),
        err(w, w0),
        err(t, t0),
        err(d, d0),
        err(sim.bit_axial_speed_m_s(), rop)
    );
    // Achieved after 60 s on 200 cells: 5.2e-4, 1.7e-4, 2.8e-4, 4.3e-4 (8.1e-5 for
    // the weight on bit on 400 cells, 3.8e-5 on 800: the damping k_a ρ A v summed
    // over cells whose speed the upwind scheme grades by 0.4 % along the string,
    // first order in dx, as the bit axial speed of the lowest cell).
    assert!(err(v, rop) < 1.5e-3, "block speed {v} against {rop}");
    assert!(err(w, w0) < 5e-4, "weight on bit {w} against {w0}");
    assert!(err(t, t0) < 1e-3, "torque on bit {t} against {t0}");
    assert!(err(d, d0) < 1.5e-3, "depth of cut {d} against {d0}");
}

/// The lowest positive root of β tan β = r (a string clamped at one end, a lumped
/// inertia at the other, `r` the string's inertia over the lump's), by bisection.
fn clamped_with_lump_root(r: f64) -> f64 {
    let (mut lo, mut hi) = (1e-9, std::f64::consts::FRAC_PI_2 - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid * mid.tan() < r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The mean period of `x` from its upward zero crossings after `from_s` \[s\].
fn period_of(t: &[f64], x: &[f64], from_s: f64) -> f64 {
    let ups: Vec<f64> = (1..t.len())
        .filter(|&i| t[i] > from_s && x[i - 1] < 0.0 && x[i] >= 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]))
        .collect();
    assert!(ups.len() >= 3, "{} crossings", ups.len());
    (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
}

#[test]
fn a_lumped_bha_hangs_from_the_hook_and_the_string_carries_its_momentum() {
    // 1000 m of pipe in a vertical hole with 20 t of BHA lumped at the bit: the hook
    // load is the string's buoyed weight plus the BHA's, M g (1 − ρ_mud/ρ), as the
    // analysis says; held there the string stays at rest exactly; 20 kN slacked off
    // and the momentum of string and BHA grows at ΔF (the mean speed ΔF t/(M_s + M)).
    let mut spec = vertical(1000.0, 500);
    spec.well.mud_density_kg_m3 = Some(1200.0);
    spec.bha = Some(stickslip::spec::BhaSpec {
        mass_kg: 20e3,
        inertia_kg_m2: 50.0,
    });
    spec.hoist = Some(stickslip::spec::HoistSpec {
        block_speed_m_per_h: Some(0.0),
        ..Default::default()
    });
    let c = case(&spec);
    let s = &c.model.string().sections()[0];
    let g = 9.81;
    let buoyancy = 1.0 - 1200.0 / s.density_kg_m3();
    let expected = g * buoyancy * (s.density_kg_m3() * s.area_m2() * 1000.0 + 20e3);
    let analysed = c.model.friction_profile().hook_load_n();
    let axial = c.model.axial().unwrap().clone();
    let mut sim = CoupledSimulator::new(&c.model, &c.numerics, axial.clone()).unwrap();
    println!(
        "hook load {:.3} N, analysis {analysed:.3} N, closed form {expected:.3} N",
        sim.hook_load_n()
    );
    assert!((analysed / expected - 1.0).abs() < 1e-12);
    assert_eq!(sim.hook_load_n(), analysed);
    for _ in 0..300 {
        sim.advance_sample().unwrap();
    }
    let drift = (sim.axial_speed_profile().iter()).fold(0.0f64, |m, v| m.max(v.abs()));
    assert_eq!((drift, sim.hook_load_n()), (0.0, analysed));
    // Slacked off by 20 kN.
    let slack = 20e3;
    let top = hook_load(analysed - slack);
    let mut sim =
        CoupledSimulator::new(&c.model, &c.numerics, axial.with_top(top).unwrap()).unwrap();
    let string_mass = axial_mass_kg(&sim);
    let mass = string_mass + 20e3;
    let mut worst = 0.0f64;
    while sim.time_s() < 5.0 - 1e-9 {
        sim.step();
        let v = sim.axial_speed_profile();
        let g0 = &sim.torsion().grid().sections()[0];
        let string_momentum = s.density_kg_m3() * s.area_m2() * g0.dx_m() * v.iter().sum::<f64>();
        // The BHA moves with the bit end: its speed is the bit's boundary speed.
        let bha_momentum = 20e3 * sim.bit_boundary_axial_speed_m_s();
        let mean = (string_momentum + bha_momentum) / mass;
        worst = worst.max((mean / (slack / mass * sim.time_s()) - 1.0).abs());
    }
    println!("momentum against ΔF t: largest relative error {worst:.2e}");
    // Achieved: 1.5e-13 (rounding).
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn a_lumped_bha_sets_the_first_frequencies_of_both_fields_as_the_closed_form() {
    // 1000 m of pipe, the top's speeds prescribed (clamped for the waves), a BHA at
    // the bit: the string's first mode has β tan β = (string inertia)/(lumped
    // inertia), f = β c / (2π L), in each field. Started by stepping both top speeds,
    // the bit's speeds swing about them at those frequencies.
    let (mass, inertia) = (60e3, 200.0);
    let mut spec = vertical(1000.0, 1000);
    spec.friction.viscous_damping_per_s = 0.0;
    let c = Box::leak(Box::new(case(&spec)));
    let omega0 = 1.0;
    let model = Box::leak(Box::new(
        c.model
            .with_prescribed_speed(Setpoint::Constant(omega0))
            .unwrap(),
    ));
    let v0 = 0.05;
    let axial =
        Axial::steel(model, v0).with_bha(stickslip::coupled::Bha::new(mass, inertia).unwrap());
    let mut sim = CoupledSimulator::new(model, &c.numerics, axial).unwrap();
    let (mut t, mut w, mut v) = (Vec::new(), Vec::new(), Vec::new());
    while sim.time_s() < 30.0 - 1e-9 {
        sim.advance_sample().unwrap();
        t.push(sim.time_s());
        w.push(sim.torsion().state().bit_boundary_speed_rad_s - omega0);
        v.push(sim.bit_boundary_axial_speed_m_s() - v0);
    }
    let s = &model.string().sections()[0];
    let sec = sim.axial_sections()[0];
    let r_t = s.density_kg_m3() * s.polar_moment_m4() * 1000.0 / inertia;
    let r_a = sec.mass_per_m * 1000.0 / mass;
    let f_t = clamped_with_lump_root(r_t) * s.wave_speed_m_s() / (TAU * 1000.0);
    let f_a = clamped_with_lump_root(r_a) * sec.wave_speed_m_s / (TAU * 1000.0);
    let (p_t, p_a) = (period_of(&t, &w, 2.0), period_of(&t, &v, 2.0));
    println!(
        "torsion: ratio {r_t:.4}, closed form {:.5} s, simulated {p_t:.5} s ({:+.2e}); \
         axial: ratio {r_a:.4}, closed form {:.5} s, simulated {p_a:.5} s ({:+.2e})",
        1.0 / f_t,
        p_t * f_t - 1.0,
        1.0 / f_a,
        p_a * f_a - 1.0
    );
    // The analysis' first resonance (the transfer matrices of docs/model.md §7, the
    // lump at the bit) is the closed form.
    let mut with_lump = spec.clone();
    with_lump.hoist = Some(stickslip::spec::HoistSpec {
        block_speed_m_per_h: Some(0.0),
        ..Default::default()
    });
    with_lump.bha = Some(stickslip::spec::BhaSpec {
        mass_kg: mass,
        inertia_kg_m2: inertia,
    });
    let f_analysis = stickslip::Response::new(&case(&with_lump).model)
        .first_resonance_hz()
        .unwrap();
    println!("analysis: first resonance {f_analysis:.6} Hz, closed form {f_t:.6} Hz");
    assert!((f_analysis / f_t - 1.0).abs() < 1e-6);
    // Without the lump the free end's quarter wave: 4 L / c. Far from it.
    // Achieved: +1.9e-3 (torsion) and −6.8e-4 (axial).
    assert!(1.0 / f_t > 1.5 * 4000.0 / s.wave_speed_m_s());
    assert!((p_t * f_t - 1.0).abs() < 5e-3, "torsion");
    assert!((p_a * f_a - 1.0).abs() < 3e-3, "axial");
}

#[test]
fn drilling_with_a_lumped_bha_keeps_the_block_s_rate_on_average_and_balances_its_energy() {
    // The string of `drilling` (1000 m, 60 rpm prescribed, 30 m/h, axial damping
    // 10 1/s) with a 15 t BHA lumped at the bit. Without the BHA the bit settles on
    // Detournay's closed form; with it, it does not: the heavy bit's axial mode and
    // the delayed depth of cut keep it in a self-excited cycle (the bit held and
    // released, weight on bit about 86-110 kN around the steady 103.7 kN), the
    // coupled axial-torsional vibration of Richard et al. (2007). On average the bit
    // still drills at the block's rate. The energy ledger counts the BHA's kinetic
    // energy, its weight's work and the dissipation of its implicit step.
    use stickslip::bit_rock::BitRock;
    let mut spec = samples::uniform(1000.0, 0.0, 0.0);
    spec.simulation.cells = 200;
    spec.friction.viscous_damping_per_s = 1.0;
    let c = Box::leak(Box::new(case(&spec)));
    let omega = TAU;
    let rop = 30.0 / 3600.0;
    let model = Box::leak(Box::new(
        c.model
            .with_prescribed_speed(Setpoint::Constant(omega))
            .unwrap(),
    ));
    let axial = Axial::steel(model, rop)
        .with_damping_per_s(10.0)
        .unwrap()
        .with_bha(stickslip::coupled::Bha::new(15e3, 60.0).unwrap());
    let law = BitRock::jsv19_default();
    let mut sim = CoupledSimulator::new(model, &c.numerics, axial)
        .unwrap()
        .with_bit_rock(law);
    sim.track_energy();
    let start = sim.energy();
    while sim.time_s() < 20.0 - 1e-9 {
        sim.advance_sample().unwrap();
    }
    let ledger = sim.ledger().unwrap();
    let residual = ledger.residual_j(sim.energy().total_j() - start.total_j());
    let scale = ledger.motor_work_j.abs() + ledger.hook_work_j.abs() + ledger.gravity_work_j.abs();
    // The mean bit speed over 20-60 s: the distance drilled over the time.
    let (mut drilled, mut wob) = (0.0, (f64::INFINITY, f64::NEG_INFINITY));
    let dt = sim.torsion().grid().dt_s();
    while sim.time_s() < 60.0 - 1e-9 {
        sim.step();
        drilled += sim.bit_boundary_axial_speed_m_s() * dt;
        wob = (
            wob.0.min(sim.weight_on_bit_n()),
            wob.1.max(sim.weight_on_bit_n()),
        );
    }
    let mean_rate = drilled / 40.0;
    println!(
        "energy residual {residual:.1} J of {scale:.0} J ({:.2e}); mean bit speed over \
         20-60 s {mean_rate:.6e} m/s against the block's {rop:.6e} ({:+.2e}); weight on bit \
         {:.0}-{:.0} N, steady {:.0} N",
        residual / scale,
        mean_rate / rop - 1.0,
        wob.0,
        wob.1,
        law.steady(rop, omega).1
    );
    // Achieved: 6.1e-4 of the work (the transport's dissipation, as without the
    // BHA); the mean rate +3.4e-3 (the string's mean stretch changes over the
    // window, which holds 27 cycles and a part).
    assert!(residual.abs() < 2e-3 * scale);
    assert!((mean_rate / rop - 1.0).abs() < 1e-2, "{mean_rate}");
    assert!(wob.1 - wob.0 > 5e3, "the cycle");
}

#[test]
fn a_lumped_bha_is_refused_where_it_cannot_be() {
    let key_of = |spec: &CaseSpec| Case::new(spec).unwrap_err().key().unwrap().to_string();
    let bha = Some(stickslip::spec::BhaSpec {
        mass_kg: 20e3,
        inertia_kg_m2: 50.0,
    });
    let mut spec = vertical(1000.0, 100);
    spec.bha = bha.clone();
    assert_eq!(key_of(&spec), "bha", "without [hoist]");
    spec.hoist = Some(stickslip::spec::HoistSpec {
        block_speed_m_per_h: Some(0.0),
        ..Default::default()
    });
    assert!(Case::new(&spec).is_ok());
    spec.bha.as_mut().unwrap().mass_kg = -1.0;
    assert_eq!(key_of(&spec), "bha.mass_kg");
    spec.bha = bha;
    spec.bit = stickslip::spec::BitSpec {
        state: stickslip::spec::BitStateSpec::OnBottom,
        weight_on_bit_n: Some(100e3),
        radius_m: Some(0.108),
        static_coefficient: Some(0.6),
        dynamic_coefficient: Some(0.6),
        decay_speed_rad_s: Some(4.0),
    };
    assert_eq!(key_of(&spec), "bha", "beside the torsional bit on bottom");
}
