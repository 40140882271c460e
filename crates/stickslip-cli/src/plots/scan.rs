//! The figure of `stickslip scan`: `friction-trend.png`, the fitted static
//! coefficient μ and dynamic ratio f_rat of every start-up against its bit depth,
//! with error bars of the larger of the local standard error and the spread over the
//! starts; an estimate the record does not pin is a hollow circle (the per-start-up
//! plots are the fit's, [`super::FitPlot`]).

use super::{Axes, DrawResult, Figure, padded_range, panel};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const POINT: RGBColor = RGBColor(31, 119, 180);

/// One fitted start-up on the trend.
#[derive(Debug, Clone, PartialEq)]
pub struct TrendPoint {
    /// Bit depth \[m\].
    pub depth_m: f64,
    /// μ, its error bar (half width; `None`: no bar) and whether the record pins it.
    pub mu: (f64, Option<f64>, bool),
    /// f_rat, its error bar and whether the record pins it.
    pub ratio: (f64, Option<f64>, bool),
}

/// What `friction-trend.png` shows.
pub struct FrictionTrendPlot<'a> {
    /// Title: the log and the case.
    pub title: &'a str,
    /// The fitted start-ups.
    pub points: &'a [TrendPoint],
}

/// Write `friction-trend.png` and its SVG twin.
pub fn write_friction_trend(
    plot: &FrictionTrendPlot<'_>,
    png: &Path,
    svg: &Path,
) -> anyhow::Result<()> {
    super::write_figure(plot, png, svg)
}

impl Figure for FrictionTrendPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType> {
        root.fill(&WHITE)?;
        let root = root.titled(self.title, super::text(24))?;
        let (left, right) = root.split_horizontally(super::SIZE.0 as i32 / 2);
        let depths = padded_range(self.points.iter().map(|p| p.depth_m), &[]);
        type Pick = fn(&TrendPoint) -> (f64, Option<f64>, bool);
        let panels: [(&DrawingArea<DB, Shift>, &str, &str, Pick); 2] = [
            (&left, "Static friction coefficient", "μ", |p| p.mu),
            (&right, "Dynamic ratio", "f_rat", |p| p.ratio),
        ];
        for (area, caption, y_desc, pick) in panels {
            let ends = self.points.iter().flat_map(|p| {
                let (v, e, _) = pick(p);
                let e = e.filter(|e| e.is_finite()).unwrap_or(0.0);
                [v - e, v + e]
            });
            let y = padded_range(ends, &[]);
            let mut chart = panel(
                area,
                Axes {
                    caption,
                    x: depths.clone(),
                    y,
                    x_desc: "bit depth (m)",
                    y_desc,
                    y_is_depth: false,
                },
            )?;
            // Error bars: a vertical line with caps 1 % of the depth range wide.
            let cap = 0.01 * (depths.end - depths.start);
            for p in self.points {
                let (v, e, _) = pick(p);
                let Some(e) = e.filter(|e| e.is_finite()) else {
                    continue;
                };
                let x = p.depth_m;
                for line in [
                    vec![(x, v - e), (x, v + e)],
                    vec![(x - cap, v - e), (x + cap, v - e)],
                    vec![(x - cap, v + e), (x + cap, v + e)],
                ] {
                    chart.draw_series(std::iter::once(PathElement::new(
                        line,
                        POINT.stroke_width(2),
                    )))?;
                }
            }
            chart.draw_series(self.points.iter().map(|p| {
                let (v, _, pinned) = pick(p);
                let style = if pinned {
                    POINT.filled()
                } else {
                    WHITE.filled()
                };
                Circle::new((p.depth_m, v), 6, style)
            }))?;
            chart.draw_series(
                self.points
                    .iter()
                    .filter(|p| !pick(p).2)
                    .map(|p| Circle::new((p.depth_m, pick(p).0), 6, POINT.stroke_width(2))),
            )?;
        }
        if self.points.iter().any(|p| !p.mu.2 || !p.ratio.2) {
            root.draw_text(
                "hollow: not pinned by its start-up (standard error above a quarter of the value)",
                &super::text(16),
                (20, super::SIZE.1 as i32 - 60),
            )?;
        }
        Ok(())
    }
}
