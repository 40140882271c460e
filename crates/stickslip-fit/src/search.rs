//! The search for the best parameters: a coarse grid, then Nelder-Mead from its best
//! points, then local standard errors and the spread over the starts.
//!
//! 1. **Coarse grid** (in parallel): the Cartesian product of each parameter's grid
//!    points across its bounds; the static coefficient's grid spans ±50 % around the
//!    break-off estimate μ₀, for which the break-off torque τ̄_m(μ) (paper eq. 27,
//!    affine in μ) equals the record's peak torque.
//! 2. **Local search** (in parallel, one per start): Nelder-Mead (`argmin`) in
//!    coordinates scaled to the bounds, u = (θ − lower)/(upper − lower), from the
//!    `starts` best grid points, with an initial simplex of half a grid spacing. It is
//!    derivative-free: the error of a stick-slip trend is not smooth in μ and f_rat.
//!    Trial points outside the bounds cost the error at the nearest point inside,
//!    times 1 + 100 d², d the scaled distance outside. It stops when the standard
//!    deviation of the simplex's errors falls below `tolerance` × the best error, or
//!    after `max_evaluations` simulations.
//!
//! A trial simulation in steps 1 and 2 is stopped once the initial window is past
//! if that window alone puts its error above twice the best so far
//! ([`Problem::evaluate_within`]); most of the grid and many trial points of the
//! simplex are that far off, so this saves about a third of the time.
//!
//! 3. **Uncertainty**: with residuals r_k = τ_sim,k − τ_rec,k and their Jacobian J by
//!    central differences (2 p simulations, steps of 1 % of each bound range), the
//!    Gauss-Newton covariance C = g s² (JᵀJ)⁻¹, with s² = Σ r²/(n − p) and g = 1 + 2 Σ ρ_k
//!    the residuals' autocorrelation summed up to its first zero (neighbouring
//!    samples of a 100 Hz record are not independent errors). These *local standard
//!    errors* √C_jj come from the curvature of the objective at the optimum alone:
//!    they say how sharply the record pins a parameter there, and they are a local
//!    sensitivity, not a confidence interval. Even on an exact synthetic record the
//!    actual error is 5-13 times larger (the objective of a stick-slip trend is not
//!    quadratic beyond a small neighbourhood, and its valleys trade μ against f_rat).
//!    A second, more honest spread is the standard deviation of the estimates over the
//!    local searches that ended within [`CONVERGED_FRACTION`] of the best objective
//!    ([`Estimate::start_spread`]).

use crate::error::FitError;
use crate::parameter::{Bounded, Parameter, linspace};
use crate::problem::{Evaluation, Problem};
use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

/// An estimate is reported at a bound when it lies within this fraction of the
/// bound range of it.
pub const AT_BOUND_FRACTION: f64 = 0.01;

/// Local searches whose objective ends within this fraction above the best count as
/// converged for [`Estimate::start_spread`].
pub const CONVERGED_FRACTION: f64 = 0.1;

/// How hard to search.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSettings {
    /// Local searches, each from one of the best coarse-grid points.
    pub starts: usize,
    /// Most simulations per local search.
    pub max_evaluations: usize,
    /// Stop when the simplex's errors spread less than this fraction of the best.
    pub tolerance: f64,
}

