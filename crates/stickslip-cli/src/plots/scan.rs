//! The figure of `stickslip scan`: `friction-trend.png`, the fitted static
//! coefficient μ and dynamic ratio f_rat of every start-up against its bit depth,
//! with error bars of ± the refits' uncertainty (`--refits N`), or else of the
//! larger of the local standard error and the spread over the starts; an estimate the record does not pin is a hollow circle (the per-start-up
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
    /// What the error bars are, for the panels' captions.
    pub bars: &'a str,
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
        let hollow = self.points.iter().any(|p| !p.mu.2 || !p.ratio.2);
        let title = if hollow {
            format!("{} (hollow: not pinned by its start-up)", self.title)
        } else {
            self.title.to_string()
        };
        let root = root.titled(&title, super::text(24))?;
        let (left, right) = root.split_horizontally(super::SIZE.0 as i32 / 2);
        let depths = padded_range(self.points.iter().map(|p| p.depth_m), &[]);
        type Pick = fn(&TrendPoint) -> (f64, Option<f64>, bool);
        let panels: [(&DrawingArea<DB, Shift>, &str, &str, Pick); 2] = [
            (&left, "Static friction coefficient", "μ", |p| p.mu),
            (&right, "Dynamic ratio", "f_rat", |p| p.ratio),
        ];
        for (area, name, y_desc, pick) in panels {
            let caption = format!("{name} (bars: ± {})", self.bars);
            let ends = self.points.iter().flat_map(|p| {
                let (v, e, _) = pick(p);
                let e = e.filter(|e| e.is_finite()).unwrap_or(0.0);
                [v - e, v + e]
            });
            let y = padded_range(ends, &[]);
            let mut chart = panel(
                area,
                Axes {
                    caption: &caption,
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
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pixels of `friction-trend.png` for two start-ups, the second pinned or not.
    fn pixels(dir: &Path, second_pinned: bool) -> Vec<u8> {
        let points = [
            TrendPoint {
                depth_m: 1800.0,
                mu: (0.25, Some(0.01), true),
                ratio: (0.7, Some(0.02), true),
            },
            TrendPoint {
                depth_m: 2600.0,
                mu: (0.35, None, second_pinned),
                ratio: (0.6, None, true),
            },
        ];
        let png = dir.join(format!("trend-{second_pinned}.png"));
        let plot = FrictionTrendPlot {
            title: "test",
            points: &points,
            bars: "test bars",
        };
        write_friction_trend(&plot, &png, &dir.join("trend.svg")).unwrap();
        std::fs::read(png).unwrap()
    }

    #[test]
    fn an_estimate_its_start_up_does_not_pin_is_drawn_hollow_and_explained() {
        let dir = std::env::temp_dir().join(format!("stickslip-trend-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (pinned, hollow) = (pixels(&dir, true), pixels(&dir, false));
        let svg = std::fs::read_to_string(dir.join("trend.svg")).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_ne!(pinned, hollow, "a point not pinned looks like a pinned one");
        assert!(
            svg.contains("hollow: not pinned"),
            "no legend for the hollow point"
        );
    }
}
