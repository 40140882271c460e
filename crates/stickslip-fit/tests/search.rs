//! The search's parts: the torque offset, the string torque at the break-off, grids
//! inside tight bounds, and a result that does not depend on the number of threads.

use stickslip::RPM;
use stickslip_fit::search::{FirstGuess, coarse_grid};
use stickslip_fit::synthetic::benchmark_scenarios;
use stickslip_fit::{
    Bounded, Parameter, Problem, ProblemSettings, SearchSettings, default_parameters, fit,
};

/// A benchmark scenario made cheap: 100 cells, 20 s.
fn small(i: usize) -> stickslip_fit::synthetic::Scenario {
    let mut sc = benchmark_scenarios(i + 1).pop().unwrap();
    sc.duration_s = 20.0;
    sc
}

fn problem_of(sc: &stickslip_fit::synthetic::Scenario, cells: usize) -> Problem {
    let mut case = sc.case();
    case.simulation.cells = cells;
    let record = sc.record().unwrap();
    Problem::new(
        &case,
        &record,
        &default_parameters(false),
        &ProblemSettings::default(),
    )
    .unwrap()
}

#[test]
fn the_torque_at_rest_is_taken_as_the_sensors_zero() {
    // Rest of 1-3 s at 100 Hz with 300 N m of noise: the mean of 80-280 rows has a
    // standard error of 18-34 N m. Measured errors: 40, 24 and 4 N m; taking the
    // rising torque of the start-up into the mean gives hundreds.
    for i in [1, 2, 3] {
        let sc = small(i);
        let p = problem_of(&sc, 100);
        let found = p.torque_offset_nm().expect("an offset");
        assert!(
            (found - sc.torque_offset_nm).abs() < 60.0,
            "scenario {i}: offset {found:.0} N m, true {}",
            sc.torque_offset_nm
        );
    }
    // A first row whose speed noise exceeds the rest floor (0.5 rpm against 0.3 rpm
    // of noise: one record in ten) is still rest: the moving average narrows to that
    // row alone at the record's start, so the rise is looked for past it. Before,
    // benchmark record #20 with this noise (seed shifted by 3000) kept its 418 N m of
    // offset and ended a misfit, 20 % off in μ; found now within 10 N m.
    let mut sc = small(20);
    sc.seed += 3000;
    let record = sc.record().unwrap();
    assert!(
        record.top_drive_speed_rad_s[0].abs() > stickslip_fit::problem::REST_FLOOR_RPM * RPM,
        "the first row is a spike of noise above the floor: {:.2} rpm",
        record.top_drive_speed_rad_s[0] / RPM
    );
    let found = stickslip_fit::problem::rest_offset_nm(&record).expect("an offset");
    assert!(
        (found - sc.torque_offset_nm).abs() < 30.0,
        "offset {found:.0} N m, true {}",
        sc.torque_offset_nm
    );
    // Without the offset removed, the same record keeps it.
    let sc = small(1);
    let settings = ProblemSettings {
        remove_offset: false,
        ..ProblemSettings::default()
    };
    let p = sc.problem(&settings).unwrap();
    assert_eq!(p.torque_offset_nm(), None);
}

#[test]
fn the_break_off_is_found_on_the_string_torque_not_the_start_up_spike() {
    // The logged torque of a PI start-up peaks while the top drive accelerates (within
    // the first second after the rest); the string torque at the break-off, seconds
    // later.
    let sc = small(2);
    let p = problem_of(&sc, 100);
    let rec = p.record();
    let logged_peak = rec
        .motor_torque_nm
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| rec.time_s[i] - rec.time_s[0])
        .unwrap();
    let break_off = p.windows().peak_time_s - rec.time_s[0];
    assert!(
        logged_peak < sc.rest_s + 1.0,
        "logged peak at {logged_peak:.2} s"
    );
    assert!(break_off > sc.rest_s + 2.0, "break-off at {break_off:.2} s");
}

#[test]
fn a_grid_never_collapses_inside_tight_bounds() {
    let sc = small(2);
    let case = sc.case();
    let record = sc.record().unwrap();
    let bounds: Vec<Bounded> = default_parameters(false)
        .into_iter()
        .map(|b| match b.parameter {
            Parameter::StaticCoefficient => b.with_bounds(0.44, 0.46),
            Parameter::DynamicRatio => b.with_bounds(0.5, 0.52),
            _ => b,
        })
        .collect();
    let p = Problem::new(&case, &record, &bounds, &ProblemSettings::default()).unwrap();
    // First guesses outside the bounds.
    let guess = FirstGuess {
        static_coefficient: Some(0.8),
        dynamic_ratio: Some(0.9),
    };
    let axes = coarse_grid(&p, &guess);
    for (axis, b) in axes.iter().zip(&bounds) {
        let mut distinct = axis.clone();
        distinct.dedup();
        assert!(distinct.len() >= 3, "{}: {axis:?}", b.parameter);
        assert!(
            axis.iter().all(|v| (b.lower..=b.upper).contains(v)),
            "{axis:?}"
        );
    }
}

