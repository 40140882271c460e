//! The figures of `stickslip fit`: `fit.png`, the recorded against the fitted
//! top-drive torque and speeds over time with the error windows marked, and
//! `error-maps.png`, the error over (μ, f_rat) per threshold speed and window, laid
//! out as the paper's Figs. 13-14.

use super::sweep::{Cells, distinct, index_of};
use super::{Axes, DrawResult, Figure, Stroke, legend_row, padded_range, panel, series};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use stickslip::{Trend, units};
use stickslip_fit::{DriveMode, ErrorMap};

const RECORDED: RGBColor = RGBColor(214, 39, 40);
const FITTED: RGBColor = RGBColor(31, 119, 180);
const BIT: RGBColor = RGBColor(255, 127, 14);
const WINDOW: RGBColor = RGBColor(120, 120, 120);

/// What `fit.png` shows.
pub struct FitPlot<'a> {
    /// Title: the case and the estimates.
    pub title: &'a str,
    /// The record (torque in `motor_torque_nm`).
    pub record: &'a Trend,
    /// The simulation with the estimates at the record's times, its torque smoothed
    /// as it is compared with the record.
    pub fitted: &'a Trend,
    /// Window boundaries \[s, record time\].
    pub window_marks_s: &'a [f64],
    /// What drove the fitted run: under the tracked-speed drive its torque is the
    /// recorded one plus the feedback, and the caption says so.
    pub drive: DriveMode,
}

/// Write `fit.png` and its SVG twin.
pub fn write_fit(plot: &FitPlot<'_>, png: &Path, svg: &Path) -> anyhow::Result<()> {
    super::write_figure(plot, png, svg)
}

impl FitPlot<'_> {
    /// The window boundaries as dashed vertical lines across `y`.
    fn mark_windows<DB: DrawingBackend>(
        &self,
        chart: &mut super::Chart<'_, DB>,
        y: &std::ops::Range<f64>,
    ) -> DrawResult<DB::ErrorType> {
        for &t in self.window_marks_s {
            series(
                chart,
                [(t, y.start), (t, y.end)],
                WINDOW,
                Stroke::Dashed,
                "",
            )?;
        }
        Ok(())
    }
}

impl Figure for FitPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType> {
        root.fill(&WHITE)?;
        let root = root.titled(self.title, super::text(24))?;
        let (strip, body) = root.split_vertically(40);
        let (upper, lower) = body.split_vertically((super::SIZE.1 as i32 - 80) / 2);
        let (rec, fit) = (self.record, self.fitted);
        let t0 = rec.time_s.first().copied().unwrap_or(0.0);
        let t1 = rec.time_s.last().copied().unwrap_or(1.0).max(t0 + 1e-6);
        let pairs = |t: &[f64], v: &[f64], scale: f64| -> Vec<(f64, f64)> {
            t.iter().zip(v).map(|(&t, &v)| (t, v * scale)).collect()
        };
        let rpm = units::rpm(1.0);
        let mut speeds = vec![
            (
                pairs(&rec.time_s, &rec.top_drive_speed_rad_s, rpm),
                RECORDED,
                Stroke::Solid,
                "top drive, recorded",
            ),
            (
                pairs(&fit.time_s, &fit.bit_speed_rad_s, rpm),
                BIT,
                Stroke::Solid,
                "bit, fitted",
            ),
        ];
        if rec.bit_speed_rad_s.len() == rec.time_s.len() {
            speeds.push((
                pairs(&rec.time_s, &rec.bit_speed_rad_s, rpm),
                BIT,
                Stroke::Dashed,
                "bit, recorded",
            ));
        }
        speeds.push((
            pairs(&fit.time_s, &fit.top_drive_speed_rad_s, rpm),
            FITTED,
            Stroke::Dashed,
            "top drive, fitted",
        ));
        let range = padded_range(speeds.iter().flat_map(|s| s.0.iter().map(|p| p.1)), &[0.0]);
        let mut chart = panel(
            &upper,
            Axes {
                caption: "Speed",
                x: t0..t1,
                y: range.clone(),
                x_desc: "time (s)",
                y_desc: "speed (rpm)",
                y_is_depth: false,
            },
        )?;
        for (points, color, stroke, label) in speeds {
            series(&mut chart, points, color, stroke, label)?;
        }
        self.mark_windows(&mut chart, &range)?;
        let recorded = pairs(&rec.time_s, &rec.motor_torque_nm, 1e-3);
        let fitted = pairs(&fit.time_s, &fit.motor_torque_nm, 1e-3);
        let range = padded_range(recorded.iter().chain(&fitted).map(|p| p.1), &[0.0]);
        let mut chart = panel(
            &lower,
            Axes {
                caption: match self.drive {
                    DriveMode::TrackedSpeed => {
                        "Top-drive torque (fitted: the recorded torque plus the tracking \
                         feedback, smoothed as compared)"
                    }
                    _ => "Top-drive torque (fitted: smoothed as compared)",
                },
                x: t0..t1,
                y: range.clone(),
                x_desc: "time (s)",
                y_desc: "torque (kN m)",
                y_is_depth: false,
            },
        )?;
        series(&mut chart, recorded, RECORDED, Stroke::Solid, "recorded")?;
        series(&mut chart, fitted, FITTED, Stroke::Solid, "fitted")?;
        self.mark_windows(&mut chart, &range)?;
        let mut legend = vec![
            ("recorded", RECORDED, Stroke::Solid),
            ("fitted", FITTED, Stroke::Solid),
            ("top drive, fitted", FITTED, Stroke::Dashed),
            ("bit, fitted", BIT, Stroke::Solid),
        ];
        if rec.bit_speed_rad_s.len() == rec.time_s.len() {
            legend.push(("bit, recorded", BIT, Stroke::Dashed));
        }
        legend.push(("end of an error window", WINDOW, Stroke::Dashed));
        legend_row(&strip, &legend)
    }
}

