//! The search for the best parameters: physics first, then a global search on a
//! coarse model, then a refinement on the case's own cells.
//!
//! 1. **First guesses from the record** ([`first_guess`]). The record's torque in the
//!    string at the surface, τ_rec − I_TD dω/dt ([`Problem::string_torque_nm`]),
//!    peaks at the break-off (the logged torque's own maximum is often the top
//!    drive's start-up spike). The break-off torque of paper eq. 27 is affine in μ
//!    (`analyze` gives it per unit μ), so the μ whose break-off is that peak is μ₀.
//!    The mean string torque over the subsequent window against the peak gives
//!    f_rat₀.
//! 2. **Peak-matched grid on the coarse model** ([`DEFAULT_COARSE_CELLS`] cells, about
//!    25 times cheaper than 1000). The grid runs over the other parameters (f_rat
//!    within ±0.3 of f_rat₀, ω_c log-spaced over its bounds); at each of its points
//!    μ is matched to the record's break-off peak by three simulations: at μ₀, at μ₀
//!    times the ratio of the record's peak to that run's, and at the secant's μ
//!    (`match_peak`). Every point therefore lies near the valley of the objective,
//!    whose floor is about 1 % wide in μ, where a blind grid spaces μ 20 % apart.
//!    Without μ among the parameters, or without a break-off that grows with μ, the
//!    grid spans every parameter ([`coarse_grid`]); a bracket that tight bounds cut
//!    is replaced by the bounds, so that a grid never collapses to one value.
//! 3. **Local searches on the coarse model**: Nelder-Mead (the fit's own,
//!    checked point by point against `argmin`'s) in coordinates
//!    scaled to the bounds, u = (θ − lower)/(upper − lower), from the `starts` best
//!    grid points (alternately by the whole objective and by the initial window's
//!    error, whose landscape is smoother). Derivative-free, since the error of a
//!    stick-slip trend is not smooth in the parameters. Trial points outside the
//!    bounds cost the error at the nearest point inside times 1 + 100 d². A trial is
//!    abandoned after the initial window when that window alone puts its error above
//!    twice the best *its own* search has found ([`Problem::evaluate_within`]), so the
//!    result does not depend on the number of threads.
//!
//!    Under the tracked-speed drive ([`SearchSettings::for_drive`]) steps 2 and 3
//!    compare the initial window alone: the coarse model's later cycles differ most
//!    from the case's cells, while that drive's objective on the case's cells is
//!    smooth enough near the truth for step 4 to take the subsequent window in. Its
//!    polish moves in the logarithms of μ, μ f_rat and ω_c, so that the valley along
//!    μ f_rat ≈ constant is an axis of the simplex.
//! 4. **Polish and refinement on the case's own cells**. The coarse model's optimum
//!    lies off the fine one's, on some records by more than a refinement box (a
//!    noiseless Well B start-up under the recorded-speed drive: f_rat +2.8 %, at 21
//!    times the error of the truth), so first a Nelder-Mead search on the case's
//!    cells from the best coarse result, with a simplex of the refinement's steps
//!    ([`SearchSettings::polish_evaluations`] trials; on that record the error fell
//!    from 1118 to 471 N m, f_rat to +1.7 %).
//!    The coarse model also ranks the valleys otherwise than the case's cells on
//!    some records, so every coarse result is simulated on the case's cells; when the
//!    best there is another than the coarse model's best (and lies outside its
//!    refinement box), the two are polished side by side for half the trials each,
//!    and the better goes on for the other half. When it is the same, the rival is
//!    the lowest point of a profile along ω_c from it (step 5), if that point has at
//!    most [`PROFILE_RIVAL_FRACTION`] of its error: on
//!    recovery record #15 every coarse result leads to μ +5.1 % at 164 N m, on a strip
//!    of low errors about 0.5 % wide in ω_c beside a cliff (850 N m), and the rival's
//!    polish ends at μ +0.76 % at 56 N m, below the truth's 64 N m.
//!    Then ([`SearchSettings::refinement_rounds`]) the 3ᵖ points of a box of ±2 % in
//!    μ and f_rat (±15 % in ω_c) around its result in parallel, a quadratic fitted
//!    to E² over them, and its minimum; again around the best point while it lies on
//!    the box's edge.
//!
//!    **When the coarse results disagree on μ** (their spread over the converged
//!    searches exceeds [`SPREAD_FRACTION`] of the best one's μ on the case's cells),
//!    the record may hold slips the model cannot predict: past some time a change of a
//!    fraction of a percent in the friction moves a slip, the error there is a lottery
//!    and no search can rank the valleys by it. So first the *horizon*: at each of the
//!    converged coarse results (those the spread is over) on the case's cells, the run
//!    and the runs with μ changed by ±[`HORIZON_STEP`]; where any two first differ by
//!    more than [`HORIZON_FRACTION`] of the record's largest torque (never before
//!    half a period after the break-off peak), both windows end
//!    ([`Problem::until`], [`FitResult::compared_until_s`]), and the coarse results
//!    are simulated again on the windows so cut. On recovery record #20 (3790 m,
//!    36 rpm), on the windows it had before the break-off was found from the string
//!    torque's 99th percentile ([`crate::problem::BREAK_OFF_QUANTILE`]), the windows
//!    end at 25.1 s instead of 47.2 s; over the whole windows the
//!    exact truth gave 2602 N m and 3 of the 75 points within ±2 % of it 67-117 N m.
//! 5. **A profile along ω_c** ([`PROFILE_FACTORS`]): the error at 0.6 to 1.6 times the
//!    refined ω_c with μ and f_rat held, in parallel (as for the race of step 4). The
//!    error along ω_c has several valleys on some records, each too narrow for the
//!    coarse model to rank: on
//!    recovery record #5 the refinement ends at ω_c 0.51 (the truth 0.86) with 184 N m,
//!    where the profile's point at 1.25 times gives 156 N m. A lower point there is
//!    refined in turn (on #5 to ω_c 0.83 at 84 N m, the error at the truth 85 N m),
//!    and the better result goes on.
//!
//!    When the coarse results disagree on μ (step 4), then a profile along μ with the
//!    dynamic coefficient μ f_rat held, at the same factors: the coarse model, whose
//!    slips differ from the case's cells, sends every search there to one end of the
//!    valley. A lower point is polished and refined, and the better result goes on.
//!    On #20 (those earlier windows) the refinement ends at μ 0.29 (−35 %) at 637 N m;
//!    the profile's point at 1.4 times (92 N m) leads to μ −2.6 % and f_rat +2.7 % at
//!    60 N m, where the truth gives 73 N m.
//!
//!    When the result, with the windows whole, is still more than [`RETRY_FACTOR`]
//!    times the record's noise floor (not under the recorded-speed drive), the horizon
//!    of step 4 is looked for at the result itself; if there is one, both windows end
//!    there, the result is refined on what is left and both profiles run again. On
//!    recovery record #6 made with another noise seed (`SEED=1`, before its torque
//!    offset was found, [`crate::problem::rest_offset_nm`]) the coarse results agree on μ
//!    and the search ends at μ +6.7 %, ω_c 0.81 (the truth 1.16) at 822 N m, 17 times
//!    the floor; on the windows cut at its horizon the profile along ω_c leads to
//!    μ −1.7 % at 109 N m, where the truth gives 136 N m.
//!
//!    Then, when the result (on the whole windows, or on those cut at that horizon)
//!    is still more than [`CONTINUATION_FACTOR`] times the floor, a continuation in
//!    the windows' length: the result is polished ([`STAGE_POLISH_EVALUATIONS`]
//!    trials) on the initial window alone, whose error on the case's cells is smooth
//!    where the whole windows' is a patchwork of slips, then on windows half a period
//!    longer at a time, each polish from the last; the end is polished and refined on
//!    the compared windows, and a lower result goes on.
//!    On recovery record #14 made with another noise seed the search ends at μ −6.9 %,
//!    f_rat +8.1 % at 379 N m; on the line to the truth the initial window's error
//!    falls smoothly from 193 to 56 N m while the whole windows' jumps between 85 and
//!    1420 N m. The continuation ends at μ −0.8 %, f_rat +0.1 % at 122 N m (the truth
//!    85).
//!
//!    When the result is still more than [`BUILD_UP_FACTOR`] times the floor (not
//!    under the recorded-speed drive), a search on the *build-up*: the windows end
//!    where the string torque first reaches half its break-off
//!    ([`crate::problem::Windows::rise_time_s`]), before any part of the string has
//!    slipped back, so that the error there is smooth in all three parameters. A grid
//!    on the coarse model over f_rat and ω_c across their bounds (log-spaced) and the
//!    dynamic coefficient μ f_rat at [`BUILD_UP_DYNAMIC_FACTORS`] times the result's
//!    ([`BUILD_UP_POINTS`] points, each simulated only up to that time), then its
//!    [`BUILD_UP_STARTS`] best distinct point(s), where on the case's cells they fit
//!    the build-up about as well as the result does ([`BUILD_UP_ADMISSION`]: the
//!    coarse model misranks some points), continued as above, from the build-up
//!    through the break-off peak to the compared windows; the better end is polished
//!    and refined, and a lower result goes on. A start whose continuation comes back
//!    within [`REJOIN_FRACTION`] of the result's μ and f_rat after a stage has found
//!    the result's own valley again and is not continued further. The continuation
//!    from the result cannot leave a valley whose initial window is wrong too: on
//!    recovery record #20 (3790 m, 36 rpm) every step before ends at μ −39.6 %, f_rat
//!    +72 %, ω_c at its bound 0.1 with 2022 N m, 30 times the best error within ±2 %
//!    of the truth (67 N m); from the build-up the fit ends at μ −0.3 %, f_rat +0.3 %
//!    at 59 N m.
//!    On #6 (3090 m, 32 rpm) from μ +12.1 % at 381 N m to μ −0.1 % at 52 N m (55).
//!    It costs some 3000-4000 simulations, most of them a few seconds of record on
//!    the coarse model, and the continuation's few hundred on the case's cells.
//!    Where a result to be continued misfits the build-up itself (its error there
//!    more than [`BUILD_UP_LEAD_FACTOR`] times the floor, as on #20 and #6), it lies
//!    in a wrong valley from the start: the search on the build-up goes first, and
//!    the continuation from its result follows only if that is still more than
//!    [`CONTINUATION_FACTOR`] times the floor.
//! 6. **Uncertainty from the objective actually minimised**: the Hessian H of that
//!    quadratic of E² (weighted windows, aligned subsequent window, as minimised),
//!    with N compared rows, σ² the best E² and g = 1 + 2 Σ ρ_k the residuals'
//!    correlation length (neighbouring samples of a smoothed 100 Hz record are not
//!    independent errors): C = 2 g σ² H⁻¹ / N. A parameter whose standard error
//!    exceeds [`PINNED_FRACTION`] of its value, whose spread over the coarse searches
//!    that converged (ended near the best, or under the tracked-speed drive came near
//!    the best on the case's cells, [`SearchSettings::converged_on_cells`]) exceeds
//!    [`SPREAD_FRACTION`] of it, or whose curvature
//!    is not positive,
//!    is reported as not pinned by the record ([`Estimate::pinned`]); ω_c often is
//!    not. Nor is any parameter when the error at the estimates exceeds
//!    [`MISFIT_FACTOR`] times the record's noise floor ([`Problem::noise_floor_nm`];
//!    not under the recorded-speed drive, whose floor the prescribed speed's noise
//!    raises): the fit then does not reproduce the record ([`FitResult::misfit`]). The spread of the coarse local searches that converged is reported too
//!    ([`Estimate::start_spread`]).

