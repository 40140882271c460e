//! One run of a sweep as a typed row of `sweep.csv`: the run index, the values of the
//! varied keys, the paper's estimates, the observed metrics (or why the run failed)
//! and the run's wall time. [`Row::csv_line`] and [`Row::parse`] are the table's
//! line format; every number is written at a fixed precision per column, so that a
//! line read back and written again is the same text.

use stickslip::{Analysis, Metrics, RPM, Regime};
use stickslip_case::csv;

/// The result columns after `run` and the varied keys, in order.
pub const COLUMNS: [&str; 21] = [
    "status",
    "break_off_torque_nm",
    "predicted_min_torque_nm",
    "predicted_amplitude_nm",
    "buildup_time_s",
    "fundamental_period_s",
    "predicted_period_s",
    "regime",
    "stick_slip",
    "period_s",
    "motor_torque_max_nm",
    "motor_torque_min_nm",
    "motor_torque_amplitude_nm",
    "surface_torque_max_nm",
    "surface_torque_min_nm",
    "bit_speed_max_rpm",
    "bit_speed_min_rpm",
    "stuck_fraction",
    "severity",
    "wall_time_s",
    "error",
];

/// The values of the `regime` column.
const REGIMES: [Regime; 3] = [
    Regime::InertiaDominated,
    Regime::StickDominated,
    Regime::NoStickSlip,
];

/// The value of a varied key in one run, as given (TOML text: `0.5`, `pi`), and as a
/// number when it is one.
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    /// The text, as in `--vary` and in the table.
    pub text: String,
    /// The text read as a finite number; `None` for a word.
    pub number: Option<f64>,
}

impl Value {
    /// The value of `text`.
    pub fn new(text: &str) -> Self {
        Self {
            text: text.to_string(),
            number: text.parse::<f64>().ok().filter(|v| v.is_finite()),
        }
    }
}

/// Whether a run finished (`ok`) or not (`failed`, with its error).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The run was simulated and its metrics observed.
    Ok,
    /// The case did not load, the simulation failed (e.g. blew up) or its trend held
    /// no metrics.
    Failed,
}

impl Status {
    /// `ok` or `failed`, as in the table.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
        }
    }
}

/// The paper's estimates for the run's case (`stickslip analyze`: eqs. 27, 30, 39,
/// 33-34, Fig. 8, 35, 36-37).
#[derive(Debug, Clone, PartialEq)]
pub struct Estimates {
    /// Break-off torque τ̄(0) [N m] (eq. 27).
    pub break_off_torque_nm: f64,
    /// Predicted torque minimum [N m] (eq. 30).
    pub predicted_min_torque_nm: f64,
    /// Predicted torque amplitude [N m] (eq. 39).
    pub predicted_amplitude_nm: f64,
    /// Build-up time \[s\] (eqs. 33-34).
    pub buildup_time_s: Option<f64>,
    /// Fundamental period \[s\] (first resonance, clamped-free).
    pub fundamental_period_s: Option<f64>,
    /// Predicted period \[s\] (eq. 35).
    pub predicted_period_s: Option<f64>,
    /// Regime (eqs. 36-37).
    pub regime: Regime,
}

impl Estimates {
    /// The estimates of `analysis`.
    pub fn of(analysis: &Analysis) -> Self {
        Self {
            break_off_torque_nm: analysis.break_off_torque_nm,
            predicted_min_torque_nm: analysis.min_torque_nm,
            predicted_amplitude_nm: analysis.torque_amplitude_nm,
            buildup_time_s: analysis.buildup_time_s,
            fundamental_period_s: analysis.fundamental_period_s,
            predicted_period_s: analysis.predicted_period_s,
            regime: analysis.regime,
        }
    }
}

/// The metrics observed in the second half of the run's trend (`stickslip::metrics`,
/// as `simulate` reports them), speeds in rpm.
#[derive(Debug, Clone, PartialEq)]
pub struct Observed {
    /// In stick-slip at the end of the run.
    pub stick_slip: bool,
    /// Period of the stick-slip cycle \[s\].
    pub period_s: Option<f64>,
    /// Largest motor torque [N m].
    pub motor_torque_max_nm: f64,
    /// Smallest motor torque [N m].
    pub motor_torque_min_nm: f64,
    /// Motor torque max − min [N m].
    pub motor_torque_amplitude_nm: f64,
    /// Largest surface string torque [N m].
    pub surface_torque_max_nm: f64,
    /// Smallest surface string torque [N m].
    pub surface_torque_min_nm: f64,
    /// Largest bit speed \[rpm\].
    pub bit_speed_max_rpm: f64,
    /// Smallest bit speed \[rpm\].
    pub bit_speed_min_rpm: f64,
    /// Fraction of the time the bit is at rest.
    pub stuck_fraction: f64,
    /// Stick-slip severity.
    pub severity: Option<f64>,
}

