//! Recorded start-ups: the rig's CSV of time, top-drive speed and torque (and, where
//! logged, bit speed), read into a [`Trend`] for fitting (`stickslip fit`).
//!
//! The file has a header line naming its columns; blank lines and lines starting
//! with `#` are skipped. The default columns are `time_s`, `top_drive_speed_rpm`,
//! `torque_nm` (the top-drive torque as the rig logs it: the drive's current, which
//! holds the top drive's inertia) and, if present, `bit_speed_rpm`. Other names and
//! units are mapped with a [`RecordFormat`]; the values are converted to SI here, at
//! the edge. A time window cuts the record. Every problem is an error that names the
//! file, the line, the column and the value: a missing column, a cell that is not a
//! number, a time that does not increase, a gap in the sampling.

use crate::csv;
use crate::error::{CaseError, Location};
use crate::source::SourceText;
use crate::survey::column_location;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use stickslip::{RPM, Trend};

pub use stickslip::units::FOOT_POUND_NM;

/// Unit of a speed column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpeedUnit {
    /// Revolutions per minute (`rpm`).
    #[default]
    Rpm,
    /// Radians per second (`rad/s`).
    RadPerS,
}

impl SpeedUnit {
    /// Factor to rad/s.
    pub fn to_rad_s(self) -> f64 {
        match self {
            SpeedUnit::Rpm => RPM,
            SpeedUnit::RadPerS => 1.0,
        }
    }
}

impl FromStr for SpeedUnit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "rpm" | "rev/min" => Ok(SpeedUnit::Rpm),
            "rad/s" | "rad_s" | "rad-s" | "rads" => Ok(SpeedUnit::RadPerS),
            other => Err(format!("`{other}` is not a speed unit; use rpm or rad/s")),
        }
    }
}

/// Unit of a torque column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TorqueUnit {
    /// Newton metres (`N m`, `Nm`).
    #[default]
    NewtonMetre,
    /// Kilonewton metres (`kN m`, `kNm`).
    KiloNewtonMetre,
    /// Foot-pounds force (`ft-lbf`, `ft lbf`, `lbf ft`).
    FootPound,
}

impl TorqueUnit {
    /// Factor to N m.
    pub fn to_nm(self) -> f64 {
        match self {
            TorqueUnit::NewtonMetre => 1.0,
            TorqueUnit::KiloNewtonMetre => stickslip::units::KILO,
            TorqueUnit::FootPound => FOOT_POUND_NM,
        }
    }
}

impl FromStr for TorqueUnit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let key: String = s
            .trim()
            .to_ascii_lowercase()
            .chars()
            .filter(|c| c.is_ascii_alphabetic())
            .collect();
        match key.as_str() {
            "nm" => Ok(TorqueUnit::NewtonMetre),
            "knm" => Ok(TorqueUnit::KiloNewtonMetre),
            "ftlbf" | "lbfft" | "ftlb" => Ok(TorqueUnit::FootPound),
            _ => Err(format!(
                "`{}` is not a torque unit; use N.m, kN.m or ft-lbf",
                s.trim()
            )),
        }
    }
}

/// Which columns hold what, in which units, and which part of the record to use.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordFormat {
    /// Time column \[s\].
    pub time_column: String,
    /// Top-drive speed column.
    pub speed_column: String,
    /// Unit of the speed columns.
    pub speed_unit: SpeedUnit,
    /// Top-drive torque column.
    pub torque_column: String,
    /// Unit of the torque column.
    pub torque_unit: TorqueUnit,
    /// Bit-speed column, read if present.
    pub bit_speed_column: String,
    /// An error if the bit-speed column is missing (set when it was named).
    pub bit_speed_required: bool,
    /// Keep only rows with `from ≤ t ≤ to` \[s, record time\].
    pub window_s: Option<(f64, f64)>,
    /// A step longer than this many times the median step is a gap.
    pub max_gap_factor: f64,
}

impl Default for RecordFormat {
    fn default() -> Self {
        Self {
            time_column: "time_s".into(),
            speed_column: "top_drive_speed_rpm".into(),
            speed_unit: SpeedUnit::Rpm,
            torque_column: "torque_nm".into(),
            torque_unit: TorqueUnit::NewtonMetre,
            bit_speed_column: "bit_speed_rpm".into(),
            bit_speed_required: false,
            window_s: None,
            max_gap_factor: 5.0,
        }
    }
}

/// A record read and converted.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The file.
    pub path: PathBuf,
    /// Time, top-drive speed \[rad/s\], torque in `motor_torque_nm` \[N m\], bit speed
    /// \[rad/s\] (empty if not recorded); `surface_torque_nm` is empty.
    pub trend: Trend,
    /// 1-based file line of each row.
    pub lines: Vec<usize>,
    /// Whether the bit speed was recorded.
    pub has_bit_speed: bool,
}