use crate::error::FitError;
use crate::nelder_mead::{self, Objective};
use crate::parameter::{Bounded, Parameter, linspace, log_spaced};
use crate::problem::{DriveMode, Evaluation, Problem};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};

/// An estimate is reported at a bound when it lies within this fraction of the
/// bound range of it.
pub const AT_BOUND_FRACTION: f64 = 0.01;

/// Local searches whose objective ends within this fraction above the best count as
/// converged for [`Estimate::start_spread`].
pub const CONVERGED_FRACTION: f64 = 0.1;

/// Under the tracked-speed drive ([`SearchSettings::converged_on_cells`]), local
/// searches whose result, simulated on the case's own cells, comes within this
/// fraction above the best there count as converged too ([`Estimate::start_spread`]):
/// the case's cells do not tell them apart before the polish. On the recovery
/// benchmark that took in, on #20 (μ 30 % off; on its windows before the break-off
/// was found from the 99th percentile), 12 coarse results within 19 % of
/// each other on the case's cells whose μ runs from 0.28 to 0.46 (the truth 0.445), so
/// that μ and f_rat are reported not pinned there. f_rat is flagged on #15 too, whose
/// coarse results spread as widely although its polish ends within 1 % of the truth;
/// no other record gets μ or f_rat flagged by it (ω_c is flagged on 9 of 22 records
/// instead of 4).
pub const CONVERGED_ON_CELLS_FRACTION: f64 = 0.2;

/// How hard to search (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSettings {
    /// Local searches on the coarse model, each from one of the best grid points.
    pub starts: usize,
    /// Most simulations per local search on the coarse model.
    pub max_evaluations: usize,
    /// Stop a local search when the simplex's errors spread less than this fraction
    /// of the best.
    pub tolerance: f64,
    /// Cells of the coarse model; `None` for [`DEFAULT_COARSE_CELLS`] (or the case's
    /// own cells when fewer).
    pub coarse_cells: Option<usize>,
    /// Refinements on the case's own cells, each around one of the best distinct
    /// coarse results (module docs, step 4). Default 1: on the six hardest records of
    /// the recovery benchmark 2 brought two of them within 5 % and one further off,
    /// at 1.4 times the time.
    pub refinements: usize,
    /// Most rounds of each refinement.
    pub refinement_rounds: usize,
    /// Most simulations of the Nelder-Mead search on the case's own cells from each
    /// coarse result before it is refined (module docs, step 4); 0 for none. The
    /// coarse model's optimum lies off the fine one's by more than the refinement's
    /// box on some records (a noiseless Well B start-up under the recorded-speed
    /// drive: f_rat +2.8 %).
    pub polish_evaluations: usize,
    /// Compare only the initial window on the coarse model (steps 2 and 3) when it
    /// is coarser than the case's cells: its later cycles differ most from theirs.
    /// Set for the tracked-speed drive ([`SearchSettings::for_drive`]), whose
    /// objective on the case's cells is smooth enough near the truth for the polish
    /// to take the subsequent window in.
    pub coarse_initial_window_only: bool,
    /// Polish in the logarithms of μ, μ f_rat and ω_c instead of the parameters
    /// scaled to their bounds: the valley along μ f_rat ≈ constant is then an axis.
    pub polish_along_valley: bool,
    /// Count a local search as converged also when its result on the case's own cells
    /// comes within this fraction of the best there ([`CONVERGED_ON_CELLS_FRACTION`]
    /// under the tracked-speed drive); `None` for the coarse model's errors alone.
    /// Not under the prescribed speed, whose errors at unpolished points are the
    /// noise's lottery: with 0.2 there it flagged μ and f_rat on three records within
    /// 3 % of the truth (#8, #17, #18).
    pub converged_on_cells: Option<f64>,
}

/// The work of one fit's search, in simulations of the whole compared record on the
/// case's cells, when its cost is checked before it starts
/// ([`Problem::trial_estimate`] times this, with the refits' on top,
/// [`crate::refits::planned_simulations`]). On the recovery benchmark (`SEED=0..3`)
/// a fit's simulations, each counted at its cells squared times its duration (the
/// coarse model's at about 1/25 of the case's, a stopped trial in full), came to
/// 140-160 such runs for most records and up to 772 for those that run search step
/// 5 (`SEED=1`'s #13; #6 620, #9 558, #20 527 with the benchmark's noise): at most
/// this, with room.
pub const PLANNED_SIMULATIONS: usize = 1000;

/// The simulations a fit of `parameters` parameters with `search` and `refits` refits
/// is checked for before it starts: [`PLANNED_SIMULATIONS`] and the refits'
/// ([`crate::refits::planned_simulations`]).
pub fn planned_fit_simulations(search: &SearchSettings, parameters: usize, refits: usize) -> usize {
    PLANNED_SIMULATIONS + crate::refits::planned_simulations(search, parameters, refits)
}

/// Cells of the coarse model by default: a simulation costs about the square of the
/// cells, so 200 cells run about 25 times faster than 1000.
pub const DEFAULT_COARSE_CELLS: usize = 200;

impl Default for SearchSettings {
    /// The search of the default drive: [`SearchSettings::for_drive`] of
    /// [`DriveMode::default`].
    fn default() -> Self {
        Self::for_drive(DriveMode::default())
    }
}

impl SearchSettings {
    /// The search under a prescribed or controlled speed ([`DriveMode::RecordedSpeed`],
    /// [`DriveMode::Controller`]).
    fn prescribed() -> Self {
        Self {
            starts: 8,
            max_evaluations: 40,
            tolerance: 1e-3,
            coarse_cells: None,
            refinements: 1,
            refinement_rounds: 2,
            polish_evaluations: 40,
            coarse_initial_window_only: false,
            polish_along_valley: false,
            converged_on_cells: None,
        }
    }

    /// The default search for a drive. Under [`DriveMode::TrackedSpeed`] the coarse
    /// stage compares the initial window alone, from 12 starts, and the polish takes
    /// up to 80 trials along the μ f_rat valley: on the recovery benchmark that
    /// brought 20 of 22 records within 5 % and left 3 above 1.2 times the yardstick,
    /// against 17 and 8 with the prescribed speed's settings (docs/sweep-and-fit.md).
    pub fn for_drive(drive: DriveMode) -> Self {
        match drive {
            DriveMode::TrackedSpeed => Self {
                starts: 12,
                polish_evaluations: 80,
                coarse_initial_window_only: true,
                polish_along_valley: true,
                converged_on_cells: Some(CONVERGED_ON_CELLS_FRACTION),
                ..Self::prescribed()
            },
            DriveMode::RecordedSpeed | DriveMode::Controller => Self::prescribed(),
        }
    }

    /// [`SearchSettings::for_drive`] with `starts` local searches where given (the
    /// `--starts` of the command line and Python).
    pub fn for_drive_with_starts(drive: DriveMode, starts: Option<usize>) -> Self {
        let search = Self::for_drive(drive);
        Self {
            starts: starts.unwrap_or(search.starts),
            ..search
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
    /// (module docs, step 6), a sensitivity that understates the actual error several
    /// times; `None` if the curvature is singular there.
    pub local_standard_error: Option<f64>,
    /// Standard deviation of this parameter's estimate over the converged local
    /// searches on the coarse model: those that ended within [`CONVERGED_FRACTION`]
    /// of the best objective there, or (with [`SearchSettings::converged_on_cells`])
    /// whose result comes within that fraction of the best on the case's own cells;
    /// `None` when fewer than two did.
    pub start_spread: Option<f64>,
    /// The bounds searched.
    pub lower: f64,
    /// Upper bound searched.
    pub upper: f64,
    /// True when the estimate lies on a bound (within [`AT_BOUND_FRACTION`] of the
    /// range).
    pub at_bound: bool,
    /// True when the record pins the parameter ([`Unpinned::of`]): its local
    /// standard error is at most [`PINNED_FRACTION`] of its value and its spread over
    /// the converged starts at most [`SPREAD_FRACTION`] of it (ω_c often is not
    /// pinned).
    pub pinned: bool,
}

/// What a fit found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitResult {
    /// The estimates, in the order of the problem's parameters.
    pub estimates: Vec<Estimate>,
    /// The error at the estimates.
    pub best: Evaluation,
    /// The best coarse-grid point (its error is on the coarse model).
    pub grid_best: Evaluation,
    /// The first guesses from the record's physics.
    pub first_guess: FirstGuess,
    /// Cells of the coarse model the grid and the first local searches ran on.
    pub coarse_cells: usize,
    /// Correlation matrix of the estimates (rows and columns in parameter order);
    /// `None` if the curvature is singular.
    pub correlation: Option<Vec<Vec<f64>>>,
    /// Converged local searches (those [`Estimate::start_spread`] is over).
    pub converged_starts: usize,
    /// Simulations run: grid, local searches and uncertainty.
    pub simulations: usize,
    /// Of those, on the coarse grid.
    pub grid_simulations: usize,
    /// Simulations that failed (a blown-up run) and were scored as bad.
    pub failed_simulations: usize,
    /// Record time \[s\] at which both error windows were cut, because a change of
    /// [`HORIZON_STEP`] in μ changes the simulated torque there by more
    /// than [`HORIZON_FRACTION`] of its peak: beyond it the model does not predict the
    /// record from friction known to a fraction of a percent (module docs, step 4).
    /// `None` when the windows are the problem's own. The error and the estimates are
    /// those of the problem cut there ([`FitResult::compared_problem`]).
    pub compared_until_s: Option<f64>,
    /// The error the record's noise alone leaves ([`Problem::noise_floor_nm`]) \[N m\].
    pub noise_floor_nm: f64,
    /// The error at the estimates is more than [`MISFIT_FACTOR`] times the noise
    /// floor (not checked under the recorded-speed drive): the fit does not reproduce
    /// the record, and no estimate is reported pinned.
    pub misfit: bool,
}

impl FitResult {
    /// The problem as this fit compared it: `problem` (the one fitted) with its
    /// windows cut at [`FitResult::compared_until_s`], if the fit cut them.
    pub fn compared_problem(&self, problem: &Problem) -> Problem {
        match self.compared_until_s {
            Some(end_s) => problem.until(end_s),
            None => problem.clone(),
        }
    }
}

/// Progress of a search, reported as simulations finish.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchProgress {
    /// Simulations done.
    pub done: usize,
    /// The most the search will run: the stages every search runs, and those it has
    /// decided to run so far (steps 4 and 5 add theirs when they begin, so that
    /// `done / planned` can step back then).
    pub planned: usize,
}

