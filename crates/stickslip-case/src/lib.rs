//! # stickslip-case: case files in, result files out
//!
//! The file side of stickslip; the model library itself does no I/O.
//!
//! * [`load`] reads a TOML case file (format: `docs/case-format.md`) into the model's
//!   [`CaseSpec`], applies `--set KEY=VALUE` [`Override`]s to the parsed document,
//!   reads a `well.survey_file` CSV ([`survey`]), and validates the result with
//!   [`stickslip::Case::new`]. Every failure is a [`CaseError`] whose message names
//!   the file and line (or the `--set` argument), the key, the value and what is
//!   allowed.
//!   Field-unit keys (`od_in`, `length_ft`, `mud_density_ppg`) are converted to their
//!   SI keys first ([`field_units`]).
//! * [`record`] reads a recorded start-up (CSV or LAS 2.0 of time, top-drive speed,
//!   torque and optionally bit speed; column names, units and a time window mapped by
//!   a [`record::RecordFormat`]) into a [`stickslip::Trend`] for fitting, and [`log`]
//!   a rig log for `scan` into a [`log::RigLog`]; both find their columns through
//!   [`columns`] (rig mnemonics, units in the header, a units row or the LAS curve,
//!   date-times) and read LAS files with [`las`].
//! * [`output`] holds the result file formats (`trend.csv`, `profiles.csv`, `well.csv`) and
//!   [`output::OutputDir`], which writes a whole output folder or nothing.
//!
//! ```no_run
//! let loaded = stickslip_case::load("examples/well-a.toml".as_ref(), &[]).unwrap();
//! let out = stickslip::simulate(&loaded.case).unwrap();
//! println!("{} trend rows", out.trend.len());
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod columns;
pub mod csv;
mod datetime;
pub mod error;
pub mod field_units;
pub mod folder;
pub mod key;
pub mod las;
pub mod log;
pub mod output;
pub mod overrides;
pub mod record;
mod source;
pub mod survey;

pub use error::{CaseError, Location};
pub use key::KeyPath;
pub use overrides::Override;

use key::Segment;
use source::{SourceText, SpanMap};
use std::path::{Path, PathBuf};
use stickslip::{Case, CaseSpec, ModelError};
use toml::Spanned;
use toml::de::DeTable;

/// A case read from a file and validated.
#[derive(Debug, Clone)]
pub struct LoadedCase {
    /// The case file.
    pub path: PathBuf,
    /// The case as resolved: overrides applied, the survey filled in from
    /// `survey_file` (which is then cleared, so this spec is self-contained).
    pub spec: CaseSpec,
    /// The survey file the stations came from, if any (as resolved against the case
    /// file's folder).
    pub survey_file: Option<PathBuf>,
    /// The validated case.
    pub case: Case,
}

impl LoadedCase {
    /// The files the case was read from (the case file and its survey file), which an
    /// output folder must not hold.
    pub fn input_files(&self) -> Vec<&Path> {
        std::iter::once(self.path.as_path())
            .chain(self.survey_file.as_deref())
            .collect()
    }
}

/// Total memory of this machine \[bytes\], from `/proc/meminfo`; `None` where that
/// cannot be read. The default memory limit of a run is half of it.
pub fn machine_memory_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// The largest text file read \[bytes\]: 4 GiB, some 10⁸ rows of a rig log (a log's
/// memory is checked against `--max-memory` before it is read, `log::check_size`).
pub const MAX_TEXT_BYTES: u64 = 4 << 30;

/// The text of the file at `path`, refused unread when it is no regular file (a pipe
/// or a device such as `/dev/zero` would be read for ever) or larger than
/// [`MAX_TEXT_BYTES`].
pub fn read_bounded(path: &Path) -> std::io::Result<String> {
    let refuse = |why: String| Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, why));
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return refuse(if meta.is_dir() {
            "it is a folder; give a file".into()
        } else {
            "it is not a regular file (a pipe or a device); give a file".into()
        });
    }
    if meta.len() > MAX_TEXT_BYTES {
        return refuse(format!(
            "it holds {:.1} GB, more than the {:.1} GB a text input may have",
            meta.len() as f64 / 1e9,
            MAX_TEXT_BYTES as f64 / 1e9
        ));
    }
    std::fs::read_to_string(path)
}

/// The text of the file at `path` ([`read_bounded`]), `what` naming it in the error
/// ("the case file").
pub fn read_text(path: &Path, what: &'static str) -> Result<String, CaseError> {
    read_bounded(path).map_err(|source| CaseError::Read {
        path: path.to_path_buf(),
        what,
        source,
    })
}

/// Read, override, resolve and validate the case file at `path`.
pub fn load(path: &Path, overrides: &[Override]) -> Result<LoadedCase, CaseError> {
    load_str(path, read_text(path, "the case file")?, overrides)
}

/// As [`load`], with the file's text given; `path` names it in messages and its
/// folder is where a `survey_file` is looked for.
pub fn load_str(
    path: &Path,
    text: String,
    overrides: &[Override],
) -> Result<LoadedCase, CaseError> {
    load_str_with(path, text, overrides, &|file| read_bounded(file))
}

