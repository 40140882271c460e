//! `sweep.png` of `stickslip sweep` and `merge`: with one varied key the metrics
//! against it (severity, period, torque), observed and predicted; with two, a map of
//! the stick-slip severity over the grid with the stick-slip boundary drawn between
//! the cells that are in stick-slip and those that are not (a stability map).
//!
//! A key whose values are words (e.g. `top_drive.controller=pi,soft-speed,z-torque`)
//! is a category: with one numeric key, the map has a row per category; with two,
//! there is one map per category, side by side, on a common colour scale.

use super::{
    Axes, DrawResult, Figure, GRID, Stroke, legend_row, padded_range, panel, series, snapshot_color,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use stickslip::units;
use stickslip_study::{Row, Table};

const OBSERVED: RGBColor = RGBColor(31, 119, 180);
const PREDICTED: RGBColor = RGBColor(214, 39, 40);
const LOWER: RGBColor = RGBColor(255, 127, 14);
const NO_DATA: RGBColor = RGBColor(200, 200, 200);

/// One run as the plot needs it.
#[derive(Debug, Clone, PartialEq)]
struct Point {
    x: f64,
    y: f64,
    /// Index into the categories, if a key holds words.
    category: Option<usize>,
    stick_slip: Option<bool>,
    severity: Option<f64>,
    period_s: Option<f64>,
    predicted_period_s: Option<f64>,
    torque_max_nm: Option<f64>,
    torque_min_nm: Option<f64>,
    predicted_min_nm: Option<f64>,
    break_off_nm: Option<f64>,
}

/// What `sweep.png` shows.
pub struct SweepPlot {
    title: String,
    /// The numeric keys, in order.
    keys: Vec<String>,
    points: Vec<Point>,
    /// The category key and its values in run order, if one key holds words; each
    /// point's `category` indexes them.
    category: Option<(String, Vec<String>)>,
}

/// Whether every row's value of the `k`-th key is a number.
fn numeric(table: &Table, k: usize) -> bool {
    table.rows.iter().all(|r| r.values[k].number.is_some())
}

impl SweepPlot {
    /// The plot of a table with one or two varied keys whose values are numbers,
    /// plus at most one whose values are words (a category) when there is a numeric
    /// one; `None` otherwise.
    pub fn of(table: &Table, title: String) -> Option<Self> {
        let (numbers, words): (Vec<usize>, Vec<usize>) =
            (0..table.keys.len()).partition(|&k| numeric(table, k));
        if numbers.is_empty() || numbers.len() > 2 || words.len() > 1 {
            return None;
        }
        let keys: Vec<String> = numbers.iter().map(|&k| table.keys[k].clone()).collect();
        let category = words.first().map(|&k| {
            let mut rows: Vec<&Row> = table.rows.iter().collect();
            rows.sort_by_key(|r| r.run);
            let mut names: Vec<String> = vec![];
            for r in rows {
                let v = &r.values[k].text;
                if !names.contains(v) {
                    names.push(v.clone());
                }
            }
            (k, names)
        });
        let mut points = Vec::with_capacity(table.rows.len());
        for row in &table.rows {
            let x = row.values[numbers[0]].number?;
            let y = match numbers.get(1) {
                Some(&k) => row.values[k].number?,
                None => 0.0,
            };
            let category_index = category
                .as_ref()
                .and_then(|(k, names)| names.iter().position(|n| *n == row.values[*k].text));
            let e = row.estimates.as_ref();
            let o = row.observed();
            points.push(Point {
                x,
                y,
                category: category_index,
                stick_slip: o.map(|o| o.stick_slip),
                severity: o.and_then(|o| o.severity),
                period_s: o.and_then(|o| o.period_s),
                predicted_period_s: e.and_then(|e| e.predicted_period_s),
                torque_max_nm: o.map(|o| o.motor_torque_max_nm),
                torque_min_nm: o.map(|o| o.motor_torque_min_nm),
                predicted_min_nm: e.map(|e| e.predicted_min_torque_nm),
                break_off_nm: e.map(|e| e.break_off_torque_nm),
            });
        }
        points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        Some(Self {
            title,
            keys,
            points,
            category: category.map(|(k, names)| (table.keys[k].clone(), names)),
        })
    }
}

/// Write `sweep.png` and its SVG twin.
pub fn write_sweep(plot: &SweepPlot, png: &Path, svg: &Path) -> anyhow::Result<()> {
    super::write_figure(plot, png, svg)
}

impl Figure for SweepPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType> {
        root.fill(&WHITE)?;
        let root = root.titled(&format!("Sweep of {}", self.title), super::text(26))?;
        match (&self.category, self.keys.len()) {
            (Some((key, names)), 1) => {
                // A row per category: y is the category's index.
                let points: Vec<Point> = self
                    .points
                    .iter()
                    .map(|p| Point {
                        y: p.category.unwrap_or(0) as f64,
                        ..p.clone()
                    })
                    .collect();
                let keys = [self.keys[0].clone(), key.clone()];
                self.draw_map(&root, &[(&points, String::new())], &keys, Some(names))
            }
            (Some((key, names)), _) => {
                let facets: Vec<(Vec<Point>, String)> = names
                    .iter()
                    .enumerate()
                    .map(|(i, n)| {
                        let p = self
                            .points
                            .iter()
                            .filter(|p| p.category == Some(i))
                            .cloned()
                            .collect();
                        (p, format!("{key} = {n}"))
                    })
                    .collect();
                let facets: Vec<(&[Point], String)> =
                    facets.iter().map(|(p, c)| (&p[..], c.clone())).collect();
                self.draw_map(&root, &facets, &self.keys, None)
            }
            (None, 2) => self.draw_map(&root, &[(&self.points, String::new())], &self.keys, None),
            (None, _) => self.draw_lines(&root),
        }
    }
}

