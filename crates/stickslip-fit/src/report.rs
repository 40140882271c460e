//! What a fit reports, computed from its result: the estimates by parameter name,
//! their local standard errors and spread over the starts, the parameters at a bound,
//! the warnings, the `--set` arguments that put the estimates into the case, the
//! simulation counts, the fitted run as it was compared with the record, and the
//! error map as a table. Printing and writing it is the caller's (`stickslip fit`
//! writes `fit.json`, `fit.png` and `error-map.csv` from it).
//!
//! It lives here, beside the search and the error map, because every figure is read
//! off their results ([`FitResult`], [`ErrorMap`], [`Problem`]'s windows); nothing in
//! it is about files or the terminal.

use crate::problem::{DROPOUT_MIN_RPM, DROPOUT_SIGMAS, Dropout, interpolate};
use crate::search::{
    AT_BOUND_FRACTION, CONVERGED_FRACTION, HORIZON_FRACTION, HORIZON_STEP, MISFIT_FACTOR,
    PINNED_FRACTION, SPREAD_FRACTION, Unpinned,
};
use crate::{ErrorMap, Evaluation, FitResult, Parameter, Problem};
use std::collections::BTreeMap;
use std::fmt;
use std::fmt::Write as _;
use stickslip::Trend;

/// The figures of a fit, by parameter name ([`Parameter::name`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The estimates.
    pub estimates: BTreeMap<&'static str, f64>,
    /// Local standard errors (search only; see [`crate::search`]).
    pub local_standard_errors: BTreeMap<&'static str, f64>,
    /// Standard deviation over the converged local searches (search only, at least
    /// two).
    pub start_spread: BTreeMap<&'static str, f64>,
    /// Converged local searches ([`crate::FitResult::converged_starts`]; search only).
    pub converged_starts: Option<usize>,
    /// Parameters whose estimate lies within [`AT_BOUND_FRACTION`] of the range of a
    /// search bound.
    pub at_bound: Vec<&'static str>,
    /// What the user should know about the estimates.
    pub warnings: Vec<Warning>,
    /// `KEY=VALUE` overrides that put the estimates into the case.
    pub set: Vec<String>,
    /// Simulations run (a map: one per point).
    pub simulations: usize,
    /// Of those, on the search's coarse grid.
    pub grid_simulations: usize,
    /// Simulations that failed.
    pub failed_simulations: usize,
}

/// A warning about a fit.
#[derive(Debug, Clone, PartialEq)]
pub enum Warning {
    /// An estimate on (within [`AT_BOUND_FRACTION`] of) a search bound.
    AtBound {
        /// The parameter.
        parameter: Parameter,
        /// Its estimate.
        value: f64,
        /// The nearer bound.
        bound: f64,
        /// Lower bound searched.
        lower: f64,
        /// Upper bound searched.
        upper: f64,
    },
    /// A parameter the record does not pin, and why ([`Unpinned::of`]).
    Unpinned {
        /// The parameter.
        parameter: Parameter,
        /// Its estimate.
        value: f64,
        /// Why the record does not pin it.
        why: Unpinned,
    },
    /// The fit does not reproduce the record ([`FitResult::misfit`]).
    Misfit {
        /// The error at the estimates \[N m\].
        error_nm: f64,
        /// The record's noise floor \[N m\].
        noise_floor_nm: f64,
    },
    /// The model does not predict the whole record: the windows were cut
    /// ([`FitResult::compared_until_s`]).
    Unpredictable {
        /// Where the windows were cut \[s\].
        until_s: f64,
        /// Where they ended before \[s\].
        windows_end_s: f64,
    },
    /// Rows whose top-drive speed was taken for the log's dropouts and replaced by
    /// their neighbours' median ([`Problem::speed_dropouts`]).
    SpeedDropouts {
        /// How many rows.
        rows: usize,
        /// The first one's time \[s, record time\].
        time_s: f64,
        /// The speed it reads \[rpm\].
        read_rpm: f64,
        /// The median of the rows around it \[rpm\].
        neighbours_rpm: f64,
    },
    /// The top drive turns slower in the whole record than drill strings are turned
    /// ([`SLOW_ROTATION_RPM`]): most often a speed in rad/s read as rpm.
    SlowRotation {
        /// The record's top speed \[rpm\] ([`Problem::top_speed_rpm`]).
        top_rpm: f64,
    },
    /// The record ends before one period after the break-off peak.
    EmptySubsequent {
        /// End of the initial window \[s\].
        end_s: f64,
        /// Time of the break-off peak \[s\].
        peak_time_s: f64,
        /// The record's period \[s\], if it shows one.
        period_s: Option<f64>,
    },
}

