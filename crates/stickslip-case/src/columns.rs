//! The columns of a rig file, shared by the record ([`crate::record`]) and log
//! ([`crate::log`]) readers: the **one place** of the channel names (the SI names of
//! stickslip and the common rig mnemonics), of the units a column may be in, and of
//! the code that finds a channel's column and its unit in a header.
//!
//! A file is a CSV with a header line (and, optionally, a units row just below it) or
//! a LAS 2.0 file ([`crate::las`]); both are read into a `Table` of named columns,
//! each with the unit the file gives it, and the readers take their channels from it
//! with `read`. A channel's column is the one the user names (a format's column
//! field set to another name than the channel's SI name), or else the first column
//! whose name is the SI name or one of the channel's mnemonics (any case; blanks,
//! `_`, `-` and `.` ignored). Its unit is the one the user gives, or else the one in
//! the file (`TQA (kN.m)`, `TQA[kft.lbf]`, the units row, the LAS curve's unit), or
//! else the format's default unit (by default the SI name's: rpm, N m, m, N, s).

use crate::csv;
use crate::datetime::{
    parse_clock, parse_date, parse_date_time, parse_date_time_parts, parse_hhmmss, parse_yymmdd,
};
use crate::error::{CaseError, Location};
use crate::source::SourceText;
use std::fmt;
use std::str::FromStr;
use stickslip::units::{
    DECANEWTON_N, FOOT_M, FOOT_POUND_NM, KILO, POUND_FORCE_N, RPM, TONNE_FORCE_N,
};

/// A unit's spelling reduced for comparison: lower case, without blanks and the
/// separators `. - _ * · / ( ) [ ]` (`kN.m`, `kN m`, `KNM` and `kN·m` are alike).
fn unit_key(text: &str) -> String {
    text.chars()
        .filter(|c| !c.is_whitespace() && !".-_*·⋅/()[]".contains(*c))
        .flat_map(char::to_lowercase)
        .collect()
}

/// A column name reduced for comparison: upper case, without blanks, `_`, `-`, `.`.
fn name_key(text: &str) -> String {
    text.chars()
        .filter(|c| !c.is_whitespace() && !"_-.".contains(*c))
        .flat_map(char::to_uppercase)
        .collect()
}

macro_rules! unit_enum {
    (
        $(#[$doc:meta])* $name:ident, $what:literal, $allowed:literal, {
            $( $(#[$vdoc:meta])* $variant:ident = $factor:expr, $show:literal, [$($spelling:literal),+ $(,)?] ),+ $(,)?
        }
    ) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub enum $name {
            $( $(#[$vdoc])* $variant ),+
        }

        impl $name {
            /// Every unit, in the order of the messages.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];

            /// Factor to SI: a value in this unit times it is the value in SI.
            pub fn to_si(self) -> f64 {
                match self {
                    $($name::$variant => $factor),+
                }
            }

            /// The unit as written in messages and docs.
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $show),+
                }
            }

            /// The spellings recognised (compared after [`unit_key`]).
            fn spellings(self) -> &'static [&'static str] {
                match self {
                    $($name::$variant => &[$($spelling),+]),+
                }
            }
        }

        impl FromStr for $name {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                let key = unit_key(s);
                Self::ALL
                    .iter()
                    .copied()
                    .find(|u| u.spellings().iter().any(|sp| unit_key(sp) == key))
                    .ok_or_else(|| {
                        format!(concat!("`{}` is not ", $what, " unit; use ", $allowed), s.trim())
                    })
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

unit_enum!(
    /// Unit of a speed column.
    SpeedUnit, "a speed", "rpm or rad/s", {
        /// Revolutions per minute (`rpm`, `rev/min`, `r/min`).
        #[default]
        Rpm = RPM, "rpm", ["rpm", "rev/min", "r/min", "c/min"],
        /// Radians per second (`rad/s`).
        RadPerS = 1.0, "rad/s", ["rad/s", "rad_s", "rad-s", "rads", "rad/sec"],
    }
);

unit_enum!(
    /// Unit of a torque column.
    TorqueUnit, "a torque", "N.m, daN.m, kN.m, ft-lbf or kft-lbf", {
        /// Newton metres (`N m`, `N.m`, `Nm`).
        #[default]
        NewtonMetre = 1.0, "N.m", ["N.m", "newton metre", "newton meter"],
        /// Decanewton metres (`daN m`, `daN.m`, `daNm`), common on European rigs: 10 N m.
        DecaNewtonMetre = 10.0, "daN.m", ["daN.m", "decanewton metre", "decanewton meter"],
        /// Kilonewton metres (`kN m`, `kN.m`, `kNm`): 1000 N m.
        KiloNewtonMetre = KILO, "kN.m", ["kN.m", "kilonewton metre", "kilonewton meter"],
        /// Foot-pounds force (`ft-lbf`, `ft lbf`, `lbf ft`, `ft-lb`): 1.355 817 948 N m.
        FootPound = FOOT_POUND_NM, "ft-lbf", ["ft-lbf", "lbf-ft", "ft-lb", "lb-ft", "ft-lbs"],
        /// Thousands of foot-pounds force (`kft-lbf`, `klbf-ft`, `kft-lb`).
        KiloFootPound = KILO * FOOT_POUND_NM, "kft-lbf",
            ["kft-lbf", "klbf-ft", "kft-lb", "klb-ft", "kft-lbs", "kftlbs"],
    }
);

unit_enum!(
    /// Unit of a length (depth, block position) column.
    LengthUnit, "a length", "m or ft", {
        /// Metres (`m`).
        #[default]
        Metre = 1.0, "m", ["m", "metre", "meter", "metres", "meters"],
        /// International feet (`ft`, `f`, `feet`): 0.3048 m.
        Foot = FOOT_M, "ft", ["ft", "f", "feet", "foot"],
    }
);

unit_enum!(
    /// Unit of a force (hook load) column.
    ForceUnit, "a force", "N, daN, kN, lbf, klbf or tf", {
        /// Newtons (`N`).
        #[default]
        Newton = 1.0, "N", ["N", "newton", "newtons"],
        /// Decanewtons (`daN`): 10 N.
        DecaNewton = DECANEWTON_N, "daN", ["daN"],
        /// Kilonewtons (`kN`): 1000 N.
        KiloNewton = KILO, "kN", ["kN", "kilonewton", "kilonewtons"],
        /// Pounds force (`lbf`): 4.448 221 615 260 5 N.
        PoundForce = POUND_FORCE_N, "lbf", ["lbf"],
        /// Thousands of pounds force (`klbf`, `kip`): 4448.22 N.
        KiloPoundForce = KILO * POUND_FORCE_N, "klbf", ["klbf", "kip", "kips"],
        /// Tonnes force (metric, `tf`, `t`): 9806.65 N.
        TonneForce = TONNE_FORCE_N, "tf", ["tf", "t", "tonne", "tonnes"],
    }
);

unit_enum!(
    /// Unit of a time column of numbers (a column of date-times has none).
    TimeUnit, "a time", "s, ms, min or h (or date-times in the cells)", {
        /// Seconds (`s`, `sec`).
        #[default]
        Second = 1.0, "s", ["s", "sec", "secs", "second", "seconds"],
        /// Milliseconds (`ms`).
        Millisecond = 1e-3, "ms", ["ms", "msec"],
        /// Minutes (`min`).
        Minute = 60.0, "min", ["min", "mins", "minute", "minutes"],
        /// Hours (`h`, `hr`).
        Hour = 3600.0, "h", ["h", "hr", "hrs", "hour", "hours"],
    }
);

impl SpeedUnit {
    /// Factor to rad/s.
    pub fn to_rad_s(self) -> f64 {
        self.to_si()
    }
}

impl TorqueUnit {
    /// Factor to N m.
    pub fn to_nm(self) -> f64 {
        self.to_si()
    }
}

/// Units the user gives for a file's channels; each one given wins over the unit
/// the file names for the column (header, units row, LAS curve).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ExplicitUnits {
    /// Of the top-drive (and bit) speed.
    pub speed: Option<SpeedUnit>,
    /// Of the torque.
    pub torque: Option<TorqueUnit>,
    /// Of the depths and the block position.
    pub length: Option<LengthUnit>,
    /// Of the hook load.
    pub force: Option<ForceUnit>,
}

/// The unit of one column, of whichever quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ColumnUnit {
    Time(TimeUnit),
    Speed(SpeedUnit),
    Torque(TorqueUnit),
    Length(LengthUnit),
    Force(ForceUnit),
}