/// As [`load_str`], with the files the case names (a `well.survey_file`) read by
/// `read_file` instead of from the file system: for callers without one, such as the
/// web page (`crates/stickslip-web`), which holds the shipped examples in memory. The
/// file's path is the case file's folder joined with the name in the case; an error
/// from `read_file` is reported as a file that cannot be read.
pub fn load_str_with(
    path: &Path,
    text: String,
    overrides: &[Override],
    read_file: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<LoadedCase, CaseError> {
    let source = SourceText::new(path, text);
    // Field-unit keys of `--set` become their SI keys (`string[1].length_ft` →
    // `string[1].length_m`), so that a model error about the SI key finds its `--set`.
    let overrides = &field_units::overrides(overrides)?;
    let (mut spec, spans) = read_spec(&source, overrides)?;
    let mut survey_lines = None;
    let mut survey_file = None;
    if let Some(name) = spec.well.survey_file.take() {
        let key = KeyPath::parse("well.survey_file").unwrap_or_default();
        let at = locate(&source, &spans, overrides, &key);
        if !spec.well.survey.is_empty() {
            return Err(CaseError::Schema {
                at: Box::new(at),
                key: key.to_string(),
                message: "give the stations either in `survey` or in `survey_file`, not both"
                    .into(),
            });
        }
        let file = path.parent().unwrap_or(Path::new("")).join(&name);
        let text = read_file(&file).map_err(|source| CaseError::Read {
            path: file.clone(),
            what: "the survey file (well.survey_file, relative to the case file's folder)",
            source,
        })?;
        let csv_source = SourceText::new(&file, text);
        let csv = survey::parse(&csv_source)?;
        spec.well.survey = csv.stations;
        survey_lines = Some((csv_source, csv.lines));
        survey_file = Some(file);
    }
    let case = Case::new(&spec).map_err(|error| {
        // The model names the key as data; a survey row read from a CSV file is
        // located in that file.
        let at = match (error.key(), &survey_lines) {
            (Some(k), Some((csv, lines))) if k.starts_with(&survey_key()) => {
                match k.segments().get(2) {
                    Some(Segment::Index(row)) if *row < lines.len() => csv.line(lines[*row]),
                    _ => Location::file(&csv.path),
                }
            }
            (Some(k), _) => locate(&source, &spans, overrides, k),
            (None, _) => Location::file(path),
        };
        CaseError::Model {
            at: Box::new(at),
            source: error,
        }
    })?;
    Ok(LoadedCase {
        path: path.to_path_buf(),
        spec,
        survey_file,
        case,
    })
}

fn survey_key() -> KeyPath {
    KeyPath::of("well.survey")
}

/// Parse the TOML, convert its field-unit keys to SI, apply the overrides (whose
/// field-unit keys are already converted) and deserialise into a [`CaseSpec`].
fn read_spec(
    source: &SourceText,
    overrides: &[Override],
) -> Result<(CaseSpec, SpanMap), CaseError> {
    let doc: Spanned<DeTable<'_>> =
        DeTable::parse(&source.text).map_err(|e| CaseError::Syntax {
            at: Box::new(e.span().map_or_else(
                || Location::file(&source.path),
                |s| source.location(s.start),
            )),
            message: first_line(e.message()),
        })?;
    let conversions = field_units::scan(source, doc.get_ref())?;
    let span = doc.span();
    let mut root = doc.into_inner();
    field_units::apply(&mut root, &conversions);
    let spans = SpanMap::of(&root);
    for o in overrides {
        o.apply(&mut root)?;
    }
    let de = toml::de::Deserializer::from(Spanned::new(span, root));
    let spec = serde_path_to_error::deserialize::<_, CaseSpec>(de).map_err(|e| {
        let key = KeyPath::parse(&e.path().to_string()).unwrap_or_default();
        let inner = e.into_inner();
        let at = match overrides.iter().find(|o| key.starts_with(&o.key)) {
            Some(o) => Location::Override { arg: o.arg.clone() },
            None => match inner.span() {
                Some(s) if s.start < source.text.len() => source.location(s.start),
                _ => locate(source, &spans, overrides, &key),
            },
        };
        CaseError::Schema {
            at: Box::new(at),
            key: key.to_string(),
            message: error::plain_words(&first_line(inner.message())),
        }
    })?;
    Ok((spec, spans))
}

/// Where `key` is: the `--set` that gave it, or its line in the case file.
fn locate(source: &SourceText, spans: &SpanMap, overrides: &[Override], key: &KeyPath) -> Location {
    if let Some(o) = overrides.iter().rev().find(|o| key.starts_with(&o.key)) {
        return Location::Override { arg: o.arg.clone() };
    }
    match spans.find(key) {
        Some(s) => source.location(s.start).with_column(None),
        None => Location::file(&source.path),
    }
}

fn first_line(message: &str) -> String {
    message.trim().lines().next().unwrap_or("").to_string()
}

/// The key a model error is about, as data ([`ModelError::key`]); `None` for an
/// error of a run, which no one key causes.
pub fn model_error_key(error: &ModelError) -> Option<KeyPath> {
    error.key().cloned()
}