/// A record whose top-drive speed stays below this \[rpm\] is warned of
/// ([`Warning::SlowRotation`]): strings are rotated at tens of rpm, and a speed
/// logged in rad/s but read as rpm shows about a tenth of it (40 rpm is 4.2 rad/s).
pub const SLOW_ROTATION_RPM: f64 = 10.0;

impl Warning {
    /// The warning about a record whose top drive turns slower than strings are
    /// turned ([`SLOW_ROTATION_RPM`]); `None` for most.
    pub fn of_slow_rotation(problem: &Problem) -> Option<Self> {
        let top_rpm = problem.top_speed_rpm();
        (top_rpm < SLOW_ROTATION_RPM).then_some(Warning::SlowRotation { top_rpm })
    }

    /// The warning about the speed dropouts a fit repaired in its record; `None`
    /// when there were none.
    pub fn of_dropouts(dropouts: &[Dropout]) -> Option<Self> {
        dropouts.first().map(|d| Warning::SpeedDropouts {
            rows: dropouts.len(),
            time_s: d.time_s,
            read_rpm: d.read_rpm,
            neighbours_rpm: d.neighbours_rpm,
        })
    }
}

/// What a fit that does not reproduce its record ([`FitResult::misfit`]) says of it,
/// without the advice, which depends on where it is said ([`Warning::Misfit`], a
/// scan's start-up).
pub fn misfit_finding(error_nm: f64, noise_floor_nm: f64) -> String {
    format!(
        "the fit does not reproduce the record: its error of {error_nm:.0} N m RMS is {:.0} \
         times the {noise_floor_nm:.0} N m that the record's torque noise alone leaves (more \
         than {MISFIT_FACTOR:.0} times), so no estimate is pinned",
        error_nm / noise_floor_nm
    )
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Warning::AtBound {
                parameter,
                value,
                bound,
                lower,
                upper,
            } => write!(
                f,
                "{} = {value:.4} lies within {:.0} % of the range of its search bound {bound} \
                 (bounds {lower}:{upper}): the best fit may lie outside them, or the record \
                 may not pin it",
                parameter.name(),
                100.0 * AT_BOUND_FRACTION,
            ),
            Warning::Unpinned {
                parameter,
                value,
                why,
            } => match why {
                Unpinned::Spread {
                    spread,
                    local_standard_error: se,
                } => write!(
                    f,
                    "{} = {value:.4}: the local searches that ended within {:.0} % of the \
                     best error spread by {spread:.3e} ({:.0} % of the estimate, more than \
                     {:.0} %), however small its standard error ({se:.3e}): the record does \
                     not tell them apart, so it does not pin it",
                    parameter.name(),
                    100.0 * CONVERGED_FRACTION,
                    100.0 * spread / value.abs(),
                    100.0 * SPREAD_FRACTION
                ),
                Unpinned::StandardError(se) => write!(
                    f,
                    "{} = {value:.4} has a standard error of {se:.3e}, more than {:.0} % of \
                     the estimate: the record does not pin it",
                    parameter.name(),
                    100.0 * PINNED_FRACTION
                ),
                Unpinned::Flat => write!(
                    f,
                    "{} = {value:.4}: the error does not rise on both sides of it, so the \
                     record does not pin it",
                    parameter.name()
                ),
            },
            Warning::Misfit {
                error_nm,
                noise_floor_nm,
            } => write!(
                f,
                "{}; look at fit.png, check the case against the well, or try --coarse-cells \
                 with the case's cells",
                misfit_finding(error_nm, noise_floor_nm)
            ),
            Warning::Unpredictable {
                until_s,
                windows_end_s,
            } => write!(
                f,
                "the record is compared up to {until_s:.2} s, not to {windows_end_s:.2} s: \
                 from there a change of {:.1} % in the static friction coefficient changes the \
                 simulated torque by more than {:.0} % of its peak, so the model cannot \
                 follow the record's slips further (they are chaotic) and the fit would \
                 chase noise",
                100.0 * HORIZON_STEP,
                100.0 * HORIZON_FRACTION
            ),
            Warning::SpeedDropouts {
                rows,
                time_s,
                read_rpm,
                neighbours_rpm,
            } => write!(
                f,
                "the top-drive speed of {rows} row{} (the first at {time_s:.2} s: {read_rpm:.1} \
                 rpm where the rows around it read {neighbours_rpm:.1}) departs from its \
                 neighbours' median by more than {DROPOUT_SIGMAS:.0} times the speed's noise \
                 and {DROPOUT_MIN_RPM:.0} rpm: taken for a dropout of the log and replaced by \
                 that median",
                if rows == 1 { "" } else { "s" }
            ),
            Warning::SlowRotation { top_rpm } => write!(
                f,
                "the top drive turns at {top_rpm:.1} rpm at most (the record's 99th \
                 percentile), where strings are rotated at tens of rpm: if the speed column \
                 is in rad/s, give its unit (`--speed-unit rad/s`, a name \
                 `top_drive_speed_rad_s` or `SRPM (rad/s)`)"
            ),
            Warning::EmptySubsequent {
                end_s,
                peak_time_s,
                period_s,
            } => write!(
                f,
                "the subsequent window is empty (the record ends at {end_s:.2} s, before one \
                 period after the break-off peak at {peak_time_s:.2} s{}): only the start-up \
                 is compared",
                period_s.map_or(", and shows no period".into(), |p| format!(
                    " plus {p:.2} s"
                ))
            ),
        }
    }
}

