//! The recovery benchmark (not a timed test): the default fit on synthetic rig
//! records made by the simulator here, with known friction (docs/sweep-and-fit.md,
//! "How well the fit recovers friction").
//!
//! `cargo bench -p stickslip-fit --bench recovery` fits each of the 24 records of
//! [`benchmark_scenarios`] (Wells A and B, μ 0.15–0.6, f_rat 0.5–0.9, ω_c 0.5–2 rad/s,
//! 30–120 rpm, 1500–4000 m, 0.3 rpm and 300 N m of noise, a torque offset, rest before
//! the start-up, a gap) on all cores, and prints per record the fitted against the
//! true values, the fit's wall time and simulations, its error, and the best error
//! within ±2 % of the truth (a 5 × 5 × 3 grid on μ, f_rat and ω_c around it): the
//! yardstick of a search, since noise and the drive move the optimum a little off the
//! exact truth; the parameters the fit itself reports as not pinned, and the
//! standard errors it gives μ and f_rat. Then the summary: records with μ and f_rat
//! within 5 %, records whose error is more than 20 % above that yardstick, records
//! on which the fit reports μ and f_rat pinned and how many of those are within 5 %,
//! how often the truth lies within two of the reported standard errors, and the
//! median and largest wall time.
//!
//! `RECORDS=N` fits only the first N records, `ONLY=3,8` only those; `SEED=K` makes
//! every record with another noise (its seed shifted by 1000 K: the same start-ups,
//! another realisation of the noise, the torque offset and rest unchanged);
//! `REFITS=N` also measures each fit's uncertainty by N refits with the record's
//! noise added again ([`stickslip_fit::refits()`]) and counts how often the truth lies within two
//! of it; `NOISE=x` scales both noises by x (`NOISE=0`: what the fit does without noise);
//! `SKIP_NEIGHBOURHOOD=1` skips the yardstick. The fits run under the default drive,
//! the recorded torque held on the recorded speed (`BANDWIDTH=K` its feedback's
//! bandwidth in rad/s); `DRIVE=recorded-speed` prescribes the recorded speed instead,
//! `DRIVE=controller` drives with the case's PI controller (the rig's gains known:
//! those that made the record), each with its search ([`SearchSettings::for_drive`]); `COARSE=N`,
//! `STARTS=N`, `POLISH=N` and `ROUNDS=N` set the search's coarse cells, starts,
//! polish trials and refinement rounds, `VALLEY=1` or `0` whether the polish moves along the μ f_rat valley; `TRUTH_BY_CELLS=1` fits nothing and prints
//! the error at the truth on models of 100 to 2000 cells (how far the search's
//! coarse model is from the case's).

use rayon::prelude::*;
use std::time::Instant;
use stickslip_fit::search::product;
use stickslip_fit::synthetic::benchmark_scenarios;
use stickslip_fit::{
    DriveMode, Parameter, Problem, ProblemSettings, SearchSettings, default_parameters, fit, refits,
};