#[test]
fn the_answer_does_not_depend_on_the_threads() {
    let sc = small(3);
    let p = problem_of(&sc, 60);
    let settings = SearchSettings {
        starts: 3,
        max_evaluations: 15,
        ..SearchSettings::default()
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| fit(&p, &settings, &|_| {}).unwrap())
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.best.values, two.best.values);
    assert_eq!(one.best.objective_nm, two.best.objective_nm);
    assert_eq!(one.simulations, two.simulations);
}

#[test]
fn a_trial_stopped_early_is_what_its_complete_run_gives_at_that_limit() {
    // The searches run trials side by side against the limit known at their start
    // and bring them to a lower limit afterwards (`Problem::stopped_at`): that must
    // be exactly the evaluation a run stopped at the lower limit returns.
    let sc = small(3);
    let p = problem_of(&sc, 60);
    let mut stopped = 0;
    for scale in [0.9, 1.0, 1.1] {
        let values: Vec<f64> = sc.truth().iter().map(|v| v * scale).collect();
        let complete = p.evaluate(&values).unwrap();
        assert!(complete.complete);
        let bound = complete.rms_initial_nm / std::f64::consts::SQRT_2;
        for limit in [
            0.5 * bound,
            0.999 * bound,
            1.001 * bound,
            2.0 * complete.objective_nm,
        ] {
            let run = p.evaluate_within(&values, limit).unwrap();
            assert_eq!(
                p.stopped_at(&complete, limit),
                run,
                "scale {scale}, limit {limit}"
            );
            stopped += usize::from(!run.complete);
        }
    }
    assert_eq!(stopped, 6, "the limits below the bound stop the run");
}

#[test]
fn the_initial_window_alone_is_the_full_problems_initial_error_from_a_shorter_run() {
    // The coarse stage of the tracked-speed drive's search compares the initial
    // window alone: its objective must be the full problem's initial-window error,
    // from a run that stops after that window.
    let sc = small(3);
    let full = problem_of(&sc, 100);
    let initial = full.initial_window_only();
    assert!(initial.windows().subsequent.is_empty());
    assert!(initial.duration_s() < full.duration_s() - 1.0);
    for values in [sc.truth().to_vec(), vec![0.25, 0.7, 1.0]] {
        let (a, b) = (
            initial.evaluate(&values).unwrap(),
            full.evaluate(&values).unwrap(),
        );
        println!(
            "{values:?}: initial window alone {:.3} N m, full problem's initial window {:.3} N m (objective {:.3})",
            a.objective_nm, b.rms_initial_nm, b.objective_nm
        );
        assert!((a.objective_nm - b.rms_initial_nm).abs() <= 1e-9 * b.rms_initial_nm);
        assert_eq!(a.rms_subsequent_nm, None);
    }
}

#[test]
fn windows_cut_at_a_time_compare_only_the_rows_before_it_from_a_shorter_run() {
    // The search cuts both windows where the model stops predicting a record (its
    // step 4): the cut problem's error must be that of the full problem's compared
    // torque over the rows before the cut, window by window, from a run that stops
    // after them.
    let sc = small(3);
    let full = problem_of(&sc, 100);
    let w = full.windows();
    let t = &full.record().time_s;
    let rms = |sim: &[f64], rows: std::ops::Range<usize>| -> f64 {
        let n = rows.len() as f64;
        let ss: f64 = rows
            .map(|i| (sim[i] - full.target_torque_nm()[i]).powi(2))
            .sum();
        (ss / n).sqrt()
    };
    let values = sc.truth();
    let sim = full.compared_run(&values).unwrap();
    // Inside the initial window: the subsequent one is empty.
    let early = 0.5 * (w.peak_time_s + w.initial_s.1);
    let cut = full.until(early);
    let rows = t.partition_point(|&x| x < early);
    assert_eq!(cut.windows().initial, 0..rows);
    assert!(cut.windows().subsequent.is_empty());
    println!(
        "runs of {:.2} s instead of {:.2}",
        cut.duration_s(),
        full.duration_s()
    );
    assert!(cut.duration_s() < full.duration_s());
    let e = cut.evaluate(&values).unwrap();
    println!("cut at {:.2} s: {:.3} N m", early - t[0], e.objective_nm);
    assert!((e.objective_nm - rms(&sim, 0..rows)).abs() <= 1e-9 * e.objective_nm);
    // Inside the subsequent window: the initial one whole, the subsequent cut.
    let late = w.subsequent_s.0 + 0.5 * (w.subsequent_s.1 - w.subsequent_s.0);
    let cut = full.until(late);
    let rows = t.partition_point(|&x| x < late);
    assert_eq!(cut.windows().initial, w.initial);
    assert_eq!(cut.windows().subsequent, w.subsequent.start..rows);
    let e = cut.evaluate(&values).unwrap();
    assert_eq!(
        e.rms_initial_nm,
        full.evaluate(&values).unwrap().rms_initial_nm
    );
    println!(
        "cut at {:.2} s: initial {:.3} N m, subsequent {:?}",
        late - t[0],
        e.rms_initial_nm,
        e.rms_subsequent_nm
    );
    assert!(e.rms_subsequent_nm.is_some());
}