impl Report {
    /// The report of a fit of `problem` whose best point is `best`: found by a
    /// search (`search`) or on an error map (`map`).
    pub fn new(
        problem: &Problem,
        best: &Evaluation,
        search: Option<&FitResult>,
        map: Option<&ErrorMap>,
    ) -> Self {
        let parameters = problem.parameters();
        let estimates = parameters
            .iter()
            .map(|b| b.parameter.name())
            .zip(best.values.iter().copied())
            .collect();
        let mut local_standard_errors = BTreeMap::new();
        let mut start_spread = BTreeMap::new();
        let mut at_bound = vec![];
        let mut warnings = vec![];
        for e in search.iter().flat_map(|r| &r.estimates) {
            let name = e.parameter.name();
            if let Some(se) = e.local_standard_error {
                local_standard_errors.insert(name, se);
            }
            if let Some(s) = e.start_spread {
                start_spread.insert(name, s);
            }
            if e.at_bound {
                at_bound.push(name);
                warnings.push(Warning::AtBound {
                    parameter: e.parameter,
                    value: e.value,
                    bound: if e.value - e.lower <= e.upper - e.value {
                        e.lower
                    } else {
                        e.upper
                    },
                    lower: e.lower,
                    upper: e.upper,
                });
            }
            if let Some(why) = Unpinned::of(e.value, e.local_standard_error, e.start_spread) {
                warnings.push(Warning::Unpinned {
                    parameter: e.parameter,
                    value: e.value,
                    why,
                });
            }
        }
        let w = problem.windows();
        if let Some(r) = search.filter(|r| r.misfit) {
            warnings.push(Warning::Misfit {
                error_nm: r.best.objective_nm,
                noise_floor_nm: r.noise_floor_nm,
            });
        }
        if let Some(until_s) = search.and_then(|r| r.compared_until_s) {
            warnings.push(Warning::Unpredictable {
                until_s,
                windows_end_s: w.initial_s.1.max(w.subsequent_s.1),
            });
        }
        warnings.extend(Warning::of_dropouts(problem.speed_dropouts()));
        if let Some(w) = Warning::of_slow_rotation(problem) {
            // First: it explains the others.
            warnings.insert(0, w);
        }
        if w.subsequent.is_empty() {
            warnings.push(Warning::EmptySubsequent {
                end_s: w.initial_s.1,
                peak_time_s: w.peak_time_s,
                period_s: w.period_s,
            });
        }
        let set = parameters
            .iter()
            .zip(&best.values)
            .map(|(b, v)| format!("{}={v:.6}", b.parameter.case_key()))
            .collect();
        let (simulations, grid_simulations, failed_simulations) = match (search, map) {
            (Some(r), _) => (r.simulations, r.grid_simulations, r.failed_simulations),
            (None, Some(m)) => (m.points.len(), 0, m.failed_simulations),
            (None, None) => (0, 0, 0),
        };
        Self {
            estimates,
            local_standard_errors,
            start_spread,
            converged_starts: search.map(|r| r.converged_starts),
            at_bound,
            warnings,
            set,
            simulations,
            grid_simulations,
            failed_simulations,
        }
    }
}

