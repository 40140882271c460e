//! Nelder-Mead, the simplex search of the fit's local searches, with its trials run
//! side by side.
//!
//! The method is the standard one (reflection 1, expansion 2, contraction ½, shrink
//! ½, as Gao & Han's and `argmin`'s): each iteration reflects the worst vertex
//! through the centroid of the others and, depending on how that point ranks, expands,
//! contracts or shrinks. Which points it tries is sequential, but a trial here is a
//! simulation of tens of milliseconds, so this implementation runs what can run at
//! once on the cores there are:
//!
//! - the vertices of the first simplex and of a shrink, all at once;
//! - with [`Settings::speculate`], each reflection together with the inside
//!   contraction, the step the fit's polishes take most often (a third of their
//!   88 iterations on the fit benchmark and five recovery records; a fifth need
//!   nothing beyond the reflection, a fifth the expansion), whose result is thrown
//!   away when another point is needed.
//!
//! The search itself stays sequential: trials are *committed* one by one in the order
//! the sequential method would have run them ([`Objective::commit`]), and a trial
//! whose result depends on what was committed before it (a simulation stopped against
//! the best error so far) is brought to what it would have been. So the points
//! visited, the budget and the answer are those of the sequential method, whatever
//! the number of threads, and only the wall time changes.

use rayon::prelude::*;

/// What a search minimises: trials that may run side by side, committed in order.
pub(crate) trait Objective: Sync {
    /// The outcome of one trial before it is committed.
    type Trial: Send;

    /// Run a trial at `u` against the state committed so far; no side effects on
    /// the search (several run at once, some are never committed).
    fn trial(&self, u: &[f64]) -> Self::Trial;

    /// Take `trial` (run at `u`) into the search, in sequential order: its cost as
    /// the sequential method would have seen it, after what was committed before.
    fn commit(&self, u: &[f64], trial: Self::Trial) -> f64;
}

/// How long and how a search runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Settings {
    /// Most trials committed, the first simplex included.
    pub budget: usize,
    /// Stop when the standard deviation of the simplex's costs falls below this.
    pub sd_tolerance: f64,
    /// Run each reflection side by side with a guess of the next trial (module docs).
    pub speculate: bool,
}

const ALPHA: f64 = 1.0;
const GAMMA: f64 = 2.0;
const RHO: f64 = 0.5;
const SIGMA: f64 = 0.5;

/// `x0 + (x - x0) s`, elementwise.
fn towards(x0: &[f64], x: &[f64], s: f64) -> Vec<f64> {
    x0.iter().zip(x).map(|(a, b)| a + (b - a) * s).collect()
}

/// Commits trials within the budget.
struct Committer<'o, O: Objective> {
    objective: &'o O,
    budget: usize,
    used: usize,
}

impl<O: Objective> Committer<'_, O> {
    /// Commit `trial` at `u`, or `None` when the budget is spent.
    fn commit(&mut self, u: &[f64], trial: O::Trial) -> Option<f64> {
        (self.used < self.budget).then(|| {
            self.used += 1;
            self.objective.commit(u, trial)
        })
    }

    /// Run the trials of `points` at once and commit them in order; `None` when the
    /// budget ran out on the way (the points past it are not committed).
    fn all(&mut self, points: &[Vec<f64>]) -> Option<Vec<f64>> {
        let room = self.budget.saturating_sub(self.used).min(points.len());
        let objective = self.objective;
        let trials: Vec<O::Trial> = points[..room]
            .par_iter()
            .map(|u| objective.trial(u))
            .collect();
        let mut costs = Vec::with_capacity(points.len());
        for (u, t) in points.iter().zip(trials) {
            costs.push(self.commit(u, t)?);
        }
        (costs.len() == points.len()).then_some(costs)
    }

    /// The trial at `u`, taken from `guess` when it was run there already.
    fn at(&mut self, u: &[f64], guess: &mut Option<(Vec<f64>, O::Trial)>) -> Option<f64> {
        let trial = match guess.take() {
            Some((g, t)) if g == u => t,
            _ if self.used >= self.budget => return None,
            _ => self.objective.trial(u),
        };
        self.commit(u, trial)
    }
}

