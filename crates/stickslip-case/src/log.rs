//! Rig logs: hours of surface channels holding many connections, read for
//! `stickslip scan`. A [`RigLog`] is the log converted to SI at the edge: time,
//! top-drive speed and torque always, and the channels that tell a start-up off
//! bottom from one on bottom or with axial motion when the log has them (bit depth,
//! hole depth, block position, hook load).
//!
//! [`read`] reads a CSV with a header line naming its columns (and, optionally, a
//! units row below it) or a LAS 2.0 file indexed by time (told by its content,
//! whatever the extension: [`crate::las`]). The columns are those of [`LogFormat`],
//! by default the SI names or the common rig mnemonics (`TIME`, `RPMA`/`SRPM`,
//! `TQA`/`STOR`, `DBTM`, `DMEA`, `BPOS`, `HKLA`: [`crate::columns::Channel`]) in the
//! units the file names (`TQA (kN.m)`, `HKLA [klbf]`, a units row, the LAS curve
//! unit) or else the SI name's. A time column of date-times becomes seconds since the
//! first row. A LAS row with the NULL value in a channel read is left out (a gap in
//! time; [`RigLog::null_lines`] lists them). Blank lines and lines starting with `#`
//! are skipped, and every problem is an error naming the file, the line, the column
//! and the value.

use crate::columns::{self, Channel, Nulls, Wanted};
use crate::error::{CaseError, Location};
use crate::source::SourceText;
use std::ops::Range;
use std::path::{Path, PathBuf};
use stickslip::Trend;

pub use crate::columns::{ExplicitUnits, ForceUnit, LengthUnit, SpeedUnit, TorqueUnit};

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
    /// The first row's date-time as written, when the time column holds date-times
    /// (`time_s` counts from it); `None` for a time in seconds.
    pub time_origin: Option<String>,
    /// 1-based file lines of the LAS rows left out for a NULL value.
    pub null_lines: Vec<usize>,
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
    /// Time column (seconds or date-times). Each column name that is the channel's
    /// SI name (the default) also finds the channel's mnemonics; another name finds
    /// only that column.
    pub time_column: String,
    /// Top-drive speed column.
    pub speed_column: String,
    /// Unit of the speed column where the file names none (header, units row, LAS).
    pub speed_unit: SpeedUnit,
    /// Top-drive torque column.
    pub torque_column: String,
    /// Unit of the torque column where the file names none.
    pub torque_unit: TorqueUnit,
    /// Bit depth column, read if present.
    pub bit_depth_column: String,
    /// Hole depth column, read if present.
    pub hole_depth_column: String,
    /// Block position column, read if present.
    pub block_position_column: String,
    /// Hook load column, read if present.
    pub hook_load_column: String,
    /// Unit of the depth and block position columns where the file names none.
    pub length_unit: LengthUnit,
    /// Unit of the hook load column where the file names none.
    pub force_unit: ForceUnit,
    /// Units given by the user, which win over those the file names.
    pub explicit_units: ExplicitUnits,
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
            length_unit: LengthUnit::Metre,
            force_unit: ForceUnit::Newton,
            explicit_units: ExplicitUnits::default(),
        }
    }
}

/// Memory a log needs while read: its text, and about 64 bytes a row of values
/// (seven channels and the line number) for rows of at least 24 bytes of text;
/// `(bytes, rows)`.
fn reading_memory_bytes(file_bytes: f64) -> (f64, f64) {
    let rows = file_bytes / 24.0;
    (file_bytes + 64.0 * rows, rows)
}

