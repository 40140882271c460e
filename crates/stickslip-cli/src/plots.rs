//! The plots, after the paper's Figs. 5-7: `trend.png` (speeds; motor torque with the
//! break-off torque dashed) and `profiles.png` (torque and speed against measured
//! depth, depth downwards, at the snapshot times, with the break-off torque
//! profile; with the axial model on, a panel of hook load and bit axial speed in the
//! trend and one of the axial force along the string in the profiles), and `well.png` (the well path coloured by normal force, with tension,
//! normal force and dogleg severity along the string; [`well`]). Each is drawn once
//! for any plotters backend and written as PNG and SVG. The font is embedded in the binary, so no system fonts are needed.

use anyhow::anyhow;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use std::sync::OnceLock;
use stickslip::output::AxialTrend;
use stickslip::{Profile, Trend, units};

mod bode;
mod fit;
mod scan;
mod sweep;
mod validation;
mod well;
pub use bode::{BodePlot, write_bode};
pub use fit::{ErrorMapsPlot, FitPlot, write_error_maps, write_fit};
pub use scan::{FrictionTrendPlot, TrendPoint, write_friction_trend};
pub use sweep::{SweepPlot, write_sweep};
pub use validation::{ValidationPlot, write_validation};
pub use well::{WellPlot, write_well};

/// Pixel size of both figures.
const SIZE: (u32, u32) = (1400, 900);
/// Font family name used throughout (registered from the embedded font).
const FONT: &str = "sans-serif";

const TOP_DRIVE: RGBColor = RGBColor(31, 119, 180);
const BIT: RGBColor = RGBColor(255, 127, 14);
const MOTOR: RGBColor = RGBColor(31, 119, 180);
const BREAK_OFF: RGBColor = RGBColor(214, 39, 40);
const SETPOINT: RGBColor = RGBColor(120, 120, 120);
const GRID: RGBColor = RGBColor(225, 225, 225);
const HOOK: RGBColor = RGBColor(44, 160, 44);

/// What `trend.png` shows.
pub struct TrendPlot<'a> {
    /// Case title.
    pub title: &'a str,
    /// The trend.
    pub trend: &'a Trend,
    /// Speed setpoint at the trend's times \[rpm\].
    pub setpoint_rpm: &'a [f64],
    /// Break-off torque [N m].
    pub break_off_torque_nm: f64,
    /// With the axial model on, its columns beside `trend`: a third row of panels
    /// (hook load, bit axial speed).
    pub axial: Option<&'a AxialTrend>,
    /// The static off-bottom hook load \[N\], drawn dashed with the hook load.
    pub static_hook_load_n: f64,
}

/// What `profiles.png` shows.
pub struct ProfilesPlot<'a> {
    /// Case title.
    pub title: &'a str,
    /// Snapshots in time order.
    pub profiles: &'a [Profile],
    /// Depths of the break-off torque profile \[m\], increasing.
    pub break_off_md_m: &'a [f64],
    /// Break-off torque τ̄ at those depths [N m].
    pub break_off_nm: &'a [f64],
    /// The tension of the string hanging off bottom at those depths \[N\], drawn
    /// dashed in the axial-force panel of a coupled run.
    pub hanging_tension_n: &'a [f64],
}

type DrawResult<E> = Result<(), DrawingAreaErrorKind<E>>;

/// A figure that draws itself on any backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType>;
}

/// Write `trend.png` and its SVG twin.
pub fn write_trend(plot: &TrendPlot<'_>, png: &Path, svg: &Path) -> anyhow::Result<()> {
    write_figure(plot, png, svg)
}

/// Write `profiles.png` and its SVG twin.
pub fn write_profiles(plot: &ProfilesPlot<'_>, png: &Path, svg: &Path) -> anyhow::Result<()> {
    write_figure(plot, png, svg)
}

fn write_figure(figure: &impl Figure, png: &Path, svg: &Path) -> anyhow::Result<()> {
    register_font()?;
    let fail = |e: &dyn std::fmt::Display| anyhow!("{e}");
    {
        let root = BitMapBackend::new(png, SIZE).into_drawing_area();
        figure.draw(&root).map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))?;
    }
    let root = SVGBackend::new(svg, SIZE).into_drawing_area();
    figure.draw(&root).map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}