impl Default for SearchSettings {
    fn default() -> Self {
        Self {
            starts: 8,
            max_evaluations: 80,
            tolerance: 1e-3,
        }
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// The parameter.
    pub parameter: Parameter,
    /// The estimate.
    pub value: f64,
    /// Local standard error: from the curvature of the objective at the estimate
    /// (module docs, step 3), a sensitivity that understates the actual error several
    /// times; `None` if the curvature is singular there.
    pub local_standard_error: Option<f64>,
    /// Standard deviation of this parameter's estimate over the local searches that
    /// ended within [`CONVERGED_FRACTION`] of the best objective; `None` when fewer
    /// than two did.
    pub start_spread: Option<f64>,
    /// The bounds searched.
    pub lower: f64,
    /// Upper bound searched.
    pub upper: f64,
    /// True when the estimate lies on a bound (within [`AT_BOUND_FRACTION`] of the
    /// range).
    pub at_bound: bool,
}

/// What a fit found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitResult {
    /// The estimates, in the order of the problem's parameters.
    pub estimates: Vec<Estimate>,
    /// The error at the estimates.
    pub best: Evaluation,
    /// The best coarse-grid point.
    pub grid_best: Evaluation,
    /// Correlation matrix of the estimates (rows and columns in parameter order);
    /// `None` if the curvature is singular.
    pub correlation: Option<Vec<Vec<f64>>>,
    /// Local searches that ended within [`CONVERGED_FRACTION`] of the best objective
    /// (those [`Estimate::start_spread`] is over).
    pub converged_starts: usize,
    /// Simulations run: grid, local searches and uncertainty.
    pub simulations: usize,
    /// Of those, on the coarse grid.
    pub grid_simulations: usize,
    /// Simulations that failed (a blown-up run) and were scored as bad.
    pub failed_simulations: usize,
}

/// Progress of a search, reported as simulations finish.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchProgress {
    /// Simulations done.
    pub done: usize,
    /// The most the search will run (grid + local searches + uncertainty).
    pub planned: usize,
}

/// The error of a trial point, counting simulations; a failed run is scored as
/// very bad rather than stopping the search.
struct Scorer<'a, F: Fn(SearchProgress) + Sync> {
    problem: &'a Problem,
    /// The best complete objective so far \[N m\], as f64 bits.
    best_bits: AtomicU64,
    done: AtomicUsize,
    failed: AtomicUsize,
    planned: usize,
    progress: &'a F,
}

/// A trial is stopped after the initial window once that window alone puts its error
/// above this many times the best so far.
const ABORT_FACTOR: f64 = 2.0;

/// Error given to a simulation that failed \[N m\].
const FAILED_NM: f64 = 1e30;

impl<F: Fn(SearchProgress) + Sync> Scorer<'_, F> {
    fn evaluate(&self, values: &[f64]) -> Evaluation {
        let limit = ABORT_FACTOR * f64::from_bits(self.best_bits.load(Ordering::Relaxed));
        let out = self
            .problem
            .evaluate_within(values, limit)
            .unwrap_or_else(|_| {
                self.failed.fetch_add(1, Ordering::Relaxed);
                Evaluation::failed(values, FAILED_NM)
            });
        if out.complete {
            // Non-negative floats order as their bits do.
            self.best_bits
                .fetch_min(out.objective_nm.to_bits(), Ordering::Relaxed);
        }
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        (self.progress)(SearchProgress {
            done,
            planned: self.planned,
        });
        out
    }
}

/// Nelder-Mead's view of the problem: scaled coordinates, bounds by penalty.
struct Scaled<'a, 's, F: Fn(SearchProgress) + Sync> {
    scorer: &'s Scorer<'a, F>,
    budget: usize,
    used: AtomicUsize,
    best: std::sync::Mutex<Option<Evaluation>>,
}

impl<F: Fn(SearchProgress) + Sync> CostFunction for Scaled<'_, '_, F> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let bounds = self.scorer.problem.parameters();
        let mut outside = 0.0;
        let values: Vec<f64> = bounds
            .iter()
            .zip(u)
            .map(|(b, &ui)| {
                let c = ui.clamp(0.0, 1.0);
                outside += (ui - c) * (ui - c);
                b.lower + c * b.range()
            })
            .collect();
        // Past the budget the search is over: report the best cost, so the simplex
        // stops moving and the executor's iteration cap ends it.
        if self.used.fetch_add(1, Ordering::Relaxed) >= self.budget {
            let best = self
                .best
                .lock()
                .map_err(|_| FitError::Optimiser("lock".into()))?;
            return Ok(best.as_ref().map_or(FAILED_NM, |e| e.objective_nm));
        }
        let e = self.scorer.evaluate(&values);
        let cost = e.objective_nm * (1.0 + 100.0 * outside);
        let mut best = self
            .best
            .lock()
            .map_err(|_| FitError::Optimiser("lock".into()))?;
        if outside == 0.0
            && best
                .as_ref()
                .is_none_or(|b| e.objective_nm < b.objective_nm)
        {
            *best = Some(e);
        }
        Ok(cost)
    }
}

