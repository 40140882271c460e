//! `well.png`: the well path and the static loads along the string (issue #6): the
//! vertical section and the plan view, both at one scale and coloured by the normal
//! force per metre, above the normal force (with the paper's eq. 6 for comparison
//! when the case uses another model), the effective tension and the dogleg severity
//! against measured depth.

use super::{
    Axes, DrawResult, Figure, Stroke, legend, padded_range, panel, series, snapshot_color,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use stickslip::friction::LoadProfile;
use stickslip::units;

const LOAD: RGBColor = RGBColor(31, 119, 180);
const GRAVITY: RGBColor = RGBColor(120, 120, 120);
const TENSION: RGBColor = RGBColor(44, 160, 44);
const DOGLEG: RGBColor = RGBColor(148, 103, 189);
/// Bins of the normal-force colour scale.
const BINS: usize = 5;

/// What `well.png` shows.
pub struct WellPlot<'a> {
    /// Case title.
    pub title: &'a str,
    /// The static loads, at increasing depths from the top drive to the bit.
    pub loads: &'a LoadProfile,
    /// Name of the case's normal-force model, for the legend.
    pub model: &'a str,
    /// Density of the fluid in the hole \[kg/m³\] (0: the string hangs in air).
    pub mud_density_kg_m3: f64,
    /// The normal force of paper eq. 6 at the same depths, when the case uses another
    /// model \[N/m\].
    pub gravity_normal_force_n_per_m: Option<&'a [f64]>,
}

/// One line of a panel against measured depth.
struct Line {
    points: Vec<(f64, f64)>,
    color: RGBColor,
    stroke: Stroke,
    label: String,
}

/// A panel against measured depth: its lines, where the legend goes and the room
/// above the data (a fraction of its range) that keeps the legend clear of it.
struct DepthPanel<'c> {
    caption: &'c str,
    y_desc: &'c str,
    lines: Vec<Line>,
    legend: Option<SeriesLabelPosition>,
    headroom: f64,
}

/// Ranges about `x` and `y` with one scale (metres per pixel) on an `area` of
/// `width` × `height` pixels.
fn equal_scale(
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    (width, height): (f64, f64),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let scale = ((x.end - x.start) / width).max((y.end - y.start) / height);
    let widen = |r: std::ops::Range<f64>, pixels: f64| {
        let mid = (r.start + r.end) / 2.0;
        let half = scale * pixels / 2.0;
        (mid - half)..(mid + half)
    };
    (widen(x, width), widen(y, height))
}

/// Pixels inside the axes of a [`panel`] drawn on `area` (its margins, caption and
/// label areas taken off, approximately).
fn plot_pixels<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> (f64, f64) {
    let (w, h) = area.dim_in_pixel();
    (
        (w as f64 - 84.0 - 40.0).max(10.0),
        (h as f64 - 52.0 - 24.0 - 40.0).max(10.0),
    )
}

impl WellPlot<'_> {
    /// The path in one projection, coloured by normal force, with the bit marked and,
    /// if `with_scale`, the colour scale in the lower left.
    fn draw_path<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        (x_desc, y_desc): (&str, &str),
        points: &[(f64, f64)],
        (y_is_depth, with_scale): (bool, bool),
    ) -> DrawResult<DB::ErrorType> {
        let f_n = &self.loads.normal_force_n_per_m;
        let f_max = f_n.iter().copied().fold(0.0, f64::max).max(1e-9);
        let (x, y) = equal_scale(
            padded_range(points.iter().map(|p| p.0), &[0.0]),
            padded_range(points.iter().map(|p| p.1), &[0.0]),
            plot_pixels(area),
        );
        let mut chart = panel(
            area,
            Axes {
                caption,
                x,
                y,
                x_desc,
                y_desc,
                y_is_depth,
            },
        )?;
        let color = |f: f64| snapshot_color((f / f_max * 255.0).round() as usize, 256);
        chart.draw_series(points.windows(2).zip(f_n.windows(2)).map(|(p, f)| {
            PathElement::new(vec![p[0], p[1]], color((f[0] + f[1]) / 2.0).stroke_width(4))
        }))?;
        if let Some(&bit) = points.last() {
            chart.draw_series(std::iter::once(Circle::new(bit, 6, BLACK.filled())))?;
        }
        if !with_scale {
            return Ok(());
        }
        for b in 0..BINS {
            let (lo, hi) = (
                f_max * b as f64 / BINS as f64,
                f_max * (b + 1) as f64 / BINS as f64,
            );
            series(
                &mut chart,
                std::iter::empty(),
                color((lo + hi) / 2.0),
                Stroke::Solid,
                format!("F_N {lo:.0}-{hi:.0} N/m"),
            )?;
        }
        legend(&mut chart, SeriesLabelPosition::LowerLeft)
    }
}