/// Register the embedded font (Ubuntu Light, from `epaint_default_fonts`) once.
fn register_font() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
            .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the embedded plot font could not be loaded"))
    }
}

/// A range `[lo, hi]` that holds `values` and `always`, padded by 5 %.
fn padded_range(values: impl Iterator<Item = f64>, always: &[f64]) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .chain(always.iter().copied())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad)..(hi + pad)
}

/// A tick label: whole numbers without decimals, others as short as exact.
fn tick(v: &f64) -> String {
    let r = (v * 1e6).round() / 1e6 + 0.0;
    format!("{r}")
}

/// A depth tick: the axis holds −MD so that depth increases downwards.
fn depth_tick(v: &f64) -> String {
    tick(&-v)
}

fn text(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// What one panel shows on its axes.
struct Axes<'f> {
    caption: &'f str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &'f str,
    y_desc: &'f str,
    /// Depth axes hold −MD and label it as MD.
    y_is_depth: bool,
}

/// One panel: frame, grid, tick labels and axis labels.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    axes: Axes<'_>,
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(area)
        .caption(axes.caption, text(22))
        .margin(12)
        .margin_right(28)
        .x_label_area_size(52)
        .y_label_area_size(84)
        .build_cartesian_2d(axes.x, axes.y)?;
    chart
        .configure_mesh()
        .x_desc(axes.x_desc)
        .y_desc(axes.y_desc)
        .x_label_formatter(&tick)
        .y_label_formatter(if axes.y_is_depth { &depth_tick } else { &tick })
        .label_style(text(17))
        .axis_desc_style(text(19))
        .light_line_style(GRID.mix(0.5))
        .bold_line_style(GRID)
        .max_light_lines(2)
        .draw()?;
    Ok(chart)
}

/// A panel whose y axis holds categories at 0, 1, 2, ...: each labelled with its name
/// (`names[i]` at y = i), no other y ticks.
fn category_panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    axes: Axes<'_>,
    names: &[String],
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let width = names.iter().map(|n| n.chars().count()).max().unwrap_or(4) as u32;
    let mut chart = ChartBuilder::on(area)
        .caption(axes.caption, text(22))
        .margin(12)
        .margin_right(28)
        .x_label_area_size(52)
        .y_label_area_size(40 + 10 * width)
        .build_cartesian_2d(axes.x, axes.y)?;
    let label = |v: &f64| {
        let i = v.round();
        if (v - i).abs() < 1e-6 && i >= 0.0 {
            names.get(i as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .x_desc(axes.x_desc)
        .y_desc(axes.y_desc)
        .x_label_formatter(&tick)
        .y_label_formatter(&label)
        .y_labels(4 * names.len() + 1)
        .label_style(text(17))
        .axis_desc_style(text(19))
        .light_line_style(GRID.mix(0.5))
        .bold_line_style(GRID)
        .max_light_lines(2)
        .draw()?;
    Ok(chart)
}

fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> DrawResult<DB::ErrorType> {
    chart
        .configure_series_labels()
        .position(position)
        .label_font(text(17))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .margin(10)
        .legend_area_size(36)
        .draw()
}

/// How a series is drawn.
#[derive(Clone, Copy)]
enum Stroke {
    Solid,
    Dashed,
}

/// Draw one series with its legend entry.
fn series<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: impl IntoIterator<Item = (f64, f64)>,
    color: RGBColor,
    stroke: Stroke,
    label: impl Into<String>,
) -> DrawResult<DB::ErrorType> {
    let points: Vec<(f64, f64)> = points.into_iter().collect();
    match stroke {
        Stroke::Solid => {
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 30, y)], color.stroke_width(3))
                });
        }
        Stroke::Dashed => {
            chart
                .draw_series(DashedLineSeries::new(points, 9, 6, color.stroke_width(2)))?
                .label(label)
                .legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 30, y)], 7, 5, color.stroke_width(2))
                });
        }
    }
    Ok(())
}