/// The distinct values of `v`, sorted.
pub(super) fn distinct(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = v.collect();
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * a.abs().max(1.0));
    out
}

/// Index of `v` in the sorted distinct `values`.
pub(super) fn index_of(values: &[f64], v: f64) -> usize {
    values
        .partition_point(|&x| x < v - 1e-12 * v.abs().max(1.0))
        .min(values.len() - 1)
}

/// The cell edges of each value: halfway to its neighbours (a lone value gets ±0.5).
fn edges(values: &[f64]) -> Vec<(f64, f64)> {
    let n = values.len();
    let half = |i: usize, j: usize| 0.5 * (values[j] - values[i]);
    (0..n)
        .map(|i| {
            let below = if i > 0 { Some(half(i - 1, i)) } else { None };
            let above = if i + 1 < n {
                Some(half(i, i + 1))
            } else {
                None
            };
            let (b, a) = match (below, above) {
                (Some(b), Some(a)) => (b, a),
                (Some(b), None) => (b, b),
                (None, Some(a)) => (a, a),
                (None, None) => (0.5, 0.5),
            };
            (values[i] - b, values[i] + a)
        })
        .collect()
}

/// Values over a grid of sorted distinct `xs` and `ys` (`values[i][j]` at `xs[i]`,
/// `ys[j]`; `None` for no result), drawn as cells coloured from `lo` to `hi`.
pub(super) struct Cells<'a> {
    pub xs: &'a [f64],
    pub ys: &'a [f64],
    pub values: &'a [Vec<Option<f64>>],
    pub lo: f64,
    pub hi: f64,
}