impl ColumnUnit {
    fn to_si(self) -> f64 {
        match self {
            ColumnUnit::Time(u) => u.to_si(),
            ColumnUnit::Speed(u) => u.to_si(),
            ColumnUnit::Torque(u) => u.to_si(),
            ColumnUnit::Length(u) => u.to_si(),
            ColumnUnit::Force(u) => u.to_si(),
        }
    }

    /// The unit as written in messages.
    fn name(self) -> &'static str {
        match self {
            ColumnUnit::Time(u) => u.name(),
            ColumnUnit::Speed(u) => u.name(),
            ColumnUnit::Torque(u) => u.name(),
            ColumnUnit::Length(u) => u.name(),
            ColumnUnit::Force(u) => u.name(),
        }
    }

    /// The text as a unit of the same quantity as `self`.
    fn parse_like(self, text: &str) -> Result<ColumnUnit, String> {
        Ok(match self {
            ColumnUnit::Time(_) => ColumnUnit::Time(text.parse()?),
            ColumnUnit::Speed(_) => ColumnUnit::Speed(text.parse()?),
            ColumnUnit::Torque(_) => ColumnUnit::Torque(text.parse()?),
            ColumnUnit::Length(_) => ColumnUnit::Length(text.parse()?),
            ColumnUnit::Force(_) => ColumnUnit::Force(text.parse()?),
        })
    }
}

/// A channel a rig file may hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Time: seconds, or date-times turned into seconds since the first row.
    Time,
    /// Top-drive (surface) speed.
    Speed,
    /// Top-drive torque as the rig logs it.
    Torque,
    /// Bit speed (a record's optional channel).
    BitSpeed,
    /// Bit depth (measured depth).
    BitDepth,
    /// Hole depth (measured depth).
    HoleDepth,
    /// Block position.
    BlockPosition,
    /// Hook load.
    HookLoad,
}

