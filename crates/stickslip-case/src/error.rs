//! The one error type of case loading and output writing. Every message names where
//! the problem is (file and line, or the `--set` argument), the key, the value and
//! what is allowed.

use std::fmt;
use std::path::PathBuf;
use stickslip::ModelError;
use thiserror::Error;

/// Where in the input a problem is.
#[derive(Debug, Clone, PartialEq)]
pub enum Location {
    /// A place in a file; the line (1-based) and column (1-based) when known, with
    /// the text of that line.
    File {
        /// The file.
        path: PathBuf,
        /// Line, 1-based.
        line: Option<usize>,
        /// Column, 1-based (characters).
        column: Option<usize>,
        /// The text of the line, to quote under the message.
        text: Option<String>,
    },
    /// A `--set KEY=VALUE` argument.
    Override {
        /// The argument as given.
        arg: String,
    },
}

impl Location {
    /// A whole file, no line.
    pub fn file(path: impl Into<PathBuf>) -> Self {
        Location::File {
            path: path.into(),
            line: None,
            column: None,
            text: None,
        }
    }

    /// A line of a file (1-based), no column.
    pub fn file_line(path: impl Into<PathBuf>, line: usize) -> Self {
        Location::File {
            path: path.into(),
            line: Some(line),
            column: None,
            text: None,
        }
    }

    /// The same place with `column` (none to point at the whole line).
    pub fn with_column(self, column: Option<usize>) -> Self {
        match self {
            Location::File {
                path, line, text, ..
            } => Location::File {
                path,
                line,
                column,
                text,
            },
            other => other,
        }
    }

    /// The quoted source line, `"\n   12 | text"`, or nothing.
    pub fn snippet(&self) -> String {
        match self {
            Location::File {
                line: Some(line),
                column,
                text: Some(text),
                ..
            } => {
                let gutter = line.to_string().len();
                let mut s = format!("\n  {line} | {}", text.trim_end());
                if let Some(col) = column {
                    let pad: String = text
                        .chars()
                        .take(col.saturating_sub(1))
                        .map(|c| if c == '\t' { '\t' } else { ' ' })
                        .collect();
                    s.push_str(&format!("\n  {:gutter$} | {pad}^", ""));
                }
                s
            }
            _ => String::new(),
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::File {
                path, line, column, ..
            } => {
                write!(f, "{}", path.display())?;
                if let Some(line) = line {
                    write!(f, ", line {line}")?;
                    if let Some(col) = column {
                        write!(f, ", column {col}")?;
                    }
                }
                Ok(())
            }
            Location::Override { arg } => write!(f, "--set {arg}"),
        }
    }
}

/// Anything that can go wrong reading a case or writing its outputs.
#[derive(Debug, Error)]
pub enum CaseError {
    /// The case file (or a file it names) cannot be read.
    #[error("{}: cannot read {what}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the file is ("the case file", "the survey file").
        what: &'static str,
        /// The system's reason.
        #[source]
        source: std::io::Error,
    },
    /// Not valid TOML.
    #[error("{at}: not valid TOML: {message}{}", at.snippet())]
    Syntax {
        /// Where.
        at: Box<Location>,
        /// The parser's message.
        message: String,
    },
    /// Valid TOML that does not fit the case format: an unknown key, a missing key,
    /// a value of the wrong type.
    #[error("{at}: {key}: {message}{}", at.snippet())]
    Schema {
        /// Where.
        at: Box<Location>,
        /// The key path, e.g. `string[1].od_m`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A `--set` argument that is not `KEY=VALUE` or names no place in the case.
    #[error("--set {arg}: {reason}")]
    BadOverride {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        reason: String,
    },
    /// A survey CSV that cannot be used.
    #[error("{at}: {message}{}", at.snippet())]
    Survey {
        /// Where.
        at: Box<Location>,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A record CSV (`stickslip fit --data`) that cannot be used.
    #[error("{at}: {message}{}", at.snippet())]
    Record {
        /// Where.
        at: Box<Location>,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A case the model rejects (impossible string or well, a number out of range).
    #[error("{at}: {source}{}", at.snippet())]
    Model {
        /// Where, as near as known.
        at: Box<Location>,
        /// The model's error, naming the key, the value and what is allowed.
        #[source]
        source: ModelError,
    },
    /// The output folder cannot be written.
    #[error("{}: cannot {action}: {source}", path.display())]
    Output {
        /// The file or folder.
        path: PathBuf,
        /// What was being done ("create the output folder", "write trend.csv").
        action: String,
        /// The system's reason.
        #[source]
        source: std::io::Error,
    },
}

/// Rewrite serde's wording for a reader of case files: keys rather than fields,
/// "a number" rather than `f64`, "a table" rather than `struct FrictionSpec`.
pub(crate) fn plain_words(message: &str) -> String {
    let mut s = message
        .replace("unknown field", "unknown key")
        .replace("missing field", "missing key")
        .replace("expected f64", "expected a number")
        .replace("expected usize", "expected a whole number")
        .replace("expected a sequence", "expected an array")
        .replace("expected map", "expected a table")
        .replace("unknown variant", "unknown value");
    while let Some(i) = s.find("expected struct ") {
        let name_start = i + "expected struct ".len();
        let end = s[name_start..]
            .find(|c: char| !c.is_alphanumeric())
            .map_or(s.len(), |e| name_start + e);
        s.replace_range(i..end, "expected a table");
    }
    // An unknown key beside SI keys that field units may stand for: name those too
    // (`length_feet` is neither `length_m` nor `length_ft`).
    if s.starts_with("unknown key")
        && let Some(i) = s.find("expected one of ")
    {
        let listed: Vec<&str> = s[i..].split('`').skip(1).step_by(2).collect();
        let mut field: Vec<&str> = Vec::new();
        for k in crate::field_units::FIELD_KEYS {
            if listed.contains(&k.si) && !field.contains(&k.key) {
                field.push(k.key);
            }
        }
        if !field.is_empty() {
            let names: Vec<String> = field.iter().map(|k| format!("`{k}`")).collect();
            s.push_str(&format!(", or in field units {}", names.join(", ")));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_reads_like_a_compiler() {
        let at = Location::File {
            path: "case.toml".into(),
            line: Some(12),
            column: Some(8),
            text: Some("id_m = \"x\"".into()),
        };
        assert_eq!(at.to_string(), "case.toml, line 12, column 8");
        assert_eq!(at.snippet(), "\n  12 | id_m = \"x\"\n     |        ^");
    }

    #[test]
    fn serde_words_become_case_file_words() {
        assert_eq!(
            plain_words("invalid type: string \"a\", expected f64"),
            "invalid type: string \"a\", expected a number"
        );
        assert_eq!(
            plain_words("invalid type: integer `3`, expected struct FrictionSpec"),
            "invalid type: integer `3`, expected a table"
        );
        // The field-unit keys that may stand for the SI keys listed are named too.
        assert_eq!(
            plain_words("unknown field `length_feet`, expected one of `name`, `length_m`"),
            "unknown key `length_feet`, expected one of `name`, `length_m`, or in field units \
             `length_ft`"
        );
    }
}
