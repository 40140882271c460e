//! An uncertainty that measures the scatter itself: the fit made again on the record
//! with more noise.
//!
//! The local standard errors of [`crate::search`] (step 6) come from the objective's
//! curvature at the estimate, and on the recovery benchmark the truth lies within two
//! of them on about a third of the estimates: the error of a stick-slip trend is a
//! patchwork of slips, and the noise moves its minimum further than its curvature
//! says. So the record is taken again with fresh white noise of its own measured
//! level added to its torque and to its speed ([`record_noise`]), set up as the
//! original was (windows, offset and noise floor found again, cut where the fit cut
//! its windows), and fitted from the estimates by the search's last stages (the
//! polish on the case's cells and the refinement). A refit departs from the fit's
//! estimates about as far as another realisation of the noise would move them: the
//! root mean square of the departures over the refits is each parameter's
//! uncertainty. It is no linear error propagation: the departures are the noise's
//! push on the valley's floor and the jumps to a neighbouring valley that the noise
//! makes past some level (on recovery record #2, refits with half of its noise added
//! scatter 0.15 % in μ, with all of it 1.6 %). No model of the rig is needed for it
//! (the drive, the misfit and the record are the record's own). On the recovery
//! benchmark the truth lies within two of it on 80-90 % of the estimates the fit
//! reports pinned, against about a third for the local standard errors
//! (docs/sweep-and-fit.md, "Refits").
//!
//! What it cannot see: a bias the record has without any noise (the tracked-speed
//! drive's own: on the benchmark's noiseless records up to 1.2 % in μ, #10 apart,
//! and before the search on the build-up #20 too; docs/sweep-and-fit.md "Without
//! noise"), and valleys of the objective that no refit from the estimates reaches.

use crate::problem::white_noise_sigma;
use crate::search::{
    FitResult, Scorer, SearchSettings, polish, polish_runs, refine, refinement_runs,
};
use crate::synthetic::Noise;
use crate::{FitError, Problem, ProblemSettings, SearchProgress};
use rayon::prelude::*;
use serde::Serialize;
use stickslip::Trend;

/// The refits of one fit (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Refits {
    /// The refits' estimates, one row per refit, in the fit's parameter order.
    pub values: Vec<Vec<f64>>,
    /// Per parameter, the root mean square of the refits' departures from the
    /// fit's estimate: the uncertainty.
    pub uncertainty: Vec<f64>,
    /// The white noise added to the torque \[N m\] and to the speed \[rad/s\] for
    /// each refit: the record's own ([`record_noise`], standard deviations).
    pub noise: (f64, f64),
    /// Simulations run.
    pub simulations: usize,
}

/// Seed of the first refit's noise; the k-th has this plus k.
const SEED: u64 = 0x7e_f175;

/// The white noise of the record `problem` was set up from: the standard deviations
/// of its torque \[N m\] and of its top-drive speed \[rad/s\], each 1.4826 MAD of its
/// row-to-row steps over √2 (as the noise floor's; the signal's own steps add a few
/// per cent at 10 Hz).
pub fn record_noise(problem: &Problem) -> (f64, f64) {
    let record = problem.record();
    (
        white_noise_sigma(&record.motor_torque_nm),
        white_noise_sigma(&record.top_drive_speed_rad_s),
    )
}

/// The record `problem` was set up from (its speed dropouts repaired) with fresh
/// white noise of `noise` (torque N m, speed rad/s) drawn from `seed` added to its
/// torque and its speed (module docs).
pub fn record_with_noise_added(problem: &Problem, noise: (f64, f64), seed: u64) -> Trend {
    let mut out = problem.record().clone();
    let mut draw = Noise::new(seed);
    for (w, tau) in out
        .top_drive_speed_rad_s
        .iter_mut()
        .zip(out.motor_torque_nm.iter_mut())
    {
        *w += noise.1 * draw.normal();
        *tau += noise.0 * draw.normal();
    }
    out
}

/// The most simulations [`refits`] runs for `count` refits of `parameters`
/// parameters: per refit the start (the estimates on the record with the noise
/// added), a polish that speculates and the refinement.
pub fn planned_simulations(settings: &SearchSettings, parameters: usize, count: usize) -> usize {
    count
        * (1 + polish_runs(settings.polish_evaluations)
            + refinement_runs(settings.refinement_rounds, parameters))
}

/// Fit `result` (a fit of `problem`) again `count` times, each on the record with
/// fresh noise of its own level added (module docs), in parallel; `progress` is
/// called after every simulation. The result does not depend on the number of
/// threads. Refused when the record's torque shows no white noise.
pub fn refits(
    problem: &Problem,
    result: &FitResult,
    settings: &SearchSettings,
    count: usize,
    progress: &(impl Fn(SearchProgress) + Sync),
) -> Result<Refits, FitError> {
    let noise = record_noise(problem);
    if !(noise.0 > 0.0 && noise.0.is_finite() && noise.1 >= 0.0 && noise.1.is_finite()) {
        return Err(FitError::BadSetting {
            name: "refits' torque noise (N m)",
            value: noise.0,
            allowed: "the record's torque shows no white noise (more than half of its \
                      row-to-row steps are equal, as on a log rounded coarsely or held \
                      between updates): refits would not move, so they cannot measure \
                      the uncertainty",
        });
    }
    refits_with_noise(problem, result, settings, count, noise, progress)
}

/// [`refits`] with `noise` (torque N m, speed rad/s) added to the record for each
/// refit instead of the record's own (none at all: the refits repeat the fit).
pub fn refits_with_noise(
    problem: &Problem,
    result: &FitResult,
    settings: &SearchSettings,
    count: usize,
    noise: (f64, f64),
    progress: &(impl Fn(SearchProgress) + Sync),
) -> Result<Refits, FitError> {
    if count == 0 {
        return Err(FitError::BadSetting {
            name: "refits",
            value: 0.0,
            allowed: "must be at least 1",
        });
    }
    let values: Vec<f64> = result.estimates.iter().map(|e| e.value).collect();
    let p = values.len();
    let scorer = Scorer::new(planned_simulations(settings, p, count), progress);
    let refitted = (0..count)
        .into_par_iter()
        .map(|k| -> Result<Vec<f64>, FitError> {
            let noisier = record_with_noise_added(problem, noise, SEED + k as u64);
            // The period as the fit's windows had it: the record kept by the problem
            // ends a margin after its windows, too short to find it again as a
            // whole record does.
            let set_up = ProblemSettings {
                period_s: problem.windows().period_s.or(problem.settings().period_s),
                ..problem.settings().clone()
            };
            let again = Problem::new(problem.base(), &noisier, problem.parameters(), &set_up)?;
            let again = result.compared_problem(&again);
            let start = scorer.evaluate(&again, &values, f64::INFINITY);
            let polished = polish(&scorer, &again, &start, settings, true)?;
            Ok(
                refine(&scorer, &again, &polished, settings.refinement_rounds)
                    .0
                    .values,
            )
        })
        .collect::<Result<Vec<_>, FitError>>()?;
    let uncertainty = (0..p)
        .map(|j| {
            let ss: f64 = refitted.iter().map(|v| (v[j] - values[j]).powi(2)).sum();
            (ss / count as f64).sqrt()
        })
        .collect();
    Ok(Refits {
        values: refitted,
        uncertainty,
        noise,
        simulations: scorer.done(),
    })
}
