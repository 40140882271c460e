//! Running a plan: one run ([`run`]) and many in parallel on a worker pool
//! ([`run_parallel`], [`thread_pool`]).

use crate::plan::{Plan, PlanError};
use crate::row::{Estimates, Observed, Outcome, Row, Value};
use rayon::prelude::*;
use std::time::Instant;
use stickslip::{Analysis, Metrics};

/// Run `index` of `plan`: load its case (the plan's overrides and the run's values),
/// take the paper's estimates, simulate, and observe the metrics in the trend.
///
/// A simulation that fails (a blow-up) or a trend without metrics is a row with
/// status `failed` and the reason; a case that does not load is an error (a
/// [`PlanError::Case`] naming the key and the value).
pub fn run(plan: &Plan, index: usize) -> Result<Row, PlanError> {
    let loaded = plan.load(index)?;
    let values = plan.values(index).into_iter().map(Value::new).collect();
    let case = &loaded.case;
    let estimates = Estimates::of(&Analysis::new(&case.model));
    let start = Instant::now();
    let out = stickslip::simulate(case);
    let wall = start.elapsed().as_secs_f64();
    let metrics = out
        .map_err(|e| e.to_string())
        .and_then(|o| Metrics::new(&o.trend).map_err(|e| e.to_string()));
    Ok(match metrics {
        Ok(m) => Row {
            run: index,
            values,
            estimates: Some(estimates),
            outcome: Outcome::Ok(Observed::of(&m)),
            wall_time_s: Some(wall),
        },
        Err(e) => Row::failed(index, values, Some(estimates), Some(wall), &e),
    })
}

/// [`run`], with a case that does not load made a failed row (its error the reason),
/// as the sweep table records it.
pub fn run_or_failed(plan: &Plan, index: usize) -> Row {
    run(plan, index).unwrap_or_else(|e| {
        let values = if index < plan.len() {
            plan.values(index).into_iter().map(Value::new).collect()
        } else {
            vec![]
        };
        Row::failed(index, values, None, None, &e.to_string())
    })
}

/// Do `runs` of `plan` on `pool`, calling `on_row` with each row as it finishes (in
/// finishing order, from the pool's threads; a failed run is a row too, see
/// [`run_or_failed`]). Stops at the first error of `on_row` and returns it.
pub fn run_parallel<E: Send>(
    plan: &Plan,
    pool: &rayon::ThreadPool,
    runs: &[usize],
    on_row: impl Fn(Row) -> Result<(), E> + Sync,
) -> Result<(), E> {
    pool.install(|| {
        runs.par_iter()
            .try_for_each(|&i| on_row(run_or_failed(plan, i)))
    })
}

/// A pool of `jobs` worker threads (default: the available cores), and its size: the
/// one pool of the workspace, for sweeps, fits and the validation.
pub fn thread_pool(
    jobs: Option<usize>,
) -> Result<(rayon::ThreadPool, usize), rayon::ThreadPoolBuildError> {
    let threads = jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    Ok((pool, threads))
}
