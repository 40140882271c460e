//! A sweep table (`sweep.csv`, `sweep-shard-I-of-N.csv`): the header `run`, a column
//! per varied key, then [`COLUMNS`]; one [`Row`] per finished run.

use crate::row::{COLUMNS, Row};
use std::path::Path;
use stickslip_case::{CaseError, Location};

/// A sweep table read from its text, or being written.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// The varied keys.
    pub keys: Vec<String>,
    /// The rows that pass the checks of a finished run, in file order.
    pub rows: Vec<Row>,
    /// The rows that do not: not runs that are done.
    pub defects: Vec<Defect>,
}

/// A row of a sweep table that is not a finished run (corrupt, cut, or of another
/// format).
#[derive(Debug, Clone, PartialEq)]
pub struct Defect {
    /// Line in the file, 1-based.
    pub line: usize,
    /// The run number, when it could be read.
    pub run: Option<usize>,
    /// What is wrong.
    pub why: String,
}

/// The length of `text` up to its last line break: what is left when a last line cut
/// off while it was written is dropped.
pub fn complete_len(text: &str) -> usize {
    text.rfind('\n').map_or(0, |i| i + 1)
}

impl Table {
    /// The header's column names: `run`, the varied keys, then [`COLUMNS`].
    pub fn columns(keys: &[String]) -> Vec<String> {
        std::iter::once("run")
            .chain(keys.iter().map(String::as_str))
            .chain(COLUMNS)
            .map(str::to_string)
            .collect()
    }

    /// The header line, without its line break.
    pub fn header(keys: &[String]) -> String {
        Self::columns(keys).join(",")
    }

    /// Parse a sweep table; `path` names it in messages. A last line without its
    /// line break (a run cut off while it was written) is left out. A header that is
    /// not a sweep table's is an error; a bad row is a [`Defect`].
    pub fn parse(path: &Path, text: &str) -> Result<Self, CaseError> {
        let mut lines = text[..complete_len(text)].lines().enumerate();
        let Some((_, header)) = lines.next() else {
            return Ok(Self::default());
        };
        let names: Vec<&str> = header.split(',').collect();
        let keys = match names.len().checked_sub(COLUMNS.len() + 1) {
            Some(n) if names[0] == "run" && names[1 + n..] == COLUMNS => {
                names[1..=n].iter().map(|s| s.to_string()).collect()
            }
            _ => {
                return Err(CaseError::Record {
                    at: Box::new(Location::file_line(path.to_path_buf(), 1)),
                    message: format!(
                        "not a sweep table: the header must be run, the varied keys, then {}",
                        COLUMNS.join(",")
                    ),
                });
            }
        };
        let mut table = Self {
            keys,
            ..Self::default()
        };
        for (i, line) in lines {
            let parsed = Row::parse(table.keys.len(), line).and_then(|row| {
                if table.rows.iter().any(|r| r.run == row.run) {
                    Err(format!("run {} is in the table twice", row.run))
                } else {
                    Ok(row)
                }
            });
            match parsed {
                Ok(row) => table.rows.push(row),
                Err(why) => table.defects.push(Defect {
                    line: i + 1,
                    run: line.split(',').next().and_then(|r| r.parse().ok()),
                    why,
                }),
            }
        }
        Ok(table)
    }

    /// The row of run `run`, if the table holds it.
    pub fn row(&self, run: usize) -> Option<&Row> {
        self.rows.iter().find(|r| r.run == run)
    }

