//! Key paths into a case: `friction.dynamic_ratio`, `string[1].id_m`,
//! `well.survey[3]`. Every [`crate::ModelError`] about an input names its key as a
//! [`Path`], so that a reader of case files can point at the line without reading the
//! message back (`stickslip-case` maps it to the file and line, or to the `--set`).

use std::borrow::Cow;
use std::fmt;

/// One step of a key path.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Segment {
    /// A key of a table.
    Key(Cow<'static, str>),
    /// An element of an array (0-based).
    Index(usize),
}

/// A dotted key path with optional `[i]` indexes, e.g. `string[1].id_m`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct Path(Vec<Segment>);

impl Path {
    /// The document root (no segment).
    pub fn root() -> Self {
        Self(Vec::new())
    }

    /// The path of a constant such as `"friction.dynamic_ratio"` or
    /// `"well.survey[3]"` written in the code.
    ///
    /// # Panics
    /// If `text` is not a key path ([`Path::parse`]): a fault of the code, not of
    /// the input.
    pub fn of(text: &'static str) -> Self {
        Self::parse(text).unwrap_or_else(|e| panic!("bad key path `{text}` in the code: {e}"))
    }

    /// Parse `a.b[2].c`. Keys are bare TOML keys (letters, digits, `_`, `-`).
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut segments = Vec::new();
        let mut rest = text.trim();
        if rest.is_empty() {
            return Err("the key is empty".into());
        }
        loop {
            let end = rest.find(['.', '[']).unwrap_or(rest.len());
            let key = &rest[..end];
            let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
            if key.is_empty() {
                let at: String = rest.chars().take(12).collect();
                return Err(format!(
                    "a key name is missing before `{at}`: write keys as `table.key`, \
                     `table[2].key` for an array's element (no brackets around a table's name)"
                ));
            }
            if !key.chars().all(bare) {
                return Err(format!(
                    "`{key}` is not a key name (letters, digits, `_` and `-`)"
                ));
            }
            segments.push(Segment::Key(Cow::Owned(key.to_string())));
            rest = &rest[end..];
            while let Some(inner) = rest.strip_prefix('[') {
                let close = inner
                    .find(']')
                    .ok_or_else(|| "a `[` without its `]`".to_string())?;
                let index = inner[..close].trim().parse::<usize>().map_err(|_| {
                    format!(
                        "`[{}]` is not an index (a whole number from 0)",
                        &inner[..close]
                    )
                })?;
                segments.push(Segment::Index(index));
                rest = &inner[close + 1..];
            }
            if rest.is_empty() {
                return Ok(Self(segments));
            }
            rest = rest
                .strip_prefix('.')
                .ok_or_else(|| format!("unexpected `{rest}` after `]`"))?;
        }
    }

    /// A path of the given segments.
    pub fn from_segments(segments: Vec<Segment>) -> Self {
        Self(segments)
    }

    /// The segments, from the root.
    pub fn segments(&self) -> &[Segment] {
        &self.0
    }

    /// This path with the key `key` below it.
    pub fn key(mut self, key: &'static str) -> Self {
        self.0.push(Segment::Key(Cow::Borrowed(key)));
        self
    }

    /// This path with element `index` of it.
    pub fn index(mut self, index: usize) -> Self {
        self.0.push(Segment::Index(index));
        self
    }

    /// A longer path.
    pub fn join(&self, segment: Segment) -> Self {
        let mut v = self.0.clone();
        v.push(segment);
        Self(v)
    }

    /// True when `self` is `other` or lies inside it.
    pub fn starts_with(&self, other: &Path) -> bool {
        self.0.len() >= other.0.len() && self.0[..other.0.len()] == other.0[..]
    }

    /// The path without its last segment (the root stays the root).
    pub fn parent(&self) -> Path {
        let n = self.0.len().saturating_sub(1);
        Path(self.0[..n].to_vec())
    }

    /// True for the document root.
    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }
}

impl From<&'static str> for Path {
    /// [`Path::of`].
    fn from(text: &'static str) -> Self {
        Self::of(text)
    }
}

impl fmt::Display for Path {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("(top level)");
        }
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Segment::Key(k) if i == 0 => write!(f, "{k}")?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// A path equals the text it prints as: `key == "string[0].id_m"`.
impl PartialEq<str> for Path {
    fn eq(&self, other: &str) -> bool {
        Path::parse(other).is_ok_and(|p| p == *self)
    }
}

impl PartialEq<&str> for Path {
    fn eq(&self, other: &&str) -> bool {
        *self == **other
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_builds_and_prints_paths() {
        for text in [
            "friction.dynamic_ratio",
            "string[1].id_m",
            "well.survey[3][0]",
        ] {
            assert_eq!(Path::parse(text).unwrap().to_string(), text);
        }
        assert_eq!(Path::of("string").index(1).key("id_m"), "string[1].id_m");
        assert_eq!(
            Path::of("string[1].id_m"),
            Path::of("string").index(1).key("id_m"),
            "borrowed and owned keys compare alike"
        );
        assert!(Path::parse("").is_err());
        assert!(Path::parse("a..b").is_err());
        assert!(Path::parse("a[x]").is_err());
        assert!(Path::parse("a[1").is_err());
        assert!(Path::parse("a[1]b").is_err());
        // A table's name in brackets, as in the case file's headers, is named as such.
        let e = Path::parse("[friction].dynamic_ratio").unwrap_err();
        assert!(
            e.contains("missing before `[friction].d`") && e.contains("no brackets"),
            "{e}"
        );
        assert!(
            Path::parse("é.x")
                .unwrap_err()
                .contains("`é` is not a key name")
        );
    }

    #[test]
    fn prefix_and_parent() {
        let a = Path::of("string[1].id_m");
        assert!(a.starts_with(&Path::of("string[1]")));
        assert!(!a.starts_with(&Path::of("string[0]")));
        assert_eq!(a.parent().to_string(), "string[1]");
        assert!(Path::root().is_root());
    }
}