impl Figure for TrendPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType> {
        root.fill(&WHITE)?;
        let root = root.titled(self.title, text(26))?;
        let (upper, lower, axial) = match self.axial {
            None => {
                let (upper, lower) = root.split_vertically(SIZE.1 as i32 / 2 - 20);
                (upper, lower, None)
            }
            Some(a) => {
                let mut rows = root.split_evenly((3, 1)).into_iter();
                let mut next = || rows.next().expect("three rows");
                let (upper, lower, axial) = (next(), next(), next());
                (upper, lower, Some((axial, a)))
            }
        };
        let t = &self.trend.time_s;
        let t_end = t.last().copied().unwrap_or(1.0).max(1e-6);
        let rpm = |v: &[f64]| v.iter().map(|&w| units::rpm(w)).collect::<Vec<f64>>();
        let td = rpm(&self.trend.top_drive_speed_rad_s);
        let bit = rpm(&self.trend.bit_speed_rad_s);
        let speeds = padded_range(
            td.iter().chain(&bit).chain(self.setpoint_rpm).copied(),
            &[0.0],
        );
        let mut chart = panel(
            &upper,
            Axes {
                caption: "Top-drive and bit speed",
                x: 0.0..t_end,
                y: speeds,
                x_desc: "time (s)",
                y_desc: "speed (rpm)",
                y_is_depth: false,
            },
        )?;
        series(
            &mut chart,
            t.iter().copied().zip(self.setpoint_rpm.iter().copied()),
            SETPOINT,
            Stroke::Dashed,
            "setpoint",
        )?;
        series(
            &mut chart,
            t.iter().copied().zip(td.iter().copied()),
            TOP_DRIVE,
            Stroke::Solid,
            "top drive",
        )?;
        series(
            &mut chart,
            t.iter().copied().zip(bit.iter().copied()),
            BIT,
            Stroke::Solid,
            "bit",
        )?;
        legend_row(
            &upper,
            &[
                ("setpoint", SETPOINT, Stroke::Dashed),
                ("top drive", TOP_DRIVE, Stroke::Solid),
                ("bit", BIT, Stroke::Solid),
            ],
        )?;

        let knm = |v: &[f64]| v.iter().map(|&x| units::kilo(x)).collect::<Vec<f64>>();
        let motor = knm(&self.trend.motor_torque_nm);
        let bo = units::kilo(self.break_off_torque_nm);
        let torques = padded_range(motor.iter().copied(), &[0.0, bo]);
        let mut chart = panel(
            &lower,
            Axes {
                caption: "Motor torque",
                x: 0.0..t_end,
                y: torques,
                x_desc: "time (s)",
                y_desc: "torque (kN m)",
                y_is_depth: false,
            },
        )?;
        with_level(
            &lower,
            &mut chart,
            (t, &motor, MOTOR, "motor torque"),
            (bo, BREAK_OFF, &format!("break-off torque {bo:.1} kN m")),
        )?;
        if let Some((area, a)) = axial {
            self.draw_axial(&area, a, t_end)?;
        }
        Ok(())
    }
}

impl TrendPlot<'_> {
    /// The axial row: hook load (with the static one dashed), and block and bit axial
    /// speed.
    fn draw_axial<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        a: &AxialTrend,
        t_end: f64,
    ) -> DrawResult<DB::ErrorType> {
        let t = &self.trend.time_s;
        let (left, right) = area.split_horizontally(SIZE.0 as i32 / 2);
        let hook: Vec<f64> = a.hook_load_n.iter().map(|&f| units::kilo(f)).collect();
        let hook_static = units::kilo(self.static_hook_load_n);
        let mut chart = panel(
            &left,
            Axes {
                caption: "Hook load",
                x: 0.0..t_end,
                y: padded_range(hook.iter().copied(), &[hook_static]),
                x_desc: "time (s)",
                y_desc: "hook load (kN)",
                y_is_depth: false,
            },
        )?;
        with_level(
            &left,
            &mut chart,
            (t, &hook, HOOK, "hook load"),
            (
                hook_static,
                SETPOINT,
                &format!("hanging {hook_static:.0} kN"),
            ),
        )?;
        let speeds = a.bit_axial_speed_m_s.iter().chain(&a.block_speed_m_s);
        let mut chart = panel(
            &right,
            Axes {
                caption: "Axial speed (down +)",
                x: 0.0..t_end,
                y: padded_range(speeds.copied(), &[0.0]),
                x_desc: "time (s)",
                y_desc: "speed (m/s)",
                y_is_depth: false,
            },
        )?;
        series(
            &mut chart,
            t.iter().copied().zip(a.block_speed_m_s.iter().copied()),
            TOP_DRIVE,
            Stroke::Solid,
            "block",
        )?;
        series(
            &mut chart,
            t.iter().copied().zip(a.bit_axial_speed_m_s.iter().copied()),
            BIT,
            Stroke::Solid,
            "bit",
        )?;
        legend_row(
            &right,
            &[
                ("block", TOP_DRIVE, Stroke::Solid),
                ("bit", BIT, Stroke::Solid),
            ],
        )?;
        Ok(())
    }
}