/// Counts simulations and reports progress; a failed run is scored as very bad
/// rather than stopping the search.
pub(crate) struct Scorer<'a, F: Fn(SearchProgress) + Sync> {
    done: AtomicUsize,
    failed: AtomicUsize,
    planned: AtomicUsize,
    progress: &'a F,
}

/// A trial is stopped after the initial window once that window alone puts its error
/// above this many times the best its own local search has found.
const ABORT_FACTOR: f64 = 2.0;

/// Error given to a simulation that failed \[N m\].
const FAILED_NM: f64 = 1e30;

impl<'a, F: Fn(SearchProgress) + Sync> Scorer<'a, F> {
    /// A scorer that plans `planned` simulations and reports to `progress`.
    pub(crate) fn new(planned: usize, progress: &'a F) -> Self {
        Self {
            done: AtomicUsize::new(0),
            failed: AtomicUsize::new(0),
            planned: AtomicUsize::new(planned),
            progress,
        }
    }

    /// Simulations done.
    pub(crate) fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    pub(crate) fn evaluate(&self, problem: &Problem, values: &[f64], limit_nm: f64) -> Evaluation {
        let out = problem
            .evaluate_within(values, limit_nm)
            .unwrap_or_else(|_| {
                self.failed.fetch_add(1, Ordering::Relaxed);
                Evaluation::failed(values, FAILED_NM)
            });
        self.tick();
        out
    }

    fn tick(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        (self.progress)(SearchProgress {
            done,
            planned: self.planned.load(Ordering::Relaxed),
        });
    }

    /// A stage of at most `simulations` more is to run.
    fn plan(&self, simulations: usize) {
        self.planned.fetch_add(simulations, Ordering::Relaxed);
    }
}

/// Nelder-Mead's view of one local search: scaled coordinates, bounds by penalty,
/// trials abandoned against this search's own best (so that the result does not
/// depend on what other searches running beside it found).
struct Scaled<'a, 's, F: Fn(SearchProgress) + Sync> {
    scorer: &'s Scorer<'a, F>,
    problem: &'s Problem,
    best: std::sync::Mutex<Evaluation>,
    frame: Frame,
}

/// The coordinates a local search moves in.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Frame {
    /// Each parameter scaled to its bounds, u = (θ − lower)/(upper − lower).
    Bounds,
    /// Logarithms, with f_rat replaced by the dynamic coefficient μ f_rat (`mu` and
    /// `ratio` their indices): the valley along μ f_rat ≈ constant is then an axis.
    /// A parameter that may be 0 or less (the locked-in torque) stays scaled to its
    /// bounds.
    Valley { mu: usize, ratio: usize },
}

impl Frame {
    /// The coordinates of `values`.
    fn forward(self, bounds: &[Bounded], values: &[f64]) -> Vec<f64> {
        let scaled = |j: usize| (values[j] - bounds[j].lower) / bounds[j].range();
        match self {
            Frame::Bounds => (0..values.len()).map(scaled).collect(),
            Frame::Valley { mu, ratio } => (0..values.len())
                .map(|j| match j {
                    _ if j == ratio => (values[mu] * values[ratio]).ln(),
                    _ if bounds[j].lower > 0.0 => values[j].ln(),
                    _ => scaled(j),
                })
                .collect(),
        }
    }

    /// The coordinates `x` as each parameter scaled to its bounds (not yet clipped):
    /// `x` itself in [`Frame::Bounds`].
    fn unit(self, bounds: &[Bounded], x: &[f64]) -> Vec<f64> {
        match self {
            Frame::Bounds => x.to_vec(),
            Frame::Valley { .. } => self
                .back(bounds, x)
                .iter()
                .zip(bounds)
                .map(|(v, b)| (v - b.lower) / b.range())
                .collect(),
        }
    }

    /// The parameter values at the coordinates `x` (not yet clipped to the bounds).
    fn back(self, bounds: &[Bounded], x: &[f64]) -> Vec<f64> {
        let scaled = |j: usize| bounds[j].lower + x[j] * bounds[j].range();
        match self {
            Frame::Bounds => (0..x.len()).map(scaled).collect(),
            Frame::Valley { mu, ratio } => (0..x.len())
                .map(|j| match j {
                    _ if j == ratio => (x[ratio] - x[mu]).exp(),
                    _ if bounds[j].lower > 0.0 => x[j].exp(),
                    _ => scaled(j),
                })
                .collect(),
        }
    }
}

/// One trial of a local search before it is committed: the evaluation and the
/// limit it was stopped against.
struct ScaledTrial {
    evaluation: Evaluation,
    limit_nm: f64,
}

impl<F: Fn(SearchProgress) + Sync> Scaled<'_, '_, F> {
    /// The parameter values of the scaled point `u` inside the bounds, and the
    /// squared distance by which `u` lies outside them.
    fn values(&self, x: &[f64]) -> (Vec<f64>, f64) {
        let bounds = self.problem.parameters();
        let mut outside = 0.0;
        let values = self
            .frame
            .unit(bounds, x)
            .iter()
            .zip(bounds)
            .map(|(&ui, b)| {
                let c = ui.clamp(0.0, 1.0);
                outside += (ui - c) * (ui - c);
                b.lower + c * b.range()
            })
            .collect();
        (values, outside)
    }

    fn limit_nm(&self) -> f64 {
        ABORT_FACTOR
            * self
                .best
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .objective_nm
    }
}

impl<F: Fn(SearchProgress) + Sync> Objective for Scaled<'_, '_, F> {
    type Trial = ScaledTrial;

    fn trial(&self, u: &[f64]) -> ScaledTrial {
        let limit_nm = self.limit_nm();
        let (values, _) = self.values(u);
        ScaledTrial {
            evaluation: self.scorer.evaluate(self.problem, &values, limit_nm),
            limit_nm,
        }
    }

    fn commit(&self, u: &[f64], trial: ScaledTrial) -> f64 {
        let limit_nm = self.limit_nm();
        let (values, outside) = self.values(u);
        // A trial run before a better point lowered the limit is what its own turn
        // would have given: a complete run that the lower limit would have stopped is
        // cut to its lower bound; a failed run, which might have been stopped before
        // it failed, is run again.
        let failed = trial.evaluation.objective_nm == FAILED_NM;
        let e = if trial.limit_nm == limit_nm {
            trial.evaluation
        } else if failed {
            self.scorer.evaluate(self.problem, &values, limit_nm)
        } else {
            self.problem.stopped_at(&trial.evaluation, limit_nm)
        };
        let cost = e.objective_nm * (1.0 + 100.0 * outside);
        if outside == 0.0 && e.complete {
            let mut best = self.best.lock().unwrap_or_else(|e| e.into_inner());
            if e.objective_nm < best.objective_nm {
                *best = e;
            }
        }
        cost
    }
}

/// The first guesses of a search, from the physics of the record (module docs,
/// step 1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FirstGuess {
    /// μ₀ from the break-off peak of the record's string torque.
    pub static_coefficient: Option<f64>,
    /// f_rat₀ from the mean string torque after the break-off against its peak.
    pub dynamic_ratio: Option<f64>,
}

/// The record's string-torque break-off peak \[N m\] and the mean string torque from
/// one period after it to the end of the compared windows \[N m\].
fn record_torques(problem: &Problem) -> (f64, Option<f64>) {
    let t = &problem.record().time_s;
    let tau = problem.string_torque_nm();
    let w = problem.windows();
    let i = t.partition_point(|&x| x < w.peak_time_s).min(t.len() - 1);
    let later = &tau[w.subsequent.clone()];
    let mean = (!later.is_empty()).then(|| later.iter().sum::<f64>() / later.len() as f64);
    (tau[i], mean)
}

/// μ₀ and f_rat₀ (module docs, step 1): μ₀ the μ whose break-off torque (paper
/// eq. 27, affine in μ) is the record's string-torque peak; f_rat₀ the mean string
/// torque over the subsequent window against that peak. No simulation.
pub fn first_guess(problem: &Problem) -> FirstGuess {
    let (peak, later) = record_torques(problem);
    let ratio = later.map(|m| (m / peak).clamp(0.05, 1.0));
    let at = |mu: f64| -> Option<f64> {
        let mut spec = problem.base().clone();
        Parameter::StaticCoefficient.set(&mut spec, mu);
        let case = stickslip::Case::new(&spec).ok()?;
        Some(stickslip::analysis::break_off_torque_nm(&case.model, 0.0))
    };
    let statics = (|| {
        let (t0, t1) = (at(0.0)?, at(1.0)?);
        let slope = t1 - t0;
        (slope > 0.0 && peak > t0).then(|| (peak - t0) / slope)
    })();
    let Some(mu_static) = statics else {
        return FirstGuess {
            static_coefficient: None,
            dynamic_ratio: ratio,
        };
    };
    FirstGuess {
        static_coefficient: Some(mu_static),
        dynamic_ratio: ratio,
    }
}

/// Simulations [`first_guess`] runs.
const FIRST_GUESS_SIMULATIONS: usize = 0;

/// μ spans this factor either way of μ₀ on the coarse grid.
pub const MU_SPAN: f64 = 1.3;

/// f_rat spans this much either way of f_rat₀ on the coarse grid.
pub const RATIO_SPAN: f64 = 0.3;

/// Coarse-grid points by parameter (μ, f_rat, ω_c, locked-in torque).
const GRID_POINTS: [usize; 4] = [6, 9, 6, 3];

/// The coarse-grid values of each parameter (module docs, step 2): μ log-spaced
/// within a factor [`MU_SPAN`] of μ₀, f_rat within ±[`RATIO_SPAN`] of f_rat₀, ω_c
/// log-spaced over its bounds. A bracket that the bounds cut to less than half of
/// itself and of the bounds is replaced by the bounds, so that a grid never
/// collapses inside tight bounds.
pub fn coarse_grid(problem: &Problem, guess: &FirstGuess) -> Vec<Vec<f64>> {
    problem
        .parameters()
        .iter()
        .map(|b| {
            let (lo, hi, log) = match b.parameter {
                Parameter::StaticCoefficient => match guess.static_coefficient {
                    Some(m) => (m / MU_SPAN, m * MU_SPAN, true),
                    None => (b.lower, b.upper, true),
                },
                Parameter::DynamicRatio => match guess.dynamic_ratio {
                    Some(f) => (f - RATIO_SPAN, f + RATIO_SPAN, false),
                    None => (b.lower, b.upper, false),
                },
                Parameter::ThresholdSpeed => (b.lower, b.upper, true),
                Parameter::LockedTorqueFraction => (b.lower, b.upper, false),
            };
            // A bracket the bounds cut to less than half of itself and of the bounds
            // (a first guess outside tight bounds) becomes the bounds.
            let (mut lo_c, mut hi_c) = (b.clamp(lo), b.clamp(hi));
            if hi_c - lo_c < 0.5 * (hi - lo).min(b.range()) {
                (lo_c, hi_c) = (b.lower, b.upper);
            }
            let (lo, hi) = (lo_c, hi_c);
            let points = match Parameter::ALL.iter().position(|&p| p == b.parameter) {
                Some(k) if b.grid_points == b.parameter.default_grid_points() => GRID_POINTS[k],
                _ => b.grid_points,
            };
            match points {
                1 => vec![0.5 * (lo + hi)],
                n if log => log_spaced(lo, hi, n),
                n => linspace(lo, hi, n),
            }
        })
        .collect()
}