/// Fewest rows a record (after the window) may have.
pub const MIN_ROWS: usize = 20;

/// Read the record CSV at `path`.
pub fn read(path: &Path, format: &RecordFormat) -> Result<Record, CaseError> {
    let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read {
        path: path.to_path_buf(),
        what: "the record file",
        source,
    })?;
    parse(path, text, format)
}

/// Parse the text of a record CSV; `path` names it in messages.
pub fn parse(path: &Path, text: String, format: &RecordFormat) -> Result<Record, CaseError> {
    let source = SourceText::new(path, text);
    let fail = |at: Location, message: String| CaseError::Record {
        at: Box::new(at),
        message,
    };
    let mut lines = source
        .text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (header_line, header) = lines.next().ok_or_else(|| {
        fail(
            Location::file(path),
            "the file is empty; expected a header line naming the columns, e.g. \
             time_s,top_drive_speed_rpm,torque_nm"
                .into(),
        )
    })?;
    let names: Vec<String> = csv::split(header).into_iter().map(csv::unquote).collect();
    let find = |name: &str, option: &str| -> Result<usize, CaseError> {
        names.iter().position(|n| n == name).ok_or_else(|| {
            fail(
                source.line(header_line),
                format!(
                    "no column `{name}` (the header has {}); name another with {option} NAME",
                    names.join(", ")
                ),
            )
        })
    };
    let time_c = find(&format.time_column, "--time-column")?;
    let speed_c = find(&format.speed_column, "--speed-column")?;
    let torque_c = find(&format.torque_column, "--torque-column")?;
    let bit_c = match find(&format.bit_speed_column, "--bit-speed-column") {
        Ok(c) => Some(c),
        Err(e) if format.bit_speed_required => return Err(e),
        Err(_) => None,
    };
    let speed_factor = format.speed_unit.to_rad_s();
    let torque_factor = format.torque_unit.to_nm();
    let mut trend = Trend::default();
    let mut row_lines = Vec::new();
    let mut previous: Option<(f64, usize)> = None;
    for (line_no, raw) in lines {
        let fields = csv::split(raw);
        if fields.len() != names.len() {
            return Err(fail(
                source.line(line_no),
                format!(
                    "{} cells, but the header names {} columns",
                    fields.len(),
                    names.len()
                ),
            ));
        }
        let number = |c: usize| -> Result<f64, CaseError> {
            let cell = csv::unquote(fields[c]);
            let at = || column_location(&source, line_no, raw, c);
            if cell.is_empty() {
                return Err(fail(
                    at(),
                    format!("column {}: the cell is empty", names[c]),
                ));
            }
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(fail(
                    at(),
                    format!("column {}: `{cell}` is not a number", names[c]),
                )),
            }
        };
        let t = number(time_c)?;
        if let Some((tp, lp)) = previous
            && t <= tp
        {
            return Err(fail(
                column_location(&source, line_no, raw, time_c),
                format!(
                    "column {}: time {t} s is not after {tp} s on line {lp}; times must increase",
                    names[time_c]
                ),
            ));
        }
        previous = Some((t, line_no));
        if let Some((from, to)) = format.window_s
            && !(from..=to).contains(&t)
        {
            continue;
        }
        trend.time_s.push(t);
        trend
            .top_drive_speed_rad_s
            .push(number(speed_c)? * speed_factor);
        trend
            .motor_torque_nm
            .push(number(torque_c)? * torque_factor);
        if let Some(c) = bit_c {
            trend.bit_speed_rad_s.push(number(c)? * speed_factor);
        }
        row_lines.push(line_no);
    }
    let rows = trend.len();
    if rows < MIN_ROWS {
        let what = match (format.window_s, previous) {
            (Some((from, to)), Some(_)) => format!(" in the window {from} to {to} s"),
            _ => String::new(),
        };
        return Err(fail(
            Location::file(path),
            format!("{rows} rows{what}; a record needs at least {MIN_ROWS}"),
        ));
    }
    check_gaps(
        &source,
        &trend.time_s,
        &row_lines,
        format.max_gap_factor,
        &names[time_c],
    )?;
    Ok(Record {
        path: path.to_path_buf(),
        has_bit_speed: bit_c.is_some(),
        trend,
        lines: row_lines,
    })
}

