//! Recorded start-ups: the rig's file of time, top-drive speed and torque (and, where
//! logged, bit speed), read into a [`Trend`] for fitting (`stickslip fit`).
//!
//! The file is a CSV with a header line naming its columns (and, optionally, a units
//! row below it), or a LAS 2.0 file indexed by time (told by its content, [`crate::las`]);
//! blank lines and lines starting with `#` are skipped. The columns are found by the
//! shared machinery of [`crate::columns`]: by default `time_s`, `top_drive_speed_rpm`,
//! `torque_nm` (the top-drive torque as the rig logs it: the drive's current, which
//! holds the top drive's inertia) and, if present, `bit_speed_rpm`, or the common rig
//! mnemonics (`TIME`, `RPMA`/`SRPM`, `TQA`/`STOR`), in the units the file names
//! (`TQA (kN.m)`) or else the SI name's. Other names and units are mapped with a
//! [`RecordFormat`]; the values are converted to SI here, at the edge, and a time
//! column of date-times becomes seconds since the first row. A time window cuts the
//! record. Every problem is an error that names the file, the line, the column and the
//! value: a missing column, a unit that is not one, a cell that is not a number, a
//! NULL value, a time that does not increase, a gap in the sampling.

use crate::columns::{self, Channel, Nulls, Wanted};
use crate::error::{CaseError, Location};
use crate::source::SourceText;
use std::path::{Path, PathBuf};
use stickslip::Trend;

pub use crate::columns::{ExplicitUnits, SpeedUnit, TorqueUnit};
pub use stickslip::units::FOOT_POUND_NM;

/// Which columns hold what, in which units, and which part of the record to use.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordFormat {
    /// Time column (seconds or date-times); the default `time_s` also finds a
    /// column named by a mnemonic (`TIME`, `ETIM`, ...: [`Channel::mnemonics`]).
    pub time_column: String,
    /// Top-drive speed column; the default `top_drive_speed_rpm` also finds `RPMA`,
    /// `SRPM`.
    pub speed_column: String,
    /// Unit of the speed columns where the file names none (header, units row).
    pub speed_unit: SpeedUnit,
    /// Top-drive torque column; the default `torque_nm` also finds `TQA`, `STOR`.
    pub torque_column: String,
    /// Unit of the torque column where the file names none.
    pub torque_unit: TorqueUnit,
    /// Units given by the user, which win over those the file names.
    pub explicit_units: ExplicitUnits,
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
            explicit_units: ExplicitUnits::default(),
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
    parse(path, crate::read_text(path, "the record file")?, format)
}

/// Parse the text of a record (CSV or LAS); `path` names it in messages.
pub fn parse(path: &Path, text: String, format: &RecordFormat) -> Result<Record, CaseError> {
    let source = SourceText::new(path, text);
    let table = columns::table(&source, "time_s,top_drive_speed_rpm,torque_nm")?;
    let given = &format.explicit_units;
    let time = Wanted::new(Channel::Time, &format.time_column, "--time-column").required();
    let speed = |channel, name, option| {
        Wanted::new(channel, name, option)
            .units(given.speed.map(Into::into), format.speed_unit.into())
            .unit_option("--speed-unit")
    };
    let bit = speed(
        Channel::BitSpeed,
        &format.bit_speed_column,
        "--bit-speed-column",
    );
    let wanted = [
        speed(Channel::Speed, &format.speed_column, "--speed-column").required(),
        Wanted::new(Channel::Torque, &format.torque_column, "--torque-column")
            .units(given.torque.map(Into::into), format.torque_unit.into())
            .unit_option("--torque-unit")
            .required(),
        if format.bit_speed_required {
            bit.required()
        } else {
            bit
        },
    ];
    let cols = columns::read(&table, &time, &wanted, Nulls::Refuse, format.window_s)?;
    let [speed, torque, bit] =
        <[Option<Vec<f64>>; 3]>::try_from(cols.values).expect("one column per channel wanted");
    let has_bit_speed = bit.is_some();
    let trend = Trend {
        time_s: cols.time_s,
        top_drive_speed_rad_s: speed.unwrap_or_default(),
        motor_torque_nm: torque.unwrap_or_default(),
        surface_torque_nm: Vec::new(),
        bit_speed_rad_s: bit.unwrap_or_default(),
    };
    let rows = trend.len();
    if rows < MIN_ROWS {
        let what = match (format.window_s, cols.span_s) {
            (Some((from, to)), Some((first, last))) => format!(
                " in the window {from} to {to} s (the record's rows run from {first} to {last} s)"
            ),
            _ => String::new(),
        };
        return Err(CaseError::Record {
            at: Box::new(Location::file(path)),
            message: format!(
                "{rows} {}{what}; a record needs at least {MIN_ROWS}",
                if rows == 1 { "row" } else { "rows" }
            ),
        });
    }
    let median = columns::check_step(path, &trend.time_s, &cols.time_name, "a fit")?;
    check_gaps(
        &source,
        &trend.time_s,
        &cols.lines,
        format.max_gap_factor,
        &cols.time_name,
        median,
    )?;
    Ok(Record {
        path: path.to_path_buf(),
        has_bit_speed,
        trend,
        lines: cols.lines,
    })
}