    /// The text of the table, rows in run order.
    pub fn to_csv(&self) -> String {
        let mut rows: Vec<&Row> = self.rows.iter().collect();
        rows.sort_by_key(|r| r.run);
        let mut s = Self::header(&self.keys);
        s.push('\n');
        for row in rows {
            s.push_str(&row.csv_line());
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::row::{Estimates, Observed, Outcome, Value};
    use stickslip::Regime;

    /// A finished `ok` row's cells after `run` for one varied key of value `v`, as
    /// `sweep` writes them.
    fn ok_row(v: &str) -> String {
        format!(
            "{v},ok,17000.000,5000.000,12000.000,2.500000,4.500000,7.100000,inertia-dominated,\
             true,6.900000,20000.000,4000.000,16000.000,19000.000,3500.000,180.0000,0.0000,\
             0.4000,1.800000,0.0500,"
        )
    }

    #[test]
    fn a_table_reads_back_without_its_cut_off_line() {
        let keys = vec!["a".to_string()];
        let empty = ",".repeat(COLUMNS.len() - 2);
        let text = format!(
            "{}\n0,{}\n1,2,failed{empty},{}\n2,3,ok",
            Table::header(&keys),
            ok_row("1"),
            stickslip_case::csv::quote("boom, it \"failed\"")
        );
        let t = Table::parse(Path::new("s.csv"), &text).unwrap();
        assert_eq!(t.keys, keys);
        assert_eq!(t.rows.len(), 2);
        assert!(t.defects.is_empty(), "{:?}", t.defects);
        assert_eq!(t.rows[0].status(), crate::Status::Ok);
        assert_eq!(t.rows[1].error(), Some("boom, it \"failed\""));
        assert_eq!(t.rows[1].estimates, None);
        assert_eq!(t.rows[1].values, [Value::new("2")]);
        assert_eq!(t.to_csv(), text[..complete_len(&text)]);
        let o = t.rows[0].observed().unwrap();
        assert_eq!(
            (o.stick_slip, o.period_s, o.severity),
            (true, Some(6.9), Some(1.8))
        );
        assert_eq!(t.rows[0].wall_time_s, Some(0.05));
        assert_eq!(
            t.rows[0].estimates.as_ref().unwrap().regime,
            Regime::InertiaDominated
        );
    }

    #[test]
    fn corrupt_rows_are_not_done() {
        let keys = vec!["a".to_string()];
        let good = ok_row("1");
        let cases = [
            (
                good.replacen("17000.000", "1.2.3", 1),
                "break_off_torque_nm = `1.2.3`",
            ),
            (good.replacen(",6.900000,", ",NaN,", 1), "period_s = `NaN`"),
            (good.replacen(",true,", ",yes,", 1), "stick_slip = `yes`"),
            (
                good.replacen("inertia-dominated", "sideways", 1),
                "regime = `sideways`",
            ),
            (good.replacen(",ok,", ",done,", 1), "status `done`"),
            (good.replacen("17000.000,", "", 1), "cells, the header has"),
            (
                good.replacen(",20000.000,", ",,", 1),
                "motor_torque_max_nm is empty",
            ),
            (
                format!("1,failed{}", ",".repeat(COLUMNS.len() - 1)),
                "without its error",
            ),
            (
                format!("1,failed{}true{}x", ",".repeat(8), ",".repeat(12)),
                "a failed run with an observed stick_slip",
            ),
        ];
        for (row, why) in cases {
            let text = format!("{}\n0,{good}\n1,{row}\n", Table::header(&keys));
            let t = Table::parse(Path::new("s.csv"), &text).unwrap();
            assert_eq!(t.rows.len(), 1, "{row}");
            assert_eq!(t.defects.len(), 1, "{row}");
            assert_eq!(t.defects[0].line, 3);
            assert_eq!(t.defects[0].run, Some(1));
            assert!(
                t.defects[0].why.contains(why),
                "{} lacks {why}",
                t.defects[0].why
            );
        }
        let twice = format!("{}\n0,{good}\n0,{good}\n", Table::header(&keys));
        let t = Table::parse(Path::new("s.csv"), &twice).unwrap();
        assert_eq!((t.rows.len(), t.defects.len()), (1, 1));
        assert!(t.defects[0].why.contains("twice"));
        let e = Table::parse(Path::new("s.csv"), "run,a,status\n").unwrap_err();
        assert!(e.to_string().contains("not a sweep table"), "{e}");
    }

    #[test]
    fn a_typed_row_formats_and_parses_back() {
        // Numbers at the precision of their column come back exactly.
        let row = Row {
            run: 17,
            values: vec![Value::new("0.35"), Value::new("soft-speed")],
            estimates: Some(Estimates {
                break_off_torque_nm: 16_543.125,
                predicted_min_torque_nm: -250.5,
                predicted_amplitude_nm: 9_000.0,
                buildup_time_s: Some(2.345_678),
                fundamental_period_s: None,
                predicted_period_s: Some(7.25),
                regime: Regime::StickDominated,
            }),
            outcome: Outcome::Ok(Observed {
                stick_slip: false,
                period_s: None,
                motor_torque_max_nm: 20_000.001,
                motor_torque_min_nm: 0.0,
                motor_torque_amplitude_nm: 19_999.999,
                surface_torque_max_nm: 1.5,
                surface_torque_min_nm: -1.5,
                bit_speed_max_rpm: 181.25,
                bit_speed_min_rpm: -0.0625,
                stuck_fraction: 0.4375,
                severity: Some(0.015625),
            }),
            wall_time_s: Some(0.125),
        };
        let line = row.csv_line();
        assert_eq!(
            line,
            "17,0.35,soft-speed,ok,16543.125,-250.500,9000.000,2.345678,,7.250000,\
             stick-dominated,false,,20000.001,0.000,19999.999,1.500,-1.500,181.2500,-0.0625,\
             0.4375,0.015625,0.1250,"
        );
        assert_eq!(Row::parse(2, &line).unwrap(), row);
        // A failed run keeps its estimates and its error, commas, quotes and all.
        let failed = Row::failed(
            3,
            row.values.clone(),
            row.estimates.clone(),
            Some(1.0),
            "the run blew up at t = 1.2 s, depth 40 m: \"non-finite\"\nstopped",
        );
        let line = failed.csv_line();
        assert!(
            line.ends_with(
                ",1.0000,\"the run blew up at t = 1.2 s, depth 40 m: \"\"non-finite\"\" stopped\""
            ),
            "{line}"
        );
        assert_eq!(Row::parse(2, &line).unwrap(), failed);
        // Full-precision figures are written at the column's precision, and a line
        // read and written again is the same text.
        let mut fine = row.clone();
        if let Outcome::Ok(o) = &mut fine.outcome {
            o.motor_torque_max_nm = 20_000.000_499_9;
            o.stuck_fraction = 1.0 / 3.0;
        }
        let line = fine.csv_line();
        assert!(
            line.contains(",20000.000,") && line.contains(",0.3333,"),
            "{line}"
        );
        let back = Row::parse(2, &line).unwrap();
        assert_eq!(back.csv_line(), line);
        let o = back.observed().unwrap();
        assert!((o.stuck_fraction - 1.0 / 3.0).abs() < 5e-5);
        // The typed cells follow the header.
        let cells = row.cells();
        assert_eq!(cells.len(), 1 + 2 + COLUMNS.len());
        assert_eq!(cells[0], crate::Cell::Run(17));
        assert_eq!(cells[3], crate::Cell::Text(Some("ok")));
        assert_eq!(cells[4], crate::Cell::Number(Some(16_543.125)));
        assert_eq!(cells[11], crate::Cell::Flag(Some(false)));
        assert_eq!(cells[12], crate::Cell::Number(None));
    }
}
