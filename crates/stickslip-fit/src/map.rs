//! Error maps over (μ, f_rat) for each threshold speed, as the paper's Figs. 13-14:
//! the error of every grid point, in the initial and the subsequent window.

use crate::error::FitError;
use crate::parameter::{Bounded, Parameter};
use crate::problem::{Evaluation, Problem};
use crate::search::product;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The grid of an error map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapAxes {
    /// Static coefficients μ.
    pub static_coefficient: Vec<f64>,
    /// Dynamic ratios f_rat.
    pub dynamic_ratio: Vec<f64>,
    /// Threshold speeds ω_c \[rad/s\], one map each.
    pub threshold_speed_rad_s: Vec<f64>,
}

impl MapAxes {
    /// The map's points: one simulation each.
    pub fn points(&self) -> usize {
        self.static_coefficient.len() * self.dynamic_ratio.len() * self.threshold_speed_rad_s.len()
    }

    /// The parameters a map varies, with bounds that hold their defaults and every
    /// value of the axes (a value the model does not accept fails validation).
    pub fn parameters(&self) -> Result<Vec<Bounded>, FitError> {
        let axes = [
            (Parameter::StaticCoefficient, &self.static_coefficient),
            (Parameter::DynamicRatio, &self.dynamic_ratio),
            (Parameter::ThresholdSpeed, &self.threshold_speed_rad_s),
        ];
        axes.iter()
            .map(|&(parameter, values)| {
                if values.is_empty() {
                    return Err(FitError::BadParameters(format!(
                        "{parameter}: the map axis has no values"
                    )));
                }
                // One by one: a NaN would pass the bounds below unseen.
                for &x in values.iter() {
                    parameter.admits(x).map_err(|allowed| {
                        FitError::BadParameters(format!("{parameter} {x} on a map axis: {allowed}"))
                    })?;
                }
                let (lower, upper) = values
                    .iter()
                    .fold(parameter.default_bounds(), |(a, b), &x| {
                        (a.min(x), b.max(x))
                    });
                let b = Bounded {
                    parameter,
                    lower,
                    upper,
                    grid_points: values.len(),
                };
                b.validate()?;
                Ok(b)
            })
            .collect()
    }
}

/// Every point of an error map, μ slowest, ω_c fastest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorMap {
    /// The axes.
    pub axes: MapAxes,
    /// One evaluation per point, values `\[μ, f_rat, ω_c\]`.
    pub points: Vec<Evaluation>,
    /// Simulations that failed (scored as missing, NaN).
    pub failed_simulations: usize,
}

impl ErrorMap {
    /// The point with the smallest objective.
    pub fn best(&self) -> Option<&Evaluation> {
        self.points
            .iter()
            .filter(|e| e.objective_nm.is_finite())
            .min_by(|a, b| a.objective_nm.total_cmp(&b.objective_nm))
    }
}

/// Evaluate `problem` (whose parameters are those of [`MapAxes::parameters`]) on every
/// point of `axes`, in parallel. `progress(done, total)` after every simulation.
pub fn error_map(
    problem: &Problem,
    axes: &MapAxes,
    progress: &(impl Fn(usize, usize) + Sync),
) -> Result<ErrorMap, FitError> {
    let names: Vec<Parameter> = problem.parameters().iter().map(|b| b.parameter).collect();
    let want = [
        Parameter::StaticCoefficient,
        Parameter::DynamicRatio,
        Parameter::ThresholdSpeed,
    ];
    if names != want {
        return Err(FitError::BadParameters(
            "an error map varies static_coefficient, dynamic_ratio and threshold_speed_rad_s, \
             in that order"
                .into(),
        ));
    }
    let points = product(&[
        axes.static_coefficient.clone(),
        axes.dynamic_ratio.clone(),
        axes.threshold_speed_rad_s.clone(),
    ]);
    let total = points.len();
    let done = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let evaluations = points
        .par_iter()
        .map(|v| {
            let e = problem.evaluate(v).unwrap_or_else(|_| {
                failed.fetch_add(1, Ordering::Relaxed);
                Evaluation::failed(v, f64::NAN)
            });
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            e
        })
        .collect();
    Ok(ErrorMap {
        axes: axes.clone(),
        points: evaluations,
        failed_simulations: failed.load(Ordering::Relaxed),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_the_model_does_not_accept_is_refused_by_name_even_a_nan() {
        let axes = |w: f64| MapAxes {
            static_coefficient: vec![0.3, 0.4],
            dynamic_ratio: vec![0.5, 0.6],
            threshold_speed_rad_s: vec![0.5, w],
        };
        assert_eq!(axes(1.0).parameters().unwrap()[2].upper, 3.0);
        for (w, shown) in [(f64::NAN, "NaN"), (-1.0, "-1"), (f64::INFINITY, "inf")] {
            let err = axes(w).parameters().unwrap_err().to_string();
            assert!(
                err.contains(&format!("threshold_speed_rad_s {shown} on a map axis")),
                "{err}"
            );
        }
    }
}