/// Simulations of one peak-matched grid point (`match_peak`).
const MATCH_SIMULATIONS: usize = 3;

/// The local searches' initial simplex step in μ, as a fraction of its value.
const MU_STEP: f64 = 0.05;

/// The grid point `values` (μ, at index `j`, unset) with μ matched to the record's
/// break-off peak (module docs, step 2): simulated at μ₀, at μ₀ times the ratio of
/// the record's peak to that run's, and at the secant's μ through the two; all three
/// evaluations are returned.
fn match_peak<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    problem: &Problem,
    values: &[f64],
    j: usize,
    mu0: f64,
) -> Vec<Evaluation> {
    let b = problem.parameters()[j];
    let (target, _) = record_torques(problem);
    let run = |mu: f64| -> (Evaluation, Option<f64>) {
        let mut v = values.to_vec();
        v[j] = b.clamp(mu);
        let out = problem.simulate(&v).ok().map(|trend| {
            let simulated = problem.compared_torque(&trend.time_s, &trend.motor_torque_nm);
            (
                problem.evaluation(&v, &simulated),
                surface_peak_nm(problem, &trend),
            )
        });
        scorer.tick();
        match out {
            Some((e, peak)) => (e, peak),
            None => {
                scorer.failed.fetch_add(1, Ordering::Relaxed);
                (Evaluation::failed(&v, FAILED_NM), None)
            }
        }
    };
    let (ea, pa) = run(mu0);
    let mu_a = ea.values[j];
    let mut out = vec![ea];
    let Some(pa) = pa.filter(|p| *p > 0.0) else {
        return out;
    };
    let mu_b = mu_a * target / pa;
    let (eb, pb) = run(mu_b);
    let mu_b = eb.values[j];
    out.push(eb);
    let Some(pb) = pb else { return out };
    let slope = (pb - pa) / (mu_b - mu_a);
    if slope > 0.0 && slope.is_finite() {
        let mu_c = mu_b + (target - pb) / slope;
        out.push(run(mu_c).0);
    }
    out
}