impl Observed {
    /// The figures of `metrics`.
    pub fn of(m: &Metrics) -> Self {
        Self {
            stick_slip: m.stick_slip,
            period_s: m.period_s,
            motor_torque_max_nm: m.motor_torque_max_nm,
            motor_torque_min_nm: m.motor_torque_min_nm,
            motor_torque_amplitude_nm: m.motor_torque_amplitude_nm,
            surface_torque_max_nm: m.surface_torque_max_nm,
            surface_torque_min_nm: m.surface_torque_min_nm,
            bit_speed_max_rpm: m.bit_speed_max_rad_s / RPM,
            bit_speed_min_rpm: m.bit_speed_min_rad_s / RPM,
            stuck_fraction: m.stuck_fraction,
            severity: m.severity,
        }
    }
}

/// What became of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Simulated; the metrics observed.
    Ok(Observed),
    /// Failed, and why (one line of text).
    Failed(String),
}

/// One row of a sweep table: one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The run's index in the plan's product (the `run` column).
    pub run: usize,
    /// The values of the varied keys, in the plan's order.
    pub values: Vec<Value>,
    /// The paper's estimates; `None` only for a run whose case did not load.
    pub estimates: Option<Estimates>,
    /// The metrics, or the error.
    pub outcome: Outcome,
    /// Wall time of the simulation \[s\]; `None` only for a run whose case did not
    /// load.
    pub wall_time_s: Option<f64>,
}