/// The coarse-grid values of each parameter (module docs, step 1).
pub fn coarse_grid(problem: &Problem) -> Vec<Vec<f64>> {
    let mu0 = break_off_estimate(problem);
    problem
        .parameters()
        .iter()
        .map(|b| {
            let (lo, hi) = match (b.parameter, mu0) {
                (Parameter::StaticCoefficient, Some(mu0)) => {
                    (b.clamp(0.5 * mu0), b.clamp(1.5 * mu0))
                }
                _ => (b.lower, b.upper),
            };
            if b.grid_points == 1 {
                vec![0.5 * (lo + hi)]
            } else {
                linspace(lo, hi, b.grid_points)
            }
        })
        .collect()
}

/// μ₀: the static coefficient whose break-off torque is the record's peak torque.
/// `None` when the break-off torque does not grow with μ (no inclined hole).
pub fn break_off_estimate(problem: &Problem) -> Option<f64> {
    let at = |mu: f64| -> Option<f64> {
        let mut spec = problem.base().clone();
        Parameter::StaticCoefficient.set(&mut spec, mu);
        let case = stickslip::Case::new(&spec).ok()?;
        Some(stickslip::analysis::break_off_torque_nm(&case.model, 0.0))
    };
    let (t0, t1) = (at(0.0)?, at(1.0)?);
    let peak = problem
        .record()
        .motor_torque_nm
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let slope = t1 - t0;
    (slope > 0.0 && peak > t0).then(|| (peak - t0) / slope)
}

/// Every point of the Cartesian product of `axes`, first axis slowest.
pub fn product(axes: &[Vec<f64>]) -> Vec<Vec<f64>> {
    axes.iter().fold(vec![vec![]], |acc, axis| {
        acc.iter()
            .flat_map(|p| {
                axis.iter().map(move |&v| {
                    let mut q = p.clone();
                    q.push(v);
                    q
                })
            })
            .collect()
    })
}