/// The largest string torque at the surface of a simulated `trend` over the
/// initial window, smoothed as the record's string torque is \[N m\].
fn surface_peak_nm(problem: &Problem, trend: &stickslip::Trend) -> Option<f64> {
    let width = problem
        .settings()
        .smoothing_s
        .max(crate::problem::STRING_TORQUE_SMOOTHING_S);
    let smooth = crate::problem::moving_average(
        &trend.time_s,
        &trend.surface_torque_nm,
        width,
        crate::problem::Ends::Shrink,
    );
    let end = problem.windows().initial_s.1;
    let rows = trend.time_s.partition_point(|&x| x <= end);
    smooth[..rows].iter().copied().reduce(f64::max)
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

/// The most simulations a polish of `trials` trials runs: its start, and a trial
/// beside each one when it speculates (used or not).
pub(crate) fn polish_runs(trials: usize) -> usize {
    2 * trials + 1
}

/// The simulations of `rounds` rounds of the refinement of `parameters` parameters:
/// the 3ᵖ points of its box and the quadratic's minimum, each round.
pub(crate) fn refinement_runs(rounds: usize, parameters: usize) -> usize {
    rounds * (3usize.pow(parameters as u32) + 1)
}

/// Fit the problem's parameters to its record (module docs), running simulations in
/// parallel on rayon's current pool. `progress` is called after every simulation.
/// The result does not depend on the number of threads.
pub fn fit(
    problem: &Problem,
    settings: &SearchSettings,
    progress: &(impl Fn(SearchProgress) + Sync),
) -> Result<FitResult, FitError> {
    if settings.starts == 0 || settings.max_evaluations == 0 || settings.refinement_rounds == 0 {
        return Err(FitError::BadSetting {
            name: "starts / max_evaluations / refinement_rounds",
            value: 0.0,
            allowed: "all must be at least 1",
        });
    }
    if !(settings.tolerance >= 0.0 && settings.tolerance.is_finite()) {
        return Err(FitError::BadSetting {
            name: "tolerance",
            value: settings.tolerance,
            allowed: "must be 0 or more",
        });
    }
    if settings.coarse_cells.is_some_and(|c| c < 10) {
        return Err(FitError::BadSetting {
            name: "coarse_cells",
            value: settings.coarse_cells.unwrap_or(0) as f64,
            allowed: "must be at least 10",
        });
    }
    let bounds = problem.parameters();
    let coarse_cells = settings
        .coarse_cells
        .unwrap_or(DEFAULT_COARSE_CELLS)
        .min(problem.cells());
    let coarse = problem.with_cells(coarse_cells)?;
    // Only a coarser model's later cycles differ from the case's cells.
    let coarse = if settings.coarse_initial_window_only && coarse_cells < problem.cells() {
        coarse.initial_window_only()
    } else {
        coarse
    };
    let guess = first_guess(&coarse);
    let axes = coarse_grid(&coarse, &guess);
    let mu = bounds
        .iter()
        .position(|b| b.parameter == Parameter::StaticCoefficient);
    // With μ among the parameters and a first guess of it, the grid runs over the
    // other parameters and each point's μ matches the record's break-off peak.
    let matched = mu.zip(guess.static_coefficient);
    let points = match matched {
        Some((j, _)) => {
            let mut others = axes.clone();
            others[j] = vec![f64::NAN];
            product(&others)
        }
        None => product(&axes),
    };
    let per_point = if matched.is_some() {
        MATCH_SIMULATIONS
    } else {
        1
    };
    let starts = settings.starts.min(points.len() * per_point);
    // The simulations of a refinement, a polish, a profile and a horizon (the point
    // and μ either side): the plan of every search, and what the stages of steps 4
    // and 5 add to it when they run. A polish that speculates runs up to twice its
    // trials (a trial beside each one, used or not) and its start.
    let refinement = refinement_runs(settings.refinement_rounds, bounds.len());
    let (polishing, profile, horizon_runs) = (
        polish_runs(settings.polish_evaluations),
        PROFILE_FACTORS.len(),
        3,
    );
    let scorer = Scorer {
        done: AtomicUsize::new(FIRST_GUESS_SIMULATIONS),
        failed: AtomicUsize::new(0),
        planned: AtomicUsize::new(
            FIRST_GUESS_SIMULATIONS
                + points.len() * per_point
                + starts * settings.max_evaluations
                + starts
                + (settings.refinements + 1) * settings.polish_evaluations
                + (settings.refinements + 1) * refinement
                + 2 * profile
                + 2 * bounds.len()
                + 1,
        ),
        progress,
    };

    // Step 2: the coarse grid, every point simulated in full.
    let mut grid: Vec<Evaluation> = match matched {
        Some((j, mu0)) => points
            .par_iter()
            .flat_map_iter(|v| match_peak(&scorer, &coarse, v, j, mu0))
            .collect(),
        None => points
            .par_iter()
            .map(|v| scorer.evaluate(&coarse, v, f64::INFINITY))
            .collect(),
    };
    let grid_simulations = grid.len();
    grid.sort_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm));
    let grid_best = grid[0].clone();

    // Step 3: local searches on the coarse model from the best grid points, with an
    // initial simplex of half a grid spacing (μ: MU_STEP of its value).
    let spacing: Vec<f64> = axes
        .iter()
        .zip(bounds)
        .enumerate()
        .map(|(k, (axis, b))| match axis.len() {
            _ if matched.is_some_and(|(j, _)| j == k) => {
                2.0 * MU_STEP * grid_best.values[k] / b.range()
            }
            0 | 1 => 0.25,
            n => (axis[n - 1] - axis[0]) / (n - 1) as f64 / b.range(),
        })
        .collect();
    let chosen = choose_starts(&grid, starts);
    let coarse_results = chosen
        .par_iter()
        .map(|start| {
            let steps: Vec<f64> = spacing.iter().map(|h| 0.5 * h).collect();
            local_search(
                &scorer,
                &coarse,
                start,
                Frame::Bounds,
                &steps,
                settings.max_evaluations,
                settings.tolerance,
                // Starts run side by side already: no trials on a guess.
                false,
            )
        })
        .collect::<Vec<_>>();
    let mut coarse_best: Vec<Evaluation> = coarse_results;
    coarse_best.sort_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm));
    // Step 4: the refinement on the case's own cells around the best distinct coarse
    // results (apart by more than a refinement box), each polished first; the best
    // refined point wins. Every coarse result is simulated on the case's cells: the
    // coarse model ranks the valleys otherwise than the case's cells on some records,
    // so the best there, when it is not the coarse model's best, is polished beside
    // it (a race: the unpolished errors do not rank the valleys either), and the
    // better polish goes on.
    let on_cells: Vec<Evaluation> = coarse_best
        .par_iter()
        .map(|e| scorer.evaluate(problem, &e.values, f64::INFINITY))
        .collect();
    // The converged local searches: near the best on the coarse model, or on the
    // case's cells (`on_cells` is in the order of `coarse_best`).
    let best_cell = on_cells
        .iter()
        .min_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm));
    let best_on_cells = best_cell.map_or(f64::INFINITY, |e| e.objective_nm);
    let converged: Vec<&Evaluation> = coarse_best
        .iter()
        .zip(&on_cells)
        .filter(|(e, c)| {
            e.objective_nm <= (1.0 + CONVERGED_FRACTION) * coarse_best[0].objective_nm
                || settings
                    .converged_on_cells
                    .is_some_and(|f| c.objective_nm <= (1.0 + f) * best_on_cells)
        })
        .map(|(e, _)| e)
        .collect();
    let spread = |j: usize| -> Option<f64> {
        let m = converged.len();
        (m >= 2).then(|| {
            let mean = converged.iter().map(|e| e.values[j]).sum::<f64>() / m as f64;
            let ss: f64 = converged.iter().map(|e| (e.values[j] - mean).powi(2)).sum();
            (ss / (m - 1) as f64).sqrt()
        })
    };
    // Step 4, when the converged coarse searches disagree on μ: whether the model
    // predicts the whole compared record near them; if not, both windows end where
    // it stops (module docs).
    let mu_unsettled = mu.zip(best_cell).is_some_and(|(j, best)| {
        spread(j).is_some_and(|s| s > SPREAD_FRACTION * best.values[j].abs())
    });
    let horizon = if mu_unsettled {
        scorer.plan(
            horizon_runs * converged.len() + coarse_best.len() + profile + polishing + refinement,
        );
        let j = mu.unwrap_or(0);
        converged
            .par_iter()
            .filter_map(|e| horizon_s(&scorer, problem, &e.values, j))
            .min_by(f64::total_cmp)
    } else {
        None
    };
    let cut;
    let (problem, on_cells) = match horizon {
        Some(h) => {
            cut = problem.until(h);
            let again: Vec<Evaluation> = coarse_best
                .par_iter()
                .map(|e| scorer.evaluate(&cut, &e.values, f64::INFINITY))
                .collect();
            (&cut, again)
        }
        None => (problem, on_cells),
    };
    let best_cell = on_cells
        .iter()
        .min_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm));
    let mut seeds: Vec<&Evaluation> = Vec::new();
    for e in &on_cells {
        if seeds.iter().all(|s| distinct(s, e)) && seeds.len() < settings.refinements {
            seeds.push(e);
        }
    }
    let rival = best_cell
        .filter(|e| e.objective_nm < on_cells[0].objective_nm && distinct(e, &on_cells[0]));
    // Without such a rival, the lowest point of the profile along ω_c from the seed
    // (step 5), when it lies below PROFILE_RIVAL_FRACTION of the seed's error, is the
    // rival: the coarse model does not rank the valleys along ω_c either.
    let profiled = match rival {
        Some(_) => None,
        None => seeds.first().and_then(|seed| {
            profile_below(
                &scorer,
                problem,
                seed,
                PROFILE_RIVAL_FRACTION * seed.objective_nm,
                Profile::ThresholdSpeed,
            )
        }),
    };
    let rival = rival.or(profiled.as_ref());
    let (best, quadratic) = seeds
        .iter()
        .enumerate()
        .map(|(i, seed)| {
            let polished = match rival.filter(|_| i == 0) {
                // Two searches side by side: no trials on a guess.
                Some(rival) => {
                    let half = SearchSettings {
                        polish_evaluations: settings.polish_evaluations.div_ceil(2),
                        ..settings.clone()
                    };
                    let (a, b) = rayon::join(
                        || polish(&scorer, problem, seed, &half, false),
                        || polish(&scorer, problem, rival, &half, false),
                    );
                    let (a, b) = (a?, b?);
                    let leader = if b.objective_nm < a.objective_nm {
                        b
                    } else {
                        a
                    };
                    let rest = SearchSettings {
                        polish_evaluations: settings.polish_evaluations - half.polish_evaluations,
                        ..settings.clone()
                    };
                    polish(&scorer, problem, &leader, &rest, true)?
                }
                None => polish(&scorer, problem, seed, settings, true)?,
            };
            Ok(refine(
                &scorer,
                problem,
                &polished,
                settings.refinement_rounds,
            ))
        })
        .collect::<Result<Vec<_>, FitError>>()?
        .into_iter()
        .min_by(|a, b| a.0.objective_nm.total_cmp(&b.0.objective_nm))
        .ok_or_else(|| FitError::Optimiser("no coarse result to refine".into()))?;
    // A lower point of a profile, refined (polished first when `polished`), is the
    // result when it ends lower than `current`.
    let descend = |problem: &Problem,
                   current: (Evaluation, Option<Quadratic>),
                   lower: Option<Evaluation>,
                   polished: bool|
     -> Result<(Evaluation, Option<Quadratic>), FitError> {
        let Some(start) = lower else {
            return Ok(current);
        };
        let start = if polished {
            polish(&scorer, problem, &start, settings, true)?
        } else {
            start
        };
        let moved = refine(&scorer, problem, &start, settings.refinement_rounds);
        Ok(if moved.0.objective_nm < current.0.objective_nm {
            moved
        } else {
            current
        })
    };
    // Step 5: the error along ω_c from the refined point, a lower valley there
    // refined in turn; then, `along_mu`, the error along μ with μ f_rat held, a lower
    // point there polished and refined in turn (module docs).
    let profiles = |problem: &Problem,
                    current: (Evaluation, Option<Quadratic>),
                    along_mu: bool|
     -> Result<(Evaluation, Option<Quadratic>), FitError> {
        let at = |c: &(Evaluation, Option<Quadratic>), along| {
            profile_below(&scorer, problem, &c.0, c.0.objective_nm, along)
        };
        let lower = at(&current, Profile::ThresholdSpeed);
        let current = descend(problem, current, lower, false)?;
        if !along_mu {
            return Ok(current);
        }
        let lower = at(&current, Profile::Valley);
        descend(problem, current, lower, true)
    };
    let (best, quadratic) = profiles(problem, (best, quadratic), mu_unsettled)?;
    // Step 5, far above the noise floor with the windows whole: whether the model
    // predicts the record near the result; if not, both windows end where it stops,
    // and the result is refined and both profiles run again on what is left.
    let floor_nm = problem.noise_floor_nm();
    let whole = horizon.is_none() && problem.settings().drive != DriveMode::RecordedSpeed;
    let far = whole && best.objective_nm > RETRY_FACTOR * floor_nm;
    if far {
        scorer.plan(horizon_runs + 1 + 3 * refinement + 2 * profile + polishing);
    }
    let late = mu
        .filter(|_| far)
        .and_then(|j| horizon_s(&scorer, problem, &best.values, j));
    let late_cut;
    let (problem, horizon, (best, quadratic)) = match late {
        Some(h) => {
            late_cut = problem.until(h);
            let cut = &late_cut;
            let again = scorer.evaluate(cut, &best.values, f64::INFINITY);
            let current = refine(&scorer, cut, &again, settings.refinement_rounds);
            (cut, Some(h), profiles(cut, current, true)?)
        }
        None => (problem, horizon, (best, quadratic)),
    };
    // Step 5, still above the noise floor (on the windows compared: whole, or cut at
    // either horizon): a continuation in the windows' length. The initial window
    // alone on the case's cells has a smooth error where the whole windows' is a
    // patchwork of slips, so the result is polished on it, then on windows half a
    // period longer at a time, each from the last; the end is polished and refined on
    // the compared windows, and a lower result goes on.
    let continue_from = |current: (Evaluation, Option<Quadratic>)| {
        let ends_s = continuation_ends_s(problem, &[]);
        scorer.plan(
            ends_s.len() * (1 + polish_runs(STAGE_POLISH_EVALUATIONS)) + 1 + polishing + refinement,
        );
        let start = continuation(&scorer, problem, &current.0.values, &ends_s, settings, None)?;
        descend(problem, current, start, true)
    };
    // Step 5, a search on the build-up to the break-off, its best points continued to
    // the compared windows (module docs).
    let on_build_up = problem.until(problem.windows().rise_time_s);
    let build_up_error = |values: &[f64]| {
        scorer.plan(1);
        scorer
            .evaluate(&on_build_up, values, f64::INFINITY)
            .objective_nm
    };
    let build_up_from = |current: (Evaluation, Option<Quadratic>), own_nm: f64| {
        let starts = build_up_starts(
            &scorer,
            problem,
            &on_build_up,
            coarse_cells,
            &current.0,
            own_nm,
        )?;
        let ends_s = continuation_ends_s(
            problem,
            &[problem.windows().rise_time_s, problem.windows().peak_time_s],
        );
        scorer.plan(
            starts.len() * (ends_s.len() * (1 + polish_runs(STAGE_POLISH_EVALUATIONS)) + 1)
                + polishing
                + refinement,
        );
        let continued = starts
            .iter()
            .map(|start| {
                let rejoin = Some(current.0.values.as_slice());
                continuation(&scorer, problem, &start.values, &ends_s, settings, rejoin)
            })
            .collect::<Result<Vec<_>, FitError>>()?
            .into_iter()
            .flatten()
            .min_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm));
        descend(problem, current, continued, true)
    };
    // The floor of the windows now compared (cut at the late horizon, if any).
    let floor_nm = problem.noise_floor_nm();
    let built_up = problem.settings().drive != DriveMode::RecordedSpeed;
    let mut current = (best, quadratic);
    // A result that misfits the build-up itself lies in a wrong valley from the
    // start, which the continuation from it does not leave: the search on the
    // build-up goes first.
    // The continuation runs on the windows compared, whole or cut at either horizon:
    // `SEED=2`'s #14 of the recovery benchmark, whose coarse results disagree on μ and
    // whose windows end at the horizon of step 4, ended at μ +23.6 % at 6.8 times the
    // floor while it ran on whole windows alone; after the continuation its search on
    // the build-up finds a start it admits, and ends at μ +1.3 %.
    let continuing = built_up && current.0.objective_nm > CONTINUATION_FACTOR * floor_nm;
    let before = continuing.then(|| (current.0.values.clone(), build_up_error(&current.0.values)));
    let lead = before
        .as_ref()
        .map(|(_, own_nm)| *own_nm)
        .filter(|&own_nm| own_nm > BUILD_UP_LEAD_FACTOR * floor_nm);
    if let Some(own_nm) = lead {
        current = build_up_from(current, own_nm)?;
    }
    if built_up && current.0.objective_nm > CONTINUATION_FACTOR * floor_nm {
        current = continue_from(current)?;
    }
    if lead.is_none() && built_up && current.0.objective_nm > BUILD_UP_FACTOR * floor_nm {
        // The result's error on the build-up, known already if the continuation
        // left it where it was.
        let own_nm = match &before {
            Some((values, own_nm)) if *values == current.0.values => *own_nm,
            _ => build_up_error(&current.0.values),
        };
        current = build_up_from(current, own_nm)?;
    }
    let (best, quadratic) = current;
    let (errors, correlation) = uncertainty(&scorer, problem, &best, quadratic.as_ref());
    // Step 6: a fit far above the record's noise floor does not reproduce the
    // record, whatever its curvature says (not under the recorded-speed drive, whose
    // prescribed speed noise sets a floor of its own).
    let misfit = problem.settings().drive != DriveMode::RecordedSpeed
        && best.objective_nm > MISFIT_FACTOR * problem.noise_floor_nm();
    let estimates = bounds
        .iter()
        .zip(&best.values)
        .enumerate()
        .map(|(j, (b, &value))| {
            let se = errors.as_ref().and_then(|e| e[j]);
            Estimate {
                parameter: b.parameter,
                value,
                local_standard_error: se,
                start_spread: spread(j),
                lower: b.lower,
                upper: b.upper,
                at_bound: (value - b.lower).min(b.upper - value) <= AT_BOUND_FRACTION * b.range(),
                pinned: !misfit && Unpinned::of(value, se, spread(j)).is_none(),
            }
        })
        .collect();
    Ok(FitResult {
        estimates,
        best,
        grid_best,
        first_guess: guess,
        coarse_cells,
        correlation,
        converged_starts: converged.len(),
        simulations: scorer.done.load(Ordering::Relaxed),
        grid_simulations,
        failed_simulations: scorer.failed.load(Ordering::Relaxed),
        compared_until_s: horizon,
        noise_floor_nm: problem.noise_floor_nm(),
        misfit,
    })
}

/// The ends of the windows of a continuation (module docs, step 5): `first` (those
/// before the initial window's end), then the initial window's end, then half a
/// period longer at a time up to the compared windows' end.
fn continuation_ends_s(problem: &Problem, first: &[f64]) -> Vec<f64> {
    let w = problem.windows();
    let half_period_s = 0.5 * w.period_s.unwrap_or(f64::INFINITY);
    let mut ends_s: Vec<f64> = first
        .iter()
        .copied()
        .filter(|&t| t > w.initial_s.0 && t < w.initial_s.1)
        .collect();
    let mut end_s = w.initial_s.1;
    while end_s < w.subsequent_s.1 {
        ends_s.push(end_s);
        end_s += half_period_s;
    }
    ends_s
}

