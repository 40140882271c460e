//! LAS 2.0 files (Canadian Well Logging Society, *LAS Version 2.0: A Digital
//! Standard for Logging Data*, 1992, updated 2017) read as a `Table` of curves,
//! for the record and log readers.
//!
//! Sections start with `~` and are told by their first letter: `~Version` (`VERS`
//! 1.2 or 2.0, `WRAP NO`), `~Well` (`NULL`, the value of a missing sample), `~Curve`
//! (one line `MNEM.UNIT  API : DESCRIPTION` per curve, the first the index),
//! `~Parameter` and `~Other` (skipped), `~ASCII` (the data, one line per index step,
//! values separated by blanks). Lines starting with `#` are comments. A file is
//! taken as LAS by its content: the first line that is not blank or a comment starts
//! the `~V` section, whatever the file's extension. A log indexed by depth is
//! refused: scan and fit need one indexed by time (seconds or date-times).

use crate::columns::{Layout, LengthUnit, Table, TimeUnit, UnitText};
use crate::error::CaseError;
use crate::source::SourceText;

/// Whether `text` is a LAS file: its first line that is not blank or a `#` comment
/// starts with `~V`.
pub(crate) fn is_las(text: &str) -> bool {
    text.trim_start_matches('\u{feff}')
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .is_some_and(|l| {
            l.as_bytes()
                .get(..2)
                .is_some_and(|b| b.eq_ignore_ascii_case(b"~v"))
        })
}

/// One header line of a section: `MNEM.UNIT  VALUE : DESCRIPTION`.
struct Item<'a> {
    mnemonic: &'a str,
    unit: &'a str,
    value: &'a str,
    /// Byte offset of the unit in the line.
    unit_offset: usize,
}

/// Split a header line at its first `.` (the mnemonic before it, the unit right after
/// it up to a blank) and its last `:` (the value before it).
fn item(line: &str) -> Option<Item<'_>> {
    let dot = line.find('.')?;
    let mnemonic = line[..dot].trim();
    let rest = &line[dot + 1..];
    let unit_end = rest.find(char::is_whitespace).unwrap_or(rest.len());
    let unit = &rest[..unit_end];
    let after = &rest[unit_end..];
    let value = match after.rfind(':') {
        Some(c) => &after[..c],
        None => after,
    };
    Some(Item {
        mnemonic,
        unit,
        value: value.trim(),
        unit_offset: dot + 1,
    })
}

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    Version,
    Well,
    Curve,
    Skipped,
    Ascii,
}