/// The fitted run as it was compared with the record: on the record's times, the
/// motor torque smoothed as the record's is, the speeds interpolated.
pub fn compared_run(problem: &Problem, fitted: &Trend) -> Trend {
    let recorded = problem.record();
    let at_record = |y: &[f64]| -> Vec<f64> {
        recorded
            .time_s
            .iter()
            .map(|&t| interpolate(&fitted.time_s, y, t))
            .collect()
    };
    let mut shown = fitted.clone();
    shown.time_s.clone_from(&recorded.time_s);
    shown.motor_torque_nm = problem.compared_torque(&fitted.time_s, &fitted.motor_torque_nm);
    shown.top_drive_speed_rad_s = at_record(&fitted.top_drive_speed_rad_s);
    shown.bit_speed_rad_s = at_record(&fitted.bit_speed_rad_s);
    shown
}

/// The ends of the error windows that fall inside the compared record \[s\] (marked
/// on the plot).
pub fn window_marks_s(problem: &Problem) -> Vec<f64> {
    let w = problem.windows();
    let recorded = problem.record();
    let end = recorded.time_s[recorded.len() - 1];
    [w.initial_s.1, w.subsequent_s.1]
        .into_iter()
        .filter(|&t| t < end)
        .collect()
}

/// `error-map.csv`: a header, then one row per grid point.
pub fn error_map_csv(map: &ErrorMap) -> String {
    let mut s = String::from(
        "static_coefficient,dynamic_ratio,threshold_speed_rad_s,rms_initial_nm,\
         rms_subsequent_nm,l2_initial_nm,l2_subsequent_nm,objective_nm\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.3}"));
    for e in &map.points {
        let _ = writeln!(
            s,
            "{},{},{},{:.3},{},{:.3},{},{:.3}",
            e.values[0],
            e.values[1],
            e.values[2],
            e.rms_initial_nm,
            opt(e.rms_subsequent_nm),
            e.l2_initial_nm,
            opt(e.l2_subsequent_nm),
            e.objective_nm
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unpinned(se: Option<f64>, spread: Option<f64>) -> String {
        Warning::Unpinned {
            parameter: Parameter::StaticCoefficient,
            value: 0.3,
            why: Unpinned::of(0.3, se, spread).expect("not pinned"),
        }
        .to_string()
    }

    #[test]
    fn an_unpinned_parameter_is_told_why() {
        // Each of the three reasons of `Estimate::pinned` names its own figure.
        let flat = unpinned(None, None);
        assert!(flat.contains("does not rise on both sides"), "{flat}");
        let wide = unpinned(Some(0.1), Some(0.01));
        assert!(wide.contains("standard error of 1.000e-1"), "{wide}");
        let spread = unpinned(Some(3e-4), Some(0.07));
        assert!(
            spread.contains("spread by 7.000e-2 (23 % of the estimate, more than 10 %)"),
            "{spread}"
        );
    }
}