impl Channel {
    /// The SI name stickslip writes, the default column name.
    pub fn si_name(self) -> &'static str {
        match self {
            Channel::Time => "time_s",
            Channel::Speed => "top_drive_speed_rpm",
            Channel::Torque => "torque_nm",
            Channel::BitSpeed => "bit_speed_rpm",
            Channel::BitDepth => "bit_depth_m",
            Channel::HoleDepth => "hole_depth_m",
            Channel::BlockPosition => "block_position_m",
            Channel::HookLoad => "hook_load_n",
        }
    }

    /// The rig mnemonics recognised besides the SI name (WITSML / LAS usage).
    pub fn mnemonics(self) -> &'static [&'static str] {
        match self {
            Channel::Time => &["TIME", "ETIM", "DATETIME", "TIMESTAMP"],
            Channel::Speed => &["RPMA", "SRPM"],
            Channel::Torque => &["TQA", "STOR"],
            Channel::BitSpeed => &["BRPM"],
            Channel::BitDepth => &["DBTM"],
            Channel::HoleDepth => &["DMEA"],
            Channel::BlockPosition => &["BPOS"],
            Channel::HookLoad => &["HKLA", "HKLD"],
        }
    }

    /// What the channel is, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Channel::Time => "the time",
            Channel::Speed => "the top-drive speed",
            Channel::Torque => "the torque",
            Channel::BitSpeed => "the bit speed",
            Channel::BitDepth => "the bit depth",
            Channel::HoleDepth => "the hole depth",
            Channel::BlockPosition => "the block position",
            Channel::HookLoad => "the hook load",
        }
    }

    /// The unit of the SI name.
    fn si_unit(self) -> ColumnUnit {
        match self {
            Channel::Time => ColumnUnit::Time(TimeUnit::Second),
            Channel::Speed | Channel::BitSpeed => ColumnUnit::Speed(SpeedUnit::Rpm),
            Channel::Torque => ColumnUnit::Torque(TorqueUnit::NewtonMetre),
            Channel::BitDepth | Channel::HoleDepth | Channel::BlockPosition => {
                ColumnUnit::Length(LengthUnit::Metre)
            }
            Channel::HookLoad => ColumnUnit::Force(ForceUnit::Newton),
        }
    }

    /// The names recognised for it, SI name first, as a message lists them.
    pub fn recognised(self) -> String {
        std::iter::once(self.si_name())
            .chain(self.mnemonics().iter().copied())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The SI name without its unit: `time` of `time_s`, `top_drive_speed` of
    /// `top_drive_speed_rpm`.
    fn stem(self) -> &'static str {
        let name = self.si_name();
        name.rfind('_').map_or(name, |i| &name[..i])
    }

    /// A name of the SI name's stem and another unit, for messages (`time_ms`).
    fn other_unit_example(self) -> String {
        let unit = match self {
            Channel::Time => "ms",
            Channel::Speed | Channel::BitSpeed => "rad_s",
            Channel::Torque => "knm",
            Channel::BitDepth | Channel::HoleDepth | Channel::BlockPosition => "ft",
            Channel::HookLoad => "klbf",
        };
        format!("{}_{unit}", self.stem())
    }

    /// Whether a column name is the SI name's stem, bare (`torque`) or with a unit
    /// for its suffix (`torque_knm`, [`Channel::named_unit`]).
    fn is_stem_with_unit(self, name: &str) -> bool {
        unit_key(name) == unit_key(self.stem()) || self.named_unit(name).is_some()
    }

    /// The unit that a column name gives as its suffix after the SI name's stem
    /// (`time_ms`, `torque_knm`, `bit_depth_ft`, `top_drive_speed_rad_s`, and the SI
    /// name itself, `time_s`), as the case file's keys do (`length_ft`); None for
    /// any other name.
    fn named_unit(self, name: &str) -> Option<ColumnUnit> {
        let rest = unit_key(name)
            .strip_prefix(&unit_key(self.stem()))?
            .to_string();
        (!rest.is_empty())
            .then(|| self.si_unit().parse_like(&rest).ok())
            .flatten()
    }
}

/// A column name split into the name and the unit in brackets after it:
/// `TQA (kN.m)` and `TQA[kN.m]` are `TQA` in kN.m.
pub(crate) fn split_unit(name: &str) -> (&str, Option<&str>) {
    let name = name.trim();
    for (open, close) in [('(', ')'), ('[', ']'), ('{', '}')] {
        if let Some(inner) = name.strip_suffix(close)
            && let Some(i) = inner.rfind(open)
            && i > 0
        {
            return (inner[..i].trim_end(), Some(inner[i + 1..].trim()));
        }
    }
    (name, None)
}

/// How a file lays out its rows.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Layout {
    /// Cells split at commas (`crate::csv`).
    Csv,
    /// Cells split at blanks (LAS `~ASCII`), with the file's NULL value.
    Las {
        /// The `~Well` NULL value, if given.
        null: Option<f64>,
        /// Its line.
        null_line: usize,
    },
}

/// A unit as the file gives it, and where.
#[derive(Debug, Clone)]
pub(crate) struct UnitText {
    pub text: String,
    pub at: Location,
}

/// A file read into named columns: the header (names and units) and the data lines.
#[derive(Debug)]
pub(crate) struct Table<'s> {
    pub source: &'s SourceText,
    pub layout: Layout,
    /// Where the names are (the header line, the LAS `~Curve` line).
    pub header_line: usize,
    /// How a message introduces the names ("the header has", "the ~Curve section has").
    pub names_are: &'static str,
    /// The names as written.
    pub names: Vec<String>,
    /// The units the file gives, per column.
    pub units: Vec<Option<UnitText>>,
    /// A CSV's units row where it gives a unit beside the header's own, per column:
    /// both must say the same.
    pub row_units: Vec<Option<UnitText>>,
    /// The data lines: 1-based line number and text.
    pub rows: Vec<(usize, &'s str)>,
    /// LAS: the index curve is a time (its unit a time unit) and may stand for the
    /// time channel when no curve is named as one.
    pub time_index: bool,
}

/// A cell of a row: its value (unquoted) and its 1-based column.
pub(crate) struct Cell<'r> {
    pub text: std::borrow::Cow<'r, str>,
    pub column: usize,
}