/// Read a LAS 2.0 file into a table of its curves.
pub(crate) fn table(source: &SourceText) -> Result<Table<'_>, CaseError> {
    let fail = |line: usize, message: String| CaseError::Record {
        at: Box::new(source.line(line)),
        message,
    };
    let mut section = Section::None;
    let mut first_line = 0;
    let mut version: Option<(String, usize)> = None;
    let mut null: Option<(f64, usize)> = None;
    let mut curve_line = 0;
    let mut names = Vec::new();
    let mut units = Vec::new();
    let mut curve_lines = Vec::new();
    let mut rows = Vec::new();
    for (i, raw) in source.text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim_start_matches('\u{feff}').trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if first_line == 0 {
            first_line = line_no;
        }
        if let Some(name) = line.strip_prefix('~') {
            section = match name.chars().next().map(|c| c.to_ascii_uppercase()) {
                Some('V') => Section::Version,
                Some('W') => Section::Well,
                Some('C') => Section::Curve,
                Some('P') | Some('O') => Section::Skipped,
                Some('A') => Section::Ascii,
                _ => {
                    return Err(fail(
                        line_no,
                        format!(
                            "`{line}` is not a LAS 2.0 section (~Version, ~Well, ~Curve, \
                             ~Parameter, ~Other, ~ASCII); LAS 3.0 files are not read"
                        ),
                    ));
                }
            };
            if section == Section::Curve {
                curve_line = line_no;
            }
            if section == Section::Ascii && names.is_empty() {
                return Err(fail(
                    line_no,
                    "the ~ASCII section comes before any curve; a LAS file names its curves \
                     in a ~Curve section first"
                        .into(),
                ));
            }
            continue;
        }
        match section {
            Section::None => {
                return Err(fail(line_no, "expected the ~Version section first".into()));
            }
            Section::Version | Section::Well | Section::Curve => {
                let Some(it) = item(line) else {
                    return Err(fail(
                        line_no,
                        format!(
                            "`{line}` is not a header line `MNEM.UNIT VALUE : DESCRIPTION` (no \
                             `.` after the mnemonic)"
                        ),
                    ));
                };
                let key = it.mnemonic.to_ascii_uppercase();
                match section {
                    Section::Version if key == "VERS" => {
                        version = Some((it.value.to_string(), line_no));
                    }
                    Section::Version if key == "WRAP" && !it.value.eq_ignore_ascii_case("NO") => {
                        return Err(fail(
                            line_no,
                            format!(
                                "WRAP {}: wrapped data (one step over several lines) is not \
                                 read; write the file with WRAP NO, one line per step (lasio, \
                                 for one, rewrites it)",
                                it.value
                            ),
                        ));
                    }
                    Section::Well if key == "NULL" => {
                        let v = it.value.parse::<f64>().map_err(|_| {
                            fail(line_no, format!("NULL `{}` is not a number", it.value))
                        })?;
                        null = Some((v, line_no));
                    }
                    Section::Curve => {
                        names.push(it.mnemonic.to_string());
                        let raw_start = line.as_ptr() as usize - raw.as_ptr() as usize;
                        units.push((!it.unit.is_empty()).then(|| UnitText {
                            text: it.unit.to_string(),
                            at: source.line(line_no).with_column(Some(
                                raw[..raw_start + it.unit_offset].chars().count() + 1,
                            )),
                        }));
                        curve_lines.push(line_no);
                    }
                    _ => {}
                }
            }
            Section::Skipped => {}
            Section::Ascii => rows.push((line_no, raw)),
        }
    }
    match &version {
        Some((v, _)) if v == "2.0" || v == "1.2" || v == "2" => {}
        Some((v, l)) => {
            return Err(fail(
                *l,
                format!("VERS {v}: only LAS 2.0 (and 1.2) files are read"),
            ));
        }
        None => {
            return Err(fail(
                first_line.max(1),
                "the ~Version section has no VERS line; a LAS 2.0 file says `VERS. 2.0`".into(),
            ));
        }
    }
    if names.is_empty() {
        return Err(fail(
            first_line.max(1),
            "no curves: a LAS file lists them in a ~Curve section".into(),
        ));
    }
    // The index is the first curve: a depth there means a depth-indexed log.
    let index_unit = units[0].as_ref().map(|u: &UnitText| u.text.clone());
    let depth_named = ["DEPT", "DEPTH", "MD", "TVD", "BDEP", "DMEA", "DBTM"]
        .contains(&names[0].to_ascii_uppercase().as_str());
    let depth_unit = index_unit
        .as_deref()
        .is_some_and(|u| u.parse::<LengthUnit>().is_ok());
    if depth_named || depth_unit {
        return Err(fail(
            curve_lines[0],
            format!(
                "this LAS file is indexed by depth (its first curve, the index, is {}{}); a \
                 start-up record or a log for scan must be indexed by time: a first curve of \
                 seconds (TIME.S, ETIM.S) or date-times",
                names[0],
                index_unit.map_or(String::new(), |u| format!(" in {u}"))
            ),
        ));
    }
    let time_index = units[0]
        .as_ref()
        .is_some_and(|u| u.text.parse::<TimeUnit>().is_ok());
    Ok(Table {
        source,
        layout: Layout::Las {
            null: null.map(|n| n.0),
            null_line: null.map_or(0, |n| n.1),
        },
        header_line: curve_line,
        names_are: "the ~Curve section has",
        row_units: vec![None; names.len()],
        names,
        units,
        rows,
        time_index,
    })
}