fn main() {
    let n: usize = std::env::var("RECORDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(24);
    let neighbourhood = std::env::var("SKIP_NEIGHBOURHOOD").is_err();
    let mut settings = ProblemSettings::default();
    if let Ok(name) = std::env::var("DRIVE") {
        settings.drive = DriveMode::parse(&name)
            .unwrap_or_else(|| panic!("DRIVE={name}: use {}", DriveMode::names()));
    }
    let controller = settings.drive == DriveMode::Controller;
    if let Some(k) = std::env::var("BANDWIDTH").ok().and_then(|k| k.parse().ok()) {
        settings.tracking_bandwidth_rad_s = k;
    }
    let threads = rayon::current_num_threads();
    println!(
        "| # | well | depth m | rpm | true μ | f_rat | ω_c | fitted μ | f_rat | ω_c | Δμ % | Δf_rat % | error N m | best ±2 % N m | ratio | sims | wall s | not pinned | s.e. μ / f_rat % | refits μ / f_rat % |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let refit_count: Option<usize> = std::env::var("REFITS").ok().and_then(|k| k.parse().ok());
    let (mut refit_total, mut refit_covered, mut refit_walls) = (0, 0, Vec::new());
    let (mut refit_pinned_total, mut refit_pinned_covered) = (0, 0);
    let (mut within, mut above, mut fitted, mut walls) = (0, 0, 0, Vec::new());
    let (mut pinned, mut pinned_within) = (0, 0);
    let (mut with_error, mut covered) = (0, 0);
    let only: Option<Vec<usize>> = std::env::var("ONLY")
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect());
    let reseed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|k| k.parse().ok())
        .unwrap_or(0);
    let noise_scale: f64 = std::env::var("NOISE")
        .ok()
        .and_then(|k| k.parse().ok())
        .unwrap_or(1.0);
    for (i, sc) in benchmark_scenarios(n).iter_mut().enumerate() {
        if only.as_ref().is_some_and(|o| !o.contains(&i)) {
            continue;
        }
        sc.seed += 1000 * reseed;
        sc.torque_noise_nm *= noise_scale;
        sc.speed_noise_rad_s *= noise_scale;
        let record = sc.record().expect("the scenario runs");
        let case = if controller {
            sc.case_as_logged()
        } else {
            sc.case()
        };
        let problem = match Problem::new(&case, &record, &default_parameters(false), &settings) {
            Ok(p) => p,
            Err(e) => {
                println!(
                    "| {i} | {} | {} | {} | {:.3} | {:.3} | {:.3} | refused: {e} |",
                    sc.well,
                    sc.bit_depth_m,
                    sc.rpm,
                    sc.static_coefficient,
                    sc.dynamic_ratio,
                    sc.threshold_speed_rad_s
                );
                continue;
            }
        };
        fitted += 1;
        if std::env::var("TRUTH_BY_CELLS").is_ok() {
            for cells in [100, 200, 300, 500, 1000, 2000] {
                let coarse = problem.with_cells(cells).expect("the case runs coarser");
                let start = Instant::now();
                let e = coarse.evaluate(&sc.truth()).expect("the truth runs");
                println!(
                    "#{i}, {cells} cells: error at the truth {:.0} N m (initial window {:.0}), {:.1} ms",
                    e.objective_nm,
                    e.rms_initial_nm,
                    1e3 * start.elapsed().as_secs_f64()
                );
            }
            continue;
        }
        let start = Instant::now();
        let drive_default = SearchSettings::for_drive(settings.drive);
        let number = |name: &str| std::env::var(name).ok().and_then(|c| c.parse().ok());
        let search = SearchSettings {
            coarse_cells: number("COARSE"),
            polish_evaluations: number("POLISH").unwrap_or(drive_default.polish_evaluations),
            starts: number("STARTS").unwrap_or(drive_default.starts),
            refinement_rounds: number("ROUNDS").unwrap_or(drive_default.refinement_rounds),
            polish_along_valley: std::env::var("VALLEY")
                .map_or(drive_default.polish_along_valley, |v| v == "1"),
            ..drive_default
        };
        let result = fit(&problem, &search, &|_| {}).expect("the fit runs");
        let wall = start.elapsed().as_secs_f64();
        walls.push(wall);
        let truth = sc.truth();
        let v: Vec<f64> = result.estimates.iter().map(|e| e.value).collect();
        let d = |j: usize| 100.0 * (v[j] - truth[j]) / truth[j];
        let ok = d(0).abs() <= 5.0 && d(1).abs() <= 5.0;
        within += usize::from(ok);
        // What the fit claims: μ and f_rat pinned by the record, and then how often
        // that claim holds.
        let claimed = result
            .estimates
            .iter()
            .filter(|e| {
                matches!(
                    e.parameter,
                    Parameter::StaticCoefficient | Parameter::DynamicRatio
                )
            })
            .all(|e| e.pinned);
        pinned += usize::from(claimed);
        pinned_within += usize::from(claimed && ok);
        // Whether the standard errors the fit reports are honest: the truth within
        // two of them, for μ and f_rat where the fit gives one.
        let errors: Vec<Option<f64>> = result.estimates[..2]
            .iter()
            .map(|e| e.local_standard_error)
            .collect();
        for (j, se) in errors.iter().enumerate() {
            if let Some(se) = se {
                with_error += 1;
                covered += usize::from((v[j] - truth[j]).abs() <= 2.0 * se);
            }
        }
        let error_cell = errors
            .iter()
            .zip(&v)
            .map(|(se, x)| se.map_or("-".into(), |se| format!("{:.1}", 100.0 * se / x)))
            .collect::<Vec<String>>()
            .join(" / ");
        // The yardstick on the objective the fit minimised: its windows, cut where
        // the fit found the model stops predicting the record (search step 4a).
        let compared = result.compared_problem(&problem);
        let yardstick = neighbourhood.then(|| {
            let axes = [
                [-0.02, -0.01, 0.0, 0.01, 0.02]
                    .map(|f| truth[0] * (1.0 + f))
                    .to_vec(),
                [-0.02, -0.01, 0.0, 0.01, 0.02]
                    .map(|f| truth[1] * (1.0 + f))
                    .to_vec(),
                [-0.02, 0.0, 0.02].map(|f| truth[2] * (1.0 + f)).to_vec(),
            ];
            product(&axes)
                .par_iter()
                .map(|p| {
                    compared
                        .evaluate(p)
                        .map_or(f64::INFINITY, |e| e.objective_nm)
                })
                .reduce(|| f64::INFINITY, f64::min)
        });
        if std::env::var("VERBOSE").is_ok() {
            eprintln!(
                "  #{i}: first guess {:?}, coarse grid best {:?} ({:.0} N m, {} cells)",
                result.first_guess,
                result.grid_best.values,
                result.grid_best.objective_nm,
                result.coarse_cells
            );
        }
        let ratio = yardstick.map(|y| result.best.objective_nm / y);
        // The uncertainty measured by refits with the record's noise added again,
        // and whether the truth lies within two of it.
        let refit_cell = refit_count.map_or("-".into(), |count| {
            let start = Instant::now();
            let r = refits(&problem, &result, &search, count, &|_| {}).expect("the refits run");
            refit_walls.push(start.elapsed().as_secs_f64());
            for j in 0..2 {
                let hit = usize::from((v[j] - truth[j]).abs() <= 2.0 * r.uncertainty[j]);
                refit_total += 1;
                refit_covered += hit;
                refit_pinned_total += usize::from(claimed);
                refit_pinned_covered += hit * usize::from(claimed);
            }
            format!(
                "{:.1} / {:.1}",
                100.0 * r.uncertainty[0] / v[0],
                100.0 * r.uncertainty[1] / v[1]
            )
        });
        // What the fit itself says it cannot pin (its warnings), by symbol.
        let not_pinned = result
            .estimates
            .iter()
            .filter(|e| !e.pinned)
            .map(|e| e.parameter.symbol())
            .collect::<Vec<_>>()
            .join(", ");
        if ratio.is_some_and(|r| r > 1.2) {
            above += 1;
        }
        println!(
            "| {i} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.4} | {:.4} | {:.3} | {:+.2} | {:+.2} | {:.0} | {} | {} | {} | {wall:.1} | {} | {error_cell} | {refit_cell} |",
            sc.well,
            sc.bit_depth_m,
            sc.rpm,
            truth[0],
            truth[1],
            truth[2],
            v[0],
            v[1],
            v[2],
            d(0),
            d(1),
            result.best.objective_nm,
            yardstick.map_or("-".into(), |y| format!("{y:.0}")),
            ratio.map_or("-".into(), |r| format!("{r:.2}")),
            result.simulations,
            not_pinned,
        );
    }
    walls.sort_by(f64::total_cmp);
    if let Some(count) = refit_count {
        refit_walls.sort_by(f64::total_cmp);
        println!(
            "\n{count} refits with the record's noise added again: the truth within two of their uncertainty \
             for μ or f_rat on {refit_covered} of {refit_total}, on {refit_pinned_covered} of \
             {refit_pinned_total} where the fit reports both pinned; their wall time median \
             {:.1} s, largest {:.1} s",
            refit_walls
                .get(refit_walls.len() / 2)
                .copied()
                .unwrap_or(f64::NAN),
            refit_walls.last().copied().unwrap_or(f64::NAN)
        );
    }
    println!(
        "\n{fitted} records fitted on {threads} threads: μ and f_rat within 5 % on {within}; \
         error more than 20 % above the best within ±2 % of the truth on {above}; μ and \
         f_rat reported pinned on {pinned}, of which within 5 % {pinned_within}; the truth \
         within two reported standard errors of μ or f_rat on {covered} of {with_error}; \
         wall time median {:.1} s, largest {:.1} s",
        walls.get(walls.len() / 2).copied().unwrap_or(f64::NAN),
        walls.last().copied().unwrap_or(f64::NAN)
    );
}
