//! The fingerprint of a sweep's definition, stored beside its table so that a table
//! is resumed or merged only by the sweep that made it.
//!
//! FNV-1a 64 of the canonical JSON (object keys sorted) of
//! `{"case": <the case as resolved for run 0>, "vary": [{"key", "values"}...],
//! "version": <the stickslip version>}`. The scheme is that of the first release:
//! changing it would make every existing sweep folder refuse to resume (the test
//! `a_pinned_plan_keeps_its_fingerprint` guards it).

use std::path::{Path, PathBuf};

/// What is stored beside a sweep table: the fingerprint of its definition and the
/// number of runs of the whole sweep (all shards).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Fingerprint {
    /// `fnv1a64:` and 16 hex digits.
    pub print: String,
    /// Runs in the whole sweep (`None` in files of older versions).
    pub runs: Option<usize>,
}

impl Fingerprint {
    /// The file's text: the print, then `runs N`.
    pub fn text(&self) -> String {
        match self.runs {
            Some(n) => format!("{}\nruns {n}\n", self.print),
            None => format!("{}\n", self.print),
        }
    }

    /// Read the file's text.
    pub fn parse(text: &str) -> Self {
        let mut lines = text.lines().map(str::trim);
        let print = lines.next().unwrap_or("").to_string();
        let runs = lines
            .find_map(|l| l.strip_prefix("runs "))
            .and_then(|n| n.trim().parse().ok());
        Self { print, runs }
    }
}

/// The file beside a sweep table holding its fingerprint: `sweep.fingerprint` for
/// `sweep.csv`, `sweep-shard-I-of-N.fingerprint` for a shard.
pub fn fingerprint_path(table: &Path) -> PathBuf {
    table.with_extension("fingerprint")
}

/// FNV-1a 64 over the little-endian bytes of `words`, in order (a log's values).
pub(crate) fn words_digest(words: impl Iterator<Item = u64>) -> u64 {
    words.fold(FNV_OFFSET, |h, w| {
        w.to_le_bytes()
            .iter()
            .fold(h, |h, &b| (h ^ u64::from(b)).wrapping_mul(FNV_PRIME))
    })
}

/// The words of the messages about a table of another study: what the study is called,
/// what its rows are, and what makes one.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Study {
    /// `sweep`, `scan`.
    pub name: &'static str,
    /// `runs`, `fits`.
    pub rows: &'static str,
    /// What made the rows, for a table without a fingerprint.
    pub made_by: &'static str,
    /// What may have changed, for a table with another fingerprint.
    pub changed: &'static str,
}

impl Study {
    /// A sweep's table.
    pub const SWEEP: Study = Study {
        name: "sweep",
        rows: "runs",
        made_by: "case, --set and --vary",
        changed: "case, --set, --vary or stickslip version",
    };
    /// A scan's table of fits.
    pub const SCAN: Study = Study {
        name: "scan",
        rows: "fits",
        made_by: "case, --set, log and scan options",
        changed: "case, --set, log, column or scan options or stickslip version",
    };
}

/// The error for a table at `path` whose fingerprint is `stored` (or none), not
/// `mine`: its rows are not this study's, and what changed is not known.
pub(crate) fn not_this_study(
    path: &Path,
    stored: Option<&str>,
    mine: &str,
    study: &Study,
) -> stickslip_case::CaseError {
    let file_name = |p: &Path| {
        p.file_name().map_or_else(
            || p.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    };
    let name = file_name(&fingerprint_path(path));
    let why = match stored {
        None => format!(
            "{} has finished {} but no {name}, so it is not known which {} made them",
            file_name(path),
            study.rows,
            study.made_by,
        ),
        Some(s) => format!(
            "its {} were made with another {} ({name} is {s}, this {}'s {mine}); what \
             changed is not known",
            study.rows, study.changed, study.name
        ),
    };
    stickslip_case::CaseError::Output {
        path: path.parent().unwrap_or(Path::new(".")).to_path_buf(),
        action: format!("resume the {}", study.name),
        source: std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "{why}: use a new --out (or remove the table) rather than mix {}",
                study.rows
            ),
        ),
    }
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0100_0000_01b3;

/// `fnv1a64:` and the hash of `definition`'s canonical JSON.
pub(crate) fn print_of(definition: &serde_json::Value) -> String {
    let mut canonical = String::new();
    canonical_json(definition, &mut canonical);
    format!("fnv1a64:{:016x}", fnv1a_64(canonical.as_bytes()))
}

/// JSON text with object keys sorted, whatever order the map keeps them in.
fn canonical_json(value: &serde_json::Value, out: &mut String) {
    use serde_json::Value;
    match value {
        Value::Object(map) => {
            let mut entries: Vec<_> = map.iter().collect();
            entries.sort_by(|a, b| a.0.cmp(b.0));
            out.push('{');
            for (i, (k, v)) in entries.into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String(k.clone()).to_string());
                out.push(':');
                canonical_json(v, out);
            }
            out.push('}');
        }
        Value::Array(items) => {
            out.push('[');
            for (i, v) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                canonical_json(v, out);
            }
            out.push(']');
        }
        scalar => out.push_str(&scalar.to_string()),
    }
}

/// FNV-1a, 64 bits: stable across Rust releases, unlike `DefaultHasher`.
fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(FNV_OFFSET, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(FNV_PRIME)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_and_canonical_json_are_the_published_ones() {
        // FNV-1a 64 test vectors (Fowler, Noll, Vo).
        assert_eq!(fnv1a_64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a_64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a_64(b"foobar"), 0x8594_4171_f739_67e8);
        // The words' digest is FNV-1a of their little-endian bytes.
        let bytes: Vec<u8> = [1u64, 0xdead_beef]
            .iter()
            .flat_map(|w| w.to_le_bytes())
            .collect();
        assert_eq!(
            words_digest([1u64, 0xdead_beef].into_iter()),
            fnv1a_64(&bytes)
        );
        let v = serde_json::json!({"b": [1, {"d": "x", "c": null}], "a": 0.5});
        let mut s = String::new();
        canonical_json(&v, &mut s);
        assert_eq!(s, r#"{"a":0.5,"b":[1,{"c":null,"d":"x"}]}"#);
    }

    #[test]
    fn the_file_reads_back() {
        let f = Fingerprint {
            print: "fnv1a64:0123456789abcdef".into(),
            runs: Some(12),
        };
        assert_eq!(f.text(), "fnv1a64:0123456789abcdef\nruns 12\n");
        assert_eq!(Fingerprint::parse(&f.text()), f);
        let old = Fingerprint::parse("fnv1a64:0123456789abcdef\n");
        assert_eq!(old.runs, None);
        assert_eq!(
            fingerprint_path(Path::new("d/sweep-shard-1-of-2.csv")),
            Path::new("d/sweep-shard-1-of-2.fingerprint")
        );
    }
}
