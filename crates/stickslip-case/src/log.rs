//! Rig logs: hours of surface channels holding many connections, read for
//! `stickslip scan`. A [`RigLog`] is the log converted to SI at the edge: time,
//! top-drive speed and torque always, and the channels that tell a start-up off
//! bottom from one on bottom or with axial motion when the log has them (bit depth,
//! hole depth, block position, hook load).
//!
//! [`read`] reads a CSV with a header line naming its columns (the names of
//! [`LogFormat`]); blank lines and lines starting with `#` are skipped, and every
//! problem is an error naming the file, the line, the column and the value.

use crate::csv;
use crate::error::{CaseError, Location};
use crate::record::{SpeedUnit, TorqueUnit};
use crate::source::SourceText;
use crate::survey::column_location;
use std::ops::Range;
use std::path::{Path, PathBuf};
use stickslip::Trend;

/// A rig log in SI units, one row per sample, times increasing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RigLog {
    /// The file.
    pub path: PathBuf,
    /// Time since the log's own origin \[s\].
    pub time_s: Vec<f64>,
    /// Top-drive (surface) speed \[rad/s\].
    pub top_drive_speed_rad_s: Vec<f64>,
    /// Top-drive torque as the rig logs it (the drive's current) \[N m\].
    pub torque_nm: Vec<f64>,
    /// Bit depth, measured depth \[m\], if logged.
    pub bit_depth_m: Option<Vec<f64>>,
    /// Hole depth, measured depth \[m\], if logged.
    pub hole_depth_m: Option<Vec<f64>>,
    /// Block position \[m\], if logged.
    pub block_position_m: Option<Vec<f64>>,
    /// Hook load \[N\], if logged.
    pub hook_load_n: Option<Vec<f64>>,
    /// 1-based file line of each row.
    pub lines: Vec<usize>,
}

impl RigLog {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True when the log has no rows.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The rows `rows` as a record for fitting: time, top-drive speed, and the torque
    /// as the motor torque (no bit speed, no string torque).
    pub fn record(&self, rows: Range<usize>) -> Trend {
        Trend {
            time_s: self.time_s[rows.clone()].to_vec(),
            top_drive_speed_rad_s: self.top_drive_speed_rad_s[rows.clone()].to_vec(),
            motor_torque_nm: self.torque_nm[rows].to_vec(),
            surface_torque_nm: Vec::new(),
            bit_speed_rad_s: Vec::new(),
        }
    }
}

/// Which columns of a log CSV hold what, in which units.
#[derive(Debug, Clone, PartialEq)]
pub struct LogFormat {
    /// Time column \[s\].
    pub time_column: String,
    /// Top-drive speed column.
    pub speed_column: String,
    /// Unit of the speed column.
    pub speed_unit: SpeedUnit,
    /// Top-drive torque column.
    pub torque_column: String,
    /// Unit of the torque column.
    pub torque_unit: TorqueUnit,
    /// Bit depth column \[m\], read if present.
    pub bit_depth_column: String,
    /// Hole depth column \[m\], read if present.
    pub hole_depth_column: String,
    /// Block position column \[m\], read if present.
    pub block_position_column: String,
    /// Hook load column \[N\], read if present.
    pub hook_load_column: String,
}

impl Default for LogFormat {
    fn default() -> Self {
        Self {
            time_column: "time_s".into(),
            speed_column: "top_drive_speed_rpm".into(),
            speed_unit: SpeedUnit::Rpm,
            torque_column: "torque_nm".into(),
            torque_unit: TorqueUnit::NewtonMetre,
            bit_depth_column: "bit_depth_m".into(),
            hole_depth_column: "hole_depth_m".into(),
            block_position_column: "block_position_m".into(),
            hook_load_column: "hook_load_n".into(),
        }
    }
}

/// Read the log CSV at `path`.
pub fn read(path: &Path, format: &LogFormat) -> Result<RigLog, CaseError> {
    let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read {
        path: path.to_path_buf(),
        what: "the log file",
        source,
    })?;
    parse(path, text, format)
}

/// Parse the text of a log CSV; `path` names it in messages.
pub fn parse(path: &Path, text: String, format: &LogFormat) -> Result<RigLog, CaseError> {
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
             time_s,top_drive_speed_rpm,torque_nm,bit_depth_m"
                .into(),
        )
    })?;
    let names: Vec<String> = csv::split(header).into_iter().map(csv::unquote).collect();
    let position = |name: &str| names.iter().position(|n| n == name);
    let find = |name: &str, option: &str| -> Result<usize, CaseError> {
        position(name).ok_or_else(|| {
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
    let optional = [
        position(&format.bit_depth_column),
        position(&format.hole_depth_column),
        position(&format.block_position_column),
        position(&format.hook_load_column),
    ];
    let (speed_factor, torque_factor) = (format.speed_unit.to_rad_s(), format.torque_unit.to_nm());
    let mut log = RigLog {
        path: path.to_path_buf(),
        ..RigLog::default()
    };
    let mut extra: [Vec<f64>; 4] = Default::default();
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
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(fail(
                    column_location(&source, line_no, raw, c),
                    format!("column {}: `{cell}` is not a finite number", names[c]),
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
        log.time_s.push(t);
        log.top_drive_speed_rad_s
            .push(number(speed_c)? * speed_factor);
        log.torque_nm.push(number(torque_c)? * torque_factor);
        for (c, v) in optional.iter().zip(extra.iter_mut()) {
            if let Some(c) = *c {
                v.push(number(c)?);
            }
        }
        log.lines.push(line_no);
    }
    let [bit, hole, block, hook] = extra;
    let some = |c: Option<usize>, v: Vec<f64>| c.map(|_| v);
    log.bit_depth_m = some(optional[0], bit);
    log.hole_depth_m = some(optional[1], hole);
    log.block_position_m = some(optional[2], block);
    log.hook_load_n = some(optional[3], hook);
    if log.is_empty() {
        return Err(fail(
            Location::file(path),
            "the log has a header but no rows".into(),
        ));
    }
    Ok(log)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_default_columns_and_the_optional_ones_present() {
        let text = "time_s,top_drive_speed_rpm,torque_nm,bit_depth_m\n\
                    0,0,10,1500\n0.5,60,20,1500\n1.0,60,30,1500.5\n";
        let log = parse(Path::new("log.csv"), text.into(), &LogFormat::default()).unwrap();
        assert_eq!(log.len(), 3);
        assert!((log.top_drive_speed_rad_s[1] - 60.0 * stickslip::RPM).abs() < 1e-12);
        assert_eq!(
            log.bit_depth_m.as_deref(),
            Some(&[1500.0, 1500.0, 1500.5][..])
        );
        assert_eq!(log.hook_load_n, None);
        assert_eq!(log.lines, vec![2, 3, 4]);
        let r = log.record(1..3);
        assert_eq!(r.time_s, vec![0.5, 1.0]);
        assert_eq!(r.motor_torque_nm, vec![20.0, 30.0]);
    }

    #[test]
    fn names_the_line_and_column_of_a_bad_cell() {
        let text =
            "time_s,top_drive_speed_rpm,torque_nm,bit_depth_m\n0,0,10,1500\n0.5,60,NaN,1500\n";
        let e = parse(Path::new("log.csv"), text.into(), &LogFormat::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(
                "log.csv, line 3, column 8: column torque_nm: `NaN` is not a finite number"
            ),
            "{e}"
        );
    }
}