/// A step longer than `factor` times the median step is a gap in the record.
fn check_gaps(
    source: &SourceText,
    t: &[f64],
    lines: &[usize],
    factor: f64,
    column: &str,
) -> Result<(), CaseError> {
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    match t.windows(2).position(|w| w[1] - w[0] > factor * median) {
        Some(i) => Err(CaseError::Record {
            at: Box::new(source.line(lines[i + 1])),
            message: format!(
                "column {column}: a gap of {:.4} s after {} s (line {}), more than {factor} times \
                 the record's usual step of {median:.4} s; cut the record before or after it \
                 with --window",
                t[i + 1] - t[i],
                t[i],
                lines[i]
            ),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_text(text: &str, format: &RecordFormat) -> Result<Record, String> {
        parse(Path::new("rec.csv"), text.into(), format).map_err(|e| e.to_string())
    }

    fn rows(n: usize, step: f64) -> String {
        (0..n)
            .map(|i| format!("{:.3},{},{}\n", i as f64 * step, 60.0, 1000.0 + i as f64))
            .collect()
    }

    #[test]
    fn reads_default_columns_in_si() {
        let text = format!(
            "# a start-up\ntime_s,top_drive_speed_rpm,torque_nm\n{}",
            rows(30, 0.01)
        );
        let r = read_text(&text, &RecordFormat::default()).unwrap();
        assert_eq!(r.trend.len(), 30);
        assert!((r.trend.top_drive_speed_rad_s[0] - 60.0 * RPM).abs() < 1e-12);
        assert_eq!(r.trend.motor_torque_nm[2], 1002.0);
        assert!(!r.has_bit_speed && r.trend.bit_speed_rad_s.is_empty());
        assert_eq!(r.lines[0], 3);
    }

    #[test]
    fn maps_names_units_and_a_window() {
        let body: String = (0..40)
            .map(|i| format!("\"{:.2}\", 2.0, 10, 1.5\n", i as f64 * 0.1))
            .collect();
        let text = format!("Time,\"RPM\",Torque,Bit\n{body}");
        let format = RecordFormat {
            time_column: "Time".into(),
            speed_column: "RPM".into(),
            speed_unit: SpeedUnit::RadPerS,
            torque_column: "Torque".into(),
            torque_unit: "ft-lbf".parse().unwrap(),
            bit_speed_column: "Bit".into(),
            bit_speed_required: true,
            window_s: Some((1.0, 3.0)),
            ..RecordFormat::default()
        };
        let r = read_text(&text, &format).unwrap();
        assert_eq!(r.trend.len(), 21);
        assert_eq!(r.trend.time_s[0], 1.0);
        assert_eq!(r.trend.top_drive_speed_rad_s[0], 2.0);
        assert!((r.trend.motor_torque_nm[0] - 10.0 * FOOT_POUND_NM).abs() < 1e-9);
        assert_eq!(r.trend.bit_speed_rad_s[0], 1.5);
        assert_eq!(
            "kN m".parse::<TorqueUnit>(),
            Ok(TorqueUnit::KiloNewtonMetre)
        );
        assert!("psi".parse::<TorqueUnit>().is_err());
        assert!("deg/s".parse::<SpeedUnit>().is_err());
    }

    #[test]
    fn names_file_line_column_and_value() {
        let header = "time_s,top_drive_speed_rpm,torque_nm\n";
        let e = read_text(
            &format!("time_s,rpm,torque_nm\n{}", rows(30, 0.01)),
            &RecordFormat::default(),
        )
        .unwrap_err();
        assert!(
            e.starts_with("rec.csv, line 1: no column `top_drive_speed_rpm`"),
            "{e}"
        );
        assert!(e.contains("--speed-column"), "{e}");

        let mut body = rows(30, 0.01);
        body = body.replacen("1003", "abc", 1);
        let e = read_text(&format!("{header}{body}"), &RecordFormat::default()).unwrap_err();
        assert!(
            e.starts_with("rec.csv, line 5, column 10: column torque_nm: `abc` is not a number"),
            "{e}"
        );

        let mut body = rows(30, 0.01);
        body = body.replacen("0.050,", "0.030,", 1);
        let e = read_text(&format!("{header}{body}"), &RecordFormat::default()).unwrap_err();
        assert!(
            e.contains(
                "line 7, column 1: column time_s: time 0.03 s is not after 0.04 s on line 6"
            ),
            "{e}"
        );

        let body = format!("{}{}", rows(30, 0.01), "5.0,60,1000\n");
        let e = read_text(&format!("{header}{body}"), &RecordFormat::default()).unwrap_err();
        assert!(
            e.contains("line 32: column time_s: a gap of 4.7100 s after 0.29 s (line 31)"),
            "{e}"
        );

        let e = read_text(
            &format!("{header}{}", rows(5, 0.01)),
            &RecordFormat::default(),
        )
        .unwrap_err();
        assert!(e.contains("5 rows; a record needs at least 20"), "{e}");

        let e = read_text(&format!("{header}0,1\n"), &RecordFormat::default()).unwrap_err();
        assert!(
            e.contains("line 2: 2 cells, but the header names 3 columns"),
            "{e}"
        );
    }
}