/// One cell of a [`Row`], typed, in the order of the table's header.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    /// The `run` column.
    Run(usize),
    /// A varied key's value.
    Value(&'a Value),
    /// A number column (`None`: empty).
    Number(Option<f64>),
    /// `stick_slip` (`None`: empty, a failed run).
    Flag(Option<bool>),
    /// `status`, `regime` and `error` (`None`: empty).
    Text(Option<&'a str>),
}

impl Row {
    /// A run that failed before or during its simulation: `error` made one line.
    pub fn failed(
        run: usize,
        values: Vec<Value>,
        estimates: Option<Estimates>,
        wall_time_s: Option<f64>,
        error: &str,
    ) -> Self {
        Self {
            run,
            values,
            estimates,
            outcome: Outcome::Failed(error.replace(['\n', '\r'], " ")),
            wall_time_s,
        }
    }

    /// `ok` or `failed`.
    pub fn status(&self) -> Status {
        match self.outcome {
            Outcome::Ok(_) => Status::Ok,
            Outcome::Failed(_) => Status::Failed,
        }
    }

    /// The observed metrics of a run that is `ok`.
    pub fn observed(&self) -> Option<&Observed> {
        match &self.outcome {
            Outcome::Ok(o) => Some(o),
            Outcome::Failed(_) => None,
        }
    }

    /// The error of a failed run.
    pub fn error(&self) -> Option<&str> {
        match &self.outcome {
            Outcome::Ok(_) => None,
            Outcome::Failed(e) => Some(e),
        }
    }

    /// The cells in the order of the header (`run`, the varied keys, [`COLUMNS`]).
    pub fn cells(&self) -> Vec<Cell<'_>> {
        let e = self.estimates.as_ref();
        let o = self.observed();
        let num = |v: Option<f64>| Cell::Number(v);
        let mut cells = vec![Cell::Run(self.run)];
        cells.extend(self.values.iter().map(Cell::Value));
        cells.extend([
            Cell::Text(Some(self.status().as_str())),
            num(e.map(|e| e.break_off_torque_nm)),
            num(e.map(|e| e.predicted_min_torque_nm)),
            num(e.map(|e| e.predicted_amplitude_nm)),
            num(e.and_then(|e| e.buildup_time_s)),
            num(e.and_then(|e| e.fundamental_period_s)),
            num(e.and_then(|e| e.predicted_period_s)),
            Cell::Text(e.map(|e| e.regime.as_str())),
            Cell::Flag(o.map(|o| o.stick_slip)),
            num(o.and_then(|o| o.period_s)),
            num(o.map(|o| o.motor_torque_max_nm)),
            num(o.map(|o| o.motor_torque_min_nm)),
            num(o.map(|o| o.motor_torque_amplitude_nm)),
            num(o.map(|o| o.surface_torque_max_nm)),
            num(o.map(|o| o.surface_torque_min_nm)),
            num(o.map(|o| o.bit_speed_max_rpm)),
            num(o.map(|o| o.bit_speed_min_rpm)),
            num(o.map(|o| o.stuck_fraction)),
            num(o.and_then(|o| o.severity)),
            num(self.wall_time_s),
            Cell::Text(self.error()),
        ]);
        cells
    }

    /// The row's line of `sweep.csv`, without its line break.
    pub fn csv_line(&self) -> String {
        let keys = self.values.len();
        let mut out = String::new();
        for (i, cell) in self.cells().into_iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            let text = match cell {
                Cell::Run(r) => r.to_string(),
                Cell::Value(v) => v.text.clone(),
                Cell::Number(None) | Cell::Flag(None) | Cell::Text(None) => String::new(),
                Cell::Number(Some(x)) => {
                    let decimals = DECIMALS[i - 1 - keys];
                    format!("{x:.decimals$}")
                }
                Cell::Flag(Some(b)) => b.to_string(),
                Cell::Text(Some(t)) if i == 1 + keys + ERROR => csv::quote(t),
                Cell::Text(Some(t)) => t.to_string(),
            };
            out.push_str(&text);
        }
        out
    }

    /// Read one line of a table with `keys` varied keys; the reason when it is not a
    /// finished run as `sweep` writes one (a status of `ok` with every figure a number
    /// where one belongs, or `failed` with its reason).
    pub fn parse(keys: usize, line: &str) -> Result<Self, String> {
        let cells = csv::split(line);
        let expected = 1 + keys + COLUMNS.len();
        if cells.len() != expected {
            return Err(format!("{} cells, the header has {expected}", cells.len()));
        }
        let run = cells[0]
            .parse::<usize>()
            .map_err(|_| format!("run `{}` is not a run number", cells[0]))?;
        let values = cells[1..=keys].iter().map(|v| Value::new(v)).collect();
        let rest = &cells[1 + keys..];
        let number = |c: usize| -> Result<Option<f64>, String> {
            if rest[c].is_empty() {
                return Ok(None);
            }
            match rest[c].parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(format!("{} = `{}` is not a number", COLUMNS[c], rest[c])),
            }
        };
        // The number columns, the required ones checked first, then the optional
        // ones (the order of the messages since the first release).
        let mut n = [None; COLUMNS.len()];
        let check = |kinds: &[Kind], n: &mut [Option<f64>], required: bool| {
            for c in (0..COLUMNS.len()).filter(|&c| kinds.contains(&KINDS[c])) {
                n[c] = number(c)?;
                if required && n[c].is_none() {
                    return Err(format!("{} is empty", COLUMNS[c]));
                }
            }
            Ok::<(), String>(())
        };
        let regime = || {
            REGIMES
                .iter()
                .copied()
                .find(|r| r.as_str() == rest[REGIME])
                .ok_or_else(|| {
                    format!(
                        "regime = `{}` is not one of {}",
                        rest[REGIME],
                        REGIMES.map(Regime::as_str).join(", ")
                    )
                })
        };
        let outcome = match rest[STATUS] {
            "ok" => {
                check(&[Kind::Estimate, Kind::Observed, Kind::Wall], &mut n, true)?;
                check(
                    &[Kind::OptionalEstimate, Kind::OptionalObserved],
                    &mut n,
                    false,
                )?;
                let stick_slip = match rest[STICK_SLIP] {
                    "true" => true,
                    "false" => false,
                    other => return Err(format!("stick_slip = `{other}` is not true or false")),
                };
                if !rest[ERROR].is_empty() {
                    return Err("an ok run with an error".into());
                }
                let v = |c: usize| n[c].unwrap_or_default();
                Outcome::Ok(Observed {
                    stick_slip,
                    period_s: n[9],
                    motor_torque_max_nm: v(10),
                    motor_torque_min_nm: v(11),
                    motor_torque_amplitude_nm: v(12),
                    surface_torque_max_nm: v(13),
                    surface_torque_min_nm: v(14),
                    bit_speed_max_rpm: v(15),
                    bit_speed_min_rpm: v(16),
                    stuck_fraction: v(17),
                    severity: n[18],
                })
            }
            "failed" => {
                let error = csv::unquote(rest[ERROR]);
                if error.is_empty() {
                    return Err("a failed run without its error".to_string());
                }
                // A failed run has no observed figures; its estimates are there when
                // its case loaded.
                let observed = |c: usize| {
                    matches!(KINDS[c], Kind::Observed | Kind::OptionalObserved) || c == STICK_SLIP
                };
                if let Some(c) = (0..COLUMNS.len()).find(|&c| observed(c) && !rest[c].is_empty()) {
                    return Err(format!("a failed run with an observed {}", COLUMNS[c]));
                }
                if rest[1].is_empty() {
                    let estimate = |c: usize| {
                        matches!(KINDS[c], Kind::Estimate | Kind::OptionalEstimate) || c == REGIME
                    };
                    if let Some(c) =
                        (0..COLUMNS.len()).find(|&c| estimate(c) && !rest[c].is_empty())
                    {
                        return Err(format!("{} is empty, {} is not", COLUMNS[1], COLUMNS[c]));
                    }
                } else {
                    check(&[Kind::Estimate], &mut n, true)?;
                    check(&[Kind::OptionalEstimate], &mut n, false)?;
                }
                n[WALL] = number(WALL)?;
                Outcome::Failed(error)
            }
            other => return Err(format!("status `{other}` is not ok or failed")),
        };
        let estimates = match n[1] {
            Some(_) => Some(Estimates {
                break_off_torque_nm: n[1].unwrap_or_default(),
                predicted_min_torque_nm: n[2].unwrap_or_default(),
                predicted_amplitude_nm: n[3].unwrap_or_default(),
                buildup_time_s: n[4],
                fundamental_period_s: n[5],
                predicted_period_s: n[6],
                regime: regime()?,
            }),
            None => None,
        };
        Ok(Row {
            run,
            values,
            estimates,
            outcome,
            wall_time_s: n[WALL],
        })
    }
}