/// A continuation in the windows' length (module docs, step 5): `from` polished on
/// the windows ending at each of `ends_s` in turn, each polish from the last; the end
/// evaluated on the compared windows. None when a stage ends within
/// [`REJOIN_FRACTION`] of `rejoin`'s μ and f_rat (a result the continuation would
/// come back to).
fn continuation<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    problem: &Problem,
    from: &[f64],
    ends_s: &[f64],
    settings: &SearchSettings,
    rejoin: Option<&[f64]>,
) -> Result<Option<Evaluation>, FitError> {
    let stage_settings = SearchSettings {
        polish_evaluations: STAGE_POLISH_EVALUATIONS,
        ..settings.clone()
    };
    let bounds = problem.parameters();
    let rejoined = |values: &[f64], result: &[f64]| {
        bounds.iter().enumerate().all(|(j, b)| {
            !matches!(
                b.parameter,
                Parameter::StaticCoefficient | Parameter::DynamicRatio
            ) || (values[j] - result[j]).abs() <= REJOIN_FRACTION * result[j].abs()
        })
    };
    let mut led = from.to_vec();
    for &end_s in ends_s {
        let stage = problem.until(end_s);
        let seed = scorer.evaluate(&stage, &led, f64::INFINITY);
        led = polish(scorer, &stage, &seed, &stage_settings, true)?.values;
        if rejoin.is_some_and(|result| rejoined(&led, result)) {
            return Ok(None);
        }
    }
    Ok(Some(scorer.evaluate(problem, &led, f64::INFINITY)))
}

/// The starts of the search on the build-up (module docs, step 5): a grid on the
/// coarse model, compared up to the rise to the break-off, over f_rat and ω_c across
/// their bounds and the dynamic coefficient μ f_rat near `best`'s; its
/// [`BUILD_UP_STARTS`] best points apart by more than a refinement box, kept where on
/// the case's cells (`on_build_up`, the problem compared up to the rise) they fit the
/// build-up within [`BUILD_UP_ADMISSION`] times `best`'s error there, `own_nm`. None
/// without μ and f_rat among the parameters.
fn build_up_starts<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    problem: &Problem,
    on_build_up: &Problem,
    coarse_cells: usize,
    best: &Evaluation,
    own_nm: f64,
) -> Result<Vec<Evaluation>, FitError> {
    let bounds = problem.parameters();
    let index = |p: Parameter| bounds.iter().position(|b| b.parameter == p);
    let (Some(mu), Some(ratio)) = (
        index(Parameter::StaticCoefficient),
        index(Parameter::DynamicRatio),
    ) else {
        return Ok(vec![]);
    };
    let threshold = index(Parameter::ThresholdSpeed);
    let log_axis = |b: &Bounded, n: usize| log_spaced(b.lower, b.upper, n);
    let ratios = log_axis(&bounds[ratio], BUILD_UP_POINTS[1]);
    let speeds = threshold.map_or(vec![f64::NAN], |k| log_axis(&bounds[k], BUILD_UP_POINTS[2]));
    let dynamic = best.values[mu] * best.values[ratio];
    let mut points = vec![];
    for &d in &BUILD_UP_DYNAMIC_FACTORS {
        for &f in &ratios {
            for &w in &speeds {
                let mut v = best.values.clone();
                v[ratio] = f;
                v[mu] = d * dynamic / f;
                if let Some(k) = threshold {
                    v[k] = w;
                }
                if (bounds[mu].lower..=bounds[mu].upper).contains(&v[mu]) {
                    points.push(v);
                }
            }
        }
    }
    let coarse = problem
        .with_cells(coarse_cells)?
        .until(problem.windows().rise_time_s);
    scorer.plan(points.len());
    let mut grid: Vec<Evaluation> = points
        .par_iter()
        .map(|v| scorer.evaluate(&coarse, v, f64::INFINITY))
        .collect();
    grid.sort_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm));
    let mut starts: Vec<Evaluation> = vec![];
    for e in grid {
        if starts.len() == BUILD_UP_STARTS {
            break;
        }
        if starts.iter().all(|s| distinct(s, &e)) {
            starts.push(e);
        }
    }
    // The coarse model misranks some points: a start that does not fit the build-up
    // on the case's cells about as well as `best` does (`own_nm`) is no lead.
    scorer.plan(starts.len());
    let on_cells: Vec<Evaluation> = starts
        .par_iter()
        .map(|s| scorer.evaluate(on_build_up, &s.values, f64::INFINITY))
        .collect();
    Ok(starts
        .into_iter()
        .zip(on_cells)
        .filter(|(_, e)| e.objective_nm <= BUILD_UP_ADMISSION * own_nm)
        .map(|(s, _)| s)
        .collect())
}

/// Whether two points lie apart by more than a refinement box in some parameter.
fn distinct(a: &Evaluation, b: &Evaluation) -> bool {
    a.values
        .iter()
        .zip(&b.values)
        .any(|(x, y)| (x - y).abs() > 2.0 * REFINE_STEPS[0] * x.abs())
}

/// A fit whose error still exceeds this many times the record's noise floor after
/// the continuation is searched again on the build-up to the break-off (module
/// docs, step 5). On the recovery benchmark's own noise that is #6, #9 and #20; at 5
/// times, tried, `SEED=1`'s #14 stays at 1.44 times its best error within ±2 % of the
/// truth (μ −0.8 %), where at 2 it ends at 0.8 times (μ +0.1 %).
pub const BUILD_UP_FACTOR: f64 = 2.0;

/// A result to be continued (more than [`CONTINUATION_FACTOR`] times the floor) whose
/// error on the build-up alone, on the case's cells, exceeds this many times the
/// record's noise floor is searched on the build-up before it is continued (module
/// docs, step 5). On the recovery benchmark with four noises that is #20 on each
/// (11.1-11.4 times) and #6 of its own noise (5.1 times), which only the build-up
/// brings in; of the results continued, the rest give 0.7-2.6 times.
pub const BUILD_UP_LEAD_FACTOR: f64 = 4.0;

/// The build-up grid's points in (μ f_rat, f_rat, ω_c) (module docs, step 5).
pub const BUILD_UP_POINTS: [usize; 3] = [5, 20, 40];

/// The build-up grid's dynamic coefficients μ f_rat, as factors of the fit's.
pub const BUILD_UP_DYNAMIC_FACTORS: [f64; BUILD_UP_POINTS[0]] = [0.94, 0.97, 1.0, 1.03, 1.06];

/// The build-up grid's best points continued to the compared windows. Two, tried,
/// gave the same results on the benchmark's #6 and #20 with its own noise and
/// `SEED=1`, at 2-4 s more each.
pub const BUILD_UP_STARTS: usize = 1;

/// A start of the search on the build-up is not continued past a stage that ends
/// within this fraction of the result's μ and of its f_rat (module docs, step 5): it
/// is back in the result's valley, about 1 % wide in μ, and would end there.
/// `SEED=1`'s #13 of the recovery benchmark, whose steps 1-4 end at μ −0.0 % but at
/// twice the floor, comes back after two of its seven stages (μ +0.2 %, f_rat
/// +0.7 %); the fit ends where it did with 4569 simulations instead of 4924. At 1 %
/// it changes no estimate of the benchmark's 96 records (four noises); on its #3 at
/// 200 cells (`tests/refits.rs`) the fit ends at μ 0.20526 and 114.75 N m instead of
/// 0.20513 and 114.68 N m, where the stopped start would have led.
pub const REJOIN_FRACTION: f64 = 0.01;

/// A start of the search on the build-up is continued only when on the case's cells
/// its error on the build-up is at most this many times the fit's own there (module
/// docs, step 5). On #9 of the recovery benchmark (3770 m, 70 rpm; the tracked
/// drive's bias keeps every fit of it at 2-7 times the floor) the build-up grid's
/// best point, at ω_c 0.17-0.18, gives 1.6-5.7 times the fit's error on the case's
/// cells with each of the four noises, and its continuation, 2-4 s, never ended
/// lower (since the change of the moving average's edges #9 reaches the search on
/// the build-up with three of the four, at 2.8-3.3 times). Of the starts that did
/// lead somewhere, `SEED=1`'s #14 lies closest, at 1.08 times (43 N m against 40),
/// and ends at μ +0.1 % from the fit's −0.8 %.
pub const BUILD_UP_ADMISSION: f64 = 1.25;

/// A fit whose error, with the windows whole, exceeds this many times the record's
/// noise floor ([`Problem::noise_floor_nm`]) is checked for a horizon at its result
/// (module docs, step 5). On the recovery benchmark's own noise that was #9 alone (7.1
/// times; its best error within ±2 % of the truth 7.2 times; it has a horizon), with
/// other noise the fits that end 2-7 % off in μ (3-17 times). Those figures of #9
/// date from before its torque offset was found ([`crate::problem::rest_offset_nm`]);
/// since then it ends at 6.9 times, its best error within ±2 % of the truth 7.3
/// times. At 2 times, tried, `SEED=1`'s #8 ends further from the truth on windows
/// cut at its horizon.
pub const RETRY_FACTOR: f64 = 3.0;

/// A fit whose error on the windows compared (whole, or cut at either horizon) still
/// exceeds this many times the record's noise floor goes through the continuation in
/// the windows' length (module docs, step 5). On the recovery benchmark's own noise
/// the fits end at 0.9-1.6 times the floor, but for #9 (3.5 times, on windows cut at
/// its horizon, where its best error within ±2 % of the truth is 5.5 times, before its
/// torque offset was found; since, 6.9 and 7.3 times); with other noise
/// the fits that end in a valley beside the truth's at 1.9-7 times (`SEED=2`'s #15 at
/// 1.92 times, μ −4.1 %: the continuation brings it to −0.05 %).
pub const CONTINUATION_FACTOR: f64 = 1.8;

/// Trials of each polish of the continuation in the windows' length on the case's
/// cells (module docs, step 5).
pub const STAGE_POLISH_EVALUATIONS: usize = 40;

/// A fit whose error exceeds this many times the record's noise floor
/// ([`Problem::noise_floor_nm`]) does not reproduce the record (module docs, step
/// 6). On the recovery benchmark the fits' errors are 0.9-1.6 times the floor, but
/// #9's (whose best error near the truth is 7.3 times it); before the search on the
/// build-up, the fits of its #20 with its own noise and other seeds, which ended
/// 28-40 % off in μ, were 19-40 times it. Its #16 given a case with the bit 580 m
/// short is 45 times it.
pub const MISFIT_FACTOR: f64 = 10.0;

/// Relative change of μ, up and down, that tells where the model stops predicting the
/// record (module docs, step 4).
pub const HORIZON_STEP: f64 = 0.002;

/// The model stops predicting the record where a [`HORIZON_STEP`] change of μ
/// changes the compared torque by more than this fraction of the record's largest
/// (compared) torque.
pub const HORIZON_FRACTION: f64 = 0.05;