impl<'s> Table<'s> {
    /// Read a CSV: the first line not blank and not starting with `#` is the header;
    /// the row after it, if none of its cells is a number or a date-time and one is
    /// not empty, is a units row.
    pub fn csv(source: &'s SourceText, example: &str) -> Result<Table<'s>, CaseError> {
        let mut lines = source
            .text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l))
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (header_line, header) = lines.next().ok_or_else(|| CaseError::Record {
            at: Box::new(Location::file(&source.path)),
            message: format!(
                "the file is empty; expected a header line naming the columns, e.g. {example}"
            ),
        })?;
        let mut names = Vec::new();
        let mut units = Vec::new();
        for (c, raw) in csv::split(header).into_iter().enumerate() {
            let name = csv::unquote(raw);
            let unit = split_unit(&name).1.map(|u| UnitText {
                text: u.to_string(),
                at: cell_location(source, header_line, header, c),
            });
            names.push(name);
            units.push(unit);
        }
        let mut rows: Vec<(usize, &str)> = lines.collect();
        let mut row_units = vec![None; units.len()];
        if let Some(&(line, raw)) = rows.first() {
            let cells: Vec<String> = csv::split(raw).into_iter().map(csv::unquote).collect();
            let is_value = |c: &String| {
                c.parse::<f64>().is_ok()
                    || decimal_comma(c)
                    || parse_date_time(c).is_some()
                    || parse_date(c).is_some()
                    || parse_clock(c).is_some()
            };
            if !cells.iter().any(is_value) && cells.iter().any(|c| !c.is_empty()) {
                // As a data row must: a short row does not say which unit is whose.
                if cells.len() != names.len() {
                    return Err(CaseError::Record {
                        at: Box::new(source.line(line)),
                        message: format!(
                            "a units row of {} cells, but the header names {} columns: give \
                             each column its unit, or an empty cell",
                            cells.len(),
                            names.len()
                        ),
                    });
                }
                for (c, cell) in cells.iter().enumerate() {
                    let text = cell
                        .trim_start_matches(['(', '['])
                        .trim_end_matches([')', ']'])
                        .trim();
                    if text.is_empty() {
                        continue;
                    }
                    let unit = Some(UnitText {
                        text: text.to_string(),
                        at: cell_location(source, line, raw, c),
                    });
                    if units[c].is_none() {
                        units[c] = unit;
                    } else {
                        row_units[c] = unit;
                    }
                }
                rows.remove(0);
            }
        }
        Ok(Table {
            source,
            layout: Layout::Csv,
            header_line,
            names_are: "the header has",
            names,
            units,
            row_units,
            rows,
            time_index: false,
        })
    }

    /// The cells of a data line.
    pub fn cells<'r>(&self, raw: &'r str) -> Vec<Cell<'r>> {
        match self.layout {
            Layout::Csv => csv::fields(raw)
                .into_iter()
                .map(|f| {
                    let lead = f.raw.len() - f.raw.trim_start().len();
                    Cell {
                        text: std::borrow::Cow::Owned(csv::unquote(f.raw)),
                        column: raw[..f.offset + lead].chars().count() + 1,
                    }
                })
                .collect(),
            Layout::Las { .. } => blank_separated(raw)
                .map(|(offset, text)| Cell {
                    text: std::borrow::Cow::Borrowed(text),
                    column: raw[..offset].chars().count() + 1,
                })
                .collect(),
        }
    }

    fn fail(&self, at: Location, message: String) -> CaseError {
        CaseError::Record {
            at: Box::new(at),
            message,
        }
    }

    fn at(&self, line: usize, column: usize) -> Location {
        self.source.line(line).with_column(Some(column))
    }
}

/// The blank-separated words of a line with their byte offsets.
fn blank_separated(line: &str) -> impl Iterator<Item = (usize, &str)> {
    line.split_ascii_whitespace().map(move |w| {
        let offset = w.as_ptr() as usize - line.as_ptr() as usize;
        (offset, w)
    })
}

fn cell_location(source: &SourceText, line: usize, raw: &str, c: usize) -> Location {
    crate::survey::column_location(source, line, raw, c)
}

/// One channel a reader wants from a table.
#[derive(Debug, Clone)]
pub(crate) struct Wanted<'f> {
    pub channel: Channel,
    /// The format's column name; the channel's SI name means "the SI name or a
    /// mnemonic".
    pub name: &'f str,
    /// The user's unit, which wins.
    pub explicit: Option<ColumnUnit>,
    /// The unit when the file gives none.
    pub fallback: ColumnUnit,
    /// Missing is an error.
    pub required: bool,
    /// How to name another column, for messages (`--speed-column`).
    pub option: &'f str,
    /// How to give the unit, for messages (`--speed-unit`), if there is a way.
    pub unit_option: Option<&'f str>,
}

impl<'f> Wanted<'f> {
    /// A channel looked for under `name`, in the SI unit unless the file says.
    pub fn new(channel: Channel, name: &'f str, option: &'f str) -> Self {
        Self {
            channel,
            name,
            explicit: None,
            fallback: channel.si_unit(),
            required: false,
            option,
            unit_option: None,
        }
    }

    pub fn unit_option(mut self, option: &'f str) -> Self {
        self.unit_option = Some(option);
        self
    }

    pub fn required(mut self) -> Self {
        self.required = true;
        self
    }

    pub fn units(mut self, explicit: Option<ColumnUnit>, fallback: ColumnUnit) -> Self {
        self.explicit = explicit;
        self.fallback = fallback;
        self
    }

    fn by_recognition(&self) -> bool {
        self.name == self.channel.si_name()
    }
}

impl From<TimeUnit> for ColumnUnit {
    fn from(u: TimeUnit) -> Self {
        ColumnUnit::Time(u)
    }
}
impl From<SpeedUnit> for ColumnUnit {
    fn from(u: SpeedUnit) -> Self {
        ColumnUnit::Speed(u)
    }
}
impl From<TorqueUnit> for ColumnUnit {
    fn from(u: TorqueUnit) -> Self {
        ColumnUnit::Torque(u)
    }
}
impl From<LengthUnit> for ColumnUnit {
    fn from(u: LengthUnit) -> Self {
        ColumnUnit::Length(u)
    }
}
impl From<ForceUnit> for ColumnUnit {
    fn from(u: ForceUnit) -> Self {
        ColumnUnit::Force(u)
    }
}