/// A series against time `(t, values, colour, label)` and a constant level dashed
/// across the panel `(level, colour, label)`, with their legend row on `area`.
fn with_level<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &mut Chart<'_, DB>,
    (t, values, color, label): (&[f64], &[f64], RGBColor, &str),
    (level, level_color, level_label): (f64, RGBColor, &str),
) -> DrawResult<DB::ErrorType> {
    let t_end = chart.x_range().end;
    series(
        chart,
        t.iter().copied().zip(values.iter().copied()),
        color,
        Stroke::Solid,
        label,
    )?;
    series(
        chart,
        [(0.0, level), (t_end, level)],
        level_color,
        Stroke::Dashed,
        level_label,
    )?;
    legend_row(
        area,
        &[
            (label, color, Stroke::Solid),
            (level_label, level_color, Stroke::Dashed),
        ],
    )
}

/// A legend in one row at the top right of `area`, beside the panel's caption and
/// clear of the data.
fn legend_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(&str, RGBColor, Stroke)],
) -> DrawResult<DB::ErrorType> {
    const KEY: i32 = 30;
    const GAP: i32 = 8;
    const SPACING: i32 = 26;
    let style = text(17);
    let mut widths = Vec::with_capacity(entries.len());
    for (label, _, _) in entries {
        widths.push(area.estimate_text_size(label, &style)?.0 as i32);
    }
    let total: i32 = widths.iter().map(|w| KEY + GAP + w + SPACING).sum::<i32>() - SPACING;
    let (w, _) = area.dim_in_pixel();
    let mut x = w as i32 - 28 - total;
    let y = 22;
    for ((label, color, stroke), width) in entries.iter().zip(widths) {
        let key = vec![(x, y), (x + KEY, y)];
        match stroke {
            Stroke::Solid => area.draw(&PathElement::new(key, color.stroke_width(3)))?,
            Stroke::Dashed => {
                area.draw(&DashedPathElement::new(key, 7, 5, color.stroke_width(2)))?
            }
        }
        area.draw_text(
            label,
            &style.pos(Pos::new(HPos::Left, VPos::Center)),
            (x + KEY + GAP, y),
        )?;
        x += KEY + GAP + width + SPACING;
    }
    Ok(())
}

/// A colour for snapshot `i` of `n`: along the viridis colour map, dark to light.
fn snapshot_color(i: usize, n: usize) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (220.0, 200.0, 30.0),
    ];
    let f = if n <= 1 {
        0.0
    } else {
        i as f64 / (n - 1) as f64
    };
    let x = f * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let u = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * u).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// What one depth panel of `profiles.png` shows.
struct DepthPanel<'f> {
    caption: &'f str,
    x: std::ops::Range<f64>,
    x_desc: &'f str,
    /// A profile at the break-off depths drawn dashed first: values, colour, label.
    reference: Option<(&'f [f64], RGBColor, &'f str)>,
    /// The values of a snapshot along its cells, if it has them.
    value: fn(&Profile) -> Option<&[f64]>,
    /// From SI to the axis unit.
    scale: fn(f64) -> f64,
    legend: SeriesLabelPosition,
}