/// Refuse a log at `path` that would need more memory to read than `limits` allow
/// (its text and about 64 bytes a row of values), before it is read; `hint` says how
/// to go on (the command line's options or the Python arguments).
pub fn check_size(
    path: &Path,
    limits: &stickslip::resources::Limits,
    hint: &str,
) -> Result<(), CaseError> {
    let file_bytes = std::fs::metadata(path)
        .map_err(|source| CaseError::Read {
            path: path.to_path_buf(),
            what: "the log file",
            source,
        })?
        .len() as f64;
    let (need, rows) = reading_memory_bytes(file_bytes);
    if need <= limits.max_memory_bytes {
        return Ok(());
    }
    let bytes = stickslip::resources::bytes_text;
    Err(CaseError::Model {
        at: Box::new(Location::file(path)),
        source: stickslip::ModelError::TooLarge {
            what: "reading this log".into(),
            needs: format!(
                "about {} of memory ({} of text, up to {rows:.1e} rows of 7 channels)",
                bytes(need),
                bytes(file_bytes)
            ),
            limit: format!(
                "{} ({})",
                bytes(limits.max_memory_bytes),
                limits.memory_source
            ),
            hint: hint.into(),
        },
    })
}

/// Read the log CSV at `path`.
pub fn read(path: &Path, format: &LogFormat) -> Result<RigLog, CaseError> {
    parse(path, crate::read_text(path, "the log file")?, format)
}

/// Parse the text of a log (CSV or LAS); `path` names it in messages.
pub fn parse(path: &Path, text: String, format: &LogFormat) -> Result<RigLog, CaseError> {
    let source = SourceText::new(path, text);
    let table = columns::table(&source, "time_s,top_drive_speed_rpm,torque_nm,bit_depth_m")?;
    let given = &format.explicit_units;
    let length = |channel, name| {
        Wanted::new(channel, name, "its column option")
            .units(given.length.map(Into::into), format.length_unit.into())
    };
    let time = Wanted::new(Channel::Time, &format.time_column, "--time-column").required();
    let wanted = [
        Wanted::new(Channel::Speed, &format.speed_column, "--speed-column")
            .units(given.speed.map(Into::into), format.speed_unit.into())
            .unit_option("--speed-unit")
            .required(),
        Wanted::new(Channel::Torque, &format.torque_column, "--torque-column")
            .units(given.torque.map(Into::into), format.torque_unit.into())
            .unit_option("--torque-unit")
            .required(),
        length(Channel::BitDepth, &format.bit_depth_column),
        length(Channel::HoleDepth, &format.hole_depth_column),
        length(Channel::BlockPosition, &format.block_position_column),
        Wanted::new(
            Channel::HookLoad,
            &format.hook_load_column,
            "its column option",
        )
        .units(given.force.map(Into::into), format.force_unit.into()),
    ];
    let cols = columns::read(&table, &time, &wanted, Nulls::Skip, None)?;
    if cols.time_s.is_empty() {
        return Err(CaseError::Record {
            at: Box::new(Location::file(path)),
            message: if cols.null_lines.is_empty() {
                "the log has a header but no rows".into()
            } else {
                format!(
                    "the log has no rows without a NULL value ({} left out)",
                    cols.null_lines.len()
                )
            },
        });
    }
    columns::check_step(path, &cols.time_s, &cols.time_name, "a scan")?;
    let [speed, torque, bit, hole, block, hook] =
        <[Option<Vec<f64>>; 6]>::try_from(cols.values).expect("one column per channel wanted");
    Ok(RigLog {
        path: path.to_path_buf(),
        time_s: cols.time_s,
        top_drive_speed_rad_s: speed.unwrap_or_default(),
        torque_nm: torque.unwrap_or_default(),
        bit_depth_m: bit,
        hole_depth_m: hole,
        block_position_m: block,
        hook_load_n: hook,
        lines: cols.lines,
        time_origin: cols.origin,
        null_lines: cols.null_lines,
    })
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
    fn a_log_in_milliseconds_read_as_seconds_is_refused_for_what_it_likely_is() {
        let rows: String = (0..20)
            .map(|k| format!("{},60,10,1500\n", 100 * k))
            .collect();
        let text = format!("time_s,top_drive_speed_rpm,torque_nm,bit_depth_m\n{rows}");
        let e = parse(Path::new("log.csv"), text.clone(), &LogFormat::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("column time_s: the rows are 100 s apart")
                && e.contains("a scan needs at least a row a second"),
            "{e}"
        );
        let named = text.replacen("time_s", "time_ms", 1);
        let log = parse(Path::new("log.csv"), named, &LogFormat::default()).unwrap();
        assert_eq!(log.time_s[1], 0.1);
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
