//! `img/validation.png` of the validation page: simulated against predicted period
//! (eq. 35) and torque amplitude (eq. 39), one colour per case, circles for runs the
//! analysis calls inertia-dominated and triangles for stick-dominated ones.

use super::{Axes, DrawResult, Figure, Stroke, legend_row, padded_range, panel, series};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use stickslip::units;
use stickslip_study::validation::ValidationPoint;

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];
const EQUAL: RGBColor = RGBColor(120, 120, 120);

/// One scatter panel: simulated against predicted.
struct Scatter {
    caption: &'static str,
    x_desc: &'static str,
    y_desc: &'static str,
    /// (predicted, simulated) of a point, in the panel's units.
    pick: fn(&ValidationPoint) -> (f64, f64),
}

/// What `validation.png` shows.
pub struct ValidationPlot<'a> {
    /// Case names, one colour each.
    pub series_names: &'a [&'a str],
    /// The runs.
    pub points: &'a [ValidationPoint],
}

impl Figure for ValidationPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType> {
        root.fill(&WHITE)?;
        let root = root.titled(
            "The paper's estimates against the simulator (runs in stick-slip)",
            super::text(26),
        )?;
        let (strip, body) = root.split_vertically(40);
        let (left, right) = body.split_horizontally(super::SIZE.0 as i32 / 2);
        let panels = [
            (
                &left,
                Scatter {
                    caption: "Period",
                    x_desc: "predicted t_bu + t_fp, eq. 35 (s)",
                    y_desc: "simulated (s)",
                    pick: |p| (p.predicted_period_s, p.simulated_period_s),
                },
            ),
            (
                &right,
                Scatter {
                    caption: "Torque amplitude, max - min",
                    x_desc: "predicted 2 (1 - f_rat) τ_m, eq. 39 (kN m)",
                    y_desc: "simulated motor torque (kN m)",
                    pick: |p| {
                        (
                            units::kilo(p.predicted_amplitude_nm),
                            units::kilo(p.simulated_amplitude_nm),
                        )
                    },
                },
            ),
        ];
        for (
            area,
            Scatter {
                caption,
                x_desc,
                y_desc,
                pick,
            },
        ) in panels
        {
            let xy: Vec<(f64, f64)> = self.points.iter().map(pick).collect();
            let range = padded_range(xy.iter().flat_map(|&(x, y)| [x, y]), &[0.0]);
            let mut chart = panel(
                area,
                Axes {
                    caption,
                    x: range.clone(),
                    y: range.clone(),
                    x_desc,
                    y_desc,
                    y_is_depth: false,
                },
            )?;
            series(
                &mut chart,
                [(range.start, range.start), (range.end, range.end)],
                EQUAL,
                Stroke::Dashed,
                "equal",
            )?;
            for (p, &(x, y)) in self.points.iter().zip(&xy) {
                let color = COLORS[p.series % COLORS.len()];
                if p.stick_dominated {
                    chart.draw_series(std::iter::once(TriangleMarker::new(
                        (x, y),
                        8,
                        color.filled(),
                    )))?;
                } else {
                    chart.draw_series(std::iter::once(Circle::new(
                        (x, y),
                        6,
                        color.stroke_width(2),
                    )))?;
                }
            }
        }
        let mut entries: Vec<(String, RGBColor, Stroke)> = self
            .series_names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.to_string(), COLORS[i % COLORS.len()], Stroke::Solid))
            .collect();
        entries.push(("equal".into(), EQUAL, Stroke::Dashed));
        let entries: Vec<(&str, RGBColor, Stroke)> = entries
            .iter()
            .map(|(l, c, s)| (l.as_str(), *c, *s))
            .collect();
        legend_row(&strip, &entries)?;
        strip.draw_text(
            "circles: inertia-dominated, triangles: stick-dominated (eqs. 36-37)",
            &super::text(17).pos(Pos::new(HPos::Left, VPos::Center)),
            (96, 22),
        )?;
        Ok(())
    }
}

/// Write `validation.png` and its SVG twin.
pub fn write_validation(plot: &ValidationPlot<'_>, png: &Path, svg: &Path) -> anyhow::Result<()> {
    super::write_figure(plot, png, svg)
}