/// The column of `w` in `table`, if any; an error if it is required and missing.
fn find(table: &Table<'_>, w: &Wanted<'_>) -> Result<Option<usize>, CaseError> {
    let found = if w.by_recognition() {
        std::iter::once(w.channel.si_name())
            .chain(w.channel.mnemonics().iter().copied())
            .find_map(|candidate| {
                let key = name_key(candidate);
                table
                    .names
                    .iter()
                    .position(|n| name_key(split_unit(n).0) == key)
            })
            .or_else(|| {
                table
                    .names
                    .iter()
                    .position(|n| w.channel.is_stem_with_unit(split_unit(n).0))
            })
            .or_else(|| (w.channel == Channel::Time && table.time_index).then_some(0))
    } else {
        let exact = |n: &String| n == w.name || split_unit(n).0 == w.name;
        let loose = |n: &String| {
            n.eq_ignore_ascii_case(w.name) || split_unit(n).0.eq_ignore_ascii_case(w.name)
        };
        table
            .names
            .iter()
            .position(exact)
            .or_else(|| table.names.iter().position(loose))
    };
    match found {
        Some(c) => {
            // Two columns of one name: the file does not say which is meant.
            let key = |n: &String| name_key(split_unit(n).0);
            match (0..table.names.len())
                .find(|&j| j != c && key(&table.names[j]) == key(&table.names[c]))
            {
                Some(j) => Err(table.fail(
                    table.source.line(table.header_line),
                    format!(
                        "columns {} and {} are both named `{}`: which one is {} is not \
                         clear; rename or remove one",
                        c.min(j) + 1,
                        c.max(j) + 1,
                        split_unit(&table.names[c]).0,
                        w.channel.describe()
                    ),
                )),
                None => Ok(Some(c)),
            }
        }
        None if !w.required => Ok(None),
        None => {
            let names = table.names.join(", ");
            // One name holding separators of another kind: only commas separate.
            let separator = match table.layout {
                Layout::Csv if table.names.len() == 1 => [(';', "semicolons"), ('\t', "tabs")]
                    .into_iter()
                    .find(|(c, _)| table.names[0].contains(*c))
                    .map(|(_, what)| {
                        format!(
                            " (columns are separated by commas, and this header has {what}: \
                             save the file as comma-separated, with a point for the decimal \
                             mark)"
                        )
                    }),
                _ => None,
            }
            .unwrap_or_default();
            let message = if w.by_recognition() {
                // Where a unit goes: a LAS curve has its own unit field.
                let units = match table.layout {
                    Layout::Csv => format!(
                        "; a unit may follow in brackets, `{} (unit)`, or stand in a units row \
                         below the header",
                        w.channel
                            .mnemonics()
                            .first()
                            .unwrap_or(&w.channel.si_name())
                    ),
                    Layout::Las { .. } => String::new(),
                };
                format!(
                    "no column for {}: {} {names}{separator}; recognised: {}, or the stem, bare or \
                     with another unit, `{}` (any case{units}); name the column with {} NAME",
                    w.channel.describe(),
                    table.names_are,
                    w.channel.recognised(),
                    w.channel.other_unit_example(),
                    w.option
                )
            } else {
                format!(
                    "no column `{}` ({} {names}{separator}); name another with {} NAME",
                    w.name, table.names_are, w.option
                )
            };
            Err(table.fail(table.source.line(table.header_line), message))
        }
    }
}

/// The factor to SI of column `c` read as `w`: the user's unit, else the file's,
/// else the fallback.
fn factor(table: &Table<'_>, c: usize, w: &Wanted<'_>) -> Result<f64, CaseError> {
    if let Some(u) = w.explicit {
        return Ok(u.to_si());
    }
    let parse = |u: &UnitText| {
        w.fallback.parse_like(&u.text).map_err(|e| {
            table.fail(
                u.at.clone(),
                format!(
                    "column {}: {e} (the unit of {}){}",
                    table.names[c],
                    w.channel.describe(),
                    w.unit_option
                        .map_or(String::new(), |o| format!("; or give it with {o} UNIT"))
                ),
            )
        })
    };
    // A name with a unit for its suffix (`torque_knm`) carries it.
    let base = split_unit(&table.names[c]).0;
    let named = w.channel.named_unit(base);
    let Some(u) = &table.units[c] else {
        return Ok(named.unwrap_or(w.fallback).to_si());
    };
    let unit = parse(u)?;
    // Two units given for one column that disagree: which is meant is not clear.
    let hint = w
        .unit_option
        .map_or(String::new(), |o| format!(" (or give it with {o} UNIT)"));
    if let Some(r) = &table.row_units[c]
        && parse(r)?.to_si() != unit.to_si()
    {
        return Err(table.fail(
            r.at.clone(),
            format!(
                "column {}: the header gives the unit `{}` and the units row `{}`: which is \
                 meant is not clear; give one{hint}",
                table.names[c], u.text, r.text
            ),
        ));
    }
    // A unit beside a name that carries one (`top_drive_speed_rpm`) must be it.
    if let Some(named) = named
        && unit.to_si() != named.to_si()
    {
        return Err(table.fail(
            u.at.clone(),
            format!(
                "column {}: its name `{base}` says {} and its unit `{}` another: which is \
                 meant is not clear; give one{hint}",
                table.names[c],
                named.name(),
                u.text
            ),
        ));
    }
    Ok(unit.to_si())
}

/// How the time column is read.
#[derive(Debug, Clone, Copy)]
enum TimeMode {
    /// Numbers, times this factor to seconds.
    Seconds(f64),
    /// Date-times in the cell.
    DateTime,
    /// Clock times, with the date from another column if any.
    Clock(Option<usize>),
    /// WITS-style numeric clock times `hhmmss(.fff)` (`143015` is 14:30:15), with the
    /// date from another column (`YYYY-MM-DD` or numeric WITS `yymmdd`) if any.
    Hhmmss(Option<usize>),
}

/// Whether a column's unit says it holds numeric `hhmmss` clock times.
fn is_hhmmss_unit(table: &Table<'_>, c: usize) -> bool {
    table.units[c]
        .as_ref()
        .is_some_and(|u| unit_key(&u.text) == "hhmmss")
}

/// What to do with a LAS row holding the NULL value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Nulls {
    /// An error naming the line and column.
    Refuse,
    /// The row is left out (a gap in time).
    Skip,
}