/// The record time at which the simulations at `at` and at its μ (parameter `mu`)
/// changed by ±[`HORIZON_STEP`] first differ by more than [`HORIZON_FRACTION`] of the
/// record's largest torque, if that is before the end of the compared windows (and
/// not before the break-off peak and half a period after it).
fn horizon_s<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    problem: &Problem,
    at: &[f64],
    mu: usize,
) -> Option<f64> {
    let mut points = vec![at.to_vec()];
    for f in [1.0 + HORIZON_STEP, 1.0 - HORIZON_STEP] {
        let mut v = at.to_vec();
        v[mu] *= f;
        points.push(v);
    }
    let runs: Vec<Option<Vec<f64>>> = points
        .par_iter()
        .map(|v| {
            let out = problem.compared_run(v).ok();
            scorer.tick();
            out
        })
        .collect();
    let base = runs[0].as_ref()?;
    let target = problem.target_torque_nm();
    let w = problem.windows();
    let peak = target[w.initial.clone()]
        .iter()
        .chain(&target[w.subsequent.clone()])
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let end = w.initial.end.max(w.subsequent.end);
    let t = &problem.record().time_s;
    let floor_s = w.peak_time_s + 0.5 * w.period_s.unwrap_or(0.0);
    let first = runs[1..]
        .iter()
        .flatten()
        .filter_map(|b| {
            (0..end.min(b.len()).min(base.len()))
                .find(|&i| (b[i] - base[i]).abs() > HORIZON_FRACTION * peak)
        })
        .min()?;
    let h = t[first].max(floor_s);
    (h < t[end.min(t.len()) - 1]).then_some(h)
}

/// Why the record does not pin a parameter: the rule of [`Estimate::pinned`], in
/// one place for the estimate and its warning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Unpinned {
    /// The error does not rise on both sides of the estimate: no standard error.
    Flat,
    /// The local standard error exceeds [`PINNED_FRACTION`] of the estimate.
    StandardError(f64),
    /// The local searches that ended near the best spread by more than
    /// [`SPREAD_FRACTION`] of the estimate, however small its standard error.
    Spread {
        /// [`Estimate::start_spread`].
        spread: f64,
        /// [`Estimate::local_standard_error`].
        local_standard_error: f64,
    },
}

impl Unpinned {
    /// Why the record does not pin an estimate `value` with these uncertainties;
    /// `None` when it pins it. A NaN uncertainty does not pin it.
    pub fn of(
        value: f64,
        local_standard_error: Option<f64>,
        start_spread: Option<f64>,
    ) -> Option<Self> {
        let Some(se) = local_standard_error else {
            return Some(Unpinned::Flat);
        };
        if se.is_nan() || se > PINNED_FRACTION * value.abs().max(1e-9) {
            return Some(Unpinned::StandardError(se));
        }
        match start_spread {
            Some(spread) if spread.is_nan() || spread > SPREAD_FRACTION * value.abs() => {
                Some(Unpinned::Spread {
                    spread,
                    local_standard_error: se,
                })
            }
            _ => None,
        }
    }
}

/// A parameter is not pinned by the record when the local searches that ended within
/// [`CONVERGED_FRACTION`] of the best error spread by more than this fraction of its
/// value ([`Estimate::start_spread`]): the record does not tell their answers apart,
/// however small the local standard error. On the recovery benchmark that flags μ of
/// the two records whose μ ends 21 % and 31 % off the truth (spreads of 28 % and
/// 23 %), where μ's local standard errors are 0.1-0.3 % of it.
pub const SPREAD_FRACTION: f64 = 0.1;

/// A parameter is pinned by the record when its standard error is at most this
/// fraction of its value.
pub const PINNED_FRACTION: f64 = 0.25;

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

/// Nelder-Mead on `problem` from `start` with an initial simplex of `steps` (in the
/// coordinates of `frame`) along each axis, inwards where the step would leave the
/// bounds: the best point inside the bounds.
#[allow(clippy::too_many_arguments)]
fn local_search<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    problem: &Problem,
    start: &Evaluation,
    frame: Frame,
    steps: &[f64],
    budget: usize,
    tolerance: f64,
    speculate: bool,
) -> Evaluation {
    let bounds = problem.parameters();
    let x0 = frame.forward(bounds, &start.values);
    let inside = |x: &[f64]| {
        frame
            .unit(bounds, x)
            .iter()
            .all(|u| (0.0..=1.0).contains(u))
    };
    let mut simplex = vec![x0.clone()];
    for (j, &h) in steps.iter().enumerate() {
        let mut v = x0.clone();
        v[j] += h;
        if !inside(&v) {
            v[j] = x0[j] - h;
        }
        simplex.push(v);
    }
    let objective = Scaled {
        scorer,
        problem,
        best: std::sync::Mutex::new(start.clone()),
        frame,
    };
    let settings = nelder_mead::Settings {
        budget,
        sd_tolerance: tolerance * start.objective_nm.min(1e29),
        speculate,
    };
    nelder_mead::minimise(&objective, simplex, &settings);
    objective
        .best
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
}

/// Nelder-Mead on the case's own cells from `start` (a coarse result simulated on
/// these cells), with a simplex of the refinement's steps, for at most
/// `settings.polish_evaluations` simulations: the best point found (`start` if none
/// is better).
pub(crate) fn polish<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    problem: &Problem,
    start: &Evaluation,
    settings: &SearchSettings,
    speculate: bool,
) -> Result<Evaluation, FitError> {
    if settings.polish_evaluations == 0 {
        return Ok(start.clone());
    }
    let bounds = problem.parameters();
    let index = |p: Parameter| bounds.iter().position(|b| b.parameter == p);
    let frame = match (
        settings.polish_along_valley,
        index(Parameter::StaticCoefficient),
        index(Parameter::DynamicRatio),
    ) {
        (true, Some(mu), Some(ratio)) => Frame::Valley { mu, ratio },
        _ => Frame::Bounds,
    };
    let steps: Vec<f64> = relative_steps(bounds, &start.values, &REFINE_STEPS, 1e-3)
        .iter()
        .zip(bounds)
        .zip(&start.values)
        .map(|((h, b), v)| match frame {
            Frame::Valley { .. } if b.lower > 0.0 => (1.0 + h / v).ln(),
            _ => h / b.range(),
        })
        .collect();
    Ok(local_search(
        scorer,
        problem,
        start,
        frame,
        &steps,
        settings.polish_evaluations,
        settings.tolerance,
        speculate,
    ))
}

/// Steps around `values` by parameter, from `table` (in [`Parameter::ALL`] order): a
/// fraction of each value, at least `floor` of the bound range; for the locked-in
/// torque a fraction of its range.
fn relative_steps(bounds: &[Bounded], values: &[f64], table: &[f64; 4], floor: f64) -> Vec<f64> {
    bounds
        .iter()
        .zip(values)
        .map(|(b, v)| {
            let k = Parameter::ALL
                .iter()
                .position(|&q| q == b.parameter)
                .unwrap_or(0);
            match b.parameter {
                Parameter::LockedTorqueFraction => table[k] * b.range(),
                _ => (table[k] * v.abs()).max(floor * b.range()),
            }
        })
        .collect()
}

/// Refinement steps by parameter (μ, f_rat, ω_c: fractions of the value; the
/// locked-in torque: of its range).
const REFINE_STEPS: [f64; 4] = [0.02, 0.02, 0.15, 0.05];

/// A quadratic model of E² around a centre, in the offsets z_j = (θ_j − c_j)/s_j.
#[derive(Debug, Clone)]
pub(crate) struct Quadratic {
    centre: Vec<f64>,
    steps: Vec<f64>,
    /// Gradient of E² in z at the centre \[N² m²\].
    gradient: Vec<f64>,
    /// Hessian of E² in z \[N² m²\].
    hessian: Vec<Vec<f64>>,
}

impl Quadratic {
    /// The least-squares quadratic through the complete `points` (at least the
    /// 1 + p + p(p+1)/2 terms and two more); `None` when they do not determine it.
    fn fit(centre: &[f64], steps: &[f64], points: &[Evaluation]) -> Option<Self> {
        let p = centre.len();
        let terms = 1 + p + p * (p + 1) / 2;
        let points: Vec<&Evaluation> = points.iter().filter(|e| e.complete).collect();
        if points.len() < terms + 2 {
            return None;
        }
        let row = |e: &Evaluation| -> Vec<f64> {
            let z: Vec<f64> = (0..p)
                .map(|j| (e.values[j] - centre[j]) / steps[j])
                .collect();
            let mut r = vec![1.0];
            r.extend(z.iter().copied());
            for a in 0..p {
                for b in a..p {
                    r.push(if a == b {
                        0.5 * z[a] * z[a]
                    } else {
                        z[a] * z[b]
                    });
                }
            }
            r
        };
        let mut ata = vec![vec![0.0; terms]; terms];
        let mut aty = vec![0.0; terms];
        for e in &points {
            let r = row(e);
            let y = e.objective_nm * e.objective_nm;
            for a in 0..terms {
                aty[a] += r[a] * y;
                for b in 0..terms {
                    ata[a][b] += r[a] * r[b];
                }
            }
        }
        let inv = invert(&ata)?;
        let coef: Vec<f64> = (0..terms)
            .map(|a| (0..terms).map(|b| inv[a][b] * aty[b]).sum())
            .collect();
        // The quadratic terms are in the order (a, b ≥ a) of `row`.
        let pairs: Vec<(usize, usize)> = (0..p).flat_map(|a| (a..p).map(move |b| (a, b))).collect();
        let mut hessian = vec![vec![0.0; p]; p];
        for (&(a, b), &c) in pairs.iter().zip(&coef[1 + p..]) {
            hessian[a][b] = c;
            hessian[b][a] = c;
        }
        Some(Self {
            centre: centre.to_vec(),
            steps: steps.to_vec(),
            gradient: coef[1..=p].to_vec(),
            hessian,
        })
    }

