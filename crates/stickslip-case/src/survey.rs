//! Survey CSV files: `well.survey_file`.
//!
//! Three comma-separated columns per line: measured depth \[m\], inclination \[deg\],
//! azimuth \[deg\]. Blank lines and lines starting with `#` are skipped; the first
//! other line may be a header (any text, three columns). A header may give the
//! measured depth's unit, after the name in brackets or as a suffix (`md (ft)`,
//! `MD[ft]`, `md_ft`, `DEPTH_FT`: feet; `md_m`: metres), and the angles' (`inc (deg)`,
//! `azi_deg`); depths in feet are converted to metres as they are read, angles must
//! be in degrees.

use crate::columns::{LengthUnit, split_unit};
use crate::error::{CaseError, Location};
use crate::source::SourceText;
use std::str::FromStr;

/// Column names, for messages.
const COLUMNS: [&str; 3] = ["measured depth (m)", "inclination (deg)", "azimuth (deg)"];

/// A survey read from a CSV file, with the line of each station for messages.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveyCsv {
    /// Stations `[MD m, inclination deg, azimuth deg]`, in file order.
    pub stations: Vec<[f64; 3]>,
    /// 1-based file line of each station.
    pub lines: Vec<usize>,
}

/// The unit a header cell names: in brackets after the name (`md (ft)`, certainly a
/// unit) or as a `_unit` suffix (`md_ft`, a unit only if it is a known one).
fn unit_of(cell: &str) -> Option<(&str, bool)> {
    match split_unit(cell) {
        (_, Some(unit)) => Some((unit, true)),
        (name, None) => name.rsplit_once('_').map(|(_, unit)| (unit, false)),
    }
}

/// The factor to metres of the measured depth a header names (1 without a unit), after
/// checking that the angles, if they name a unit, are in degrees.
fn header_units(source: &SourceText, line_no: usize, fields: &[String]) -> Result<f64, CaseError> {
    let refuse = |message: String| CaseError::Survey {
        at: Box::new(source.line(line_no)),
        message,
    };
    for (c, cell) in fields.iter().enumerate().skip(1) {
        let Some((unit, bracketed)) = unit_of(cell) else {
            continue;
        };
        let unit_lower = unit.to_lowercase();
        let degrees = ["deg", "degree", "degrees", "°", "dega"].contains(&unit_lower.as_str());
        let other_angle = ["rad", "rads", "radian", "radians", "grad", "gon", "mrad"]
            .contains(&unit_lower.as_str());
        if other_angle || (bracketed && !degrees) {
            return Err(refuse(format!(
                "column {} (`{cell}`): the angles must be in degrees, not `{unit}`",
                c + 1
            )));
        }
    }
    match unit_of(&fields[0]) {
        None => Ok(1.0),
        Some((unit, bracketed)) => match LengthUnit::from_str(unit) {
            Ok(u) => Ok(u.to_si()),
            Err(e) if bracketed => Err(refuse(format!("column 1 (`{}`): {e}", fields[0]))),
            // `measured_depth`: a name, not a unit.
            Err(_) => Ok(1.0),
        },
    }
}