/// The channels read from a table, in SI.
#[derive(Debug, Clone, Default)]
pub(crate) struct Columns {
    /// Seconds, from the file's own origin (the first row's date-time for date-times).
    pub time_s: Vec<f64>,
    /// Per wanted channel after the time, its values, if the file has it.
    pub values: Vec<Option<Vec<f64>>>,
    /// Line of each row.
    pub lines: Vec<usize>,
    /// The name of the time column.
    pub time_name: String,
    /// The first row's date-time, when the time is given as date-times.
    pub origin: Option<String>,
    /// Lines left out for a NULL value.
    pub null_lines: Vec<usize>,
    /// Whether a row lay before or after the window (the window cut something).
    pub windowed: bool,
    /// The times of the first and the last row of the table, inside the window or
    /// not (None without rows).
    pub span_s: Option<(f64, f64)>,
}

/// Read `time` and `others` from every row of `table`; rows outside `window` (of
/// the time read) are left out before their other cells are read.
pub(crate) fn read(
    table: &Table<'_>,
    time: &Wanted<'_>,
    others: &[Wanted<'_>],
    nulls: Nulls,
    window: Option<(f64, f64)>,
) -> Result<Columns, CaseError> {
    let time_c = find(table, time)?.expect("the time channel is required");
    let mut cols: Vec<Option<(usize, f64)>> = Vec::with_capacity(others.len());
    for w in others {
        cols.push(match find(table, w)? {
            Some(c) => Some((c, factor(table, c, w)?)),
            None => None,
        });
    }
    let date_c = table
        .names
        .iter()
        .position(|n| name_key(split_unit(n).0) == "DATE");
    let mut out = Columns {
        values: cols.iter().map(|c| c.map(|_| Vec::new())).collect(),
        time_name: table.names[time_c].clone(),
        ..Columns::default()
    };
    let (null, null_line) = match table.layout {
        Layout::Las { null, null_line } => (null, null_line),
        Layout::Csv => (None, 0),
    };
    let mut mode: Option<TimeMode> = None;
    // The first row's date (seconds to its midnight) and clock time: each row's time
    // is the difference of each from it, so that no fraction is lost to the 1.7e9 s
    // since 1970.
    let mut first_abs: Option<(f64, f64)> = None;
    let mut previous: Option<(f64, usize)> = None;
    'rows: for &(line, raw) in &table.rows {
        let cells = table.cells(raw);
        if cells.len() != table.names.len() {
            return Err(table.fail(
                table.source.line(line),
                format!(
                    "{} cells, but {} {} columns",
                    cells.len(),
                    match table.layout {
                        Layout::Csv => "the header names",
                        Layout::Las { .. } => "the ~Curve section names",
                    },
                    table.names.len()
                ),
            ));
        }
        let is_null = |c: usize| {
            null.is_some_and(|n| cells[c].text.trim().parse::<f64>().is_ok_and(|v| v == n))
        };
        let null_error = |c: usize| {
            table.fail(
                table.at(line, cells[c].column),
                format!(
                    "column {}: the NULL value {} (~Well NULL, line {null_line}): the row has no \
                     value there; {}",
                    table.names[c],
                    cells[c].text,
                    match nulls {
                        Nulls::Refuse => "cut the record before or after it with --window",
                        Nulls::Skip => "the row is left out",
                    }
                ),
            )
        };
        let mut any_null = None;
        if is_null(time_c) {
            any_null = Some(time_c);
        }
        for (c, _) in cols.iter().flatten() {
            if any_null.is_none() && is_null(*c) {
                any_null = Some(*c);
            }
        }
        if let Some(c) = any_null {
            match nulls {
                Nulls::Refuse => return Err(null_error(c)),
                Nulls::Skip => {
                    out.null_lines.push(line);
                    continue 'rows;
                }
            }
        }
        // The time.
        let cell = &cells[time_c];
        let text = cell.text.trim();
        let m = match mode {
            Some(m) => m,
            None => {
                let date = date_c.filter(|&d| d != time_c);
                let wits = is_hhmmss_unit(table, time_c)
                    || (date.is_some() && table.units[time_c].is_none() && time.explicit.is_none());
                let m = if text.parse::<f64>().is_ok() && wits {
                    // A number in hhmmss, or without a unit beside a DATE column: a WITS
                    // clock time.
                    TimeMode::Hhmmss(date)
                } else if text.parse::<f64>().is_ok() {
                    TimeMode::Seconds(factor(table, time_c, time)?)
                } else if parse_date_time(text).is_some() {
                    TimeMode::DateTime
                } else if parse_clock(text).is_some() {
                    TimeMode::Clock(date_c.filter(|&d| d != time_c))
                } else {
                    return Err(not_a_time(table, line, cell, &table.names[time_c]));
                };
                mode = Some(m);
                m
            }
        };
        let t = to_microsecond(match m {
            TimeMode::Seconds(f) => match text.parse::<f64>() {
                Ok(v) if v.is_finite() => v * f,
                _ => return Err(not_a_time(table, line, cell, &table.names[time_c])),
            },
            TimeMode::DateTime | TimeMode::Clock(_) | TimeMode::Hhmmss(_) => {
                let clock = |text: &str| match m {
                    TimeMode::Hhmmss(_) => parse_hhmmss(text),
                    _ => parse_clock(text),
                };
                let abs = match m {
                    TimeMode::DateTime => parse_date_time_parts(text),
                    TimeMode::Clock(Some(d)) | TimeMode::Hhmmss(Some(d)) => {
                        let date = cells[d].text.trim();
                        match parse_date(date).or_else(|| parse_yymmdd(date)) {
                            Some(day) => clock(text).map(|s| (day, s)),
                            None => {
                                return Err(table.fail(
                                    table.at(line, cells[d].column),
                                    format!(
                                        "column {}: `{date}` is not a date; expected \
                                         YYYY-MM-DD or WITS yymmdd",
                                        table.names[d]
                                    ),
                                ));
                            }
                        }
                    }
                    _ => clock(text).map(|s| (0.0, s)),
                };
                let Some(abs) = abs else {
                    return Err(not_a_time(table, line, cell, &table.names[time_c]));
                };
                if first_abs.is_none() {
                    out.origin = Some(match m {
                        TimeMode::Clock(Some(d)) | TimeMode::Hhmmss(Some(d)) => {
                            format!("{} {text}", cells[d].text.trim())
                        }
                        _ => text.to_string(),
                    });
                }
                let (day0, clock0) = *first_abs.get_or_insert(abs);
                (abs.0 - day0) + (abs.1 - clock0)
            }
        });
        if let Some((tp, lp)) = previous
            && t <= tp
        {
            return Err(table.fail(
                table.at(line, cell.column),
                format!(
                    "column {}: time {} s is not after {} s on line {lp}; times must increase",
                    table.names[time_c], t, tp
                ),
            ));
        }
        previous = Some((t, line));
        out.span_s = Some((out.span_s.map_or(t, |(first, _)| first), t));
        if let Some((from, to)) = window
            && !(from..=to).contains(&t)
        {
            out.windowed = true;
            continue;
        }
        out.time_s.push(t);
        for (col, values) in cols.iter().zip(out.values.iter_mut()) {
            if let (Some((c, f)), Some(values)) = (col, values) {
                values.push(number(table, line, &cells[*c], &table.names[*c])? * f);
            }
        }
        out.lines.push(line);
    }
    Ok(out)
}