impl Figure for WellPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType> {
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!("Well path and static loads, bit off bottom: {}", self.title),
            super::text(26),
        )?;
        let (upper, lower) = root.split_vertically(super::SIZE.1 as i32 * 11 / 20);
        let (left, right) = upper.split_horizontally(super::SIZE.0 as i32 / 2);
        let l = self.loads;
        let n = l.len();
        let (Some(&north_end), Some(&east_end)) = (l.north_m.last(), l.east_m.last()) else {
            return Ok(());
        };
        // Vertical section along the closure azimuth to the bit (north if vertical).
        let closure = if north_end.hypot(east_end) > 1e-6 {
            east_end.atan2(north_end)
        } else {
            0.0
        };
        let (c, s) = (closure.cos(), closure.sin());
        let section: Vec<(f64, f64)> = (0..n)
            .map(|j| (l.north_m[j] * c + l.east_m[j] * s, -l.tvd_m[j]))
            .collect();
        self.draw_path(
            &left,
            &format!(
                "Vertical section along {:.1} deg (to the bit)",
                closure.to_degrees().rem_euclid(360.0)
            ),
            ("vertical section (m)", "true vertical depth (m)"),
            &section,
            (true, true),
        )?;
        let plan: Vec<(f64, f64)> = (0..n).map(|j| (l.east_m[j], l.north_m[j])).collect();
        self.draw_path(
            &right,
            "Plan view",
            ("east (m)", "north (m)"),
            &plan,
            (false, false),
        )?;

        let bottom = lower.split_evenly((1, 3));
        let md_end = l.md_m.last().copied().unwrap_or(1.0).max(1e-6);
        let along = |values: &[f64], scale: f64| -> Vec<(f64, f64)> {
            l.md_m
                .iter()
                .zip(values)
                .map(|(x, v)| (*x, v / scale))
                .collect()
        };
        let hook = l.tension_n.first().copied().unwrap_or(0.0);
        let mut normal_force = vec![Line {
            points: along(&l.normal_force_n_per_m, 1.0),
            color: LOAD,
            stroke: Stroke::Solid,
            label: self.model.to_string(),
        }];
        if let Some(g) = self.gravity_normal_force_n_per_m {
            normal_force.push(Line {
                points: along(g, 1.0),
                color: GRAVITY,
                stroke: Stroke::Dashed,
                label: "gravity, eq. 6".into(),
            });
        }
        let panels = [
            DepthPanel {
                caption: "Normal force per metre",
                y_desc: "F_N (N/m)",
                lines: normal_force,
                legend: Some(SeriesLabelPosition::UpperLeft),
                headroom: 0.35,
            },
            DepthPanel {
                caption: "Effective tension",
                y_desc: "tension (kN)",
                lines: vec![Line {
                    points: along(&l.tension_n, units::KILO),
                    color: TENSION,
                    stroke: Stroke::Solid,
                    label: if self.mud_density_kg_m3 > 0.0 {
                        format!("hook load {:.0} kN", units::kilo(hook))
                    } else {
                        format!("hook load {:.0} kN, in air", units::kilo(hook))
                    },
                }],
                legend: Some(SeriesLabelPosition::UpperRight),
                headroom: 0.0,
            },
            DepthPanel {
                caption: "Dogleg severity",
                y_desc: "DLS (deg/30 m)",
                lines: vec![Line {
                    points: along(&l.dogleg_severity_deg_per_30m, 1.0),
                    color: DOGLEG,
                    stroke: Stroke::Solid,
                    label: "minimum curvature".into(),
                }],
                legend: None,
                headroom: 0.0,
            },
        ];
        for (area, p) in bottom.iter().zip(panels) {
            let y = padded_range(
                p.lines.iter().flat_map(|c| c.points.iter().map(|q| q.1)),
                &[0.0],
            );
            let y = y.start..y.end + p.headroom * (y.end - y.start);
            let mut chart = panel(
                area,
                Axes {
                    caption: p.caption,
                    x: 0.0..md_end,
                    y,
                    x_desc: "measured depth (m)",
                    y_desc: p.y_desc,
                    y_is_depth: false,
                },
            )?;
            for line in p.lines {
                series(&mut chart, line.points, line.color, line.stroke, line.label)?;
            }
            if let Some(position) = p.legend {
                legend(&mut chart, position)?;
            }
        }
        Ok(())
    }
}

/// Write `well.png` and its SVG twin.
pub fn write_well(
    plot: &WellPlot<'_>,
    png: &std::path::Path,
    svg: &std::path::Path,
) -> anyhow::Result<()> {
    super::write_figure(plot, png, svg)
}