/// Fit the problem's parameters to its record (module docs), running simulations in
/// parallel on rayon's current pool. `progress` is called after every simulation.
pub fn fit(
    problem: &Problem,
    settings: &SearchSettings,
    progress: &(impl Fn(SearchProgress) + Sync),
) -> Result<FitResult, FitError> {
    if settings.starts == 0 || settings.max_evaluations == 0 {
        return Err(FitError::BadSetting {
            name: "starts / max_evaluations",
            value: 0.0,
            allowed: "both must be at least 1",
        });
    }
    if !(settings.tolerance >= 0.0 && settings.tolerance.is_finite()) {
        return Err(FitError::BadSetting {
            name: "tolerance",
            value: settings.tolerance,
            allowed: "must be 0 or more",
        });
    }
    let bounds = problem.parameters();
    let p = bounds.len();
    let axes = coarse_grid(problem);
    let points = product(&axes);
    let starts = settings.starts.min(points.len());
    let scorer = Scorer {
        problem,
        best_bits: AtomicU64::new(f64::INFINITY.to_bits()),
        done: AtomicUsize::new(0),
        failed: AtomicUsize::new(0),
        planned: points.len() + starts * settings.max_evaluations + 2 * p,
        progress,
    };
    let mut grid: Vec<Evaluation> = points.par_iter().map(|v| scorer.evaluate(v)).collect();
    let grid_simulations = grid.len();
    grid.sort_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm));
    let grid_best = grid[0].clone();

    let spacing: Vec<f64> = axes
        .iter()
        .zip(bounds)
        .map(|(axis, b)| match axis.len() {
            0 | 1 => 0.25,
            n => (axis[n - 1] - axis[0]) / (n - 1) as f64 / b.range(),
        })
        .collect();
    let chosen = choose_starts(&grid, starts);
    let local: Vec<Result<Evaluation, FitError>> = chosen
        .par_iter()
        .map(|start| local_search(&scorer, start, &spacing, settings))
        .collect();
    let local = local
        .into_iter()
        .collect::<Result<Vec<Evaluation>, FitError>>()?;
    let mut best = grid_best.clone();
    for e in &local {
        if e.objective_nm < best.objective_nm {
            best = e.clone();
        }
    }
    let converged: Vec<&Evaluation> = local
        .iter()
        .filter(|e| e.complete && e.objective_nm <= (1.0 + CONVERGED_FRACTION) * best.objective_nm)
        .collect();
    let spread = |j: usize| -> Option<f64> {
        let m = converged.len();
        (m >= 2).then(|| {
            let mean = converged.iter().map(|e| e.values[j]).sum::<f64>() / m as f64;
            let ss: f64 = converged.iter().map(|e| (e.values[j] - mean).powi(2)).sum();
            (ss / (m - 1) as f64).sqrt()
        })
    };
    let (errors, correlation) = uncertainty(&scorer, &best);
    let estimates = bounds
        .iter()
        .zip(&best.values)
        .enumerate()
        .map(|(j, (b, &value))| Estimate {
            parameter: b.parameter,
            value,
            local_standard_error: errors.as_ref().map(|e| e[j]),
            start_spread: spread(j),
            lower: b.lower,
            upper: b.upper,
            at_bound: (value - b.lower).min(b.upper - value) <= AT_BOUND_FRACTION * b.range(),
        })
        .collect();
    Ok(FitResult {
        estimates,
        best,
        grid_best,
        correlation,
        converged_starts: converged.len(),
        simulations: scorer.done.load(Ordering::Relaxed),
        grid_simulations,
        failed_simulations: scorer.failed.load(Ordering::Relaxed),
    })
}

/// The starts of the local searches from the grid sorted by objective: the best
/// points by the objective and, alternately, by the initial window's error alone,
/// whose landscape is smoother (the start-up is locked in time, later cycles drift
/// in phase), no point twice.
fn choose_starts(grid: &[Evaluation], starts: usize) -> Vec<Evaluation> {
    let mut by_initial: Vec<&Evaluation> = grid.iter().collect();
    by_initial.sort_by(|a, b| a.rms_initial_nm.total_cmp(&b.rms_initial_nm));
    let mut out: Vec<Evaluation> = Vec::with_capacity(starts);
    let (mut a, mut b) = (grid.iter(), by_initial.into_iter());
    while out.len() < starts.min(grid.len()) {
        let next = if out.len().is_multiple_of(2) {
            a.next()
        } else {
            b.next()
        };
        match next {
            Some(e) if !out.iter().any(|o| o.values == e.values) => out.push(e.clone()),
            Some(_) => {}
            None => break,
        }
    }
    out
}