/// Minimise `objective` from the vertices `simplex` (n + 1 points in n dimensions).
/// The answer is whatever the objective keeps of its commits (its best point).
pub(crate) fn minimise<O: Objective>(objective: &O, simplex: Vec<Vec<f64>>, settings: &Settings) {
    let mut c = Committer {
        objective,
        budget: settings.budget,
        used: 0,
    };
    let Some(costs) = c.all(&simplex) else {
        return;
    };
    let mut params: Vec<(Vec<f64>, f64)> = simplex.into_iter().zip(costs).collect();
    let sort = |p: &mut Vec<(Vec<f64>, f64)>| {
        p.sort_by(|a, b| a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal))
    };
    sort(&mut params);
    let m = params.len();
    // A NaN spread goes on, as the sequential method does.
    while sd(&params).partial_cmp(&settings.sd_tolerance) != Some(std::cmp::Ordering::Less)
        && c.used < c.budget
    {
        // The centroid of all but the worst: the first vertex plus the others, times
        // 1/n (the order of the sums of the sequential method).
        let n = m - 1;
        let mut x0 = params[0].0.clone();
        for p in &params[1..n] {
            for (a, b) in x0.iter_mut().zip(&p.0) {
                *a += b;
            }
        }
        let inv = 1.0 / n as f64;
        x0.iter_mut().for_each(|a| *a *= inv);
        let (best, second_worst, worst) = (params[0].1, params[m - 2].1, params[m - 1].1);
        let xr: Vec<f64> = x0
            .iter()
            .zip(&params[m - 1].0)
            .map(|(a, b)| a + (a - b) * ALPHA)
            .collect();
        let mut guess = None;
        let tr = if settings.speculate {
            let g = towards(&x0, &params[m - 1].0, RHO);
            let (tr, tg) = rayon::join(|| objective.trial(&xr), || objective.trial(&g));
            guess = Some((g, tg));
            tr
        } else {
            objective.trial(&xr)
        };
        let Some(cr) = c.commit(&xr, tr) else {
            return;
        };
        if cr < second_worst && cr >= best {
            params[m - 1] = (xr, cr);
        } else if cr < best {
            let xe = towards(&x0, &xr, GAMMA);
            let Some(ce) = c.at(&xe, &mut guess) else {
                return;
            };
            params[m - 1] = if ce < cr { (xe, ce) } else { (xr, cr) };
        } else {
            // cr ≥ the second worst: contract, outside if cr beats the worst.
            let outside = cr < worst;
            let xc = if outside {
                towards(&x0, &xr, RHO)
            } else {
                towards(&x0, &params[m - 1].0, RHO)
            };
            let Some(cc) = c.at(&xc, &mut guess) else {
                return;
            };
            if (outside && cc <= cr) || (!outside && cc < worst) {
                params[m - 1] = (xc, cc);
            } else {
                let x_best = params[0].0.clone();
                let points: Vec<Vec<f64>> = params[1..]
                    .iter()
                    .map(|p| towards(&x_best, &p.0, SIGMA))
                    .collect();
                let Some(costs) = c.all(&points) else {
                    return;
                };
                for (p, (u, cost)) in params[1..].iter_mut().zip(points.into_iter().zip(costs)) {
                    *p = (u, cost);
                }
            }
        }
        sort(&mut params);
    }
}

