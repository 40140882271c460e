//! A source file held in memory, with what error messages need from it: the line
//! and column of a byte offset, and the place of every key path.

use crate::error::Location;
use crate::key::{KeyPath, Segment};
use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The text of one input file.
#[derive(Debug, Clone)]
pub(crate) struct SourceText {
    pub path: PathBuf,
    pub text: String,
    line_starts: Vec<usize>,
}

impl SourceText {
    pub fn new(path: &Path, text: String) -> Self {
        // A byte-order mark (spreadsheets write one) is no part of the text.
        let text = match text.strip_prefix('\u{feff}') {
            Some(rest) => rest.to_string(),
            None => text,
        };
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Self {
            path: path.to_path_buf(),
            text,
            line_starts,
        }
    }

    /// The location of byte `offset`: line, column and the line's text.
    pub fn location(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset).max(1) - 1;
        let start = self.line_starts[line];
        let end = self.text[start..]
            .find('\n')
            .map_or(self.text.len(), |e| start + e);
        let text = &self.text[start..end];
        let column = self
            .text
            .get(start..offset)
            .map_or(offset - start, |s| s.chars().count())
            + 1;
        Location::File {
            path: self.path.clone(),
            line: Some(line + 1),
            column: Some(column),
            text: Some(text.trim_end_matches('\r').to_string()),
        }
    }

    /// The location of a whole line (1-based), without a column.
    pub fn line(&self, line: usize) -> Location {
        match self.line_starts.get(line.saturating_sub(1)) {
            Some(&start) => self.location(start).with_column(None),
            None => Location::file(&self.path),
        }
    }
}

/// Byte span of each key path in a parsed TOML document: of the key for a
/// key-value or a table header, of the element for an array element.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpanMap {
    spans: HashMap<KeyPath, Range<usize>>,
}

impl SpanMap {
    pub fn of(root: &DeTable<'_>) -> Self {
        let mut map = SpanMap::default();
        map.table(&KeyPath::default(), root);
        map
    }

    fn table(&mut self, prefix: &KeyPath, table: &DeTable<'_>) {
        for (k, v) in table.iter() {
            let path = prefix.join(Segment::Key(k.get_ref().to_string().into()));
            let span = if k.span().is_empty() {
                v.span()
            } else {
                k.span()
            };
            self.value(path, span, v);
        }
    }

    fn value(&mut self, path: KeyPath, span: Range<usize>, v: &Spanned<DeValue<'_>>) {
        match v.get_ref() {
            DeValue::Table(t) => self.table(&path, t),
            DeValue::Array(a) => {
                for (i, e) in a.iter().enumerate() {
                    self.value(path.join(Segment::Index(i)), e.span(), e);
                }
            }
            _ => {}
        }
        self.spans.insert(path, span);
    }

    /// The span of `path`, or of the nearest enclosing path that is in the source.
    pub fn find(&self, path: &KeyPath) -> Option<Range<usize>> {
        let mut p = path.clone();
        while !p.is_root() {
            if let Some(s) = self.spans.get(&p) {
                return Some(s.clone());
            }
            p = p.parent();
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_lines_of_keys_and_array_rows() {
        let text = "title = \"t\"\n[well]\nsurvey = [\n  [0.0, 0, 0],\n  [10.0, 0, 0],\n]\n[[string]]\nod_m = 1\n[[string]]\nid_m = 2\n";
        let src = SourceText::new(Path::new("c.toml"), text.to_string());
        let doc = DeTable::parse(text).unwrap();
        let map = SpanMap::of(doc.get_ref());
        let line = |p: &str| {
            let span = map.find(&KeyPath::parse(p).unwrap()).unwrap();
            match src.location(span.start) {
                Location::File { line, .. } => line.unwrap(),
                Location::Override { .. } => 0,
            }
        };
        assert_eq!(line("title"), 1);
        assert_eq!(line("well.survey[1]"), 5);
        assert_eq!(line("string[1].id_m"), 10);
        assert_eq!(line("string[0].id_m"), 7, "falls back to the section");
    }
}