/// What `error-maps.png` shows: one row per threshold speed, the initial window's
/// error on the left, the subsequent window's on the right.
pub struct ErrorMapsPlot<'a> {
    /// The maps.
    pub map: &'a ErrorMap,
}

/// Write `error-maps.png` and its SVG twin.
pub fn write_error_maps(plot: &ErrorMapsPlot<'_>, png: &Path, svg: &Path) -> anyhow::Result<()> {
    super::write_figure(plot, png, svg)
}

impl Figure for ErrorMapsPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType> {
        root.fill(&WHITE)?;
        let root = root.titled(
            "RMS torque error (kN m): first cycle and a half (left), subsequent cycles (right)",
            super::text(24),
        )?;
        let (body, bar_area) = root.split_horizontally(super::SIZE.0 as i32 - 130);
        let axes = &self.map.axes;
        let xs = distinct(axes.static_coefficient.iter().copied());
        let ys = distinct(axes.dynamic_ratio.iter().copied());
        let thresholds = &axes.threshold_speed_rad_s;
        let areas = body.split_evenly((thresholds.len().max(1), 2));
        type Pick = fn(&stickslip_fit::Evaluation) -> Option<f64>;
        let windows: [(&str, Pick); 2] = [
            ("initial", |e| Some(e.rms_initial_nm)),
            ("subsequent", |e| e.rms_subsequent_nm),
        ];
        let all: Vec<f64> = self
            .map
            .points
            .iter()
            .flat_map(|e| windows.iter().filter_map(|(_, f)| f(e)))
            .filter(|v| v.is_finite())
            .map(units::kilo)
            .collect();
        let lo = all.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo.is_finite() {
            (lo, hi.max(lo + 1e-9))
        } else {
            (0.0, 1.0)
        };
        for (k, &threshold) in thresholds.iter().enumerate() {
            for (w, (name, pick)) in windows.iter().enumerate() {
                let mut values = vec![vec![None; ys.len()]; xs.len()];
                for e in &self.map.points {
                    if (e.values[2] - threshold).abs() <= 1e-12 * threshold.abs().max(1.0) {
                        let (i, j) = (index_of(&xs, e.values[0]), index_of(&ys, e.values[1]));
                        values[i][j] = pick(e).map(units::kilo);
                    }
                }
                let cells = Cells {
                    xs: &xs,
                    ys: &ys,
                    values: &values,
                    lo,
                    hi,
                };
                let (x, y) = cells.ranges();
                let caption = format!("ω_threshold = {threshold} rad/s, {name}");
                let mut chart = panel(
                    &areas[2 * k + w],
                    Axes {
                        caption: &caption,
                        x,
                        y,
                        x_desc: "μ",
                        y_desc: "f_rat",
                        y_is_depth: false,
                    },
                )?;
                cells.draw(&mut chart, None)?;
                // The smallest error of the panel.
                let best = values
                    .iter()
                    .enumerate()
                    .flat_map(|(i, c)| {
                        c.iter()
                            .enumerate()
                            .filter_map(move |(j, v)| v.map(|v| (i, j, v)))
                    })
                    .filter(|t| t.2.is_finite())
                    .min_by(|a, b| a.2.total_cmp(&b.2));
                if let Some((i, j, _)) = best {
                    chart.draw_series(std::iter::once(Cross::new(
                        (xs[i], ys[j]),
                        8,
                        WHITE.stroke_width(3),
                    )))?;
                }
            }
        }
        Cells {
            xs: &xs,
            ys: &ys,
            values: &[],
            lo,
            hi,
        }
        .bar(&bar_area, "kN m")
    }
}