impl ProfilesPlot<'_> {
    /// One panel against measured depth (downwards): the dashed reference, then one
    /// line per snapshot in the snapshot colours, with the legend.
    fn depth_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        depth_end: f64,
        p: DepthPanel<'_>,
    ) -> DrawResult<DB::ErrorType> {
        let mut chart = panel(
            area,
            Axes {
                caption: p.caption,
                x: p.x,
                // Depth increases downwards: plot −MD and label it as MD.
                y: -depth_end..0.0,
                x_desc: p.x_desc,
                y_desc: "measured depth (m)",
                y_is_depth: true,
            },
        )?;
        if let Some((values, color, label)) = p.reference {
            series(
                &mut chart,
                self.break_off_md_m
                    .iter()
                    .zip(values)
                    .map(|(x, v)| ((p.scale)(*v), -x)),
                color,
                Stroke::Dashed,
                label,
            )?;
        }
        let n = self.profiles.len();
        for (i, snapshot) in self.profiles.iter().enumerate() {
            if let Some(values) = (p.value)(snapshot) {
                series(
                    &mut chart,
                    snapshot
                        .md_m
                        .iter()
                        .zip(values)
                        .map(|(x, v)| ((p.scale)(*v), -x)),
                    snapshot_color(i, n),
                    Stroke::Solid,
                    format!("t = {:.1} s", snapshot.time_s),
                )?;
            }
        }
        legend(&mut chart, p.legend)
    }
}

impl Figure for ProfilesPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType> {
        root.fill(&WHITE)?;
        let root = root.titled(self.title, text(26))?;
        let axial = self.profiles.iter().any(|p| p.axial.is_some());
        let (left, right, force) = if axial {
            let mut columns = root.split_evenly((1, 3)).into_iter();
            let mut next = || columns.next().expect("three columns");
            let (left, right, force) = (next(), next(), next());
            (left, right, Some(force))
        } else {
            let (left, right) = root.split_horizontally(SIZE.0 as i32 / 2);
            (left, right, None)
        };
        let depth_end = self
            .break_off_md_m
            .last()
            .copied()
            .or_else(|| self.profiles.first().and_then(|p| p.md_m.last().copied()))
            .unwrap_or(1.0);

        let torques = padded_range(
            self.profiles
                .iter()
                .flat_map(|p| p.torque_nm.iter().map(|&x| units::kilo(x)))
                .chain(self.break_off_nm.iter().map(|&x| units::kilo(x))),
            &[0.0],
        );
        // Room on the right, where torque is largest only near the surface, for the legend.
        let torques = torques.start..torques.end + 0.35 * (torques.end - torques.start);
        self.depth_panel(
            &left,
            depth_end,
            DepthPanel {
                caption: "Torque along the string",
                x: torques,
                x_desc: "torque (kN m)",
                reference: Some((self.break_off_nm, BREAK_OFF, "break-off torque")),
                value: |p| Some(&p.torque_nm),
                scale: units::kilo,
                legend: SeriesLabelPosition::LowerRight,
            },
        )?;

        let speeds = padded_range(
            self.profiles
                .iter()
                .flat_map(|p| p.speed_rad_s.iter().map(|&w| units::rpm(w))),
            &[0.0],
        );
        self.depth_panel(
            &right,
            depth_end,
            DepthPanel {
                caption: "Speed along the string",
                x: speeds,
                x_desc: "speed (rpm)",
                reference: None,
                value: |p| Some(&p.speed_rad_s),
                scale: units::rpm,
                legend: SeriesLabelPosition::UpperRight,
            },
        )?;
        if let Some(area) = force {
            fn mega(f: f64) -> f64 {
                f * 1e-6
            }
            let forces = padded_range(
                self.profiles
                    .iter()
                    .filter_map(|p| p.axial.as_ref())
                    .flat_map(|a| a.force_n.iter().map(|&f| mega(f)))
                    .chain(self.hanging_tension_n.iter().map(|&f| mega(f))),
                &[0.0],
            );
            self.depth_panel(
                &area,
                depth_end,
                DepthPanel {
                    caption: "Axial force (tension +)",
                    x: forces,
                    x_desc: "tension (MN)",
                    reference: Some((self.hanging_tension_n, SETPOINT, "hanging")),
                    value: |p| p.axial.as_ref().map(|a| &a.force_n[..]),
                    scale: mega,
                    // The tension grows upwards: the upper left is clear.
                    legend: SeriesLabelPosition::UpperLeft,
                },
            )?;
        }
        Ok(())
    }
}