    /// True when the Hessian is positive definite (a Cholesky factorisation exists).
    fn positive_definite(&self) -> bool {
        let h = &self.hessian;
        let p = h.len();
        let mut l = vec![vec![0.0; p]; p];
        for i in 0..p {
            for j in 0..=i {
                let s: f64 = h[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
                if i == j {
                    if s <= 0.0 {
                        return false;
                    }
                    l[i][i] = s.sqrt();
                } else {
                    l[i][j] = s / l[j][j];
                }
            }
        }
        true
    }

    /// The minimum of the model, each offset held within `reach` steps of the
    /// centre; `None` unless the Hessian is positive definite.
    fn minimum(&self, reach: f64) -> Option<Vec<f64>> {
        if !self.positive_definite() {
            return None;
        }
        let h = &self.hessian;
        let p = h.len();
        let inv = invert(h)?;
        Some(
            (0..p)
                .map(|a| {
                    let z: f64 = -(0..p).map(|b| inv[a][b] * self.gradient[b]).sum::<f64>();
                    self.centre[a] + z.clamp(-reach, reach) * self.steps[a]
                })
                .collect(),
        )
    }
}

/// Step 4 of the module docs: on the case's own cells, the 3ᵖ points of a box of
/// ±1 step (REFINE_STEPS) around the centre, in parallel, a quadratic fitted to E²
/// over every point simulated so far, and its minimum (within 2 steps) simulated; a
/// new round around the best point while that best lies on the box's edge, up to
/// `rounds`. `seed`, when complete, is the centre's evaluation and is not simulated
/// again. Returns the best point and the last quadratic.
pub(crate) fn refine<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    problem: &Problem,
    seed: &Evaluation,
    rounds: usize,
) -> (Evaluation, Option<Quadratic>) {
    let bounds = problem.parameters();
    let steps = relative_steps(bounds, &seed.values, &REFINE_STEPS, 1e-3);
    let mut centre = seed.values.clone();
    let mut all: Vec<Evaluation> = Vec::new();
    let mut best: Option<Evaluation> = None;
    let mut quadratic = None;
    for _ in 0..rounds {
        let axes: Vec<Vec<f64>> = centre
            .iter()
            .zip(&steps)
            .zip(bounds)
            .map(|((c, h), b)| {
                let mut axis = vec![b.clamp(c - h), *c, b.clamp(c + h)];
                axis.dedup();
                axis
            })
            .collect();
        let points: Vec<Vec<f64>> = product(&axes)
            .into_iter()
            .filter(|v| !all.iter().any(|e| &e.values == v))
            .collect();
        let round: Vec<Evaluation> = points
            .par_iter()
            .map(|v| match seed {
                s if s.complete && &s.values == v => s.clone(),
                _ => scorer.evaluate(problem, v, f64::INFINITY),
            })
            .collect();
        all.extend(round);
        let fitted = Quadratic::fit(&centre, &steps, &all);
        // The quadratic's minimum, within 2 steps of the centre and inside the bounds
        // (at a bound the minimum of the model lies beyond it).
        let minimum = fitted.as_ref().and_then(|q| q.minimum(2.0)).map(|v| {
            v.iter()
                .zip(bounds)
                .map(|(&x, b)| b.clamp(x))
                .collect::<Vec<f64>>()
        });
        if let Some(v) = minimum
            && !all.iter().any(|e| e.values == v)
        {
            all.push(scorer.evaluate(problem, &v, f64::INFINITY));
        }
        quadratic = fitted;
        let round_best = all
            .iter()
            .filter(|e| e.complete)
            .min_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm))
            .cloned();
        let Some(round_best) = round_best else { break };
        let on_edge = round_best
            .values
            .iter()
            .zip(&centre)
            .zip(&steps)
            .any(|((v, c), h)| (v - c).abs() >= 0.99 * h);
        best = Some(round_best.clone());
        if !on_edge {
            break;
        }
        centre = round_best.values.clone();
    }
    let best = best.unwrap_or_else(|| scorer.evaluate(problem, &seed.values, f64::INFINITY));
    (best, quadratic)
}

/// Factors on ω_c of the profile's points (module docs, step 5): about ±0.1, ±0.22,
/// ±0.35 and ±0.5 in its logarithm.
pub const PROFILE_FACTORS: [f64; 8] = [0.6, 0.7, 0.8, 0.9, 1.12, 1.25, 1.4, 1.6];

/// The line a profile of the error runs along (module docs, step 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Profile {
    /// ω_c, the other parameters held.
    ThresholdSpeed,
    /// μ with the dynamic coefficient μ f_rat held (the valley of the objective),
    /// the other parameters held.
    Valley,
}

/// The lowest point below `bound_nm` of the error along `line` from `from`, at
/// [`PROFILE_FACTORS`] times its ω_c (or μ) clipped to the bounds (no point twice,
/// none at `from` itself), simulated in parallel; `None` when there is none, or the
/// line's parameters are not among the fitted ones. A point whose initial window
/// alone puts it above `bound_nm` is stopped there: a point below it runs in full.
fn profile_below<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    problem: &Problem,
    from: &Evaluation,
    bound_nm: f64,
    line: Profile,
) -> Option<Evaluation> {
    let bounds = problem.parameters();
    let index = |p: Parameter| bounds.iter().position(|b| b.parameter == p);
    let moved = |f: f64| -> Option<Vec<f64>> {
        let mut v = from.values.clone();
        match line {
            Profile::ThresholdSpeed => {
                let w = index(Parameter::ThresholdSpeed)?;
                v[w] = bounds[w].clamp(v[w] * f);
            }
            Profile::Valley => {
                let (m, r) = (
                    index(Parameter::StaticCoefficient)?,
                    index(Parameter::DynamicRatio)?,
                );
                v[m] = bounds[m].clamp(v[m] * f);
                v[r] = bounds[r].clamp(from.values[m] * from.values[r] / v[m]);
            }
        }
        Some(v)
    };
    let mut points: Vec<Vec<f64>> = Vec::new();
    for f in PROFILE_FACTORS {
        let v = moved(f)?;
        if v != from.values && !points.contains(&v) {
            points.push(v);
        }
    }
    points
        .par_iter()
        .map(|v| scorer.evaluate(problem, v, bound_nm))
        .filter(|e| e.complete && e.objective_nm < bound_nm)
        .min_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm))
}

/// The profile along ω_c from the polish's seed gives the race of step 4 a rival when
/// its lowest point has at most this fraction of the seed's error: another valley, not
/// the slope of the seed's own. On the recovery benchmark the rivals that won lay at
/// 0.32-0.40 of their seeds' errors (#8, #15, #18); those at 0.77-0.96 (#14, #16 and
/// two start-ups of the example log) changed an estimate by 0.3 % at most and cost a
/// race each (the example log's scan took 19 s instead of 15).
pub const PROFILE_RIVAL_FRACTION: f64 = 0.5;

/// Steps of the uncertainty's stencil by parameter (μ, f_rat, ω_c: fractions of the
/// value; the locked-in torque: of its range).
const STENCIL_STEPS: [f64; 4] = [0.005, 0.005, 0.05, 0.02];

/// Standard errors and correlations at `best` from the objective actually minimised
/// (module docs, step 6). Along each parameter j, E² at best ± h_j (STENCIL_STEPS,
/// 2p simulations) gives the curvature c_j = ∂²E²/∂θ_j²; with N compared rows, σ² the
/// best E² and g the residuals' correlation length (one more simulation), the error
/// with the others held is √(2 g σ² / (N c_j)). When the refinement's quadratic has a
/// positive-definite Hessian H its correlations widen these to the full covariance
/// C = 2 g σ² H⁻¹ / N (the diagonal of C scaled to the stencil's curvatures). A
/// parameter whose curvature is not positive gets no standard error (`None`): the
/// record does not pin it.
#[allow(clippy::type_complexity)]
fn uncertainty<F: Fn(SearchProgress) + Sync>(
    scorer: &Scorer<'_, F>,
    problem: &Problem,
    best: &Evaluation,
    quadratic: Option<&Quadratic>,
) -> (Option<Vec<Option<f64>>>, Option<Vec<Vec<f64>>>) {
    let bounds = problem.parameters();
    let p = bounds.len();
    let steps = relative_steps(bounds, &best.values, &STENCIL_STEPS, 1e-4);
    // 2p points of the stencil, then the residuals at the best.
    let stencil: Vec<(usize, f64)> = (0..p).flat_map(|j| [(j, -1.0), (j, 1.0)]).collect();
    let sides: Vec<(usize, f64, f64)> = stencil
        .par_iter()
        .map(|&(j, sign)| {
            let mut v = best.values.clone();
            v[j] = bounds[j].clamp(v[j] + sign * steps[j]);
            let e = scorer.evaluate(problem, &v, f64::INFINITY);
            let e2 = if e.complete {
                e.objective_nm.powi(2)
            } else {
                f64::NAN
            };
            (j, v[j] - best.values[j], e2)
        })
        .collect();
    let residuals = problem.compared_run(&best.values).ok().map(|sim| {
        let weights = problem.residual_weights();
        sim.iter()
            .zip(problem.target_torque_nm())
            .zip(&weights)
            .filter(|(_, w)| **w > 0.0)
            .map(|((s, r), _)| s - r)
            .collect::<Vec<f64>>()
    });
    scorer.tick();
    let Some(r) = residuals.filter(|r| r.len() > p) else {
        return (None, None);
    };
    let n = r.len() as f64;
    let g = correlation_factor(&r);
    let e0 = best.objective_nm.powi(2);
    let k = 2.0 * g * e0 / n;
    // Curvature of E² along each parameter through the three points (−, 0, +).
    let curvature: Vec<Option<f64>> = (0..p)
        .map(|j| {
            let side: Vec<(f64, f64)> = sides
                .iter()
                .filter(|(i, d, e2)| *i == j && *d != 0.0 && e2.is_finite())
                .map(|&(_, d, e2)| (d, e2))
                .collect();
            let [(d1, y1), (d2, y2)] = side[..] else {
                return None;
            };
            // Parabola y = e0 + b d + c d²/2 through (0, e0), (d1, y1), (d2, y2).
            let c = 2.0 * ((y1 - e0) / d1 - (y2 - e0) / d2) / (d1 - d2);
            (c > 0.0).then_some(c)
        })
        .collect();
    let se: Vec<Option<f64>> = curvature
        .iter()
        .map(|c| c.map(|c| (k / c).sqrt()))
        .collect();
    // Correlations from the refinement's quadratic, when it is positive definite.
    let corr = quadratic
        .filter(|q| q.positive_definite())
        .and_then(|q| invert(&q.hessian))
        .map(|hinv| {
            (0..p)
                .map(|a| {
                    (0..p)
                        .map(|b| hinv[a][b] / (hinv[a][a] * hinv[b][b]).sqrt())
                        .collect::<Vec<f64>>()
                })
                .collect::<Vec<_>>()
        });
    // With correlations, the error of each parameter when the others move with it:
    // the conditional error over √(1 − R²_j), R²_j = 1 − 1/(Hinv_jj H_jj).
    let se = match (&corr, quadratic) {
        (Some(_), Some(q)) => {
            let hinv = invert(&q.hessian);
            se.iter()
                .enumerate()
                .map(|(j, s)| {
                    let widen = hinv
                        .as_ref()
                        .map_or(1.0, |hi| (hi[j][j] * q.hessian[j][j]).max(1.0).sqrt());
                    s.map(|s| s * widen)
                })
                .collect()
        }
        _ => se,
    };
    (Some(se), corr)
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
    fn the_valley_frame_goes_back_to_the_same_point_and_moves_along_mu_f_rat() {
        let bounds = default_parameters(true);
        let values = [0.35, 0.6, 1.2, -0.3];
        let frame = Frame::Valley { mu: 0, ratio: 1 };
        let x = frame.forward(&bounds, &values);
        for (a, b) in frame.back(&bounds, &x).iter().zip(&values) {
            assert!((a - b).abs() < 1e-12, "{a} against {b}");
        }
        // A step along the first axis raises μ and keeps the dynamic coefficient.
        let mut moved = x.clone();
        moved[0] += 0.02f64.ln_1p();
        let v = frame.back(&bounds, &moved);
        assert!((v[0] / values[0] - 1.02).abs() < 1e-12);
        assert!((v[0] * v[1] - values[0] * values[1]).abs() < 1e-12);
        assert!((v[2] - values[2]).abs() < 1e-12 && (v[3] - values[3]).abs() < 1e-12);
        // The bounds frame is the parameters scaled to their bounds.
        let u = Frame::Bounds.forward(&bounds, &values);
        assert!((u[0] - (0.35 - 0.02) / (2.0 - 0.02)).abs() < 1e-12);
    }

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