/// What a column of [`COLUMNS`] holds, for reading a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// `status`, `regime`, `stick_slip`, `error`.
    Word,
    /// A number every row with estimates has.
    Estimate,
    /// A number of the estimates that may be empty.
    OptionalEstimate,
    /// A number every `ok` row has.
    Observed,
    /// An observed number that may be empty.
    OptionalObserved,
    /// `wall_time_s`.
    Wall,
}

/// The kind of each column of [`COLUMNS`].
const KINDS: [Kind; 21] = {
    use Kind::*;
    [
        Word,
        Estimate,
        Estimate,
        Estimate,
        OptionalEstimate,
        OptionalEstimate,
        OptionalEstimate,
        Word,
        Word,
        OptionalObserved,
        Observed,
        Observed,
        Observed,
        Observed,
        Observed,
        Observed,
        Observed,
        Observed,
        OptionalObserved,
        Wall,
        Word,
    ]
};

/// Indices into [`COLUMNS`].
const STATUS: usize = 0;
const REGIME: usize = 7;
const STICK_SLIP: usize = 8;
const WALL: usize = 19;
const ERROR: usize = 20;

/// Decimals of each number column of [`COLUMNS`] (unused for the words).
const DECIMALS: [usize; 21] = [
    0, 3, 3, 3, 6, 6, 6, 0, 0, 6, 3, 3, 3, 3, 3, 4, 4, 4, 6, 4, 0,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_column_tables_name_the_columns() {
        assert_eq!(COLUMNS[STATUS], "status");
        assert_eq!(COLUMNS[REGIME], "regime");
        assert_eq!(COLUMNS[STICK_SLIP], "stick_slip");
        assert_eq!(COLUMNS[WALL], "wall_time_s");
        assert_eq!(COLUMNS[ERROR], "error");
        for (c, name) in COLUMNS.iter().enumerate() {
            let number = !matches!(KINDS[c], Kind::Word);
            assert_eq!(number, DECIMALS[c] > 0, "{name}");
            let optional = matches!(KINDS[c], Kind::OptionalEstimate | Kind::OptionalObserved);
            assert_eq!(
                optional,
                [
                    "buildup_time_s",
                    "fundamental_period_s",
                    "predicted_period_s",
                    "period_s",
                    "severity"
                ]
                .contains(name),
                "{name}"
            );
        }
    }
}