/// The longest usual step between the rows of a record or a log \[s\]: a start-up's
/// break-off and its slips last seconds, and a rig logs them at 1 Hz at the least. A
/// longer step is most often a time in milliseconds read as seconds.
pub const MAX_STEP_S: f64 = 1.0;

/// The median step between the rows at times `t` (read from `path`, its time column
/// `time_name`), refused above [`MAX_STEP_S`] with what `needs` it ("a fit"); 0 for
/// fewer than two rows.
pub(crate) fn check_step(
    path: &std::path::Path,
    t: &[f64],
    time_name: &str,
    needs: &str,
) -> Result<f64, CaseError> {
    // The median by selection, not a sort: a scan's log has millions of rows.
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let k = steps.len() / 2;
    let median = if steps.is_empty() {
        0.0
    } else {
        *steps.select_nth_unstable_by(k, f64::total_cmp).1
    };
    // A 1 Hz log's steps are 1 s give or take the rounding of its times (minutes to
    // six decimals are 1 s ± 3e-5 s).
    if median > MAX_STEP_S * 1.01 {
        return Err(CaseError::Record {
            at: Box::new(Location::file(path)),
            message: format!(
                "column {time_name}: the rows are {} s apart (the median step), and \
                 {needs} needs at least a row a second (a break-off and a slip last \
                 seconds); if the times are in milliseconds, give the unit: `time_ms` or \
                 `time (ms)`",
                (median * 1e3).round() / 1e3
            ),
        });
    }
    Ok(median)
}

/// A time of a log's index to the microsecond, the resolution every time is read to:
/// a rig log is sampled at 1 kHz at most, and what lies below a microsecond is the
/// rounding of date-times and of printed seconds (`0.10000000000582077`), which
/// otherwise put rows a hair before or after the times a fit's windows and averages
/// end at. A time written with at most six decimals is read exactly as written.
fn to_microsecond(t: f64) -> f64 {
    (t * 1e6).round() / 1e6
}

fn not_a_time(table: &Table<'_>, line: usize, cell: &Cell<'_>, name: &str) -> CaseError {
    let text = cell.text.trim();
    table.fail(
        table.at(line, cell.column),
        if text.is_empty() {
            format!("column {name}: the cell is empty")
        } else if decimal_comma(text) {
            format!("column {name}: `{text}` is not a time: {DECIMAL_COMMA_ADVICE}")
        } else {
            format!(
                "column {name}: `{text}` is not a time; expected a number of seconds or a \
                 date-time such as 2024-03-01 12:00:00.250 (or 2024-03-01T12:00:00Z), the same \
                 in every row"
            )
        },
    )
}

/// What a cell written with a decimal comma is told.
const DECIMAL_COMMA_ADVICE: &str =
    "write its decimal comma as a point (and separate the columns with commas)";

/// Whether `text` is a number written with a decimal comma (`-0,076`), as
/// spreadsheets of many countries write them.
fn decimal_comma(text: &str) -> bool {
    text.matches(',').count() == 1 && text.replace(',', ".").parse::<f64>().is_ok()
}

/// The largest magnitude a data cell may have, in the file's units: beyond any
/// torque, speed, depth or load a rig records, and small enough that the squares a
/// fit sums stay finite.
const MAX_MAGNITUDE: f64 = 1e15;

fn number(table: &Table<'_>, line: usize, cell: &Cell<'_>, name: &str) -> Result<f64, CaseError> {
    let text = cell.text.trim();
    let at = || table.at(line, cell.column);
    if text.is_empty() {
        return Err(table.fail(at(), format!("column {name}: the cell is empty")));
    }
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= MAX_MAGNITUDE => Ok(v),
        Ok(v) if v.is_finite() => Err(table.fail(
            at(),
            format!(
                "column {name}: `{text}` is beyond any measurement (its magnitude is above \
                 {MAX_MAGNITUDE:e})"
            ),
        )),
        Ok(_) => Err(table.fail(
            at(),
            format!("column {name}: `{text}` is not a finite number"),
        )),
        Err(_) if decimal_comma(text) => Err(table.fail(
            at(),
            format!("column {name}: `{text}` is not a number: {DECIMAL_COMMA_ADVICE}"),
        )),
        Err(_) => Err(table.fail(at(), format!("column {name}: `{text}` is not a number"))),
    }
}