#[cfg(test)]
mod tests {
    use crate::log::{LogFormat, parse};
    use std::path::Path;

    const HEAD: &str = "~VERSION\n VERS. 2.0 : CWLS\n WRAP. NO : one line per step\n\
                        ~WELL\n NULL. -999.25 : NULL\n";

    fn read(text: &str) -> Result<crate::log::RigLog, String> {
        parse(Path::new("x.dat"), text.into(), &LogFormat::default()).map_err(|e| e.to_string())
    }

    #[test]
    fn told_by_content_and_a_date_time_index_counts_from_the_first_row() {
        assert!(super::is_las("# exported\n\n~Version information\n"));
        assert!(super::is_las("\u{feff}~v\n"));
        assert!(!super::is_las("time_s,x\n~V\n"));
        let text = format!(
            "{HEAD}~CURVE\n TIME.        : date-time\n SRPM.RAD/S : speed\n STOR.KFT.LBF : torque\n\
             ~A\n2024-03-01T23:59:59.5 1 2\n2024-03-02T00:00:00.0 1 -999.25\n\
             2024-03-02T00:00:00.5 1 3\n"
        );
        let log = read(&text).unwrap();
        assert_eq!(log.time_s, vec![0.0, 1.0]);
        assert_eq!(log.null_lines, vec![12]);
        assert_eq!(log.time_origin.as_deref(), Some("2024-03-01T23:59:59.5"));
        assert_eq!(log.top_drive_speed_rad_s, vec![1.0, 1.0]);
        assert!((log.torque_nm[1] - 3000.0 * stickslip::units::FOOT_POUND_NM).abs() < 1e-9);
    }

    #[test]
    fn an_index_in_seconds_stands_for_the_time_whatever_its_name() {
        let text = format!(
            "{HEAD}~C\n INDEX.MS : ms\n RPMA.RPM : speed\n TQA.N.M : torque\n\
             ~P\n BS.IN 8.5 : bit size\n~O\nfree text. with: anything\n~A\n0 60 1\n250 60 2\n"
        );
        let log = read(&text).unwrap();
        assert_eq!(log.time_s, vec![0.0, 0.25]);
        assert_eq!(log.lines, vec![15, 16]);
    }

    #[test]
    fn what_is_not_read_is_refused_with_its_line() {
        let curves = "~C\n ETIM.S : t\n RPMA.RPM : n\n TQA.KNM : q\n~A\n0 1 2\n";
        let wrapped = HEAD.replace("WRAP. NO", "WRAP. YES") + curves;
        let e = read(&wrapped).unwrap_err();
        assert!(
            e.starts_with("x.dat, line 3: WRAP YES: wrapped data (one step over several lines)"),
            "{e}"
        );
        let three = HEAD.replace("VERS. 2.0", "VERS. 3.0") + curves;
        let e = read(&three).unwrap_err();
        assert!(
            e.starts_with("x.dat, line 2: VERS 3.0: only LAS 2.0 (and 1.2) files are read"),
            "{e}"
        );
        let e = read(&format!("{HEAD}{curves}0 1\n")).unwrap_err();
        assert!(
            e.starts_with("x.dat, line 12: 2 cells, but the ~Curve section names 3 columns"),
            "{e}"
        );
        let e = read(&format!("{HEAD}{curves}x 1 2\n")).unwrap_err();
        assert!(
            e.starts_with("x.dat, line 12, column 1: column ETIM: `x` is not a time"),
            "{e}"
        );
        let e = read(&format!("{HEAD}~C\n ETIM.S : t\n RPMA : n\n")).unwrap_err();
        assert!(
            e.starts_with("x.dat, line 8: `RPMA : n` is not a header line"),
            "{e}"
        );
        let e = read(&format!("{HEAD}~C\n DEPT.FT : d\n ETIM.S : t\n")).unwrap_err();
        assert!(
            e.contains("line 7: this LAS file is indexed by depth (its first curve, the index, is DEPT in FT)"),
            "{e}"
        );
    }
}