impl Cells<'_> {
    /// The colour of `v` along viridis from `lo` to `hi`.
    pub fn color(&self, v: f64) -> RGBColor {
        let f = ((v - self.lo) / (self.hi - self.lo).max(1e-300)).clamp(0.0, 1.0);
        snapshot_color((1000.0 * f) as usize, 1001)
    }

    /// The x and y ranges that hold every cell.
    pub fn ranges(&self) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
        let (xe, ye) = (edges(self.xs), edges(self.ys));
        (xe[0].0..xe[xe.len() - 1].1, ye[0].0..ye[ye.len() - 1].1)
    }

    /// Draw the cells; with `flags`, an edge between neighbours whose flags differ.
    pub fn draw<DB: DrawingBackend>(
        &self,
        chart: &mut super::Chart<'_, DB>,
        flags: Option<&[Vec<Option<bool>>]>,
    ) -> DrawResult<DB::ErrorType> {
        let (xe, ye) = (edges(self.xs), edges(self.ys));
        for (i, column) in self.values.iter().enumerate() {
            for (j, v) in column.iter().enumerate() {
                let fill = v
                    .filter(|v| v.is_finite())
                    .map_or(NO_DATA, |v| self.color(v));
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(xe[i].0, ye[j].0), (xe[i].1, ye[j].1)],
                    fill.filled(),
                )))?;
            }
        }
        let Some(flags) = flags else { return Ok(()) };
        let line = BLACK.stroke_width(4);
        for i in 0..self.xs.len() {
            for j in 0..self.ys.len() {
                let here = flags[i][j];
                let differs =
                    |other: Option<bool>| matches!((here, other), (Some(a), Some(b)) if a != b);
                if here == Some(true) {
                    chart.draw_series(std::iter::once(Circle::new(
                        (self.xs[i], self.ys[j]),
                        4,
                        BLACK.filled(),
                    )))?;
                }
                if i + 1 < self.xs.len() && differs(flags[i + 1][j]) {
                    let x = xe[i].1;
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(x, ye[j].0), (x, ye[j].1)],
                        line,
                    )))?;
                }
                if j + 1 < self.ys.len() && differs(flags[i][j + 1]) {
                    let y = ye[j].1;
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(xe[i].0, y), (xe[i].1, y)],
                        line,
                    )))?;
                }
            }
        }
        Ok(())
    }

    /// A vertical colour bar from `lo` (bottom) to `hi` in `area`, titled `label`.
    pub fn bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        label: &str,
    ) -> DrawResult<DB::ErrorType> {
        let (w, h) = area.dim_in_pixel();
        let (x0, x1) = (20, 50.min(w as i32));
        let (y0, y1) = (70, h as i32 - 70);
        let steps = 100;
        for k in 0..steps {
            let f = k as f64 / steps as f64;
            let ya = y1 - ((y1 - y0) as f64 * (f + 1.0 / steps as f64)) as i32;
            let yb = y1 - ((y1 - y0) as f64 * f) as i32;
            let v = self.lo + f * (self.hi - self.lo);
            area.draw(&Rectangle::new(
                [(x0, ya), (x1, yb)],
                self.color(v).filled(),
            ))?;
        }
        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], GRID.stroke_width(1)))?;
        let style = super::text(17).pos(Pos::new(HPos::Left, VPos::Center));
        area.draw_text(&format!("{:.2}", self.hi), &style, (x1 + 6, y0))?;
        area.draw_text(&format!("{:.2}", self.lo), &style, (x1 + 6, y1))?;
        area.draw_text(label, &style, (x0 - 10, y0 - 30))?;
        Ok(())
    }
}