/// Nelder-Mead from `start` (module docs, step 2).
fn local_search<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    start: &Evaluation,
    spacing: &[f64],
    settings: &SearchSettings,
) -> Result<Evaluation, FitError> {
    let bounds = scorer.problem.parameters();
    let u0: Vec<f64> = bounds
        .iter()
        .zip(&start.values)
        .map(|(b, v)| (v - b.lower) / b.range())
        .collect();
    // Initial simplex: the start and one step of half a grid spacing along each
    // axis, inwards where the start is on the far half.
    let mut simplex = vec![u0.clone()];
    for (j, &h) in spacing.iter().enumerate() {
        let mut v = u0.clone();
        let step = 0.5 * h;
        v[j] += if u0[j] + step <= 1.0 { step } else { -step };
        simplex.push(v);
    }
    let tolerance = settings.tolerance * start.objective_nm;
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(tolerance)
        .map_err(|e| FitError::Optimiser(e.to_string()))?;
    let cost = Scaled {
        scorer,
        budget: settings.max_evaluations,
        used: AtomicUsize::new(0),
        best: std::sync::Mutex::new(Some(start.clone())),
    };
    let result = Executor::new(cost, solver)
        .configure(|state| state.max_iters(settings.max_evaluations as u64))
        .run()
        .map_err(|e| FitError::Optimiser(e.to_string()))?;
    let best = result
        .problem
        .problem
        .as_ref()
        .and_then(|p| p.best.lock().ok().and_then(|b| b.clone()))
        .unwrap_or_else(|| start.clone());
    Ok(best)
}

/// Standard errors and correlations at `best` (module docs, step 3).
fn uncertainty<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    best: &Evaluation,
) -> (Option<Vec<f64>>, Option<Vec<Vec<f64>>>) {
    let problem = scorer.problem;
    let bounds = problem.parameters();
    let p = bounds.len();
    let residuals = |values: &[f64]| -> Option<Vec<f64>> {
        let trend = problem.simulate(values).ok()?;
        let sim = problem.compared_torque(&trend.time_s, &trend.motor_torque_nm);
        let rec = problem.target_torque_nm();
        Some(sim.iter().zip(rec).map(|(s, r)| s - r).collect())
    };
    // Central differences, one-sided against a bound.
    let columns: Vec<Option<Vec<f64>>> = (0..p)
        .into_par_iter()
        .map(|j| {
            let b = &bounds[j];
            let h = 0.01 * b.range();
            let v = best.values[j];
            let (lo, hi) = (b.clamp(v - h), b.clamp(v + h));
            let mut a = best.values.clone();
            let mut c = best.values.clone();
            a[j] = lo;
            c[j] = hi;
            let ra = residuals(&a);
            let rc = residuals(&c);
            for _ in 0..2 {
                scorer.done.fetch_add(1, Ordering::Relaxed);
            }
            let (ra, rc) = (ra?, rc?);
            Some(
                ra.iter()
                    .zip(&rc)
                    .map(|(x, y)| (y - x) / (hi - lo))
                    .collect(),
            )
        })
        .collect();
    let (Some(r), Some(jac)) = (
        residuals(&best.values),
        columns.into_iter().collect::<Option<Vec<Vec<f64>>>>(),
    ) else {
        return (None, None);
    };
    scorer.done.fetch_add(1, Ordering::Relaxed);
    // Only the rows inside the windows count.
    let weights = problem.residual_weights();
    let rows: Vec<usize> = (0..r.len()).filter(|&i| weights[i] > 0.0).collect();
    let n = rows.len();
    if n <= p {
        return (None, None);
    }
    let mut jtj = vec![vec![0.0; p]; p];
    for &i in &rows {
        for a in 0..p {
            for b in 0..p {
                jtj[a][b] += jac[a][i] * jac[b][i];
            }
        }
    }
    let window_residuals: Vec<f64> = rows.iter().map(|&i| r[i]).collect();
    let s2 = window_residuals.iter().map(|x| x * x).sum::<f64>() / (n - p) as f64;
    let g = correlation_factor(&window_residuals);
    let Some(inv) = invert(&jtj) else {
        return (None, None);
    };
    let cov: Vec<Vec<f64>> = inv
        .iter()
        .map(|row| row.iter().map(|x| x * g * s2).collect())
        .collect();
    let se: Vec<f64> = (0..p).map(|j| cov[j][j].max(0.0).sqrt()).collect();
    let corr = (0..p)
        .map(|a| (0..p).map(|b| cov[a][b] / (se[a] * se[b])).collect())
        .collect();
    (Some(se), Some(corr))
}