/// Read a file's text as a LAS file when its first line that is not blank or a
/// comment starts a `~V` section, else as a CSV.
pub(crate) fn table<'s>(source: &'s SourceText, example: &str) -> Result<Table<'s>, CaseError> {
    if crate::las::is_las(&source.text) {
        crate::las::table(source)
    } else {
        Table::csv(source, example)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn every_unit_spelling_and_its_factor() {
        let cases: &[(&str, ColumnUnit, f64)] = &[
            ("rpm", SpeedUnit::Rpm.into(), std::f64::consts::TAU / 60.0),
            ("RPM", SpeedUnit::Rpm.into(), std::f64::consts::TAU / 60.0),
            (
                "rev/min",
                SpeedUnit::Rpm.into(),
                std::f64::consts::TAU / 60.0,
            ),
            ("rad/s", SpeedUnit::RadPerS.into(), 1.0),
            ("RAD/S", SpeedUnit::RadPerS.into(), 1.0),
            ("N.m", TorqueUnit::NewtonMetre.into(), 1.0),
            ("N m", TorqueUnit::NewtonMetre.into(), 1.0),
            ("Nm", TorqueUnit::NewtonMetre.into(), 1.0),
            ("daN.m", TorqueUnit::DecaNewtonMetre.into(), 10.0),
            ("DAN.M", TorqueUnit::DecaNewtonMetre.into(), 10.0),
            ("kN.m", TorqueUnit::KiloNewtonMetre.into(), 1000.0),
            ("KNM", TorqueUnit::KiloNewtonMetre.into(), 1000.0),
            ("kN·m", TorqueUnit::KiloNewtonMetre.into(), 1000.0),
            (
                "ft-lbf",
                TorqueUnit::FootPound.into(),
                1.355_817_948_331_400_4,
            ),
            (
                "lbf.ft",
                TorqueUnit::FootPound.into(),
                1.355_817_948_331_400_4,
            ),
            (
                "ft.lb",
                TorqueUnit::FootPound.into(),
                1.355_817_948_331_400_4,
            ),
            (
                "kft.lbf",
                TorqueUnit::KiloFootPound.into(),
                1_355.817_948_331_400_4,
            ),
            (
                "KFT-LBF",
                TorqueUnit::KiloFootPound.into(),
                1_355.817_948_331_400_4,
            ),
            (
                "klbf.ft",
                TorqueUnit::KiloFootPound.into(),
                1_355.817_948_331_400_4,
            ),
            ("m", LengthUnit::Metre.into(), 1.0),
            ("M", LengthUnit::Metre.into(), 1.0),
            ("ft", LengthUnit::Foot.into(), 0.3048),
            ("F", LengthUnit::Foot.into(), 0.3048),
            ("N", ForceUnit::Newton.into(), 1.0),
            ("daN", ForceUnit::DecaNewton.into(), 10.0),
            ("kN", ForceUnit::KiloNewton.into(), 1000.0),
            ("lbf", ForceUnit::PoundForce.into(), 4.448_221_615_260_5),
            (
                "klbf",
                ForceUnit::KiloPoundForce.into(),
                4_448.221_615_260_5,
            ),
            (
                "KLBF",
                ForceUnit::KiloPoundForce.into(),
                4_448.221_615_260_5,
            ),
            ("tf", ForceUnit::TonneForce.into(), 9_806.65),
            ("s", TimeUnit::Second.into(), 1.0),
            ("SEC", TimeUnit::Second.into(), 1.0),
            ("ms", TimeUnit::Millisecond.into(), 1e-3),
            ("min", TimeUnit::Minute.into(), 60.0),
        ];
        for &(text, unit, f) in cases {
            assert_eq!(unit.parse_like(text), Ok(unit), "{text}");
            assert!(
                (unit.to_si() - f).abs() <= 1e-12 * f,
                "{text}: {}",
                unit.to_si()
            );
        }
        assert_eq!(
            "psi".parse::<TorqueUnit>(),
            Err("`psi` is not a torque unit; use N.m, daN.m, kN.m, ft-lbf or kft-lbf".into())
        );
        assert_eq!(
            "in".parse::<LengthUnit>(),
            Err("`in` is not a length unit; use m or ft".into())
        );
        assert!("lb".parse::<ForceUnit>().is_err(), "a pound is a mass");
        assert!("deg/s".parse::<SpeedUnit>().is_err());
    }

    #[test]
    fn every_mnemonic_is_recognised_in_any_case_and_with_a_unit() {
        let all = [
            Channel::Time,
            Channel::Speed,
            Channel::Torque,
            Channel::BitSpeed,
            Channel::BitDepth,
            Channel::HoleDepth,
            Channel::BlockPosition,
            Channel::HookLoad,
        ];
        for channel in all {
            for name in
                std::iter::once(channel.si_name()).chain(channel.mnemonics().iter().copied())
            {
                for written in [
                    name.to_string(),
                    name.to_lowercase(),
                    format!("\"{name} (x)\""),
                ] {
                    let text = format!("a,{written}\n1,2\n");
                    let source = SourceText::new(Path::new("f.csv"), text);
                    let table = Table::csv(&source, "").unwrap();
                    let w = Wanted::new(channel, channel.si_name(), "--x");
                    assert_eq!(find(&table, &w).unwrap(), Some(1), "{written}");
                }
            }
        }
        assert_eq!(split_unit("TQA (kN.m)"), ("TQA", Some("kN.m")));
        assert_eq!(split_unit("TQA[kft.lbf]"), ("TQA", Some("kft.lbf")));
        assert_eq!(split_unit(" HKLA {klbf} "), ("HKLA", Some("klbf")));
        assert_eq!(split_unit("(kN)"), ("(kN)", None));
        assert_eq!(split_unit("TQA"), ("TQA", None));
        assert_eq!(name_key("Date Time"), "DATETIME");
    }
}