impl SweepPlot {
    /// Severity maps side by side, one per `(points, caption)` facet, on one colour
    /// scale; `row_names` labels the rows of a categorical y axis (y = index).
    fn draw_map<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        facets: &[(&[Point], String)],
        keys: &[String],
        row_names: Option<&Vec<String>>,
    ) -> DrawResult<DB::ErrorType> {
        let (strip, body) = root.split_vertically(40);
        let (maps_area, bar_area) = body.split_horizontally(super::SIZE.0 as i32 - 150);
        let areas = maps_area.split_evenly((1, facets.len().max(1)));
        let hi = self
            .points
            .iter()
            .filter_map(|p| p.severity)
            .fold(0.0f64, f64::max)
            .max(1e-9);
        let mut bar = None;
        for ((points, caption), area) in facets.iter().zip(&areas) {
            let xs = distinct(points.iter().map(|p| p.x));
            let ys = distinct(points.iter().map(|p| p.y));
            if xs.is_empty() || ys.is_empty() {
                continue;
            }
            let mut values = vec![vec![None; ys.len()]; xs.len()];
            let mut flags = vec![vec![None; ys.len()]; xs.len()];
            for p in points.iter() {
                let (i, j) = (index_of(&xs, p.x), index_of(&ys, p.y));
                values[i][j] = p.severity;
                flags[i][j] = p.stick_slip;
            }
            let cells = Cells {
                xs: &xs,
                ys: &ys,
                values: &values,
                lo: 0.0,
                hi,
            };
            let (x, y) = cells.ranges();
            let caption = if caption.is_empty() {
                "Stick-slip severity (max - min bit speed) / (2 mean)".to_string()
            } else {
                format!("Severity, {caption}")
            };
            let axes = Axes {
                caption: &caption,
                x,
                y,
                x_desc: &keys[0],
                y_desc: &keys[1],
                y_is_depth: false,
            };
            let mut chart = match row_names {
                Some(names) => super::category_panel(area, axes, names)?,
                None => panel(area, axes)?,
            };
            cells.draw(&mut chart, Some(&flags))?;
            bar = Some((xs.clone(), ys.clone(), values.clone()));
        }
        if let Some((xs, ys, values)) = &bar {
            let cells = Cells {
                xs,
                ys,
                values,
                lo: 0.0,
                hi,
            };
            cells.bar(&bar_area, "severity")?;
        }
        strip.draw_text(
            "dots: in stick-slip; black line: stick-slip boundary; grey: no severity (the bit did not turn in the second half, or the run failed)",
            &super::text(17).pos(Pos::new(HPos::Left, VPos::Center)),
            (96, 22),
        )?;
        Ok(())
    }

    fn draw_lines<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> DrawResult<DB::ErrorType> {
        let (strip, body) = root.split_vertically(40);
        let areas = body.split_evenly((1, 3));
        let xs: Vec<f64> = self.points.iter().map(|p| p.x).collect();
        let x = padded_range(xs.iter().copied(), &[]);
        let pick = |f: fn(&Point) -> Option<f64>| -> Vec<(f64, f64)> {
            self.points
                .iter()
                .filter_map(|p| f(p).map(|v| (p.x, v)))
                .collect()
        };
        // Severity, with stick-slip runs filled.
        let severity = pick(|p| p.severity);
        let mut chart = panel(
            &areas[0],
            Axes {
                caption: "Severity (filled: in stick-slip)",
                x: x.clone(),
                y: padded_range(severity.iter().map(|v| v.1), &[0.0]),
                x_desc: &self.keys[0],
                y_desc: "(max - min) / (2 mean) bit speed",
                y_is_depth: false,
            },
        )?;
        series(
            &mut chart,
            severity.iter().copied(),
            OBSERVED,
            Stroke::Solid,
            "severity",
        )?;
        for p in &self.points {
            if let Some(s) = p.severity {
                let style = if p.stick_slip == Some(true) {
                    OBSERVED.filled()
                } else {
                    WHITE.filled()
                };
                chart.draw_series(std::iter::once(Circle::new((p.x, s), 6, style)))?;
                chart.draw_series(std::iter::once(Circle::new(
                    (p.x, s),
                    6,
                    OBSERVED.stroke_width(2),
                )))?;
            }
        }
        // Period.
        let observed = pick(|p| p.period_s);
        let predicted = pick(|p| p.predicted_period_s);
        let mut chart = panel(
            &areas[1],
            Axes {
                caption: "Period",
                x: x.clone(),
                y: padded_range(observed.iter().chain(&predicted).map(|v| v.1), &[0.0]),
                x_desc: &self.keys[0],
                y_desc: "period (s)",
                y_is_depth: false,
            },
        )?;
        series(&mut chart, observed, OBSERVED, Stroke::Solid, "simulated")?;
        series(&mut chart, predicted, PREDICTED, Stroke::Dashed, "eq. 35")?;
        // Torque.
        let knm = |v: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
            v.into_iter().map(|(a, b)| (a, units::kilo(b))).collect()
        };
        let max = knm(pick(|p| p.torque_max_nm));
        let min = knm(pick(|p| p.torque_min_nm));
        let predicted_min = knm(pick(|p| p.predicted_min_nm));
        let break_off = knm(pick(|p| p.break_off_nm));
        let mut chart = panel(
            &areas[2],
            Axes {
                caption: "Motor torque over the second half",
                x,
                y: padded_range(
                    max.iter()
                        .chain(&min)
                        .chain(&predicted_min)
                        .chain(&break_off)
                        .map(|v| v.1),
                    &[0.0],
                ),
                x_desc: &self.keys[0],
                y_desc: "torque (kN m)",
                y_is_depth: false,
            },
        )?;
        series(&mut chart, max, OBSERVED, Stroke::Solid, "max")?;
        series(&mut chart, min, LOWER, Stroke::Solid, "min")?;
        series(
            &mut chart,
            break_off,
            PREDICTED,
            Stroke::Dashed,
            "break-off, eq. 27",
        )?;
        series(
            &mut chart,
            predicted_min,
            LOWER,
            Stroke::Dashed,
            "min, eq. 30",
        )?;
        legend_row(
            &strip,
            &[
                ("simulated", OBSERVED, Stroke::Solid),
                ("simulated min", LOWER, Stroke::Solid),
                ("paper's estimate", PREDICTED, Stroke::Dashed),
                ("estimated min", LOWER, Stroke::Dashed),
            ],
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stickslip_study::{Outcome, Value};

    /// A table of `keys` with rows of (run, values of the keys, severity).
    fn table(keys: &[&str], rows: &[(usize, &[&str], &str)]) -> Table {
        let ok = Row::parse(
            0,
            "0,ok,17000.000,5000.000,12000.000,,,,inertia-dominated,true,,20000.000,4000.000,\
             16000.000,19000.000,3500.000,180.0000,0.0000,0.4000,,1.8000,",
        )
        .expect("an ok row");
        Table {
            keys: keys.iter().map(|k| k.to_string()).collect(),
            rows: rows
                .iter()
                .map(|(run, values, severity)| {
                    let mut row = ok.clone();
                    row.run = *run;
                    row.values = values.iter().map(|v| Value::new(v)).collect();
                    if let Outcome::Ok(o) = &mut row.outcome {
                        o.severity = severity.parse().ok();
                    }
                    row
                })
                .collect(),
            defects: vec![],
        }
    }

    #[test]
    fn a_key_of_words_is_a_category_in_run_order() {
        let t = table(
            &["top_drive.controller", "top_drive.setpoint_rpm"],
            &[
                (3, &["soft-speed", "120"], "0.1"),
                (0, &["pi", "60"], "1.2"),
                (2, &["soft-speed", "60"], "0.9"),
                (1, &["pi", "120"], "1.0"),
            ],
        );
        let plot = SweepPlot::of(&t, "t".into()).expect("a plot");
        assert_eq!(plot.keys, ["top_drive.setpoint_rpm"]);
        let (key, names) = plot.category.as_ref().unwrap();
        assert_eq!(key, "top_drive.controller");
        assert_eq!(names, &["pi", "soft-speed"]);
        let p = plot
            .points
            .iter()
            .find(|p| p.x == 120.0 && p.category == Some(1));
        assert_eq!(p.and_then(|p| p.severity), Some(0.1));
        // Only words, or two keys of words: no plot.
        let words = table(&["a"], &[(0, &["x"], "1")]);
        assert!(SweepPlot::of(&words, "t".into()).is_none());
        let two = table(&["a", "b", "c"], &[(0, &["x", "y", "1"], "1")]);
        assert!(SweepPlot::of(&two, "t".into()).is_none());
    }
}