/// The standard deviation of the simplex's costs.
fn sd(params: &[(Vec<f64>, f64)]) -> f64 {
    let n = params.len() as f64;
    let c0: f64 = params.iter().map(|p| p.1).sum::<f64>() / n;
    (1.0 / (n - 1.0) * params.iter().map(|p| (p.1 - c0).powi(2)).sum::<f64>()).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// A quadratic bowl whose trials are logged as committed.
    struct Bowl {
        centre: Vec<f64>,
        committed: Mutex<Vec<Vec<f64>>>,
        best: Mutex<f64>,
    }

    impl Objective for Bowl {
        type Trial = f64;
        fn trial(&self, u: &[f64]) -> f64 {
            u.iter()
                .zip(&self.centre)
                .enumerate()
                .map(|(k, (a, b))| (k + 1) as f64 * (a - b).powi(2))
                .sum()
        }
        fn commit(&self, u: &[f64], trial: f64) -> f64 {
            self.committed.lock().unwrap().push(u.to_vec());
            let mut b = self.best.lock().unwrap();
            *b = b.min(trial);
            trial
        }
    }

    fn run(speculate: bool, budget: usize) -> (Vec<Vec<f64>>, f64) {
        let bowl = Bowl {
            centre: vec![0.3, -0.2, 0.7],
            committed: Mutex::new(Vec::new()),
            best: Mutex::new(f64::INFINITY),
        };
        let simplex = vec![
            vec![0.0, 0.0, 0.0],
            vec![0.1, 0.0, 0.0],
            vec![0.0, 0.1, 0.0],
            vec![0.0, 0.0, 0.1],
        ];
        let settings = Settings {
            budget,
            sd_tolerance: 1e-12,
            speculate,
        };
        minimise(&bowl, simplex, &settings);
        let best = *bowl.best.lock().unwrap();
        (bowl.committed.into_inner().unwrap(), best)
    }

    #[test]
    fn finds_the_minimum_of_a_bowl_within_the_budget() {
        let (committed, best) = run(false, 400);
        assert!(committed.len() <= 400);
        assert!(best < 1e-10, "best {best}");
    }

    #[test]
    fn speculation_changes_nothing_but_the_work() {
        for budget in [3, 4, 9, 40, 400] {
            assert_eq!(run(true, budget), run(false, budget), "budget {budget}");
        }
    }

    /// Rosenbrock's valley in three dimensions, its trials logged in order.
    #[derive(Default)]
    struct Valley {
        log: Mutex<Vec<Vec<f64>>>,
    }

    fn rosenbrock(u: &[f64]) -> f64 {
        u.windows(2)
            .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
            .sum()
    }

    impl Objective for Valley {
        type Trial = f64;
        fn trial(&self, u: &[f64]) -> f64 {
            rosenbrock(u)
        }
        fn commit(&self, u: &[f64], trial: f64) -> f64 {
            self.log.lock().unwrap().push(u.to_vec());
            trial
        }
    }

    impl argmin::core::CostFunction for Valley {
        type Param = Vec<f64>;
        type Output = f64;
        fn cost(&self, u: &Vec<f64>) -> Result<f64, argmin::core::Error> {
            self.log.lock().unwrap().push(u.clone());
            Ok(rosenbrock(u))
        }
    }

    #[test]
    fn visits_the_points_argmin_visits_in_the_same_order() {
        let simplex = vec![
            vec![-1.0, 0.5, 0.2],
            vec![-0.8, 0.5, 0.2],
            vec![-1.0, 0.7, 0.2],
            vec![-1.0, 0.5, 0.4],
        ];
        let budget = 150;
        let ours = Valley::default();
        let settings = Settings {
            budget,
            sd_tolerance: 1e-9,
            speculate: true,
        };
        minimise(&ours, simplex.clone(), &settings);
        let solver = argmin::solver::neldermead::NelderMead::new(simplex)
            .with_sd_tolerance(1e-9)
            .unwrap();
        let theirs = argmin::core::Executor::new(Valley::default(), solver)
            .configure(|s| s.max_iters(budget as u64))
            .run()
            .unwrap()
            .problem
            .problem
            .unwrap();
        let (ours, theirs) = (
            ours.log.into_inner().unwrap(),
            theirs.log.into_inner().unwrap(),
        );
        // argmin runs on past the budget (iterations, not trials, are its limit).
        assert_eq!(ours.len(), budget.min(theirs.len()));
        assert_eq!(ours[..], theirs[..ours.len()]);
    }

    #[test]
    fn never_commits_more_than_the_budget() {
        assert_eq!(run(true, 3).0.len(), 3);
        assert_eq!(run(false, 17).0.len(), 17);
    }
}