/// A step longer than `factor` times the `median` step is a gap in the record.
fn check_gaps(
    source: &SourceText,
    t: &[f64],
    lines: &[usize],
    factor: f64,
    column: &str,
    median: f64,
) -> Result<(), CaseError> {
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
    use stickslip::RPM;

    fn read_text(text: &str, format: &RecordFormat) -> Result<Record, String> {
        parse(Path::new("rec.csv"), text.into(), format).map_err(|e| e.to_string())
    }

    fn rows(n: usize, step: f64) -> String {
        (0..n)
            .map(|i| format!("{:.3},{},{}\n", i as f64 * step, 60.0, 1000.0 + i as f64))
            .collect()
    }

    #[test]
    fn a_time_in_milliseconds_is_read_by_its_name_and_refused_as_seconds() {
        let ms: String = rows(30, 10.0);
        let named = read_text(
            &format!("time_ms,top_drive_speed_rpm,torque_nm\n{ms}"),
            &RecordFormat::default(),
        )
        .unwrap();
        assert!((named.trend.time_s[1] - 0.01).abs() < 1e-15);
        let as_seconds = read_text(
            &format!("time_s,top_drive_speed_rpm,torque_nm\n{ms}"),
            &RecordFormat::default(),
        )
        .unwrap_err();
        assert!(
            as_seconds.contains("column time_s: the rows are 10 s apart")
                && as_seconds.contains("`time_ms` or `time (ms)`"),
            "{as_seconds}"
        );
        // 1 Hz, the coarsest a rig logs a start-up at, is read, also in minutes to six
        // decimals, whose steps are 1.00002 s and 0.99996 s.
        for (name, unit) in [("time_s", 1.0), ("time_min", 60.0)] {
            let text: String = (0..30)
                .map(|i| format!("{:.6},60,1000\n", i as f64 / unit))
                .collect();
            let hz = read_text(
                &format!("{name},top_drive_speed_rpm,torque_nm\n{text}"),
                &RecordFormat::default(),
            );
            assert!(hz.is_ok(), "{name}: {hz:?}");
        }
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
        assert_eq!(
            e,
            "rec.csv, line 1: no column for the top-drive speed: the header has time_s, rpm, \
             torque_nm; recognised: top_drive_speed_rpm, RPMA, SRPM, or the stem, bare or \
             with another unit, `top_drive_speed_rad_s` (any case; a unit may follow in \
             brackets, `RPMA (unit)`, or stand in a units row below the header); name the \
             column with --speed-column NAME\n  1 | time_s,rpm,torque_nm"
        );
        // A column named by the user is looked for under that name only.
        let format = RecordFormat {
            speed_column: "RPMA".into(),
            ..RecordFormat::default()
        };
        let e = read_text(
            &format!("time_s,SRPM,torque_nm\n{}", rows(30, 0.01)),
            &format,
        )
        .unwrap_err();
        assert!(
            e.starts_with(
                "rec.csv, line 1: no column `RPMA` (the header has time_s, SRPM, torque_nm); \
                 name another with --speed-column NAME"
            ),
            "{e}"
        );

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