/// Parse the text of a survey CSV. `source` names the file in messages.
pub(crate) fn parse(source: &SourceText) -> Result<SurveyCsv, CaseError> {
    let mut out = SurveyCsv {
        stations: Vec::new(),
        lines: Vec::new(),
    };
    let mut header_allowed = true;
    let mut md_factor = 1.0;
    for (i, raw) in source.text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<String> = crate::csv::split(line)
            .into_iter()
            .map(crate::csv::unquote)
            .collect();
        let numbers: Vec<Option<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        let is_header = header_allowed && numbers.iter().all(Option::is_none);
        header_allowed = false;
        if fields.len() != 3 {
            return Err(CaseError::Survey {
                at: Box::new(source.line(line_no)),
                message: format!(
                    "expected 3 columns ({}), found {}",
                    COLUMNS.join(", "),
                    fields.len()
                ),
            });
        }
        if is_header {
            md_factor = header_units(source, line_no, &fields)?;
            continue;
        }
        let mut row = [0.0; 3];
        for (c, (field, number)) in fields.iter().zip(&numbers).enumerate() {
            row[c] = number.ok_or_else(|| CaseError::Survey {
                at: Box::new(column_location(source, line_no, raw, c)),
                message: format!(
                    "column {} ({}): `{field}` is not a number",
                    c + 1,
                    COLUMNS[c]
                ),
            })?;
        }
        row[0] *= md_factor;
        out.stations.push(row);
        out.lines.push(line_no);
    }
    if out.stations.is_empty() {
        return Err(CaseError::Survey {
            at: Box::new(Location::file(&source.path)),
            message: format!(
                "no survey stations; expected lines of {}",
                COLUMNS.join(", ")
            ),
        });
    }
    Ok(out)
}

/// The location of the start of column `c` (0-based) on line `line_no`.
pub(crate) fn column_location(
    source: &SourceText,
    line_no: usize,
    raw: &str,
    c: usize,
) -> Location {
    let column = crate::csv::fields(raw).get(c).map_or(1, |f| {
        let lead = f.raw.len() - f.raw.trim_start().len();
        raw[..f.offset + lead].chars().count() + 1
    });
    source.line(line_no).with_column(Some(column))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn read(text: &str) -> Result<SurveyCsv, String> {
        parse(&SourceText::new(Path::new("s.csv"), text.into())).map_err(|e| e.to_string())
    }

    #[test]
    fn reads_header_comments_and_rows() {
        let s = read("# a well\nmd_m, inc_deg, azi_deg\n0,0,0\n\n100, 3.5, 90\n").unwrap();
        assert_eq!(s.stations, vec![[0.0, 0.0, 0.0], [100.0, 3.5, 90.0]]);
        assert_eq!(s.lines, vec![3, 5]);
    }

    #[test]
    fn names_file_line_and_column() {
        let e = read("md,inc,azi\n0,0,0\n100,3\n").unwrap_err();
        assert!(e.starts_with("s.csv, line 3: expected 3 columns"), "{e}");
        let e = read("0,0,0\n100, x ,0\n").unwrap_err();
        assert!(
            e.starts_with("s.csv, line 2, column 6: column 2 (inclination (deg)): `x`"),
            "{e}"
        );
        assert!(
            read("# nothing\n")
                .unwrap_err()
                .contains("no survey stations")
        );
    }

    #[test]
    fn a_header_in_feet_converts_the_depths() {
        for header in [
            "md_ft,inc_deg,azi_deg",
            "MD (ft),Inc (deg),Azi (deg)",
            "DEPTH_FT,INC,AZI",
            "md[feet],inc,azi",
        ] {
            let s = read(&format!("{header}\n0,0,0\n1000,30,90\n")).unwrap();
            assert_eq!(
                s.stations,
                vec![[0.0, 0.0, 0.0], [304.8, 30.0, 90.0]],
                "{header}"
            );
        }
        for header in [
            "md_m,inc,azi",
            "measured_depth,inclination,azimuth",
            "MD (m),Inc,Azi_GN",
        ] {
            let s = read(&format!("{header}\n0,0,0\n1000,30,90\n")).unwrap();
            assert_eq!(s.stations[1], [1000.0, 30.0, 90.0], "{header}");
        }
        let e = read("md (km),inc,azi\n0,0,0\n").unwrap_err();
        assert!(
            e.starts_with(
                "s.csv, line 1: column 1 (`md (km)`): `km` is not a length unit; use m or ft"
            ),
            "{e}"
        );
        let e = read("md_ft,inc_rad,azi_deg\n0,0,0\n").unwrap_err();
        assert!(
            e.contains("column 2 (`inc_rad`): the angles must be in degrees, not `rad`"),
            "{e}"
        );
    }
}