/// g = 1 + 2 Σ_k ρ_k over the lags before the autocorrelation first drops to 0 or
/// below: the number of consecutive samples that make one independent error.
pub fn correlation_factor(r: &[f64]) -> f64 {
    let n = r.len();
    let m = r.iter().sum::<f64>() / n as f64;
    let d: Vec<f64> = r.iter().map(|x| x - m).collect();
    let r0: f64 = d.iter().map(|x| x * x).sum();
    if r0 <= 0.0 {
        return 1.0;
    }
    let mut g = 1.0;
    for k in 1..n / 2 {
        let rk: f64 = d[..n - k]
            .iter()
            .zip(&d[k..])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / r0;
        if rk <= 0.0 {
            break;
        }
        g += 2.0 * rk;
    }
    g
}

/// The inverse of a small symmetric positive-definite matrix (Gauss-Jordan with
/// partial pivoting); `None` when it is singular.
fn invert(a: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let scale = (0..n).map(|i| a[i][i].abs()).fold(0.0, f64::max);
    if scale == 0.0 {
        return None;
    }
    let mut m: Vec<Vec<f64>> = a
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let mut r = row.clone();
            r.extend((0..n).map(|j| if i == j { 1.0 } else { 0.0 }));
            r
        })
        .collect();
    for c in 0..n {
        let pivot = (c..n).max_by(|&x, &y| m[x][c].abs().total_cmp(&m[y][c].abs()))?;
        if m[pivot][c].abs() <= 1e-12 * scale {
            return None;
        }
        m.swap(c, pivot);
        let d = m[c][c];
        m[c].iter_mut().for_each(|x| *x /= d);
        for r in 0..n {
            if r != c {
                let f = m[r][c];
                if f != 0.0 {
                    let pivot_row = m[c].clone();
                    m[r].iter_mut()
                        .zip(&pivot_row)
                        .for_each(|(x, y)| *x -= f * y);
                }
            }
        }
    }
    Some(m.into_iter().map(|r| r[n..].to_vec()).collect())
}

/// The paper's three parameters (and the locked-in torque if asked) with their
/// default bounds and grids.
pub fn default_parameters(with_locked_torque: bool) -> Vec<Bounded> {
    let mut v: Vec<Bounded> = Parameter::ALL[..3]
        .iter()
        .map(|&p| Bounded::new(p))
        .collect();
    if with_locked_torque {
        v.push(Bounded::new(Parameter::LockedTorqueFraction));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverts_a_small_matrix() {
        let a = vec![vec![4.0, 1.0], vec![1.0, 3.0]];
        let inv = invert(&a).unwrap();
        let det = 11.0;
        assert!((inv[0][0] - 3.0 / det).abs() < 1e-12);
        assert!((inv[0][1] + 1.0 / det).abs() < 1e-12);
        assert!(invert(&[vec![1.0, 2.0], vec![2.0, 4.0]]).is_none());
    }

    #[test]
    fn product_runs_the_first_axis_slowest() {
        let p = product(&[vec![1.0, 2.0], vec![10.0, 20.0, 30.0]]);
        assert_eq!(p.len(), 6);
        assert_eq!(p[0], vec![1.0, 10.0]);
        assert_eq!(p[1], vec![1.0, 20.0]);
        assert_eq!(p[3], vec![2.0, 10.0]);
    }

    #[test]
    fn white_noise_has_no_correlation_length() {
        // A deterministic sequence with no memory: alternating signs.
        let r: Vec<f64> = (0..100)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        assert_eq!(correlation_factor(&r), 1.0);
        let smooth: Vec<f64> = (0..200).map(|i| (i as f64 * 0.01).sin()).collect();
        assert!(correlation_factor(&smooth) > 10.0);
    }
}
